"""``SLearner``: the default S-Learning agent behind the calls a stable-baselines3 user knows.

``SLearner(env)`` wraps a Gymnasium environment in a :class:`GymWorld` and puts
``bc.Agent.for_world`` (the default agent) on it. ``learn``, ``predict``, ``save`` and ``load``
have stable-baselines3's names and arguments, so a script written for an SB3 model runs with
few changes (docs/gym.md, "SLearner"). What differs, and why, is in the class docstring.
"""

from __future__ import annotations

import inspect
import io
import json
import math
import numbers
import os
import stat
import threading
import zipfile
from typing import Any, Callable, Dict, List, Optional, Tuple, Union

import gymnasium
import numpy as np

from .._core import _write_file
from .._optional import lab_import
from ..agent import Agent
from .gym_world import GymWorld

__all__ = ["SLearner"]

# The file: a zip archive of two members (docs/file-formats.md, "SLearner files").
_FORMAT = "becca-slearner"
_VERSION = 1
_AGENT_MEMBER = "agent.becca"
_META_MEMBER = "slearner.json"
# Bounds a file must keep before anything is decompressed (a file is hostile input).
_MAX_FILE_BYTES = 4 << 30
_MAX_META_BYTES = 1 << 20
# GymWorld's keywords that SLearner passes through and stores in its file (all but env and seed).
_WORLD_OPTIONS = tuple(name for name in inspect.signature(GymWorld.__init__).parameters
                       if name not in ("self", "env", "seed"))


def _json_value(name: str, value):
    """A GymWorld option as JSON data (lists for arrays), or ValueError."""
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if isinstance(value, tuple):
        value = list(value)
    if isinstance(value, list):
        return [_json_value(name, v) for v in value]
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, numbers.Integral):
        return int(value)
    if isinstance(value, numbers.Real):
        return float(value)
    raise ValueError(f"{name}: a value SLearner cannot store in its file ({value!r})")


