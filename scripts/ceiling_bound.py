"""The upper bound of docs/results.md, "The ceiling": no reach of subtask A in 2 movements.

For every state the ceiling and the equilibrium planner start a reach from (the state of each
reach, seeds 10-19, 3,000 movements of subtask A and of B each; each distinct state once), plus 300 synthetic states inside
the goal circle of a target (joint angles in it, rates up to +-2 rad/s, equilibrium up to
+-10 deg off), this script simulates all 17 x 17 two-movement sequences toward the task's other
target and reports: how many reach it, and the largest change of the elbow angle over one and
over two movements. With the largest two-movement change below the elbow gap of the targets
(baselines.ceiling.elbow_gap), a reach needs 3 movements (reach_movement_bound).

    PYTHONPATH=python python scripts/ceiling_bound.py

It first checks, from a reach state of the ceiling's own cycle, whether any shortest reach
ends where the next reach could be shorter (cycle_lookahead).
"""

import math
import sys

import numpy as np

import becca_cpp as bc
from becca_cpp.arm.kinematics import arm_kinematics
from becca_cpp.baselines import OracleAgent
from becca_cpp.baselines.ceiling import CeilingAgent, elbow_gap, reach_movement_bound
from becca_cpp.commands import single_bit_commands


def reach_states(task, seeds, n):
    """The distinct (to 1e-6) states the two controllers reach a target in."""
    out, seen = [], set()
    for seed in seeds:
        for make in (CeilingAgent, OracleAgent):
            world = bc.ArmWorld(seed=seed)
            world.set_task(task)
            state = world.reset(seed=seed)
            agent = make(world)
            for _ in range(n):
                state = world.step(agent.step(state)[:16])
                info = world.info
                key = tuple(np.round(np.concatenate([info["joint_angles"], info["joint_velocities"],
                                                     info["equilibrium"]]) * 1e6).astype(int).tolist())
                if info["reached"] and key not in seen:
                    seen.add(key)
                    out.append((info["joint_angles"].copy(), info["joint_velocities"].copy(),
                                info["equilibrium"].copy(), world.target_index))
    return out


def synthetic_states(world, task, n, rng):
    k = arm_kinematics(world)
    out = []
    while len(out) < n:
        index = int(rng.integers(2))
        target = np.asarray(task[index])
        (q,) = k.inverse(target)[:1]
        q = np.asarray(q) + rng.uniform(-0.15, 0.15, 2)
        if np.hypot(*(k.hand(*q) - target)) >= k.goal_radius:
            continue
        dq = rng.uniform(-2, 2, 2)
        eq = q + rng.uniform(-math.radians(10), math.radians(10), 2)
        out.append((q, dq, eq, (index + 1) % 2))
    return out


def cycle_lookahead(seed=10):
    """From a reach state of the ceiling's cycle (seed ``seed``): every shortest reaching
    sequence to the current target (3 movements in A, 4 in B), and whether from its end the
    next target can be reached in one movement fewer (A: 2 movements, exhaustive; B: 3, by the
    ceiling's pruned search). A 3 + 2 (or 4 + 3) pattern would beat the ceiling's cycle."""
    for name, task, depth in (("A", bc.SUBTASK_A, 3), ("B", bc.SUBTASK_B, 4)):
        world = bc.ArmWorld(seed=seed)
        world.set_task(task)
        state = world.reset(seed=seed)
        agent = CeilingAgent(world)
        for _ in range(80):
            state = world.step(agent.step(state)[:16])
        while not world.info["reached"]:
            state = world.step(agent.step(state)[:16])
        node = agent._real_state()
        target, following = agent._targets()
        agent._model.set_task([target])
        found = []

        def extend(state_, prefix):
            for c in range(len(agent.commands)):
                child, reached, _ = agent._simulate(state_, c)
                if reached:
                    if len(prefix) + 1 == depth:
                        found.append(prefix + (c,))
                        ends.append(child)
                elif len(prefix) + 1 < depth and agent._feasible(child[2], depth - len(prefix) - 1, target):
                    extend(child, prefix + (c,))

        ends = []
        extend(node, ())
        shorter = CeilingAgent(world, max_depth=depth - 1,
                               residual_bound=None if depth - 1 <= 2 else agent.residual_bound)
        hits = sum(shorter.search(end, following) is not None for end in ends)
        print(f"subtask {name}, seed {seed}: {len(found)} reaching sequences of {depth} movements from the cycle's "
              f"reach state; {hits} of their ends allow a reach of the next target in {depth - 1}")
        sys.stdout.flush()


def main(n_moves=3000, n_synthetic=300):
    commands = single_bit_commands(bc.ArmWorld().command_mask)[:, :16]
    rng = np.random.default_rng(0)
    for name, task in (("A", bc.SUBTASK_A), ("B", bc.SUBTASK_B)):
        model = bc.ArmWorld()
        (s_lo, s_hi), (e_lo, e_hi) = arm_kinematics(model).limits
        real = reach_states(task, range(10, 20), n_moves)
        states = real + synthetic_states(model, task, n_synthetic, rng)
        reaches, change1, change2, used = 0, 0.0, 0.0, 0
        real_reaches, real_change2 = 0, 0.0
        for number, (q, dq, eq, nxt) in enumerate(states):
            if number == len(real):
                real_reaches, real_change2 = reaches, change2
            q = np.clip(q, [s_lo, e_lo], [s_hi, e_hi])
            eq = np.clip(eq, [s_lo, e_lo], [s_hi, e_hi])
            model.set_task([task[nxt]])
            used += 1
            for c1 in commands:
                model.set_joint_state(q, dq, eq)
                model.step(c1)
                i1 = model.info
                change1 = max(change1, abs(i1["joint_angles"][1] - q[1]))
                node = (i1["joint_angles"].copy(), i1["joint_velocities"].copy(), i1["equilibrium"].copy())
                for c2 in commands:
                    model.set_joint_state(np.clip(node[0], [s_lo, e_lo], [s_hi, e_hi]), node[1], node[2])
                    model.step(c2)
                    i2 = model.info
                    change2 = max(change2, abs(i2["joint_angles"][1] - q[1]))
                    reaches += bool(i2["reached"]) or bool(i1["reached"])
        gap = elbow_gap(model, *task)
        bound = reach_movement_bound(gap, [change1, change2])
        print(f"subtask {name}: {len(real)} distinct reach states of the controllers: {len(real) * 289} two-movement "
              f"sequences, {real_reaches} reach the other target, largest elbow change over 2 movements "
              f"{math.degrees(real_change2):.2f} deg")
        print(f"subtask {name}: with {n_synthetic} synthetic states, {used} start states, {used * 289} two-movement "
              f"sequences, {reaches} reach the other target; largest elbow change over 1 movement {math.degrees(change1):.2f} deg, over 2 "
              f"{math.degrees(change2):.2f} deg; elbow gap {math.degrees(gap):.2f} deg; bound: {bound}")
        sys.stdout.flush()


if __name__ == "__main__":
    cycle_lookahead()
    main()
