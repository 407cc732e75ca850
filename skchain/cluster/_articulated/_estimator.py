"""Segmentation of linked parts: residual affinity of local motion models in the image."""

from functools import partial
from numbers import Integral, Real

import numpy as np
from sklearn.base import BaseEstimator, ClusterMixin, _fit_context
from sklearn.utils import check_random_state
from sklearn.utils._param_validation import Interval, StrOptions
from sklearn.utils.validation import check_is_fitted

from ...base import FittedAttributesMixin, SegmentColumnMixin, SubspaceScoreMixin
from ...missing import (
    ARTICULATED_SHARE,
    gappy_distances,
    label_short_tracks,
    observed_total_residual,
    read_gaps,
)
from ...utils import (
    check_n_clusters,
    serial_if_small,
    validate_trajectories,
    warn_degenerate_trajectories,
)
from .._n_clusters import residual_n_clusters
from .._sparse_graph import AFFINITY_GRAPHS, candidate_count, use_sparse
from ._ensemble import DEFAULT_NEIGHBORHOODS, check_neighborhoods, fit_ensemble
from ._graphs import RANK_MARGIN, DenseResidualGraph, SparseResidualGraph
from ._k_subspaces import part_subspaces, refit_segments, total_residual
from ._neighbors import principal_coordinates
from ._outliers import inlier_mask, outlier_scores
from ._search import search_parts

# Image neighbors of each trajectory that make two parts adjacent for the
# whole-part moves.
_MOVE_NEIGHBORS = 10


