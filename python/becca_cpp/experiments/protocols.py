"""The protocols of ``becca reach``: which targets the arm is given, in which order, for how long.

A protocol is a list of epochs ``(name, task, iterations at the paper's block of 1000)``; a
task is a name of :data:`TASKS`, a pair of targets (m, body frame) the world cycles through
(``ArmWorld.set_task`` takes any targets, so no task needs a change of the world). One agent
instance per seed lives through all epochs; at an epoch boundary only the world's task changes.

- ``paper`` (the default): the paper's A1 / B / A2 (Sec. II.D): 10,000 iterations of subtask A,
  5,000 of B, 5,000 of A.
- ``changes``: A1 (10 blocks), then B and three further pairs of targets, then A again (5 blocks
  each): five changes of the task, each to a pair the agent has not met (the last: back to A).
  The further pairs are subtask A moved 10 cm to the left (``L10``), 20 cm to the right
  (``R20``) and 5 cm nearer to the body (``N5``); all four targets of each lie inside the joint
  ranges (tests/python/experiments/test_ceiling.py). It asks whether a learner carries more over
  at each change, the paper's transfer claim taken past the one change the paper could test
  (issue 36).
"""

from __future__ import annotations

from typing import Dict, Tuple

__all__ = ["TASKS", "PROTOCOLS", "task_targets", "protocol_epochs", "protocol_names", "describe"]


def _shifted(targets, dx: float, dy: float):
    return tuple((round(x + dx, 6), round(y + dy, 6)) for x, y in targets)


# Subtasks A and B as the world defines them (bc.SUBTASK_A, bc.SUBTASK_B, docs/world.md).
_A = ((0.0, 0.15), (0.0, 0.45))
_B = ((0.10, 0.15), (0.10, 0.45))

TASKS: Dict[str, Tuple[Tuple[float, float], ...]] = {
    "A": _A,
    "B": _B,
    "L10": _shifted(_A, -0.10, 0.0),   # A, 10 cm to the left
    "R20": _shifted(_A, 0.20, 0.0),    # A, 20 cm to the right
    "N5": _shifted(_A, 0.0, -0.05),    # A, 5 cm nearer to the body
}

# (epoch name, task, iterations at the paper's block length of 1000)
PROTOCOLS: Dict[str, Tuple[Tuple[str, str, int], ...]] = {
    "paper": (("A1", "A", 10_000), ("B", "B", 5_000), ("A2", "A", 5_000)),
    "changes": (("A1", "A", 10_000), ("B", "B", 5_000), ("L10", "L10", 5_000), ("R20", "R20", 5_000),
                ("N5", "N5", 5_000), ("A2", "A", 5_000)),
}

_DESCRIPTIONS = {
    "paper": "the paper's A1 / B / A2 (10 + 5 + 5 blocks)",
    "changes": "A1, B, A 10 cm left, A 20 cm right, A 5 cm nearer, A again (10 + 5 x 5 blocks): five changes",
}


def task_targets(task: str):
    """The targets (m, body frame) of task ``task`` (a name of :data:`TASKS`)."""
    try:
        return TASKS[task]
    except (KeyError, TypeError):
        raise ValueError(f"unknown task {task!r}; choose from {', '.join(TASKS)}") from None


def protocol_epochs(name: str):
    """The epochs ``(name, task, iterations at block 1000)`` of protocol ``name``."""
    try:
        return PROTOCOLS[name]
    except (KeyError, TypeError):
        raise ValueError(f"unknown protocol {name!r}; choose from {', '.join(PROTOCOLS)}") from None


def protocol_names() -> Tuple[str, ...]:
    """The registered protocols, ``paper`` first."""
    return tuple(PROTOCOLS)


def describe() -> str:
    """"name = description; ..." for the CLI's help."""
    return "; ".join(f"{n} = {_DESCRIPTIONS[n]}" for n in PROTOCOLS)
