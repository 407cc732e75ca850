"""Numerical floors and memory blocks: each one once, named for what it means.

A floor is relative to a size the data set (a row's norm, the rows'
root-mean-square norm, a variance), so that it holds at any image scale.
Floors exist because exact (noise-free) data leave rounding errors where
noisy data leave noise, and a statistic divided by a rounding error means
nothing.
"""

import numpy as np

# A residual (a row's distance to a subspace, a row's motion about its mean
# position) below this fraction of the data's size is rounding error: a
# floor on thresholds, and the width of a tie between distances.
RESIDUAL_ROUNDING = 1e-9

# The same, for residuals measured on a track's observed entries only: they
# come from ridged solves and alternating fits (skchain.missing), which on
# exact tracks stop between 1e-8 and 2e-6 of the data's size in 30 rounds
# (the person with 30% lost), not at rounding. 1e-5 of it is still far
# below any tracker's precision (0.01 px on tracks of 1,000 px): the least
# noise an estimate from observed entries takes.
OBSERVED_ROUNDING = 1e-5

# A noise variance below this fraction of the data's variance (per
# coordinate) is rounding error: the floor on the hull gap's noise unit and
# on a local completion's noise.
NOISE_VARIANCE_FLOOR = 1e-12

# A floor for the link-type test's noise unit, as a fraction of the parts'
# mean square, so that noise-free data give a finite, tiny statistic for a
# true axis.
AXIS_STATISTIC_NOISE_FLOOR = 1e-10

# A singular value of the rows below this fraction of the largest is
# rounding error of the SVD: its direction carries no data.
SINGULAR_VALUE_RTOL = 1e-12

# A QR factor's diagonal entry below this fraction of the largest marks
# linearly dependent columns: a few hundred ulps.
DEPENDENT_COLUMNS_RTOL = 1e3 * np.finfo(float).eps

# A singular value below this fraction of the largest, when computed as the
# square root of a Gram matrix's eigenvalue, is rounding error: the Gram
# matrix carries half the digits of the rows.
GRAM_SINGULAR_VALUE_RTOL = 1e-6

# Entries of the largest temporary a blocked computation builds at once
# (64 MiB of float64).
BLOCK_ENTRIES = 2**23

# Entries of a block whose temporaries stay in the processor's cache (2 MiB
# of float64): a loop of batched small products that makes several
# temporaries per block runs faster in such blocks than in larger ones.
CACHE_BLOCK_ENTRIES = 2**18


def rms_norm(X):
    """Root-mean-square norm of the rows of ``X``: the data's size, for rounding floors.

    Parameters
    ----------
    X : array-like of shape (n_samples, n_features)

    Returns
    -------
    size : float
        0 for an empty ``X``.

    Examples
    --------
    >>> from skchain.utils import rms_norm
    >>> round(rms_norm([[3.0, 4.0], [0.0, 0.0]]), 4)
    3.5355
    """
    X = np.asarray(X, dtype=float)
    return float(np.sqrt(np.mean(np.einsum("ij,ij->i", X, X)))) if X.size else 0.0


def blocks(n_rows, row_entries, *, max_entries=None):
    """Slices of rows such that each block gathers at most ``max_entries`` numbers.

    Parameters
    ----------
    n_rows : int
        Rows to process.
    row_entries : int
        Numbers one row's temporaries hold.
    max_entries : int, default=None
        Numbers a block may hold; None means ``BLOCK_ENTRIES``.

    Returns
    -------
    slices : list of slice
        Consecutive, covering ``range(n_rows)``; at least one row each.

    Examples
    --------
    >>> from skchain.utils import BLOCK_ENTRIES, blocks
    >>> blocks(5, BLOCK_ENTRIES // 2)
    [slice(0, 2, None), slice(2, 4, None), slice(4, 5, None)]
    """
    max_entries = BLOCK_ENTRIES if max_entries is None else max_entries
    step = max(1, max_entries // max(int(row_entries), 1))
    return [slice(start, min(start + step, n_rows)) for start in range(0, n_rows, step)]
