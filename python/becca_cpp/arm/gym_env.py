"""The paper's reaching task as a Gymnasium environment (id ``becca_cpp/ArmReach-v0``).

The observation is exactly what the S-Learning Agent sees: the 246 bits of the arm's state
(Table I of the paper), command bits included (they hold the command that produced the state,
as for the Agent: a Markov observation needs the last command too, because the arm is still
moving at the end of a movement). The action is one of the 17 commands of
:func:`becca_cpp.single_bit_commands` (rest, or one command bit), the action set every agent
of ``becca reach`` chooses from. Reward 1.0 on the step whose movement ends with the hand
within 4 cm of the target, else 0.0. The task is continuing (paper, II-D: a new target appears
after each reach), so the environment never terminates; the registered id truncates episodes
after 200 steps.
"""

from __future__ import annotations

from typing import Any, Dict, Optional, Sequence, Tuple, Union

import gymnasium
import numpy as np
from gymnasium import spaces

from .._core import SUBTASK_A, SUBTASK_B, ArmWorld
from .._optional import lab_import
from ..commands import single_bit_commands

__all__ = ["ArmReachEnv", "TASKS"]

#: Named tasks: the paper's subtasks (targets in metres, body frame; docs/world.md).
TASKS = {"A": SUBTASK_A, "B": SUBTASK_B}

Task = Union[str, Sequence[Sequence[float]]]


def _targets(task: Task) -> Tuple[Tuple[float, float], ...]:
    """The target list of a task name ("A", "B") or of a list of (x, y) pairs (m)."""
    if isinstance(task, str):
        if task not in TASKS:
            raise ValueError(f"task: unknown name {task!r}; use 'A', 'B' or a list of (x, y) targets in m")
        return tuple(TASKS[task])
    targets = np.asarray(task, dtype=float)
    if targets.ndim != 2 or targets.shape[1] != 2 or targets.shape[0] < 1:
        raise ValueError(f"task: expected 'A', 'B' or a list of (x, y) targets in m, got {task!r}")
    return tuple((float(x), float(y)) for x, y in targets)


