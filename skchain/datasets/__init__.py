"""Scenes to learn from: the Hopkins 155 benchmark and synthetic generators."""

from ._hopkins import load_hopkins155, load_hopkins_sequence
from ._rigid import make_rigid_motions

__all__ = ["load_hopkins155", "load_hopkins_sequence", "make_rigid_motions"]
