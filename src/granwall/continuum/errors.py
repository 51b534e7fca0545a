"""Errors of quantities derived from a run's summary: jackknife replicates, or propagation.

A summary written with replicates holds ``"jackknife": {"n_batches": B, "<key>": [B values]}``:
the B leave-one-batch-out estimates of every statistic with an ``_err`` twin, all from the same
batches. For any function f of several keys its standard error is then

    err(f) = sqrt((B - 1)/B sum_i (f_i - mean_i f_i)^2),  f_i = f(key_i, ...),

which keeps the correlations between the keys (S and N, T and u_s are strongly correlated at a
wall). A summary without replicates (written before they were added) falls back to first-order
propagation of the ``_err`` values treated as independent, with central differences for the
derivatives; the result says which method it used (``error_method``), because the propagated
error of a ratio of correlated quantities is usually an overestimate.
"""
from __future__ import annotations

import math
from typing import Callable, Mapping

import numpy as np

__all__ = ["JACKKNIFE", "PROPAGATED", "value_and_error", "has_replicates"]

JACKKNIFE = "jackknife"
PROPAGATED = "propagated"


def has_replicates(summary: Mapping, keys) -> bool:
    """Whether the summary carries jackknife replicates for every key in ``keys``."""
    jack = summary.get("jackknife")
    return isinstance(jack, Mapping) and all(k in jack for k in keys)


def _as_float(v) -> float:
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def value_and_error(fn: Callable[[Mapping[str, float]], float], summary: Mapping,
                    keys) -> tuple[float, float, str]:
    """``f(summary)``, its standard error and the method (``"jackknife"`` or ``"propagated"``).

    Parameters
    ----------
    fn : callable
        Takes a mapping key -> float (only ``keys`` are read) and returns a float.
    summary : mapping
        A run's summary (flat keys, ``_err`` twins, optionally ``"jackknife"``).
    keys : sequence of str
        The statistics ``fn`` reads.
    """
    keys = tuple(keys)
    base = {k: _as_float(summary.get(k)) for k in keys}
    value = float(fn(base))
    if has_replicates(summary, keys):
        jack = summary["jackknife"]
        reps = np.array([[_as_float(x) for x in jack[k]] for k in keys])
        B = reps.shape[1]
        f = np.array([float(fn(dict(zip(keys, reps[:, i])))) for i in range(B)])
        if B < 2 or not np.all(np.isfinite(f)):
            return value, math.nan, JACKKNIFE
        return value, float(math.sqrt((B - 1) / B * np.sum((f - f.mean()) ** 2))), JACKKNIFE
    var = 0.0
    for k in keys:
        err = _as_float(summary.get(k + "_err"))
        if not math.isfinite(err) or err == 0.0:
            continue
        h = 1e-4 * err if err > 0 else 1e-8
        up, dn = dict(base), dict(base)
        up[k] += h
        dn[k] -= h
        d = (float(fn(up)) - float(fn(dn))) / (2.0 * h)
        var += (d * err) ** 2
    return value, math.sqrt(var), PROPAGATED
