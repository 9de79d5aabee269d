"""Pictures of the arm World (Fig. 2): moved to :mod:`becca_cpp.arm.drawing`; this name stays."""

from .arm.drawing import __all__, draw_arm, draw_arm_outline, save_arm_figure  # noqa: F401
