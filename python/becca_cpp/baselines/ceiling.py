"""The ceiling: the fewest movements to each target under the world's own dynamics.

:class:`CeilingAgent` searches command sequences on a model copy of the arm, started from the
state the real world is in (joint angles, joint rates, equilibrium), and issues the shortest
sequence that ends with the hand inside the goal circle. Unlike the equilibrium planner
(:class:`~becca_cpp.baselines.oracle.OracleAgent`), which assumes the arm settles at its
equilibrium, it uses the movement's transient, what is still moving at the end of a movement,
and the whole 4 cm radius: it plans on the simulation, not on a model of it.

How close is it to the optimum? docs/results.md, "The ceiling", gives both numbers: what this
controller reaches (the best controller known) and an upper bound on goals per block with its
argument (:func:`reach_movement_bound`).
"""

from __future__ import annotations

import math
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from ..arm.kinematics import arm_kinematics
from ._actions import _command_set

__all__ = ["CeilingAgent", "reach_movement_bound", "elbow_gap"]


class CeilingAgent:
    """Shortest command sequence to the current target, found by search on a copy of the arm.

    **Search.** Iterative deepening over sequences of the action set (by default the agents'
    17 commands: rest or one command bit), depth 1, 2, ... up to ``max_depth``. Every node is
    simulated: a model world (``ArmWorld`` with the real world's parameters) is put at the
    node's joint angles, rates and equilibrium (``set_joint_state``) and makes one movement.
    A sequence counts as reaching when the model reports ``reached`` for the target (the
    world's own rule: hand centre within ``reach_tolerance``) *and* its hand is at least
    ``margin`` inside the circle. The margin covers the model's error: ``set_joint_state``
    rebuilds the two bodies from the joint angles, so the micrometre drift of the real world's
    joints is not copied (measured: hand within 14 um of the real world's after a movement;
    docs/results.md). Among the shortest reaching sequences the search keeps the one whose end
    is best for the next target of the task (fewest equilibrium-planner commands to it, then the
    smallest joint speed, then the smallest distance to the current target).

    **Pruning.** A prefix is dropped when no equilibrium the remaining moves can reach puts the
    hand within ``reach_tolerance + residual_bound`` of the target. ``residual_bound`` bounds
    how far the hand ends a movement from the forward kinematics of its equilibrium; pruning is
    exact only if no reaching sequence ends further from its equilibrium than that. The default
    (6 cm) is 3.6 times the largest residual measured at the end of a reach
    (docs/results.md); ``residual_bound=None`` turns pruning off (an exhaustive search).

    **Plan memo.** The search runs when a plan is needed: at the start of each reach, or when a
    plan ended without the reach it predicted. Plans are kept under the arm's state rounded to
    ``memo_resolution`` (rad, rad/s) and the target: once the arm is in a cycle the states
    recur to 1e-14, and a repeat costs a look-up. If the deepest search finds no reaching
    sequence, the agent issues the equilibrium planner's command (counted in ``fallbacks``);
    that outcome is kept in the memo too, so a cycle with a reach longer than ``max_depth``
    (the `changes` protocol's R20 takes 5 movements) does not repeat the failed search.

    Counters (``stats``): ``searches``, ``memo_hits``, ``simulated`` (movements simulated by
    the searches), ``mispredicted`` (plans that ended without their reach), ``fallbacks``,
    ``clamped`` (nodes whose angles lay a hair outside the joint range, at a stop, and were
    put at the stop for the model).
    """

    memo_size = 65_536

    def __init__(self, world, max_depth: int = 4, margin: float = 2e-4,
                 residual_bound: Optional[float] = 0.06, memo_resolution: float = 1e-7,
                 commands: Optional[np.ndarray] = None):
        import becca_cpp as bc
        if not isinstance(max_depth, (int, np.integer)) or isinstance(max_depth, bool) or max_depth < 1:
            raise ValueError(f"max_depth must be an int >= 1, got {max_depth!r}")
        self.world = world
        self.kinematics = arm_kinematics(world)
        self.radius = self.kinematics.goal_radius
        if not (0.0 <= margin < self.radius):
            raise ValueError(f"margin must be in [0, {self.radius}) m, got {margin}")
        if residual_bound is not None and not (residual_bound >= 0 and math.isfinite(residual_bound)):
            raise ValueError(f"residual_bound must be a non-negative number of metres or None, got {residual_bound}")
        if not (memo_resolution > 0 and math.isfinite(memo_resolution)):
            raise ValueError(f"memo_resolution must be a positive number, got {memo_resolution}")
        self.max_depth = int(max_depth)
        self.margin = float(margin)
        self.residual_bound = None if residual_bound is None else float(residual_bound)
        self.memo_resolution = float(memo_resolution)
        self.commands = _command_set(world.command_mask, commands)
        self._bits = self.commands[:, np.asarray(world.command_mask, dtype=bool)]  # (n, 16)
        self._delta = np.array([self.kinematics.command_delta(c) for c in self.commands])
        self._model = bc.ArmWorld(params=world.params)
        (self._s_lo, self._s_hi), (self._e_lo, self._e_hi) = self.kinematics.limits
        # The largest equilibrium move of one joint in one command (for the pruning boxes).
        self._max_step = np.abs(self._delta).max(axis=0)
        from .oracle import OracleAgent
        self._planner = OracleAgent(world, commands=self.commands)  # fallback and tie-break
        self._fields: Dict[Tuple[float, float], tuple] = {}
        self._memo: Dict[tuple, Optional[Tuple[int, ...]]] = {}  # None: the search found nothing
        self._plan: List[int] = []
        self._plan_target: Optional[tuple] = None
        self.stats = {"searches": 0, "memo_hits": 0, "simulated": 0, "mispredicted": 0,
                      "fallbacks": 0, "clamped": 0}

    # ---------------------------------------------------------------------------------------
    # The world's state and task

    def _real_state(self):
        info = self.world.info
        return (np.asarray(self.world.joint_angles, dtype=float),
                np.asarray(self.world.joint_velocities, dtype=float),
                np.asarray(info["equilibrium"], dtype=float))

    def _targets(self):
        task = self.world.task
        index = int(self.world.target_index)
        return (tuple(map(float, task[index])), tuple(map(float, task[(index + 1) % len(task)])))

    # ---------------------------------------------------------------------------------------
    # The model

    def _simulate(self, node, command: int):
        """One movement of the model from ``node`` = (angles, rates, equilibrium)."""
        q, dq, eq = node
        q_set = np.array([min(max(q[0], self._s_lo), self._s_hi), min(max(q[1], self._e_lo), self._e_hi)])
        if q_set[0] != q[0] or q_set[1] != q[1]:
            self.stats["clamped"] += 1
        self._model.set_joint_state(q_set, dq, eq)
        self._model.step(self._bits[command])
        info = self._model.info
        self.stats["simulated"] += 1
        return ((np.asarray(info["joint_angles"], dtype=float), np.asarray(info["joint_velocities"], dtype=float),
                 np.asarray(info["equilibrium"], dtype=float)),
                bool(info["reached"]) and float(info["distance"]) <= self.radius - self.margin,
                float(info["distance"]))

    def _field(self, target):
        """For pruning: a summed-area table of the equilibria (0.5 deg grid) whose hand lies
        within reach_tolerance + residual_bound (+ the grid's slack) of ``target``."""
        entry = self._fields.get(target)
        if entry is None:
            step = math.radians(0.5)
            s = np.arange(self._s_lo, self._s_hi + step, step)
            e = np.arange(self._e_lo, self._e_hi + step, step)
            hand = self.kinematics.hand(s[:, None], e[None, :])
            distance = np.hypot(hand[0] - target[0], hand[1] - target[1])
            # A point of the box lies within half a cell of a grid point; the hand moves at
            # most (upper arm + forearm) * ds + forearm * de for joint changes ds, de.
            slack = 0.5 * step * (self.kinematics.upper_arm + 2 * self.kinematics.forearm)
            good = distance <= self.radius + self.residual_bound + slack
            table = np.zeros((len(s) + 1, len(e) + 1), dtype=np.int64)
            table[1:, 1:] = good.cumsum(0).cumsum(1)
            entry = (s[0], e[0], step, table)
            self._fields[target] = entry
        return entry

    def _feasible(self, eq, remaining: int, target) -> bool:
        """Can ``remaining`` more commands move the equilibrium to where the hand could reach
        ``target``? (Always True without a residual bound.)"""
        if self.residual_bound is None:
            return True
        s0, e0, step, table = self._field(target)
        n_s_max, n_e_max = table.shape[0] - 1, table.shape[1] - 1
        for n_s in range(remaining + 1):
            n_e = remaining - n_s
            ds, de = n_s * self._max_step[0], n_e * self._max_step[1]
            lo_s = max(self._s_lo, eq[0] - ds)
            hi_s = min(self._s_hi, eq[0] + ds)
            lo_e = max(self._e_lo, eq[1] - de)
            hi_e = min(self._e_hi, eq[1] + de)
            i0 = max(0, int(math.floor((lo_s - s0) / step)))
            i1 = min(n_s_max, int(math.ceil((hi_s - s0) / step)) + 1)
            j0 = max(0, int(math.floor((lo_e - e0) / step)))
            j1 = min(n_e_max, int(math.ceil((hi_e - e0) / step)) + 1)
            if i1 > i0 and j1 > j0 and table[i1, j1] - table[i0, j1] - table[i1, j0] + table[i0, j0] > 0:
                return True
        return False

    # ---------------------------------------------------------------------------------------
    # The search

    def search(self, node, target, next_target=None):
        """The shortest reaching sequence from ``node`` (angles, rates, equilibrium) to
        ``target``: a tuple of command indices, or None if none within ``max_depth``."""
        self.stats["searches"] += 1
        target = tuple(map(float, target))
        self._model.set_task([target])
        children: Dict[tuple, tuple] = {}

        def expand(prefix, state):
            out = children.get(prefix)
            if out is None:
                out = [self._simulate(state, c) for c in range(len(self.commands))]
                children[prefix] = out
            return out

        for depth in range(1, self.max_depth + 1):
            found = []
            stack = [((), node)]
            while stack:
                prefix, state = stack.pop()
                level = len(prefix)
                for c, (child, reached, distance) in enumerate(expand(prefix, state)):
                    if level + 1 == depth:
                        if reached:
                            found.append((prefix + (c,), child, distance))
                    elif not reached and self._feasible(child[2], depth - level - 1, target):
                        # A prefix that already reaches was found at a smaller depth.
                        stack.append((prefix + (c,), child))
            if found:
                return min(found, key=lambda f: self._rank(f, next_target))[0]
        return None

    def _rank(self, found, next_target):
        sequence, (q, dq, eq), distance = found
        after = 0
        if next_target is not None:
            n, _ = self._planner.plan(eq, np.asarray(next_target, dtype=float))
            after = 99 if n is None else n
        return (after, float(np.hypot(*dq)), distance, sequence)

    # ---------------------------------------------------------------------------------------
    # The controller

    def _key(self, node, target):
        r = self.memo_resolution
        return (tuple(np.round(np.concatenate(node) / r).astype(np.int64).tolist()), target)

    def step(self, state: np.ndarray) -> np.ndarray:
        """The next command of the shortest plan to the current target (``state`` is not
        needed: the ceiling reads the world)."""
        target, next_target = self._targets()
        if self._plan and self._plan_target == target:
            return self.commands[self._plan.pop(0)].copy()
        if self._planned and not self._plan and not self.world.info["reached"]:
            self.stats["mispredicted"] += 1  # the plan ran out without its reach
        node = self._real_state()
        key = self._key(node, target)
        if key in self._memo:
            plan = self._memo[key]
            self.stats["memo_hits"] += 1
        else:
            plan = self.search(node, target, next_target)
            if len(self._memo) >= self.memo_size:
                self._memo.clear()
            self._memo[key] = plan  # None too: a search that found nothing is not repeated
        if plan is None:
            self.stats["fallbacks"] += 1
            self._plan, self._plan_target, self._planned = [], target, False
            return self._planner.step(state)
        self._plan, self._plan_target, self._planned = list(plan[1:]), target, True
        return self.commands[plan[0]].copy()

    _planned = False

    def reset(self) -> None:
        """Forget the current plan (the memo is kept: it depends only on the arm's state)."""
        self._plan, self._plan_target, self._planned = [], None, False


