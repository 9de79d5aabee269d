"""Many arms as one Gymnasium VectorEnv: lives in :mod:`becca_cpp.arm.gym_vector_env`; this name stays."""

from ..arm.gym_vector_env import *  # noqa: F401,F403
from ..arm.gym_vector_env import __all__  # noqa: F401
