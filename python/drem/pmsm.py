"""drem.pmsm: online identification of a PMSM ([Pyrkin2023]; docs/references.md):
R, L, lambda_m, j, f, tau_L (a salient motor's R, Ld, Lq, lambda_m, j, f, tau_L).

The C++ model ``dremlib::pmsm`` (include/drem/models/pmsm/, docs/pmsm.md), reached as
``drem estimate pmsm`` reaches it: the same options, the same output columns, the same numbers.

    res = drem.pmsm.estimate(t, theta, i, u, pole_pairs=4)   # i, u: shape (2, N) (alpha, beta)
    res.R, res.L, res.lambda_m, res.j, res.f, res.tau_L, res.stage1_converged, res.to_dict()

    est = drem.pmsm.Estimator(pole_pairs=4)                  # streaming
    e = est.update(t_k, theta_k, i_alpha, i_beta, u_alpha, u_beta)

theta is the mechanical angle [rad] (wrapped or not); u is the voltage applied from this sample
to the next. Options: the CLI's keys (``drem estimate pmsm --help``; the table ``_drem.pmsm.keys``
the extension exports from the command's library) with the dots made underscores, except
``pole_pairs`` for ``motor.pole_pairs`` and ``salient`` for ``motor.salient``: ``preset`` ("default" or "paper"), ``pole_pairs``
(required), ``stage1_alphas``, ``stage1_gamma``, ``stage2_betas``, ``stage2_start`` (a number [s]
or "auto"), ... (the table, with the defaults, ends this docstring). Dotted keys are accepted too
(``**{"stage1.gamma": 100}``), and ``config=`` takes the CLI's TOML file. Output columns: t, R, L,
lambda_m, j, f, tau_L, stage1_w, stage2_w, stage1_converged, stage2_converged (bool); with
``stage2_friction="coulomb"`` f_c after f (``"asymmetric"``: f_pos, f_neg, f_c in f's place) and
NAME_identified (bool) for stage 2's parameters at the end (``Estimator.columns``). With
``salient=True``: Ld, Lq in L's place and NAME_identified for every parameter.
"""

from __future__ import annotations

from collections import namedtuple
from typing import Any

from . import _drem
from ._arrays import as_signal, as_signals, as_time
from ._options import Options, integer
from ._result import Result

__all__ = ["estimate", "Estimator", "Estimate", "columns", "options"]

columns: tuple[str, ...] = tuple(_drem.pmsm.columns)

options = Options.from_table("pmsm", _drem.pmsm.keys, _drem.pmsm.renamed,
                             required=("pole_pairs",))
__doc__ = f"{__doc__}\nOptions (keyword, config key, meaning):\n\n{options.doc()}\n"

#: One sample's estimate (Estimator.update): the output columns as fields.
Estimate = namedtuple("Estimate", columns)


def _resolve(config: Any, pole_pairs: Any, kwargs: dict[str, Any]) -> dict[str, Any]:
    if pole_pairs is not None:
        kwargs = {"pole_pairs": pole_pairs, **kwargs}
    return options.resolve(config, kwargs)


class Estimator:
    """Streaming estimator: ``Estimator(config=None, pole_pairs=..., **options)``.

    ``update(t, theta, i_alpha, i_beta, u_alpha, u_beta)`` -> :data:`Estimate`; a rejected sample
    (not finite, t not increasing) raises ValueError and leaves the state. ``run(t, theta, i, u)``
    takes whole arrays in C++ and continues from the current state; ``reset()`` starts over.
    """

    def __init__(self, config: Any = None, *, pole_pairs: Any = None, **kwargs: Any):
        self.options = _resolve(config, pole_pairs, kwargs)
        self._impl = _drem.pmsm.Estimator(options.dotted(self.options))

    @property
    def columns(self) -> tuple[str, ...]:
        """This estimator's output columns (:data:`columns` unless stage2.friction is set)."""
        return tuple(self._impl.columns)

    def update(self, t: float, theta: float, i_alpha: float, i_beta: float, u_alpha: float,
               u_beta: float) -> Any:
        row = self._impl.update(float(t), float(theta), float(i_alpha), float(i_beta),
                                float(u_alpha), float(u_beta))
        if len(row) == len(columns):
            return Estimate(*row)
        return namedtuple("Estimate", self.columns)(*row)

    def run(self, t: Any, theta: Any, i: Any, u: Any, *, every: int = 1) -> Result:
        tt = as_time(t)
        n = len(tt)
        every = integer("every", every)
        if every < 1:
            raise ValueError(f"every: must be >= 1, got {every}")
        arrays = self._impl.run(tt, as_signal(theta, n, "theta"), as_signals(i, 2, n, "i"),
                                as_signals(u, 2, n, "u"), every)
        return Result("pmsm", self.columns, arrays, self.options)

    def reset(self) -> None:
        self._impl.reset()


def estimate(t: Any, theta: Any, i: Any, u: Any, pole_pairs: Any = None, *, config: Any = None,
             every: int = 1, **kwargs: Any) -> Result:
    """Estimates over whole arrays: ``estimate(t, theta, i, u, pole_pairs=4, **options)``.

    t, theta: shape (N,); i, u: shape (2, N), rows alpha and beta (python-control: rows are
    signals, columns are time). In C++ with the GIL released; ``every=k`` keeps rows 0, k, ...
    ValueError for an unknown keyword (named), a bad shape, or a bad sample (row named).
    """
    return Estimator(config, pole_pairs=pole_pairs, **kwargs).run(t, theta, i, u, every=every)