class SLearner:
    """The default S-Learning agent on a Gymnasium environment, with stable-baselines3's calls.

    Parameters
    ----------
    env : gymnasium.Env or an environment id
        The environment. An id is made with ``gymnasium.make(id)``.
    seed : int or None, keyword, default None
        Seeds the agent's random generator and the environment's first reset.
    preset : str, keyword, default "auto"
        The agent's preset (``bc.Agent.for_world``): the default agent unless you ask for
        another, e.g. "paper".
    agent_options : dict or None, keyword, default None
        More keywords for ``bc.Agent.for_world`` (e.g. ``{"max_length": 8}``).
    **world_options
        GymWorld's keywords (``bins``, ``fine_bins``, ``low``, ``high``, ``reward_bits``,
        ``default_action``, ...: every keyword of GymWorld but ``env`` and ``seed``); the learner
        makes its GymWorld from them, and its file records them.

    Differences from stable-baselines3, on purpose:

    - No policy argument: the agent is one (docs/concepts.md).
    - ``learn`` runs the BECCA loop: one ``agent.step`` and one environment step per
      timestep. The agent learns at every step, so there is no separate rollout or update.
    - ``predict`` runs on a copy of the learned agent (made at the first ``predict`` after a
      ``learn``), so predicting never changes what ``learn`` continues from. The copy follows
      plans over several steps, as the agent does, so call ``predict`` on consecutive
      observations of one episode and pass ``episode_start=True`` at a new episode.
      ``deterministic=True`` turns the exploration coin off. From a state where it knows no
      plan, the agent still picks a random command from its own seeded generator: a sequence
      learner has nothing else to act on there.
    - ``callback`` is a callable ``callback(learner) -> bool or None``, called after every
      step. Returning False stops ``learn``. SB3's ``BaseCallback`` objects are not accepted.
    - Only single observations, not batches of a vector environment.

    Attributes
    ----------
    world : GymWorld
    agent : bc.Agent
    num_timesteps : int
        Timesteps learned so far, over every ``learn`` call.
    episode_returns, episode_lengths : list of float, list of int
        The task's own return (the sum of the environment's rewards) and the length of each
        episode that ended during ``learn``.
    """

    def __init__(self, env: Union[gymnasium.Env, str], *, seed: Optional[int] = None,
                 preset: str = "auto", agent_options: Optional[Dict[str, Any]] = None, **world_options):
        unknown = sorted(set(world_options) - set(_WORLD_OPTIONS))
        if unknown:
            raise ValueError(f"unknown keyword(s) {', '.join(unknown)}; SLearner takes seed, preset, "
                             f"agent_options and GymWorld's {', '.join(_WORLD_OPTIONS)}")
        if seed is not None and (not isinstance(seed, numbers.Integral) or isinstance(seed, bool) or seed < 0):
            raise ValueError(f"seed: expected an int >= 0 or None, got {seed!r}")
        if agent_options is not None and not isinstance(agent_options, dict):
            raise ValueError(f"agent_options: expected a dict of bc.Agent.for_world keywords, got {agent_options!r}")
        if isinstance(env, GymWorld):
            raise ValueError("env: pass the Gymnasium environment (or its id) and GymWorld's options as "
                             "keywords, not a GymWorld: the learner's file records the options to rebuild it")
        world = GymWorld(env, seed=seed, **world_options)
        if "hazards" in world_options:  # as the world read them: a list of names and ("below", t) pairs
            world_options = {**world_options, "hazards": list(world.hazards)}
        self._world_options = {k: _json_value(k, v) for k, v in world_options.items()}
        self.world = world
        self.seed = None if seed is None else int(seed)
        self.preset = preset
        self.agent_options = dict(agent_options or {})
        self.agent = Agent.for_world(world, seed=self.seed, preset=preset, **self.agent_options)
        self._init_common()

    def _init_common(self) -> None:
        self._lock = threading.RLock()
        self.num_timesteps = 0
        self.episode_returns: List[float] = []
        self.episode_lengths: List[int] = []
        self._state: Optional[np.ndarray] = None  # the world's state to continue learn() from
        self._episode_return = 0.0
        self._episode_length = 0
        self._policy: Optional[Agent] = None      # predict()'s copy of the agent
        self._last_command: Optional[np.ndarray] = None
        # How often each reward bit was set in the states learn() saw (steps that acted):
        # predict() sets the bits that were set in most of them (see its docstring).
        self._reward_slice = self.world.group("reward")
        self.reward_bit_counts = np.zeros(self._reward_slice.stop - self._reward_slice.start, dtype=np.int64)
        self.reward_bit_steps = 0

    # -- stable-baselines3's calls -----------------------------------------------------------

    def get_env(self):
        """The Gymnasium environment (``world.env``)."""
        return self.world.env

    def learn(self, total_timesteps: int, callback: Optional[Callable] = None, progress_bar: bool = False,
              reset_num_timesteps: bool = True) -> "SLearner":
        """Run the agent on the environment for ``total_timesteps`` steps; return ``self``.

        The first call resets the environment (with ``seed``); later calls continue the episode
        where the last one stopped. ``reset_num_timesteps`` is accepted for SB3's signature;
        ``num_timesteps`` always counts every step learned. ``progress_bar`` needs tqdm (the
        ``lab`` extra).
        """
        if not isinstance(total_timesteps, numbers.Integral) or isinstance(total_timesteps, bool) \
                or total_timesteps < 0:
            raise ValueError(f"total_timesteps: expected an int >= 0, got {total_timesteps!r}")
        if callback is not None and not callable(callback):
            raise ValueError(f"callback: expected a callable (learner) -> bool or None, got {callback!r}")
        if not isinstance(progress_bar, bool):
            raise ValueError(f"progress_bar: expected a bool, got {progress_bar!r}")
        del reset_num_timesteps  # num_timesteps counts every learned step (see the docstring)
        with self._lock:
            bar = None
            if progress_bar:
                tqdm = lab_import("tqdm", "SLearner.learn(progress_bar=True)").tqdm
                bar = tqdm(total=int(total_timesteps), unit="step", desc="SLearner", mininterval=0.5)
            self._policy = None  # the next predict() copies the agent as it is then
            world, agent = self.world, self.agent
            if self._state is None:
                self._state = world.reset(seed=self.seed)
                agent.reset()
            state = self._state
            try:
                for _ in range(int(total_timesteps)):
                    state = world.step(agent.step(state))
                    self._state = state
                    self.num_timesteps += 1
                    self._count_episode(world.info)
                    if not world.info.get("reset"):
                        self.reward_bit_counts += state[self._reward_slice]
                        self.reward_bit_steps += 1
                    if bar is not None:
                        bar.update(1)
                    if callback is not None and callback(self) is False:
                        break
            finally:
                if bar is not None:
                    bar.close()
            return self

    def _count_episode(self, info) -> None:
        if info.get("reset"):
            return  # the step that starts a new episode takes no action (GymWorld's doc)
        self._episode_return += float(info["reward"])
        self._episode_length += 1
        if info["terminated"] or info["truncated"]:
            self.episode_returns.append(self._episode_return)
            self.episode_lengths.append(self._episode_length)
            self._episode_return, self._episode_length = 0.0, 0

    def predict(self, observation, state=None, episode_start=None,
                deterministic: bool = True) -> Tuple[Union[int, np.ndarray], None]:
        """The action for ``observation``, and None (SB3's recurrent state, unused).

        ``episode_start`` True (or a one-element array holding True) starts a new episode:
        the copy forgets its history. See the class docstring for what the copy is.

        The state given to the copy is the observation's bits, the last predicted action in the
        command bits, and the reward bits as they were in most of the states ``learn`` saw
        (SB3's ``predict`` is not given the reward). On CartPole, which pays 1 at every step,
        the "positive" bit is then set, as in every state the agent learned from; without it no
        learned sequence would match.
        """
        with self._lock:
            if self._policy is None:
                self._policy = Agent.from_bytes(self.agent.to_bytes())
                self._policy_deterministic: Optional[bool] = None
                self._last_command = None
            policy = self._policy
            if deterministic != self._policy_deterministic:
                policy.planner.exploration = 0.0 if deterministic else self.agent.planner.exploration
                self._policy_deterministic = bool(deterministic)
            if episode_start is not None and bool(np.asarray(episode_start).reshape(-1)[0]):
                policy.reset()
                self._last_command = None
            bits = np.zeros(self.world.n_bits, dtype=bool)
            observed = self.world.encode_observation(observation)
            bits[: observed.size] = observed
            if self.reward_bit_steps:
                bits[self._reward_slice] = 2 * self.reward_bit_counts > self.reward_bit_steps
            if self._last_command is not None:
                bits |= self._last_command
            command = np.array(policy.step(bits), dtype=bool)
            self._last_command = command
            return self.world.action_for(command), None

    # -- files ---------------------------------------------------------------------------------

    def save(self, path) -> None:
        """Write the learner to ``path``: the agent file and what rebuilds the world (a zip
        archive; docs/file-formats.md). The environment itself is not saved: pass one to
        :meth:`load` unless it was made from an id."""
        with self._lock:
            if not all(math.isfinite(r) for r in self.episode_returns):
                raise ValueError("SLearner.save: an episode's return is not finite; the file could not be loaded")
            spec = getattr(self.world.env, "spec", None)
            meta = {"format": _FORMAT, "version": _VERSION, "env_id": getattr(spec, "id", None),
                    "world_options": self._world_options, "num_timesteps": self.num_timesteps,
                    "seed": self.seed, "preset": self.preset,
                    "episode_returns": self.episode_returns, "episode_lengths": self.episode_lengths,
                    "reward_bit_counts": [int(c) for c in self.reward_bit_counts],
                    "reward_bit_steps": self.reward_bit_steps}
            buffer = io.BytesIO()
            with zipfile.ZipFile(buffer, "w", compression=zipfile.ZIP_STORED) as archive:
                archive.writestr(_META_MEMBER, json.dumps(meta, allow_nan=False))
                archive.writestr(_AGENT_MEMBER, self.agent.to_bytes())
            _write_file(path, buffer.getvalue())

    @classmethod
    def load(cls, path, env: Union[gymnasium.Env, str, None] = None) -> "SLearner":
        """The learner saved at ``path`` by :meth:`save`. ``env`` (an Env or an id) replaces the
        saved environment id; needed when the saved environment had none, or when its id has a
        module part ("module:id", which loading would import). ValueError for a file that is not
        a learner file, or whose parts disagree; OSError for one that cannot be read.

        The environment's state is not in the file: the first ``learn`` after loading resets it
        with the saved seed, so a loaded learner meets the episodes it met first again (its
        agent remembers them). ``agent_options`` are not saved: the agent file holds the agent."""
        mode = os.stat(path).st_mode
        if not stat.S_ISREG(mode):
            raise OSError(f"cannot load '{os.fspath(path)}': it is not a regular file")
        if os.path.getsize(path) > _MAX_FILE_BYTES:
            raise ValueError(f"'{os.fspath(path)}': larger than an SLearner file may be")
        meta, agent_bytes = cls._read_archive(path)
        if env is None:
            saved_id: Optional[str] = meta["env_id"]
            if saved_id is None:
                raise ValueError("the saved environment had no id: pass env= to SLearner.load")
            if ":" in saved_id:  # "module:id" would import a module the file names
                raise ValueError(f"SLearner file: its environment id {saved_id!r} names a module to import; "
                                 "make the environment yourself and pass env=")
            env = saved_id
        try:
            world = GymWorld(env, seed=meta["seed"], **meta["world_options"])
        except TypeError as error:  # an option this GymWorld does not take
            raise ValueError(f"SLearner file: its world options do not fit GymWorld ({error})") from None
        except gymnasium.error.Error as error:  # an id Gymnasium does not know
            raise ValueError(f"SLearner file: cannot make its environment ({error}); pass env=") from None
        agent = Agent.from_bytes(agent_bytes)
        if agent.n_bits != world.n_bits or not np.array_equal(agent.command_mask, world.command_mask):
            raise ValueError(f"SLearner file: its agent has {agent.n_bits} bits, the environment's world "
                             f"{world.n_bits} (or other command bits): not the environment it learned")
        learner = cls.__new__(cls)
        learner.world, learner.agent = world, agent
        learner._world_options = meta["world_options"]
        learner.seed, learner.preset, learner.agent_options = meta["seed"], meta["preset"], {}
        learner._init_common()
        learner.num_timesteps = meta["num_timesteps"]
        learner.episode_returns = meta["episode_returns"]
        learner.episode_lengths = meta["episode_lengths"]
        counts = meta["reward_bit_counts"]
        if len(counts) != learner.reward_bit_counts.size or any(c > meta["reward_bit_steps"] for c in counts):
            raise ValueError("SLearner file: 'reward_bit_counts' does not fit its world's reward bits or "
                             "'reward_bit_steps'")
        learner.reward_bit_counts = np.array(counts, dtype=np.int64)
        learner.reward_bit_steps = meta["reward_bit_steps"]
        return learner

    @staticmethod
    def _read_archive(path) -> Tuple[dict, bytes]:
        """The checked description and the agent file's bytes of an SLearner file."""
        try:
            with zipfile.ZipFile(path) as archive:
                infos = {info.filename: info for info in archive.infolist()}
                if sorted(infos) != sorted((_AGENT_MEMBER, _META_MEMBER)):
                    raise ValueError(f"SLearner file: expected the members {_AGENT_MEMBER} and {_META_MEMBER}, "
                                     f"found {', '.join(sorted(infos)) or 'none'}")
                if infos[_META_MEMBER].file_size > _MAX_META_BYTES or \
                        infos[_AGENT_MEMBER].file_size > _MAX_FILE_BYTES:
                    raise ValueError("SLearner file: a member is larger than it may be")
                meta_bytes = archive.read(_META_MEMBER)
                agent_bytes = archive.read(_AGENT_MEMBER)
        except (zipfile.BadZipFile, zipfile.LargeZipFile, EOFError, NotImplementedError) as error:
            raise ValueError(f"'{os.fspath(path)}' is not an SLearner file ({error})") from None
        try:
            meta = json.loads(meta_bytes.decode("utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError, RecursionError) as error:
            raise ValueError(f"SLearner file: unreadable description ({error})") from None
        return SLearner._checked_meta(meta), agent_bytes

    @staticmethod
    def _checked_meta(meta) -> dict:
        """``meta`` if every field has its kind, else ValueError naming the field."""
        if not isinstance(meta, dict) or meta.get("format") != _FORMAT:
            raise ValueError("SLearner file: not an SLearner description")
        if meta.get("version") != _VERSION:
            raise ValueError(f"SLearner file: version {meta.get('version')!r}; this becca-cpp reads version "
                             f"{_VERSION}")

        def integer(value, low):
            return isinstance(value, int) and not isinstance(value, bool) and low <= value <= 2 ** 62

        checks = {
            "env_id": lambda v: v is None or isinstance(v, str),
            "world_options": lambda v: isinstance(v, dict) and set(v) <= set(_WORLD_OPTIONS),
            "num_timesteps": lambda v: integer(v, 0),
            "seed": lambda v: v is None or integer(v, 0),
            "preset": lambda v: isinstance(v, str),
            "episode_returns": lambda v: isinstance(v, list) and all(
                isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) for x in v),
            "episode_lengths": lambda v: isinstance(v, list) and all(integer(x, 0) for x in v),
            "reward_bit_counts": lambda v: isinstance(v, list) and all(integer(x, 0) for x in v),
            "reward_bit_steps": lambda v: integer(v, 0),
        }
        for name, ok in checks.items():
            if name not in meta or not ok(meta[name]):
                raise ValueError(f"SLearner file: field {name!r} is missing or of the wrong kind")
        if len(meta["episode_returns"]) != len(meta["episode_lengths"]):
            raise ValueError("SLearner file: 'episode_returns' and 'episode_lengths' differ in length")
        return meta

    def __repr__(self) -> str:
        return f"SLearner({self.world!r}, num_timesteps={self.num_timesteps})"
