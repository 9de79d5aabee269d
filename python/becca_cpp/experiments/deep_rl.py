"""Deep RL on the arm (stable-baselines3): DQN and PPO through the same reaching protocol.

What a reader would reach for instead of S-Learning: an off-the-shelf deep RL agent with an MLP
on the same 246 state bits, choosing among the same 17 commands (``becca_cpp.gym.ArmReachEnv``).
Each job runs the paper's protocol exactly as :func:`becca_cpp.experiments.reach.run_job` does
for the other agents:

- the world is the job's arm reset with the job's seed (the same initial posture as every other
  agent of that seed; the seed SB3 passes to ``reset`` is replaced by it, see _make_env), as a
  one-arm ``ArmReachVectorEnv`` that SB3 steps directly (``becca_cpp.gym.sb3_vec_env``);
- the arm is never reset: the environment never terminates and has no time limit, so SB3 sees
  one endless episode (DQN and PPO both handle that: DQN bootstraps every transition, PPO
  bootstraps the value at the end of each rollout);
- the task is switched (A -> B -> A) by a callback at the epoch boundaries; the agent is not
  told, and its networks, replay buffer and exploration schedule carry on;
- goals are counted per block from ``info["reached"]``.

Hyperparameters are fixed in DQN_PARAMS and PPO_PARAMS below, chosen before any run from SB3's
defaults and the usual small-problem settings; they were not tuned on this protocol.

Needs the ``rl`` extra: ``pip install ".[rl]"`` in a checkout (stable-baselines3, gymnasium, torch).
"""

from __future__ import annotations

import time
from typing import Any, Callable, Dict, Optional

import numpy as np

__all__ = ["RL_AGENTS", "RL_LABELS", "DQN_PARAMS", "PPO_PARAMS", "missing_requirements",
           "INSTALL_HINT", "run_rl_job"]

from .agents import agent_names as _agent_names
from .agents import agents as _agents

# The deep-RL entries of the agent registry (experiments/agents.py, family "rl").
RL_AGENTS = _agent_names("reach", family="rl")
RL_LABELS = {s.name: s.label for s in _agents("reach") if s.family == "rl"}
INSTALL_HINT = 'pip install ".[rl]" in the becca-cpp checkout'

# DQN (Mnih et al. 2015) as in SB3, MlpPolicy (two hidden layers of 64, ReLU: SB3's default).
# The protocol is 20,000 steps in all, so the values are scaled to that budget:
DQN_PARAMS: Dict[str, Any] = {
    "learning_rate": 1e-3,          # Adam step; SB3's DQN default is 1e-4, 1e-3 is its
                                    # classic-control setting (rl-zoo CartPole), for a short run
    "buffer_size": 20_000,          # transitions kept: the whole run (nothing is forgotten)
    "learning_starts": 1_000,       # random steps before the first update (one block)
    "batch_size": 32,               # SB3 default
    "gamma": 0.99,                  # per iteration; SB3 default. A random reach takes ~400
                                    # iterations, a good one ~4-10
    "train_freq": 4,                # one gradient step every 4 environment steps (SB3 default)
    "gradient_steps": 1,
    "target_update_interval": 500,  # steps between target-network copies (SB3 default 10,000
                                    # is half the run; 500 as in rl-zoo's small tasks)
    "exploration_fraction": 0.25,   # epsilon falls linearly over the first 5,000 steps ...
    "exploration_initial_eps": 1.0,
    "exploration_final_eps": 0.05,  # ... to 0.05 (SB3 default), and stays there through B
                                    # and A2: the agent is not told the task changed
}

# PPO (Schulman et al. 2017) with SB3's defaults, MlpPolicy (64-64, tanh). n_steps 2048 gives
# 9 policy updates over the 20,000 steps (the last 1,568 steps are collected but not trained
# on); nothing is changed for the protocol.
PPO_PARAMS: Dict[str, Any] = {
    "learning_rate": 3e-4,
    "n_steps": 2048,
    "batch_size": 64,
    "n_epochs": 10,
    "gamma": 0.99,
    "gae_lambda": 0.95,
    "clip_range": 0.2,
    "ent_coef": 0.0,
}


def missing_requirements() -> Optional[str]:
    """None if stable-baselines3, gymnasium and torch import, else a message naming the fix."""
    missing = []
    for module in ("torch", "gymnasium", "stable_baselines3"):
        try:
            __import__(module)
        except ImportError:
            missing.append(module)
    if not missing:
        return None
    return (f"the deep-RL agents ({', '.join(RL_AGENTS)}) need {', '.join(missing)}: "
            f"install them with {INSTALL_HINT}")


def _env_task(task: str):
    """The task as the Gymnasium environment takes it: the names "A" and "B" as they are, the
    other tasks of ``becca reach --protocol`` (experiments/protocols.py) as their targets."""
    if task in ("A", "B"):
        return task
    from .protocols import task_targets
    return [list(t) for t in task_targets(task)]


