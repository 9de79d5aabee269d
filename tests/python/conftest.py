"""Shared set-up of the Python tests, grouped by area in the folders beside this file.

The shared test helpers live in helpers/ (the corridor and grid worlds, the file-layout
helpers, the sweep's test-only experiment kinds, the benchmark-script runner); they are put
on sys.path here, so a test imports them as top-level modules (``from corridor import
Corridor``), and a worker process gets them through PYTHONPATH=HELPERS. Test data: DATA.
"""

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
HELPERS = HERE / "helpers"
DATA = HERE / "data"

if str(HELPERS) not in sys.path:
    sys.path.insert(0, str(HELPERS))
