"""RANSAC fitting of each segment's motion subspace; outliers get label -1."""

import warnings
from functools import partial
from numbers import Integral, Real

import numpy as np
from sklearn.base import BaseEstimator, TransformerMixin, _fit_context
from sklearn.utils import check_random_state
from sklearn.utils._param_validation import Interval, StrOptions
from sklearn.utils.validation import check_is_fitted

from ..base import FittedAttributesMixin
from ..missing import (
    FITTED_SHARE,
    GappyTrajectories,
    gappy_distances,
    keep_fitting_short_tracks,
    observed_dimension,
    observed_frames,
    read_gaps,
)
from ..subspace import (
    MAX_MOTION_DIM,
    RIGID_DIM,
    motion_dimension,
    nearest_within,
    too_small_for_subspace,
)
from ..utils import (
    check_segment_labels,
    feature_names_with_segment,
    split_segment_column,
    stage,
    validate_rows,
    with_segment_column,
)
from ._sampling import best_subspace, refit_on_observed


class SubspaceRANSAC(FittedAttributesMixin, TransformerMixin, BaseEstimator):
    """Fit each segment's motion subspace by RANSAC and mark its outliers.

    For every segment of ``y``, minimal samples of ``subspace_dim`` trajectories span
    candidate subspaces; the candidate that best explains the segment
    wins, is refitted to its inliers by least squares (each inlier then
    judged by its distance to the fit of the others, so that an outlier
    cannot hide in a direction the fit turned towards it, until the inliers
    settle), and the trajectories farther from it than
    ``residual_threshold`` get the label -1. Rows are never dropped:
    ``labels_`` has one entry per row of ``X``.

    Trajectories with ``NaN`` frames (unobserved) are sampled with their
    gaps filled from their image neighbors
    (:func:`~skchain.missing.complete_locally`) when their observed frames
    span at least 40% of the clip; the winner is then refitted to its
    inliers' observed entries (alternating least squares), and each of
    those trajectories is judged on what was observed of it, as
    :meth:`transform` measures it (a fill's error is not noise; the
    threshold's floor is ``OBSERVED_ROUNDING``, 1e-5 of the data's
    size). A track spanning less keeps its segment if its observed frames
    fit the segment's subspace, in the segment's noise units, within the
    chi-square bound of its degrees of freedom (``2 * n_observed - dim``)
    or as well as the segment's worst inlier; it is an outlier otherwise,
    or when too short to tell (``2 * n_observed <= dim``).

    Parameters
    ----------
    subspace_dim : int or "auto", default="auto"
        Dimension of each segment's motion subspace. A rigid part under an
        affine camera spans 4; a non-rigid part made of ``K`` key shapes up
        to ``3K + 1``. ``"auto"`` starts from 4 and raises the dimension
        while the inliers' singular values (Gavish-Donoho threshold) show
        more, up to ``max_subspace_dim``.
    max_subspace_dim : int, default=10
        Largest dimension ``subspace_dim="auto"`` may choose.
    max_trials : int, default=200
        Most minimal samples drawn per segment.
    stop_probability : float, default=0.99
        Stop drawing once an all-inlier sample has been drawn with this
        probability, given the inlier fraction found so far.
    residual_threshold : float or None, default=None
        Largest distance (in the units of ``X``) of an inlier to its
        segment's subspace. ``None`` picks the minimal sample by least
        median of squares, refits it to its inliers by least squares, and
        sets the threshold per segment from the distances to that fit
        (see ``residual_thresholds_``): it adapts to the noise, to how
        unevenly it falls on the tracks, and is independent of the scene's
        scale.
    segments : {"auto", "y", "column"}, default="auto"
        Where the segment labels come from:

        - ``"y"``: the ``y`` of :meth:`fit`; ``X`` holds trajectories only;
        - ``"column"``: the last column of ``X`` (the ``segment`` column a
          segmenter's ``transform`` appends in a Pipeline; see the
          :ref:`User Guide <pipelines>`); ``y`` is ignored;
        - ``"auto"``: ``"y"`` when ``y`` is given, else ``"column"``.

        A Pipeline fitted with a ``y`` (say, true labels for a scorer)
        passes it to this step too: there, ask for ``"column"``.
    random_state : int, RandomState instance or None, default=None
        Seeds the sampling.
    verbose : int, default=0
        0 is silent; 1 prints each stage of :meth:`fit` (gap filling, then
        each segment's RANSAC with its size) with its time when it ends, 2
        also when it starts.

    Attributes
    ----------
    labels_ : ndarray of shape (n_samples,)
        Segment of each row, -1 for outliers (and for rows that came in
        with -1).
    inlier_mask_ : ndarray of shape (n_samples,), dtype=bool
        ``labels_ != -1``.
    segments_ : ndarray of shape (n_segments,)
        The segment labels found in ``y``, ascending.
    subspaces_ : list of ndarray of shape (n_features, dim_k)
        Orthonormal basis of each segment's subspace, fitted to its inliers,
        in the order of ``segments_``.
    subspace_dims_ : ndarray of shape (n_segments,)
        Dimension of each subspace.
    residual_thresholds_ : ndarray of shape (n_segments,)
        For each segment, the largest distance (in the units of ``X``) from
        its subspace at which a trajectory is an inlier: the trajectories
        of the segment within it keep their label, the others get -1, and
        :meth:`transform` applies the same test to new rows. It is
        ``residual_threshold`` when given. Otherwise it is drawn from the
        distances ``r`` of the segment's trajectories to the subspace
        refitted to its inliers (each inlier's to the fit of the others):
        2.5 times their median, or, when they
        spread wider than Gaussian noise's do (real trackers' errors differ
        from track to track), ``median(r) * exp(4 s)`` if larger, with
        ``s = (log median(r) - log Q1(r)) / 0.6745`` the robust standard
        deviation of ``log r`` read from the lower half (outliers sit in the
        upper one). It is never less than ``1e-9`` times the segment's
        root-mean-square trajectory norm (a floor over rounding error for
        noise-free data).
    n_trials_ : ndarray of shape (n_segments,)
        Samples drawn for each segment.
    segment_source_ : {"y", "column"}
        Where the labels were read from in :meth:`fit`.
    n_features_in_ : int
        Number of features seen during :meth:`fit`.

    See Also
    --------
    sklearn.linear_model.RANSACRegressor : RANSAC for regression.

    Examples
    --------
    >>> import numpy as np
    >>> from skchain import SubspaceRANSAC
    >>> from skchain.datasets import make_articulated
    >>> scene = make_articulated("arm", outlier_fraction=0.1, random_state=0)
    >>> # Give each outlier some part's label, as a segmentation would.
    >>> y = np.where(scene.labels < 0, 0, scene.labels)
    >>> ransac = SubspaceRANSAC(subspace_dim=4, random_state=0).fit(scene.X, y)
    >>> bool((ransac.labels_[scene.labels < 0] == -1).all())
    True
    >>> float((ransac.labels_ == scene.labels).mean())
    1.0
    """

    _parameter_constraints: dict = {
        "subspace_dim": [Interval(Integral, 1, None, closed="left"), StrOptions({"auto"})],
        "max_subspace_dim": [Interval(Integral, 1, None, closed="left")],
        "max_trials": [Interval(Integral, 1, None, closed="left")],
        "stop_probability": [Interval(Real, 0, 1, closed="both")],
        "residual_threshold": [Interval(Real, 0, None, closed="left"), None],
        "segments": [StrOptions({"auto", "y", "column"})],
        "random_state": ["random_state"],
        "verbose": ["verbose"],
    }

    def __init__(
        self,
        subspace_dim="auto",
        *,
        max_subspace_dim=MAX_MOTION_DIM,
        max_trials=200,
        stop_probability=0.99,
        residual_threshold=None,
        segments="auto",
        random_state=None,
        verbose=0,
    ):
        self.subspace_dim = subspace_dim
        self.max_subspace_dim = max_subspace_dim
        self.max_trials = max_trials
        self.stop_probability = stop_probability
        self.residual_threshold = residual_threshold
        self.segments = segments
        self.random_state = random_state
        self.verbose = verbose

    def fit(self, X, y=None):
        """Fit each segment's subspace and find the outliers.

        Parameters
        ----------
        X : array-like of shape (n_samples, n_features) or \
                (n_samples, n_features + 1)
            Trajectories, one per row; with ``segments="column"`` (or
            ``"auto"`` and no ``y``) followed by the segment column.
        y : array-like of shape (n_samples,), default=None
            Segment label of each row (integers); -1 marks rows already
            known to be outliers. Required unless the labels come in the
            segment column.

        Returns
        -------
        self : object
        """
        return self._fit(X, y)

    @_fit_context(prefer_skip_nested_validation=True)
    def _fit(self, X, y=None, filled=None):
        """:meth:`fit`; ``filled``, the rows of ``X`` with their gaps already filled, spares the fill.

        :class:`~skchain.KinematicChainEstimator` passes the fill it has
        (a part's own, in its second round) for the tracks it segmented, so
        that the gaps are not filled twice: every row is then sampled and
        judged on what was observed of it, whatever share of the clip it
        spans (the chain chose the rows).
        """
        X = validate_rows(self, X, min_samples=2, min_features=2)
        if filled is not None and np.shape(filled) != X.shape:
            raise ValueError(
                f"filled has shape {np.shape(filled)}, X {X.shape}: the fill must be X's own rows, "
                f"with the labels given as y."
            )
        self.segment_source_ = self._segment_source(y)
        if self.segment_source_ == "column":
            try:
                X, labels = split_segment_column(X)
            except ValueError as exc:
                if self.segments == "column":
                    raise
                raise ValueError(
                    f"SubspaceRANSAC requires y to be passed, but the target y is "
                    f"None; without it, it reads the segment labels from the last "
                    f"column of X (segments='auto'), and: {exc} Pass the segment "
                    f"labels as y, or put a segmenter before this step."
                ) from exc
        else:
            labels = check_segment_labels(y, X.shape[0])
        gappy = self._read_gaps(X, filled) if np.isnan(X).any() else None
        weights = None
        if gappy is not None:
            # Subspaces are sampled on the tracks seen long enough, gaps
            # filled; each winner is refitted to its inliers' observed
            # entries and every track judged on what was seen of it (a
            # fill's errors are not noise: on exact tracks they would be
            # the only residual). The tracks not segmented are judged
            # afterwards on their observed frames.
            given, X, weights = labels, gappy.filled, gappy.weights
            labels = np.where(gappy.kept, labels, -1)
        rng = check_random_state(self.random_state)
        self.segments_ = self._fittable_segments(labels, X.shape[1])
        self.labels_ = np.full(X.shape[0], -1)
        self.subspaces_, dims, thresholds, trials = [], [], [], []
        for k, segment in enumerate(self.segments_):
            members = np.flatnonzero(labels == segment)
            what = f"segment {segment} ({k + 1} of {self.segments_.size}, {members.size} rows)"
            with stage(type(self).__name__, what, self.verbose):
                basis, inliers, threshold, n_trials = self._fit_segment(
                    X[members], rng, None if weights is None else weights[members]
                )
            self.labels_[members[inliers]] = segment
            self.subspaces_.append(basis)
            dims.append(basis.shape[1])
            thresholds.append(threshold)
            trials.append(n_trials)
        if gappy is not None:
            self.labels_ = keep_fitting_short_tracks(
                gappy, given, self.labels_, self.segments_, self.subspaces_
            )
        self.subspace_dims_ = np.array(dims, dtype=int)
        self.residual_thresholds_ = np.array(thresholds)
        self.n_trials_ = np.array(trials, dtype=int)
        self.inlier_mask_ = self.labels_ >= 0
        return self

    def fit_predict(self, X, y=None):
        """Fit, then return ``labels_`` (segment labels, -1 for outliers).

        Parameters
        ----------
        X : array-like of shape (n_samples, n_features)
        y : array-like of shape (n_samples,), default=None
            Segment labels, unless they come in the segment column.

        Returns
        -------
        labels : ndarray of shape (n_samples,)
        """
        return self.fit(X, y).labels_

    def fit_transform(self, X, y=None):
        """Fit, then return the trajectories with their ``labels_`` as last column.

        The segment column of a Pipeline: see :meth:`transform`.

        Parameters
        ----------
        X : array-like of shape (n_samples, n_features) or \
                (n_samples, n_features + 1)
        y : array-like of shape (n_samples,), default=None

        Returns
        -------
        X_out : ndarray of shape (n_samples, n_features + 1)
            The trajectories, then ``labels_`` (-1 for outliers).
        """
        self.fit(X, y)
        X = validate_rows(self, X, reset=False)
        trajectories = X[:, :-1] if self.segment_source_ == "column" else X
        return with_segment_column(trajectories, self.labels_)

    def transform(self, X):
        """The trajectories with their segment, -1 where they fit it no better than an outlier.

        With a segment column (as fitted), each row keeps its segment if it
        lies within that segment's ``residual_thresholds_`` of its subspace
        and gets -1 otherwise; on the training rows seen long enough to be
        sampled this reproduces ``labels_`` (a shorter track was judged in
        ``fit`` by its segment's noise, not by this threshold). Without one
        (fitted with ``y``), each row takes the segment of its nearest
        subspace, or -1 when that one is beyond its threshold.

        Parameters
        ----------
        X : array-like of shape (n_samples, n_features_in_)
            Rows over the same frames as in :meth:`fit`.

        Returns
        -------
        X_out : ndarray of shape (n_samples, n_features + 1)
            The trajectories, then the segment column.
        """
        check_is_fitted(self)
        X = validate_rows(self, X, reset=False)
        if self.segment_source_ == "column":
            X, given = split_segment_column(X)
            distances = gappy_distances(X, self.subspaces_)
            index = np.searchsorted(self.segments_, given).clip(0, max(len(self.segments_) - 1, 0))
            fits = np.isin(given, self.segments_) & (
                distances[np.arange(len(X)), index] <= self.residual_thresholds_[index]
            )
        else:
            distances = gappy_distances(X, self.subspaces_)
            index, fits = nearest_within(distances, np.nan_to_num(X), self.residual_thresholds_)
        labels = np.where(fits, self.segments_[index], -1)
        return with_segment_column(X, labels)

    def get_feature_names_out(self, input_features=None):
        """Names of the output columns: the trajectory columns, then ``"segment"``.

        Parameters
        ----------
        input_features : array-like of str or None, default=None
            Input column names; ``feature_names_in_`` or ``x0, x1, ...`` by
            default.

        Returns
        -------
        feature_names_out : ndarray of str objects
        """
        check_is_fitted(self)
        return feature_names_with_segment(self, input_features, has_column=self.segment_source_ == "column")

    def _segment_source(self, y):
        if self.segments == "column" or (self.segments == "auto" and y is None):
            return "column"
        if y is None:
            raise ValueError(
                "SubspaceRANSAC requires y to be passed, but the target y is None: "
                "give the segment label of every trajectory, for instance "
                "LocalSubspaceClustering(...).fit(X).labels_, or append them to X "
                "as its last column with segments='column'."
            )
        return "y"

    def _read_gaps(self, X, filled):
        """The gaps of ``X``: filled from image neighbors, or as ``filled`` has them."""
        dim = self._start_dim(X.shape[1])
        if filled is None:
            with stage(type(self).__name__, "filling gaps from image neighbors", self.verbose):
                return read_gaps(X, dim=dim, share=FITTED_SHARE)
        observed = observed_frames(X)
        return GappyTrajectories(observed, np.ones(len(X), dtype=bool), np.where(np.isnan(X), filled, X))

    def _start_dim(self, n_features):
        if self.subspace_dim == "auto":
            return min(RIGID_DIM, self.max_subspace_dim, n_features)
        return min(self.subspace_dim, n_features)

    def _fittable_segments(self, labels, n_features):
        """The segments with more rows than their subspace has dimensions.

        A smaller one cannot be fitted and checked: its rows become
        outliers, with a warning; with no segment left, nothing can be fitted.
        """
        dim = self._start_dim(n_features)
        segments, counts, small = too_small_for_subspace(labels, dim)
        if small.all():
            raise ValueError(
                f"No segment has more than {dim} trajectories, the fewest that "
                f"fit and check a {dim}-dimensional subspace (sizes: "
                f"{counts.tolist()}). Track more points, use fewer segments, or "
                f"lower subspace_dim."
            )
        if small.any():
            warnings.warn(
                f"Segment(s) {segments[small].tolist()} have at most {dim} "
                f"trajectories, too few to fit and check a {dim}-dimensional "
                f"subspace: their trajectories are marked as outliers (-1). "
                f"Fewer segments may fit the scene better.",
                UserWarning,
            )
        return segments[~small]

    def _fit_segment(self, rows, rng, weights=None):
        """One segment's subspace, inliers, threshold and trials; ``weights`` 0 where a fill."""
        m = rows.shape[0]
        dim = self._start_dim(rows.shape[1])
        has_gaps = weights is not None and not weights.all()
        while True:
            basis, inliers, threshold, n_trials = best_subspace(
                rows,
                dim,
                rng,
                max_trials=self.max_trials,
                residual_threshold=self.residual_threshold,
                stop_probability=self.stop_probability,
            )
            if has_gaps:
                basis, inliers, threshold, refit = refit_on_observed(
                    rows, weights, inliers, basis, self.residual_threshold
                )
            if self.subspace_dim != "auto":
                break
            # Raise the dimension while the inliers show more structure than
            # noise (a non-rigid part), within what the segment can support;
            # with gaps, structure in what was observed (a fill's errors
            # would look like structure).
            most = min(self.max_subspace_dim, m - 1)
            dimension = partial(motion_dimension, min_dim=dim, max_dim=most)
            if has_gaps:
                inlier_rows, inlier_weights = rows[inliers], weights[inliers]
                larger, _ = observed_dimension(
                    inlier_rows, inlier_weights, inlier_rows, dimension, base_dim=dim, fitted=refit
                )
            else:
                larger = dimension(rows[inliers])
            if larger <= dim:
                break
            dim = larger
        return basis, inliers, threshold, n_trials

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        # Without y the labels are read from the last column, which generic
        # data does not have: y is required unless X is built for it.
        tags.target_tags.required = True
        return tags
