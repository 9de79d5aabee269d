"""The Python Planner's chained plans and caches (mixed into _planner_py.PythonPlanner): the
chain state and its search, and the per-engine caches of the sequences' first elements and
commands. The rule's reference; the C++ Planner (becca::agent::Planner) reproduces it.
"""

from __future__ import annotations

from typing import Tuple

import numpy as np

from ._core import Goal
from ._planner_types import _MIN_CACHE_LIMIT, EXPLORE_EPSILON, EXPLORE_NO_PLAN, FOLLOW_CHAIN, Decision


class ChainRule:
    """Chained plans (docs/agent.md, "Chained plans") and the caches they and the rule read."""

    @property
    def chain_rest(self) -> Tuple[int, ...]:
        """Ids of the chain's sequences still to come after the segment being followed
        (empty off a chain)."""
        return self._chain_rest

    @property
    def chain_final_steps(self) -> int:
        """Steps to the real goal of the chain's last sequence (meaningful on a chain)."""
        return self._chain_final_steps

    def drop_chain(self) -> None:
        """Forget the chain being followed (the Agent calls this when its goal changes or is
        reached on the way to a junction). The engine's expectation is the caller's business."""
        self.subgoal = None
        self._chain_rest = ()
        self._no_chain.clear()  # the goal may have changed: cached empty searches were for the old one
        self._empty_searches = self._skip_searches = 0
        self._next_search = 0

    # ------------------------------------------------------------------------------------
    # Chained plans
    # ------------------------------------------------------------------------------------

    def _chain_or_explore(self, engine, state, goal, commands, rng, step, cancel):
        """No good direct plan: follow the next sequence of a chain if there is one, else explore."""
        if not self.chains:
            return self._explore(EXPLORE_NO_PLAN, commands, rng, cancel)
        rest, final_steps = self._chain_rest, self._chain_final_steps
        self._chain_rest = ()
        new_chain = False
        if not (rest and self._starts_in(rest[0], state)
                and all(sequence_id in self._library for sequence_id in rest[1:])):
            rest = ()  # none, or it no longer applies here, or a later sequence was evicted
            key = None
            if self.chain_cache:
                key = np.asarray(state, dtype=bool).tobytes()
                if self._no_chain.get(key) == len(self._library):
                    return self._explore(EXPLORE_NO_PLAN, commands, rng, cancel)
            if self._skip_searches > 0:
                self._skip_searches -= 1
                return self._explore(EXPLORE_NO_PLAN, commands, rng, cancel)
            if step < self._next_search:
                return self._explore(EXPLORE_NO_PLAN, commands, rng, cancel)
            found = engine.chains(goal, max_hops=self.max_hops, node_budget=self.node_budget,
                                  max_chains=self.max_chains, work_budget=self.work_budget)
            if self.chain_interval:
                self._next_search = step + self.chain_interval
            if self.chain_backoff:
                if any(c.hops >= 2 for c in found):
                    self._empty_searches = 0
                else:
                    self._empty_searches += 1
                    self._skip_searches = min(2 ** min(self._empty_searches - 1, 30), self.chain_backoff)
            if key is not None and not any(c.hops >= 2 for c in found):
                if len(self._no_chain) >= 65536:
                    self._no_chain.clear()
                self._no_chain[key] = len(self._library)
            # A 1-hop chain is a direct plan, already weighed (and found not good enough) above.
            chain = next((c for c in found if c.hops >= 2), None)
            if chain is not None:
                ids = tuple(int(i) for i in chain.ids)
                lengths = [self._load_plan(i) for i in ids[:-1]]
                if any(commands_ is None for commands_ in lengths):
                    chain = None
                else:
                    rest = ids
                    new_chain = True
                    final_steps = int(chain.steps_to_goal) - sum(len(c) - 1 for c in lengths)
        if not rest:
            return self._explore(EXPLORE_NO_PLAN, commands, rng, cancel)
        epsilon = self.exploration(step)
        if epsilon > 0.0 and rng.random() < epsilon:
            return self._explore(EXPLORE_EPSILON, commands, rng, cancel)
        self.chains_started += new_chain
        return self._follow_segment(engine, rest, final_steps, cancel)

    def _follow_segment(self, engine, rest, final_steps, cancel):
        """Follow ``rest[0]``: to its junction with ``rest[1]`` (sub-goal), or to the goal."""
        sequence_id = rest[0]
        plan_commands = self._plan_commands.get(sequence_id) or self._load_plan(sequence_id)
        if len(rest) == 1:  # the last sequence: judged against the real goal
            steps = final_steps
        else:
            # Sub-goal: the next sequence's first element, which must hold for it to match
            # (it is contained in the junction, this sequence's last element).
            mask = self._first_of(rest[1])
            if not mask.any():
                mask = np.asarray(self._library.sequence(sequence_id)[-1], dtype=bool)
            self.subgoal = Goal(mask[np.newaxis, :])
            steps = len(plan_commands) - 1
        self._chain_rest = tuple(rest[1:])
        self._chain_final_steps = final_steps
        return self._decided(Decision(self._rows[plan_commands[1]], FOLLOW_CHAIN, sequence_id, steps,
                                      subgoal=self.subgoal, chain=self._chain_rest, cancel=cancel))

    def _starts_in(self, sequence_id, state) -> bool:
        """The sequence is still stored and its first element is contained in ``state``."""
        if sequence_id not in self._library:
            return False
        return not (self._first_of(sequence_id) & ~np.asarray(state, dtype=bool)).any()

    def _first_of(self, sequence_id) -> np.ndarray:
        """A stored sequence's first element, a bool array of n_bits (cached with its commands
        by :meth:`_load_plan`; do not modify). KeyError if it is not stored."""
        first = self._first_rows.get(sequence_id)
        if first is None:
            if self._load_plan(sequence_id) is None:
                raise KeyError(sequence_id)
            first = self._first_rows[sequence_id]
        return first

    # ------------------------------------------------------------------------------------
    # Internals: command registry and per-sequence caches
    # ------------------------------------------------------------------------------------

    def _bind(self, engine, commands) -> None:
        """Start caches for a new engine or action set.

        The command bits are the union of the action set's rows. Commands met in plans are
        registered by their command bits; ``_rows[i]`` is command number ``i`` (read-only, so
        returning it without a copy is safe). Sequences never change once stored and ids are
        never reused, so "the command sequence ``id`` starts with" can be cached forever.
        """
        commands = np.asarray(commands, dtype=bool)
        if commands.ndim != 2 or commands.shape[0] < 1:
            raise ValueError(f"commands: expected a 2-D (n_commands >= 1, n_bits) array, got shape {commands.shape}")
        self._engine = engine
        self._fast = self._fast_query()
        self._library = engine.library  # a live view; each engine.library makes a new wrapper
        self._commands = commands
        self._n_bits = commands.shape[1]
        self._command_bits = np.flatnonzero(commands.any(axis=0))
        bits = self._command_bits  # (lo, hi) when they are the run lo..hi-1 (_load_plan)
        self._command_span = (int(bits[0]), int(bits[-1]) + 1) if bits.size and bits[-1] - bits[0] + 1 == bits.size else None
        self._command_mask = commands.any(axis=0)  # the command bits as a mask (engine.plan_choice)
        self._rows = []          # command index -> read-only bool (n_bits,)
        self._row_index = {}     # bytes of the command bits -> command index
        self._row_by_bytes = {}  # bytes of a whole row -> that row (_command_row)
        self._action_rows = [self._rows[self._register(row)] for row in commands]
        self._first_command = _IdTable()  # sequence id -> command index (element 1's command)
        self._plan_commands = {}  # sequence id -> tuple of command indices, one per element
        self._first_rows = {}     # sequence id -> its first element (_first_of)
        self._cache_limit = _MIN_CACHE_LIMIT  # see _prune_caches

    def _register(self, state_or_command) -> int:
        """Index of the command in the command bits of ``state_or_command`` (registering it)."""
        bits = np.asarray(state_or_command, dtype=bool)[self._command_bits]
        key = bits.tobytes()
        index = self._row_index.get(key)
        if index is None:
            row = np.zeros(self._n_bits, dtype=bool)
            row[self._command_bits] = bits
            row.setflags(write=False)
            index = len(self._rows)
            self._rows.append(row)
            self._row_index[key] = index
            self._row_by_bytes[row.tobytes()] = row
        return index

    def _command_row(self, command) -> np.ndarray:
        """The registered row of ``command``, a bool array of n_bits with only command bits set
        (``engine.plan_choice``'s choice): one look-up by its bytes, registering it if new."""
        row = self._row_by_bytes.get(command.tobytes())
        return row if row is not None else self._rows[self._register(command)]

    def _load_plan(self, sequence_id):
        """Cache and return the command indices of every element of a stored sequence.

        Returns None if the sequence is no longer in the library.
        """
        try:
            elements = self._library.sequence(sequence_id)
        except KeyError:
            return None
        # One look-up per element by the bytes of its command bits (the key _register uses),
        # cut from one copy of the sequence; only commands not met before are registered.
        length = len(elements)
        if self._command_span is not None:  # the command bits are one run: cut from the rows
            lo, hi = self._command_span
            raw, width = elements.tobytes(), self._n_bits
        else:
            raw, width = elements[:, self._command_bits].tobytes(), len(self._command_bits)
            lo, hi = 0, width
        known = self._row_index.get
        commands = []
        for i in range(length):
            index = known(raw[i * width + lo:i * width + hi])
            commands.append(index if index is not None else self._register(elements[i]))
        commands = tuple(commands)
        if len(self._plan_commands) >= self._cache_limit:
            self._prune_caches()
        self._plan_commands[sequence_id] = commands
        self._first_rows[sequence_id] = elements[0].copy()  # a copy: a view would keep every element
        if not self._fast:  # read only by _first_commands, which the fast query does not use
            self._first_command.set(sequence_id, commands[1])
        return commands

    def _prune_caches(self) -> None:
        """Forget the cached sequences the library no longer holds (dropped or evicted).

        Ids are never reused, so an entry of a dropped id is never needed again; without this
        the caches grow with every sequence ever stored, past the library's capacity. Called
        when a cache reaches ``_cache_limit``, which then becomes twice what is left (at least
        ``_MIN_CACHE_LIMIT``): the caches stay below about twice the library's size, and the
        O(library size) sweep is paid once per that many new entries (amortised O(1)).
        """
        ids = self._library.ids()
        stored = set(ids.tolist())
        for sequence_id in [i for i in self._plan_commands if i not in stored]:
            del self._plan_commands[sequence_id]
            self._first_rows.pop(sequence_id, None)
        self._first_command.keep(ids)
        self._cache_limit = max(_MIN_CACHE_LIMIT, 2 * len(self._plan_commands))

    @property
    def cached_sequences(self) -> int:
        """Number of sequences whose commands the Planner has cached (at most about twice the
        library's size, see ``_prune_caches``)."""
        return len(getattr(self, "_plan_commands", ()))

    def _first_commands(self, engine, ids) -> np.ndarray:
        """Command index each sequence in ``ids`` starts with (element 1), vectorized."""
        first = self._first_command.lookup(ids)
        unknown = np.flatnonzero(first < 0)
        if unknown.size:
            for position in unknown:  # plan_table's ids are in the library, so each loads
                first[position] = self._load_plan(int(ids[position]))[1]
        return first


