"""Checks of input arrays (python-control's convention: rows are signals, columns are time)."""

from __future__ import annotations

from typing import Any

import numpy as np


def _float_array(name: str, v: Any) -> np.ndarray:
    try:
        a = np.ascontiguousarray(v, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise ValueError(f"{name}: not an array of numbers ({e})") from None
    return a


def as_time(t: Any) -> np.ndarray:
    """t as a contiguous float64 array of shape (N,)."""
    a = _float_array("t", t)
    if a.ndim != 1:
        raise ValueError(f"t: must have shape (N,), got shape {a.shape}")
    return a


def as_signal(v: Any, n: int, name: str) -> np.ndarray:
    """One signal of n samples: shape (N,) or (1, N) -> (N,)."""
    a = _float_array(name, v)
    if a.ndim == 2 and a.shape[0] == 1:
        a = a[0]
    if a.ndim != 1 or a.shape[0] != n:
        raise ValueError(f"{name}: must have shape ({n},) or (1, {n}) like t, got shape {a.shape}")
    return a


def as_signals(v: Any, rows: int, n: int, name: str) -> np.ndarray:
    """`rows` signals of n samples: shape (rows, N), C-contiguous float64."""
    a = _float_array(name, v)
    if a.shape != (rows, n):
        raise ValueError(
            f"{name}: must have shape ({rows}, {n}) (rows are signals, columns are time), "
            f"got shape {a.shape}"
        )
    return a
