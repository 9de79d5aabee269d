"""Action sets: the commands an agent may issue.

A command is a bool array of a world's ``n_bits`` in which only command bits (bits where the
world's ``command_mask`` is True) may be set. An action set is a 2-D bool array with one
command per row. The Planner explores by picking a row at random, and the baselines choose
among the same rows, so every agent compared in an experiment acts from the same menu.
"""

from __future__ import annotations

import numpy as np

__all__ = ["single_bit_commands", "as_command_mask", "as_commands"]


def as_command_mask(command_mask, n_bits=None) -> np.ndarray:
    """Validate a command mask and return it as a 1-D bool array (a fresh copy).

    ``command_mask`` must be 1-D, hold only 0/1 (or False/True), have at least one bit set,
    and, when ``n_bits`` is given, have that length. Anything else raises ValueError.
    """
    mask = np.asarray(command_mask)
    if mask.ndim != 1:
        raise ValueError(f"command_mask: expected a 1-D array, got shape {mask.shape}")
    if n_bits is not None and mask.shape[0] != n_bits:
        raise ValueError(f"command_mask: expected length {n_bits}, got {mask.shape[0]}")
    if mask.dtype != bool:
        if mask.dtype.kind not in "iuf" or not np.isin(mask, (0, 1)).all():
            raise ValueError("command_mask: entries must be 0/1 or bool")
    mask = mask.astype(bool, copy=True)
    if not mask.any():
        raise ValueError("command_mask: at least one bit must be a command bit")
    return mask


def single_bit_commands(command_mask) -> np.ndarray:
    """The default action set: the no-op, then one command per command bit.

    Returns a ``(1 + n_command_bits, n_bits)`` bool array. Row 0 has no bit set (do nothing);
    row ``i + 1`` sets only the ``i``-th command bit in ascending bit order. For the arm world
    (16 command bits, Table I of the paper) that is 17 commands: rest, or move one joint's
    equilibrium one step in one direction by one of the four step sizes.

    Raises ValueError if ``command_mask`` is not a 1-D 0/1 array with at least one bit set.
    """
    mask = as_command_mask(command_mask)
    bits = np.flatnonzero(mask)
    commands = np.zeros((1 + bits.size, mask.size), dtype=bool)
    commands[np.arange(1, bits.size + 1), bits] = True
    return commands


def as_commands(commands, command_mask) -> np.ndarray:
    """Validate an action set against a command mask; return it as a read-only bool array.

    ``commands`` must be 2-D ``(n_commands, n_bits)`` with at least one row, hold only 0/1,
    and set no bit outside ``command_mask``. Duplicate rows are allowed (they make that
    command more likely under uniform exploration). Anything else raises ValueError.
    """
    mask = as_command_mask(command_mask)
    arr = np.asarray(commands)
    if arr.ndim != 2 or arr.shape[0] < 1 or arr.shape[1] != mask.size:
        raise ValueError(f"commands: expected a 2-D array of shape (n_commands >= 1, {mask.size}), "
                         f"got shape {arr.shape}")
    if arr.dtype != bool:
        if arr.dtype.kind not in "iuf" or not np.isin(arr, (0, 1)).all():
            raise ValueError("commands: entries must be 0/1 or bool")
    arr = arr.astype(bool, copy=True)
    outside = arr & ~mask
    if outside.any():
        row, bit = np.argwhere(outside)[0]
        raise ValueError(f"commands: row {row} sets bit {bit}, which is not a command bit")
    arr.setflags(write=False)
    return arr
