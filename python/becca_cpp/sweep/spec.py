"""The sweep file: what to run, how to search, how to choose (docs/sweeps.md).

A sweep file is TOML. Its keys (every other key is an error that names it)::

    experiment = "reach"                 # a registered experiment kind, or "module:attribute"
    tune_seeds = [0, 1, 2]               # or { first = 0, count = 3 }
    test_seeds = { first = 100, count = 5 }
    baselines  = ["random", "oracle"]    # run with their defaults on the test seeds

    [options]                            # the experiment kind's options (e.g. scale)
    scale = 0.05

    [select]                             # the selection criterion
    metric = "goals"                     # a numeric column of the rows
    blocks = "all"                       # or [first, last], 1-based, inclusive
    mode   = "max"                       # or "min"

    [[tune]]                             # one entry per tuned agent
    agent  = "slc"
    label  = "slc"                       # optional, default the agent name
    search = "grid"                      # or "random" (then samples = N, seed = K)
    [tune.parameters]                    # grid: lists; random: lists or {low, high, log, integer}
    max_length = [5, 8, 16]

:func:`load_spec` parses and checks a file into a :class:`SweepSpec`; :func:`parse_spec`
does the same for an already-parsed dict. Every problem raises :class:`SpecError` whose
message starts with the path of the bad key (``tune[0].parameters.alpha: ...``).
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, List, Mapping, NoReturn, Optional, Sequence, Tuple, Union

import numpy as np

from ..experiments.agents import RENAMED
from ..results.kinds import SpecError
from .kinds import get_kind

__all__ = ["SpecError", "SweepSpec", "TunedAgent", "Criterion", "load_spec", "parse_spec",
           "expand_search", "config_id"]

_TOP_KEYS = ("experiment", "description", "tune_seeds", "test_seeds", "baselines", "options", "select", "tune")
_SELECT_KEYS = ("metric", "blocks", "mode")
_TUNE_KEYS = ("agent", "label", "search", "samples", "seed", "parameters")
_RANGE_KEYS = ("low", "high", "log", "integer")


@dataclass(frozen=True)
class Criterion:
    """How a configuration is scored: per seed, the mean of ``metric`` over the blocks
    ``first``..``last`` (1-based, inclusive; None = to the end); then the mean over seeds.
    ``mode`` "max" picks the highest score, "min" the lowest; ties go to the earlier one."""

    metric: str = "goals"
    first: int = 1
    last: Optional[int] = None
    mode: str = "max"

    def to_dict(self) -> dict:
        """The criterion as a JSON-ready dict, with its definition in words."""
        return {"metric": self.metric, "blocks": "all" if (self.first, self.last) == (1, None)
                else [self.first, self.last], "mode": self.mode,
                "definition": f"per seed, the mean of {self.metric!r} over the chosen blocks; "
                              f"then the mean over the seeds; {self.mode} wins, ties to the earlier configuration"}


@dataclass(frozen=True)
class TunedAgent:
    """One ``[[tune]]`` entry: an agent, its label and the configurations to try."""

    agent: str
    label: str
    search: str
    configurations: Tuple[Dict[str, Any], ...]   # parameter dicts, in the order tried


@dataclass(frozen=True)
class SweepSpec:
    experiment: str
    tune_seeds: Tuple[int, ...]
    test_seeds: Tuple[int, ...]
    baselines: Tuple[str, ...] = ()
    tuned: Tuple[TunedAgent, ...] = ()
    options: Dict[str, Any] = field(default_factory=dict)
    criterion: Criterion = Criterion()
    description: str = ""
    source: Optional[str] = None   # the sweep file's text, if it came from a file

    def labels(self) -> List[str]:
        """Every agent label of the test phase: the tuned agents, then the baselines."""
        return [t.label for t in self.tuned] + list(self.baselines)


# Bounds on what a sweep file may ask for (a file is hostile input: a count of 10**11 seeds or a
# grid of 10**10 combinations must be refused, not fill the memory).
MAX_SEEDS = 10_000
MAX_CONFIGURATIONS = 10_000


def load_spec(path: Union[str, Path]) -> SweepSpec:
    """Read and check a TOML sweep file (see the module docstring)."""
    try:
        import tomllib  # Python 3.11+
    except ImportError:  # pragma: no cover - Python 3.9 / 3.10
        try:
            import tomli as tomllib  # type: ignore[no-redef]
        except ImportError:
            raise SpecError("reading a sweep file needs Python 3.11 or later, or the tomli package "
                            "(pip install tomli)") from None
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as error:
        raise SpecError(f"{path}: cannot read the sweep file ({error.strerror or error})") from None
    except UnicodeDecodeError as error:
        raise SpecError(f"{path}: not a text file (TOML is UTF-8: {error})") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise SpecError(f"{path}: not valid TOML: {error}") from None
    except RecursionError:
        raise SpecError(f"{path}: nested too deeply to be a sweep file") from None
    try:
        spec = parse_spec(data)
    except SpecError as error:
        raise SpecError(f"{path}: {error}") from None
    return SweepSpec(**{**spec.__dict__, "source": text})


def _fail(key: str, message: str) -> NoReturn:
    raise SpecError(f"{key}: {message}")


def _unknown(table: Mapping, known: Sequence[str], where: str) -> None:
    for key in table:
        if key not in known:
            prefix = f"{where}.{key}" if where else key
            _fail(prefix, f"unknown key (expected one of: {', '.join(known)})")


def _is_int(value) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _seeds(value, key: str) -> Tuple[int, ...]:
    if isinstance(value, Mapping):
        _unknown(value, ("first", "count"), key)
        first: Any = value.get("first", 0)
        count: Any = value.get("count")
        if not _is_int(first) or first < 0:
            _fail(f"{key}.first", f"expected an integer >= 0, got {first!r}")
        if not _is_int(count) or not 1 <= count <= MAX_SEEDS:
            _fail(f"{key}.count", f"expected an integer from 1 to {MAX_SEEDS:,}, got {count!r}")
        if first + count > 2 ** 63:
            _fail(key, f"the seeds must stay below 2**63, got first = {first}, count = {count}")
        return tuple(range(first, first + count))
    if not isinstance(value, list) or not value:
        _fail(key, f"expected a non-empty list of seeds or {{ first = K, count = N }}, got {value!r}")
    if len(value) > MAX_SEEDS:
        _fail(key, f"at most {MAX_SEEDS:,} seeds, got {len(value):,}")
    for i, seed in enumerate(value):
        if not _is_int(seed) or not 0 <= seed < 2 ** 63:
            _fail(f"{key}[{i}]", f"expected an integer >= 0, got {seed!r}")
    if len(set(value)) != len(value):
        _fail(key, "a seed is listed twice")
    return tuple(value)


def _criterion(table, key: str = "select") -> Criterion:
    if not isinstance(table, Mapping):
        _fail(key, "expected a table")
    _unknown(table, _SELECT_KEYS, key)
    metric = table.get("metric", "goals")
    if not isinstance(metric, str) or not metric:
        _fail(f"{key}.metric", f"expected a column name, got {metric!r}")
    mode = table.get("mode", "max")
    if mode not in ("max", "min"):
        _fail(f"{key}.mode", f"expected \"max\" or \"min\", got {mode!r}")
    blocks = table.get("blocks", "all")
    if blocks == "all":
        first, last = 1, None
    elif (isinstance(blocks, list) and len(blocks) == 2 and all(_is_int(b) for b in blocks)
          and 1 <= blocks[0] <= blocks[1]):
        first, last = blocks
    else:
        _fail(f"{key}.blocks", f"expected \"all\" or [first, last] with 1 <= first <= last, got {blocks!r}")
    return Criterion(metric, first, last, mode)


def _check_value(value, key: str) -> None:
    """Parameter values must be JSON-able (they are hashed and stored as JSON)."""
    try:
        json.dumps(value, allow_nan=False)
    except (TypeError, ValueError):
        _fail(key, f"values must be numbers, strings, booleans or lists of them, got {value!r}")


def expand_search(search: str, parameters: Mapping, key: str, samples: Optional[int] = None,
                  seed: int = 0) -> Tuple[Dict[str, Any], ...]:
    """The configurations of a grid (every combination, in the order of the keys and values)
    or of a random search (``samples`` draws from ``numpy.random.default_rng(seed)``; a list
    is a uniform choice, ``{low, high}`` uniform, ``log = true`` log-uniform, ``integer = true``
    rounded). Duplicates are dropped, the first kept."""
    names = list(parameters)
    if search == "grid":
        values = []
        for name in names:
            v = parameters[name]
            if not isinstance(v, list) or not v:
                _fail(f"{key}.{name}", f"a grid needs a non-empty list of values, got {v!r}")
            for i, item in enumerate(v):
                _check_value(item, f"{key}.{name}[{i}]")
            values.append(v)
        size = math.prod(len(vs) for vs in values)
        if size > MAX_CONFIGURATIONS:
            _fail(key, f"the grid has {size:,} combinations, more than {MAX_CONFIGURATIONS:,}; tune fewer "
                       "values, or use search = \"random\"")
        configurations: List[Dict[str, Any]] = [{}]
        for name, vs in zip(names, values):
            configurations = [{**c, name: v} for c in configurations for v in vs]
    else:
        draws: List[Tuple[str, Any]] = []
        for name in names:
            v = parameters[name]
            if isinstance(v, list):
                if not v:
                    _fail(f"{key}.{name}", "an empty list")
                for i, item in enumerate(v):
                    _check_value(item, f"{key}.{name}[{i}]")
                draws.append(("choice", v))
            elif isinstance(v, Mapping):
                _unknown(v, _RANGE_KEYS, f"{key}.{name}")
                low: Any = v.get("low")
                high: Any = v.get("high")
                for bound, b in (("low", low), ("high", high)):
                    if not isinstance(b, (int, float)) or isinstance(b, bool) or not math.isfinite(b):
                        _fail(f"{key}.{name}.{bound}", f"expected a finite number, got {b!r}")
                if not low < high:
                    _fail(f"{key}.{name}", f"low ({low}) must be below high ({high})")
                log, integer = v.get("log", False), v.get("integer", False)
                for flag, f in (("log", log), ("integer", integer)):
                    if not isinstance(f, bool):
                        _fail(f"{key}.{name}.{flag}", f"expected true or false, got {f!r}")
                if log and low <= 0:
                    _fail(f"{key}.{name}.low", f"a log range needs low > 0, got {low}")
                draws.append(("range", (float(low), float(high), log, integer)))
            else:
                _fail(f"{key}.{name}", f"expected a list of values or {{ low, high }}, got {v!r}")
        if not isinstance(samples, int) or isinstance(samples, bool) or samples < 1:
            _fail(f"{key}.samples", f"a random search needs samples = an integer >= 1, got {samples!r}")
        rng = np.random.default_rng(seed)
        configurations = []
        for _ in range(samples):
            c = {}
            for name, (how, what) in zip(names, draws):
                if how == "choice":
                    c[name] = what[int(rng.integers(len(what)))]
                else:
                    low, high, log, integer = what
                    x = float(np.exp(rng.uniform(np.log(low), np.log(high)))) if log else float(rng.uniform(low, high))
                    c[name] = int(round(x)) if integer else round(x, 6)
            configurations.append(c)
    seen, out = set(), []
    for c in configurations:
        if config_id(c) not in seen:
            seen.add(config_id(c))
            out.append(c)
    return tuple(out)


def config_id(parameters: Mapping) -> str:
    """A short stable name of a parameter dict: "default" for none, else 8 hex digits of a hash."""
    if not parameters:
        return "default"
    text = json.dumps(parameters, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:8]


def _unknown_agent(key: str, name, kind) -> NoReturn:
    """SpecError for an agent ``name`` the kind does not have (naming its new name if it was renamed)."""
    renamed = RENAMED.get(kind.name, {}).get(name) if isinstance(name, str) else None
    if renamed is not None:
        _fail(key, f"agent {name!r} is now named {renamed!r}")
    _fail(key, f"unknown agent {name!r}; this experiment has {', '.join(kind.agents)}")


def _tuned(entry, index: int, kind) -> TunedAgent:
    key = f"tune[{index}]"
    if not isinstance(entry, Mapping):
        _fail(key, "expected a table ([[tune]])")
    _unknown(entry, _TUNE_KEYS, key)
    agent: Any = entry.get("agent")
    if agent not in kind.agents:
        _unknown_agent(f"{key}.agent", agent, kind)
    label = entry.get("label", agent)
    if not isinstance(label, str) or not label or not label.replace("_", "").replace("-", "").isalnum():
        _fail(f"{key}.label", f"expected a name of letters, digits, _ and -, got {label!r}")
    search = entry.get("search", "grid")
    if search not in ("grid", "random"):
        _fail(f"{key}.search", f"expected \"grid\" or \"random\", got {search!r}")
    parameters = entry.get("parameters")
    if not isinstance(parameters, Mapping) or not parameters:
        _fail(f"{key}.parameters", "expected a table with at least one parameter to tune")
    samples: Any = entry.get("samples")
    seed: Any = entry.get("seed", 0)
    if search == "random":
        if not _is_int(samples) or not 1 <= samples <= MAX_CONFIGURATIONS:
            _fail(f"{key}.samples", f"a random search needs samples = an integer from 1 to "
                                    f"{MAX_CONFIGURATIONS:,}, got {samples!r}")
        if not _is_int(seed) or seed < 0:
            _fail(f"{key}.seed", f"expected an integer >= 0, got {seed!r}")
    else:
        for extra in ("samples", "seed"):
            if extra in entry:
                _fail(f"{key}.{extra}", "only for search = \"random\"")
    configurations = expand_search(search, parameters, f"{key}.parameters", samples, seed)
    return TunedAgent(agent, label, search, configurations)


def parse_spec(data: Mapping) -> SweepSpec:
    """Check a parsed sweep file (a dict) against the registered experiment kinds."""
    _unknown(data, _TOP_KEYS, "")
    if "experiment" not in data:
        _fail("experiment", "missing (the experiment kind to run, e.g. \"reach\")")
    experiment = data["experiment"]
    if not isinstance(experiment, str):
        _fail("experiment", f"expected a name, got {experiment!r}")
    try:
        kind = get_kind(experiment)
    except (KeyError, ImportError, AttributeError, TypeError) as error:
        _fail("experiment", str(error.args[0]) if error.args else repr(error))
    description = data.get("description", "")
    if not isinstance(description, str):
        _fail("description", "expected a string")
    options = data.get("options", {})
    if not isinstance(options, Mapping):
        _fail("options", "expected a table")
    try:
        options = kind.resolve_options(dict(options))
    except SpecError:
        raise
    except (KeyError, ValueError) as error:
        _fail("options", str(error.args[0]) if error.args else repr(error))
    for needed in ("tune_seeds", "test_seeds"):
        if needed not in data:
            _fail(needed, "missing")
    tune_seeds = _seeds(data["tune_seeds"], "tune_seeds")
    test_seeds = _seeds(data["test_seeds"], "test_seeds")
    shared = sorted(set(tune_seeds) & set(test_seeds))
    if shared:
        _fail("test_seeds", f"seed {shared[0]} is also a tuning seed (held-out seeds must differ)")
    baselines = data.get("baselines", [])
    if not isinstance(baselines, list):
        _fail("baselines", f"expected a list of agent names, got {baselines!r}")
    for i, b in enumerate(baselines):
        if b not in kind.agents:
            _unknown_agent(f"baselines[{i}]", b, kind)
    tune = data.get("tune", [])
    if isinstance(tune, Mapping):
        tune = [tune]
    if not isinstance(tune, list):
        _fail("tune", "expected [[tune]] tables")
    tuned = tuple(_tuned(entry, i, kind) for i, entry in enumerate(tune))
    if not tuned and not baselines:
        _fail("tune", "nothing to run: give [[tune]] entries or baselines")
    labels = [t.label for t in tuned] + list(baselines)
    for i, label in enumerate(labels):
        if label in labels[:i]:
            where = f"tune[{i}].label" if i < len(tuned) else f"baselines[{i - len(tuned)}]"
            _fail(where, f"the label {label!r} is used twice (give a tuned agent its own label)")
    criterion = _criterion(data.get("select", {}))
    if criterion.metric not in kind.metrics:
        _fail("select.metric", f"unknown metric {criterion.metric!r}; this experiment has {', '.join(kind.metrics)}")
    for i, t in enumerate(tuned):
        for j, parameters in enumerate(t.configurations):
            try:
                kind.check({"agent": t.agent, "parameters": parameters, "options": options})
            except (TypeError, ValueError, KeyError) as error:
                names = ", ".join(f"{k} = {v!r}" for k, v in parameters.items())
                _fail(f"tune[{i}].parameters", f"the agent {t.agent!r} refuses {names}: {error}")
    return SweepSpec(experiment, tune_seeds, test_seeds, tuple(baselines), tuned, options, criterion, description)
