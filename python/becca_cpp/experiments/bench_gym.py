"""The standard Gymnasium tasks at the budgets RL users compare at (``becca bench-gym``).

Every agent gets the same budget of environment steps (10^5 by default) on each task, on the
same seeds. The metrics are computed from what the environment itself returns, recorded by one
wrapper under every agent (:class:`_Recorder`), so S-Learning and the deep-RL agents are scored
by the same code:

- ``return_last10``: the mean return of the episodes that ended in the last 10% of the budget
  (the task's own return: the sum of its rewards). None when no episode ended there.
- ``steps_to_threshold``: the environment step at which the mean return of the last 10 ended
  episodes first reaches the task's threshold. The threshold is the task's "solved" value
  (``env.spec.reward_threshold``) where Gymnasium defines one, or else halfway from random's
  ``return_last10`` to the best agent's (computed over the agents of the run, in :func:`table`).
  None when it is never reached.
- Pendulum also reports ``upright_last10``: the fraction of the last 10% of the steps with
  cos(angle) > 0.9.

Agents:

- ``default``: ``bc.Agent.for_world(world)`` on the task's :class:`GymWorld` (its goal and, where
  GymWorld gives them, hazards: :data:`TASKS`). Nothing else is chosen per task.
- ``qlearning``: tabular Q-learning on the same bits and action set, learning from the signed
  reward of the environment (:class:`RewardQLearning`), not from the goal bit.
- ``random``: a uniformly random command every step.
- ``dqn``, ``ppo``: stable-baselines3 on the environment's own observations (one-hot for a
  Discrete one) and the same discrete actions, with the RL Zoo's hyper-parameters for the task
  where the Zoo has them (:data:`ZOO`), else SB3's defaults. They need the ``rl`` extra.
- ``sac``, ``td3``: the same for Reacher, on its continuous torques (its peers instead of DQN
  and PPO; ``GymTask.peers``). Reacher needs ``mujoco`` (and Gymnasium's ``imageio``).

The metric and the rule were fixed before any run (docs/lab/runs/bench-gym/README.md).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

__all__ = ["GymTask", "TASKS", "AGENTS", "DEEP_AGENTS", "ZOO", "RewardQLearning", "run_job", "summarize", "table"]

BUDGET = 100_000
LAST = 0.1            # the share of the budget the final metrics cover
WINDOW = 10           # episodes averaged for steps_to_threshold
UPRIGHT_COS = 0.9


@dataclass(frozen=True)
class GymTask:
    """One task: how to make the environment and its GymWorld, and how it is scored."""

    name: str
    env_id: str
    make_kwargs: Dict[str, Any] = field(default_factory=dict)
    world_options: Dict[str, Any] = field(default_factory=dict)  # GymWorld keywords (bins, goal, hazards, ...)
    # A Box action as these values on each of its dimensions, every combination one discrete
    # action (Pendulum: 3 torques; Reacher: each joint's torque -1, 0 or +1, 9 actions). The
    # deep peers of a continuous task (SAC, TD3) act on the Box itself.
    actions: Optional[Tuple[float, ...]] = None
    # The goal is the top bin of this observation group (None: the world's goal_mask()).
    goal_group: Optional[str] = None
    reach_within: Optional[float] = None           # Reacher: append "fingertip within this of the target"
    peers: Tuple[str, ...] = ("dqn", "ppo")        # the deep-RL agents this task is run with
    what: str = ""


CARTPOLE_BOUNDS = {"bins": 10, "low": [-2.4, -3.0, -0.21, -3.0], "high": [2.4, 3.0, 0.21, 3.0]}

# The tasks of issue 37, each with the goal the task states and the hazards it punishes.
TASKS: Dict[str, GymTask] = {t.name: t for t in (
    GymTask("cartpole", "CartPole-v1", {}, {**CARTPOLE_BOUNDS, "goal": None, "hazards": ("terminated",)},
            what="balance; hazard: the fall (an episode end by termination)"),
    GymTask("pendulum", "Pendulum-v1", {}, {}, actions=(-2.0, 0.0, 2.0), goal_group="observation[0]",
            what="swing up and hold; goal: cos(angle) in the top bin (> 0.8); torques -2, 0, +2"),
    GymTask("mountaincar", "MountainCar-v0", {}, {"goal": ("terminated",)}, what="goal: the flag"),
    GymTask("acrobot", "Acrobot-v1", {}, {"goal": ("terminated",)}, what="goal: the tip above the line"),
    GymTask("taxi", "Taxi-v4", {}, {"hazards": (("below", -1.0),)},
            what="goal: a correct drop-off (+20); hazard: an illegal action (-10)"),
    GymTask("cliffwalking", "CliffWalking-v1", {}, {"goal": ("terminated",), "hazards": (("below", -1.0),)},
            what="goal: the far corner; hazard: the cliff (-100)"),
    GymTask("frozenlake", "FrozenLake-v1", {"is_slippery": True}, {"hazards": ("terminated",)},
            what="4x4, slippery; goal: the goal tile; hazard: a hole"),
    GymTask("frozenlake8", "FrozenLake-v1", {"map_name": "8x8", "is_slippery": True}, {"hazards": ("terminated",)},
            what="8x8, slippery; goal: the goal tile; hazard: a hole"),
    # Observation: cos and sin of both joints (within +-1), the target (+-0.2 m), the joint
    # velocities (unbounded: +-10 rad/s, faster falls in the end bins), fingertip minus target
    # (+-0.4 m), then the appended flag "within 2 cm" (2 bins; its top bin is the goal).
    GymTask("reacher", "Reacher-v5", {},
            {"bins": (10,) * 10 + (2,), "low": [-1, -1, -1, -1, -0.2, -0.2, -10, -10, -0.4, -0.4, 0],
             "high": [1, 1, 1, 1, 0.2, 0.2, 10, 10, 0.4, 0.4, 1]},
            actions=(-1.0, 0.0, 1.0), goal_group="observation[10]", reach_within=0.02, peers=("sac", "td3"),
            what="the paper's task on MuJoCo: a two-link arm reaching a target; goal: the fingertip within "
                 "2 cm; each joint's torque -1, 0 or +1"),
)}

AGENTS = ("default", "qlearning", "random", "dqn", "ppo", "sac", "td3")
DEEP_AGENTS = ("dqn", "ppo", "sac", "td3")

# The RL Zoo's hyper-parameters (DLR-RM/rl-baselines3-zoo, hyperparams/dqn.yml and ppo.yml) for
# the tasks it has. "lin_X" there is a schedule falling linearly from X to 0; n_envs and
# normalize are the Zoo's vectorisation and VecNormalize. Tasks it lacks use SB3's defaults.
ZOO: Dict[Tuple[str, str], Dict[str, Any]] = {
    ("dqn", "CartPole-v1"): dict(learning_rate=2.5e-4, batch_size=512, buffer_size=100_000, learning_starts=0,
                                 gamma=0.99, target_update_interval=5000, train_freq=16, gradient_steps=4,
                                 exploration_fraction=0.06, exploration_final_eps=0.11),
    ("dqn", "MountainCar-v0"): dict(learning_rate=4e-3, batch_size=128, buffer_size=10_000, learning_starts=1000,
                                    gamma=0.98, target_update_interval=5000, train_freq=16, gradient_steps=8,
                                    exploration_fraction=0.2, exploration_final_eps=0.07,
                                    policy_kwargs={"net_arch": [256, 256]}),
    ("dqn", "Acrobot-v1"): dict(learning_rate=2.5e-4, batch_size=512, buffer_size=100_000, learning_starts=0,
                                gamma=0.99, target_update_interval=5000, train_freq=16, gradient_steps=4,
                                exploration_fraction=0.06, exploration_final_eps=0.11),
    ("ppo", "CartPole-v1"): dict(n_envs=8, n_steps=32, batch_size=256, gae_lambda=0.8, gamma=0.98, n_epochs=20,
                                 ent_coef=0.0, learning_rate="lin_0.001", clip_range="lin_0.2"),
    ("ppo", "MountainCar-v0"): dict(normalize=True, n_envs=16, n_steps=16, gae_lambda=0.98, gamma=0.99,
                                    n_epochs=4, ent_coef=0.0),
    ("ppo", "Acrobot-v1"): dict(normalize=True, n_envs=16, n_steps=256, gae_lambda=0.94, gamma=0.99, n_epochs=4,
                                ent_coef=0.0),
    # The Zoo's Pendulum PPO acts on the continuous torque with gSDE; here the actions are the
    # three torques every agent has, so gSDE (use_sde, sde_sample_freq) does not apply.
    ("ppo", "Pendulum-v1"): dict(n_envs=4, n_steps=1024, gae_lambda=0.95, gamma=0.9, n_epochs=10, ent_coef=0.0,
                                 learning_rate=1e-3, clip_range=0.2),
    # The Zoo's MuJoCo defaults (its sac.yml / td3.yml "mujoco-defaults"): 10,000 random steps
    # first; TD3 with Gaussian action noise of SD 0.1.
    ("sac", "Reacher-v5"): dict(learning_starts=10_000),
    ("td3", "Reacher-v5"): dict(learning_starts=10_000, action_noise_std=0.1),
}


def _gymnasium():
    import gymnasium
    return gymnasium


class _Recorder:
    """Wraps an environment and records every step's reward, its episode ends and, for
    Pendulum, whether it was upright; the same under every agent."""

    def __new__(cls, env):
        gymnasium = _gymnasium()

        class Recorder(gymnasium.Wrapper):
            def __init__(self, inner):
                super().__init__(inner)
                self.rewards: List[float] = []
                self.upright: List[bool] = []
                self.episode_returns: List[float] = []
                self.episode_ends: List[int] = []   # the step count when each episode ended
                self._return = 0.0

            def reset(self, **kwargs):
                self._return = 0.0
                return self.env.reset(**kwargs)

            def step(self, action):
                observation, reward, terminated, truncated, info = self.env.step(action)
                self.rewards.append(float(reward))
                self._return += float(reward)
                if self.env.spec is not None and self.env.spec.id.startswith("Pendulum"):
                    self.upright.append(bool(float(observation[0]) > UPRIGHT_COS))
                if terminated or truncated:
                    self.episode_returns.append(self._return)
                    self.episode_ends.append(len(self.rewards))
                    self._return = 0.0
                return observation, reward, terminated, truncated, info

        return Recorder(env)


def _discrete_actions(env, values):
    """A Box action space as Discrete(len(values) ** dims): action i sets dimension d to
    ``values[(i // len(values) ** (dims - 1 - d)) % len(values)]``."""
    gymnasium = _gymnasium()
    dims = int(np.prod(env.action_space.shape))
    table = np.array(np.meshgrid(*[values] * dims, indexing="ij"), dtype=np.float32).reshape(dims, -1).T

    class Discretized(gymnasium.ActionWrapper):
        def __init__(self, inner):
            super().__init__(inner)
            self.action_space = gymnasium.spaces.Discrete(len(table))

        def action(self, action):
            return table[int(action)].reshape(env.action_space.shape)

    return Discretized(env)


def _within_flag(env, radius: float):
    """Appends 1.0 to the observation when its last two entries (fingertip minus target) are
    within ``radius``, else 0.0 (Reacher: the goal as a sensor)."""
    gymnasium = _gymnasium()
    space = env.observation_space
    low = np.append(space.low, 0.0).astype(space.dtype)
    high = np.append(space.high, 1.0).astype(space.dtype)

    from gymnasium import ObservationWrapper

    class WithinFlag(ObservationWrapper):
        def __init__(self, inner):
            super().__init__(inner)
            self.observation_space = gymnasium.spaces.Box(low, high, dtype=space.dtype)

        def observation(self, observation):
            within = float(np.hypot(observation[-2], observation[-1]) < radius)
            return np.append(observation, within).astype(space.dtype)

    return WithinFlag(env)


def make_env(task: GymTask, continuous: bool = False):
    """The task's environment under a recorder, with its discrete actions unless
    ``continuous`` (the deep peers of a continuous task), and its goal flag."""
    env = _Recorder(_gymnasium().make(task.env_id, **task.make_kwargs))
    if task.actions is not None and not continuous:
        env = _discrete_actions(env, task.actions)
    if task.reach_within is not None:
        env = _within_flag(env, task.reach_within)
    return env


def _recorder(env):
    """The recorder under ``env``'s wrappers."""
    while not hasattr(env, "episode_ends"):
        env = env.env
    return env


def make_world(task: GymTask, env, seed: int):
    """The task's GymWorld on ``env``, and the goal mask for the agent (None: the world's)."""
    from ..gym import GymWorld

    world = GymWorld(env, seed=seed, **task.world_options)
    goal = None
    if task.goal_group is not None:
        group = world.group(task.goal_group)
        goal = np.zeros(world.n_bits, dtype=bool)
        goal[group.stop - 1] = True
    return world, goal


class RewardQLearning:
    """Tabular Q-learning on the state bits (without the command bits), learning from the
    environment's signed reward: the classic tabular baseline of these tasks.

    alpha 0.5, gamma 0.99 (the tasks' episodes last up to hundreds of steps), epsilon from the
    S-Learning Planner's default schedule. A termination ends the bootstrap; a truncation (the
    time limit) does not."""

    def __init__(self, world, seed: int, alpha: float = 0.5, gamma: float = 0.99):
        from ..baselines import QLearningAgent

        goal = np.zeros(world.n_bits, dtype=bool)
        goal[0] = True  # unused: the reward comes from the environment (observe_reward)
        self._q = QLearningAgent(world.n_bits, world.command_mask, goal, seed=seed, alpha=alpha, gamma=gamma,
                                 commands=world.commands())
        self._world = world

    def step(self, state: np.ndarray) -> np.ndarray:
        """Learn from the transition into ``state`` with the reward the world reports for it
        (nothing into the first state of an episode); return an epsilon-greedy command."""
        q, info = self._q, self._world.info
        key = q.key(state)
        if info.get("reset"):
            q.reset()  # a new episode: no transition into its first state
        elif q._last_key is not None and q._last_action is not None:
            q.update(q._last_key, q._last_action, float(info["reward"]), None if info["terminated"] else key)
        if q.rng.random() < q.epsilon(q.steps):
            action = int(q.rng.integers(len(q.commands)))
        else:
            row = q.table.get(key)
            if row is None:
                action = int(q.rng.integers(len(q.commands)))
            else:
                best = np.flatnonzero(row == row.max())
                action = int(best[q.rng.integers(len(best))])
        q._last_key, q._last_action = key, action
        q.steps += 1
        return q.commands[action].copy()


def _sl_agent(name: str, world, goal, seed: int):
    import becca_cpp as bc

    from ..baselines import RandomAgent

    if name == "default":
        return bc.Agent.for_world(world, seed=seed) if goal is None else bc.Agent.for_world(world, goal=goal, seed=seed)
    if name == "qlearning":
        return RewardQLearning(world, seed)
    if name == "random":
        return RandomAgent(world.command_mask, seed=seed, commands=world.commands())
    raise ValueError(f"unknown agent {name!r}; choose from {', '.join(AGENTS)}")


def _schedule(value):
    """The Zoo's "lin_X" as SB3's linear schedule from X to 0; other values as they are."""
    if isinstance(value, str) and value.startswith("lin_"):
        start = float(value[4:])
        return lambda progress: progress * start
    return value


def _deep_model(name: str, task: GymTask, seed: int, budget: int):
    """The SB3 model and the recorder of its (first) environment."""
    import stable_baselines3 as sb3
    from stable_baselines3.common.noise import NormalActionNoise
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    params = dict(ZOO.get((name, task.env_id), {}))
    n_envs = int(params.pop("n_envs", 1))
    normalize = bool(params.pop("normalize", False))
    noise = params.pop("action_noise_std", None)
    recorders = []

    def factory(i):
        def make():
            env = make_env(task, continuous=name in ("sac", "td3"))
            recorders.append(_recorder(env))
            return env
        return make

    vec_env = DummyVecEnv([factory(i) for i in range(n_envs)])
    vec_env.seed(seed)
    env = VecNormalize(vec_env) if normalize else vec_env
    params = {k: _schedule(v) for k, v in params.items()}
    if noise is not None:
        dims = int(np.prod(env.action_space.shape or (1,)))
        params["action_noise"] = NormalActionNoise(np.zeros(dims), float(noise) * np.ones(dims))
    cls = {"dqn": sb3.DQN, "ppo": sb3.PPO, "sac": sb3.SAC, "td3": sb3.TD3}[name]
    model = cls("MlpPolicy", env, seed=seed, verbose=0, device="cpu", **params)
    return model, recorders


def run_job(job) -> dict:
    """One (task, agent, seed, budget) run; the metrics' raw material (top-level: picklable)."""
    task_name, agent, seed, budget = job
    task = TASKS[task_name]
    started = time.perf_counter()
    if agent in DEEP_AGENTS:
        model, recorders = _deep_model(agent, task, seed, budget)
        model.learn(total_timesteps=budget)
        # With n_envs copies the budget is shared; the steps of all copies count, in order of
        # the copies' own clocks (each copy's episodes are placed at n_envs x its step count).
        # SB3's on-policy agents collect whole rollouts, so a run may go past the budget; only
        # what happened within it counts (below), as for every other agent.
        returns, ends, upright = [], [], []
        n = len(recorders)
        for recorder in recorders:
            returns += recorder.episode_returns
            ends += [e * n for e in recorder.episode_ends]
            within = max(0, min(len(recorder.upright), budget // n))
            last = max(1, int(LAST * within)) if within else 0
            upright += recorder.upright[within - last:within]  # each copy's last 10% of its share
        order = [i for i in np.argsort(ends, kind="stable") if ends[i] <= budget]
        returns = [returns[i] for i in order]
        ends = [ends[i] for i in order]
        steps = min(budget, sum(len(r.rewards) for r in recorders))
    else:
        env = make_env(task)
        recorder = _recorder(env)
        world, goal = make_world(task, env, seed)
        from .agents import derive_seed, name_stream

        controller = _sl_agent(agent, world, goal, derive_seed(seed, name_stream(agent)))
        state = world.reset(seed=seed)
        while len(recorder.rewards) < budget:
            state = world.step(controller.step(state))
        returns, ends, upright = recorder.episode_returns, recorder.episode_ends, recorder.upright
        steps = len(recorder.rewards)
    record = {"task": task_name, "agent": agent, "seed": int(seed), "budget": int(budget), "steps": int(steps),
              "episode_returns": [float(r) for r in returns], "episode_ends": [int(e) for e in ends],
              "seconds": time.perf_counter() - started}
    if upright:
        tail = upright if agent in DEEP_AGENTS else upright[-max(1, int(LAST * len(upright))):]
        record["upright_last10"] = float(np.mean(tail))
    return record


def return_last10(record: dict) -> Optional[float]:
    """Mean return of the episodes that ended in the last 10% of the budget."""
    cut = record["budget"] * (1 - LAST)
    tail = [r for r, e in zip(record["episode_returns"], record["episode_ends"]) if e > cut]
    return float(np.mean(tail)) if tail else None


def steps_to(record: dict, threshold: float) -> Optional[int]:
    """The step at which the mean of the last WINDOW ended episodes' returns first reaches it."""
    returns = record["episode_returns"]
    for i in range(WINDOW - 1, len(returns)):
        if np.mean(returns[i - WINDOW + 1:i + 1]) >= threshold:
            return int(record["episode_ends"][i])
    return None


def _mean(values) -> Optional[float]:
    values = [v for v in values if v is not None]
    return float(np.mean(values)) if values else None


def summarize(records: Sequence[dict]) -> Dict[str, Dict[str, dict]]:
    """Per task and agent: seeds, mean return_last10, its SD, upright share, and thresholds."""
    out: Dict[str, Dict[str, dict]] = {}
    for r in records:
        entry = out.setdefault(r["task"], {}).setdefault(r["agent"], {"seeds": [], "returns": [], "upright": []})
        entry["seeds"].append(r["seed"])
        entry["returns"].append(return_last10(r))
        # seeds where no episode ended in the last 10% (an agent that never ends one: no return)
        entry["no_episode"] = entry.get("no_episode", 0) + (return_last10(r) is None)
        entry["upright"].append(r.get("upright_last10"))
    for task, agents in out.items():
        spec_threshold = _threshold(task)
        means = {a: _mean(e["returns"]) for a, e in agents.items()}
        known = [m for m in means.values() if m is not None]
        threshold = spec_threshold
        random_mean = means.get("random")
        if threshold is None and random_mean is not None and known:
            threshold = (random_mean + max(known)) / 2
        for agent, entry in agents.items():
            entry["return_last10"] = means[agent]
            done = [x for x in entry["returns"] if x is not None]
            entry["return_sd"] = float(np.std(done, ddof=1)) if len(done) > 1 else None
            entry["upright_last10"] = _mean(entry.pop("upright"))
            entry["threshold"] = threshold
            entry["threshold_from"] = "spec" if spec_threshold is not None else "halfway"
            hits = [steps_to(r, threshold) for r in records
                    if r["task"] == task and r["agent"] == agent] if threshold is not None else []
            entry["steps_to_threshold"] = hits
            entry["steps_to_threshold_median"] = (float(np.median([h for h in hits if h is not None]))
                                                  if any(h is not None for h in hits) else None)
            entry["reached_threshold"] = sum(h is not None for h in hits)
    return out


def _threshold(task_name: str) -> Optional[float]:
    task = TASKS[task_name]
    spec = _gymnasium().spec(task.env_id)
    value = spec.reward_threshold
    if task.env_id == "FrozenLake-v1" and task.make_kwargs.get("map_name") == "8x8":
        value = 0.85  # the 8x8 map's registered id (FrozenLake8x8-v1) has this threshold
    return None if value is None or not math.isfinite(value) else float(value)


def _fmt(value, digits: int = 1) -> str:
    return "-" if value is None else f"{value:.{digits}f}"


def table(summary: Dict[str, Dict[str, dict]], agents: Sequence[str]) -> str:
    """A Markdown table: return over the last 10% (mean; "n k/m": k of the m seeds ended an
    episode there), and on how many seeds the threshold was reached, at the median step."""
    head = "| task | threshold | " + " | ".join(agents) + " |"
    lines = [head, "|" + "---|" * (len(agents) + 2)]
    for task, entries in summary.items():
        any_entry = next(iter(entries.values()))
        threshold = f"{_fmt(any_entry['threshold'], 2)} ({any_entry['threshold_from']})"
        cells = []
        for agent in agents:
            e = entries.get(agent)
            if e is None:
                cells.append("")
                continue
            reached = f"{e['reached_threshold']}/{len(e['seeds'])}"
            steps = _fmt(e["steps_to_threshold_median"], 0)
            upright = "" if e["upright_last10"] is None else f", upright {e['upright_last10']:.2f}"
            counted = len(e["seeds"]) - e["no_episode"]
            cells.append(f"{_fmt(e['return_last10'])} (n {counted}/{len(e['seeds'])}{upright}); {reached} at {steps}")
        lines.append(f"| {task} | {threshold} | " + " | ".join(cells) + " |")
    return "\n".join(lines)