class ArmReachEnv(gymnasium.Env):
    """The reaching arm (bc.ArmWorld) as a Gymnasium environment.

    Parameters
    ----------
    task : "A", "B" or a list of (x, y) targets in m, default "A"
        The paper's subtask A (targets (0, 0.15) and (0, 0.45)), subtask B ((0.10, 0.15) and
        (0.10, 0.45)), or your own targets, visited in turn. Change it at any step with
        :meth:`set_task`, or at reset with ``options={"task": ...}``.
    max_episode_steps : int or None, default None
        Truncate an episode after this many steps. None (the default) is the paper's
        continuing task; the registered ``becca_cpp/ArmReach-v0`` adds a 200-step TimeLimit.
    render_mode : None or "rgb_array", default None
        "rgb_array": :meth:`render` returns the arm seen from above (as the paper's Fig. 2,
        drawn by :mod:`becca_cpp.arm.drawing`) as an (H, W, 3) uint8 image.
    **world_params
        Passed to :class:`becca_cpp.ArmWorld` (``params=`` an ArmParams, or any ArmParams
        field by name; docs/world.md).

    Spaces
    ------
    observation_space : MultiBinary(246), int8
        The arm's state, Table I order (``env.unwrapped.world.layout()`` names the groups).
    action_space : Discrete(17)
        Row ``action`` of :attr:`commands` (= ``bc.single_bit_commands(world.command_mask)``):
        0 rests, 1..16 set one command bit.

    ``step`` returns reward 1.0 when ``info["reached"]``, ``terminated`` always False, and
    ``info`` = ``world.info`` (hand, target, distance, ... of that movement) plus
    ``"target_reached"`` (the same bool as ``"reached"``).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 2.5}  # one movement = 0.4 s (ArmParams)

    def __init__(self, task: Task = "A", max_episode_steps: Optional[int] = None,
                 render_mode: Optional[str] = None, **world_params: Any):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode: expected None or 'rgb_array', got {render_mode!r}")
        if max_episode_steps is not None and (not isinstance(max_episode_steps, (int, np.integer))
                                              or isinstance(max_episode_steps, bool) or max_episode_steps < 1):
            raise ValueError(f"max_episode_steps: expected a positive int or None, got {max_episode_steps!r}")
        self.render_mode = render_mode
        self.max_episode_steps = None if max_episode_steps is None else int(max_episode_steps)
        self.world = ArmWorld(seed=0, **world_params)
        self._task = _targets(task)
        self.world.set_task(self._task)
        self.commands = single_bit_commands(self.world.command_mask)
        self.commands.setflags(write=False)
        self.observation_space = spaces.MultiBinary(int(self.world.n_bits))
        self.action_space = spaces.Discrete(self.commands.shape[0])
        self._steps = 0
        self._started = False

    @property
    def task(self) -> Tuple[Tuple[float, float], ...]:
        """The current task's targets ((x, y) in m)."""
        return self._task

    def set_task(self, task: Task) -> None:
        """Switch the task ("A", "B" or a list of (x, y) targets in m) now, between two steps.

        The world starts at the new task's first target; the arm stays where it is (as in the
        paper, where subtask B follows A without a reset).
        """
        self._task = _targets(task)
        self.world.set_task(self._task)

    def reset(self, *, seed: Optional[int] = None,
              options: Optional[Dict[str, Any]] = None) -> Tuple[np.ndarray, Dict[str, Any]]:
        """New initial posture and the task's first target; returns (observation, info).

        ``seed`` seeds the environment (``self.np_random``), from which the world's posture
        draw is taken, so ``reset(seed=s)`` followed by resets without a seed is
        reproducible. ``options={"task": ...}`` switches the task first.
        """
        super().reset(seed=seed)
        if options and "task" in options:
            self._task = _targets(options["task"])
        self.world.set_task(self._task)
        state = self.world.reset(seed=int(self.np_random.integers(0, 2**63 - 1)))
        self._steps = 0
        self._started = True
        return self._observation(state), self._info(reached=False)

    def step(self, action) -> Tuple[np.ndarray, float, bool, bool, Dict[str, Any]]:
        """One movement with command ``action`` (0..16); returns the Gymnasium 5-tuple."""
        if not self._started:
            raise RuntimeError("ArmReachEnv: call reset() before step()")
        if not self.action_space.contains(action):
            raise ValueError(f"action: expected an int in 0..{self.commands.shape[0] - 1}, got {action!r}")
        state = self.world.step(self.commands[int(action)])
        self._steps += 1
        info = self._info()
        reward = 1.0 if info["reached"] else 0.0
        truncated = self.max_episode_steps is not None and self._steps >= self.max_episode_steps
        return self._observation(state), reward, False, truncated, info

    def render(self) -> Optional[np.ndarray]:
        """The arm and the current target from above as an (H, W, 3) uint8 image ("rgb_array")."""
        if self.render_mode is None:
            gymnasium.logger.warn("ArmReachEnv.render() called without a render_mode; "
                                  "make the environment with render_mode='rgb_array'")
            return None
        FigureCanvasAgg = lab_import("matplotlib.backends.backend_agg", "ArmReachEnv.render").FigureCanvasAgg
        from matplotlib.figure import Figure

        from .drawing import draw_arm

        # 4 x 4.4 in at 80 dpi: a 320 x 352 image, enough to see the arm and the 4 cm circle.
        figure = Figure(figsize=(4.0, 4.4), dpi=80)
        canvas = FigureCanvasAgg(figure)
        target = self.world.info["target"] if self._started else self._task[0]
        draw_arm(self.world, target=target, ax=figure.add_subplot())
        figure.tight_layout()
        canvas.draw()
        return np.asarray(canvas.buffer_rgba())[:, :, :3].copy()

    def _observation(self, state: np.ndarray) -> np.ndarray:
        return np.asarray(state, dtype=np.int8)

    def _info(self, reached: Optional[bool] = None) -> Dict[str, Any]:
        info = dict(self.world.info)
        if reached is not None:  # after reset: no movement has been judged yet
            info["reached"] = reached
        info["target_reached"] = bool(info["reached"])
        return info
