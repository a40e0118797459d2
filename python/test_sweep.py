"""The Dask sweep (examples/sweep.py): on a LocalCluster with 2 workers it gives exactly
the rows of the same sweep run sequentially, in the grid's order; a point the FMU refuses
is a row with the FMU's reason and does not stop the sweep."""

import math
import pathlib
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "examples"))

import sweep  # noqa: E402

MMHG = sweep.MMHG


@pytest.fixture(scope="module")
def grid():
    g = sweep.autoregulation_grid(presets=("baseline", "small_pial"), pressures=(40, 80))
    g.insert(3, {"preset": "bad", "r_outer_lf": 1.0, "p_in": 60 * MMHG, "p_out": 59.9 * MMHG})
    return g


@pytest.fixture(scope="module")
def client():
    """A LocalCluster of 2 worker processes, shared by the tests (one scheduler per
    process: a second one in the same process finds its scratch folder gone)."""
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        with distributed.Client(cluster) as c:
            yield c


def test_two_workers_give_the_sequential_rows_and_report_refused_points(grid, client):
    sequential = sweep.sweep(grid, client=None)
    parallel = sweep.sweep(grid, client=client, progress=False)
    assert len(client.scheduler_info()["workers"]) == 2
    assert len(parallel) == len(grid)
    for s, p in zip(sequential, parallel):
        for key, value in s.items():
            if isinstance(value, float) and math.isnan(value):
                assert math.isnan(p[key]), key
            else:
                assert p[key] == value, (key, value, p[key])
    bad = parallel[3]
    assert "`r_outer_lf` = 1 must be in" in bad["error"], bad["error"]
    good = [r for r in parallel if not r["error"]]
    assert len(good) == len(grid) - 1
    # the physics: the myogenic vessel is narrower than the passive one at each point
    by = {(r["preset"], r["active"], round(r["p_in"] / MMHG)): r for r in good}
    for (name, active, p), r in by.items():
        if active:
            assert r["d_inner_mean"] < by[(name, False, p)]["d_inner_mean"]


NETWORK = ROOT / "target" / "fmu" / "bifurcation.fmu"
FLOWS = ["parent.q_in", "baseline.q_out", "small_pial.q_out"]


@pytest.fixture(scope="module")
def network_grid():
    """The bifurcation over its inlet and one outlet pressure, with one point beyond the
    inlet's range."""
    g = sweep.box_grid([("parent.p_inlet", 55 * MMHG, 65 * MMHG, 3),
                        ("baseline.p_outlet", 29 * MMHG, 31 * MMHG, 2)])
    g.append({"parent.p_inlet": 2000 * MMHG, "baseline.p_outlet": 30 * MMHG})
    return g


def conserved(row):
    """Relative difference of the inflow and the two outflows (a steady start, constant
    inputs: the network stays at its steady state)."""
    q_in, q_a, q_b = (row[k] for k in FLOWS)
    return abs(q_in - q_a - q_b) / abs(q_in)


def test_a_network_fmu_sweeps_on_a_cluster_as_in_one_process(network_grid, client):
    job = dict(fmu=NETWORK, outputs=FLOWS, stop_time=0.05, step=0.01)
    sequential = sweep.sweep(network_grid, client=None, **job)
    parallel = sweep.sweep(network_grid, client=client, progress=False, **job)
    for s, p in zip(sequential, parallel):
        assert s.keys() == p.keys()
        for key in s:
            assert s[key] == p[key] or (s[key] != s[key] and p[key] != p[key]), key
    *good, bad = parallel
    assert "`parent.p_inlet` = 266644 must be in" in bad["error"], bad["error"]
    assert all(not r["error"] for r in good), [r["error"] for r in good]
    for row in good:
        assert row["parent.q_in"] > 0 and conserved(row) < 1e-6, row


def test_a_separately_started_scheduler_runs_the_command_line_sweep(tmp_path):
    """`dask scheduler` and `dask worker` started as a user would, then the command line."""
    import csv
    import json
    import subprocess
    import time
    dask = pathlib.Path(sys.executable).parent / "dask"
    if not dask.is_file():
        pytest.skip("no dask command line in this environment")
    file = tmp_path / "scheduler.json"
    quiet = dict(stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    scheduler = subprocess.Popen([str(dask), "scheduler", "--scheduler-file", str(file),
                                  "--port", "0", "--no-dashboard"], **quiet)
    worker = None
    try:
        for _ in range(300):
            if file.is_file() and file.stat().st_size:
                break
            time.sleep(0.1)
        address = json.loads(file.read_text())["address"]
        worker = subprocess.Popen([str(dask), "worker", "--scheduler-file", str(file),
                                   "--nworkers", "1", "--nthreads", "1", "--no-dashboard",
                                   "--local-directory", str(tmp_path / "worker")],
                                  **quiet)
        out = tmp_path / "out"
        sweep.main(["--scheduler", address, "--fmu", str(NETWORK), "--out", str(out),
                    "--vary", f"parent.p_inlet={55 * MMHG}:{65 * MMHG}:3",
                    "--set", f"baseline.p_outlet={30 * MMHG}", "--outputs", ",".join(FLOWS)])
        rows = list(csv.DictReader(open(out / "sweep.csv")))
        assert [r["error"] for r in rows] == ["", "", ""]
        for r in rows:
            assert float(r["baseline.p_outlet"]) == 30 * MMHG
            assert conserved({k: float(r[k]) for k in FLOWS}) < 1e-6, r
    finally:
        for p in (worker, scheduler):
            if p is not None:
                p.terminate()
                p.wait(timeout=30)


def test_the_command_line_refuses_what_it_cannot_sweep(tmp_path):
    for argv, needle in [
        (["--vary", "x=1:2"], "need --fmu"),
        (["--fmu", str(tmp_path / "none.fmu"), "--vary", "x=1:2"], "no such FMU"),
        (["--fmu", str(NETWORK)], "at least one --vary"),
        (["--fmu", str(NETWORK), "--vary", "x=1"], "NAME=LO:HI"),
        (["--fmu", str(NETWORK), "--vary", "x=a:b"], "must be numbers"),
        (["--fmu", str(NETWORK), "--vary", "x=1:2", "--set", "y"], "NAME=VALUE"),
        (["--fmu", str(NETWORK), "--vary", "parent.p_inlt=1:2"],
         "did you mean parent.p_inlet"),
        (["--fmu", str(NETWORK), "--vary", "parent.p_inlet=1:2", "--outputs", "q"],
         "no Real variable called `q`"),
    ]:
        with pytest.raises(SystemExit, match=needle):
            sweep.main(argv)


def test_a_latin_hypercube_fills_the_box_the_same_every_run():
    vary = [("a", 0.0, 1.0, None), ("b", 10.0, 20.0, None)]
    g = sweep.box_grid(vary, samples=10, fixed={"c": 3.0})
    assert g == sweep.box_grid(vary, samples=10, fixed={"c": 3.0})
    assert len(g) == 10 and all(p["c"] == 3.0 for p in g)
    # one point in each tenth of each axis (the hypercube's definition)
    assert sorted(int(p["a"] * 10) for p in g) == list(range(10))
    assert sorted(int(p["b"] - 10.0) for p in g) == list(range(10))
