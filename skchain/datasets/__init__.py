"""Scenes to learn from: the Hopkins 155 benchmark and synthetic generators."""

from ._articulated import make_articulated
from ._hopkins import load_hopkins155, load_hopkins_sequence
from ._rigid import make_rigid_motions
from ._video import make_planar_arm_video

__all__ = [
    "load_hopkins155",
    "load_hopkins_sequence",
    "make_articulated",
    "make_planar_arm_video",
    "make_rigid_motions",
]
