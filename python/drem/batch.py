"""drem.batch: estimates over many CSV files, on local processes or a dask.distributed cluster.

    recs = drem.batch.estimate_files(paths, "chirp", {"signal": {"n": 2.5}})
    for r in recs:                      # one record per path, in the order given
        r.path, r.ok, r.result, r.error

Each file is a CSV as ``drem estimate MODEL --input`` reads it (a header; column t and the model's
input columns by name; for "timevarying" the columns its config names); ``config`` is the CLI's TOML file path or the same as a dict. A file that
fails (cannot be read, a missing column, a bad row, a bad option) yields a record with ``error``
set; the other files' results are never lost. ``client=None`` runs on local processes
(concurrent.futures, ``max_workers``); a ``dask.distributed.Client`` runs the files on its
cluster (``client.submit`` per file).
"""

from __future__ import annotations

import concurrent.futures
import csv
import os
from dataclasses import dataclass
from typing import Any, Iterable, Optional

import numpy as np

from ._result import Result

#: Input columns of each model (besides t), as the CLI names them.
INPUTS = {
    "chirp": ("y",),
    "pmsm": ("theta", "i_alpha", "i_beta", "u_alpha", "u_beta"),
    "timevarying": None,  # the config's: the output column and the regressors' columns
}


@dataclass
class FileResult:
    """The outcome for one file: ``result`` when it worked, else ``error`` (a message)."""

    path: str
    result: Optional[Result] = None
    error: Optional[str] = None

    @property
    def ok(self) -> bool:
        return self.error is None


def read_csv(path: str | os.PathLike, columns: Iterable[str]) -> dict[str, np.ndarray]:
    """The named columns of a CSV file with a header, as float64 arrays."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        try:
            header = [h.strip() for h in next(reader)]
        except StopIteration:
            raise ValueError(f"{os.fspath(path)}: empty file") from None
        rows = list(reader)
    want = ["t", *columns]
    missing = [c for c in want if c not in header]
    if missing:
        raise ValueError(f"{os.fspath(path)}: missing column(s) {', '.join(missing)}")
    idx = [header.index(c) for c in want]
    try:
        data = np.array([[float(r[j]) for j in idx] for r in rows], dtype=float).reshape(-1, len(idx))
    except (ValueError, IndexError) as e:
        raise ValueError(f"{os.fspath(path)}: bad row ({e})") from None
    return {c: data[:, k] for k, c in enumerate(want)}


def estimate_file(path: str | os.PathLike, model: str, config: Any = None) -> Result:
    """One file, in this process: the model's batch estimate over its columns."""
    if model not in INPUTS:
        raise ValueError(f"unknown model '{model}' (known: {', '.join(INPUTS)})")
    import drem

    if model == "timevarying":
        est = drem.timevarying.Estimator(config)
        cols = read_csv(path, est.inputs)
        return est.run(cols["t"], {k: cols[k] for k in est.inputs})
    cols = read_csv(path, INPUTS[model])
    if model == "chirp":
        return drem.chirp.estimate(cols["t"], cols["y"], config=config)
    i = np.vstack([cols["i_alpha"], cols["i_beta"]])
    u = np.vstack([cols["u_alpha"], cols["u_beta"]])
    return drem.pmsm.estimate(cols["t"], cols["theta"], i, u, config=config)


def _record(path: str, model: str, config: Any) -> FileResult:
    try:
        return FileResult(path, result=estimate_file(path, model, config))
    except Exception as e:  # the record carries it; the other files go on
        return FileResult(path, error=f"{type(e).__name__}: {e}")


def estimate_files(paths: Iterable[str | os.PathLike], model: str, config: Any = None,
                   client: Any = None, max_workers: Optional[int] = None) -> list[FileResult]:
    """Estimates every file; one :class:`FileResult` per path, in order."""
    paths = [os.fspath(p) for p in paths]
    if model not in INPUTS:
        raise ValueError(f"unknown model '{model}' (known: {', '.join(INPUTS)})")
    if isinstance(config, (str, os.PathLike)):  # read once here: workers may not see the file
        from ._options import read_config

        config = read_config(config)
    if client is not None:
        futures = [client.submit(_record, p, model, config, pure=False) for p in paths]
        out = []
        for p, fut in zip(paths, futures):
            try:
                out.append(fut.result())
            except Exception as e:  # a worker lost: this file only
                out.append(FileResult(p, error=f"{type(e).__name__}: {e}"))
        return out
    with concurrent.futures.ProcessPoolExecutor(max_workers=max_workers) as pool:
        futures = [pool.submit(_record, p, model, config) for p in paths]
        out = []
        for p, fut in zip(paths, futures):
            try:
                out.append(fut.result())
            except Exception as e:  # e.g. a worker process died
                out.append(FileResult(p, error=f"{type(e).__name__}: {e}"))
        return out
