"""What the baselines share: their action set (the same commands as the S-Learning Planner's)."""

from __future__ import annotations

from typing import Optional

import numpy as np

from ..commands import single_bit_commands


def _command_set(command_mask: np.ndarray, commands: Optional[np.ndarray]) -> np.ndarray:
    """The action set: the given commands, or the shared default (no-op + one per command bit)."""
    command_mask = np.asarray(command_mask, dtype=bool)
    if commands is None:
        commands = single_bit_commands(command_mask)
    commands = np.asarray(commands, dtype=bool)
    if commands.ndim != 2 or commands.shape[1] != command_mask.shape[0] or commands.shape[0] < 1:
        raise ValueError(
            f"commands: expected a (n_commands, {command_mask.shape[0]}) array, got shape {commands.shape}")
    if np.any(commands & ~command_mask):
        raise ValueError("commands: every command may set command bits only (see command_mask)")
    return commands
