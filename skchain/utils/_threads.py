"""Thread pools sized to the problem."""

from contextlib import nullcontext

from threadpoolctl import threadpool_limits

# Below this many rows the linear algebra of a fit is many small products
# and decompositions, for which starting BLAS and OpenMP threads costs more
# than it saves (measured 3-4x slower with 2 threads on a busy 2-core box).
SERIAL_BELOW = 2_000


def serial_if_small(n_samples):
    if n_samples < SERIAL_BELOW:
        return threadpool_limits(limits=1)
    return nullcontext()
