"""A parameter sweep of the vessel FMU on Dask: steady autoregulation curves over the
named-vessel presets (or any grid of parameters), one task per point.

    .venv/bin/python examples/sweep.py                      # LocalCluster, 2 workers
    .venv/bin/python examples/sweep.py --workers 4 --out target/sweep
    .venv/bin/python examples/sweep.py --scheduler tcp://host:8786
    .venv/bin/python examples/sweep.py --bench              # throughput: 1 and 2 workers

Every task initialises one FMU instance at its point (the steady state for its inputs)
and reads its outputs. The FMU is sent to the workers once (scattered, broadcast) and
unzipped once per worker process, not once per point. A point the FMU refuses (a
parameter outside its range, an inlet pressure it cannot carry) is a row with its error
message; the sweep goes on. The table (CSV) is tidy: one row per point, sorted as the
grid; a progress bar shows the points done.
"""

import argparse
import hashlib
import pathlib
import sys
import tempfile
import zipfile

ROOT = pathlib.Path(__file__).resolve().parents[1]
FMU = ROOT / "target" / "fmu" / "SelfRegulatedVessel.fmu"
MMHG = 133.322  # Pa
OUTPUTS = ["q_in", "d_inner_mean", "xi5", "active_stress"]

# per worker process: FMU content hash -> (unzipped folder, model description)
_UNZIPPED = {}


def unzipped(fmu_bytes):
    """The FMU unzipped once per process (keyed by its content)."""
    from fmpy import read_model_description
    key = hashlib.sha256(fmu_bytes).hexdigest()
    if key not in _UNZIPPED:
        folder = pathlib.Path(tempfile.mkdtemp(prefix="srv-fmu-"))
        path = folder / "SelfRegulatedVessel.fmu"
        path.write_bytes(fmu_bytes)
        with zipfile.ZipFile(path) as z:
            z.extractall(folder / "unzipped")
        _UNZIPPED[key] = (str(folder / "unzipped"), read_model_description(str(path)))
    return _UNZIPPED[key]


def run_point(fmu_bytes, point):
    """One point: the steady state for `point` (a dict of parameter and input values, SI,
    Booleans as bool). Returns the point with the outputs, or with `error`."""
    from fmpy.fmi2 import FMU2Slave, defaultCallbacks, fmi2CallbackFunctions, \
        fmi2CallbackLoggerTYPE
    folder, md = unzipped(fmu_bytes)
    kind = {v.name: (v.valueReference, v.type) for v in md.modelVariables}
    row = dict(point)
    errors = []

    def logger(_env, _name, status, _category, message):
        if status >= 2:  # discard, error, fatal: the FMU's reason
            errors.append(message.decode("utf-8", "replace"))

    from ctypes import byref
    from fmpy.logging import addLoggerProxy
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(logger)
    callbacks.allocateMemory = defaultCallbacks.allocateMemory
    callbacks.freeMemory = defaultCallbacks.freeMemory
    # fmpy's native proxy formats the variadic message before it reaches Python
    addLoggerProxy(byref(callbacks))
    s = FMU2Slave(guid=md.guid, unzipDirectory=folder,
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="sweep")
    try:
        s.instantiate(callbacks=callbacks)
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        for name, value in point.items():
            if name not in kind:
                continue  # labels such as "preset"
            vr, typ = kind[name]
            if typ == "Boolean":
                s.setBoolean([vr], [bool(value)])
            elif typ == "Integer":
                s.setInteger([vr], [int(value)])
            else:
                s.setReal([vr], [float(value)])
        s.exitInitializationMode()
        values = s.getReal([kind[n][0] for n in OUTPUTS])
        row.update(dict(zip(OUTPUTS, values)))
        row["error"] = ""
        s.terminate()
    except Exception as e:  # an FMI call refused: fmpy raises with the status
        row.update({n: float("nan") for n in OUTPUTS})
        row["error"] = errors[-1] if errors else f"{type(e).__name__}: {e}"
    finally:
        s.freeInstance()
    return row


def autoregulation_grid(presets=("baseline", "second_group", "small_pial", "rabbit_basilar"),
                        pressures=range(20, 141, 20), dp_mmhg=0.1):
    """Points: each preset, myogenic and passive, at each inlet pressure (ΔP = dp_mmhg)."""
    from fmpy.ssp.ssd import read_ssv
    grid = []
    for name in presets:
        values = {p.name: float(p.value) for p in
                  read_ssv(str(ROOT / "presets" / f"{name}.ssv")).parameters}
        for active in (True, False):
            for p in pressures:
                grid.append({"preset": name, **values, "active": active,
                             "p_in": p * MMHG, "p_out": (p - dp_mmhg) * MMHG})
    return grid


