"""drem.timevarying: parameters a_k(t) of y' = sum_k a_k(t) f_k from known generators
([Dang2021]; docs/references.md).

The C++ model ``dremlib::timevarying`` (include/drem/models/timevarying/, docs/timevarying.md),
built by the adapter of ``drem estimate timevarying`` itself (src/cli/models/timevarying.cpp,
compiled into the extension): the same config, the same regressor expressions (muparser), the
same output columns, the same numbers.

    cfg = {"model": {"output": "y"},
           "parameter": [{"name": "a", "regressor": "y*abs(y)", "degree": 1},
                         {"name": "b", "regressor": "u", "degree": 1}],
           "estimator": {"preset": "paper"}}
    res = drem.timevarying.estimate(t, {"y": y, "u": u}, cfg)   # whole arrays, in C++, GIL released
    res.t, res.a, res.a_d1, res.b, res.b_d1, res.w, res.delta, res.converged

    est = drem.timevarying.Estimator(cfg)                       # streaming
    e = est.update(t_k, y=y_k, u=u_k)                           # e.a, e.b, e.converged

``config`` is the TOML file ``drem estimate timevarying --config`` reads (a path), or the same as
a dict (nested as in the file, [[parameter]] a list of dicts; dotted keys such as
``"estimator.gamma"`` work too). Keyword arguments override it: the [estimator] keys by name
(``gamma``, ``lambdas``, ``rho``, ``preset``, ``extension``, ``forgetting``, ``initial_error``,
``normalized``, ``normalization``, ``peak_decay``, ``prior``; ``theta0``, its deprecated name,
with a DeprecationWarning), ``output`` and ``held`` (the [model] keys), ``parameters`` (the list
of [[parameter]] tables), or any dotted key (``**{"parameter.0.degree": 2}``).

Signals (python-control's convention): a dict of named arrays, each of shape (N,) or (1, N) like
t; or one array of shape (len(names), N), rows in the order of ``Estimator(cfg).inputs``. The
signals are the output column and every column the regressors name (t is given separately).

Output columns: t, then for each parameter NAME, NAME_d1, ..., NAME_d(dim-1) (the parameter and
the derivatives its generator carries), then w, delta, converged, refined (bool), then NAME_sd
for each of those and noise_sd (docs/outputs.md).
"""

from __future__ import annotations

import os
from collections import namedtuple
from typing import Any, Mapping

import numpy as np

from . import _drem
from ._arrays import as_signal, as_time
from ._options import integer, keyword, last_part
from ._result import Result

__all__ = ["estimate", "Estimator", "KEYWORDS"]

#: Keyword arguments and the config keys they set: the command's [estimator] key table
#: (``_drem.timevarying.keys``, each keyword its key's last part), then the [model] keys and the
#: [[parameter]] list.
KEYWORDS: dict[str, str] = {
    **{keyword(key, alias): key for key, _type, _default, _help, alias in _drem.timevarying.keys},
    "output": "model.output",
    "held": "model.held",
    "parameters": "parameter",
}

#: Old keywords of renamed keys (``theta0``): they set the old key, which the command's reader
#: accepts with a DeprecationWarning naming the new one.
DEPRECATED_KEYWORDS: dict[str, str] = {
    last_part(old): old for old, _new in _drem.timevarying.renamed
}

_ALL_KEYWORDS: dict[str, str] = {**KEYWORDS, **DEPRECATED_KEYWORDS}


