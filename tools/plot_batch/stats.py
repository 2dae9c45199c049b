"""Statistics: Eq. 2, step-function timelines on a common grid, seeded bootstrap intervals.

Every bootstrap draws from a generator seeded by the statistic's label (CRC-32), so a rerun
on the same database gives the same intervals, whatever order the figures are drawn in.
"""
import warnings
import zlib

import numpy as np

BOOTSTRAP = 2000  # resamples per interval
LEVEL = 0.95

# Eq. 2's floors and ceiling, as safety/cost.hpp (CostWeights) has them.
CLEARANCE_FLOOR = 1e-3   # [m]
CLEARANCE_CEILING = 1e3  # [m]
AWARENESS_FLOOR = 1e-3   # [rad]


def rng(label):
    return np.random.default_rng(zlib.crc32(label.encode("utf-8")))


def g_score(clearance, awareness, reference, alpha):
    """Eq. 2, g(v, reference) = a1 v[1] / ref[1] + a2 ref[2] / v[2], with v = (weighted
    clearance, awareness deviation): larger is better. Arrays in, arrays out (NaN stays NaN)."""
    c = np.clip(np.asarray(clearance, dtype=float), CLEARANCE_FLOOR, CLEARANCE_CEILING)
    a = np.maximum(np.asarray(awareness, dtype=float), AWARENESS_FLOOR)
    rc = min(max(reference[0], CLEARANCE_FLOOR), CLEARANCE_CEILING)
    ra = max(reference[1], AWARENESS_FLOOR)
    return alpha[0] * c / rc + alpha[1] * ra / a


def hold(times, values, grid):
    """A step function sampled at `times` (ascending), read on `grid`: the last sample at or
    before each grid time holds; NaN before the first sample."""
    times = np.asarray(times, dtype=float)
    values = np.asarray(values, dtype=float)
    if len(times) == 0:
        return np.full(len(grid), np.nan)
    i = np.searchsorted(times, grid, side="right") - 1
    out = values[np.clip(i, 0, None)]
    return np.where(i >= 0, out, np.nan)


def mean_ci(x, label):
    """(mean, low, high) of the values, a percentile bootstrap interval; NaNs if empty."""
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    if len(x) == 0:
        return (np.nan, np.nan, np.nan)
    m = float(np.mean(x))
    if len(x) == 1:
        return (m, m, m)
    idx = rng(label).integers(0, len(x), size=(BOOTSTRAP, len(x)))
    means = x[idx].mean(axis=1)
    lo, hi = np.percentile(means, [50 * (1 - LEVEL), 50 * (1 + LEVEL)])
    return (m, float(lo), float(hi))


def _counts(n, label):
    return rng(label).multinomial(n, np.full(n, 1.0 / n), size=BOOTSTRAP).astype(float)


def _means(weights, m):
    """Per-column means of m (rows = runs, NaN = no value) under each row weighting."""
    valid = np.isfinite(m).astype(float)
    filled = np.where(np.isfinite(m), m, 0.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        return (weights @ filled) / (weights @ valid)


def _interval(samples):
    with warnings.catch_warnings():  # columns without any value give NaN, silently
        warnings.simplefilter("ignore", RuntimeWarning)
        lo, hi = np.nanpercentile(samples, [50 * (1 - LEVEL), 50 * (1 + LEVEL)], axis=0)
    return lo, hi


def timeline_mean(m, label):
    """Mean over runs (rows) at each grid time (columns) of the runs that have a value there,
    and its bootstrap interval (runs resampled)."""
    m = np.asarray(m, dtype=float)
    n = m.shape[0]
    ones = np.ones((1, n))
    mean = _means(ones, m)[0]
    if n < 2:
        return mean, mean.copy(), mean.copy()
    lo, hi = _interval(_means(_counts(n, label), m))
    return mean, lo, hi


def timeline_ratio(num, den, label):
    """Ratio of the means of two aligned run matrices (row i of both = the same sample and
    scenario), with a paired bootstrap interval (pairs resampled)."""
    n = num.shape[0]
    ones = np.ones((1, n))
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = (_means(ones, num) / _means(ones, den))[0]
        if n < 2:
            return ratio, ratio.copy(), ratio.copy()
        w = _counts(n, label)
        lo, hi = _interval(_means(w, num) / _means(w, den))
    return ratio, lo, hi


def rate_ci(flags, label):
    """Rate of true values per column of a boolean run matrix, with its bootstrap interval."""
    m = np.asarray(flags, dtype=float)
    return timeline_mean(m, label)


def fmt(v, digits=4):
    if v is None or not np.isfinite(v):
        return "–"
    return f"{v:.{digits}g}"
