"""The lab's optional dependencies (the ``[lab]`` extra): matplotlib, scipy and tqdm.

``pip install becca-cpp`` needs numpy only: the engine, the Agent, the worlds and the loop
work without the extra. The experiments, their figures, their statistics and progress bars
need it; where they import one of these, it goes through :func:`lab_import` (or
:func:`require_lab`, before a run starts), so a missing one is an ImportError that names the
install command instead of a bare "No module named ...".
"""

from __future__ import annotations

import importlib
import importlib.util
from typing import List, Sequence

__all__ = ["LAB", "LAB_INSTALL", "missing_lab", "require_lab", "lab_import"]

LAB = ("matplotlib", "scipy", "tqdm")
LAB_INSTALL = 'pip install "becca-cpp[lab]" (from a checkout: pip install ".[lab]")'


def _message(what: str, missing: Sequence[str]) -> str:
    return f"{what} needs {', '.join(missing)} (the lab extra): {LAB_INSTALL}"


def missing_lab(modules: Sequence[str] = LAB) -> List[str]:
    """The ones of ``modules`` that cannot be imported here."""
    missing = []
    for name in modules:
        try:
            found = importlib.util.find_spec(name) is not None
        except (ImportError, ValueError):
            found = False
        if not found:
            missing.append(name)
    return missing


def require_lab(what: str, modules: Sequence[str] = LAB) -> None:
    """ImportError naming the install command if one of ``modules`` is missing (``what``: who
    needs them, e.g. "becca reach")."""
    missing = missing_lab(modules)
    if missing:
        raise ImportError(_message(what, missing), name=missing[0])


def lab_import(name: str, what: str):
    """``importlib.import_module(name)``, or an ImportError naming the install command."""
    try:
        return importlib.import_module(name)
    except ImportError as error:
        raise ImportError(_message(what, [name.split(".")[0]]), name=error.name or name) from error
