"""Any Gymnasium environment as a World for the S-Learning Agent.

:class:`GymWorld` turns observations, reward and episode end into one bit state, and command
bits into Gymnasium actions, so :func:`becca_cpp.run`, :class:`becca_cpp.Agent` and the
baselines run on it unchanged. The encoding is written out in docs/gym.md.
"""

from __future__ import annotations

from typing import Any, Dict, List, Optional, Sequence, Tuple, Union, cast

import gymnasium
import numpy as np
from gymnasium import spaces

# MAX_BITS: the engine's limit on state length (n_bits 1..MAX_BITS), also an attribute here.
from .._core import MAX_BITS
from ..commands import as_command_mask, single_bit_commands

__all__ = ["GymWorld", "SUPPORTED_OBSERVATION_SPACES", "SUPPORTED_ACTION_SPACES", "REWARD_BITS", "HAZARDS"]

SUPPORTED_OBSERVATION_SPACES = ("Discrete", "MultiBinary", "MultiDiscrete", "Box", "Tuple", "Dict")
SUPPORTED_ACTION_SPACES = ("Discrete", "MultiBinary")

#: Reward bits GymWorld can add, by name: the test applied to the step's reward.
REWARD_BITS = {
    "positive": lambda r: r > 0,
    "negative": lambda r: r < 0,
    "zero": lambda r: r == 0,
}

#: Hazard conditions GymWorld can set its ``hazard`` bit on, by name (besides the threshold form
#: ``("below", t)`` or a number ``t``: reward < t): the test applied to (reward, terminated).
HAZARDS = {
    "terminated": lambda reward, terminated: terminated,
    "negative": lambda reward, terminated: reward < 0,
}
_DEFAULT_GOAL = ("positive",)  # (the default goal, told apart from the same tuple given explicitly)
_END_BITS = ("terminated", "truncated")


def _checked_goal(goal, reward_bits) -> Optional[Tuple[str, ...]]:
    """The goal option as a tuple of bit names, or None; ValueError naming ``goal``."""
    if goal is None:
        return None
    if goal is _DEFAULT_GOAL and "positive" not in reward_bits:
        return None  # the default goal needs the "positive" reward bit; without it, no goal (goal_mask raises)
    names = (goal,) if isinstance(goal, str) else goal
    try:
        names = tuple(names)
    except TypeError:
        raise ValueError(f"goal: expected None, a bit name or a sequence of them, got {goal!r}") from None
    known = tuple(reward_bits) + _END_BITS
    bad = [n for n in names if not isinstance(n, str) or n not in known]
    if not names or bad or len(set(names)) != len(names):
        raise ValueError(f"goal: expected None or distinct names of this world's bits ({', '.join(known)}; a reward "
                         f"bit must also be in reward_bits), got {goal!r}")
    return names


def _checked_hazards(hazards) -> Tuple[Any, ...]:
    """The hazards option as a tuple of names and ("below", t) pairs; ValueError naming ``hazards``."""
    if hazards is None:
        return ()
    if isinstance(hazards, str) or isinstance(hazards, (int, float, np.integer, np.floating)):
        hazards = (hazards,)
    if isinstance(hazards, (tuple, list)) and len(hazards) == 2 and hazards[0] == "below":
        hazards = (hazards,)  # hazards=("below", -50): one threshold
    try:
        entries = tuple(hazards)
    except TypeError:
        raise ValueError(f"hazards: expected a sequence of {', '.join(HAZARDS)}, (\"below\", t) or numbers t, "
                         f"got {hazards!r}") from None
    out: List[Any] = []
    for entry in entries:
        if isinstance(entry, str) and entry in HAZARDS:
            out.append(entry)
            continue
        threshold = None
        if isinstance(entry, (int, float, np.integer, np.floating)) and not isinstance(entry, (bool, np.bool_)):
            threshold = float(entry)
        elif (isinstance(entry, (tuple, list)) and len(entry) == 2 and entry[0] == "below"
              and isinstance(entry[1], (int, float, np.integer, np.floating)) and not isinstance(entry[1], (bool, np.bool_))):
            threshold = float(entry[1])
        if threshold is None or np.isnan(threshold):
            raise ValueError(f"hazards: {entry!r} is not a hazard; expected {', '.join(HAZARDS)}, (\"below\", t) or a "
                             "number t (a step whose reward is below t), t not NaN")
        out.append(("below", threshold))
    if len(set(out)) != len(out):
        raise ValueError(f"hazards: an entry is given twice in {hazards!r}")
    return tuple(out)



