"""Small vectorised helpers for compressed-sparse-row (CSR) arrays.

The explicit engine stores the game as three nested CSR levels (state ->
choices -> transitions). These helpers expand row ranges and build the
reverse (predecessor) index without a Python loop per row.

Set operations are sort-based on purpose: numpy 2.x's ``np.unique`` (and
``union1d``, built on it) hashes integer arrays, which on arrays of millions of
codes with many duplicates is far slower than ``np.sort`` plus a comparison
with the neighbour.
"""

from __future__ import annotations

import numpy as np


def concat_ranges(starts: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    """``concatenate([arange(s, s + n) for s, n in zip(starts, lengths)])``, vectorised."""
    lengths = np.asarray(lengths, dtype=np.int64)
    starts = np.asarray(starts, dtype=np.int64)
    total = int(lengths.sum())
    if total == 0:
        return np.empty(0, dtype=np.int64)
    offsets = np.cumsum(lengths) - lengths
    return np.repeat(starts - offsets, lengths) + np.arange(total, dtype=np.int64)


def segment_ids(starts: np.ndarray, total: int) -> np.ndarray:
    """For CSR row starts (length rows + 1), the row index of every entry (length ``total``)."""
    lengths = np.diff(starts)
    return np.repeat(np.arange(len(lengths), dtype=np.int32 if len(lengths) < 2**31 else np.int64),
                     lengths)


def index_dtype(n: int):
    """The smallest signed integer type that holds indices below ``n``."""
    return np.int32 if n < 2**31 - 1 else np.int64


def reverse_index(succ: np.ndarray, num_targets: int) -> tuple[np.ndarray, np.ndarray]:
    """Predecessor CSR: ``(starts, order)`` with ``order[starts[t]:starts[t+1]]`` the entries
    (positions in ``succ``) whose successor is ``t``."""
    order = np.argsort(succ, kind="stable").astype(index_dtype(len(succ)), copy=False)
    counts = np.bincount(succ, minlength=num_targets)
    starts = np.zeros(num_targets + 1, dtype=np.int64)
    np.cumsum(counts, out=starts[1:])
    return starts, order


def sorted_unique_first(values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``np.unique(values, return_index=True)`` for an already sorted array, in O(n)."""
    if not len(values):
        return values, np.empty(0, dtype=np.int64)
    first = np.flatnonzero(np.r_[True, values[1:] != values[:-1]])
    return values[first], first


def first_of_runs(sorted_values: np.ndarray) -> np.ndarray:
    """Mask of the first element of every run of equal values in a sorted array."""
    keep = np.empty(len(sorted_values), dtype=bool)
    if len(keep):
        keep[0] = True
        np.not_equal(sorted_values[1:], sorted_values[:-1], out=keep[1:])
    return keep


def unique_sorted(values: np.ndarray) -> np.ndarray:
    """The distinct values of ``values``, sorted (``np.unique`` without hashing)."""
    s = np.sort(values)
    return s[first_of_runs(s)]


def merge_sorted(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Union of two sorted arrays of distinct values that share no value, sorted."""
    return np.insert(a, np.searchsorted(a, b), b)
