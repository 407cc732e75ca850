"""Motion segmentation by Local Subspace Affinity (LSA)."""

import warnings
from numbers import Integral, Real

import numpy as np
from sklearn.base import BaseEstimator, ClusterMixin, _fit_context
from sklearn.utils._param_validation import Interval, StrOptions
from sklearn.utils.validation import check_is_fitted

from ..base import FittedAttributesMixin, SegmentColumnMixin, SubspaceScoreMixin
from ..missing import complete_locally, gappy_distances, label_short_tracks, read_gaps
from ..utils import (
    check_even_columns,
    check_n_clusters,
    serial_if_small,
    stage,
    validate_rows,
)
from ._lsa_affinity import AffinityOptions, local_subspace_affinity
from ._n_clusters import eigengap_n_clusters
from ._refinement import REFINE_MODES, affine_distances, fit_segments, refine_labels
from ._sparse_graph import AFFINITY_GRAPHS, use_sparse
from ._spectral import ASSIGN_LABELS, assign_labels, spectral_embedding
from ._windows import (
    SHORTEST_WINDOW,
    auto_window,
    shorter_windows,
    sliding_windows,
    vote_by_affinity,
    windowed_affinity,
)


class LocalSubspaceClustering(
    FittedAttributesMixin, SubspaceScoreMixin, ClusterMixin, SegmentColumnMixin, BaseEstimator
):
    """Segment rows lying near a union of subspaces by Local Subspace Affinity.

    The method of Yan & Pollefeys [1]_, for feature trajectories (one row
    per trajectory, columns ``x_1, y_1, x_2, y_2, ...``) or any data whose
    rows lie near a union of linear subspaces:

    1. project the rows onto their leading ``rank`` singular directions and
       normalize them onto the unit sphere of that space;
    2. fit a ``local_dim``-dimensional subspace to every row and its
       ``n_neighbors`` nearest neighbors (by angle, sign-blind);
    3. take the affinity of two rows as ``exp(-gamma * sum(sin(theta)**2))``,
       ``theta`` the principal angles between their local subspaces, and
       keep each row's ``affinity_neighbors`` strongest affinities;
    4. cluster the spectral embedding of that affinity;
    5. optionally refine: fit one affine subspace of dimension
       ``segment_dim`` per segment, robustly, and move the rows that fit
       another segment's subspace much better than their own.

    Trajectories with ``NaN`` frames (unobserved) are segmented with their
    gaps filled from their neighbors (:func:`~skchain.missing.complete_locally`)
    when their observed frames span at least 60% of the clip; the others
    afterwards: each joins, among the segments whose subspaces fit its
    observed frames in the segment's noise units within the chi-square
    bound of its own degrees of freedom (``2 * n_observed - segment_dim``),
    or as well as the segment's worst segmented track, the one it fits
    best, weighed by its image neighbors' segments. The label -1 goes only
    to tracks too short to tell (``2 * n_observed <= segment_dim``) or
    fitting no segment. Other data must be finite.

    Read more in the :ref:`User Guide <segmentation>`.

    Parameters
    ----------
    n_clusters : int or "auto", default=2
        Number of segments (motions). ``"auto"`` takes the largest relative
        eigengap of the affinity's normalized Laplacian, between 2 and
        ``max_clusters`` (:func:`~skchain.cluster.eigengap_n_clusters`),
        the affinity built with ``rank="noise"`` when ``rank="sum"`` (which
        needs the number), then segments with that number as usual.
    max_clusters : int, default=8
        Largest number of segments ``n_clusters="auto"`` considers.
    n_neighbors : int, default=8
        Neighbors, besides the row itself, used to fit its local subspace;
        must exceed ``local_dim`` for the fit to mean anything. Lowered to
        ``n_samples - 1`` on small inputs.
    local_dim : int, default=4
        Dimension of the local subspaces: 4 for rigid motions under an
        affine camera. Lowered to ``rank - 1`` when the projection has too
        few dimensions for local subspaces to differ.
    rank : int or {"sum", "lsa", "noise"}, default="sum"
        Dimension of the projection in step 1:

        - ``"sum"``: ``local_dim * n_clusters``, the dimension of the sum of
          independent motion subspaces (the published "4n");
        - ``"lsa"``: the model selection of [1]_ with penalty ``rank_kappa``
          (see :func:`skchain.subspace.estimate_rank`);
        - ``"noise"``: the Gavish-Donoho threshold for unknown noise;
        - an int: that dimension.

        Always capped at ``min(n_samples, n_features)``.
    rank_kappa : float, default=1e-6
        Penalty per dimension for ``rank="lsa"``.
    gamma : float, default=4.0
        Sharpness of the affinity. The published LSA uses 1; a larger value
        separates segments more, since the exponent ``sum(sin**2)`` lies in
        ``[0, local_dim]`` and ``gamma=1`` leaves at most a ratio of
        ``e**4`` between the strongest and the weakest affinity.
    affinity_neighbors : int or None, default=25
        Affinities kept per row (the strongest, symmetrized); ``None`` keeps
        the dense affinity of the published method. Many weak affinities
        between segments add up and blur the spectral embedding.
    affinity_graph : {"auto", "dense", "sparse"}, default="auto"
        ``"dense"`` computes the affinity of all pairs (``n_samples**2``
        numbers); ``"sparse"`` only each row's affinities to its
        ``n_candidates`` nearest rows on the sphere, keeps the
        ``affinity_neighbors`` strongest in a sparse matrix and solves the
        spectral embedding by Lanczos iteration: linear time and memory,
        for tens of thousands of trajectories. ``"auto"`` is sparse above
        1,000 rows (when ``affinity_neighbors`` is set).
    n_candidates : int or None, default=None
        Rows each row is compared with on the sparse path; None means
        ``max(2 * affinity_neighbors, 50)``.
    assign_labels : {"kmeans", "cluster_qr"}, default="kmeans"
        How labels are read from the spectral embedding: k-means with
        ``n_init`` restarts, or the deterministic column-pivoted QR.
    n_init : int, default=10
        Restarts of k-means.
    refine : {"ratio", "nearest"} or None, default="ratio"
        Final reassignment of rows to the segments' affine subspaces
        (step 5), each fitted robustly (trimming by leverage-corrected
        residuals, so that a wrong member cannot hide by pulling the fit
        onto itself):

        - ``"ratio"``: residuals are measured in each segment's robust
          standard deviations, and a row moves only when its own segment's
          exceeds ``refine_ratio`` times the best other one's. Rows of a
          degenerate motion lying close to a larger subspace stay put.
        - ``"nearest"``: every row goes to its nearest subspace (one round
          of k-subspaces).
        - ``None``: keep the spectral labels.
    segment_dim : int, default=4
        Dimension of the affine subspace fitted to each segment, used by
        the refinement, :meth:`predict` and :meth:`subspace_distances`.
        A rigid motion under an affine camera spans 3 affine dimensions;
        one more absorbs perspective effects and noise.
    refine_ratio : float, default=2.0
        How much better, in robust standard deviations, another segment
        must fit a row for ``refine="ratio"`` to move it.
    window : int, "auto" or None, default=None
        For trajectories under a perspective camera, or tracks born and
        lost mid-clip: sum the affinity (steps 1-3) over sliding windows of
        ``window`` frames, twice as many, four times, ... and the whole
        clip, each window over the tracks seen in all its frames (the whole
        clip's over the tracks seen long enough, gaps filled), and cluster
        that sum. An affine camera's model holds over a few frames where it
        fails over the clip. No refinement follows (it fits whole-clip
        subspaces). A track in no window joins the segment it shares most
        affinity with over windows of 3 to ``window - 1`` frames; one in
        none of those either is labelled as short tracks are.
        On KT3DMoSeg's real driving clips, 8 frames lowers the
        misclassification from 27.2% to 15.6% (``benchmarks/missing.py``);
        on Hopkins 155 (affine, complete) it gives 1.46% against 1.11%, at
        7 times the cost. None segments the whole clip. Needs trajectories
        (an even number of columns). ``"auto"`` slides windows of 8 frames
        where tracks are born and lost mid-clip (at least half of the
        unobserved entries lie before a track's first observed frame or
        after its last, as a tracker's losses do) and segments the whole
        clip otherwise: complete rows, a few tracks lost (under 10% of the
        entries unobserved), gaps inside tracks (entries lost at
        random, occlusions that end, where few tracks are seen through a
        whole window), clips of 8 frames or fewer, rows that are not
        trajectories. ``window_`` says which. Windows cost one affinity
        each: 4-10 times the whole clip's time on KT3DMoSeg's clips of
        12-20 frames (8 timed), 14-17 times on 60 frames (45 windows),
        which is why ``"auto"`` is not the default.
    random_state : int, RandomState instance or None, default=None
        Seeds k-means. Pass an int for reproducible results.
    n_jobs : int, default=None
        Parallel jobs for the nearest-neighbor search.
    verbose : int, default=0
        0 is silent; 1 prints each stage of :meth:`fit` (gap filling,
        projection, affinity, spectral embedding, labels, refinement) with
        its time when it ends, 2 also when it starts.

    Attributes
    ----------
    labels_ : ndarray of shape (n_samples,)
        Segment of each training row.
    n_clusters_ : int
        Number of segments (``n_clusters`` unless it is ``"auto"``).
    affinity_matrix_ : ndarray or scipy.sparse.csr_matrix of shape (n_samples, n_samples)
        The Local Subspace Affinity between training rows (sparse on the
        sparse path; with windows (``window_`` not None), sparse, summed
        over the windows).
    rank_ : int
        Dimension of the projection actually used (with windows, the
        largest over the windows).
    local_dim_ : int
        Dimension of the local subspaces actually used (with windows, the
        smallest over the windows).
    window_ : int or None
        The shortest windows used, in frames; None for the whole clip
        (``window`` itself unless it is ``"auto"``).
    n_windows_ : ndarray of shape (n_samples,)
        With windows: the windows each row took part in (0: labelled on
        its observed frames afterwards). Absent otherwise.
    subspaces_ : list of ndarray of shape (n_features, segment_dim)
        Orthonormal basis of the directions of each segment's affine
        subspace, fitted robustly to its rows (fewer columns for a segment
        with fewer rows).
    segment_means_ : list of ndarray of shape (n_features,)
        A point of each segment's affine subspace (its robust mean).
    n_features_in_ : int
        Number of features seen during :meth:`fit`.
    feature_names_in_ : ndarray of shape (`n_features_in_`,)
        Names of features seen during :meth:`fit`, when ``X`` has string
        column names.

    See Also
    --------
    sklearn.cluster.SpectralClustering : Spectral clustering on a generic
        affinity.

    Notes
    -----
    The published LSA [1]_ is ``LocalSubspaceClustering(n_clusters=n,
    rank="sum", local_dim=4, n_neighbors=6, gamma=1.0,
    affinity_neighbors=None, refine=None)``. The defaults differ in
    ``gamma`` (4), ``n_neighbors`` (8), the sparsified affinity (25) and the
    refinement, which lower the misclassification on Hopkins 155
    (``benchmarks/hopkins155.py`` measures both, :doc:`/benchmarks` gives
    the figures).

    The affinity of all pairs is one matrix product: for orthonormal bases
    the sum of squared cosines of the principal angles is
    ``||Qi.T @ Qj||_F**2``, the Frobenius inner product of the two
    projectors (see :func:`skchain.subspace.subspace_affinity`). Its cost is
    ``O(n_samples**2 * rank**2)`` time and ``O(n_samples**2)`` memory; the
    sparse path's is ``O(n_samples * n_candidates * rank * local_dim**2)``
    time and ``O(n_samples * n_candidates)`` memory, plus the neighbor
    search.

    References
    ----------
    .. [1] J. Yan and M. Pollefeys, "A General Framework for Motion
       Segmentation: Independent, Articulated, Rigid, Non-rigid, Degenerate
       and Non-degenerate", ECCV 2006.

    Examples
    --------
    >>> from skchain import LocalSubspaceClustering
    >>> from skchain.datasets import make_rigid_motions
    >>> X, labels = make_rigid_motions(n_motions=3, random_state=0)
    >>> X.shape
    (150, 60)
    >>> model = LocalSubspaceClustering(n_clusters=3, random_state=0).fit(X)
    >>> from skchain.metrics import segmentation_error
    >>> float(segmentation_error(labels, model.labels_))
    0.0
    >>> bool((model.predict(X) == model.labels_).all())
    True
    """

    _parameter_constraints: dict = {
        "n_clusters": [Interval(Integral, 1, None, closed="left"), StrOptions({"auto"})],
        "max_clusters": [Interval(Integral, 2, None, closed="left")],
        "n_neighbors": [Interval(Integral, 1, None, closed="left")],
        "local_dim": [Interval(Integral, 1, None, closed="left")],
        "rank": [
            Interval(Integral, 1, None, closed="left"),
            StrOptions({"sum", "lsa", "noise"}),
        ],
        "rank_kappa": [Interval(Real, 0, None, closed="left")],
        "gamma": [Interval(Real, 0, None, closed="neither")],
        "assign_labels": [StrOptions(set(ASSIGN_LABELS))],
        "n_init": [Interval(Integral, 1, None, closed="left")],
        "affinity_neighbors": [Interval(Integral, 1, None, closed="left"), None],
        "affinity_graph": [StrOptions(set(AFFINITY_GRAPHS))],
        "n_candidates": [Interval(Integral, 1, None, closed="left"), None],
        "refine": [StrOptions(set(REFINE_MODES)), None],
        "window": [Interval(Integral, 2, None, closed="left"), StrOptions({"auto"}), None],
        "segment_dim": [Interval(Integral, 1, None, closed="left")],
        "refine_ratio": [Interval(Real, 1, None, closed="left")],
        "random_state": ["random_state"],
        "n_jobs": [Integral, None],
        "verbose": ["verbose"],
    }

    def __init__(
        self,
        n_clusters=2,
        *,
        max_clusters=8,
        n_neighbors=8,
        local_dim=4,
        rank="sum",
        rank_kappa=1e-6,
        gamma=4.0,
        affinity_neighbors=25,
        affinity_graph="auto",
        n_candidates=None,
        assign_labels="kmeans",
        n_init=10,
        refine="ratio",
        segment_dim=4,
        refine_ratio=2.0,
        window=None,
        random_state=None,
        n_jobs=None,
        verbose=0,
    ):
        self.n_clusters = n_clusters
        self.max_clusters = max_clusters
        self.n_neighbors = n_neighbors
        self.local_dim = local_dim
        self.rank = rank
        self.rank_kappa = rank_kappa
        self.gamma = gamma
        self.affinity_neighbors = affinity_neighbors
        self.affinity_graph = affinity_graph
        self.n_candidates = n_candidates
        self.assign_labels = assign_labels
        self.n_init = n_init
        self.refine = refine
        self.segment_dim = segment_dim
        self.refine_ratio = refine_ratio
        self.window = window
        self.random_state = random_state
        self.n_jobs = n_jobs
        self.verbose = verbose

    @_fit_context(prefer_skip_nested_validation=True)
    def fit(self, X, y=None):
        """Segment the rows of ``X``.

        Parameters
        ----------
        X : array-like of shape (n_samples, n_features)
            One trajectory (or vector) per row.
        y : Ignored
            Not used, present for API consistency.

        Returns
        -------
        self : object
            The fitted estimator.
        """
        X = validate_rows(self, X, min_samples=2)
        window = auto_window(X) if self.window == "auto" else self.window
        if window is not None:
            self._fit_windows(X, window)
        else:
            self._fit_whole_clip(X)
        self._fit_densities(X)
        # Set once the fit has succeeded: a failed one must not pair a new
        # window_ with the last fit's labels.
        self.window_ = window
        return self

    def _fit_whole_clip(self, X):
        """Segment over the whole clip; with gaps, the tracks seen long enough, filled."""
        if hasattr(self, "n_windows_"):  # from an earlier fit with windows
            del self.n_windows_
        if not np.isnan(X).any():
            return self._fit_rows(X)
        # The tracks seen long enough are segmented with their gaps filled
        # from their neighbors (skchain.missing); the others are then
        # labeled by how well what was seen of them fits each segment.
        with self._stage("filling gaps from image neighbors"):
            gaps = read_gaps(X, dim=self.segment_dim)
        self._fit_rows(gaps.filled[gaps.kept])
        with self._stage(f"{np.count_nonzero(~gaps.kept)} short tracks on their observed frames"):
            self.labels_ = label_short_tracks(gaps, self.labels_, self.subspaces_, self.segment_means_)
        return self

    def _fit_rows(self, X):
        """Segment complete rows (the whole of ``fit`` without gaps)."""
        n_samples = X.shape[0]
        if self.n_clusters != "auto":
            check_n_clusters(self.n_clusters, n_samples)
        sparse_graph = use_sparse(self.affinity_graph, n_samples, self.affinity_neighbors)
        graph = "sparse" if sparse_graph else "dense"
        with serial_if_small(n_samples):
            with self._stage(f"projection of {n_samples} rows (SVD)"):
                U, singular_values, _ = np.linalg.svd(X, full_matrices=False)

            def build(rank, n_clusters):
                what = (
                    f"{graph} affinity" if n_clusters else f"number of motions ({graph} affinity, eigengap)"
                )
                with self._stage(what):
                    return self._affinity(U, singular_values, X.shape, rank, n_clusters, sparse_graph)

            self.affinity_matrix_, self.rank_, self.local_dim_ = self._counted_affinity(
                build, lambda built: eigengap_n_clusters(built[0], self.max_clusters)
            )
            labels = self._spectral_labels(self.affinity_matrix_)
            if self.refine is not None:
                with self._stage(f"refinement ({self.refine})"):
                    labels, _ = refine_labels(
                        X,
                        labels,
                        self.n_clusters_,
                        self.segment_dim,
                        mode=self.refine,
                        ratio=self.refine_ratio,
                    )
            self.labels_ = labels
            with self._stage("segment subspaces"):
                self.segment_means_, self.subspaces_ = fit_segments(
                    X, labels, self.n_clusters_, self.segment_dim
                )
        return self

    def _spectral_labels(self, affinity):
        """``n_clusters_`` segments of the spectral embedding of ``affinity``."""
        with self._stage(f"spectral embedding, {self.n_clusters_} segments"):
            embedding = spectral_embedding(affinity, self.n_clusters_)
        with self._stage(f"labels ({self.assign_labels})"):
            return assign_labels(
                embedding,
                self.n_clusters_,
                method=self.assign_labels,
                n_init=self.n_init,
                random_state=self.random_state,
            )

    def _fit_windows(self, X, window):
        """Segment by the affinity summed over sliding windows of ``window`` frames and longer."""
        check_even_columns(X, hint=f" window={window} slides over frames; or pass window=None.")
        n_frames = X.shape[1] // 2
        if window > n_frames:
            raise ValueError(
                f"window={window} frames, but X has {n_frames} frames "
                f"({X.shape[1]} columns). Pass a window of at most {n_frames} frames, "
                f"or window=None for the whole clip."
            )
        if self.n_clusters != "auto":
            check_n_clusters(self.n_clusters, X.shape[0])
        ranks, local_dims = [], []

        def window_affinity(rows, rank, n_clusters):
            sparse_graph = use_sparse(self.affinity_graph, rows.shape[0], self.affinity_neighbors)
            U, singular_values, _ = np.linalg.svd(rows, full_matrices=False)
            affinity, used_rank, local_dim = self._affinity(
                U, singular_values, rows.shape, rank, n_clusters, sparse_graph
            )
            ranks.append(used_rank)
            local_dims.append(local_dim)
            return affinity

        # With gaps, the whole clip's window takes the tracks seen long
        # enough, filled, as the whole-clip segmentation does; their
        # subspaces then serve predict and the tracks no window holds.
        gaps = whole_clip = None
        if np.isnan(X).any():
            with self._stage("filling gaps from image neighbors"):
                gaps = read_gaps(X, dim=self.segment_dim)
            kept = np.flatnonzero(gaps.kept)
            whole_clip = (kept, gaps.filled[kept])

        # Local subspaces need neighbors; a tiny input is all one window has.
        min_rows = min(self.n_neighbors + 2, X.shape[0])
        windows = sliding_windows(n_frames, window)

        def summed(rank, n_clusters):
            ranks.clear()  # the projections of this affinity only
            local_dims.clear()
            with self._stage(f"affinity over {len(windows)} windows of {window}-{n_frames} frames"):
                return windowed_affinity(
                    X,
                    windows,
                    lambda rows: window_affinity(rows, rank, n_clusters),
                    min_rows=min_rows,
                    whole_clip=whole_clip,
                )

        with serial_if_small(X.shape[0]):
            affinity, n_windows = self._counted_affinity(
                summed, lambda built: self._windowed_count(*built, window=window)
            )
            seen = n_windows > 0
            self._check_windowed_rows(seen, window)
            labels = np.full(X.shape[0], -1)
            labels[seen] = self._spectral_labels(affinity[seen][:, seen])
        self.affinity_matrix_ = affinity
        self.rank_, self.local_dim_ = max(ranks), min(local_dims)
        self.n_windows_ = n_windows
        if gaps is None:  # every row in every window
            with self._stage("segment subspaces"):
                self.segment_means_, self.subspaces_ = fit_segments(
                    X, labels, self.n_clusters_, self.segment_dim
                )
            self.labels_ = labels
            return self
        # A track in no window still shares shorter windows with segmented
        # tracks: it joins the segment it shares most affinity with there
        # (on KT3DMoSeg's tuning half 13.6% misclassified, against 15.1%
        # judged against the whole-clip subspaces, which perspective bends).
        if not seen.all():
            short = shorter_windows(n_frames, window)
            stage = f"{np.count_nonzero(~seen)} tracks in no window, over {len(short)} shorter windows"
            # Dozens of small windows, as above: threads cost more than they
            # save (KT3DMoSeg's Seq005_Clip01: 80 windows in 3.1 s instead of 6.4 s).
            with self._stage(stage), serial_if_small(X.shape[0]):
                shared, _ = windowed_affinity(
                    X, short, lambda rows: window_affinity(rows, self.rank, self.n_clusters_), min_rows
                )
                labels = np.where(seen, labels, vote_by_affinity(shared, labels, seen, self.n_clusters_))
        with self._stage("segment subspaces"):
            self.segment_means_, self.subspaces_ = self._whole_clip_subspaces(X, gaps, labels)
        # Tracks too short even for those are judged on their observed frames.
        self.labels_ = self._judge_the_rest(gaps, labels)
        return self

    def _counted_affinity(self, build, count):
        """``n_clusters_`` set, and what ``build(rank, n_clusters)`` gives for that number.

        ``"auto"`` takes the number from ``count`` of an affinity that does
        not need it: ``rank="sum"`` (``local_dim`` per motion) becomes the
        noise-based rank there, and the affinity is built again with the
        number.
        """
        auto = self.n_clusters == "auto"
        if auto:
            built = build("noise" if self.rank == "sum" else self.rank, None)
            self.n_clusters_ = count(built)
        else:
            self.n_clusters_ = self.n_clusters
        if not auto or self.rank == "sum":
            built = build(self.rank, self.n_clusters_)
        return built

    def _whole_clip_subspaces(self, X, gaps, labels):
        """Each segment's affine subspace over the whole clip, for predict and the tracks left.

        Fitted to the tracks seen long enough, their gaps filled. A segment
        with too few of them (its tracks all short-lived) would get no
        subspace: then every labelled track is filled from its image
        neighbors and the segments are fitted to those.
        """
        rows = gaps.kept & (labels >= 0)
        counts = np.bincount(labels[rows], minlength=self.n_clusters_)
        if counts.min() > self.segment_dim:
            return fit_segments(gaps.filled[rows], labels[rows], self.n_clusters_, self.segment_dim)
        rows = np.flatnonzero(labels >= 0)
        filled = complete_locally(X[rows], gaps.observed[rows])
        return fit_segments(filled, labels[rows], self.n_clusters_, self.segment_dim)

    def _judge_the_rest(self, gaps, labels):
        """``labels``, with each track still -1 judged on its observed frames against the subspaces."""
        left = labels < 0
        if not left.any():
            return labels
        with self._stage(f"{np.count_nonzero(left)} tracks on their observed frames"):
            # Its warning would count tracks labelled already.
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", UserWarning)
                judged = label_short_tracks(gaps, labels[gaps.kept], self.subspaces_, self.segment_means_)
        labels = np.where(left, judged, labels)
        if (labels < 0).any():
            warnings.warn(
                f"{np.count_nonzero(labels < 0)} of {labels.size} trajectories are labeled -1 "
                f"(outliers): they share no window of {SHORTEST_WINDOW} frames or more with a "
                f"segmented track, and fit no segment's subspace where they were observed "
                f"(or were observed too briefly to tell).",
                UserWarning,
            )
        return labels

    def _windowed_count(self, affinity, n_windows, *, window):
        seen = n_windows > 0
        self._check_windowed_rows(seen, window)
        return eigengap_n_clusters(affinity[seen][:, seen], self.max_clusters)

    def _check_windowed_rows(self, seen, window):
        needed = 2 if self.n_clusters == "auto" else max(2, self.n_clusters)
        if np.count_nonzero(seen) < needed:
            raise ValueError(
                f"Only {np.count_nonzero(seen)} trajectories are seen in every frame of a "
                f"window of {window} frames or more (with at least "
                f"{self.n_neighbors + 2} trajectories in it) or kept for the whole clip; "
                f"{needed} are needed. Pass a shorter window, fewer n_neighbors, or "
                f"window=None for the whole clip."
            )

    def _stage(self, what):
        return stage(type(self).__name__, what, self.verbose)

    def _affinity(self, U, singular_values, shape, rank, n_clusters, sparse_graph):
        """Affinity, rank and local dimension (:func:`local_subspace_affinity`)."""
        options = AffinityOptions(
            **{name: getattr(self, name) for name in AffinityOptions.__dataclass_fields__}
        )
        return local_subspace_affinity(U, singular_values, shape, rank, n_clusters, sparse_graph, options)

    def subspace_distances(self, X):
        """Distance of each row of ``X`` to each segment's subspace.

        Parameters
        ----------
        X : array-like of shape (n_samples, n_features)
            Trajectories of the scene the model was fitted on.

        Returns
        -------
        distances : ndarray of shape (n_samples, n_clusters)
            Euclidean distances, in the units of ``X``; ``inf`` for a
            segment left empty by the fit.
        """
        return self._distances(self._validated(X))

    def _validated(self, X):
        check_is_fitted(self)
        return validate_rows(self, X, reset=False)

    def _distances(self, rows):
        if np.isnan(rows).any():  # gappy trajectories: on their observed frames
            return gappy_distances(rows, self.subspaces_, self.segment_means_)
        return affine_distances(rows, self.segment_means_, self.subspaces_)

    def _nearest_segments(self, rows):
        return self._distances(rows).argmin(axis=1)

    def predict(self, X):
        """Assign each row of ``X`` to the segment with the nearest subspace.

        Parameters
        ----------
        X : array-like of shape (n_samples, n_features)
            New trajectories of the scene the model was fitted on (same
            frames).

        Returns
        -------
        labels : ndarray of shape (n_samples,)
        """
        return self.subspace_distances(X).argmin(axis=1)

    def _subspace_offsets(self):
        return self.segment_means_

    def _score_rows(self, X):
        return self._validated(X)