def _space_name(space: spaces.Space) -> str:
    return str(space)


def _per_dim(value, n: int, name: str, integer: bool) -> np.ndarray:
    """``value`` (a scalar or n values) as an array of n, validated."""
    array = np.asarray(value, dtype=float).reshape(-1)
    if array.size == 1:
        array = np.full(n, array[0])
    if array.size != n:
        raise ValueError(f"{name}: expected one value or {n} (one per Box dimension), got {array.size}")
    if integer and (not np.all(np.isfinite(array)) or np.any(array != np.round(array)) or np.any(array < 1)
                    or np.any(array > MAX_BITS)):
        raise ValueError(f"{name}: expected positive integers of at most {MAX_BITS} (the engine's bits), "
                         f"got {value!r}")
    return array.astype(np.int64) if integer else array


def _checked_seed(seed) -> Optional[int]:
    """``seed`` if it is None or an int >= 0 (Gymnasium's rule), else ValueError naming it."""
    if seed is not None and (not isinstance(seed, (int, np.integer)) or isinstance(seed, bool) or seed < 0):
        raise ValueError(f"seed: expected an int >= 0 or None, got {seed!r}")
    return None if seed is None else int(seed)


def _check_shape(value: np.ndarray, space: spaces.Space, name: str) -> None:
    """ValueError naming the space and the observation's shape unless ``value`` has as many
    entries as the space (it is read flattened, in C order)."""
    if value.size != int(np.prod(cast(Tuple[int, ...], space.shape))):
        raise ValueError(f"{name}: the environment returned an observation of shape {value.shape} for "
                         f"the space {_space_name(space)} (shape {space.shape})")


def _check_bits(count: int, name: str) -> None:
    """Refuse an encoding of more than MAX_BITS bits before anything of that size is built
    (a huge ``bins`` or Discrete(n) must raise ValueError, not MemoryError)."""
    if count > MAX_BITS:
        raise ValueError(f"GymWorld: {name} alone needs {count} bits, more than the engine's {MAX_BITS}; "
                         "use fewer bins or a smaller observation (e.g. a gymnasium observation wrapper)")


class _Encoder:
    """One observation leaf: how many bits it takes, its layout groups, how to encode it."""

    def __init__(self, n_bits: int, groups: List[Dict[str, Any]]):
        self.n_bits = n_bits
        self.groups = groups  # offsets relative to the encoder's first bit

    def encode(self, value, out: np.ndarray) -> None:  # out: this encoder's slice of the state
        raise NotImplementedError


class _DiscreteEncoder(_Encoder):
    """Discrete(n, start): one-hot over n bits."""

    def __init__(self, space: spaces.Discrete, name: str):
        self.start = int(space.start)
        n = int(space.n)
        _check_bits(n, f"observation {name!r}")
        super().__init__(n, [{"name": name, "start": 0, "stop": n, "kind": "sensor",
                              "encoding": "one-hot", "values": list(range(self.start, self.start + n))}])

    def encode(self, value, out):
        index = int(value) - self.start
        if not 0 <= index < out.size:  # a negative index would set another value's bit
            raise ValueError(f"GymWorld: observation {self.groups[0]['name']!r}: {value!r} is outside its "
                             f"space ({self.start}..{self.start + out.size - 1})")
        out[index] = True