def _make_env(seed: int, first_task):
    """The job's arm as a one-arm ArmReachVectorEnv seen by SB3 (becca_cpp.gym.sb3_vec_env).

    SB3 seeds the environment's first reset with the model seed; the other agents of the
    protocol meet ArmWorld reset with the world seed, so the world is reset with that
    (``world_seeds``). The arm is reset once (SB3's first reset) and never again (no episode
    ends). The adapter's ``world_seconds`` adds up the time spent in the arm's steps, as
    reach.run_job reports it for the other agents; ``reset_infos_`` holds the hand and joint
    angles after the reset (the start of the first hand path of Fig. 3). One C++ call steps the
    arm (bc.ArmBatch), without Gymnasium's wrappers or SB3's DummyVecEnv in between; the
    transitions SB3 sees are those of ArmReachEnv (tests/python/gym_env/test_arm_vector_env.py).
    """
    from becca_cpp.gym import ArmReachVectorEnv, sb3_vec_env

    return sb3_vec_env(ArmReachVectorEnv(1, task=first_task, max_episode_steps=None), world_seeds=[seed])


def _model(name: str, env, seed: int):
    import stable_baselines3 as sb3
    from stable_baselines3.common.logger import Logger

    model: Any
    if name == "dqn":
        model = sb3.DQN("MlpPolicy", env, seed=seed, device="cpu", verbose=0, **DQN_PARAMS)
    elif name == "ppo":
        model = sb3.PPO("MlpPolicy", env, seed=seed, device="cpu", verbose=0, **PPO_PARAMS)
    else:
        raise ValueError(f"unknown deep-RL agent {name!r}; choose from {', '.join(RL_AGENTS)}")
    # A logger with no outputs: without one, SB3's learn() makes an empty SB3-<date> folder in
    # the temp directory on every call. It writes nothing and draws no random numbers.
    model.set_logger(Logger(folder=None, output_formats=[]))
    return model


def run_rl_job(job, agent_seed: int, hand_paths: Callable,
               report: Callable = lambda key, n: None) -> dict:
    """Runs one SB3 agent through ``job.protocol`` on the job's world seed; returns its record.

    The record has the same fields as reach.run_job's (goals_per_block, seconds, ...), with
    ``agent_seconds`` = everything but the world's steps (SB3's prediction, training and
    bookkeeping) and ``memory_per_block`` None."""
    import torch
    from stable_baselines3.common.callbacks import BaseCallback

    torch.set_num_threads(1)  # 2 shared cores; one job per worker process
    started = time.perf_counter()
    protocol = job.protocol
    env = _make_env(job.seed, _env_task(protocol.epochs[0].task))
    model = _model(job.agent, env, agent_seed)

    # Epoch boundaries in steps: after step boundary[i] the task becomes epochs[i + 1].task.
    boundaries = np.cumsum([e.iterations for e in protocol.epochs])
    total = int(boundaries[-1])
    reached = np.zeros(total, dtype=bool)
    info_names = ("hand", "target", "joint_angles")
    info = {name: np.full((total, 2), np.nan) for name in info_names}

    class ProtocolCallback(BaseCallback):
        """Counts goals from info, logs the hand, switches the task at the epoch boundaries."""

        def _on_step(self) -> bool:
            t = self.num_timesteps - 1          # index of the step just taken
            step_info = self.locals["infos"][0]
            reached[t] = bool(step_info["reached"])
            for name in info_names:
                info[name][t] = step_info[name]
            done = t + 1
            if done % protocol.block == 0:
                report((job.agent, job.seed), protocol.block)
            epoch = int(np.searchsorted(boundaries, done, side="right"))
            if done in boundaries and epoch < len(protocol.epochs):
                # Only the world changes; the model is neither reset nor told (paper IV).
                env.vector_env.set_task(_env_task(protocol.epochs[epoch].task))
            # Stop at the protocol's end: PPO collects whole rollouts of n_steps and would
            # otherwise run on to the next multiple of 2048 (the last partial rollout is not
            # trained on).
            return done < total

    model.learn(total_timesteps=total, callback=ProtocolCallback(), progress_bar=False)
    if model.num_timesteps != total:
        raise RuntimeError(f"{job.agent}: SB3 ran {model.num_timesteps} steps, expected {total}")

    goals = reached.reshape(protocol.n_blocks, protocol.block).sum(axis=1)
    # The targets shown in each epoch: evidence that the callback switched the task in time.
    epoch_targets, start = {}, 0
    for epoch, stop in zip(protocol.epochs, boundaries):
        targets = np.unique(info["target"][start:stop].round(4), axis=0)
        epoch_targets[epoch.name] = [tuple(float(v) for v in t) for t in targets]
        start = stop
    seconds = time.perf_counter() - started
    params = DQN_PARAMS if job.agent == "dqn" else PPO_PARAMS
    import stable_baselines3 as sb3
    result = {
        "agent": job.agent,
        "seed": job.seed,
        "agent_seed": agent_seed,
        "parameters": {"library": f"stable-baselines3 {sb3.__version__}, torch {torch.__version__}",
                       "policy": "MlpPolicy", "net_arch": repr(model.policy.net_arch),
                       "episodes": "one, never reset (no termination, no time limit)",
                       "torch_threads": 1, **params},
        "goals_per_block": goals.astype(int).tolist(),
        "memory_per_block": [None] * protocol.n_blocks,
        "explore_fraction_per_block": None,
        "engine_file": None,
        "epoch_targets": epoch_targets,
        "seconds": seconds,
        "agent_seconds": seconds - env.world_seconds,
        "world_seconds": env.world_seconds,
    }
    if job.record_paths:
        initial = {name: np.asarray(env.reset_infos_[name][0], dtype=float) for name in ("hand", "joint_angles")}
        result.update(hand_paths(reached, info, initial, protocol))
    return result
