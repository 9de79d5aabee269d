"""A small pure-Python World for the chain-planning tests: a walled square grid.

State bits: ``size * size`` one-hot cell bits (row-major), then four command bits (up, down,
left, right) holding the command that produced the state. A move into a wall leaves the walker
where it is. Unlike the corridor (tests/python/helpers/corridor.py) nothing is reset when a goal is
reached: any cell can be made a goal, including cells never rewarded before, which is what
chained plans are for.
"""

import numpy as np

UP, DOWN, LEFT, RIGHT = 0, 1, 2, 3
_MOVES = {UP: (-1, 0), DOWN: (1, 0), LEFT: (0, -1), RIGHT: (0, 1)}


class Grid:
    def __init__(self, size=5, start=(0, 0)):
        self.size = size
        self.n_cells = size * size
        self.n_bits = self.n_cells + 4
        self.command_mask = np.zeros(self.n_bits, dtype=bool)
        self.command_mask[self.n_cells:] = True
        self.start = tuple(start)
        self.position = self.start
        self.info = {}

    def cell_mask(self, row, col):
        mask = np.zeros(self.n_bits, dtype=bool)
        mask[row * self.size + col] = True
        return mask

    def goal_mask(self):
        return self.cell_mask(self.size - 1, self.size - 1)

    def reset(self, seed=None):
        self.position = self.start
        return self.cell_mask(*self.position)

    def step(self, command):
        command = np.asarray(command, dtype=bool)
        assert command.shape == (self.n_bits,) and not (command & ~self.command_mask).any()
        row, col = self.position
        for move, (d_row, d_col) in _MOVES.items():
            if command[self.n_cells + move]:
                row = min(max(row + d_row, 0), self.size - 1)
                col = min(max(col + d_col, 0), self.size - 1)
        self.position = (row, col)
        self.info = {"position": row * self.size + col}
        state = self.cell_mask(row, col)
        state[self.n_cells:] = command[self.n_cells:]
        return state
