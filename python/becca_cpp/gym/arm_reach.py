"""The arm as a Gymnasium environment: lives in :mod:`becca_cpp.arm.gym_env`; this name stays."""

from ..arm.gym_env import TASKS, ArmReachEnv, Task, _targets  # noqa: F401

__all__ = ["ArmReachEnv", "TASKS"]
