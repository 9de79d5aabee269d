"""Gymnasium in both directions: the arm as a Gymnasium environment, and any Gymnasium
environment as a World for the S-Learning Agent (docs/gym.md).

- :class:`ArmReachEnv`, registered as ``becca_cpp/ArmReach-v0``: the paper's reaching task
  (bc.ArmWorld) with a MultiBinary observation of the 246 sensor bits and a Discrete action
  over the 17 commands, so any Gymnasium agent can learn it.
- :class:`ArmReachVectorEnv`: many arms as one ``gymnasium.vector.VectorEnv`` stepped in one
  C++ call (``bc.ArmBatch``); :func:`sb3_vec_env` hands it to stable-baselines3.
- :class:`GymWorld`: wraps a Gymnasium environment as a :class:`becca_cpp.World` (the protocol
  :func:`becca_cpp.run` and :class:`becca_cpp.Agent` use): observations, reward and episode
  end encoded as bits, actions as command bits.
- :class:`SLearner`: the default agent on a Gymnasium environment behind stable-baselines3's
  calls (``learn``, ``predict``, ``save``, ``load``).

Needs the optional dependency gymnasium (``pip install ".[gym]"`` in a checkout). Importing this
module registers the environment id; ``gymnasium.make("becca_cpp.gym:becca_cpp/ArmReach-v0")``
imports it for you (gymnasium 1.x loads environment modules by that ``module:id`` form; it
has no plugin entry points).
"""

from __future__ import annotations

try:
    import gymnasium  # noqa: F401
except ImportError as error:  # pragma: no cover - exercised only without gymnasium
    raise ImportError(
        "becca_cpp.gym needs gymnasium (>= 1.0), which is an optional dependency: "
        'pip install ".[gym]" in the becca-cpp checkout  (or: pip install "gymnasium>=1.0")',
        name="gymnasium") from error  # name: the missing module, as a plain ImportError gives it

from ..arm.gym_env import ArmReachEnv
from ..arm.gym_vector_env import ArmReachVectorEnv, sb3_vec_env
from .gym_world import GymWorld
from .slearner import SLearner

__all__ = ["ArmReachEnv", "ArmReachVectorEnv", "sb3_vec_env", "GymWorld", "SLearner", "register_envs", "ARM_REACH_ID"]

#: The registered id of :class:`ArmReachEnv` (with a 200-step TimeLimit).
ARM_REACH_ID = "becca_cpp/ArmReach-v0"

# Episode length of the registered id, in movements (0.4 s each: 80 s of simulated reaching).
# 200 gives an agent that reaches at the oracle's pace (about 3-5 movements per target) some
# 40-60 targets per episode, and a babbling agent a handful; the paper's task itself is
# continuing (no episodes), which ArmReachEnv(max_episode_steps=None) keeps.
ARM_REACH_EPISODE_STEPS = 200


def register_envs() -> None:
    """Register ``becca_cpp/ArmReach-v0`` with gymnasium (idempotent; called on import)."""
    from gymnasium.envs.registration import register, registry

    if ARM_REACH_ID in registry:
        return
    # vector_entry_point: gymnasium.make_vec(ARM_REACH_ID, num_envs=n,
    # vectorization_mode="vector_entry_point") builds ArmReachVectorEnv (n arms in one C++ call).
    register(id=ARM_REACH_ID, entry_point="becca_cpp.arm.gym_env:ArmReachEnv",
             vector_entry_point="becca_cpp.arm.gym_vector_env:ArmReachVectorEnv",
             max_episode_steps=ARM_REACH_EPISODE_STEPS)


register_envs()

# Modules that moved before the first release: their old names fail with the new one.
_MOVED = {"arm_reach": "becca_cpp.arm.gym_env", "arm_reach_vector": "becca_cpp.arm.gym_vector_env"}


def __getattr__(name):
    if name in _MOVED:
        raise ImportError(f"{__name__}.{name} moved to {_MOVED[name]}", name=f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
