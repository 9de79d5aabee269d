"""Experiment kinds: what a sweep needs to know about an experiment, and their registry.

An :class:`ExperimentKind` is everything the sweep needs to know about an experiment:

- ``run(config, seed) -> list of row dicts``: one job. ``config`` is ``{"agent": name,
  "parameters": {...}, "options": {...}}``; every row has an int ``block`` (1-based) and the
  kind's metric columns. It must be a top-level function (it is pickled to worker processes
  and to Ray workers) and deterministic: its numbers depend only on ``config`` and ``seed``.
- ``agents``: the agent names it knows; ``metrics``: the numeric row columns a selection
  criterion may use; ``options``: name -> (default, check) for the ``[options]`` table.
- ``check(config)`` (optional): refuse bad agent parameters before any job runs (cheap).
- ``blocks(options)`` (optional): how many blocks a job writes under the (resolved) options;
  a job's rows are then blocks 1..n, one row each, and a job file whose rows are not is run
  again on resume (:func:`becca_cpp.sweep.jobs.job_file_problem`).

Each experiment defines its own kind beside its protocol and rows (``KIND`` in
:mod:`becca_cpp.experiments.reach`, :mod:`~becca_cpp.experiments.goals` and
:mod:`~becca_cpp.experiments.corridor`); :mod:`becca_cpp.sweep.kinds` registers those three.
More kinds come in with :func:`register_kind`, or from a sweep file naming
``experiment = "package.module:attribute"`` (an ExperimentKind).
"""

from __future__ import annotations

import importlib
import math
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, List, Mapping, Optional, Tuple

__all__ = ["ExperimentKind", "KINDS", "SpecError", "register_kind", "get_kind", "positive_number", "positive_int",
           "one_of", "agent_options"]


class SpecError(ValueError):
    """A sweep file that cannot be run; the message names the bad key."""


def _check_options(given: Mapping, definitions: Mapping[str, Tuple[Any, Callable]]) -> dict:
    """``given`` completed with the defaults, each value passed through its check."""
    for name in given:
        if name not in definitions:
            raise SpecError(f"options.{name}: unknown option (expected one of: {', '.join(definitions)})")
    out = {}
    for name, (default, check) in definitions.items():
        if name in given:
            try:
                out[name] = check(given[name])
            except (TypeError, ValueError) as error:
                raise SpecError(f"options.{name}: {error}") from None
        elif default is not None:
            out[name] = default
    return out


def no_check(config: dict) -> None:
    """The default ``check``: accept every configuration (the jobs report bad ones)."""


@dataclass(frozen=True)
class ExperimentKind:
    """An experiment a sweep can run (see the module docstring for each field)."""

    name: str
    run: Callable[[dict, int], List[dict]]
    agents: Tuple[str, ...]
    metrics: Tuple[str, ...] = ("goals",)
    options: Dict[str, Tuple[Any, Callable]] = field(default_factory=dict)
    check: Callable[[dict], None] = no_check
    version: str = "1"   # part of every job's key: bump it when the rows of a job change
    description: str = ""
    blocks: Optional[Callable[[Mapping], int]] = None

    def resolve_options(self, given: Mapping) -> dict:
        """The options with their defaults filled in; SpecError names a bad one."""
        return _check_options(given, self.options)


KINDS: Dict[str, ExperimentKind] = {}


def register_kind(kind: ExperimentKind, replace: bool = False) -> ExperimentKind:
    """Add ``kind`` to the registry under ``kind.name`` (ValueError if taken, unless ``replace``)."""
    if not isinstance(kind, ExperimentKind):
        raise TypeError(f"expected an ExperimentKind, got {kind!r}")
    if kind.name in KINDS and not replace:
        raise ValueError(f"an experiment kind named {kind.name!r} is already registered")
    KINDS[kind.name] = kind
    return kind


def get_kind(name: str) -> ExperimentKind:
    """The registered kind ``name``, or the ExperimentKind at ``"module:attribute"``."""
    if ":" in name:
        module, _, attribute = name.partition(":")
        if not module or not attribute:
            raise ImportError(f"the experiment {name!r} names no module or no attribute; expected \"module:attribute\"")
        try:
            kind = getattr(importlib.import_module(module), attribute)
        except ImportError as error:
            raise ImportError(f"cannot import {module!r} for the experiment {name!r}: {error}") from None
        except AttributeError:
            raise AttributeError(f"module {module!r} has no attribute {attribute!r}") from None
        if not isinstance(kind, ExperimentKind):
            raise TypeError(f"{name!r} is not an ExperimentKind")
        return kind
    if name not in KINDS:
        raise KeyError(f"unknown experiment {name!r}; registered: {', '.join(sorted(KINDS))}, "
                       "or \"module:attribute\" naming an ExperimentKind")
    return KINDS[name]


# --------------------------------------------------------------------------------------------
# Option checks


def positive_number(value) -> float:
    """An option check: ``value`` as a float if it is a finite number > 0, else ValueError."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not (value > 0 and math.isfinite(value)):
        raise ValueError(f"expected a positive number, got {value!r}")
    return float(value)


def positive_int(value) -> int:
    """An option check: ``value`` if it is an int >= 1, else ValueError."""
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise ValueError(f"expected a positive integer, got {value!r}")
    return int(value)


def one_of(*choices):
    """An option check accepting only the given ``choices`` (ValueError otherwise)."""
    def check(value):
        if value not in choices:
            raise ValueError(f"expected one of {', '.join(map(repr, choices))}, got {value!r}")
        return value
    return check


def agent_options(config: Mapping) -> tuple:
    """A job config's agent parameters as sorted (name, value) pairs (an experiment's agent options)."""
    return tuple(sorted(dict(config["parameters"]).items()))
