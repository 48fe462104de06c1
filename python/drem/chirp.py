"""drem.chirp: A, omega0 and phi of y = A sin(omega0 t^n + phi), n known
([Korotina2020]; docs/references.md).

The C++ model ``dremlib::chirp`` (include/drem/models/chirp/, docs/chirp.md), reached as
``drem estimate chirp`` reaches it: the same options, the same output columns, the same numbers.

    res = drem.chirp.estimate(t, y, n=2.5, gamma=5.0)       # whole arrays, in C++, GIL released
    res.t, res.A, res.omega0, res.phi, res.settled, res.to_dict()

    est = drem.chirp.Estimator(n=2.5)                        # streaming
    e = est.update(t_k, y_k)                                 # e.A, e.omega0, e.phi, ...

Options: the keys of ``drem estimate chirp --help``, from the command's own key table (exported by
the extension as ``_drem.chirp.keys``), each keyword the last part of its key (``n`` for
``signal.n``, required; ``t0``, default the first sample's t; ``gamma``, one gain or three; ...);
the table, with the defaults (drem's, the paper preset's beside; docs/chirp.md), ends this
docstring.

``config=`` takes the TOML file ``drem estimate chirp --config`` reads (or a dict); keyword
arguments override it. Output columns: t, A, omega0, phi, theta1, theta2, theta3, delta,
settled (bool), w, anchor.
"""

from __future__ import annotations

from collections import namedtuple
from typing import Any

import numpy as np

from . import _drem
from ._options import Options, integer
from ._result import Result
from ._arrays import as_time, as_signal

__all__ = ["estimate", "Estimator", "Estimate", "columns", "options"]

columns: tuple[str, ...] = tuple(_drem.chirp.columns)

options = Options.from_table("chirp", _drem.chirp.keys, _drem.chirp.renamed, required=("n",))
__doc__ = f"{__doc__}\nOptions (keyword, config key, meaning):\n\n{options.doc()}\n"

#: One sample's estimate (Estimator.update): the output columns as fields.
Estimate = namedtuple("Estimate", columns)


def _resolve(config: Any, n: Any, kwargs: dict[str, Any]) -> dict[str, Any]:
    if n is not None:
        kwargs = {"n": n, **kwargs}
    return options.resolve(config, kwargs)


class Estimator:
    """Streaming estimator: ``Estimator(config=None, n=..., **options)``, then ``update(t, y)``.

    ``update`` takes one sample and returns an :data:`Estimate` (fields named as the output
    columns). A rejected sample (t or y not finite, t before t0, t not increasing) raises
    ValueError and leaves the state as it was. ``run(t, y)`` takes whole arrays (in C++) and
    continues from the current state; ``reset()`` starts over.
    """

    def __init__(self, config: Any = None, *, n: Any = None, **kwargs: Any):
        self.options = _resolve(config, n, kwargs)
        self._impl = _drem.chirp.Estimator(options.dotted(self.options))

    def update(self, t: float, y: float) -> Estimate:
        return Estimate(*self._impl.update(float(t), float(y)))

    def run(self, t: Any, y: Any, *, every: int = 1) -> Result:
        tt = as_time(t)
        yy = as_signal(y, len(tt), "y")
        every = integer("every", every)
        if every < 1:
            raise ValueError(f"every: must be >= 1, got {every}")
        arrays = self._impl.run(tt, yy, every)
        return Result("chirp", columns, arrays, self.options)

    def reset(self) -> None:
        self._impl.reset()

    @property
    def t0(self) -> float:
        """t0: given, or the first sample's t once it has come (1 until then)."""
        return self._impl.t0


def estimate(t: Any, y: Any, n: Any = None, *, config: Any = None, every: int = 1,
             **kwargs: Any) -> Result:
    """Estimates over whole arrays: ``estimate(t, y, n=2.5, **options)`` -> :class:`Result`.

    t: shape (N,), strictly increasing; y: shape (N,) or (1, N) (python-control: rows are
    signals, columns are time). The loop runs in C++ with the GIL released. ``every=k`` keeps
    rows 0, k, 2k, ... (the CLI's --every). ValueError for an unknown keyword (named), a bad shape,
    or a bad sample (the row is named: not finite, before t0, t not increasing).
    """
    return Estimator(config, n=n, **kwargs).run(t, y, every=every)