class _IdTable:
    """A map from sequence ids to small ints with a vectorized lookup and no per-id array.

    Ids are kept in one sorted array (with their values beside it): new sequences get ever
    larger ids, so they are appended; the rare id below the largest (e.g. after loading a
    library) waits in a small dict until the next merge. :meth:`lookup` is one
    ``numpy.searchsorted``. Memory is proportional to the entries, which :meth:`keep` prunes,
    never to the largest id (an id of 2^33 costs one entry, not a 64 GiB array).
    """

    def __init__(self):
        self._ids = np.empty(256, dtype=np.int64)
        self._values = np.empty(256, dtype=np.intp)
        self._n = 0
        self._pending = {}  # id -> value for ids that arrived below the largest one

    def __len__(self) -> int:
        return self._n + len(self._pending)

    def set(self, sequence_id: int, value: int) -> None:
        n = self._n
        if n == 0 or sequence_id > self._ids[n - 1]:
            if n == self._ids.size:
                self._ids = np.concatenate([self._ids, np.empty(n, dtype=np.int64)])
                self._values = np.concatenate([self._values, np.empty(n, dtype=np.intp)])
            self._ids[n] = sequence_id
            self._values[n] = value
            self._n = n + 1
            return
        position = int(np.searchsorted(self._ids[:n], sequence_id))
        if self._ids[position] == sequence_id:
            self._values[position] = value
            return
        self._pending[sequence_id] = value
        if len(self._pending) > 64 + n // 8:
            self._merge()

    def lookup(self, ids: np.ndarray) -> np.ndarray:
        """The values of ``ids`` (an int array), -1 where an id is not in the table."""
        out = np.full(ids.shape, -1, dtype=np.intp)
        n = self._n
        if n:
            positions = np.minimum(np.searchsorted(self._ids[:n], ids), n - 1)
            hit = self._ids[positions] == ids
            out[hit] = self._values[positions[hit]]
        if self._pending:
            for position in np.flatnonzero(out < 0):
                out[position] = self._pending.get(int(ids[position]), -1)
        return out

    def keep(self, live_ids: np.ndarray) -> None:
        """Forget every id not in ``live_ids``."""
        self._merge()
        n = self._n
        alive = np.isin(self._ids[:n], live_ids)
        kept = int(alive.sum())
        self._ids[:kept] = self._ids[:n][alive]
        self._values[:kept] = self._values[:n][alive]
        self._n = kept
        size = max(256, 2 * kept)
        if self._ids.size > 2 * size:  # give memory back after a big prune
            self._ids = self._ids[:size].copy()
            self._values = self._values[:size].copy()

    def _merge(self) -> None:
        if not self._pending:
            return
        ids = np.concatenate([self._ids[:self._n], np.fromiter(self._pending, dtype=np.int64)])
        values = np.concatenate([self._values[:self._n], np.fromiter(self._pending.values(), dtype=np.intp)])
        order = np.argsort(ids, kind="stable")
        self._n = ids.size
        self._ids = np.concatenate([ids[order], np.empty(max(256, ids.size), dtype=np.int64)])
        self._values = np.concatenate([values[order], np.empty(max(256, ids.size), dtype=np.intp)])
        self._pending = {}
