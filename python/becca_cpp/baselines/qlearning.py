"""Tabular Q-learning on the bit state: the paper's contrast (a static TD learner)."""

from __future__ import annotations

from typing import Optional

import numpy as np

from ..planner import ExplorationSchedule
from ._actions import _command_set

__all__ = ["QLearningAgent"]


def _as_schedule(epsilon):
    """An exploration schedule (step -> probability) from a schedule, a number or None."""
    if epsilon is None:
        # The S-Learning Planner's default schedule, so both learners explore alike.
        return ExplorationSchedule()
    if isinstance(epsilon, (int, float)) and not isinstance(epsilon, bool):
        return ExplorationSchedule.constant(float(epsilon))
    if callable(epsilon):
        return epsilon
    raise ValueError(f"epsilon: expected an ExplorationSchedule, a probability or a callable "
                     f"step -> probability, got {epsilon!r}")


def _goal_test(goal):
    """A function state -> bool from a bc.Goal (anything with .satisfied) or a bit mask."""
    if hasattr(goal, "satisfied"):
        return goal.satisfied
    mask = np.asarray(goal, dtype=bool)
    if mask.ndim != 1 or not mask.any():
        raise ValueError("goal: expected an object with .satisfied(state) or a 1-D mask with a bit set")
    return lambda state: bool(np.all(np.asarray(state, dtype=bool)[mask]))