def sweep(grid, client=None, fmu=FMU, progress=True):
    """The rows of `grid`, in its order: on the Dask `client` (one task per point), or
    sequentially in this process when client is None."""
    data = pathlib.Path(fmu).read_bytes()
    if client is None:
        return [run_point(data, p) for p in grid]
    from distributed import as_completed
    client.upload_file(__file__)  # the task's code, for workers that lack this folder
    remote = client.scatter(data, broadcast=True)
    import sweep as module  # the uploaded module's functions, pickled by reference
    futures = [client.submit(module.run_point, remote, p, pure=False) for p in grid]
    index = {f.key: i for i, f in enumerate(futures)}
    rows = [None] * len(grid)
    bar = _bar(len(grid)) if progress else None
    for f in as_completed(futures):
        rows[index[f.key]] = f.result()
        if bar:
            bar.update(1)
    if bar:
        bar.close()
    return rows


def _bar(total):
    try:
        from tqdm import tqdm
        return tqdm(total=total, unit="point", file=sys.stderr)
    except ImportError:
        class Count:
            def __init__(self):
                self.n = 0

            def update(self, k):
                self.n += k
                print(f"\r{self.n}/{total} points", end="", file=sys.stderr, flush=True)

            def close(self):
                print(file=sys.stderr)
        return Count()


def write(rows, out):
    import csv
    out.mkdir(parents=True, exist_ok=True)
    keys = ["preset", "active", "p_in", "p_out", *OUTPUTS, "error"]
    with open(out / "sweep.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(keys)
        for r in rows:
            w.writerow([r.get(k, "") for k in keys])
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    fig, ax = plt.subplots(figsize=(6, 4))
    presets = sorted({r["preset"] for r in rows})
    for i, name in enumerate(presets):
        for active, style in ((True, "o-"), (False, "s--")):
            pts = [r for r in rows if r["preset"] == name and r["active"] == active and not r["error"]]
            if pts:
                ax.plot([r["p_in"] / MMHG for r in pts], [r["d_inner_mean"] * 1e6 for r in pts],
                        style, color=f"C{i}", label=f"{name}{'' if active else ' (passive)'}")
    ax.set_xlabel("inlet pressure [mmHg]")
    ax.set_ylabel("inner diameter [µm]")
    ax.set_yscale("log")
    ax.set_title("Steady inner diameter, myogenic (solid) and passive (dashed)", fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "sweep.png", dpi=110)
    plt.close(fig)


def bench(repeat=3):
    """Prints the sweep's throughput (points per second) in this process and on local
    clusters of 1 and 2 workers, with the machine; the default grid `repeat` times. A
    benchmark that prints figures, not a timed test."""
    import os
    import platform
    import time
    from distributed import Client, LocalCluster
    grid = autoregulation_grid() * repeat
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, {platform.platform()}, "
          f"Python {platform.python_version()}; {len(grid)} points")
    t0 = time.perf_counter()
    sweep(grid, None, progress=False)
    took = time.perf_counter() - t0
    print(f"in this process: {len(grid) / took:.1f} points/s")
    for workers in (1, 2):
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, dashboard_address=None)
        with cluster, Client(cluster) as client:
            sweep(grid[:workers], client, progress=False)  # workers unzip the FMU
            t0 = time.perf_counter()
            sweep(grid, client, progress=False)
            took = time.perf_counter() - t0
        print(f"LocalCluster, {workers} worker(s): {len(grid) / took:.1f} points/s")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scheduler", help="address of a Dask scheduler (default: a LocalCluster)")
    ap.add_argument("--workers", type=int, default=2, help="workers of the LocalCluster")
    ap.add_argument("--out", type=pathlib.Path, default=ROOT / "target" / "sweep")
    ap.add_argument("--bench", action="store_true",
                    help="print the throughput in this process and with 1 and 2 workers")
    args = ap.parse_args(argv)
    if args.bench:
        return bench()
    from distributed import Client, LocalCluster
    if args.scheduler:
        client = Client(args.scheduler)
    else:
        client = Client(LocalCluster(n_workers=args.workers, threads_per_worker=1,
                                     dashboard_address=None))
    grid = autoregulation_grid()
    import time
    t0 = time.time()
    rows = sweep(grid, client)
    took = time.time() - t0
    client.close()
    write(rows, args.out)
    failed = sum(bool(r["error"]) for r in rows)
    print(f"{len(rows)} points in {took:.1f} s ({len(rows) / took:.1f} points/s), "
          f"{failed} refused; wrote {args.out / 'sweep.csv'}")


if __name__ == "__main__":
    main()
