"""Segmentation of linked parts: residual affinity of local motion models in the image."""

from numbers import Integral, Real

import numpy as np
from sklearn.base import BaseEstimator, ClusterMixin, _fit_context
from sklearn.utils._param_validation import Interval, StrOptions
from sklearn.utils.validation import check_is_fitted, validate_data

from ..subspace import distances_to_subspaces, subspace_basis
from ..utils._scoring import SubspaceScoreMixin
from ..utils._threads import serial_if_small
from ..utils._validation import (
    check_n_clusters,
    validate_trajectories,
    warn_degenerate_trajectories,
)
from ._n_clusters import residual_n_clusters
from ._refinement import MAD_TO_SIGMA
from ._spectral import assign_labels, keep_strongest, spectral_embedding

# (neighbours, affinity scale) of the ensemble members; the labelling with
# the smallest total residual wins.
DEFAULT_NEIGHBORHOODS = ((10, 3.0), (12, 3.0), (15, 3.0), (15, 2.0), (20, 3.0))

# Relative residual below which a fit is exact up to rounding.
_ROUNDING_RESIDUAL = 1e-9

# Leave-one-out residuals: a row's share of a direction below this fraction
# of its energy is none (that direction is deflated); bisection steps per
# root of the secular equation (each halves the bracket).
_DEFLATE = 1e-28
_BISECTIONS = 64

# Entries of the largest temporary the residual affinity builds at once.
_BLOCK_ENTRIES = 2**22


def mean_image_distances(X):
    """Mean image distance between every pair of trajectories, over the frames."""
    points = X.reshape(X.shape[0], -1, 2)
    distances = np.zeros((X.shape[0], X.shape[0]))
    # Frame by frame keeps the memory at n^2 instead of n^2 * n_frames.
    for frame in range(points.shape[1]):
        x, y = points[:, frame, 0], points[:, frame, 1]
        distances += np.hypot(x[:, None] - x[None, :], y[:, None] - y[None, :])
    return distances / points.shape[1]


