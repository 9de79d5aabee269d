"""A public suite of small worlds for the default agent (docs/results.md, "The worlds suite").

Every world here is a :class:`becca_cpp.World` with a ``goal_mask()`` (the bit that means "goal
reached", the only reward a learner is given) and an ``info["reached"]`` flag. The agents see
nothing else: no layout, no group names.

- :class:`Corridor`, :class:`GridWorld` (with options for a noisy sensor, random distractor
  bits, a delayed reward and a moving target) and :class:`TwoRooms` (the held-out world) are
  written here in plain Python; so is :class:`BareCorridor` (no reward bit, the goal the far
  cell's bit: the tests' and quick sweeps' corridor, not part of the suite);
- :func:`gym_world` wraps a Gymnasium task through :class:`becca_cpp.gym.GymWorld` and picks its
  goal bit (:class:`GoalBitWorld`);
- :class:`BitsOnlyArm` shows the agent only the bits of :class:`becca_cpp.ArmWorld`.

:data:`SUITE` lists the suite's worlds by name (fixed before any tuning) and :data:`HELD_OUT`
the one world nothing was tuned on; :func:`make` builds one by name.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Dict, Optional, Tuple, Union, cast

import numpy as np

from .._core import ArmWorld

__all__ = ["BareCorridor", "Corridor", "GridWorld", "TwoRooms", "GoalBitWorld", "BitsOnlyArm", "WorldCase",
           "SUITE", "HELD_OUT", "CASES", "make", "gym_world"]

_MOVES = ((-1, 0), (1, 0), (0, -1), (0, 1))  # up, down, left, right


def _checked_seed(seed) -> Optional[Union[int, np.integer]]:
    """``seed`` if it is None or an int >= 0, else ValueError naming it."""
    if seed is not None and (not isinstance(seed, (int, np.integer)) or isinstance(seed, bool) or seed < 0):
        raise ValueError(f"seed: expected an int >= 0 or None, got {seed!r}")
    return seed


class GridWorld:
    """A walled grid (``rows`` x ``cols``) walked with four moves; a 1-row grid is a corridor.

    State bits, in order: one-hot sensed cell (``rows * cols``), one-hot target cell (only with
    ``moving_target``), ``distractors`` random bits, the reward bit, and the command bits (one
    per move in ``moves``; the state holds the command that produced it).

    An episode starts at ``start``. Entering the target cell earns a reward; the reward bit is
    set ``delay`` steps later (0: in the state that enters the cell). With a fixed target the
    walker is put back at ``start`` on the step after the reward (an episode, the command of
    that step is not carried out); with ``moving_target`` it stays where it is and the target
    jumps to a random other cell.

    ``noise``: with this probability per step the sensed cell is a uniformly random cell
    instead of the true one (the reward is still given for the true cell).
    ``distractors``: bits that are each set with probability 1/2 every step, independent of
    everything.
    ``walls``: cells that cannot be entered (a move into one leaves the walker in place).
    """

    def __init__(self, rows: int = 5, cols: int = 5, start=(0, 0), target=None, noise: float = 0.0,
                 distractors: int = 0, delay: int = 0, moving_target: bool = False, walls=(),
                 seed: Optional[int] = None):
        for name, value in (("rows", rows), ("cols", cols), ("distractors", distractors), ("delay", delay)):
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
                raise ValueError(f"GridWorld: {name} must be an int, got {value!r}")
        if rows < 1 or cols < 2 and rows < 2:
            raise ValueError("GridWorld: needs at least two cells")
        if not 0.0 <= noise < 1.0:
            raise ValueError(f"noise: expected a probability in [0, 1), got {noise}")
        if distractors < 0 or delay < 0:
            raise ValueError("distractors and delay must be >= 0")
        self.rows, self.cols = int(rows), int(cols)
        self.n_cells = self.rows * self.cols
        self.start = tuple(start)
        self.target = tuple(target) if target is not None else (self.rows - 1, self.cols - 1)
        self.noise = float(noise)
        self.distractors = int(distractors)
        self.delay = int(delay)
        self.moving_target = bool(moving_target)
        self.walls = frozenset(tuple(w) for w in walls)
        for cell in (self.start, self.target):
            if not (0 <= cell[0] < self.rows and 0 <= cell[1] < self.cols) or cell in self.walls:
                raise ValueError(f"GridWorld: cell {cell} is outside the grid or a wall")
        # A 1-row grid has only left / right.
        self.moves = (2, 3) if self.rows == 1 else (0, 1, 2, 3)
        self._target_offset = self.n_cells
        self._distractor_offset = self._target_offset + (self.n_cells if self.moving_target else 0)
        self._reward_bit = self._distractor_offset + self.distractors
        self._command_offset = self._reward_bit + 1
        self.n_bits = self._command_offset + len(self.moves)
        self.command_mask = np.zeros(self.n_bits, dtype=bool)
        self.command_mask[self._command_offset:] = True
        self.command_mask.setflags(write=False)
        self.rng = np.random.default_rng(_checked_seed(seed))
        self._seed = seed
        self.position = self.start
        self.info: Dict = {}
        self._pending = -1           # steps until the earned reward shows (-1: none pending)
        self._restart = False        # the next step puts the walker back at start

    def goal_mask(self) -> np.ndarray:
        """The reward bit."""
        mask = np.zeros(self.n_bits, dtype=bool)
        mask[self._reward_bit] = True
        return mask

    def cell_mask(self, row: int, col: int) -> np.ndarray:
        """The sensed-cell bit of (row, col), as a goal mask (e.g. a novel goal)."""
        mask = np.zeros(self.n_bits, dtype=bool)
        mask[row * self.cols + col] = True
        return mask

    def _free_cells(self):
        return [(r, c) for r in range(self.rows) for c in range(self.cols) if (r, c) not in self.walls]

    def reset(self, seed: Optional[int] = None) -> np.ndarray:
        """Back to ``start`` (reseeding the noise, distractors and target if ``seed`` is given)."""
        if seed is not None:
            self.rng = np.random.default_rng(_checked_seed(seed))
        self.position = self.start
        self._pending = -1
        self._restart = False
        if self.moving_target:
            self._new_target()
        return self._state(np.zeros(self.n_bits, dtype=bool), False)

    def _new_target(self):
        cells = [c for c in self._free_cells() if c != self.position]
        self.target = cells[int(self.rng.integers(len(cells)))]

    def step(self, command) -> np.ndarray:
        """Carry out the move of the lowest set command bit (none: stay); return the new state."""
        command = np.asarray(command)
        if command.dtype != bool:  # 0/1 values only, as the engine takes them (NaN or 2 is no bit)
            if command.shape != (self.n_bits,) or not np.isin(command, (0, 1)).all():
                raise ValueError("GridWorld.step: expected a command of n_bits with values 0 and 1 only")
            command = command.astype(bool)
        if command.shape != (self.n_bits,) or (command & ~self.command_mask).any():
            raise ValueError("GridWorld.step: expected a command of n_bits with command bits only")
        if self._restart:
            self._restart = False
            self.position = self.start
            return self._state(np.zeros(self.n_bits, dtype=bool), False)
        row, col = self.position
        for i, move in enumerate(self.moves):
            if command[self._command_offset + i]:
                r = min(max(row + _MOVES[move][0], 0), self.rows - 1)
                c = min(max(col + _MOVES[move][1], 0), self.cols - 1)
                if (r, c) not in self.walls:
                    row, col = r, c
                break  # the lowest set command bit is the move
        self.position = (row, col)
        if self._pending < 0 and self.position == self.target:
            self._pending = self.delay
        reward = False
        if self._pending == 0:
            reward = True
            self._pending = -1
            if self.moving_target:
                self._new_target()
            else:
                self._restart = True
        elif self._pending > 0:
            self._pending -= 1
        return self._state(command, reward)

    def _state(self, command, reward: bool) -> np.ndarray:
        state = np.zeros(self.n_bits, dtype=bool)
        row, col = self.position
        if self.noise > 0.0 and self.rng.random() < self.noise:
            cells = self._free_cells()
            row, col = cells[int(self.rng.integers(len(cells)))]
        state[row * self.cols + col] = True
        if self.moving_target:
            state[self._target_offset + self.target[0] * self.cols + self.target[1]] = True
        if self.distractors:
            state[self._distractor_offset:self._reward_bit] = self.rng.random(self.distractors) < 0.5
        state[self._reward_bit] = reward
        state[self._command_offset:] = command[self._command_offset:]
        self.info = {"reached": bool(reward), "position": self.position}
        self.state = state
        return state.copy()


class Corridor(GridWorld):
    """A 1-D corridor of ``n_cells`` cells, from cell 0 to the far end (moves: left, right)."""

    def __init__(self, n_cells: int = 10, **kwargs):
        if isinstance(n_cells, bool) or not isinstance(n_cells, (int, np.integer)) or n_cells < 2:
            raise ValueError(f"Corridor: n_cells must be an int >= 2, got {n_cells!r}")
        super().__init__(rows=1, cols=n_cells, start=(0, 0), target=(0, n_cells - 1), **kwargs)


class BareCorridor:
    """A 1-D corridor with nothing but position and command bits: the corridor of the tests
    and of quick sweeps (``experiment = "corridor"``, :mod:`becca_cpp.experiments.corridor`).

    State bits: ``n_cells`` one-hot position bits, then two command bits (left, right) holding
    the command that produced the state. The goal is the last cell's bit (there is no reward
    bit, unlike :class:`Corridor`). One step after it is reached the walker is put back at
    cell 0, so the best policy reaches the goal once every ``n_cells`` steps.
    ``with_info=False`` drops ``info`` (a world without it, for the loop's tests)."""

    LEFT, RIGHT = 0, 1  # index into the two command bits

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
        """The far cell's bit."""
        mask = np.zeros(self.n_bits, dtype=bool)
        mask[self.n_cells - 1] = True
        return mask

    def cell_mask(self, cell):
        """The bit of ``cell`` alone."""
        mask = np.zeros(self.n_bits, dtype=bool)
        mask[cell] = True
        return mask

    def command(self, *moves):
        """The command of ``moves`` (LEFT, RIGHT; none: the no-op)."""
        command = np.zeros(self.n_bits, dtype=bool)
        for move in moves:
            command[self.n_cells + move] = True
        return command

    def state_at(self, cell, *moves):
        """The state at ``cell`` after the command of ``moves``."""
        return self.cell_mask(cell) | self.command(*moves)

    def reset(self, seed=None):
        """Back to cell 0 (``seed`` is accepted and unused: the corridor is deterministic)."""
        self.position = 0
        self._reached = False
        self.iteration = 0
        return self.state_at(0)

    def step(self, command):
        """Carry out ``command`` (right minus left, clipped to the corridor); the new state."""
        command = np.asarray(command, dtype=bool)
        if command.shape != (self.n_bits,) or (command & ~self.command_mask).any():
            raise ValueError(f"command: expected {self.n_bits} bits with only the two command bits set")
        if self._reached:
            self.position = 0  # the next "target" is presented: start over
        else:
            move = int(command[self.n_cells + self.RIGHT]) - int(command[self.n_cells + self.LEFT])
            self.position = min(max(self.position + move, 0), self.n_cells - 1)
        self._reached = self.position == self.n_cells - 1
        self.iteration += 1
        self._info = {"reached": self._reached, "position": self.position,
                      "xy": np.array([float(self.position), 0.0]), "label": "corridor"}
        state = self.cell_mask(self.position)
        state[self.n_cells:] = command[self.n_cells:]
        return state


class TwoRooms(GridWorld):
    """The held-out world: two 4 x 4 rooms side by side joined by a one-cell door, with a
    noisy sensor (5%) and two distractor bits; start in the top-left corner of the left room,
    goal in the bottom-right corner of the right room. Nothing is tuned on it."""

    def __init__(self, seed: Optional[int] = None):
        walls = [(r, 4) for r in range(4) if r != 2]
        super().__init__(rows=4, cols=9, start=(0, 0), target=(3, 8), noise=0.05, distractors=2,
                         walls=walls, seed=seed)


class GoalBitWorld:
    """A world with its goal bit chosen: everything of ``world`` plus ``goal_mask()`` returning
    ``goal`` and ``info["reached"]`` from ``success(info)``. The layout is not passed on."""

    def __init__(self, world, goal: np.ndarray, success: Callable[[dict], bool]):
        self._world = world
        self._goal = np.asarray(goal, dtype=bool).copy()
        self._success = success
        self.n_bits = int(world.n_bits)
        self.command_mask = np.asarray(world.command_mask, dtype=bool)
        self.info: Dict = {}

    def goal_mask(self) -> np.ndarray:
        """The chosen goal bit."""
        return self._goal.copy()

    def commands(self) -> np.ndarray:
        """The wrapped world's action set."""
        return self._world.commands()

    def reset(self, seed: Optional[int] = None) -> np.ndarray:
        """Reset the wrapped world."""
        state = self._world.reset(seed=seed)
        self.info = {"reached": False}
        return state

    def step(self, command) -> np.ndarray:
        """Step the wrapped world; ``info["reached"]`` from the success test."""
        state = self._world.step(command)
        info = self._world.info
        self.info = {"reached": bool(self._success(info))}
        return state

    def close(self) -> None:
        """Close the wrapped world (a Gymnasium environment)."""
        close = getattr(self._world, "close", None)
        if callable(close):
            close()


class _DiscreteTorque:
    """Pendulum's Box torque as a few discrete torques (a gymnasium ActionWrapper)."""

    @staticmethod
    def wrap(env, torques):
        import gymnasium
        from gymnasium import spaces

        class Wrapper(gymnasium.ActionWrapper):
            def __init__(self, inner):
                super().__init__(inner)
                self.action_space = spaces.Discrete(len(torques))

            def action(self, action):
                return np.array([torques[int(action)]], dtype=np.float32)

        return Wrapper(env)


def gym_world(env_id: str, seed: Optional[int] = None, make_kwargs=None, world_kwargs=None,
              goal: str = "positive", torques=None) -> GoalBitWorld:
    """A Gymnasium task as a suite world: GymWorld's bits, goal bit ``goal`` ("positive",
    "terminated", or "upright": Pendulum's top cos-angle bin)."""
    import gymnasium

    from ..gym import GymWorld

    env = gymnasium.make(env_id, **(make_kwargs or {}))
    if torques is not None:
        env = _DiscreteTorque.wrap(env, torques)
    world = GymWorld(env, seed=seed, **(world_kwargs or {}))
    if goal == "upright":
        # Observation (cos, sin, angular velocity), each in 10 bins: cos bin 9 is cos > 0.8,
        # within 37 degrees of upright.
        mask = np.zeros(world.n_bits, dtype=bool)
        mask[9] = True
        success = lambda info: (not info["reset"]) and float(info["observation"][0]) > 0.8  # noqa: E731
    else:
        mask = cast(np.ndarray, world.goal_mask(goal))  # a bit name: a mask, never None
        if goal == "terminated":
            success = lambda info: bool(info["terminated"])  # noqa: E731
        else:
            success = lambda info: (not info["reset"]) and info["reward"] > 0  # noqa: E731
    return GoalBitWorld(world, mask, success)


class BitsOnlyArm:
    """:class:`becca_cpp.ArmWorld` seen as bits only: ``n_bits``, ``command_mask``, ``reset``,
    ``step``, ``goal_mask`` and ``info["reached"]``; no ``layout()``, no group names, no
    ``commands()``. ``set_task`` is for the experiment (the protocol switches targets); the
    agent never calls it."""

    def __init__(self, seed: int = 0):
        self._world = ArmWorld(seed=seed)
        self.n_bits = int(self._world.n_bits)
        self.command_mask = np.asarray(self._world.command_mask, dtype=bool)
        self._goal = np.asarray(self._world.goal_mask(), dtype=bool)
        self.info: Dict = {}
        self.state: Optional[np.ndarray] = None

    def goal_mask(self) -> np.ndarray:
        """The arm's "hand within 4 cm of the target" bit, as a mask."""
        return self._goal.copy()

    def set_task(self, targets) -> None:
        """Change the targets (the experiment's side: the protocol's subtasks)."""
        self._world.set_task(targets)

    def reset(self, seed: Optional[int] = None) -> np.ndarray:
        """Reset the arm; return its state bits."""
        state = np.asarray(self._world.reset(seed=seed), dtype=bool)
        self.state = state
        self.info = {"reached": False}
        return state

    def step(self, command) -> np.ndarray:
        """One movement of the arm; return its state bits."""
        state = np.asarray(self._world.step(command), dtype=bool)
        self.state = state
        self.info = {"reached": bool(self._world.info["reached"])}
        return state


@dataclass(frozen=True)
class WorldCase:
    """One world of the suite: its name, how to make it (seed -> world) and its step budget."""

    name: str
    make: Callable[[Optional[int]], Any]
    budget: int
    what: str = ""
    kind: str = "grid"     # "grid" (own), "toy_text", "classic_control"


GRID_BUDGET = 10_000
CLASSIC_BUDGET = 30_000


def _cases() -> Tuple[WorldCase, ...]:
    b, c = GRID_BUDGET, CLASSIC_BUDGET
    return (
        WorldCase("corridor", lambda s: Corridor(10, seed=s), b, "10 cells, goal at the far end"),
        WorldCase("grid", lambda s: GridWorld(5, 5, seed=s), b, "5 x 5, corner to corner"),
        WorldCase("grid_noisy", lambda s: GridWorld(5, 5, noise=0.1, seed=s), b,
                  "5 x 5; the sensed cell is a random cell 10% of the time"),
        WorldCase("grid_distractors", lambda s: GridWorld(5, 5, distractors=6, seed=s), b,
                  "5 x 5 plus 6 bits that are random every step"),
        WorldCase("grid_delayed", lambda s: GridWorld(5, 5, delay=3, seed=s), b,
                  "5 x 5; the reward bit shows 3 steps after the goal cell is entered"),
        WorldCase("grid_moving", lambda s: GridWorld(4, 4, moving_target=True, seed=s), b,
                  "4 x 4; the target (sensed) jumps to a random cell when reached"),
        WorldCase("frozenlake", lambda s: gym_world("FrozenLake-v1", s, {"is_slippery": False}), b,
                  "FrozenLake 4x4, deterministic", "toy_text"),
        WorldCase("frozenlake_slippery", lambda s: gym_world("FrozenLake-v1", s, {"is_slippery": True}), b,
                  "FrozenLake 4x4, slippery", "toy_text"),
        WorldCase("frozenlake8", lambda s: gym_world("FrozenLake-v1", s, {"map_name": "8x8", "is_slippery": False}),
                  b, "FrozenLake 8x8, deterministic", "toy_text"),
        WorldCase("cliffwalking", lambda s: gym_world("CliffWalking-v1", s, goal="terminated"), b,
                  "CliffWalking (goal: the episode's end at the goal cell)", "toy_text"),
        WorldCase("taxi", lambda s: gym_world("Taxi-v4", s), b, "Taxi (goal: a correct drop-off)", "toy_text"),
        WorldCase("mountaincar", lambda s: gym_world("MountainCar-v0", s, goal="terminated"), c,
                  "MountainCar-v0, 10 x 10 bins (goal: the flag)", "classic_control"),
        WorldCase("acrobot", lambda s: gym_world("Acrobot-v1", s, goal="terminated"), c,
                  "Acrobot-v1, 10 bins per dimension (goal: the tip above the line)", "classic_control"),
        WorldCase("pendulum", lambda s: gym_world("Pendulum-v1", s, goal="upright", torques=(-2.0, 0.0, 2.0)), c,
                  "Pendulum-v1, torques -2/0/+2, 10 bins per dimension (goal: cos angle > 0.8)",
                  "classic_control"),
        WorldCase("two_rooms", lambda s: TwoRooms(seed=s), b,
                  "held out: two 4 x 4 rooms and a door, 5% sensor noise, 2 distractor bits"),
    )


CASES: Dict[str, WorldCase] = {case.name: case for case in _cases()}
#: The public suite, fixed before tuning (docs/results.md).
SUITE = tuple(name for name in CASES if name != "two_rooms")
#: The held-out world: reported apart, never tuned on.
HELD_OUT = ("two_rooms",)


def make(name: str, seed: Optional[int] = None):
    """The suite world ``name`` for world seed ``seed``."""
    if name not in CASES:
        raise ValueError(f"unknown world {name!r}; choose from {', '.join(CASES)}")
    return CASES[name].make(seed)
