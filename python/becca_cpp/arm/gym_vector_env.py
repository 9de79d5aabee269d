"""Many reaching arms as one Gymnasium vector environment (``becca_cpp/ArmReach-v0`` vectorised).

:class:`ArmReachVectorEnv` is a :class:`gymnasium.vector.VectorEnv` of ``num_envs`` independent
arms stepped in one C++ call (:class:`becca_cpp.ArmBatch`): arm i behaves exactly as an
:class:`~becca_cpp.gym.ArmReachEnv` would (same observation, action, reward and info), but a
step of all arms costs one Python call instead of ``num_envs``. ``gymnasium.make_vec(
"becca_cpp/ArmReach-v0", num_envs=n, vectorization_mode="vector_entry_point")`` builds it.

:func:`sb3_vec_env` adapts it to stable-baselines3's ``VecEnv`` interface (SB3 has its own vector
API and does not take a Gymnasium ``VectorEnv``); :mod:`becca_cpp.experiments.deep_rl` trains its
DQN and PPO baselines through it.
"""

from __future__ import annotations

import time
from typing import Any, Dict, List, Optional, Sequence

import gymnasium
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode
from gymnasium.vector.utils import batch_space

from .._core import ArmBatch
from ..commands import single_bit_commands
from .gym_env import Task, _targets

__all__ = ["ArmReachVectorEnv", "sb3_vec_env"]

_INFO_KEYS = ("hand", "elbow", "joint_angles", "joint_velocities", "equilibrium", "target",
              "target_index", "reached", "distance", "iteration")


MAX_ENVS = 65_536  # arms in one vector env (each holds a world; a typo of 10**9 must not exhaust memory)


