"""Goal-conditioned deep RL on the arm: stable-baselines3 DQN with Hindsight Experience Replay.

The peer that claims "any visited state as a goal" for ``becca goals``: a DQN whose Q-network
takes the state *and* a goal, trained with SB3's :class:`~stable_baselines3.HerReplayBuffer`
(Andrychowicz et al. 2017), which relabels stored transitions with states reached later in the
same episode as their goal. It runs the novel-goals protocol of :mod:`.goals` (the same
worlds, seeds, goals and start postures as the other agents there).

Goals as masks
--------------
A goal of ``becca goals`` is a set of masks over the 246 state bits (``bc.Goal``), satisfied
when every bit of one of its masks is set in the state. Here:

- ``observation`` is the state (246 bits, command bits included, as the other agents see it);
- ``achieved_goal`` is the state, repeated ``goal_slots`` times;
- ``desired_goal`` is the goal: ``goal_slots`` masks side by side (a goal with fewer masks
  repeats its masks cyclically; the hand-region goals have up to 3, so ``goal_slots`` = 3);
- the reward (:meth:`ArmGoalEnv.compute_reward`, vectorised over transitions) is 0 when a
  slot's mask is contained in the matching slot of ``achieved_goal`` (all its bits set), else
  -1.

Relabeling (``relabel``, :data:`RELABEL_MODES`)
----------------------------------------------
HER replaces a stored transition's goal by one achieved later in its episode. What that goal
looks like is a choice:

- ``"state"``: SB3's own relabeling, the whole later state (its 11 or so set bits) repeated in
  every slot, reached when all of that state's bits are set again;
- ``"subset"`` (:class:`SubsetHerReplayBuffer`): a random subset of the later state's set bits,
  ``k`` of them with ``k`` uniform in ``subset_bits`` (default 1..3, fewer if the state has
  fewer), drawn from the sensed bits only (the command bits are left out: a command bit is set
  by the agent's own last command, not reached), one mask repeated in every slot. The novel
  goals are masks of 1 or 2 bits, so these relabeled goals look like the goals met later,
  where a whole-state goal (11 bits) does not.

The Q-network sees ``observation`` and ``desired_goal`` (``achieved_goal`` only repeats the
state, :class:`StateAndGoalExtractor`), through SB3's MLP of 64-64 ReLU units, 17 outputs.

Episodes
--------
HER needs episodes: it relabels with states of the same episode and samples only transitions
of finished episodes. The arm's task has none, so an episode ends

- when its goal is reached (``terminated``: the goal is an absorbing success, so the value of
  reaching it is 0 and of every other state the discounted count of -1 steps to it), or
- after ``EPISODE_STEPS`` = 50 movements (a time limit, stored as a timeout, so DQN bootstraps
  through it), or when the protocol switches the goal or resets the arm.

A new episode does not reset the arm: only the bookkeeping starts over (the first state of the
next episode is the last state of the one before). 50 movements (20 s of simulated motion) is
far more than the 3-4 movements the oracle needs for a target and lets the arm sweep its joint
range several times (a command moves a joint by up to 20 degrees), so relabeled goals lie up
to 50 movements ahead; it is the episode length of HER's own Fetch tasks. A random reach of a
novel goal takes about 150 movements (docs/results.md), so most real goals end by the limit.

Protocol (:func:`run_her_dqn`; :func:`.goals.run_goals_job` for the other agents)
-------------------------------------------------------------------------------
- Learning period: the same ``learning_iterations`` movements on ArmWorld(seed), subtask A,
  with ``desired_goal`` the reaching goal (the "hand within 4 cm" bit); the arm is never reset.
  With ``learning="babble"`` exploration is forced to 1 (every command random), as for the
  other agents, while it keeps storing transitions and training.
- Each novel goal: the world is reset with the protocol's episode seeds, the goal set, and
  whenever the goal is satisfied the agent observes that state once (the transition is stored
  as terminal; its command is not issued) and the world is reset.
- **It keeps training online during the goal phases**, one gradient step every 4 movements as
  in the learning period, with epsilon at its final 0.05: the S-Learning agents and Q-learning
  learn during the goal phases too, so doing the same is the fair comparison.

Hyperparameters are those of :data:`.deep_rl.DQN_PARAMS` (fixed before any run, not tuned
here), with three changes forced by the protocol: the buffer holds the whole run
(``buffer_size`` = every transition of the protocol, with room for the extra goal-state
observations); epsilon falls linearly from 1 to 0.05 over the learning period (deep_rl's
``exploration_fraction`` 0.25 of its 20,000 steps is the same 5,000 steps) and stays there;
``learning_starts`` is a fifth of the learning period (1,000 at the full protocol, as deep_rl),
at least one episode. HER: ``n_sampled_goal`` = 4 (4 of 5 sampled transitions relabeled),
``goal_selection_strategy`` = "future".

Choosing between variants
-------------------------
The variants measured (the relabeling, :data:`RELABEL_MODES`, and the episode length) are
judged by one criterion, fixed before any of them was run: the pooled Kaplan-Meier median
iterations to the first reach of a novel goal over world seeds 0 and 1 at full scale (16 goal
runs, never-reached goals censored at ``goal_iterations``), lower is better; ties are broken by
the mean goals per 1000 iterations (higher is better). The chosen variant is then run once on
seeds 10-14, never used in the choice.

Measured on seeds 0-1 (median first reach; never-reached goal runs of 16; goals per 1000):

- ``relabel="state"``, 50-movement episodes: 940; 2; 1.59 -- **chosen, the default**;
- ``relabel="subset"``, 50-movement episodes: more than 2000; 9; 3.97 (many reaches of a few
  goals on seed 1, none of most others);
- ``relabel="state"``, ``episode_steps=20``: 1025; 3; 1.59;
- ``relabel="subset"``, ``episode_steps=20``: 965; 6; 0.72.

Relabeled goals shaped like the novel ones (1-3 bits) did not shorten the first reach: with
them the agent reached a few goals often and most others never (the three joint goals and
hand_right on neither seed).

On seeds 10-14 the chosen variant's median first reach is 588 (9 of 40 goal runs never
reached, 1.89 goals per 1000); the random agent's on the same seeds is 280 (none never
reached, 2.93), and random reaches first on 29 of the 40 goal runs.

Needs the ``rl`` extra: ``pip install ".[rl]"`` in a checkout (stable-baselines3, gymnasium, torch).
"""

