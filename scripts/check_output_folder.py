"""Refuse an output folder in use before anything is installed (scripts/reach.sh runs this first).

    python3 scripts/check_output_folder.py [becca reach arguments]

Reads ``--out DIR`` (default reach-results) and ``--force`` from the arguments and applies the
rule ``becca reach`` applies itself (becca_cpp/results/folders.py, loaded from the source tree
by its path: it needs nothing but the standard library, so no build and no install is needed).
Exit 0: the folder may be used (or the arguments ask for help); exit 2 with becca's message
otherwise. The other arguments are left to becca reach, which checks them after the install.
"""

import argparse
import importlib.util
import sys
from pathlib import Path

FOLDERS = Path(__file__).resolve().parents[1] / "python" / "becca_cpp" / "results" / "folders.py"


def main(argv) -> int:
    parser = argparse.ArgumentParser(add_help=False, allow_abbrev=False)
    parser.add_argument("--out", default="reach-results")
    parser.add_argument("--force", action="store_true")
    parser.add_argument("-h", "--help", action="store_true")
    known, _ = parser.parse_known_args(argv)
    if known.help:
        return 0
    spec = importlib.util.spec_from_file_location("becca_output_folders", FOLDERS)
    folders = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(folders)
    try:
        folders.check_output_folder(known.out, force=known.force)
    except (ValueError, OSError) as error:
        print(f"becca reach: error: --out: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