class _MultiDiscreteEncoder(_Encoder):
    """MultiDiscrete(nvec): one one-hot group per entry."""

    def __init__(self, space: spaces.MultiDiscrete, name: str):
        self.nvec = np.asarray(space.nvec, dtype=np.int64).reshape(-1)
        _check_bits(int(self.nvec.sum()), f"observation {name!r}")
        self.start = np.asarray(getattr(space, "start", np.zeros_like(space.nvec)), dtype=np.int64).reshape(-1)
        self.offsets = np.concatenate([[0], np.cumsum(self.nvec)[:-1]])
        groups = [{"name": f"{name}[{i}]", "start": int(o), "stop": int(o + n), "kind": "sensor",
                   "encoding": "one-hot", "values": list(range(int(s), int(s + n)))}
                  for i, (o, n, s) in enumerate(zip(self.offsets, self.nvec, self.start))]
        super().__init__(int(self.nvec.sum()), groups)

    def encode(self, value, out):
        index = np.asarray(value, dtype=np.int64).reshape(-1) - self.start
        if index.shape != self.nvec.shape or np.any(index < 0) or np.any(index >= self.nvec):
            # out of range, an entry would set a bit of another entry's group
            raise ValueError(f"GymWorld: MultiDiscrete observation {value!r} is outside its space "
                             f"(nvec {self.nvec.tolist()}, start {self.start.tolist()})")
        out[self.offsets + index] = True


class _MultiBinaryEncoder(_Encoder):
    """MultiBinary(n or shape): the bits themselves, flattened in C order."""

    def __init__(self, space: spaces.MultiBinary, name: str):
        n = int(np.prod(space.shape))
        _check_bits(n, f"observation {name!r}")
        self.space, self.name = space, name
        super().__init__(n, [{"name": name, "start": 0, "stop": n, "kind": "sensor", "encoding": "bits"}])

    def encode(self, value, out):
        bits = np.asarray(value)
        _check_shape(bits, self.space, self.name)
        out[:] = bits.reshape(-1) != 0


class _BoxEncoder(_Encoder):
    """Box: each dimension (flattened, C order) one-hot in ``bins`` equal-width bins between
    its bounds, plus, with ``fine_bins``, a second one-hot in ``fine_bins`` bins over the same
    range (Table I encodes the joint angles so: 11 coarse and 55 fine bins). Values outside the
    bounds fall into the end bins."""

    def __init__(self, space: spaces.Box, name: str, bins, fine_bins, low, high):
        shape = space.shape
        n = int(np.prod(shape))
        self.space, self.name = space, name
        self.low = np.asarray(space.low, dtype=float).reshape(-1).copy()
        self.high = np.asarray(space.high, dtype=float).reshape(-1).copy()
        for given, target, label in ((low, self.low, "low"), (high, self.high, "high")):
            if given is None:
                continue
            values = np.asarray(given, dtype=float)
            try:
                values = np.broadcast_to(values, shape).reshape(-1)
            except ValueError:
                values = _per_dim(values, n, label, integer=False)
            finite = ~np.isnan(values)  # NaN: keep the space's bound for that dimension
            target[finite] = values[finite]
        unbounded = np.flatnonzero(~(np.isfinite(self.low) & np.isfinite(self.high)))
        if unbounded.size:
            raise ValueError(
                f"GymWorld: Box observation {name!r}: dimension(s) {unbounded.tolist()} are unbounded "
                f"(low {self.low[unbounded].tolist()}, high {self.high[unbounded].tolist()}); "
                "give finite bounds with low=/high= (a scalar or one value per dimension, NaN = "
                "keep the space's bound)")
        if np.any(self.high <= self.low):
            bad = np.flatnonzero(self.high <= self.low).tolist()
            raise ValueError(f"GymWorld: Box observation {name!r}: high must exceed low in dimension(s) {bad}")
        with np.errstate(over="ignore"):
            wide = np.flatnonzero(~np.isfinite(self.high - self.low))
        if wide.size:  # the bins' edges would be NaN and every value fall in bin 0
            raise ValueError(f"GymWorld: Box observation {name!r}: high - low overflows a float in dimension(s) "
                             f"{wide.tolist()}; give narrower bounds with low=/high=")
        self.bins = _per_dim(bins, n, "bins", integer=True)
        self.fine_bins = None if fine_bins is None else _per_dim(fine_bins, n, "fine_bins", integer=True)
        _check_bits(int(self.bins.sum()) + (0 if self.fine_bins is None else int(self.fine_bins.sum())),
                    f"observation {name!r} with bins={bins!r}, fine_bins={fine_bins!r}")
        groups, offset = [], 0
        coarse_offsets: List[int] = []
        fine_offsets: List[int] = []
        for d in range(n):
            label = f"{name}[{d}]" if n > 1 else name
            for kind, count, offsets in (("coarse", self.bins[d], coarse_offsets),
                                         ("fine", None if self.fine_bins is None else self.fine_bins[d],
                                          fine_offsets)):
                if count is None:
                    continue
                edges = np.linspace(self.low[d], self.high[d], int(count) + 1)
                groups.append({"name": f"{label}_{kind}" if self.fine_bins is not None else label,
                               "start": offset, "stop": offset + int(count), "kind": "sensor",
                               "encoding": "one-hot", "edges": edges.tolist()})
                offsets.append(offset)
                offset += int(count)
        self.coarse_offsets = np.asarray(coarse_offsets, dtype=np.int64)
        self.fine_offsets = np.asarray(fine_offsets, dtype=np.int64)
        super().__init__(offset, groups)

    def _bin(self, x: np.ndarray, bins: np.ndarray) -> np.ndarray:
        scaled = (x - self.low) / (self.high - self.low) * bins
        scaled = np.nan_to_num(scaled, nan=0.0, posinf=np.inf, neginf=-np.inf)
        return np.clip(np.floor(scaled), 0, bins - 1).astype(np.int64)

    def encode(self, value, out):
        x = np.asarray(value, dtype=float)
        _check_shape(x, self.space, self.name)
        x = x.reshape(-1)
        bits = [self.coarse_offsets + self._bin(x, self.bins)]
        if self.fine_bins is not None:
            bits.append(self.fine_offsets + self._bin(x, self.fine_bins))
        nan = np.isnan(x)
        for on in bits:
            out[on[~nan] if nan.any() else on] = True  # a NaN reading sets no bit of its dimension