from __future__ import annotations

import importlib.util
import time
from typing import Any, Callable, Dict, Optional, Sequence

import numpy as np

import becca_cpp as bc

from ..results.pool import report_progress
from . import agents as registry
from .deep_rl import DQN_PARAMS
from .novel_goals import NOVEL_GOALS, PROGRESS_EVERY, GoalsProtocol, goal_masks

__all__ = ["AGENT", "LABEL", "EPISODE_STEPS", "GOAL_SLOTS", "HER_PARAMS", "RELABEL_MODES", "SUBSET_BITS",
           "her_dqn_params", "subset_goals",
           "HerDQNAgent", "run_her_dqn", "run_her_dqn_job"]
# ArmGoalEnv (a gymnasium.Env) and StateAndGoalExtractor (an SB3 extractor) are built on first
# access, so that this module imports without the rl extra; public when the extra is installed.
if all(importlib.util.find_spec(m) is not None for m in ("gymnasium", "stable_baselines3", "torch")):
    __all__ += ["ArmGoalEnv", "StateAndGoalExtractor", "SubsetHerReplayBuffer"]  # noqa: F822 (module __getattr__)

AGENT = "her_dqn"
LABEL = "DQN + HER (stable-baselines3), goal-conditioned"

#: Movements per HER episode (see the module docstring, "Episodes").
EPISODE_STEPS = 50
#: Masks side by side in ``desired_goal``: the most masks of a novel goal (the hand regions).
GOAL_SLOTS = 3
#: Hindsight relabeling (SB3's HerReplayBuffer arguments).
HER_PARAMS = {"n_sampled_goal": 4, "goal_selection_strategy": "future"}
#: What a relabeled goal is (module docstring, "Relabeling").
RELABEL_MODES = ("state", "subset")
#: Bits of a ``"subset"`` relabeled goal: k uniform in this inclusive range.
SUBSET_BITS = (1, 3)
#: Exploration after the learning period (deep_rl's exploration_final_eps).
FINAL_EPSILON = 0.05