def residual_affinity(X, image_distances, n_neighbors, dim, scale):
    """Affinity from how well each trajectory fits the other's local motion model.

    Every trajectory gets a ``dim``-dimensional subspace fitted to it and its
    ``n_neighbors`` nearest trajectories *in the image*; ``r[i, j]`` is the
    distance of trajectory ``j`` to the model of ``i``. The affinity is
    ``exp(-(r[i, j]**2 + r[j, i]**2) / (2 * scale**2 * sigma**2))`` with
    ``sigma**2`` the median squared residual of trajectories to their own
    neighbourhoods' models: an inlier scale measured on the data.
    """
    order = np.argsort(image_distances, axis=1, kind="stable")
    hoods = X[order[:, : n_neighbors + 1]]
    _, _, vt = np.linalg.svd(hoods, full_matrices=False)
    bases = vt[:, :dim]  # (n, dim, n_features)
    sq_norms = np.einsum("ij,ij->i", X, X)
    r2 = np.empty((len(X), len(X)))
    # Blocks of models at a time: the coordinates of every row in every
    # model, (n, n, dim), would dominate the memory.
    step = max(1, _BLOCK_ENTRIES // max(len(X) * dim, 1))
    for start in range(0, len(X), step):
        coords = np.einsum("idf,jf->ijd", bases[start:start + step], X)
        r2[start:start + step] = sq_norms[None, :] - np.einsum("ijd,ijd->ij", coords, coords)
    np.maximum(r2, 0.0, out=r2)
    own = np.take_along_axis(r2, order[:, 1 : n_neighbors + 1], axis=1)
    # Noise-free data leave rounding errors as residuals; measured against
    # those, every genuine fit would look like an outlier.
    rounding = _ROUNDING_RESIDUAL**2 * float(np.mean(sq_norms))
    sigma2 = max(float(np.median(own)), rounding)
    if sigma2 == 0:
        raise ValueError(
            "Every trajectory is zero in every frame: there is no motion to "
            "segment. Check that X holds image coordinates."
        )
    affinity = np.exp(-(r2 + r2.T) / (2.0 * scale**2 * sigma2))
    np.fill_diagonal(affinity, 1.0)
    return affinity


def outlier_scores(X, image_distances, n_neighbors, dim):
    """How badly each trajectory fits the motion of its image neighbours.

    The residual of a trajectory to the subspace fitted to its
    ``n_neighbors`` nearest trajectories in the image, *without* itself,
    divided by the median of these residuals. A tracked point of a rigid
    part moves like its neighbours (about 1); a track that drifts or jumps
    between surfaces does not.
    """
    order = np.argsort(image_distances, axis=1, kind="stable")
    # Column 0 is the trajectory itself (distance 0), left out of its model.
    _, _, vt = np.linalg.svd(X[order[:, 1 : n_neighbors + 1]], full_matrices=False)
    coef = np.einsum("idf,if->id", vt[:, :dim], X)
    residuals = np.sqrt(np.maximum(np.einsum("ij,ij->i", X, X) - np.einsum("ij,ij->i", coef, coef), 0.0))
    median = np.median(residuals)
    return residuals / median if median > 0 else np.zeros_like(residuals)


def _leave_one_out_residuals(rows, dim):
    """Distance of each row to the subspace fitted to all the other rows.

    A wrong member otherwise hides: a least-squares fit turns one of its
    directions towards it, and its plain residual is small.

    Exact, without refitting: with ``rows = U S V^T``, removing row ``i``
    leaves the Gram matrix ``V (S^2 - a a^T) V^T``, ``a = S u_i``, a
    rank-one downdate of a diagonal. Its eigenvalues ``mu`` solve the
    secular equation ``1 = sum_k a_k^2 / (s_k^2 - mu)``, one root between
    each pair of consecutive ``s_k^2`` (found by bisection), and row ``i``'s
    squared projection on the eigenvector of a root is
    ``1 / sum_k a_k^2 / (s_k^2 - mu)^2``; its residual is what the ``dim``
    largest eigenvalues' eigenvectors leave. Directions the row has nothing
    in keep their ``s_k^2`` as eigenvalues, with nothing of the row.
    """
    U, s, _ = np.linalg.svd(rows, full_matrices=False)
    poles = s**2  # descending
    weights = (U * s) ** 2  # a_k^2, one row per row
    totals = weights.sum(axis=1)  # squared norm of each row
    live = weights > _DEFLATE * totals[:, None]
    weights = np.where(live, weights, 0.0)
    # Each row's live poles first, in descending order; the j-th largest
    # root lies between the j-th and (j + 1)-th of them, the last one
    # below the smallest by at most the row's energy.
    order = np.argsort(~live, axis=1, kind="stable")
    sorted_poles = poles[order]
    n_live = live.sum(axis=1)
    # The other rows span at most len(rows) - 1 dimensions.
    dim = min(dim, len(rows) - 1, poles.size)
    n_roots = dim
    j = np.arange(n_roots)
    smallest = sorted_poles[np.arange(len(rows)), np.maximum(n_live - 1, 0)]
    hi = sorted_poles[:, :n_roots].copy()
    below = np.concatenate([sorted_poles[:, 1:], np.zeros((len(rows), 1))], axis=1)[:, :n_roots]
    lo = np.where(j[None, :] + 1 < n_live[:, None], below, (smallest - totals)[:, None])
    valid = j[None, :] < n_live[:, None]
    for _ in range(_BISECTIONS):
        mid = 0.5 * (lo + hi)
        gap = poles[None, None, :] - mid[:, :, None]
        terms = np.divide(weights[:, None, :], gap, out=np.zeros_like(gap), where=weights[:, None, :] > 0)
        # The secular function decreases across each bracket.
        above = 1.0 - terms.sum(axis=2) > 0
        lo, hi = np.where(above, mid, lo), np.where(above, hi, mid)
    mu = 0.5 * (lo + hi)
    gap = poles[None, None, :] - mu[:, :, None]
    slope = np.divide(weights[:, None, :], gap**2, out=np.zeros_like(gap), where=weights[:, None, :] > 0).sum(axis=2)
    shares = np.where(valid, 1.0 / np.maximum(slope, np.finfo(float).tiny), 0.0)
    # The dim largest eigenvalues: the roots and the deflated poles (which
    # hold nothing of the row) compete.
    values = np.concatenate([np.where(valid, mu, -np.inf), np.where(~live, poles[None, :], -np.inf)], axis=1)
    shares = np.concatenate([shares, np.zeros_like(weights)], axis=1)
    top = np.argsort(-values, axis=1, kind="stable")[:, :dim]
    projected = np.take_along_axis(shares, top, axis=1).sum(axis=1)
    return np.sqrt(np.maximum(totals - projected, 0.0))


def k_subspaces(X, labels, n_clusters, dim, *, max_iter=30, leave_one_out=False):
    """Alternate fitting one linear subspace per segment and reassigning rows.

    Returns the labels and the number of rounds run.
    """
    labels = labels.copy()
    for n_iter in range(1, max_iter + 1):
        distances = np.full((X.shape[0], n_clusters), np.inf)
        for k in range(n_clusters):
            members = np.flatnonzero(labels == k)
            if members.size <= dim + 1:
                # Too few rows to fit (and check) a subspace: they stay.
                distances[members] = np.inf
                distances[members, k] = 0.0
                continue
            basis = subspace_basis(X[members], dim)
            distances[:, k] = distances_to_subspaces(X, [basis])[:, 0]
            if leave_one_out:
                distances[members, k] = _leave_one_out_residuals(X[members], dim)
        new = distances.argmin(axis=1)
        new = _reseed_starved(X, new, distances, n_clusters, dim)
        if np.array_equal(new, labels):
            break
        labels = new
    return labels, n_iter


def _reseed_starved(X, labels, distances, n_clusters, dim):
    """Give a segment too small for its subspace the worst fits of the worst segment.

    As in k-means with an empty cluster: the segment with the largest total
    residual most likely holds two parts, and its worst-fitting rows belong
    to the one its subspace does not explain.
    """
    rows = np.arange(X.shape[0])
    for k in range(n_clusters):
        counts = np.bincount(labels, minlength=n_clusters)
        if counts[k] > dim + 1:
            continue
        own = np.where(np.isfinite(distances[rows, labels]), distances[rows, labels], 0.0)
        cost = np.bincount(labels, weights=own**2, minlength=n_clusters)
        cost[counts <= 2 * (dim + 2)] = -np.inf  # donors must stay large enough
        donor = int(np.argmax(cost))
        if not np.isfinite(cost[donor]):
            break
        members = np.flatnonzero(labels == donor)
        worst = members[np.argsort(own[members])[-(dim + 2):]]
        labels = labels.copy()
        labels[worst] = k
    return labels


def _refit_segments(X, labels, n_clusters, dim, max_iter=10):
    """A few rounds of k-subspaces and the residual left: a candidate's cost."""
    labels, _ = k_subspaces(X, labels, n_clusters, dim, max_iter=max_iter)
    return labels, total_residual(X, labels, n_clusters, dim)


def total_residual(X, labels, n_clusters, dim):
    """Sum of squared distances of the rows to their segment's fitted subspace."""
    total = 0.0
    for k in range(n_clusters):
        rows = X[labels == k]
        if rows.shape[0] > dim:
            s = np.linalg.svd(rows, compute_uv=False)
            total += float(np.sum(s[dim:] ** 2))
    return total


class ArticulatedMotionClustering(SubspaceScoreMixin, ClusterMixin, BaseEstimator):
    """Segment trajectories into the rigid parts of articulated objects.

    Linked parts' motion subspaces intersect, so the angle neighbours of
    Local Subspace Affinity mix parts near the intersections and the
    segmentation degrades quickly with noise. This segmenter uses two facts
    of articulated scenes instead: the points of a rigid part are close in
    the image, and a part's trajectories fit one 4-dimensional subspace.

    1. Fit a ``subspace_dim``-dimensional subspace to every trajectory and
       its nearest trajectories in the image (mean distance over frames).
    2. Affinity of two trajectories: how well each fits the other's model,
       ``exp(-(r_ij**2 + r_ji**2) / (2 * scale**2 * sigma**2))`` with
       ``sigma**2`` the median squared residual within neighbourhoods;
       each row keeps its ``affinity_neighbors`` strongest values.
    3. Spectral clustering, then k-subspaces, then k-subspaces measuring
       each row's distance to its own segment without it (leave-one-out).
    4. Repeat for every (neighbours, scale) pair in ``neighborhoods`` and
       keep the labelling with the smallest total residual.

    Before all this, trajectories that do not move like their image
    neighbours (``outlier_threshold``) get the label -1 and take no part in
    the segmentation, as noise points do in HDBSCAN.

    On the synthetic 10-part human it misclassifies about 4% of the
    trajectories at 1% image-extent noise, where
    :class:`LocalSubspaceClustering` misclassifies about 22%; on
    independent motions (Hopkins 155) prefer
    :class:`LocalSubspaceClustering`. It assumes complete trajectories of
    rigid parts (a non-rigid part spans more than ``subspace_dim``).

    Read more in the :ref:`User Guide <segmentation>`.

    Parameters
    ----------
    n_clusters : int or "auto", default=2
        Number of parts. ``"auto"`` chooses it between 2 and
        ``max_clusters``: every candidate clusters the first ensemble
        member's affinity and refines it by k-subspaces, and the number with
        the smallest penalised residual wins
        (:func:`~skchain.cluster.residual_n_clusters`). Linked parts'
        affinities show no eigengap, so the spectrum cannot tell.
    max_clusters : int, default=15
        Largest number of parts ``n_clusters="auto"`` considers (capped so
        that every part can have ``subspace_dim + 2`` trajectories).
    neighborhoods : sequence of (int, float) pairs, \
            default=((10, 3.0), (12, 3.0), (15, 3.0), (15, 2.0), (20, 3.0))
        The ensemble: image neighbours of each local model and affinity
        scale (in units of the inlier residual ``sigma``).
    subspace_dim : int, default=4
        Dimension of the local models and of each part's subspace: 4 for a
        rigid part under an affine camera.
    affinity_neighbors : int or None, default=25
        Affinities kept per row (symmetrised); None keeps all.
    outlier_threshold : float or None, default=12.0
        A trajectory is an outlier when its outlier score (its residual to
        the subspace of its ``outlier_neighbors`` image neighbours, without
        itself, over the median such residual) exceeds ``1 + outlier_threshold
        * 1.4826 * MAD``, MAD the median absolute deviation of the scores
        from 1. ``None`` keeps every trajectory.
    outlier_neighbors : int, default=20
        Image neighbours of the outlier test.
    n_init : int, default=10
        Restarts of k-means on the spectral embedding.
    max_iter : int, default=30
        Rounds of each k-subspaces stage.
    random_state : int, RandomState instance or None, default=None
        Seeds k-means.

    Attributes
    ----------
    labels_ : ndarray of shape (n_samples,)
        Part of each trajectory, -1 for outliers.
    n_clusters_ : int
        Number of parts found (``n_clusters`` unless it is ``"auto"``).
    outlier_scores_ : ndarray of shape (n_samples,)
        The outlier score of each trajectory (about 1 for inliers).
    affinity_matrix_ : ndarray of shape (n_inliers, n_inliers)
        The affinity of the winning ensemble member, between inliers.
    neighborhood_ : tuple
        The winning (neighbours, scale) pair.
    residual_ : float
        Its total squared residual.
    n_iter_ : int
        Its rounds of k-subspaces (both stages).
    subspaces_ : list of ndarray of shape (n_features, subspace_dim)
        Orthonormal basis of each part's subspace.
    n_features_in_ : int

    Examples
    --------
    >>> from skchain.cluster import ArticulatedMotionClustering
    >>> from skchain.datasets import make_articulated
    >>> from skchain.metrics import segmentation_error
    >>> scene = make_articulated("arm", noise=1.0, random_state=0)
    >>> model = ArticulatedMotionClustering(n_clusters=5, random_state=0).fit(scene.X)
    >>> float(segmentation_error(scene.labels, model.labels_))
    0.0
    """

    _parameter_constraints: dict = {
        "n_clusters": [Interval(Integral, 1, None, closed="left"), StrOptions({"auto"})],
        "max_clusters": [Interval(Integral, 2, None, closed="left")],
        "neighborhoods": ["array-like"],
        "subspace_dim": [Interval(Integral, 1, None, closed="left")],
        "affinity_neighbors": [Interval(Integral, 1, None, closed="left"), None],
        "outlier_threshold": [Interval(Real, 0, None, closed="neither"), None],
        "outlier_neighbors": [Interval(Integral, 1, None, closed="left")],
        "n_init": [Interval(Integral, 1, None, closed="left")],
        "max_iter": [Interval(Integral, 1, None, closed="left")],
        "random_state": ["random_state"],
    }

    def __init__(
        self,
        n_clusters=2,
        *,
        max_clusters=15,
        neighborhoods=DEFAULT_NEIGHBORHOODS,
        subspace_dim=4,
        affinity_neighbors=25,
        outlier_threshold=12.0,
        outlier_neighbors=20,
        n_init=10,
        max_iter=30,
        random_state=None,
    ):
        self.n_clusters = n_clusters
        self.max_clusters = max_clusters
        self.neighborhoods = neighborhoods
        self.subspace_dim = subspace_dim
        self.affinity_neighbors = affinity_neighbors
        self.outlier_threshold = outlier_threshold
        self.outlier_neighbors = outlier_neighbors
        self.n_init = n_init
        self.max_iter = max_iter
        self.random_state = random_state

    @_fit_context(prefer_skip_nested_validation=True)
    def fit(self, X, y=None):
        """Segment the trajectories.

        Parameters
        ----------
        X : array-like of shape (n_trajectories, 2 * n_frames)
            Rows ``x_1, y_1, x_2, y_2, ...``.
        y : Ignored

        Returns
        -------
        self : object
        """
        X = validate_trajectories(self, X)
        warn_degenerate_trajectories(X)
        n_samples = X.shape[0]
        auto = self.n_clusters == "auto"
        if not auto:
            check_n_clusters(self.n_clusters, n_samples)
        neighborhoods = _check_neighborhoods(self.neighborhoods)
        dim = min(self.subspace_dim, X.shape[1])
        with serial_if_small(n_samples):
            all_distances = mean_image_distances(X)
            self.outlier_scores_ = outlier_scores(
                X, all_distances, min(self.outlier_neighbors, n_samples - 1), dim
            )
            inliers = self._inliers(self.outlier_scores_)
            n_inliers = int(np.count_nonzero(inliers))
            X_in = X[inliers]
            image_distances = all_distances[np.ix_(inliers, inliers)]

            def member_affinity(n_neighbors, scale):
                n_neighbors = min(n_neighbors, n_inliers - 1)
                return keep_strongest(
                    residual_affinity(X_in, image_distances, n_neighbors, dim, scale),
                    self.affinity_neighbors,
                )

            first = None
            if auto:
                if n_inliers < 2 * (dim + 2):
                    raise ValueError(
                        f"{n_inliers} trajectories pass the outlier test: choosing "
                        f"the number of parts needs at least {2 * (dim + 2)} "
                        f"(two parts of {dim + 2}). Track more points."
                    )
                first = member_affinity(*neighborhoods[0])
                self.n_clusters_ = residual_n_clusters(
                    X_in, first, self.max_clusters, dim,
                    fit_segments=lambda rows, labels, k: _refit_segments(rows, labels, k, dim),
                    random_state=self.random_state,
                )
            else:
                self.n_clusters_ = self.n_clusters
            self._check_enough_inliers(n_inliers, dim)
            best = None
            for member, (n_neighbors, scale) in enumerate(neighborhoods):
                affinity = first if member == 0 and first is not None else member_affinity(
                    n_neighbors, scale
                )
                labels = assign_labels(
                    spectral_embedding(affinity, self.n_clusters_),
                    self.n_clusters_,
                    n_init=self.n_init,
                    random_state=self.random_state,
                )
                labels, plain_iter = k_subspaces(
                    X_in, labels, self.n_clusters_, dim, max_iter=self.max_iter
                )
                labels, loo_iter = k_subspaces(
                    X_in, labels, self.n_clusters_, dim, max_iter=self.max_iter, leave_one_out=True
                )
                cost = total_residual(X_in, labels, self.n_clusters_, dim)
                if best is None or cost < best[0]:
                    neighborhood = (min(n_neighbors, n_inliers - 1), scale)
                    best = (cost, labels, affinity, neighborhood, plain_iter + loo_iter)
        self.residual_, labels, self.affinity_matrix_, self.neighborhood_, self.n_iter_ = best
        self.labels_ = np.full(n_samples, -1)
        self.labels_[inliers] = labels
        self.subspaces_ = [
            subspace_basis(X[self.labels_ == k], min(dim, np.count_nonzero(self.labels_ == k)))
            if np.any(self.labels_ == k) else np.zeros((X.shape[1], 0))
            for k in range(self.n_clusters_)
        ]
        return self

    def _check_enough_inliers(self, n_inliers, dim):
        if n_inliers < self.n_clusters_:
            raise ValueError(
                f"Only {n_inliers} trajectories pass the outlier test, fewer than "
                f"n_clusters={self.n_clusters_}; raise outlier_threshold or set it "
                f"to None."
            )
        if n_inliers < self.n_clusters_ * (dim + 2):
            raise ValueError(
                f"{n_inliers} trajectories for {self.n_clusters_} parts: each part "
                f"needs at least {dim + 2} to fit and check its {dim}-dimensional "
                f"subspace. Track more points or ask for fewer parts."
            )

    def _inliers(self, scores):
        if self.outlier_threshold is None:
            return np.ones(scores.shape, dtype=bool)
        spread = MAD_TO_SIGMA * np.median(np.abs(scores - 1.0))
        return scores <= 1.0 + self.outlier_threshold * spread

    def subspace_distances(self, X):
        """Distance of each row of ``X`` to each part's subspace.

        Parameters
        ----------
        X : array-like of shape (n_trajectories, 2 * n_frames)

        Returns
        -------
        distances : ndarray of shape (n_trajectories, n_clusters)
        """
        check_is_fitted(self)
        X = validate_data(self, X, dtype=[np.float64, np.float32], reset=False)
        return distances_to_subspaces(X.astype(np.float64, copy=False), self.subspaces_)

    def predict(self, X):
        """Part of each trajectory by nearest subspace.

        Parameters
        ----------
        X : array-like of shape (n_trajectories, 2 * n_frames)

        Returns
        -------
        labels : ndarray of shape (n_trajectories,)
        """
        return self.subspace_distances(X).argmin(axis=1)

    def _score_geometry(self, X):
        X = validate_data(self, X, dtype=[np.float64, np.float32], reset=False)
        X = X.astype(np.float64, copy=False)
        return X, distances_to_subspaces(X, self.subspaces_)


def _check_neighborhoods(neighborhoods):
    pairs = [tuple(p) for p in neighborhoods]
    if not pairs or any(
        len(p) != 2 or int(p[0]) != p[0] or p[0] < 1 or not p[1] > 0 for p in pairs
    ):
        raise ValueError(
            f"neighborhoods must be a non-empty sequence of (n_neighbors >= 1, "
            f"scale > 0) pairs, got {neighborhoods!r}."
        )
    return [(int(k), float(s)) for k, s in pairs]
