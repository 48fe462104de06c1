"""Shared fixtures of the Python tests (run by scripts/test with Debian's /usr/bin/python3).

DREM_EXE names the drem command the results are compared with (default: build/release/drem
under the repository root).
"""

import csv
import os
import pathlib
import subprocess

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def repo() -> pathlib.Path:
    return REPO


@pytest.fixture(scope="session")
def drem_exe() -> pathlib.Path:
    exe = pathlib.Path(os.environ.get("DREM_EXE", REPO / "build" / "release" / "drem"))
    if not exe.is_file():
        pytest.skip(f"drem command not found at {exe} (set DREM_EXE)")
    return exe


def write_csv(path, columns: dict) -> None:
    """Columns name -> 1-D array, numbers in repr (round-trip) form."""
    names = list(columns)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(names)
        for row in zip(*(columns[n] for n in names)):
            w.writerow([repr(float(x)) for x in row])


def read_csv(path) -> dict:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], np.array(rows[1:], dtype=float)
    return {name: data[:, j] for j, name in enumerate(header)}


def run_cli(exe, *args) -> None:
    p = subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True)
    assert p.returncode == 0, f"drem {' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}"
