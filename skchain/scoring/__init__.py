"""Internal: the likelihood behind the estimators' unsupervised ``score``.

Each fitted estimator keeps its parts' densities (``fit_part_densities``);
``score(X)`` is the mean log-likelihood of the rows of ``X`` under them
(``mixture_log_likelihood``) less ``density_penalty``. None of it
is part of the public API.
"""

from ._likelihood import (
    PartDensities,
    density_penalty,
    fit_part_densities,
    mixture_log_likelihood,
    part_coefficients,
)
