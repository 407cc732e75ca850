"""scikit-learn's estimator checks over every public estimator."""

from sklearn.utils.estimator_checks import parametrize_with_checks

from skchain import LocalSubspaceClustering

# Checks that cannot apply, with the reason. Keep this list short and honest.
EXPECTED_FAILED_CHECKS = {
    "LocalSubspaceClustering": {},
}


def _expected_failed_checks(estimator):
    return EXPECTED_FAILED_CHECKS.get(type(estimator).__name__, {})


@parametrize_with_checks(
    [LocalSubspaceClustering(random_state=0)],
    expected_failed_checks=_expected_failed_checks,
)
def test_sklearn_compatible_estimator(estimator, check):
    check(estimator)
