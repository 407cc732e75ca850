"""numpy values as plain Python ones (for JSON, and for hashing like ints)."""

import numpy as np


def plain(value):
    """Arrays to nested lists, numpy scalars to Python scalars, the rest as is."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    return value