class _CompositeEncoder(_Encoder):
    """Tuple / Dict: the parts' encodings one after the other (Dict: in the space's key order)."""

    def __init__(self, parts: List[Tuple[Any, _Encoder]]):
        self.parts = []
        groups, offset = [], 0
        for key, encoder in parts:
            self.parts.append((key, encoder, offset))
            for g in encoder.groups:
                groups.append(dict(g, start=g["start"] + offset, stop=g["stop"] + offset))
            offset += encoder.n_bits
        super().__init__(offset, groups)

    def encode(self, value, out):
        for key, encoder, offset in self.parts:
            try:
                part = value[key]
            except (KeyError, IndexError, TypeError):
                raise ValueError(f"observation: the environment returned {type(value).__name__} without the part "
                                 f"{key!r} its space has ({len(self.parts)} parts)") from None
            encoder.encode(part, out[offset: offset + encoder.n_bits])


def _unsupported(what: str, space: spaces.Space, supported: Sequence[str], hint: str = "") -> ValueError:
    return ValueError(f"GymWorld: {what} space {_space_name(space)} is not supported; supported "
                      f"{what} spaces: {', '.join(supported)}{hint}")


def _encoder(space: spaces.Space, name: str, bins, fine_bins, low, high) -> _Encoder:
    if isinstance(space, spaces.Discrete):
        return _DiscreteEncoder(space, name)
    if isinstance(space, spaces.MultiBinary):
        return _MultiBinaryEncoder(space, name)
    if isinstance(space, spaces.MultiDiscrete):
        return _MultiDiscreteEncoder(space, name)
    if isinstance(space, spaces.Box):
        return _BoxEncoder(space, name, bins, fine_bins, low, high)
    if isinstance(space, spaces.Tuple):
        if low is not None or high is not None:
            raise ValueError("low/high: only for a Box observation space; wrap the Tuple/Dict "
                             "environment (e.g. gymnasium.wrappers.TransformObservation) to bound its Box parts")
        return _CompositeEncoder([(i, _encoder(s, f"{name}[{i}]", bins, fine_bins, None, None))
                                  for i, s in enumerate(space.spaces)])
    if isinstance(space, spaces.Dict):
        if low is not None or high is not None:
            raise ValueError("low/high: only for a Box observation space; wrap the Tuple/Dict "
                             "environment (e.g. gymnasium.wrappers.TransformObservation) to bound its Box parts")
        return _CompositeEncoder([(k, _encoder(s, f"{name}.{k}", bins, fine_bins, None, None))
                                  for k, s in space.spaces.items()])
    raise _unsupported("observation", space, SUPPORTED_OBSERVATION_SPACES)