# --------------------------------------------------------------------------------------------
# The upper bound


def elbow_gap(world, first, second) -> float:
    """The smallest change of the elbow angle (rad) that takes the hand from within
    ``reach_tolerance`` of target ``first`` to within it of ``second``.

    The hand's distance from the shoulder depends on the elbow angle alone,
    ``r(e)^2 = l1^2 + l2^2 + 2 l1 l2 cos e``, decreasing in e on [0, pi]. Inside the goal
    circle of a target at distance ``d`` from the shoulder, r lies in [d - tol, d + tol]; the
    gap is the distance between the two targets' elbow intervals (0 if they overlap)."""
    k = arm_kinematics(world)
    tol = k.goal_radius
    l1, l2 = k.upper_arm, k.forearm

    def elbow(r):  # elbow angle for shoulder-to-hand distance r, clipped to [0, pi]
        c = (r * r - l1 * l1 - l2 * l2) / (2 * l1 * l2)
        return math.acos(min(1.0, max(-1.0, c)))

    d = [float(np.hypot(*(np.asarray(t, dtype=float) - k.shoulder))) for t in (first, second)]
    near, far = sorted(d)
    # The interval of the near target is at larger elbow angles.
    return max(0.0, elbow(near + tol) - elbow(far - tol))


def reach_movement_bound(gap: float, max_elbow_change: Sequence[float], block: int = 1000) -> dict:
    """The fewest movements a reach can take and the most goals per block that allows.

    ``max_elbow_change[k-1]`` is the largest change of the elbow angle measured over k
    consecutive movements (rad); a reach needs k movements at least where the change over
    k - 1 movements stays below ``gap`` (:func:`elbow_gap`). Reaches of a two-target task
    alternate between the targets, so consecutive reaches are at least k movements apart, and
    a block of ``block`` movements holds at most ceil(block / k) of them."""
    k = 1
    for change in max_elbow_change:
        if change < gap:
            k += 1
        else:
            break
    return {"min_movements_per_reach": k, "max_goals_per_block": -(-block // k)}
