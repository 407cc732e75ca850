"""Fit once per candidate setting and keep the best fit."""

import warnings


def fit_best(fit_one, options, cost):
    """The option and fit of ``fit_one(option)`` with the lowest ``cost(fit)``.

    Each fit's warnings are held back and only the winner's are shown,
    each distinct one once (the steps of one fit, such as the chain's two
    segmentations with gaps, can give the same warning twice), so the
    caller sees the warnings of the fit it gets. A fit that raises shows
    its warnings before the error.

    Parameters
    ----------
    fit_one : callable
        Maps an option to a fit.
    options : sequence
        The candidate options, at least one; ties go to the first.
    cost : callable
        Maps a fit to a number, lower is better.

    Returns
    -------
    option : object
    fit : object
    """
    best = None
    for option in options:
        fit, caught = _holding_warnings(fit_one, option)
        score = cost(fit)
        if best is None or score < best[0]:
            best = (score, option, fit, caught)
    _, option, fit, caught = best
    _show_once(caught)
    return option, fit


def _holding_warnings(fit_one, option):
    """``fit_one(option)`` and the warnings it gave, held back (shown at once if it raises)."""
    caught = []
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            fit = fit_one(option)
    except Exception:
        _show_once(caught)
        raise
    return fit, caught


def _show_once(records):
    """Warn each distinct (category, message) of ``records`` once, in order."""
    shown = set()
    for record in records:
        key = (record.category, str(record.message))
        if key not in shown:
            shown.add(key)
            warnings.warn_explicit(record.message, record.category, record.filename, record.lineno)
