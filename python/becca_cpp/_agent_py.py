"""bc.Agent's Python reference path: the orchestration of one step written in Python.

bc.Agent runs it when its Planner is not the built-in one (a bc.Planner subclass that overrides
the rule's methods or ``choose``, a Planner with a callable exploration, any object with
``choose``), and :class:`becca_cpp.agent.ReferenceAgent` always does. It is the reference the
C++ Agent (becca::agent::Agent, the native path) was ported from, statement for statement where
the order matters; tests/python/agent/test_native_agent.py keeps the two equal.
"""

from __future__ import annotations

import numpy as np

from .planner import FOLLOW, FOLLOW_CHAIN, Decision, Planner


class PythonPath:
    """The step, the goal change and the reset in Python (mixed into :class:`becca_cpp.Agent`)."""

    def _python_step(self, state) -> np.ndarray:
        """Steps 2-8 of :meth:`Agent.step` (the goal, step 1, is the Agent's)."""
        if self._observation is not None:
            state = self._observation.view(state)
        for transform in self._before_observe:
            transform.before_observe(state)
        engine, planner = self._engine, self.planner
        if self._coarse is not None:
            self._coarse.before_observe(state, engine, self.steps)
        replay = self._goal_replay
        if replay is not None:
            replay.before_observe(state)
        goal = self._goal
        hazard = self._hazard
        narrowing = self._narrowing
        # The goal the engine judges this state against: the sub-goal on a chain segment.
        observed = goal if getattr(planner, "subgoal", None) is None else self._observed_goal(state)
        if hazard is None:
            event = engine.observe(state, observed)
        else:
            event = engine.observe_with_hazard(state, observed, hazard, self._hazard_view)
        self._last_event = event
        if replay is not None and goal is not None:
            replay.after_observe(state, goal)  # nothing unless the rule is scoped
        for transform in self._after_observe:
            if event in transform.events:
                self._projections_added += transform.after_observe(engine, event)
        commands = self._commands
        if hazard is None or not self._decides:
            decision = planner.choose(engine, state, goal, commands, self._rng)
        else:
            decision = planner.choose(engine, state, goal, commands, self._rng, hazard=hazard)
        if type(decision) is Decision and type(planner) is Planner and commands is self._valid_commands:
            # bc.Planner's own commands: rows of the validated action set, or plan commands
            # masked to its command bits; nothing to check.
            command = decision.command
            self.carry_out(engine, decision)
        else:
            is_decision = isinstance(decision, Decision)
            command = decision.command if is_decision else decision
            if command.shape != (self.n_bits,) or not self._is_command(command):
                raise ValueError(f"{type(planner).__name__}.choose returned a command with shape "
                                 f"{np.shape(command)} or with bits outside the command mask")
            if is_decision:
                self.carry_out(engine, decision)
        if narrowing is not None:
            # Only a judgement of the followed plan or the start of a plan concerns it (most
            # steps continue a plan or explore: no call).
            kind = decision.kind if type(decision) is Decision else None
            if kind == FOLLOW or kind == FOLLOW_CHAIN or event == "success" or event == "failure":
                narrowing.after_decision(engine, decision, kind)
        self._steps += 1
        return command

    def _python_set_goal(self, goal) -> None:
        """The goal setter's effects (:attr:`Agent.goal`): ``goal`` differs from the current one."""
        if goal is None or self._goal is None:
            changed = True
        else:
            changed = not np.array_equal(np.asarray(goal.masks), np.asarray(self._goal.masks))
        old, self._goal = self._goal, goal
        if changed:
            if self.engine.following is not None:
                self.engine.cancel()
            if self._decides:
                self.planner.drop_chain()
            # (no goal, or none before: the per-goal counts and the replay wait for a goal)
            if self._learned is not None and old is not None and goal is not None:
                self._learned.on_goal(np.asarray(old.masks), np.asarray(goal.masks))
            if self._goal_replay is not None and goal is not None:
                self._goal_replay.on_goal(goal, self.engine)

    def _python_reset(self) -> None:
        """:meth:`Agent.reset` on the Python path."""
        self.engine.reset_history()
        if self._goal_replay is not None:
            self._goal_replay.reset()
        if self._decides:
            self.planner.reset()
        else:
            reset = getattr(self.planner, "reset", None)  # a bare controller may have one
            if callable(reset):
                reset()
        self._last_event = None

    def _is_command(self, command) -> bool:
        """No bit of ``command`` (shape (n_bits,)) is set outside the command mask.

        A Planner returns the same few commands over and over, so a bool array's bytes are
        remembered once checked: a repeat costs a set look-up, not a masked scan (about 1 us
        per step). The set is bounded (cleared at 4,096 entries).
        """
        if type(command) is not np.ndarray or command.dtype.kind != "b":
            return not command[self._non_command_bits].any()
        key = command.tobytes()
        if key in self._checked_commands:
            return True
        if command[self._non_command_bits].any():
            return False
        if len(self._checked_commands) >= 4096:
            self._checked_commands.clear()
        self._checked_commands.add(key)
        return True

    def _observed_goal(self, state):
        """The goal the engine judges this state against: the Planner's sub-goal while it
        follows one sequence of a chained plan (docs/agent.md, "Chained plans"), else the goal.

        If the real goal is reached on the way to a junction, the segment is abandoned
        (``engine.cancel``: neither reinforced nor weakened) and the chain dropped, so the
        engine sees the goal reached without a plan and stores the history as usual.
        """
        subgoal = self.planner.subgoal if self._decides else None
        if subgoal is None:
            return self._goal
        if self._goal.satisfied(state):
            self.engine.cancel()
            self.planner.drop_chain()
            return self._goal
        return subgoal
