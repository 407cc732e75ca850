"""Base classes: what skchain's estimators share beyond scikit-learn's ``BaseEstimator``."""

import numpy as np
from sklearn.base import TransformerMixin
from sklearn.exceptions import NotFittedError
from sklearn.utils.validation import check_is_fitted

from .metrics import segmentation_accuracy
from .scoring import density_penalty, fit_part_densities, mixture_log_likelihood
from .utils import feature_names_with_segment, with_segment_column


class FittedAttributesMixin:
    """Fitted attributes read before ``fit`` raise :class:`~sklearn.exceptions.NotFittedError`.

    Without it, ``model.chains_`` on an unfitted model is a bare
    ``AttributeError`` that does not say what to do. ``NotFittedError``
    subclasses ``AttributeError``, so ``hasattr(model, "chains_")`` and
    ``getattr(model, "chains_", None)`` keep working. Only public names
    ending in a single ``_`` (scikit-learn's fitted attributes) are
    concerned, and only while the estimator holds no fitted attribute at
    all: on a fitted model a missing one (``feature_names_in_`` after a fit
    on a plain array, a typo) stays a plain ``AttributeError``.

    Put it left of ``BaseEstimator``, as scikit-learn's mixins go.

    Examples
    --------
    >>> from skchain import KinematicChainEstimator
    >>> KinematicChainEstimator().chains_
    Traceback (most recent call last):
    ...
    sklearn.exceptions.NotFittedError: This KinematicChainEstimator instance is not fitted yet: \
chains_ is set by fit. Call fit(X) before reading it.
    >>> hasattr(KinematicChainEstimator(), "chains_")
    False
    """

    def __getattr__(self, name):
        # Only reached when ordinary lookup failed.
        if _is_fitted_name(name) and not _has_fitted_attributes(self):
            raise NotFittedError(
                f"This {type(self).__name__} instance is not fitted yet: {name} is "
                f"set by fit. Call fit(X) before reading it."
            )
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")


def _is_fitted_name(name):
    return name.endswith("_") and not name.startswith("_")


def _has_fitted_attributes(estimator):
    # As sklearn.utils.validation.check_is_fitted decides; vars() reads
    # __dict__ directly, so this never re-enters __getattr__.
    return any(_is_fitted_name(key) for key in vars(estimator))


class SubspaceScoreMixin:
    """``score`` from the fitted parts' densities (``skchain.scoring``).

    The estimator calls :meth:`_fit_densities` at the end of ``fit`` with
    the rows it was fitted on, in the coordinates of its ``subspaces_``
    (orthonormal bases), and gives ``_score_rows(X)``: the rows of new
    ``X`` in those coordinates. ``_subspace_offsets`` gives a point of each
    subspace when they are affine, ``_subspace_labels`` the rows' parts as
    positions in ``subspaces_`` when ``labels_`` are not.
    """

    def _subspace_offsets(self):
        return None

    def _subspace_labels(self):
        """``labels_`` as positions in ``subspaces_`` (-1 kept)."""
        return self.labels_

    def _fit_densities(self, rows):
        self._part_densities = fit_part_densities(
            rows, self._subspace_labels(), self.subspaces_, self._subspace_offsets()
        )

    def score(self, X, y=None):
        """How well the fitted model explains the rows of ``X``.

        - With ``y`` (true segment labels, -1 for outliers): the
          segmentation accuracy of :meth:`predict`,
          :func:`skchain.metrics.segmentation_accuracy`.
        - Without: the mean log-likelihood of the rows under the fitted
          parts. Each part is a Gaussian in its subspace with isotropic
          noise off it, weighted by its share of the rows, beside a broad
          background for outliers; each residual is divided by one plus
          the row's leverage on its part's fit, so that a part is judged
          as if its subspace were known, not by how well it was estimated
          (``skchain.scoring`` says why). Cross-validated, it
          prefers the number of parts that describes held-out rows best.

        Greater is better in both cases, as
        :class:`~sklearn.model_selection.GridSearchCV` expects.

        Parameters
        ----------
        X : array-like of shape (n_samples, n_features)
            Rows of the scene the model was fitted on (``NaN`` where
            unobserved).
        y : array-like of shape (n_samples,), default=None
            True segment labels.

        Returns
        -------
        score : float
        """
        if y is not None:
            return segmentation_accuracy(y, self.predict(X))
        check_is_fitted(self)
        densities = self._part_densities
        log_likelihood = mixture_log_likelihood(self._score_rows(X), densities)
        return float(np.mean(log_likelihood) - density_penalty(densities))


class SegmentColumnMixin(TransformerMixin):
    """A segmenter as a Pipeline step: ``transform`` appends each row's segment.

    A :class:`~sklearn.pipeline.Pipeline` passes only ``X`` from step to
    step, so the segmentation travels as a last column that the next step
    (:class:`~skchain.SubspaceRANSAC`,
    ``KinematicChainEstimator(segmenter="precomputed")``) reads. The
    estimator provides ``_validated(X)`` (the checked rows of a fitted
    model) and ``_nearest_segments(rows)`` (each row's segment).
    """

    def fit_transform(self, X, y=None):
        """Fit, then return ``X`` with ``labels_`` appended as its last column.

        The segment column of a Pipeline (see :meth:`transform`).

        Parameters
        ----------
        X : array-like of shape (n_samples, n_features)
        y : Ignored
            Not used, present for API consistency.

        Returns
        -------
        X_out : ndarray of shape (n_samples, n_features + 1)
            ``X``, then the segment of each row.
        """
        self.fit(X)
        return with_segment_column(self._validated(X), self.labels_)

    def transform(self, X):
        """``X`` with the segment of each row (:meth:`predict`) as a last column.

        This is how a segmentation travels down a
        :class:`~sklearn.pipeline.Pipeline`, which passes only ``X`` from
        step to step: the next step (a
        :class:`~skchain.SubspaceRANSAC`, a
        ``KinematicChainEstimator(segmenter="precomputed")``) reads the last
        column. :meth:`fit_transform` appends ``labels_`` instead, the
        training segmentation. Read more in the :ref:`User Guide <pipelines>`.

        Parameters
        ----------
        X : array-like of shape (n_samples, n_features)

        Returns
        -------
        X_out : ndarray of shape (n_samples, n_features + 1)
        """
        rows = self._validated(X)
        return with_segment_column(rows, self._nearest_segments(rows))

    def get_feature_names_out(self, input_features=None):
        """Names of the output columns: the input's, then ``"segment"``.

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
        return feature_names_with_segment(self, input_features, has_column=False)
