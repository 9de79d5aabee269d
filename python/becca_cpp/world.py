"""The World: the system BECCA learns to control (the paper's "World", Fig. 1).

The only thing a World gives the rest of BECCA is its sensed state, a vector of bits
(paper, II-A: "the only information it provides back to the rest of BECCA is through its
sensors"). Some of those bits are command bits: a World reports the command that produced a
state in that state's command bits, so the sequences the engine learns carry the actions.

``bc.ArmWorld`` (C++) implements this protocol; any Python object with the same members does
too (see docs/agent.md for a small example).
"""

from __future__ import annotations

from typing import Any, Optional, Protocol, runtime_checkable

import numpy as np

__all__ = ["World", "check_world"]


@runtime_checkable
class World(Protocol):
    """What the Agent and :func:`becca_cpp.run` need from a world.

    Attributes
    ----------
    n_bits : int
        Length of every state (1..1024, the engine's limit).
    command_mask : numpy.ndarray of bool, shape (n_bits,)
        True on the command bits. A command may set only these bits, and every state returned
        by :meth:`step` has in them the command that produced it.

    Optional members (not part of the protocol check, used when present):

    - ``info``: a dict describing the last step (numbers and small arrays), for logging only;
      the agent never reads it. ``info["reached"]`` (bool), if present, is what
      :func:`becca_cpp.run` records as "goal reached".
    - ``commands()``: the world's own action set, a ``(n_commands, n_bits)`` bool array;
      without it the agent uses :func:`becca_cpp.single_bit_commands`.
    - ``goal_mask()``: a bool mask of the bits that mean "goal reached";
      :meth:`becca_cpp.Agent.for_world` uses it as the default goal.
    - ``state``: the current state, used by ``run(..., reset=False)`` to continue.
    """

    n_bits: int
    command_mask: np.ndarray

    def reset(self, seed: Optional[int] = None) -> np.ndarray:
        """Start a new episode (reseeding if ``seed`` is given); return the first state."""
        ...

    def step(self, command: np.ndarray) -> np.ndarray:
        """Carry out ``command`` (bool array of n_bits); return the state it leads to."""
        ...


def check_world(world: Any) -> None:
    """Raise ValueError unless ``world`` looks like a :class:`World`.

    Checks the members exist, ``n_bits`` is a positive int and ``command_mask`` is a 1-D
    array of that length with at least one bit set. Cheap; called once by ``run`` and
    ``Agent.for_world``, never per step.
    """
    missing = [name for name in ("n_bits", "command_mask", "reset", "step") if not hasattr(world, name)]
    if missing:
        raise ValueError(f"world: {type(world).__name__} lacks {', '.join(missing)} "
                         "(a World needs n_bits, command_mask, reset(seed=None) and step(command))")
    n_bits = world.n_bits
    if not isinstance(n_bits, (int, np.integer)) or isinstance(n_bits, bool) or n_bits < 1:
        raise ValueError(f"world.n_bits: expected a positive int, got {n_bits!r}")
    mask = np.asarray(world.command_mask)
    if mask.shape != (n_bits,):
        raise ValueError(f"world.command_mask: expected shape ({n_bits},), got {mask.shape}")
    if not mask.astype(bool).any():
        raise ValueError("world.command_mask: at least one bit must be a command bit")
    if not callable(world.reset) or not callable(world.step):
        raise ValueError("world: reset and step must be methods")