class ArticulatedMotionClustering(
    FittedAttributesMixin, SubspaceScoreMixin, ClusterMixin, SegmentColumnMixin, BaseEstimator
):
    """Segment trajectories into the rigid parts of articulated objects.

    Linked parts' motion subspaces intersect, so the angle neighbors of
    Local Subspace Affinity mix parts near the intersections and the
    segmentation degrades quickly with noise. This segmenter uses two facts
    of articulated scenes instead: the points of a rigid part are close in
    the image, and a part's trajectories fit one 4-dimensional subspace.

    1. Fit a ``subspace_dim``-dimensional subspace to every trajectory and
       its nearest trajectories in the image (mean distance over frames).
    2. Affinity of two trajectories: how well each fits the other's model,
       ``exp(-(r_ij**2 + r_ji**2) / (2 * scale**2 * sigma**2))`` with
       ``sigma**2`` the median squared residual within neighborhoods;
       each row keeps its ``affinity_neighbors`` strongest values.
    3. Spectral clustering, then k-subspaces, then k-subspaces measuring
       each row's distance to its own segment without it (leave-one-out).
    4. Repeat for every (neighbors, scale) pair in ``neighborhoods`` and
       keep the labeling with the smallest total residual.

    Before all this, trajectories that do not move like their image
    neighbors (``outlier_threshold``) get the label -1 and take no part in
    the segmentation, as noise points do in HDBSCAN.

    It is made for linked parts; on independent motions (Hopkins 155)
    prefer :class:`LocalSubspaceClustering` (:doc:`/benchmarks` compares
    the two). It assumes rigid parts (a non-rigid
    part spans more than ``subspace_dim``). Trajectories with ``NaN``
    frames are segmented with their gaps filled from their image neighbors
    (:func:`~skchain.missing.read_gaps`), every one whose observed
    coordinates outnumber ``subspace_dim``; the others, too short to tell
    one part from another, get -1 with a warning. With gaps, step 4 keeps
    the labeling whose parts fit the *observed* entries best (each part's
    subspace fitted to them): a fill follows its neighbors' parts, so on
    the filled rows a wrong labeling can fit best. Above 1,000 trajectories
    it compares each only with its nearest ones (``affinity_graph``).

    Read more in the :ref:`User Guide <segmentation>`.

    Parameters
    ----------
    n_clusters : int or "auto", default=2
        Number of parts. ``"auto"`` chooses it between 2 and
        ``max_clusters``: every candidate clusters the first ensemble
        member's affinity and refines it by k-subspaces, and the number with
        the smallest penalized residual wins
        (:func:`~skchain.cluster.residual_n_clusters`). Linked parts'
        affinities show no eigengap, so the spectrum cannot tell.
    max_clusters : int, default=15
        Largest number of parts ``n_clusters="auto"`` considers (capped so
        that every part can have ``subspace_dim + 2`` trajectories).
    neighborhoods : sequence of (int, float) pairs, \
            default=((10, 3.0), (12, 3.0), (15, 3.0), (15, 2.0), (20, 3.0))
        The ensemble: image neighbors of each local model and affinity
        scale (in units of the inlier residual ``sigma``).
    subspace_dim : int, default=4
        Dimension of the local models and of each part's subspace: 4 for a
        rigid part under an affine camera.
    affinity_neighbors : int or None, default=25
        Affinities kept per row (symmetrized); None keeps all.
    affinity_graph : {"auto", "dense", "sparse"}, default="auto"
        ``"dense"`` compares every pair of trajectories (image distances
        and residuals, ``n_samples**2`` numbers each); ``"sparse"`` only
        each trajectory with its ``n_candidates`` nearest in the image
        (root-mean-square distance over frames, found by a tree search),
        and keeps the strongest affinities in a sparse matrix whose
        spectral embedding is solved by Lanczos iteration: linear time and
        memory. ``"auto"`` is sparse above 1,000 trajectories (when
        ``affinity_neighbors`` is set).
    n_candidates : int or None, default=None
        Trajectories each one is compared with on the sparse path (at
        least the largest neighborhood and ``outlier_neighbors``); None
        means ``max(2 * affinity_neighbors, 50)``.
    outlier_threshold : float or None, default=12.0
        A trajectory is an outlier when its outlier score (its residual to
        the subspace of its ``outlier_neighbors`` image neighbors, without
        itself, over the median such residual) exceeds ``1 + outlier_threshold
        * 1.4826 * MAD``, MAD the median absolute deviation of the scores
        from 1. ``None`` keeps every trajectory.
    outlier_neighbors : int, default=20
        Image neighbors of the outlier test.
    n_init : int, default=10
        Restarts of k-means on the spectral embedding.
    max_iter : int, default=30
        Rounds of each k-subspaces stage.
    part_moves : bool, default=False
        After the ensemble, search moves of whole parts that k-subspaces
        cannot make one row at a time: re-split each pair of adjacent parts
        where two subspaces fit best, and merge two adjacent parts while
        splitting another in two. A move is kept only if it lowers the
        total residual, so it helps only where the lowest residual is the
        right segmentation: long clips under an affine camera (simulated
        bodies and projected motion capture, where it halves the error).
        On perspective scenes, short clips and real tracks a labelling
        that fits the noise better than the truth exists, the moves find
        it, and the error grows (see the :ref:`benchmarks
        <benchmark-part-moves>`); hence off by default.
    random_state : int, RandomState instance or None, default=None
        Seeds k-means.
    n_jobs : int, default=None
        Threads for the ensemble members (members with the same number of
        neighbors share a thread) and for the sparse path's neighbor
        search. The result does not depend on it.

    Attributes
    ----------
    labels_ : ndarray of shape (n_samples,)
        Part of each trajectory, -1 for outliers.
    n_clusters_ : int
        Number of parts found (``n_clusters`` unless it is ``"auto"``).
    outlier_scores_ : ndarray of shape (n_samples,)
        The outlier score of each trajectory (about 1 for inliers).
    affinity_matrix_ : ndarray or scipy.sparse.csr_matrix of shape (n_inliers, n_inliers)
        The affinity of the winning ensemble member, between inliers
        (sparse on the sparse path).
    neighborhood_ : tuple
        The winning (neighbors, scale) pair.
    residual_ : float
        Its total squared residual (of the segmented rows, gaps filled).
    n_iter_ : int
        Its rounds of k-subspaces (both stages).
    subspaces_ : list of ndarray of shape (n_features, subspace_dim)
        Orthonormal basis of each part's subspace.
    n_features_in_ : int
        Number of columns of ``X`` seen during :meth:`fit` (``2 * n_frames``).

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
        "affinity_graph": [StrOptions(set(AFFINITY_GRAPHS))],
        "n_candidates": [Interval(Integral, 1, None, closed="left"), None],
        "outlier_threshold": [Interval(Real, 0, None, closed="neither"), None],
        "outlier_neighbors": [Interval(Integral, 1, None, closed="left")],
        "n_init": [Interval(Integral, 1, None, closed="left")],
        "max_iter": [Interval(Integral, 1, None, closed="left")],
        "part_moves": ["boolean"],
        "random_state": ["random_state"],
        "n_jobs": [Integral, None],
    }

    def __init__(
        self,
        n_clusters=2,
        *,
        max_clusters=15,
        neighborhoods=DEFAULT_NEIGHBORHOODS,
        subspace_dim=4,
        affinity_neighbors=25,
        affinity_graph="auto",
        n_candidates=None,
        outlier_threshold=12.0,
        outlier_neighbors=20,
        n_init=10,
        max_iter=30,
        part_moves=False,
        random_state=None,
        n_jobs=None,
    ):
        self.n_clusters = n_clusters
        self.max_clusters = max_clusters
        self.neighborhoods = neighborhoods
        self.subspace_dim = subspace_dim
        self.affinity_neighbors = affinity_neighbors
        self.affinity_graph = affinity_graph
        self.n_candidates = n_candidates
        self.outlier_threshold = outlier_threshold
        self.outlier_neighbors = outlier_neighbors
        self.n_init = n_init
        self.max_iter = max_iter
        self.part_moves = part_moves
        self.random_state = random_state
        self.n_jobs = n_jobs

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
        X = validate_trajectories(self, X, allow_nan=True)
        gaps = read_gaps(X, dim=min(self.subspace_dim, X.shape[1]), share=ARTICULATED_SHARE)
        if gaps.complete:
            warn_degenerate_trajectories(X)
            self._fit_rows(X)
        else:
            # The tracks seen in enough frames to tell one part from another
            # are segmented with their gaps filled from their image
            # neighbors; the others get -1 (skchain.missing.label_short_tracks
            # says so).
            rows = gaps.filled[gaps.kept]
            warn_degenerate_trajectories(rows)
            self._fit_rows(rows, observed=gaps.weights[gaps.kept])
            scores = self.outlier_scores_
            self.labels_ = label_short_tracks(gaps, self.labels_, self.subspaces_)
            self.outlier_scores_ = np.full(len(X), np.nan)
            self.outlier_scores_[gaps.kept] = scores
        self._fit_densities(X)
        return self

    @_fit_context(prefer_skip_nested_validation=True)
    def _fit_filled(self, X, observed):
        """Segment trajectories whose gaps the caller filled; ``observed`` is 1 where seen.

        The chain estimator's entry: it fills the gaps itself (and refills
        them from its parts), and the ensemble's winner is judged on the
        ``observed`` entries, as in :meth:`fit` with gaps.
        """
        X = validate_trajectories(self, X)
        warn_degenerate_trajectories(X)
        self._fit_rows(X, observed=observed)
        self._fit_densities(np.where(observed > 0, X, np.nan))
        return self

    def _fit_rows(self, X, observed=None):
        """Segment complete trajectories (the whole of ``fit`` without gaps).

        ``observed`` (1 where seen, 0 where filled), when given, chooses
        the ensemble's winner by the residual of the observed entries: a
        fill made from image neighbors follows the parts they belong to, so
        on the filled rows a wrong segmentation can fit better than the
        true one.
        """
        auto = self.n_clusters == "auto"
        if not auto:
            check_n_clusters(self.n_clusters, X.shape[0])
        neighborhoods = check_neighborhoods(self.neighborhoods)
        dim = min(self.subspace_dim, X.shape[1])
        with serial_if_small(X.shape[0]):
            graph = self._image_graph(X, neighborhoods, dim)
            # The outlier test on the full rows: its threshold is in robust
            # deviations of the scores, whose spread depends on how many noise
            # dimensions they sum (on principal coordinates it flagged up to
            # twice as many inliers).
            self.outlier_scores_ = outlier_scores(
                X, graph.order, min(self.outlier_neighbors, X.shape[0] - 1), dim
            )
            inliers = inlier_mask(self.outlier_scores_, self.outlier_threshold)
            graph = graph.inliers_only(inliers)
            first_affinity = None
            if auto:
                self.n_clusters_, first_affinity = self._choose_n_clusters(
                    X[inliers], graph, neighborhoods[0], dim
                )
            else:
                self.n_clusters_ = self.n_clusters
            self._check_enough_inliers(len(graph.rows), dim)
            judge = None
            if observed is not None:
                judge = partial(
                    observed_total_residual,
                    X[inliers],
                    observed[inliers],
                    n_clusters=self.n_clusters_,
                    dim=dim,
                    cache={},
                )
            best = fit_ensemble(
                graph,
                neighborhoods,
                self.n_clusters_,
                first_affinity=first_affinity,
                n_init=self.n_init,
                max_iter=self.max_iter,
                random_state=self.random_state,
                n_jobs=self.n_jobs,
                judge=judge,
            )
            labels, residual = best.labels, best.residual
            if self.part_moves:
                labels, residual = self._move_parts(X[inliers], graph, labels)
        self.residual_ = residual + graph.left_out
        self.affinity_matrix_ = best.affinity
        self.neighborhood_ = best.neighborhood
        self.n_iter_ = best.n_iter
        self.labels_ = np.full(X.shape[0], -1)
        self.labels_[inliers] = labels
        self.subspaces_ = part_subspaces(X, self.labels_, self.n_clusters_, dim)
        return self

    def _move_parts(self, trajectories, graph, labels):
        """The ensemble's labels after the whole-part search, and their residual."""
        rows = graph.rows
        if rows.shape[1] > graph.dim * self.n_clusters_ + RANK_MARGIN:
            # The dense path's rows are whole trajectories; the moves only
            # compare residuals, which the leading directions carry.
            rows = principal_coordinates(rows, graph.dim * self.n_clusters_ + RANK_MARGIN)[0]
        positions = trajectories.reshape(len(trajectories), -1, 2).mean(axis=1)
        neighbors = graph.order[:, 1 : 1 + _MOVE_NEIGHBORS]
        labels = search_parts(
            rows,
            labels,
            self.n_clusters_,
            graph.dim,
            neighbors,
            positions,
            random_state=check_random_state(self.random_state),
        )
        return labels, total_residual(graph.rows, labels, self.n_clusters_, graph.dim)

    def _image_graph(self, X, neighborhoods, dim):
        """Every trajectory's image neighbors, dense or sparse as ``affinity_graph`` says."""
        sparse = use_sparse(self.affinity_graph, X.shape[0], self.affinity_neighbors)
        graph_type = SparseResidualGraph if sparse else DenseResidualGraph
        # Candidates of the sparse path: enough for every local model and
        # the outlier test, and some to choose the strongest affinities from.
        width = max(
            candidate_count(self.n_candidates, self.affinity_neighbors),
            self.outlier_neighbors,
            *(k for k, _ in neighborhoods),
        )
        return graph_type.build(
            X,
            dim=dim,
            n_parts=self.max_clusters if self.n_clusters == "auto" else self.n_clusters,
            width=width,
            affinity_neighbors=self.affinity_neighbors,
            n_jobs=self.n_jobs,
        )

    def _choose_n_clusters(self, inlier_rows, graph, first_neighborhood, dim):
        """The number of parts, and the first member's affinity it was chosen on."""
        n_inliers = len(inlier_rows)
        if n_inliers < 2 * (dim + 2):
            raise ValueError(
                f"{n_inliers} trajectories pass the outlier test: choosing "
                f"the number of parts needs at least {2 * (dim + 2)} "
                f"(two parts of {dim + 2}). Track more points."
            )
        n_neighbors, scale = first_neighborhood
        affinity = graph.affinity(min(n_neighbors, n_inliers - 1), scale)
        # The criterion counts residuals in all n_features: full rows.
        n_clusters = residual_n_clusters(
            inlier_rows,
            affinity,
            self.max_clusters,
            dim,
            fit_segments=partial(refit_segments, dim=dim),
            random_state=self.random_state,
        )
        return n_clusters, affinity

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

    def subspace_distances(self, X):
        """Distance of each row of ``X`` to each part's subspace.

        Parameters
        ----------
        X : array-like of shape (n_trajectories, 2 * n_frames)

        Returns
        -------
        distances : ndarray of shape (n_trajectories, n_clusters)
        """
        return self._distances(self._validated(X))

    def _validated(self, X):
        check_is_fitted(self)
        return validate_trajectories(self, X, reset=False, allow_nan=True)

    def _distances(self, rows):
        # Gappy rows are measured on their observed frames (skchain.missing).
        return gappy_distances(rows, self.subspaces_)

    def _nearest_segments(self, rows):
        return self._distances(rows).argmin(axis=1)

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

    def _score_rows(self, X):
        return self._validated(X)

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        # NaN marks unobserved frames (skchain.missing); infinities are refused.
        tags.input_tags.allow_nan = True
        return tags
