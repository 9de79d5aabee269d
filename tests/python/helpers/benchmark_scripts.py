"""Loading a program under benchmarks/ as a module, for the tests of those programs."""

import importlib.util
from pathlib import Path

BENCHMARKS = Path(__file__).resolve().parents[3] / "benchmarks"


def load(name: str):
    """The module benchmarks/<name>.py (run as a fresh module each call)."""
    spec = importlib.util.spec_from_file_location(name, BENCHMARKS / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
