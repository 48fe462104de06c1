"""Results of a batch run: arrays named as the CLI's output columns."""

from __future__ import annotations

from typing import Any, Iterator

import numpy as np


class Result:
    """The estimates over a record, one array per output column of ``drem estimate MODEL``.

    ``res.t``, ``res.A``, ... (``res.columns`` lists them in the CLI's order); ``res["A"]``;
    ``res.to_dict()``; and, as in python-control, the result unpacks as a tuple of its arrays in
    column order: ``t, A, omega0, *rest = res``. ``res.options`` is the configuration used
    (keyword -> value, the options given; the rest are the C++ Config's defaults).
    """

    def __init__(self, model: str, columns: tuple[str, ...], arrays: dict[str, np.ndarray],
                 options: dict[str, Any]):
        self.model = model
        self.columns = tuple(columns)
        self._arrays = {c: arrays[c] for c in self.columns}
        self.options = dict(options)

    def __getattr__(self, name: str) -> np.ndarray:
        d = self.__dict__  # not self.x: unpickling calls this before __dict__ is filled
        if name in d.get("_arrays", {}):
            return d["_arrays"][name]
        if "columns" not in d:
            raise AttributeError(name)
        raise AttributeError(f"{d['model']} result has no column '{name}' (columns: "
                             + ", ".join(d["columns"]) + ")")

    def __getitem__(self, key: str | int) -> np.ndarray:
        if isinstance(key, int):
            return self._arrays[self.columns[key]]
        return self._arrays[key]

    def __iter__(self) -> Iterator[np.ndarray]:
        return iter(self._arrays[c] for c in self.columns)

    def __len__(self) -> int:
        return len(self.columns)

    def __dir__(self):
        return list(super().__dir__()) + list(self.columns)

    @property
    def samples(self) -> int:
        """Rows in the result."""
        return len(self._arrays[self.columns[0]])

    def to_dict(self) -> dict[str, np.ndarray]:
        """Column name -> array, in the CLI's column order."""
        return dict(self._arrays)

    def __repr__(self) -> str:
        return f"<drem.{self.model} result: {self.samples} rows, columns {', '.join(self.columns)}>"
