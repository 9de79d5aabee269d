"""A 1-D corridor World for quick sweeps (``experiment = "corridor"``, docs/sweeps.md).

Kept in the package so that worker processes and Ray workers can import it; the Agent,
Planner and loop tests use it too (tests/python/corridor.py). State bits: ``n_cells`` one-hot position bits, then
two command bits (left, right) holding the command that produced the state. The goal is the
last cell. One step after it is reached the walker is put back at cell 0, so the best policy
reaches the goal once every ``n_cells`` steps.
"""

from __future__ import annotations

import numpy as np

LEFT, RIGHT = 0, 1  # index into the two command bits


class Corridor:
    """The corridor World (see the module docstring). ``with_info=False`` drops ``info``."""

    def __init__(self, n_cells=5, with_info=True):
        self.n_cells = n_cells
        self.n_bits = n_cells + 2
        self.command_mask = np.zeros(self.n_bits, dtype=bool)
        self.command_mask[n_cells:] = True
        self.position = 0
        self._reached = False
        self.iteration = 0
        self.with_info = with_info
        self._info = {}

    def __getattr__(self, name):
        # ``info`` exists only with with_info=True, so run() sees a world without info.
        if name == "info" and self.__dict__.get("with_info"):
            return self._info
        raise AttributeError(name)

    def goal_mask(self):
        mask = np.zeros(self.n_bits, dtype=bool)
        mask[self.n_cells - 1] = True
        return mask

    def cell_mask(self, cell):
        mask = np.zeros(self.n_bits, dtype=bool)
        mask[cell] = True
        return mask

    def command(self, *moves):
        command = np.zeros(self.n_bits, dtype=bool)
        for move in moves:
            command[self.n_cells + move] = True
        return command

    def state_at(self, cell, *moves):
        return self.cell_mask(cell) | self.command(*moves)

    def reset(self, seed=None):
        self.position = 0
        self._reached = False
        self.iteration = 0
        return self.state_at(0)

    def step(self, command):
        command = np.asarray(command, dtype=bool)
        if command.shape != (self.n_bits,) or (command & ~self.command_mask).any():
            raise ValueError(f"command: expected {self.n_bits} bits with only the two command bits set")
        if self._reached:
            self.position = 0  # the next "target" is presented: start over
        else:
            move = int(command[self.n_cells + RIGHT]) - int(command[self.n_cells + LEFT])
            self.position = min(max(self.position + move, 0), self.n_cells - 1)
        self._reached = self.position == self.n_cells - 1
        self.iteration += 1
        self._info = {"reached": self._reached, "position": self.position,
                      "xy": np.array([float(self.position), 0.0]), "label": "corridor"}
        state = self.cell_mask(self.position)
        state[self.n_cells:] = command[self.n_cells:]
        return state