def her_dqn_params(learning_iterations: int, total_steps: int) -> Dict[str, Any]:
    """The DQN hyperparameters for a protocol of ``learning_iterations`` learning movements and
    ``total_steps`` movements in all: deep_rl's DQN_PARAMS with the buffer, the start of
    learning and the exploration horizon fitted to the protocol (module docstring)."""
    params = {k: v for k, v in DQN_PARAMS.items() if not k.startswith("exploration_")}
    # Every movement stores one transition, and each reach in a goal phase one more (the goal
    # state observed); a reach takes at least one movement, so at most twice as many. Half
    # again covers any agent reaching less often than every other movement; beyond that the
    # oldest transitions are forgotten.
    params["buffer_size"] = max(1000, int(total_steps * 1.5))
    params["learning_starts"] = max(EPISODE_STEPS, learning_iterations // 5)
    params["exploration_steps"] = max(1, learning_iterations)
    params["exploration_initial_eps"] = DQN_PARAMS["exploration_initial_eps"]
    params["exploration_final_eps"] = FINAL_EPSILON
    return params


def _bits(array, n: int, name: str) -> np.ndarray:
    a = np.asarray(array)
    if a.shape[-1] != n:
        raise ValueError(f"{name}: expected a last dimension of {n} bits, got shape {a.shape}")
    return a != 0


def _goal_masks(goal, n_bits: int) -> np.ndarray:
    """The (k, n_bits) bool masks of a bc.Goal or of an array of masks."""
    masks = getattr(goal, "masks", goal)
    masks = np.asarray(masks)
    if masks.ndim == 1:
        masks = masks[np.newaxis, :]
    if masks.ndim != 2 or masks.shape[1] != n_bits or masks.shape[0] < 1:
        raise ValueError(f"goal: expected a bc.Goal or masks of shape (k, {n_bits}), got shape {masks.shape}")
    return masks != 0


def _check_subset_bits(subset_bits) -> tuple:
    try:
        lo, hi = (int(b) for b in subset_bits)
    except (TypeError, ValueError):
        raise ValueError(f"subset_bits: expected (low, high) ints, got {subset_bits!r}") from None
    if not 1 <= lo <= hi:
        raise ValueError(f"subset_bits: expected 1 <= low <= high, got {subset_bits!r}")
    return lo, hi


def subset_goals(achieved_goals, n_bits: int, goal_slots: int, subset_bits=SUBSET_BITS,
                 goal_bits=None, rng=None) -> np.ndarray:
    """Relabeled goals made of random subsets of achieved states' bits.

    ``achieved_goals`` is a (batch, goal_slots x n_bits) array of ``achieved_goal`` rows (the
    state repeated in every slot; the first slot is read). For each row, ``k`` of the state's
    set bits among ``goal_bits`` (a bool mask of n_bits, default all bits) are kept, ``k``
    uniform in ``subset_bits`` (inclusive) and at most the number of such bits; the mask is
    repeated in every slot. A row with none of ``goal_bits`` set keeps its whole state. ``rng``:
    a numpy Generator or the ``numpy.random`` module (default, the generator SB3 seeds).
    Returns an array of the input's shape and dtype."""
    lo, hi = _check_subset_bits(subset_bits)
    achieved = np.asarray(achieved_goals)
    if achieved.ndim != 2 or achieved.shape[1] != goal_slots * n_bits:
        raise ValueError(f"achieved_goals: expected shape (batch, {goal_slots * n_bits}), got {achieved.shape}")
    rng = np.random if rng is None else rng
    state = achieved[:, :n_bits] != 0
    candidates = state if goal_bits is None else state & np.asarray(goal_bits, dtype=bool)[np.newaxis, :]
    available = candidates.sum(axis=1)
    batch = achieved.shape[0]
    k = lo + np.floor(rng.random(batch) * (hi - lo + 1)).astype(np.int64)
    k = np.minimum(k, available)
    # A random order of each row's candidate bits (the others last); keep the first k.
    keys = np.where(candidates, rng.random((batch, n_bits)), np.inf)
    rank = np.argsort(np.argsort(keys, axis=1, kind="stable"), axis=1, kind="stable")
    masks = candidates & (rank < k[:, np.newaxis])
    masks[available == 0] = state[available == 0]
    return np.tile(masks, (1, goal_slots)).astype(achieved.dtype)


_BUFFER_CLASS = None


def _buffer_class():
    global _BUFFER_CLASS
    if _BUFFER_CLASS is not None:
        return _BUFFER_CLASS
    from stable_baselines3 import HerReplayBuffer

    class SubsetHerReplayBuffer(HerReplayBuffer):
        """SB3's HerReplayBuffer whose relabeled goals are random subsets of the future state's
        bits (:func:`subset_goals`) instead of the whole state; rewards are recomputed for them
        by the environment's ``compute_reward`` as before.

        Extra parameters: ``subset_bits`` ((low, high), default SUBSET_BITS) and ``goal_bits``
        (bool mask of the state bits a goal may use, default all)."""

        def __init__(self, *args, subset_bits=SUBSET_BITS, goal_bits=None, **kwargs):
            self.subset_bits = _check_subset_bits(subset_bits)
            super().__init__(*args, **kwargs)
            self.n_bits = int(self.obs_shape["observation"][0])
            self.goal_slots = int(self.obs_shape["desired_goal"][0]) // self.n_bits
            self.goal_bits = None if goal_bits is None else np.asarray(goal_bits, dtype=bool).copy()
            if self.goal_bits is not None and self.goal_bits.shape != (self.n_bits,):
                raise ValueError(f"goal_bits: expected {self.n_bits} bools, got shape {self.goal_bits.shape}")

        def _sample_goals(self, batch_indices: np.ndarray, env_indices: np.ndarray) -> np.ndarray:
            future = super()._sample_goals(batch_indices, env_indices)
            return subset_goals(future, self.n_bits, self.goal_slots, self.subset_bits, self.goal_bits)

    _BUFFER_CLASS = SubsetHerReplayBuffer
    return _BUFFER_CLASS


def _make_env_class():
    import gymnasium
    from gymnasium import spaces

    class ArmGoalEnv(gymnasium.Env):
        """The arm with a goal over its state bits, in the Dict form HER needs.

        Parameters
        ----------
        world : bc.ArmWorld or None
            The arm (a new ``bc.ArmWorld(seed=0)`` if None). The environment steps it and never
            replaces it.
        goal : bc.Goal or (k, 246) masks, default the world's reaching goal (``goal_mask()``)
            At most ``goal_slots`` masks.
        goal_slots : int, default GOAL_SLOTS
        max_episode_steps : int or None, default EPISODE_STEPS
            Episodes end by this time limit (``truncated``) or when the goal is reached
            (``terminated``). None: no time limit.
        reset_arm_on_success : bool, default False
            Whether the reset after a reached goal resets the arm (posture within 5 degrees of
            rest), as the goal phases of ``becca goals`` do. A reset after a time limit never
            does, nor does any reset but the first unless ``options={"reset_arm": True}``.

        Spaces: ``observation_space`` a Dict of MultiBinary: ``observation`` (246),
        ``achieved_goal`` and ``desired_goal`` (``goal_slots`` x 246); ``action_space``
        Discrete(17), the rows of ``bc.single_bit_commands``.
        """

        metadata = {"render_modes": []}

        def __init__(self, world=None, goal=None, goal_slots: int = GOAL_SLOTS,
                     max_episode_steps: Optional[int] = EPISODE_STEPS, reset_arm_on_success: bool = False):
            if not isinstance(goal_slots, (int, np.integer)) or isinstance(goal_slots, bool) or goal_slots < 1:
                raise ValueError(f"goal_slots: expected a positive int, got {goal_slots!r}")
            if max_episode_steps is not None and (not isinstance(max_episode_steps, (int, np.integer))
                                                  or isinstance(max_episode_steps, bool) or max_episode_steps < 1):
                raise ValueError(f"max_episode_steps: expected a positive int or None, got {max_episode_steps!r}")
            self.world = bc.ArmWorld(seed=0) if world is None else world
            self.n_bits = int(self.world.n_bits)
            self.goal_slots = int(goal_slots)
            self.max_episode_steps = max_episode_steps
            self.reset_arm_on_success = bool(reset_arm_on_success)
            self.commands = bc.single_bit_commands(self.world.command_mask)
            self.commands.setflags(write=False)
            n, g = self.n_bits, self.goal_slots * self.n_bits
            self.observation_space = spaces.Dict({"observation": spaces.MultiBinary(n),
                                                  "achieved_goal": spaces.MultiBinary(g),
                                                  "desired_goal": spaces.MultiBinary(g)})
            self.action_space = spaces.Discrete(self.commands.shape[0])
            self.set_goal(self.world.goal_mask() if goal is None else goal)
            self._state: Optional[np.ndarray] = None
            self._steps = 0
            self._reset_arm_next = True

        # -- goals ---------------------------------------------------------------------------
        def set_goal(self, goal) -> None:
            """Pursue ``goal`` (a bc.Goal or (k, 246) masks, k <= goal_slots) from now on."""
            masks = _goal_masks(goal, self.n_bits)
            if masks.shape[0] > self.goal_slots:
                raise ValueError(f"goal: {masks.shape[0]} masks, more than goal_slots = {self.goal_slots}")
            self.masks = masks
            slots = masks[np.arange(self.goal_slots) % masks.shape[0]]
            self.desired_goal = slots.reshape(-1).astype(np.int8)

        def goal_observation(self, state) -> Dict[str, np.ndarray]:
            """The Dict observation of a state under the current goal."""
            state = _bits(state, self.n_bits, "state").astype(np.int8)
            return {"observation": state, "achieved_goal": np.tile(state, self.goal_slots),
                    "desired_goal": self.desired_goal.copy()}

        def satisfied(self, state) -> bool:
            """Whether a state satisfies the current goal (one mask's bits all set)."""
            state = _bits(state, self.n_bits, "state")
            return bool(np.any(np.all(state[np.newaxis, :] | ~self.masks, axis=1)))

        def compute_reward(self, achieved_goal, desired_goal, info=None) -> np.ndarray:
            """0 where a slot's mask (``desired_goal``) is contained in the same slot of
            ``achieved_goal``, else -1. Single (goal_slots x 246,) or batched (..., goal_slots x
            246) arrays; returns a float32 array of the batch shape (a 0-d array for one pair)."""
            width = self.goal_slots * self.n_bits
            achieved = _bits(achieved_goal, width, "achieved_goal")
            desired = _bits(desired_goal, width, "desired_goal")
            shape = np.broadcast_shapes(achieved.shape, desired.shape)[:-1]
            achieved = np.broadcast_to(achieved, shape + (width,)).reshape(shape + (self.goal_slots, self.n_bits))
            desired = np.broadcast_to(desired, shape + (width,)).reshape(shape + (self.goal_slots, self.n_bits))
            reached = np.any(np.all(achieved | ~desired, axis=-1), axis=-1)
            return np.where(reached, 0.0, -1.0).astype(np.float32)

        # -- gymnasium -----------------------------------------------------------------------
        def reset(self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None):
            """Start an episode. The arm is reset (with ``seed``, else from the environment's
            generator) on the first reset, on every reset given a ``seed`` (so that a seeded reset
            is reproducible, as Gymnasium asks), after a reached goal when
            ``reset_arm_on_success``, or with ``options={"reset_arm": True}``; otherwise it stays
            where it is."""
            super().reset(seed=seed)
            if options and "goal" in options:
                self.set_goal(options["goal"])
            if (seed is not None or self._state is None or self._reset_arm_next
                    or (options and options.get("reset_arm"))):
                world_seed = seed if seed is not None else int(self.np_random.integers(0, 2 ** 31 - 1))
                self._state = self.world.reset(seed=int(world_seed))
            self._reset_arm_next = False
            self._steps = 0
            return self.goal_observation(self._state), {"is_success": self.satisfied(self._state)}

        def step(self, action):
            """One movement with command ``action`` (0..16); returns the Gymnasium 5-tuple,
            reward 0 / -1, ``terminated`` when the goal is reached, ``truncated`` at the time
            limit, ``info`` the world's info plus ``is_success``."""
            if self._state is None:
                raise RuntimeError("ArmGoalEnv: call reset() before step()")
            if not self.action_space.contains(action):
                raise ValueError(f"action: expected an int in 0..{self.commands.shape[0] - 1}, got {action!r}")
            self._state = self.world.step(self.commands[int(action)])
            self._steps += 1
            observation = self.goal_observation(self._state)
            success = self.satisfied(self._state)
            reward = float(self.compute_reward(observation["achieved_goal"], observation["desired_goal"]))
            truncated = (not success and self.max_episode_steps is not None
                         and self._steps >= self.max_episode_steps)
            self._reset_arm_next = success and self.reset_arm_on_success
            info = dict(self.world.info)
            info["is_success"] = success
            return observation, reward, success, truncated, info

    return ArmGoalEnv


_ENV_CLASS = None


def __getattr__(name):  # ArmGoalEnv subclasses gymnasium.Env: built on first use (the rl extra)
    global _ENV_CLASS
    if name == "ArmGoalEnv":
        if _ENV_CLASS is None:
            _ENV_CLASS = _make_env_class()
        return _ENV_CLASS
    if name == "StateAndGoalExtractor":
        return _extractor_class()
    if name == "SubsetHerReplayBuffer":
        return _buffer_class()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


_EXTRACTOR = None


def _extractor_class():
    global _EXTRACTOR
    if _EXTRACTOR is not None:
        return _EXTRACTOR
    import torch
    from stable_baselines3.common.torch_layers import BaseFeaturesExtractor

    class StateAndGoalExtractor(BaseFeaturesExtractor):
        """The Q-network's input: ``observation`` and ``desired_goal`` side by side, as floats
        (``achieved_goal`` repeats the state and is left out)."""

        def __init__(self, observation_space):
            n = int(observation_space["observation"].n) + int(observation_space["desired_goal"].n)
            super().__init__(observation_space, features_dim=n)

        def forward(self, observations):
            """The features of a batch of Dict observations (already floats)."""
            return torch.cat([observations["observation"].float(), observations["desired_goal"].float()], dim=1)

    _EXTRACTOR = StateAndGoalExtractor
    return _EXTRACTOR


class HerDQNAgent:
    """DQN + HER as a controller of the :mod:`.goals` loop: ``step(state) -> command``.

    The loop of ``becca goals`` drives it like the other agents: ``step`` with each sensed
    state returns the command for the next movement; ``reset()`` when the world is reset;
    ``goal = ...`` to change the goal; ``babbling = True`` forces every command to be random.
    Inside, ``step`` stores the transition that led to ``state`` in SB3's HerReplayBuffer
    (reward from :meth:`ArmGoalEnv.compute_reward`; terminal when the goal is satisfied, a
    timeout every ``episode_steps`` movements), updates the network as SB3's ``learn`` would
    (a gradient step every ``train_freq`` movements after ``learning_starts``, the target
    network copied every ``target_update_interval``), and picks an epsilon-greedy command.

    A transition is stored one call later (or at ``reset``), when it is known whether the
    episode goes on: a reset ends it as a timeout unless the goal was reached.

    Parameters
    ----------
    world : bc.ArmWorld
        Used for its layout (bits, commands, the reaching goal), not stepped.
    seed : int
        SB3's seed (network initialisation, epsilon draws, random commands, HER sampling).
    learning_iterations, total_steps : int
        The protocol's learning period and length in movements (:func:`her_dqn_params`).
    goal : bc.Goal or masks, default the world's reaching goal
    episode_steps, goal_slots : int
    relabel : one of RELABEL_MODES, default "state"
        What a relabeled goal is (module docstring, "Relabeling").
    subset_bits : (int, int), default SUBSET_BITS
        The range of a ``"subset"`` goal's bit count (ignored for ``"state"``).
    **overrides
        Replace entries of :func:`her_dqn_params` (DQN arguments, ``exploration_steps``,
        ``exploration_initial_eps``, ``exploration_final_eps``) or of HER_PARAMS.
    """

    def __init__(self, world, seed: int, learning_iterations: int = 5000, total_steps: int = 21000,
                 goal=None, episode_steps: int = EPISODE_STEPS, goal_slots: int = GOAL_SLOTS,
                 relabel: str = "state", subset_bits=SUBSET_BITS, **overrides):
        import stable_baselines3 as sb3
        import torch
        from stable_baselines3.common.logger import Logger
        from stable_baselines3.common.vec_env import DummyVecEnv

        torch.set_num_threads(1)  # 2 shared cores; one job per worker process
        if not isinstance(episode_steps, (int, np.integer)) or isinstance(episode_steps, bool) or episode_steps < 1:
            raise ValueError(f"episode_steps: expected a positive int, got {episode_steps!r}")
        if relabel not in RELABEL_MODES:
            raise ValueError(f"relabel: expected one of {RELABEL_MODES}, got {relabel!r}")
        subset_bits = _check_subset_bits(subset_bits)
        params = her_dqn_params(int(learning_iterations), int(total_steps))
        her = dict(HER_PARAMS)
        for key, value in overrides.items():
            if key in her:
                her[key] = value
            elif key in params:
                params[key] = value
            else:
                raise TypeError(f"HerDQNAgent: unknown parameter {key!r}")
        self.params = {**params, **her, "relabel": relabel}
        buffer_class = sb3.HerReplayBuffer
        if relabel == "subset":
            self.params["subset_bits"] = list(subset_bits)
            buffer_class = _buffer_class()
            her["subset_bits"] = subset_bits
            her["goal_bits"] = ~np.asarray(world.command_mask, dtype=bool)
        self._eps = (float(params.pop("exploration_initial_eps")), float(params.pop("exploration_final_eps")),
                     int(params.pop("exploration_steps")))
        env_class = __getattr__("ArmGoalEnv")
        self.env = env_class(world=type(world)(seed=0), goal=goal, goal_slots=goal_slots, max_episode_steps=None)
        self.episode_steps = int(episode_steps)
        vec = DummyVecEnv([lambda: self.env])
        self.model = sb3.DQN("MultiInputPolicy", vec, seed=int(seed), device="cpu", verbose=0,
                             replay_buffer_class=buffer_class, replay_buffer_kwargs=her,
                             policy_kwargs={"features_extractor_class": _extractor_class(),
                                            "net_arch": [64, 64]},
                             exploration_fraction=1.0, exploration_initial_eps=self._eps[0],
                             exploration_final_eps=self._eps[1], **params)
        # A logger with no outputs (SB3 would otherwise make an SB3-<date> folder in the temp
        # directory); it writes nothing and draws no random numbers.
        self.model.set_logger(Logger(folder=None, output_formats=[]))
        self.model.exploration_rate = self._eps[0]
        self.commands = self.env.commands
        self.babbling = False
        self.steps = 0            # transitions stored (= network steps of SB3's learn)
        self.updates = 0          # gradient steps
        self.episodes = 0         # episodes ended in the buffer
        self.successes = 0        # of them, ended by a reached goal
        self._previous: Optional[tuple] = None  # (observation dict, action) of the last command issued
        self._pending: Optional[tuple] = None  # the last transition, not stored yet
        self._episode_length = 0

    # -- the controller interface of becca goals ---------------------------------------------
    @property
    def goal(self) -> np.ndarray:
        """The goal's masks, (k, n_bits) bool; set a bc.Goal or masks."""
        return self.env.masks.copy()

    @goal.setter
    def goal(self, goal) -> None:
        # A new goal ends the episode (as a timeout): a transition's goal must stay that of its
        # episode. The command in flight is not stored (its goal would be neither).
        self.reset()
        self.env.set_goal(goal)

    def epsilon(self) -> float:
        """The exploration rate of the next command (1 while babbling)."""
        if self.babbling:
            return 1.0
        start, end, steps = self._eps
        return end + (start - end) * max(0.0, 1.0 - self.steps / steps)

    def step(self, state) -> np.ndarray:
        """Observe ``state`` (the world's state after the last command); returns the next
        command (bool array of n_bits)."""
        observation = self.env.goal_observation(state)
        if self._previous is not None:
            self._flush(done=False)
            previous, action = self._previous
            success = self.env.satisfied(state)
            reward = float(self.env.compute_reward(observation["achieved_goal"], previous["desired_goal"]))
            self._episode_length += 1
            self._pending = (previous, action, observation, reward, success)
            if success or self._episode_length >= self.episode_steps:
                self._flush(done=True)
                # The next episode starts here (desired_goal: the current goal).
        model = self.model
        model.exploration_rate = self.epsilon()
        if self.babbling or self.steps < model.learning_starts:
            action = int(model.action_space.sample())  # SB3's warm-up: random commands
        else:
            batch = {k: v[np.newaxis, :] for k, v in observation.items()}
            action = int(model.predict(batch, deterministic=False)[0][0])
        self._previous = (observation, action)
        return self.commands[action].copy()

    def reset(self) -> None:
        """The world was reset: end the episode (a timeout, unless its goal was reached)."""
        self._flush(done=True)
        self._previous = None

    # -- inside ---------------------------------------------------------------------------------
    def _flush(self, done: bool) -> None:
        """Store the pending transition; ``done`` ends the episode with it (terminal if its goal
        was reached, else a timeout, which DQN bootstraps through)."""
        if self._pending is None:
            return
        previous, action, observation, reward, success = self._pending
        self._pending = None
        done = done or success
        model: Any = self.model  # a DQN with a HerReplayBuffer (SB3's annotations name the general case)
        infos = [{"TimeLimit.truncated": bool(done and not success)}]
        model.replay_buffer.add({k: v[np.newaxis, :] for k, v in previous.items()},
                                {k: v[np.newaxis, :] for k, v in observation.items()},
                                np.array([[action]]), np.array([reward], dtype=np.float32),
                                np.array([done]), infos)
        if done:
            self.episodes += 1
            self.successes += bool(success)
            self._episode_length = 0
        # SB3's learn(): num_timesteps, then the target-network update (_on_step), then a
        # gradient step every train_freq steps once past learning_starts.
        self.steps += 1
        model.num_timesteps = self.steps
        model._on_step()
        model.exploration_rate = self.epsilon()  # _on_step sets it from SB3's progress, unused here
        if self.steps > model.learning_starts and self.steps % int(model.train_freq.frequency) == 0 \
                and self.episodes > 0:
            model.train(gradient_steps=int(model.gradient_steps), batch_size=int(model.batch_size))
            self.updates += int(model.gradient_steps)

    def parameters(self) -> dict:
        """The agent's settings as a JSON-ready dict."""
        import stable_baselines3 as sb3
        import torch
        return {"library": f"stable-baselines3 {sb3.__version__}, torch {torch.__version__}",
                "policy": "MultiInputPolicy, input observation + desired_goal", "net_arch": [64, 64],
                "replay_buffer": type(self.model.replay_buffer).__name__, "episode_steps": self.episode_steps,
                "goal_slots": self.env.goal_slots, "reward": "0 if a goal mask is contained in the state, else -1",
                "online_in_goal_phases": True, "torch_threads": 1, **self.params}


def run_her_dqn(seed: int, protocol=None, *, scale: float = 1.0, learning: str = "reach",
                goals: Optional[Sequence] = None, agent_seed: Optional[int] = None,
                report: Optional[Callable[[Any, int], None]] = None, **overrides) -> dict:
    """DQN + HER through the novel-goals protocol on world seed ``seed``; returns the record
    in the form of :func:`.goals.run_goals_job`'s (``goals``: one dict per novel goal with
    ``first_reach`` (None if never), ``reaches``, ``goals_per_1000``, ...).

    ``protocol`` is a :class:`.goals.GoalsProtocol` (default ``GoalsProtocol.scaled(scale,
    learning)``); ``goals`` the (name, kind, parameters) triples (default
    :data:`.goals.NOVEL_GOALS`); ``agent_seed`` SB3's seed (default derived from ``seed``);
    ``report(key, n)`` is told every 500 iterations (default: the worker's progress queue);
    ``overrides`` go to :class:`HerDQNAgent`."""
    started = time.perf_counter()
    protocol = GoalsProtocol.scaled(scale, learning) if protocol is None else protocol
    goals = NOVEL_GOALS if goals is None else tuple(goals)
    report = report_progress if report is None else report
    if agent_seed is None:
        agent_seed = registry.agent_seed("goals", AGENT, seed)
    world = bc.ArmWorld(seed=seed)
    world.set_task(bc.SUBTASK_A)
    state = world.reset(seed=seed)
    total = protocol.learning_iterations + len(goals) * protocol.goal_iterations
    agent = HerDQNAgent(world, agent_seed, protocol.learning_iterations, total, **overrides)
    key = (AGENT, seed)

    agent.babbling = protocol.learning == "babble"
    learned_reaches = 0
    for t in range(1, protocol.learning_iterations + 1):
        state = world.step(agent.step(state))
        learned_reaches += bool(world.info["reached"])
        if t % PROGRESS_EVERY == 0 or t == protocol.learning_iterations:
            report(key, PROGRESS_EVERY if t % PROGRESS_EVERY == 0 else t % PROGRESS_EVERY)
    agent.babbling = False
    learning_seconds = time.perf_counter() - started

    records = []
    for index, (name, kind, parameters) in enumerate(goals):
        world.set_task([parameters] if kind == "target" else bc.SUBTASK_A)
        goal = bc.Goal(goal_masks(world, kind, parameters))
        agent.goal = goal
        episode = 0
        state = world.reset(seed=registry.episode_seed(seed, index, episode))
        agent.reset()
        first, reaches = None, 0
        updates_before = agent.updates
        for t in range(1, protocol.goal_iterations + 1):
            state = world.step(agent.step(state))
            if goal.satisfied(state):
                reaches += 1
                first = t if first is None else first
                agent.step(state)  # observe the goal state (stored, trained on); not issued
                episode += 1
                state = world.reset(seed=registry.episode_seed(seed, index, episode))
                agent.reset()
            if t % PROGRESS_EVERY == 0 or t == protocol.goal_iterations:
                report(key, PROGRESS_EVERY if t % PROGRESS_EVERY == 0 else t % PROGRESS_EVERY)
        records.append({"goal": name, "kind": kind, "masks": int(goal.masks.shape[0]),
                        "first_reach": first, "reaches": reaches,
                        "goals_per_1000": round(reaches * 1000.0 / protocol.goal_iterations, 3),
                        "chains_started": 0, "gradient_steps": agent.updates - updates_before})
    agent.reset()  # store the last goal phase's pending transition
    return {"agent": AGENT, "seed": seed, "agent_seed": agent_seed, "parameters": agent.parameters(),
            "learning_reaches": learned_reaches, "goals": records,
            "library_size": None, "recorded": None,
            "transitions": agent.steps, "episodes": agent.episodes, "gradient_steps": agent.updates,
            "learning_seconds": round(learning_seconds, 3),
            "seconds": round(time.perf_counter() - started, 3)}


def run_her_dqn_job(job) -> dict:
    """:func:`run_her_dqn` for a :class:`.goals.GoalsJob` (its seed, protocol and
    ``agent_options`` as overrides), for the worker pool of ``becca goals``."""
    return run_her_dqn(job.seed, job.protocol, **dict(job.agent_options))
