"""The whole method: segmentation, outlier rejection, kinematic chains."""

from numbers import Integral, Real

import numpy as np
from sklearn.base import BaseEstimator, ClusterMixin, _fit_context
from sklearn.utils._param_validation import HasMethods, Interval, StrOptions
from sklearn.utils.validation import check_is_fitted

from ..base import FittedAttributesMixin, SubspaceScoreMixin
from ..missing import ARTICULATED_SHARE, gappy_distances, observed_frames, read_gaps
from ..subspace import RIGID_DIM, nearest_within
from ..utils import OUTLIER, check_even_columns, split_segment_column, validate_rows, validate_trajectories
from ._candidates import fit_best
from ._fit import fit_chain
from ._segmentation import make_outlier_rejector, make_segmenter
from ._trees import tree_tightness


class KinematicChainEstimator(FittedAttributesMixin, SubspaceScoreMixin, ClusterMixin, BaseEstimator):
    """Kinematic chains of articulated objects from feature trajectories.

    The method of Yan & Pollefeys [1]_:

    1. segment the trajectories into parts (``segmenter``);
    2. fit each part's motion subspace robustly and mark the trajectories
       that do not fit as outliers (``outlier_rejector``);
    3. build the proximity graph of the parts, each edge weighted by the
       smallest principal angle between their motion subspaces (near 0 for
       linked parts, whose subspaces intersect) and by the gap between
       their affine hulls in noise units (near 0 when they share a point,
       :func:`~skchain.chain.hull_gap`);
    4. span it with minimum trees, one per object, refusing links above
       ``threshold`` (Algorithm 2 of [1]_ on the angle, or on the hull gap
       with ``threshold="auto"``);
    5. type every link (an **axis** shares two dimensions, a **joint** one)
       by whether the two parts' stacked trajectories keep the joint's
       extra direction above the noise
       (:func:`~skchain.chain.axis_statistic`), and locate it by
       intersecting the two parts' trajectory spaces.

    Read more in the :ref:`User Guide <chains>`.

    Parameters
    ----------
    n_clusters : int or "auto", default="auto"
        Number of parts, passed to the default segmenter; ``"auto"`` lets
        it choose (see
        :class:`~skchain.ArticulatedMotionClustering`). Pass the
        number when you know it: the choice is less reliable than the
        segmentation given the number (see the :ref:`User Guide
        <model_selection>`). Unused with a given segmenter (configure it
        instead).
    segmenter : estimator, "precomputed" or None, default=None
        A clusterer with ``fit`` and ``labels_``; cloned. ``None`` uses
        :class:`~skchain.ArticulatedMotionClustering` ``(n_clusters,
        random_state=random_state)``, built for linked parts; the paper's
        segmentation is ``LocalSubspaceClustering(n_clusters, rank="noise")``
        (the rank is estimated: linked parts' subspaces intersect, so their
        sum has fewer than 4 dimensions per part). ``"precomputed"`` reads
        the segmentation from the last column of ``X`` (the ``segment``
        column that :class:`~skchain.LocalSubspaceClustering` and
        :class:`~skchain.SubspaceRANSAC` append as Pipeline steps), -1
        marking outliers; see the :ref:`User Guide <pipelines>`.
    outlier_rejector : estimator, "passthrough" or None, default=None
        An estimator with ``fit(X, labels)`` and ``labels_`` (-1 for
        outliers); cloned. ``None`` uses
        ``SubspaceRANSAC(random_state=random_state)``, or nothing with
        ``segmenter="precomputed"`` (the column arrives with its outliers
        marked); ``"passthrough"`` keeps every trajectory. With gaps, a
        ``SubspaceRANSAC`` gets the trajectories with their ``NaN`` and the
        estimator's fill, and judges each on what was observed of it; any
        other rejector is fitted to the filled trajectories.
    threshold : float or "auto", default="auto"
        A float is the paper's rule: the trees span the smallest angles
        and a link's angle must stay below ``threshold`` (radians; the
        paper used 0.1), a scale the user has to know. ``"auto"`` needs
        none: the trees span the smallest hull gaps
        (:func:`~skchain.chain.hull_gap`, a ratio of energies free of the
        scene's scale and noise level) and a link's must stay below 30,
        which separates objects also at noise levels where the angles of
        unrelated parts fall among the links' (see :doc:`/benchmarks`).
    axis_cutoff : float, default=1.05
        A link is an axis when the singular value of its two parts' stacked
        trajectories that a joint would fill (the ``d_a + d_b - 1``-th) is
        below ``axis_cutoff`` times the noise's largest singular value
        (:func:`skchain.chain.axis_statistic`): noise alone keeps an axis's
        statistic near 1. Raise it to call more links axes.
    subspace_dim : int or "auto", default="auto"
        Dimension of each part's motion subspace: 4 for a rigid part under
        an affine camera, more for a non-rigid one. ``"auto"`` reads it from
        the part's final trajectories
        (:func:`~skchain.subspace.motion_dimension`: the Gavish-Donoho
        rank, at least 4, at most 10). It is decided here, not taken from
        the outlier rejector, so that the meta-estimator and the Pipeline
        (which has no rejector inside the chain step) agree; an int
        overrides both.
    fill_neighbors : int or sequence of int, default=16
        Only for trajectories with gaps (``NaN``): image neighbors whose
        local model gives the first fill of a gap
        (:func:`~skchain.missing.complete_locally`), which the segmentation
        runs on. With several values (``(16, 12, 24)``) the estimator fits
        once per value and keeps the fit whose parts meet most closely
        along their tree (the smallest mean hull gap along the minimum
        spanning tree, each capped at 30), so a fit with gaps costs one fit
        per value. Ignored without gaps.
    random_state : int, RandomState instance or None, default=None
        Passed to the default segmenter and outlier rejector.
    n_jobs : int, default=None
        Passed to the default segmenter (threads for its ensemble and its
        neighbor search). The result does not depend on it.

    Attributes
    ----------
    labels_ : ndarray of shape (n_samples,)
        Part of each trajectory, -1 for outliers. A track with gaps too
        short to segment (see :func:`~skchain.missing.read_gaps`) gets the
        part its observed frames fit, but takes no part in that part's
        subspace, radius or counts.
    segments_ : ndarray of shape (n_segments,)
        The part labels, ascending; rows and columns of ``proximity_``.
    proximity_ : ndarray of shape (n_segments, n_segments)
        Smallest principal angle between the parts' motion subspaces (the
        paper's Table 1), radians.
    second_proximity_ : ndarray of shape (n_segments, n_segments)
        Second smallest principal angle (the paper's Table 2).
    subspaces_ : list of ndarray of shape (n_features, dim_k)
        Orthonormal basis of each part's motion subspace, in centered image
        coordinates (see :func:`skchain.chain.center_image`).
    hull_gaps_ : ndarray of shape (n_segments, n_segments)
        :func:`~skchain.chain.hull_gap` between every pair of parts.
    graph_ : networkx.Graph
        The complete proximity graph: nodes are part labels (attributes
        ``n_trajectories``, ``dim``), edges carry ``angle``,
        ``second_angle`` and ``hull_gap``.
    chains_ : list of networkx.Graph
        One tree per articulated object, largest first. Nodes as in
        ``graph_``; each edge has ``angle``, ``second_angle``,
        ``hull_gap``, ``axis_statistic``, ``type`` (``"joint"`` or
        ``"axis"``), ``position`` (the joint's image trajectory, shape
        (n_frames, 2)) and, for an axis, ``axis_points`` (two points of the
        axis, shape (2, n_frames, 2)).
    split_on_ : {"angle", "hull_gap"}
        The edge attribute the trees span and ``threshold_`` applies to.
    threshold_ : float
        The splitting threshold used (30 hull-gap units for ``"auto"``).
    member_radii_ : ndarray of shape (n_segments,)
        Per part, the distance from its motion subspace (in the units of
        ``X``) within which a trajectory is one of its members: 2.5 times its
        trajectories' root-mean-square residual (corrected for the
        dimensions fitted), or the distance of the farthest of them if
        farther, so every trajectory of ``labels_`` lies within its part's
        radius. :meth:`predict` calls a trajectory beyond its nearest part's
        radius an outlier. Unlike the ``residual_thresholds_`` of
        :class:`~skchain.SubspaceRANSAC`, which decide which trajectories of
        a segment are inliers, the radii do not change ``labels_``.
    image_origin_ : ndarray of shape (2,)
        The image point moved to the origin before the chain stage.
    segmenter_, outlier_rejector_ : estimator or None
        The fitted steps (None when precomputed or passthrough).
    fill_neighbors_ : int or None
        The ``fill_neighbors`` value of the fit kept; None without gaps.
    observed_shares_ : ndarray of shape (n_segments,)
        Share of each part's entries (trajectory and frame) that were
        observed rather than filled in, 1 without gaps. Filled entries lie
        on the part's own fit and carry no noise, so the chain stage counts
        only this share of them as data (in the hull gaps and in the test
        of linked parts that move alike).
    n_features_in_ : int
        Number of columns of ``X`` seen during :meth:`fit` (``2 * n_frames``,
        plus the segment column with ``segmenter="precomputed"``).

    Notes
    -----
    **Joint or axis.** A joint's two parts span ``d_a + d_b - 1``
    dimensions together, an axis's one fewer, so the test is the stacked
    trajectories' ``(d_a + d_b - 1)``-th singular value against the
    largest the noise alone would give (the Marchenko-Pastur bulk edge,
    the noise level read from the parts' own residuals); with gaps, the
    same direction's energy on the observed entries against a simulated
    axis with the same gaps (:func:`~skchain.chain.axis_statistic`). The
    direction that tells them apart runs along the limb's thickness, so
    at high noise every link looks like an axis (:doc:`/benchmarks` gives
    the share of links typed right against noise).

    **Gaps.** With ``NaN`` in ``X``, gaps are filled from image
    neighbors for the segmentation, then each part's subspace is fitted
    to its observed entries only and refills them, the segmentation is
    redone, and the chain stage counts only observed entries as data; see
    the :ref:`User Guide <missing-data>`.

    **Centering.** The chain is computed in image coordinates whose origin
    is the centroid of all tracks; see :func:`skchain.chain.center_image`.

    References
    ----------
    .. [1] J. Yan and M. Pollefeys, "Automatic Kinematic Chain Building from
       Feature Trajectories of Articulated Objects", CVPR 2006.

    Examples
    --------
    >>> from skchain import KinematicChainEstimator
    >>> from skchain.datasets import make_articulated
    >>> scene = make_articulated("arm", noise=0.5, random_state=0)
    >>> model = KinematicChainEstimator(n_clusters=5, random_state=0).fit(scene.X)
    >>> len(model.chains_), model.chains_[0].number_of_edges()
    (1, 4)
    >>> sorted(t for _, _, t in model.chains_[0].edges(data="type"))
    ['axis', 'axis', 'joint', 'joint']
    """

    _parameter_constraints: dict = {
        "n_clusters": [Interval(Integral, 1, None, closed="left"), StrOptions({"auto"})],
        "segmenter": [HasMethods(["fit"]), StrOptions({"precomputed"}), None],
        "outlier_rejector": [HasMethods(["fit"]), StrOptions({"passthrough"}), None],
        "threshold": [Interval(Real, 0, None, closed="neither"), StrOptions({"auto"})],
        "axis_cutoff": [Interval(Real, 0, None, closed="neither")],
        "subspace_dim": [Interval(Integral, 1, None, closed="left"), StrOptions({"auto"})],
        "fill_neighbors": [Interval(Integral, 1, None, closed="left"), "array-like"],
        "random_state": ["random_state"],
        "n_jobs": [Integral, None],
    }

    def __init__(
        self,
        n_clusters="auto",
        *,
        segmenter=None,
        outlier_rejector=None,
        threshold="auto",
        axis_cutoff=1.05,
        subspace_dim="auto",
        fill_neighbors=16,
        random_state=None,
        n_jobs=None,
    ):
        self.n_clusters = n_clusters
        self.segmenter = segmenter
        self.outlier_rejector = outlier_rejector
        self.threshold = threshold
        self.axis_cutoff = axis_cutoff
        self.subspace_dim = subspace_dim
        self.fill_neighbors = fill_neighbors
        self.random_state = random_state
        self.n_jobs = n_jobs

    @_fit_context(prefer_skip_nested_validation=False)
    def fit(self, X, y=None):
        """Segment the trajectories, reject outliers and build the chains.

        Parameters
        ----------
        X : array-like of shape (n_trajectories, 2 * n_frames)
            Rows ``x_1, y_1, x_2, y_2, ...``; with
            ``segmenter="precomputed"``, followed by the segment column.
        y : Ignored
            Not used, present for API consistency (true labels go to
            :meth:`score`).

        Returns
        -------
        self : object
        """
        X, column = self._validate_trajectories(X)
        complete = bool(observed_frames(X).all())
        # Without gaps there is nothing to fill: one fit, whatever the fills.
        # With gaps, the first fill steers the segmentation, and at high
        # noise small changes of it change which tracks near a link go where:
        # one fit per value of fill_neighbors, and the one whose parts meet
        # most closely along their tree wins.
        fills = self._fill_candidates()[: 1 if complete else None]
        # A track tells parts apart when its observed coordinates outnumber
        # their dimension (a rigid part's with subspace_dim="auto").
        dim = min(RIGID_DIM if self.subspace_dim == "auto" else self.subspace_dim, X.shape[1])
        fill, result = fit_best(
            lambda n_neighbors: self._fit_fill(
                X, read_gaps(X, dim=dim, share=ARTICULATED_SHARE, n_neighbors=n_neighbors), column
            ),
            fills,
            cost=lambda fitted: tree_tightness(fitted.graph),
        )
        self._keep(result)
        self.fill_neighbors_ = None if complete else fill
        self._fit_densities(self._centered(X))
        return self

    def _fit_fill(self, X, gaps, column):
        """The whole fit for one fill of the gaps (``gaps``, :func:`read_gaps`), as a ``ChainFit``."""
        return fit_chain(
            X,
            gaps,
            column,
            segmenter=make_segmenter(self.segmenter, self.n_clusters, self.random_state, self.n_jobs),
            rejector=make_outlier_rejector(self.outlier_rejector, self.segmenter, self.random_state),
            subspace_dim=self.subspace_dim,
            threshold=self.threshold,
            axis_cutoff=self.axis_cutoff,
            no_parts_fix=(
                "label more trajectories in the segment column"
                if self.segmenter == "precomputed"
                else "ask for fewer parts (n_clusters)"
            ),
        )

    def _keep(self, result):
        """Set the fitted attributes from ``result``, a ``ChainFit``."""
        parts = list(result.parts.values())
        self.segmenter_, self.outlier_rejector_ = result.segmenter, result.outlier_rejector
        self.image_origin_ = result.image_origin
        self.labels_, self.segments_ = result.labels, result.segments
        self.observed_shares_ = np.array([part.observed_share for part in parts])
        self.subspaces_ = [part.basis for part in parts]
        self.member_radii_ = np.array([part.member_radius for part in parts])
        self.proximity_, self.second_proximity_ = result.proximity, result.second_proximity
        self.hull_gaps_, self.graph_ = result.hull_gaps, result.graph
        self.split_on_, self.threshold_ = result.split_on, result.threshold
        self.chains_ = result.chains

    def _fill_candidates(self):
        """``fill_neighbors`` as a tuple of ints, checked."""
        fills = self.fill_neighbors
        fills = (fills,) if isinstance(fills, Integral) else tuple(np.ravel(fills).tolist())
        if not fills or not all(isinstance(k, Integral) and k >= 1 for k in fills):
            raise ValueError(
                f"fill_neighbors must be a positive int or a non-empty sequence of them, "
                f"got {self.fill_neighbors!r}."
            )
        return tuple(int(k) for k in fills)

    def _validate_trajectories(self, X):
        """Validated trajectories and, with ``segmenter="precomputed"``, the segment column."""
        if self.segmenter == "precomputed":
            X, column = split_segment_column(validate_rows(self, X, min_samples=2))
            check_even_columns(
                X,
                what="X without its segment column (the last one)",
                hint=" Did a SubspaceRANSAC step read y rather than the segment "
                "column? Set its segments='column'.",
            )
            return X, column
        return validate_trajectories(self, X, allow_nan=True), None

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        # NaN marks unobserved frames (skchain.missing); infinities are refused.
        tags.input_tags.allow_nan = True
        return tags

    def _trajectories(self, X):
        """Validated, centered trajectories of ``X`` and its segment column, if any."""
        check_is_fitted(self)
        X = validate_rows(self, X, reset=False)
        given = None
        if self.segmenter == "precomputed":
            X, given = split_segment_column(X)
        return self._centered(X), given

    def _centered(self, X):
        """Trajectories relative to ``image_origin_``, the coordinates of ``subspaces_``."""
        return X - np.tile(self.image_origin_, X.shape[1] // 2)

    def predict(self, X):
        """Part of each trajectory: its nearest motion subspace, -1 if too far from all.

        A trajectory is an outlier (-1) when it lies farther from its
        nearest part's subspace than that part's ``member_radii_``.
        With ``segmenter="precomputed"`` the parts are read from the segment
        column of ``X``; parts the fit did not keep become -1.

        Parameters
        ----------
        X : array-like of shape (n_trajectories, 2 * n_frames)
            New trajectories over the same frames (and, with
            ``segmenter="precomputed"``, their segment column).

        Returns
        -------
        labels : ndarray of shape (n_trajectories,)
        """
        centered, given = self._trajectories(X)
        if given is not None:
            return np.where(np.isin(given, self.segments_), given, OUTLIER)
        distances = self._distances(centered)
        nearest, close = nearest_within(distances, np.nan_to_num(centered), self.member_radii_)
        return np.where(close, self.segments_[nearest], OUTLIER)

    def _distances(self, centered):
        """Distance of each trajectory to each part's subspace.

        A trajectory with gaps is measured on its observed frames and scaled
        to all of them (its root-mean-square residual per free coordinate
        times the free coordinates of a complete one), so that it compares
        with ``member_radii_``.
        """
        return gappy_distances(centered, self.subspaces_)

    def _score_rows(self, X):
        return self._trajectories(X)[0]

    def _subspace_labels(self):
        # labels_ are segment labels (segments_, ascending), which need not
        # run 0..n-1: small parts dropped, or precomputed segments.
        positions = np.full(self.labels_.shape, OUTLIER)
        kept = self.labels_ != OUTLIER
        positions[kept] = np.searchsorted(self.segments_, self.labels_[kept])
        return positions
