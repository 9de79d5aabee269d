"""The experiment kinds a sweep knows by name: ``reach``, ``goals`` and ``corridor``.

Each experiment defines its kind beside its protocol and rows (``KIND`` in
:mod:`becca_cpp.experiments.reach`, :mod:`becca_cpp.experiments.goals` and
:mod:`becca_cpp.experiments.corridor`); this module registers them. The kind type and the
registry are :mod:`becca_cpp.results.kinds` (re-exported here and from :mod:`becca_cpp.sweep`).
More kinds come in with :func:`register_kind`, or from a sweep file naming
``experiment = "package.module:attribute"`` (an ExperimentKind).
"""

from __future__ import annotations

from ..experiments import corridor, goals, reach
from ..results.kinds import KINDS, ExperimentKind, get_kind, register_kind

__all__ = ["ExperimentKind", "KINDS", "register_kind", "get_kind", "BUILT_IN"]

BUILT_IN = (reach.KIND, goals.KIND, corridor.KIND)

for _kind in BUILT_IN:
    register_kind(_kind, replace=True)
