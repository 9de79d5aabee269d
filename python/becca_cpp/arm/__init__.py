"""The arm world's Python side, in one place (the world itself is C++: ``bc.ArmWorld``).

- :mod:`.kinematics`: :class:`ArmKinematics` -- forward kinematics and command increments
  from the C++ world, inverse kinematics;
- :mod:`.drawing`: pictures of the simulated subject (Fig. 2), :func:`draw_arm`;
- :mod:`.gym_env` and :mod:`.gym_vector_env`: the reaching task as a Gymnasium environment
  (:class:`ArmReachEnv`, :class:`ArmReachVectorEnv`, :func:`sb3_vec_env`; they need the
  optional gymnasium and are imported on first use, also as ``becca_cpp.gym``).
"""

from __future__ import annotations

import importlib as _importlib

from .kinematics import ArmKinematics, arm_kinematics

__all__ = ["ArmKinematics", "arm_kinematics", "draw_arm", "save_arm_figure", "draw_arm_outline",
           "ArmReachEnv", "ArmReachVectorEnv", "sb3_vec_env"]

_LAZY = {"draw_arm": ".drawing", "save_arm_figure": ".drawing", "draw_arm_outline": ".drawing",
         "ArmReachEnv": ".gym_env", "ArmReachVectorEnv": ".gym_vector_env", "sb3_vec_env": ".gym_vector_env"}


def __getattr__(name):
    if name in _LAZY:
        return getattr(_importlib.import_module(_LAZY[name], __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