class GymWorld:
    """A Gymnasium environment as a :class:`becca_cpp.World`.

    Parameters
    ----------
    env : gymnasium.Env or str
        The environment, or an id for ``gymnasium.make`` (made with default arguments).
    bins : int or one int per Box dimension, default 10
        Coarse one-hot bins per dimension of a Box observation (10, as Table I's target
        position; docs/gym.md).
    fine_bins : int, one per dimension, or None, default None
        A second, finer one-hot per Box dimension over the same range (Table I's coarse +
        fine joint angles: 11 and 55 bins). None: coarse only.
    low, high : float, one per Box dimension, or None, default None
        Bounds of a Box observation, overriding the space's (NaN entries keep the space's
        bound). Required for unbounded dimensions (e.g. CartPole's velocities), else ValueError.
    reward_bits : sequence of names, default ("positive",)
        One state bit per name, set when the step's reward passes its test: "positive"
        (reward > 0), "negative" (< 0), "zero" (== 0).
    seed : int or None, default None
        Seed of the first ``env.reset`` when :meth:`reset` is called without one. Later
        transparent resets continue the environment's own random generator, so a seeded run
        is reproducible.
    default_action : int or None, default None
        Discrete action space: the action taken for a command with no bit set; None: the
        space's first action, ``start`` (0 for Discrete(n), 3 for Discrete(2, start=3)).
    goal : None, a bit name or a sequence of them, default ("positive",)
        The world's goal, what :meth:`goal_mask` returns with no argument (and so
        ``Agent.for_world``'s goal): the names of state bits, a reward bit (it must be in
        ``reward_bits``) or "terminated" / "truncated"; several names: any of them. None: no goal.
    hazards : sequence, default ()
        What sets the state's ``hazard`` bit (present only when ``hazards`` is not empty; what
        :meth:`hazard_mask` returns, and so ``Agent.for_world``'s hazard): "terminated" (the
        episode ended by termination), "negative" (reward < 0), ``("below", t)`` or a number
        ``t`` (reward < t, e.g. CliffWalking's -100 at the cliff with ``("below", -50)``). Any of
        them. A step whose state satisfies the goal is never a hazard.

    The state (``n_bits`` bits) holds, in this order (see :meth:`layout`): the observation
    encoding, the reward bits, the episode-end bits ``terminated`` and ``truncated``, and the
    command bits (Discrete(n): n bits, one per action; MultiBinary(n): n bits, the action
    itself). :meth:`step` maps a command to an action: Discrete: the lowest set command bit,
    no bit -> ``default_action``; MultiBinary: the bits as they are. A returned state's command
    bits are the action actually taken (one-hot for Discrete).

    Episodes: when a step terminates or truncates the episode, the state it returns shows the
    final observation with the reward and episode-end bits set. The *next* :meth:`step` does not
    act: it resets the environment and returns the new episode's first observation (reward,
    episode-end and command bits clear; ``info["reset"]`` True), ignoring its command. So an
    episode boundary costs the agent one iteration and the engine sees it as a command-free
    transition.
    """

    def __init__(self, env: Union[gymnasium.Env, str], bins=10, fine_bins=None, low=None, high=None,
                 reward_bits: Sequence[str] = ("positive",), seed: Optional[int] = None,
                 default_action: Optional[int] = None, goal=_DEFAULT_GOAL, hazards=()):
        if isinstance(env, str):
            env = gymnasium.make(env)
        if not isinstance(env, gymnasium.Env):
            raise ValueError(f"env: expected a gymnasium.Env or an environment id, got {env!r}")
        self.env = env
        self.seed = _checked_seed(seed)

        action_space = env.action_space
        if isinstance(action_space, spaces.Discrete):
            n_commands = int(action_space.n)
            if default_action is None:
                default_action = int(action_space.start)
            if not isinstance(default_action, (int, np.integer)) or isinstance(default_action, bool) \
                    or not action_space.contains(int(default_action)):
                raise ValueError(f"default_action: expected an action of {_space_name(action_space)}, "
                                 f"got {default_action!r}")
        elif isinstance(action_space, spaces.MultiBinary):
            if len(action_space.shape) != 1:
                raise ValueError(f"GymWorld: action space {_space_name(action_space)}: only 1-D MultiBinary "
                                 "actions are supported")
            n_commands = int(action_space.shape[0])
        else:
            hint = (" (a Box action space can be discretized with gymnasium.wrappers.DiscretizeAction)"
                    if isinstance(action_space, spaces.Box) else "")
            raise _unsupported("action", action_space, SUPPORTED_ACTION_SPACES, hint)
        self.default_action = None if default_action is None else int(default_action)

        self._encoder = _encoder(env.observation_space, "observation", bins, fine_bins, low, high)
        reward_bits = (reward_bits,) if isinstance(reward_bits, str) else tuple(reward_bits)
        unknown = [r for r in reward_bits if r not in REWARD_BITS]
        if unknown or len(set(reward_bits)) != len(reward_bits):
            raise ValueError(f"reward_bits: expected distinct names from {', '.join(REWARD_BITS)}, "
                             f"got {reward_bits!r}")
        self.reward_bits = reward_bits
        self.goal = _checked_goal(goal, reward_bits)
        self._default_goal_missing = goal is _DEFAULT_GOAL and self.goal is None
        self.hazards = _checked_hazards(hazards)

        # Bit layout: observation | reward | terminated, truncated | hazard (with hazards) | commands.
        self._reward_start = self._encoder.n_bits
        self._end_start = self._reward_start + len(reward_bits)
        self._hazard_bit = self._end_start + 2 if self.hazards else None
        self._command_start = self._end_start + 2 + (1 if self.hazards else 0)
        self.n_bits = self._command_start + n_commands
        if self.n_bits > MAX_BITS:
            raise ValueError(f"GymWorld: the encoding needs {self.n_bits} bits ({self._encoder.n_bits} for the "
                             f"observation), more than the engine's {MAX_BITS}; use fewer bins or a "
                             "smaller observation (e.g. a gymnasium observation wrapper)")
        mask = np.zeros(self.n_bits, dtype=bool)
        mask[self._command_start:] = True
        self.command_mask = as_command_mask(mask)
        self.command_mask.setflags(write=False)

        self.info: Dict[str, Any] = {}
        self.state: Optional[np.ndarray] = None
        self.episode = -1           # index of the current episode (0 after the first reset)
        self.episode_step = 0       # steps taken in the current episode
        self._needs_reset = True    # before the first reset, and after an episode ended
        self._reset_count = 0

    # --- the World protocol ---------------------------------------------------------------

    def reset(self, seed: Optional[int] = None) -> np.ndarray:
        """Reset the environment and return the first state (no reward, end or command bits).

        ``seed`` is passed to ``env.reset``; without one, the first reset uses the
        constructor's ``seed`` and later ones continue the environment's random generator.
        """
        seed = _checked_seed(seed)
        if seed is None and self._reset_count == 0:
            seed = self.seed
        observation, env_info = self.env.reset(seed=None if seed is None else int(seed))
        self._reset_count += 1
        self.episode += 1
        self.episode_step = 0
        self._needs_reset = False
        self.state = self._state(observation, reward=0.0, terminated=False, truncated=False, action=None)
        self.info = self._info(observation, 0.0, False, False, None, env_info, reset=True)
        return self.state.copy()

    def step(self, command) -> np.ndarray:
        """Carry out ``command`` (bool array of n_bits, only command bits set); return the state.

        After a step that ended the episode this resets the environment instead (the command
        is not carried out) and returns the new episode's first state; see the class doc.
        """
        if self.state is None:
            raise RuntimeError("GymWorld: call reset() before step()")
        command = np.asarray(command)
        if command.shape != (self.n_bits,):
            raise ValueError(f"command: expected {self.n_bits} bits, got shape {command.shape}")
        if command.dtype != bool:
            # As the engine: 0/1 values only (bool, integer, or floats equal to 0.0 / 1.0).
            if command.dtype.kind not in "iuf" or not np.isin(command, (0, 1)).all():
                raise ValueError(f"command: expected a bool array (or 0/1 values), got dtype {command.dtype} "
                                 "with values other than 0 and 1")
            command = command.astype(bool)
        if np.any(command & ~self.command_mask):
            raise ValueError("command: sets bits outside the command mask")
        if self._needs_reset:
            return self.reset()
        action = self.action_for(command)
        observation, reward, terminated, truncated, env_info = self.env.step(action)
        reward = float(reward)
        terminated, truncated = bool(terminated), bool(truncated)
        self.episode_step += 1
        self._needs_reset = terminated or truncated
        self.state = self._state(observation, reward, terminated, truncated, action)
        self.info = self._info(observation, reward, terminated, truncated, action, env_info, reset=False)
        return self.state.copy()

    # --- optional World members -------------------------------------------------------------

    def commands(self) -> np.ndarray:
        """The action set for bc.Agent / the baselines, a (n_commands, n_bits) bool array.

        Discrete(n): n rows, row i sets only action i's bit (no no-op row: every Gymnasium
        step takes an action). MultiBinary(n): the all-zero action, then each single bit
        (:func:`becca_cpp.single_bit_commands`).
        """
        if isinstance(self.env.action_space, spaces.Discrete):
            return single_bit_commands(self.command_mask)[1:]
        return single_bit_commands(self.command_mask)

    def goal_mask(self, bit: Optional[str] = None) -> Optional[np.ndarray]:
        """The world's goal (``bit`` None): a bool mask (n_bits,) of its one bit, or a (k, n_bits)
        array of masks for a goal of k bits, or None with ``goal=None``. With ``bit``: the mask
        of that one bit, a reward bit ("positive": reward > 0, ...) or an episode-end bit
        ("terminated", "truncated")."""
        if bit is None:
            if self._default_goal_missing:
                bit = "positive"  # ValueError below, as before the goal option
            elif self.goal is None:
                return None
            elif len(self.goal) > 1:
                return np.stack([cast(np.ndarray, self.goal_mask(name)) for name in self.goal])
            else:
                bit = self.goal[0]
        mask = np.zeros(self.n_bits, dtype=bool)
        if bit in self.reward_bits:
            mask[self._reward_start + self.reward_bits.index(bit)] = True
        elif bit in ("terminated", "truncated"):
            mask[self._end_start + (0 if bit == "terminated" else 1)] = True
        else:
            raise ValueError(f"goal_mask: no bit {bit!r}; this world has reward bits "
                             f"{', '.join(self.reward_bits) or 'none'} and terminated, truncated")
        return mask

    def hazard_mask(self) -> Optional[np.ndarray]:
        """The mask (n_bits,) of the ``hazard`` bit, or None when the world has no hazards."""
        if self._hazard_bit is None:
            return None
        mask = np.zeros(self.n_bits, dtype=bool)
        mask[self._hazard_bit] = True
        return mask

    def layout(self) -> List[Dict[str, Any]]:
        """The state's groups in bit order: dicts with name, start, stop, kind and, for
        observation groups, encoding ("one-hot" or "bits") and edges (Box) or values."""
        groups = [dict(g) for g in self._encoder.groups]
        groups.append({"name": "reward", "start": self._reward_start, "stop": self._end_start,
                       "kind": "reward", "bits": list(self.reward_bits)})
        groups.append({"name": "episode_end", "start": self._end_start, "stop": self._end_start + 2,
                       "kind": "episode_end", "bits": ["terminated", "truncated"]})
        if self._hazard_bit is not None:
            groups.append({"name": "hazard", "start": self._hazard_bit, "stop": self._hazard_bit + 1,
                           "kind": "hazard", "bits": [repr(h) if not isinstance(h, str) else h for h in self.hazards]})
        groups.append({"name": "command", "start": self._command_start, "stop": self.n_bits, "kind": "command"})
        return groups

    def group(self, name: str) -> slice:
        """The slice of the state holding group ``name`` (a name of :meth:`layout`)."""
        for g in self.layout():
            if g["name"] == name:
                return slice(g["start"], g["stop"])
        raise KeyError(f"no state group named {name!r}")

    def action_for(self, command) -> Union[int, np.ndarray]:
        """The Gymnasium action a command stands for (see the class doc)."""
        bits = np.asarray(command, dtype=bool)[self._command_start:]
        if isinstance(self.env.action_space, spaces.Discrete):
            set_bits = np.flatnonzero(bits)
            # (default_action is an int for a Discrete action space)
            index = int(set_bits[0]) if set_bits.size else cast(int, self.default_action) - int(self.env.action_space.start)
            return int(self.env.action_space.start) + index
        return bits.astype(self.env.action_space.dtype)

    def close(self) -> None:
        """Close the environment."""
        self.env.close()

    # --- encoding -------------------------------------------------------------------------

    def encode_observation(self, observation) -> np.ndarray:
        """The observation bits alone (a bool array of the observation encoding's length)."""
        out = np.zeros(self._encoder.n_bits, dtype=bool)
        self._encoder.encode(observation, out)
        return out

    def _state(self, observation, reward: float, terminated: bool, truncated: bool, action) -> np.ndarray:
        state = np.zeros(self.n_bits, dtype=bool)
        self._encoder.encode(observation, state[: self._reward_start])
        for i, name in enumerate(self.reward_bits):
            state[self._reward_start + i] = bool(REWARD_BITS[name](reward))
        state[self._end_start] = terminated
        state[self._end_start + 1] = truncated
        if self._hazard_bit is not None and action is not None:
            state[self._hazard_bit] = self._is_hazard(state, reward, terminated)
        if action is not None:
            if isinstance(self.env.action_space, spaces.Discrete):
                state[self._command_start + int(action) - int(self.env.action_space.start)] = True
            else:
                state[self._command_start:] = np.asarray(action) != 0
        return state

    def _is_hazard(self, state: np.ndarray, reward: float, terminated: bool) -> bool:
        """Whether a step's state is a hazard: a hazard condition holds and the goal is not reached."""
        hit = False
        for h in self.hazards:
            if isinstance(h, str):
                hit = HAZARDS[h](reward, terminated)
            else:
                hit = reward < h[1]
            if hit:
                break
        if not hit:
            return False
        if self.goal is not None:
            for name in self.goal:
                if state[self._goal_bit(name)]:
                    return False  # a state that reaches the goal is never a hazard
        return True

    def _goal_bit(self, name: str) -> int:
        if name in self.reward_bits:
            return self._reward_start + self.reward_bits.index(name)
        return self._end_start + _END_BITS.index(name)

    def _info(self, observation, reward, terminated, truncated, action, env_info, reset) -> Dict[str, Any]:
        return {"reward": reward, "terminated": terminated, "truncated": truncated,
                "episode": self.episode, "episode_step": self.episode_step, "reset": reset,
                "action": action, "observation": observation, "env_info": env_info}

    def __repr__(self) -> str:
        return (f"GymWorld({self.env.spec.id if self.env.spec else type(self.env).__name__}, "
                f"n_bits={self.n_bits}, episode={self.episode})")
