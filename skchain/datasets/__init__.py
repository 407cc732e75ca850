"""Scenes to learn from: the Hopkins 155 benchmark and synthetic generators."""

from ._articulated import make_articulated
from ._hopkins import load_hopkins155, load_hopkins_sequence
from ._rigid import make_rigid_motions

__all__ = [
    "make_articulated",
    "load_hopkins155", "load_hopkins_sequence", "make_rigid_motions"]
