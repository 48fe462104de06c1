"""drem.batch.estimate_files: many CSV files, each equal to a direct call; failures are records."""

import importlib.util

import numpy as np
import pytest

import drem
from conftest import write_csv


def make_files(tmp_path, count=8):
    paths = []
    for k in range(count):
        t = 1.0 + np.arange(1500) / 500.0
        y = (1.0 + 0.1 * k) * np.sin((1.5 + 0.1 * k) * t**2.5 + 0.2 * k)
        p = tmp_path / f"log{k}.csv"
        write_csv(p, {"t": t, "y": y})
        paths.append(p)
    return paths


def check_records(recs, paths, config, broken):
    assert [r.path for r in recs] == [str(p) for p in paths]
    for k, (r, p) in enumerate(zip(recs, paths)):
        if k in broken:
            assert not r.ok and r.result is None and broken[k] in r.error
            continue
        assert r.ok, r.error
        cols = drem.batch.read_csv(p, ["y"])
        direct = drem.chirp.estimate(cols["t"], cols["y"], config=config)
        for c in direct.columns:
            np.testing.assert_array_equal(r.result[c], direct[c])


def test_local_processes_each_file_equals_a_direct_call_and_a_bad_file_is_a_record(tmp_path):
    paths = make_files(tmp_path)
    paths[3].write_text(paths[3].read_text().replace("\n1.01", "\nnan", 1))
    paths.append(tmp_path / "missing.csv")
    (tmp_path / "c.toml").write_text("[signal]\nn = 2.5\n[estimator]\ngamma = 5.0\n")
    recs = drem.batch.estimate_files(paths, "chirp", tmp_path / "c.toml", max_workers=2)
    check_records(recs, paths, tmp_path / "c.toml",
                  {3: "not finite", 8: "No such file or directory"})


def test_unknown_model_and_option_are_value_errors(tmp_path):
    paths = make_files(tmp_path, 1)
    with pytest.raises(ValueError, match="unknown model 'chrip'"):
        drem.batch.estimate_files(paths, "chrip", {})
    (rec,) = drem.batch.estimate_files(paths, "chirp", {"signal": {"n": 2.5, "m": 1}})
    assert "unknown chirp config key 'signal.m'" in rec.error


@pytest.mark.filterwarnings("ignore::DeprecationWarning")
@pytest.mark.skipif(importlib.util.find_spec("distributed") is None,
                    reason="dask.distributed not installed (python3-distributed)")
def test_dask_local_cluster_two_workers(tmp_path):
    from distributed import Client, LocalCluster

    paths = make_files(tmp_path)
    paths[5].write_text("t,z\n1,2\n")
    config = {"signal": {"n": 2.5}}
    with LocalCluster(n_workers=2, threads_per_worker=1, host="127.0.0.1",
                      dashboard_address=None, processes=True) as cluster, Client(cluster) as client:
        recs = drem.batch.estimate_files(paths, "chirp", config, client=client)
    check_records(recs, paths, config, {5: "missing column(s) y"})