class ArmReachVectorEnv(gymnasium.vector.VectorEnv):
    """``num_envs`` reaching arms (bc.ArmBatch) as a Gymnasium vector environment.

    Parameters
    ----------
    num_envs : int
        Number of arms (1 to 65,536). Each has its own posture, target and episode.
    task : "A", "B" or a list of (x, y) targets in m, default "A"
        As for :class:`~becca_cpp.gym.ArmReachEnv`; the same task for every arm
        (:meth:`set_task` changes it, for all arms or one).
    max_episode_steps : int or None, default None
        Truncate each arm's episode after this many steps (None: the paper's continuing task).
        A truncated arm is reset in the same step (Gymnasium's ``SAME_STEP`` autoreset): the
        returned observation is its new first one, and ``infos["final_obs"]`` /
        ``infos["final_info"]`` hold the last ones (masks ``"_final_obs"``, ``"_final_info"``);
        its row of ``infos`` is then its reset info, as in Gymnasium's own vector envs.
    **world_params
        Passed to :class:`becca_cpp.ArmBatch` (``params=`` an ArmParams, or ArmParams fields).

    Spaces: ``single_observation_space`` MultiBinary(246) (int8), ``single_action_space``
    Discrete(17) (the rows of :attr:`commands`); the batched ``observation_space`` and
    ``action_space`` follow ``gymnasium.vector.utils.batch_space``. ``step`` returns rewards 1.0
    where ``infos["reached"]``, terminations always False, and ``infos``: one array per
    :attr:`becca_cpp.ArmWorld.info` key with one row per arm, plus ``"target_reached"``.
    """

    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP, "render_modes": []}

    def __init__(self, num_envs: int, task: Task = "A", max_episode_steps: Optional[int] = None,
                 **world_params: Any):
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)) or not 1 <= num_envs <= MAX_ENVS:
            raise ValueError(f"num_envs: expected an int from 1 to {MAX_ENVS:,}, got {num_envs!r}")
        if max_episode_steps is not None and (not isinstance(max_episode_steps, (int, np.integer))
                                              or isinstance(max_episode_steps, bool) or max_episode_steps < 1):
            raise ValueError(f"max_episode_steps: expected a positive int or None, got {max_episode_steps!r}")
        self.num_envs = int(num_envs)
        self.max_episode_steps = None if max_episode_steps is None else int(max_episode_steps)
        self.batch = ArmBatch(list(range(self.num_envs)), **world_params)
        self._task = _targets(task)
        self.batch.set_task(self._task)
        self.commands = single_bit_commands(_command_mask())
        self.commands.setflags(write=False)
        self.single_observation_space = spaces.MultiBinary(int(self.batch.n_bits))
        self.single_action_space = spaces.Discrete(self.commands.shape[0])
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._steps = np.zeros(self.num_envs, dtype=np.int64)
        self._started = False

    @property
    def task(self):
        """The current task's targets ((x, y) in m), the same for every arm."""
        return self._task

    def set_task(self, task: Task, arm: Optional[int] = None) -> None:
        """Switch the task of every arm (or of arm ``arm``) now; the arms stay where they are."""
        targets = _targets(task)
        if arm is None:
            self._task = targets
            self.batch.set_task(targets)
        else:
            self.batch.set_task(targets, arm)

    def _world_seeds(self, n: int) -> List[int]:
        return [int(s) for s in self.np_random.integers(0, 2**63 - 1, size=n)]

    def reset(self, *, seed: Optional[int | Sequence[int]] = None,
              options: Optional[Dict[str, Any]] = None):
        """New initial postures for every arm; returns (observations (n, 246) int8, infos).

        ``seed``: an int seeds the environment's generator (``self.np_random``), from which each
        arm's posture seed is drawn, so resets are reproducible; a list of n ints seeds the arms'
        worlds directly (arm i as ``ArmWorld(seed[i])``). ``options={"task": ...}`` switches the
        task first.
        """
        world_seeds = None
        if isinstance(seed, (bool, np.bool_)) or not (seed is None or isinstance(seed, (int, np.integer))
                                                     or isinstance(seed, (list, tuple, np.ndarray))):
            raise TypeError(f"seed: expected None, an int or {self.num_envs} ints (one per arm), got {seed!r}")
        if seed is not None and not isinstance(seed, (int, np.integer)):
            if any(isinstance(s, (bool, np.bool_)) or not isinstance(s, (int, np.integer)) for s in seed):
                raise TypeError(f"seed: expected {self.num_envs} ints (one per arm), got {seed!r}")
            world_seeds = [int(s) for s in seed]
            if len(world_seeds) != self.num_envs:
                raise ValueError(f"seed: expected an int or {self.num_envs} ints (one per arm), got {len(world_seeds)}")
            super().reset(seed=None)
        else:
            super().reset(seed=None if seed is None else int(seed))
        if options and "task" in options:
            self._task = _targets(options["task"])
        self.batch.set_task(self._task)
        states = self.batch.reset(world_seeds if world_seeds is not None else self._world_seeds(self.num_envs))
        self._steps[:] = 0
        self._started = True
        infos = self._infos()
        infos["reached"] = np.zeros(self.num_envs, dtype=bool)  # nothing judged yet
        infos["target_reached"] = infos["reached"].copy()
        return states.astype(np.int8), infos

    def step(self, actions):
        """One movement of every arm with commands ``actions`` (n ints in 0..16)."""
        if not self._started:
            raise RuntimeError("ArmReachVectorEnv: call reset() before step()")
        actions = np.asarray(actions)
        if actions.shape != (self.num_envs,) or actions.dtype.kind not in "iu":
            raise ValueError(f"actions: expected {self.num_envs} ints in 0..{self.commands.shape[0] - 1}, "
                             f"got {actions!r}")
        if actions.size and (actions.min() < 0 or actions.max() >= self.commands.shape[0]):
            raise ValueError(f"actions: expected ints in 0..{self.commands.shape[0] - 1}, got {actions!r}")
        states = self.batch.step(self.commands[actions])
        infos = self._infos()
        rewards = infos["reached"].astype(np.float64)
        self._steps += 1
        terminations = np.zeros(self.num_envs, dtype=bool)
        if self.max_episode_steps is None:
            truncations = np.zeros(self.num_envs, dtype=bool)
        else:
            truncations = self._steps >= self.max_episode_steps
        observations = states.astype(np.int8)
        if truncations.any():
            final_info = {k: v.copy() for k, v in infos.items()}
            final_obs = np.empty(self.num_envs, dtype=object)
            for i in np.flatnonzero(truncations):
                final_obs[i] = observations[i].copy()
                observations[i] = self.batch.reset_arm(int(i), self._world_seeds(1)[0]).astype(np.int8)
                self._steps[i] = 0
            # As Gymnasium's SAME_STEP autoreset: a reset arm's row of infos is its reset info
            # (its new episode, nothing judged yet), the step's is in final_info.
            fresh = self._infos()
            for key, values in fresh.items():
                infos[key][truncations] = values[truncations]
            infos["reached"][truncations] = False
            infos["target_reached"][truncations] = False
            infos["final_obs"] = final_obs
            infos["_final_obs"] = truncations.copy()
            infos["final_info"] = final_info
            infos["_final_info"] = truncations.copy()
        return observations, rewards, terminations, truncations, infos

    def _infos(self) -> Dict[str, Any]:
        infos = dict(self.batch.info)
        infos["target_reached"] = infos["reached"].copy()
        return infos


