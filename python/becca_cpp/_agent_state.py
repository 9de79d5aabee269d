"""bc.Agent's files and saved state: save / load, to_bytes / from_bytes, get_state / set_state
(docs/file-formats.md; the format itself is _agent_file's). A base class of bc.Agent, on both of
its paths: what is saved is read through the Agent's attributes (the native path's are views of
the C++ agent), so the same agent writes the same bytes on either path.
"""

from __future__ import annotations

import binascii
import os
import stat
from typing import Optional, TypeVar

import numpy as np

from . import _agent_file, _agent_file2
from ._agent_config import (
    _MAX_COUNTER,
    _MAX_STATE_INT,
    ENGINE_EVENTS,
    ENGINE_PARAMS,
    PRESETS,
    RENAMED_PRESETS,
    RecordingView,
)
from ._core import Engine, NativeAgent, _write_file
from .commands import as_command_mask, as_commands, single_bit_commands
from .planner import Planner

_A = TypeVar("_A", bound="AgentFiles")
# The parts whose state the C++ agent holds on the native path (and so its file, version 2).
_NATIVE_PARTS = ("planner", "bit_statistics", "learned_projection", "co_activation", "goal_replay")


class AgentFiles:
    """Saving and restoring a bc.Agent (mixed into :class:`becca_cpp.Agent`)."""

    # Attributes holding the agent's stateful parts. Each part's state is saved through its
    # get_state() -> dict and restored with set_state(dict) (JSON-able values, or arrays /
    # goals; docs/agent.md "Saving an agent"). A new component joins by adding its attribute
    # name here and implementing the two methods; the file format does not change.
    STATE_PARTS = ("planner", "bit_statistics", "learned_projection", "co_activation", "goal_replay")

    @classmethod
    def load(cls: type[_A], path, command_mask=None, goal=None, seed: Optional[int] = None, hazard=None,
             **params) -> _A:
        """The Agent saved at ``path`` by :meth:`save`, continuing exactly where it stopped.

        An agent file (docs/file-formats.md) needs nothing else: the configuration, the
        engine, the Planner's state, the step counters and the random generator's state all
        come from it. Arguments given anyway must agree with the file (``command_mask``,
        ``seed``), replace the goal (``goal``) or the hazard (``hazard``), or replace a constructor argument that a file
        cannot hold (``goal_callback``, a ``planner`` class or instance, a custom
        ``exploration`` callable; loading raises ValueError naming it when it is missing).
        Engine parameters come from the file and may not be given.

        ``path`` may also be an engine file (bc.Engine.save, or :meth:`save` before agent
        files existed): then only the engine is read, and ``command_mask`` and ``goal`` are
        needed (the rest as for the constructor).
        """
        given = sorted(set(params) & (set(ENGINE_PARAMS) | {"engine", "record_view", "coarse_record_view", "goal_replay",
                                                            "context_mask", "observation_mask"}))
        if given:
            raise ValueError(f"parameter(s) {', '.join(given)} come from the saved file; do not pass them")
        mode = os.stat(path).st_mode
        if not stat.S_ISREG(mode):  # a pipe would block open(), a device never end
            raise OSError(f"cannot load '{os.fspath(path)}': it is not a regular file")
        with open(path, "rb") as f:
            head = f.read(8)
        if _agent_file.is_agent_file(head):
            agent = cls.from_bytes(_agent_file.read(path), **params)
            if command_mask is not None and not np.array_equal(
                    as_command_mask(command_mask, agent.n_bits), agent.command_mask):
                raise ValueError("command_mask: differs from the saved agent's")
            if seed is not None and seed != agent.seed:
                raise ValueError(f"seed: the saved agent was made with seed {agent.seed!r}; its random "
                                 "generator's state comes from the file")
            if goal is not None:
                agent.goal = goal
            if hazard is not None:
                agent.hazard = hazard
            return agent
        if command_mask is None or goal is None:
            raise ValueError(f"'{path}' is not an agent file (an engine file?): pass command_mask and goal")
        engine = Engine.load(path)
        if hazard is not None:
            params["hazard"] = hazard
        # The agent is made with the engine's parameters: the C++ agent's file holds its config's
        # beside the engine, and its reader requires that they agree.
        params["engine"] = {**engine.params, **engine.recording}
        agent = cls(int(engine.library.n_bits), command_mask, goal, seed=seed, **params)
        agent.engine = engine
        view = engine.recording_view
        if view is not None:
            first = np.asarray(view["first"], dtype=bool) & ~agent.command_mask
            first.setflags(write=False)
            agent._recording = RecordingView(first, agent.command_mask)
        return agent

    def save(self, path) -> None:
        """Write the whole agent to ``path`` as an agent file (docs/file-formats.md): engine,
        configuration, Planner state, counters and the random generator's state.

        Written as the engine's files are (a temporary file, flushed and renamed; a target
        that is not a regular file is refused with OSError). :meth:`load` reads it back.
        Callables among the constructor arguments (``goal_callback``) are recorded by name
        only; pass them again to :meth:`load`.
        """
        _write_file(path, self.to_bytes())

    def to_bytes(self, callables: Optional[dict] = None) -> bytes:
        """The agent file's bytes (see :meth:`save`). Values a file cannot hold (callables)
        are recorded by name and, if ``callables`` is a dict, put into it under that name."""
        with self._lock:
            collector = _agent_file.Callables()
            if self._native is not None:  # version 2: the C++ agent's file, Python's part in its extras
                config = self._native.config
                if self._engine.params != config["engine"] or self._engine.recording != config["recording"]:
                    raise ValueError(f"engine: the agent's engine has the parameters {self._engine.params}, "
                                     f"{self._engine.recording}, its configuration {config['engine']}, "
                                     f"{config['recording']} (an engine set with other parameters): the agent "
                                     "file holds both and a reader refuses them when they differ")
                config = _agent_file.encode(self._init_arguments, "config", collector)
                parts = _agent_file.encode(self._python_parts_state(), "state.parts", collector)
                if callables is not None:
                    callables.update(collector)
                if self._rng_out is not None:  # the user drew from agent.rng since the last step
                    self._native.rng_state = self._rng_out.bit_generator.state
                extra = _agent_file2.python_extra(f"{type(self).__module__}:{type(self).__qualname__}",
                                                  self.preset, config, parts)
                extras = dict(getattr(self, "_foreign_extras", {}))  # (a loaded file's other entries, kept)
                extras[_agent_file2.PYTHON_EXTRA] = extra
                return self._native.to_bytes(extras)
            description = {
                "agent_class": f"{type(self).__module__}:{type(self).__qualname__}",
                "config": _agent_file.encode(self._init_arguments, "config", collector),
                "state": _agent_file.encode(self.get_state(), "state", collector),
            }
            if callables is not None:
                callables.update(collector)
            return _agent_file.pack(description, self.engine.to_bytes())

    @classmethod
    def from_bytes(cls: type[_A], data: bytes, callables: Optional[dict] = None, **overrides) -> _A:
        """The Agent whose agent-file bytes are ``data`` (see :meth:`load`); ``overrides``
        replace constructor arguments, ``callables`` supplies values recorded by name.

        Reads both versions: 2 (what the native path writes, and C++) and 1 (the JSON file of
        earlier builds, and what the reference path still writes); another version is refused
        with a ValueError naming it."""
        version = _agent_file2.version_of(data)
        if version == _agent_file2.VERSION:
            return cls._from_version_2(data, callables, overrides)
        if version != _agent_file.AGENT_FILE_VERSION:
            if data[:8] != _agent_file.AGENT_FILE_MAGIC:
                raise ValueError("not a becca agent file (bad magic bytes)")
            raise ValueError(f"unsupported agent file version {version} (this build reads versions 1 and 2)")
        description, engine_bytes = _agent_file.unpack(data)
        callables = dict(callables or {})
        for name, value in overrides.items():
            callables[f"config.{name}"] = value
        missing = []
        try:
            config = _agent_file.decode(description["config"], callables, missing)
            config.update(overrides)
            missing = [m for m in missing if m.split(".")[1] not in overrides]
            state = _agent_file.decode(description["state"], callables, missing)
            if missing:
                raise ValueError(f"the saved agent had {', '.join(missing)} (a callable, not storable in a "
                                 "file): pass it again, e.g. Agent.load(path, goal_callback=...)")
            agent = cls(**config)
            engine = Engine.from_bytes(engine_bytes)
            if engine.n_bits != agent.n_bits:
                raise ValueError(f"agent file: its engine has {engine.n_bits} bits per state, its agent "
                                 f"{agent.n_bits}")
            if agent._native is not None and engine.params != agent._native.config["engine"]:
                # (the C++ agent learns by its config's parameters, and its file, which this agent
                # writes from now on, holds them beside the engine: they must agree, as C++ checks)
                raise ValueError(f"agent file: its engine's learning parameters {engine.params} differ from its "
                                 f"configuration's {agent._native.config['engine']}")
            agent.engine = engine
            agent.set_state(state)
        except (KeyError, TypeError, AttributeError, IndexError, OverflowError, RecursionError,
                binascii.Error) as error:
            # Only a crafted file gets here (a damaged one fails its checksum): a description
            # whose fields are missing or of the wrong kind.
            raise ValueError(f"agent file: malformed description ({type(error).__name__}: {error})") from None
        return agent

    @classmethod
    def _from_version_2(cls: type[_A], data: bytes, callables: Optional[dict], overrides: dict) -> _A:
        """from_bytes of a version 2 file: the C++ agent read by C++ (NativeAgent.from_bytes), and
        the bc.Agent made around it from extras['python'] (or, for a file a C++ program wrote,
        from its C++ configuration; module _agent_file2)."""
        native = NativeAgent.from_bytes(data)  # checks the whole file (ValueError naming what is wrong)
        extras = native.file_extras
        preset = None
        try:
            if _agent_file2.PYTHON_EXTRA in extras:
                python = _agent_file2.parse_python_extra(extras[_agent_file2.PYTHON_EXTRA])
                preset = python["preset"]
                callables = dict(callables or {})
                for name, value in overrides.items():
                    callables[f"config.{name}"] = value
                missing: list = []
                config = _agent_file.decode(python["config"], callables, missing)
                parts = _agent_file.decode(python["parts"], callables, missing)
                missing = [m for m in missing if m.split(".")[1] not in overrides]
                if missing:
                    raise ValueError(f"the saved agent had {', '.join(missing)} (a callable, not storable in a "
                                     "file): pass it again, e.g. Agent.load(path, goal_callback=...)")
                if not isinstance(config, dict):
                    raise ValueError("agent file: extras['python']['config'] must decode to a dict")
            else:
                config, parts = _agent_file2.arguments_from_native(native, data), {}
            config.update(overrides)
            if preset is not None and preset not in PRESETS:
                raise ValueError(f"agent file: extras['python']['preset'] must be null or one of "
                                 f"{', '.join(PRESETS)}, got {preset!r}")
            agent = cls(**config)
        except (KeyError, TypeError, AttributeError, IndexError, OverflowError, RecursionError,
                binascii.Error) as error:
            raise ValueError(f"agent file: malformed extras['python'] ({type(error).__name__}: {error})") from None
        if agent._native is None:
            # The reference path (ReferenceAgent) with the built-in Planner takes the state through
            # the parts' dicts, as from a version 1 file; any other Planner cannot take it.
            from ._agent_native import runs_native

            if getattr(cls, "_native_path", True) or not runs_native(agent.planner, Planner):
                raise ValueError("agent file: a version 2 file holds the C++ agent (the built-in Planner); "
                                 f"{type(agent).__name__} with this planner cannot take it")
            # (the nearest base class on the native path: bc.Agent)
            native_class = next(c for c in cls.__mro__ if c.__dict__.get("_native_path") is True)
            native_agent = native_class._from_version_2(data, callables, overrides)
            agent.engine = Engine.from_bytes(native_agent.engine.to_bytes())
            agent.set_state(native_agent.get_state())
            agent.preset = preset
            return agent
        if agent.n_bits != native.n_bits or agent._native.config != native.config:
            raise ValueError("agent file: extras['python']['config'] disagrees with the C++ agent's configuration "
                             "in the same file")
        # ... and with the arguments the C++ configuration does not list (the masks, the seed,
        # the action set): those of the agent the extras make against those in the file
        made, saved = (_agent_file2.masks(d, native.n_bits) for d in (agent._native.to_bytes(), data))
        for head in (made, saved):  # (no rows: the default action set)
            if head["commands"] is None:
                head["commands"] = single_bit_commands(head["command_mask"])
        for key in ("command_mask", "seed", "learned_within", "context_mask", "record_view", "observation_mask",
                    "commands"):
            if (made[key] is None) != (saved[key] is None) or (
                    made[key] is not None and not np.array_equal(made[key], saved[key])):
                raise ValueError(f"agent file: extras['python']['config'] disagrees with the C++ agent's {key} in "
                                 "the same file")
        agent._adopt_native(native, data)
        agent.preset = preset
        if not isinstance(parts, dict):
            raise ValueError("agent file: extras['python']['parts'] must be a dict of part states")
        for name, part_state in parts.items():
            part = getattr(agent, name, None) if name in agent.STATE_PARTS else None
            if name in _NATIVE_PARTS or part is None or not callable(getattr(part, "set_state", None)):
                raise ValueError(f"agent file: extras['python']['parts'] has state for a part {name!r} this agent "
                                 "lacks (or one the C++ agent holds)")
            try:
                part.set_state(part_state)
            except (KeyError, TypeError, AttributeError, IndexError) as error:
                raise ValueError(f"{name}: malformed saved state ({type(error).__name__}: {error})") from None
        return agent

    def _python_parts_state(self) -> dict:
        """get_state() of the stateful parts that only Python holds (STATE_PARTS beyond the C++
        agent's; a subclass's own parts), for a version 2 file's extras."""
        parts = {}
        for name in self.STATE_PARTS:
            part = getattr(self, name, None)
            if name in _NATIVE_PARTS or part is None:
                continue
            get_state = getattr(part, "get_state", None)
            if not callable(get_state) or not callable(getattr(part, "set_state", None)):
                raise ValueError(f"{name}: {type(part).__name__} has no get_state()/set_state(); "
                                 "the agent cannot be saved without its state")
            parts[name] = get_state()
        return parts

    def _adopt_native(self, native, data: bytes) -> None:
        """Make the loaded C++ agent this agent's (its views, its Planner's state and the goal
        objects now read it)."""
        from ._agent_native import AgentPlanner

        head = _agent_file2.masks(data, native.n_bits)  # (the action set the C++ agent holds)
        self._native = native
        self._engine = native.engine
        self._rng_out = None
        self.planner.__dict__["_native"] = AgentPlanner(native, self._leave_native)
        self._goal = native.goal
        self._hazard = native.hazard
        self._foreign_extras = {k: v for k, v in native.file_extras.items() if k != _agent_file2.PYTHON_EXTRA}
        if head["commands"] is not None:
            self._commands = self._valid_commands = as_commands(head["commands"], self.command_mask)

    def get_state(self) -> dict:
        """What the agent has changed since it was made (the engine aside): the goal, the
        counters, the random generator's state and each part's get_state() (STATE_PARTS)."""
        with self._lock:
            parts = {}
            for name in self.STATE_PARTS:
                part = getattr(self, name, None)
                if part is None:
                    continue
                get_state = getattr(part, "get_state", None)
                if not callable(get_state) or not callable(getattr(part, "set_state", None)):
                    raise ValueError(f"{name}: {type(part).__name__} has no get_state()/set_state(); "
                                     "the agent cannot be saved without its state")
                parts[name] = get_state()
            saved = {"goal": None if self._goal is None else np.asarray(self._goal.masks, dtype=bool),
                     "steps": self.steps,
                     "projections_added": self.projections_added, "last_event": self.last_event,
                     "preset": self.preset, "rng": self._rng_state(), "parts": parts}
            if self._hazard is not None or "hazard" in self._init_arguments:  # (else the state is as before hazards)
                saved["hazard"] = None if self._hazard is None else np.asarray(self._hazard.masks, dtype=bool)
            return saved

    def set_state(self, state: dict) -> None:
        """Restore what :meth:`get_state` returned (on an agent made with the same config).

        Every field is checked against this agent (docs/file-formats.md, "What loading
        checks"): the goal's width, the counters (ints from 0 to 2**62), ``last_event``
        (None or an engine event), ``preset``, the random generator's state, and each part's
        state by the part's own set_state; the Planner's sub-goal and chain also against this
        agent's width and engine (:meth:`_check_planner_state`). ValueError naming the field."""
        with self._lock:
            if not isinstance(state, dict):
                raise ValueError(f"agent state: expected a dict, got {type(state).__name__}")
            hazard = self._hazard
            if "hazard" in state:
                hazard = None if state["hazard"] is None else self._as_goal(state["hazard"], "hazard")
            if state["goal"] is None and hazard is None:
                raise ValueError("agent state: 'goal' is None and the agent has no hazard (an agent needs a goal, "
                                 "a hazard or both)")
            goal = None if state["goal"] is None else self._as_goal(state["goal"])
            counters = {}
            for key in ("steps", "projections_added"):
                value = state[key]
                if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)) \
                        or not 0 <= value <= _MAX_COUNTER:
                    raise ValueError(f"agent state: {key!r} must be an int from 0 to {_MAX_COUNTER}, got {value!r}")
                counters[key] = int(value)
            last_event = state["last_event"]
            if last_event is not None and (not isinstance(last_event, str) or last_event not in ENGINE_EVENTS):
                raise ValueError(f"agent state: 'last_event' must be None or one of {', '.join(ENGINE_EVENTS)}, "
                                 f"got {last_event!r}")
            preset = state["preset"]
            preset = RENAMED_PRESETS.get(preset, preset) if isinstance(preset, str) else preset  # older files
            if preset is not None and (not isinstance(preset, str) or preset not in PRESETS):
                raise ValueError(f"agent state: 'preset' must be None or one of {', '.join(PRESETS)}, got {preset!r}")
            parts = state["parts"]
            if not isinstance(parts, dict):
                raise ValueError("agent state: 'parts' must be a dict")
            for name in parts:
                part = getattr(self, name, None) if name in self.STATE_PARTS else None
                if part is None or not callable(getattr(part, "set_state", None)):
                    raise ValueError(f"the saved agent has state for a part {name!r} this agent lacks")
            if isinstance(self.planner, Planner) and "planner" in parts:
                self._check_planner_state(parts["planner"])
            for name in ("bit_statistics", "co_activation"):  # C++ counts: bounded here, with headroom
                counts = parts.get(name)
                if isinstance(counts, dict):
                    for key, value in counts.items():
                        if isinstance(value, (int, np.integer)) and not isinstance(value, bool) and value > _MAX_COUNTER:
                            raise ValueError(f"{name}: {key!r} must be at most {_MAX_COUNTER}, got {value!r}")
            rng_state = state["rng"]
            if not isinstance(rng_state, dict) or not isinstance(rng_state.get("bit_generator"), str):
                raise ValueError("agent state: 'rng' must be a bit generator's state (a dict naming its bit_generator)")
            rng = self.rng
            if self._native is not None and rng_state["bit_generator"] != "PCG64":
                self._leave_native()  # the C++ agent draws from PCG64: another stream runs on the Python path
            if rng_state["bit_generator"] != type(rng.bit_generator).__name__:
                generator = getattr(np.random, rng_state["bit_generator"], None)
                if not isinstance(generator, type) or not issubclass(generator, np.random.BitGenerator):
                    raise ValueError(f"rng: unknown bit generator {rng_state['bit_generator']!r}")
                rng = np.random.Generator(generator())
            try:
                rng.bit_generator.state = rng_state
            except (TypeError, ValueError, OverflowError) as error:
                raise ValueError(f"agent state: 'rng' is not a valid {rng_state['bit_generator']} state ({error})") from None
            if type(rng.bit_generator).__name__ == "PCG64" and rng.bit_generator.state["state"]["inc"] % 2 == 0:
                # (numpy takes an even increment, and a float; the C++ agent's file, which the native
                # path writes, holds an odd one, as numpy's seeding makes it)
                raise ValueError("agent state: 'rng' is not a valid PCG64 state (its increment must be odd)")
            self._goal = goal
            self._hazard = hazard
            if self._native is not None:
                self._native.restore(goal, hazard, counters["steps"], counters["projections_added"], last_event)
            self._steps = counters["steps"]
            self._projections_added = counters["projections_added"]
            self._last_event = last_event
            self.preset = preset
            self.rng = rng
            for name, part_state in parts.items():
                try:
                    getattr(self, name).set_state(part_state)
                except (KeyError, TypeError, AttributeError, IndexError) as error:
                    raise ValueError(f"{name}: malformed saved state ({type(error).__name__}: {error})") from None

    def _check_planner_state(self, state) -> None:
        """What a Planner's saved state cannot check itself (it knows neither the width nor
        the engine): its sub-goal has this agent's n_bits, and a chain's last sequence, if it
        is still stored, reaches the goal in ``chain_final_steps`` (1 to its length - 1; the
        engine follows it with that many steps). ValueError naming the field."""
        if not isinstance(state, dict):
            return  # Planner.set_state says what is wrong
        subgoal = state.get("subgoal")
        if isinstance(subgoal, np.ndarray) and (subgoal.ndim != 2 or subgoal.shape[1] != self.n_bits):
            raise ValueError(f"planner state: 'subgoal' has masks of shape {subgoal.shape[1:]}, the agent has "
                             f"{self.n_bits} bits")
        rest, final = state.get("chain_rest"), state.get("chain_final_steps")
        if isinstance(rest, (list, tuple)) and 0 < len(rest) < self.planner.max_hops and isinstance(final, int):
            last = rest[-1]
            library = self.engine.library
            if isinstance(last, int) and not isinstance(last, bool) and 0 <= last <= _MAX_STATE_INT and last in library:
                length = library.info(last).length
                if not 1 <= final <= length - 1:
                    raise ValueError(f"planner state: 'chain_final_steps' is {final}; the chain's last sequence "
                                     f"({last}, {length} states) reaches the goal in 1 to {length - 1} steps")