def _plain(v: Any) -> Any:
    """numpy scalars and arrays, tuples and mappings as plain Python values (TOML's types)."""
    if isinstance(v, np.ndarray):
        return _plain(v.tolist())
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, Mapping):
        return {str(k): _plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    return v


def _set(root: dict, dotted: str, value: Any) -> None:
    """root[dotted] = value, creating tables; a numeric part indexes a list (as --set does)."""
    parts = dotted.split(".")
    node: Any = root
    for i, p in enumerate(parts[:-1]):
        if isinstance(node, list):
            if not p.isdigit() or int(p) >= len(node):
                raise ValueError(f"config key '{dotted}': no element {p} in '{'.'.join(parts[:i])}'")
            node = node[int(p)]
            continue
        if not isinstance(node, dict):
            raise ValueError(f"config key '{dotted}': '{'.'.join(parts[:i])}' is not a table")
        nxt = node.get(p)
        if nxt is None:
            nxt = node[p] = {}
        node = nxt
    last = parts[-1]
    if isinstance(node, list):
        if not last.isdigit() or int(last) >= len(node):
            raise ValueError(f"config key '{dotted}': no element {last}")
        node[int(last)] = value
    elif isinstance(node, dict):
        node[last] = value
    else:
        raise ValueError(f"config key '{dotted}': '{'.'.join(parts[:-1])}' is not a table")


def _config(config: Any, kwargs: Mapping[str, Any]) -> Any:
    """A file path (when no keyword overrides it: the C++ reader then names FILE:LINE) or a dict."""
    for k in kwargs:
        if k not in _ALL_KEYWORDS and "." not in k:
            raise ValueError(f"unknown keyword argument '{k}' for timevarying (known: "
                             + ", ".join(KEYWORDS) + ", or a dotted config key)")
    if config is None:
        if not kwargs:
            raise ValueError("timevarying needs a config: a TOML file path or a dict with "
                             "[[parameter]] tables (name, regressor, generator, ...)")
        config = {}
    if isinstance(config, (str, os.PathLike)):
        if not kwargs:
            return os.fspath(config)
        import tomllib

        with open(config, "rb") as f:
            try:
                config = tomllib.load(f)
            except tomllib.TOMLDecodeError as e:
                raise ValueError(f"{os.fspath(config)}: {e}") from None
    if not isinstance(config, Mapping):
        raise TypeError(f"config must be a TOML file path or a dict, got {type(config).__name__}")
    root: dict = {}
    for k, v in _plain(config).items():  # dotted keys of a flat dict, in order
        _set(root, k, v) if "." in k else root.__setitem__(k, v)
    for k, v in kwargs.items():
        _set(root, _ALL_KEYWORDS.get(k, k), _plain(v))
    return root


class Estimator:
    """Streaming estimator: ``Estimator(config, **options)``, then ``update(t, **signals)``.

    ``update`` takes one sample (t and every signal of ``inputs`` by name) and returns a
    namedtuple whose fields are the output columns. A rejected sample (a value not finite, t not
    after the previous sample's, a regressor not finite) raises ValueError and leaves the state
    as it was; an unknown or missing signal raises ValueError naming it. ``run(t, signals)`` takes
    whole arrays (in C++) and continues from the current state; ``reset()`` starts over.
    """

    def __init__(self, config: Any = None, **kwargs: Any):
        cfg = _config(config, kwargs)
        self._impl = _drem.timevarying.Estimator(cfg)
        self.options = cfg if isinstance(cfg, dict) else {"config": cfg}
        #: The signals it needs besides t, in order: the output, then the regressors' columns.
        self.inputs: tuple[str, ...] = tuple(self._impl.inputs)
        #: Output columns: t, NAME, NAME_d1, ..., w, delta, converged, refined, NAME_sd, ...,
        #: noise_sd.
        self.columns: tuple[str, ...] = tuple(self._impl.columns)
        self.Estimate = namedtuple("Estimate", self.columns)

    def update(self, t: float, **signals: float):
        return self.Estimate(*self._impl.update(float(t), {k: float(v) for k, v in signals.items()}))

    def _signals(self, signals: Any, n: int) -> dict[str, np.ndarray]:
        if isinstance(signals, Mapping):
            known = set(self.inputs)
            for k in signals:
                if k not in known:
                    raise ValueError(f"unknown signal '{k}' (this model's signals: "
                                     + ", ".join(self.inputs) + ")")
            for k in self.inputs:
                if k not in signals:
                    raise ValueError(f"missing signal '{k}' (this model's signals: "
                                     + ", ".join(self.inputs) + ")")
            return {k: as_signal(signals[k], n, k) for k in self.inputs}
        a = np.asarray(signals, dtype=float)
        rows = len(self.inputs)
        if a.ndim == 1 and rows == 1:
            a = a[None, :]
        if a.shape != (rows, n):
            raise ValueError(f"signals: must have shape ({rows}, {n}) (rows "
                             + ", ".join(self.inputs) + "; columns are time), got shape "
                             + str(a.shape))
        return {k: np.ascontiguousarray(a[j]) for j, k in enumerate(self.inputs)}

    def run(self, t: Any, signals: Any, *, every: int = 1) -> Result:
        tt = as_time(t)
        every = integer("every", every)
        if every < 1:
            raise ValueError(f"every: must be >= 1, got {every}")
        arrays = self._impl.run(tt, self._signals(signals, len(tt)), every)
        return Result("timevarying", self.columns, arrays, self.options)

    def reset(self) -> None:
        self._impl.reset()


def estimate(t: Any, signals: Any, config: Any = None, *, every: int = 1, **kwargs: Any) -> Result:
    """Estimates over whole arrays: ``estimate(t, {"y": y, "u": u}, config)`` -> :class:`Result`.

    t: shape (N,), strictly increasing; signals: a dict of arrays of shape (N,) or (1, N), or one
    array (len(inputs), N). The loop runs in C++ with the GIL released. ``every=k`` keeps rows
    0, k, 2k, ... (the CLI's --every). ValueError for an unknown keyword (named), a bad config
    key (the CLI's message), a missing or unknown signal, a bad shape, or a bad sample (its row).
    """
    return Estimator(config, **kwargs).run(t, signals, every=every)