class QLearningAgent:
    """Tabular Q-learning (Watkins) on the bit state, epsilon-greedy, reward 1 at the goal.

    The table maps the packed bytes of the state (optionally without its command bits) to one
    value per command. Each step the agent receives the state produced by its last command:

        r = 1 if the goal is satisfied in the new state, else 0
        Q(s, a) += alpha * (r + gamma * max_a' Q(s', a') * [not goal] - Q(s, a))

    A goal state ends the episode for bootstrapping (the world then shows the next target), so
    values are discounted distances to any goal. Ties among the greedy commands are broken at
    random, so an untrained agent babbles like :class:`RandomAgent`. The table is kept across
    tasks: when subtask A switches to B, the entries visited in A describe wrong targets' states
    and the agent has to learn B's states from scratch (the state bits differ: target position
    and the arm's angles near the new targets), which is the contrast the paper draws.

    Exploration: with probability ``epsilon(step)`` a random command, else the greedy one.
    ``epsilon`` defaults to the S-Learning Planner's :class:`ExplorationSchedule` (0.3 falling
    to 0.05 with a half-life of 2000 steps); on top of it, a state never seen (or seen without
    any reward behind it) has all values tied at 0 and so gets a random command -- the same
    "explore when nothing is known" rule the Planner follows. ``step`` counts the agent's whole
    life, not reset between tasks (the agent is not told the task changed).
    """

    def __init__(self, n_bits: int, command_mask: np.ndarray, goal, seed: Optional[int] = None,
                 alpha: float = 0.5, gamma: float = 0.9, epsilon=None,
                 include_command_bits: bool = False, commands: Optional[np.ndarray] = None,
                 key_bits: Optional[np.ndarray] = None):
        # alpha 0.5: the arm's transitions are nearly deterministic given the bit state, so a
        # large step size learns fast without much averaging. gamma 0.9 per iteration: a reach
        # takes a handful of iterations, so a goal 10 steps away still carries 0.35 of its value.
        # On the arm's full state neither matters much (docs/results.md: alpha 1.0 or gamma 0.97
        # gave the same counts): almost every state is new, so values rarely get used.
        # include_command_bits False: the previous command's bits add little that the angle and
        # velocity bits do not already say, and multiply the number of states.
        # key_bits (overrides include_command_bits): key the table on these bits only, e.g. a
        # hand-picked coarse state (becca reach's "qcoarse" baseline).
        if not 0.0 < alpha <= 1.0:
            raise ValueError(f"alpha must be in (0, 1], got {alpha}")
        if not 0.0 <= gamma < 1.0:
            raise ValueError(f"gamma must be in [0, 1), got {gamma}")
        self.n_bits = int(n_bits)
        command_mask = np.asarray(command_mask, dtype=bool)
        if command_mask.shape != (self.n_bits,):
            raise ValueError(f"command_mask: expected shape ({self.n_bits},), got {command_mask.shape}")
        self.commands = _command_set(command_mask, commands)
        self.goal = goal  # the property below: also sets the reward test
        self.alpha = float(alpha)
        self.gamma = float(gamma)
        self.epsilon = _as_schedule(epsilon)
        self.include_command_bits = bool(include_command_bits)
        if key_bits is None:
            key_bits = np.ones(self.n_bits, bool) if include_command_bits else ~command_mask
        key_bits = np.asarray(key_bits, dtype=bool)
        if key_bits.shape != (self.n_bits,) or not key_bits.any():
            raise ValueError(f"key_bits: expected a bool mask of {self.n_bits} bits with a bit set")
        self._key_bits = key_bits
        self.rng = np.random.default_rng(seed)
        self.table: dict[bytes, np.ndarray] = {}
        self.steps = 0
        self._last_key: Optional[bytes] = None
        self._last_action: Optional[int] = None

    @property
    def goal(self):
        """The goal (a bc.Goal or a bit mask) whose satisfaction is the reward; assigning a
        new one switches the reward at once (the table is kept)."""
        return self._goal

    @goal.setter
    def goal(self, goal) -> None:
        satisfied = _goal_test(goal)
        self._goal, self._satisfied = goal, satisfied

    @property
    def exploration(self):
        """The exploration schedule (step -> probability of a random command), ``epsilon``
        under the name the S-Learning Planner uses; assign a schedule, a probability or a
        callable."""
        return self.epsilon

    @exploration.setter
    def exploration(self, schedule) -> None:
        self.epsilon = _as_schedule(schedule)

    def key(self, state: np.ndarray) -> bytes:
        """The table key of a state: its (non-command) bits, packed."""
        return np.packbits(np.asarray(state, dtype=bool)[self._key_bits]).tobytes()

    def values(self, state: np.ndarray) -> np.ndarray:
        """The action values of a state (zeros for a state never seen; not stored)."""
        return self.table.get(self.key(state), np.zeros(len(self.commands)))

    def _row(self, key: bytes) -> np.ndarray:
        row = self.table.get(key)
        if row is None:
            row = self.table[key] = np.zeros(len(self.commands))
        return row

    def update(self, key: bytes, action: int, reward: float, next_key: Optional[bytes]) -> None:
        """One Q-learning backup; ``next_key`` None means the episode ended (goal reached)."""
        future = 0.0
        if next_key is not None:
            next_row = self.table.get(next_key)
            if next_row is not None:
                future = float(next_row.max())
        row = self._row(key)
        row[action] += self.alpha * (reward + self.gamma * future - row[action])

    def step(self, state: np.ndarray) -> np.ndarray:
        """Learn from the transition into ``state`` (reward 1 if it satisfies the goal); return
        an epsilon-greedy command for it."""
        key = self.key(state)
        reached = bool(self._satisfied(state))
        if self._last_key is not None and self._last_action is not None:  # (set together)
            self.update(self._last_key, self._last_action, 1.0 if reached else 0.0,
                        None if reached else key)
        if self.rng.random() < self.epsilon(self.steps):
            action = int(self.rng.integers(len(self.commands)))
        else:
            row = self.table.get(key)
            if row is None:
                action = int(self.rng.integers(len(self.commands)))
            else:
                best = np.flatnonzero(row == row.max())
                action = int(best[self.rng.integers(len(best))])
        self._last_key, self._last_action = key, action
        self.steps += 1
        return self.commands[action].copy()

    def reset(self) -> None:
        """Forget the pending transition (between episodes); the table is kept."""
        self._last_key = None
        self._last_action = None