def _command_mask() -> np.ndarray:
    mask = np.zeros(246, dtype=bool)
    mask[:16] = True
    return mask


def sb3_vec_env(vector_env: ArmReachVectorEnv, world_seeds: Optional[Sequence[int]] = None):
    """An :class:`ArmReachVectorEnv` seen through stable-baselines3's ``VecEnv`` interface.

    SB3 has its own vector API and does not take a Gymnasium ``VectorEnv``; this returns a
    ``stable_baselines3.common.vec_env.VecEnv`` (SB3 is imported only here). ``infos`` become
    SB3's list of per-arm dicts (the ArmReachEnv info of each arm), a truncated arm's last
    observation is its ``"terminal_observation"``. ``world_seeds`` (one per arm), if given,
    seed every reset's worlds directly (``ArmWorld(world_seeds[i])``) whatever seed SB3 passes;
    ``world_seconds`` of the result adds up the time spent in the arms' steps.
    """
    return _sb3_class()(vector_env, world_seeds)


_SB3_CLASS = None


def _sb3_class():
    global _SB3_CLASS
    if _SB3_CLASS is not None:
        return _SB3_CLASS
    from stable_baselines3.common.vec_env import VecEnv

    class ArmReachSB3VecEnv(VecEnv):
        """stable-baselines3 VecEnv over an ArmReachVectorEnv (see sb3_vec_env)."""

        def __init__(self, vector_env: ArmReachVectorEnv, world_seeds: Optional[Sequence[int]] = None):
            self.vector_env = vector_env
            self.world_seeds = None if world_seeds is None else [int(s) for s in world_seeds]
            self.world_seconds = 0.0
            self._seed: Optional[int] = None
            self._actions: Optional[np.ndarray] = None
            self.reset_infos_: Dict[str, Any] = {}  # the infos of the last reset (arrays per arm)
            super().__init__(vector_env.num_envs, vector_env.single_observation_space,
                             vector_env.single_action_space)

        def reset(self):
            """Resets every arm: with ``world_seeds`` if given (the protocol's world), else from
            the seed SB3 last passed to ``seed`` (or none)."""
            seed = self.world_seeds if self.world_seeds is not None else self._seed
            obs, self.reset_infos_ = self.vector_env.reset(seed=seed)
            self._seed = None
            return obs

        def step_async(self, actions) -> None:
            """Stores the actions for step_wait."""
            self._actions = np.asarray(actions).reshape(self.num_envs).astype(np.int64)

        def step_wait(self):
            """Steps every arm; returns SB3's (obs, rewards, dones, infos)."""
            started = time.perf_counter()
            obs, rewards, terminations, truncations, infos = self.vector_env.step(self._actions)
            self.world_seconds += time.perf_counter() - started
            dones = terminations | truncations
            per_arm = [{k: infos[k][i] for k in _INFO_KEYS + ("target_reached",)} for i in range(self.num_envs)]
            for i in np.flatnonzero(dones):  # SB3's info of a finished episode is its last step's
                per_arm[i] = {k: infos["final_info"][k][i] for k in _INFO_KEYS + ("target_reached",)}
                per_arm[i]["terminal_observation"] = infos["final_obs"][i]
                per_arm[i]["TimeLimit.truncated"] = bool(truncations[i] and not terminations[i])
            return obs, rewards.astype(np.float32), dones, per_arm

        def close(self) -> None:
            """Nothing to release."""

        def seed(self, seed: Optional[int] = None):
            """Seeds the next reset (SB3 calls this with the model's seed)."""
            self._seed = None if seed is None else int(seed)
            return [self._seed] * self.num_envs

        def get_attr(self, attr_name: str, indices=None) -> List[Any]:
            """The vector environment's attribute, once per selected arm."""
            return [getattr(self.vector_env, attr_name) for _ in self._get_indices(indices)]

        def set_attr(self, attr_name: str, value: Any, indices=None) -> None:
            """Sets an attribute of the vector environment."""
            setattr(self.vector_env, attr_name, value)

        def env_method(self, method_name: str, *method_args, indices=None, **method_kwargs) -> List[Any]:
            """Calls a method of the vector environment once."""
            return [getattr(self.vector_env, method_name)(*method_args, **method_kwargs)]

        def env_is_wrapped(self, wrapper_class, indices=None) -> List[bool]:
            """No Gymnasium wrappers are involved."""
            return [False for _ in self._get_indices(indices)]

        def get_images(self):
            """No rendering."""
            return [None] * self.num_envs

    _SB3_CLASS = ArmReachSB3VecEnv
    return _SB3_CLASS
