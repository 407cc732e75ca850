"""The ensemble: one segmentation per (neighbors, scale) pair, the smallest residual wins."""

from functools import partial
from numbers import Integral
from typing import NamedTuple

import numpy as np
from joblib import Parallel, delayed, effective_n_jobs
from sklearn.utils import check_random_state
from threadpoolctl import threadpool_limits

from .._spectral import assign_labels, spectral_embedding
from ._k_subspaces import k_subspaces, total_residual

# (neighbors, affinity scale) of the ensemble members.
DEFAULT_NEIGHBORHOODS = ((10, 3.0), (12, 3.0), (15, 3.0), (15, 2.0), (20, 3.0))


class MemberFit(NamedTuple):
    """One ensemble member's segmentation of the inliers."""

    residual: float
    labels: np.ndarray
    affinity: object
    neighborhood: tuple
    n_iter: int


def check_neighborhoods(neighborhoods):
    """The ensemble as a list of ``(int, float)`` pairs; ValueError if it is not one."""
    pairs = [tuple(p) for p in neighborhoods]
    if not pairs or any(len(p) != 2 or int(p[0]) != p[0] or p[0] < 1 or not p[1] > 0 for p in pairs):
        raise ValueError(
            f"neighborhoods must be a non-empty sequence of (n_neighbors >= 1, "
            f"scale > 0) pairs, got {neighborhoods!r}."
        )
    return [(int(k), float(s)) for k, s in pairs]


def fit_member(graph, neighborhood, n_clusters, *, affinity=None, n_init, max_iter, random_state):
    """Spectral clustering of one member's affinity, then both stages of k-subspaces.

    ``affinity`` is the member's affinity when already built (``graph``
    builds it otherwise).
    """
    n_neighbors, scale = min(neighborhood[0], len(graph.rows) - 1), neighborhood[1]
    if affinity is None:
        affinity = graph.affinity(n_neighbors, scale)
    labels = assign_labels(
        spectral_embedding(affinity, n_clusters), n_clusters, n_init=n_init, random_state=random_state
    )
    rows, dim = graph.rows, graph.dim
    labels, plain_iter = k_subspaces(rows, labels, n_clusters, dim, max_iter=max_iter)
    labels, loo_iter = k_subspaces(rows, labels, n_clusters, dim, max_iter=max_iter, leave_one_out=True)
    cost = total_residual(rows, labels, n_clusters, dim)
    return MemberFit(cost, labels, affinity, (n_neighbors, scale), plain_iter + loo_iter)


def fit_ensemble(
    graph, neighborhoods, n_clusters, *, first_affinity, n_init, max_iter, random_state, n_jobs, judge=None
):
    """Every member's fit; the first of the smallest residuals, as a loop in member order, wins.

    ``first_affinity`` is the first member's affinity when already built
    (by the choice of the number of parts), or None. ``judge``, when
    given, maps a member's labels to the cost the winner is chosen by
    instead of its residual (with gaps: the residual of the observed
    entries, :func:`~skchain.missing.observed_total_residual`).
    """
    seeds = member_seeds(random_state, len(neighborhoods))
    fits = [
        partial(
            fit_member,
            graph,
            neighborhood,
            n_clusters,
            affinity=first_affinity if member == 0 else None,
            n_init=n_init,
            max_iter=max_iter,
            random_state=seeds[member],
        )
        for member, neighborhood in enumerate(neighborhoods)
    ]
    results = run_members(fits, [n_neighbors for n_neighbors, _ in neighborhoods], n_jobs)
    costs = [result.residual if judge is None else judge(result.labels) for result in results]
    return results[int(np.argmin(costs))]


def member_seeds(random_state, n_members):
    """One k-means seed per ensemble member, fixed before any member runs.

    An int or None serves every member as it is; a RandomState instance is
    drawn from once, in member order, so that members running in parallel
    threads get the same seeds as in a loop.
    """
    if random_state is None or isinstance(random_state, Integral):
        return [random_state] * n_members
    seeds = check_random_state(random_state).randint(np.iinfo(np.int32).max, size=n_members)
    return [int(seed) for seed in seeds]


def run_members(fits, groups_by, n_jobs):
    """Call every member's fit; with ``n_jobs``, in threads, one per value of ``groups_by``.

    Members with the same number of neighbors share the sparse path's
    residuals, so each such group runs in one thread, in order. NumPy
    releases the GIL in the batched products and decompositions that
    dominate a member, and BLAS is held to one thread meanwhile so that
    the threads do not oversubscribe the cores.
    """
    if effective_n_jobs(n_jobs) == 1:
        return [fit() for fit in fits]
    groups = {}
    for member, key in enumerate(groups_by):
        groups.setdefault(key, []).append(member)
    with threadpool_limits(limits=1):
        grouped = Parallel(n_jobs=n_jobs, prefer="threads")(
            delayed(_run_in_order)([fits[member] for member in group]) for group in groups.values()
        )
    results = [None] * len(fits)
    for group, fitted in zip(groups.values(), grouped):
        for member, result in zip(group, fitted):
            results[member] = result
    return results


def _run_in_order(fits):
    return [fit() for fit in fits]
