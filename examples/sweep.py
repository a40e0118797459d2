"""A parameter sweep of any packed FMU on Dask, one task per point: by default the steady
autoregulation curves of the vessel FMU over the named-vessel presets; with --fmu, any FMU
of target/fmu (the Windkessel, the circulation, every network) over a grid or a Latin
hypercube of its parameters and inputs.

    .venv/bin/python examples/sweep.py                      # LocalCluster, 2 workers
    .venv/bin/python examples/sweep.py --workers 4 --out target/sweep
    .venv/bin/python examples/sweep.py --scheduler tcp://host:8786
    .venv/bin/python examples/sweep.py --bench              # throughput: 1 and 2 workers
    .venv/bin/python examples/sweep.py --fmu target/fmu/cerebral_bed.fmu \
        --vary p_arterial=8000:16000:5 --outputs cbf,icp --stop-time 1 --step 0.01
    .venv/bin/python examples/sweep.py --fmu target/fmu/circle_of_willis_autoregulated.fmu \
        --vary p_co2_arterial=4000:6700 --vary sympathetic=0:1 --samples 100 \
        --outputs L-MCA.pial.q_in,L-ACA-A2.penetrating.icp --stop-time 1 --step 0.01

Every task initialises one FMU instance at its point (the values set in initialization
mode: a network or the vessel starts at its steady state for them), simulates to
--stop-time in steps of --step if asked, and reads its outputs (--outputs, or every Real
output). The FMU is sent to the workers once (scattered, broadcast) and unzipped once per
worker process, not once per point. A point the FMU refuses (a parameter outside its
range, an inlet pressure it cannot carry, a step it discards) is a row with the FMU's
message; the sweep goes on, and the refused points are listed at the end. The table (CSV)
is tidy: one row per point, in the grid's order; a progress bar shows the points done.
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
        path = folder / "model.fmu"
        path.write_bytes(fmu_bytes)
        with zipfile.ZipFile(path) as z:
            z.extractall(folder / "unzipped")
        _UNZIPPED[key] = (str(folder / "unzipped"), read_model_description(str(path)))
    return _UNZIPPED[key]


def real_outputs(md):
    """Every Real output of a model description, in value-reference order."""
    return [v.name for v in md.modelVariables if v.causality == "output" and v.type == "Real"]


def run_point(fmu_bytes, point, outputs=OUTPUTS, stop_time=0.0, step=None):
    """One point: `point` (a dict of parameter and input values, SI, Booleans as bool;
    other keys, such as "preset", are labels) set in initialization mode, the FMU
    simulated to `stop_time` in steps of `step` (none if 0), and `outputs` read (None:
    every Real output). Returns the point with the outputs, or with `error`."""
    from fmpy.fmi2 import FMU2Slave, defaultCallbacks, fmi2CallbackFunctions, \
        fmi2CallbackLoggerTYPE
    folder, md = unzipped(fmu_bytes)
    kind = {v.name: (v.valueReference, v.type) for v in md.modelVariables}
    outputs = real_outputs(md) if outputs is None else list(outputs)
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
        missing = [n for n in outputs if n not in kind]
        if missing:
            raise KeyError(f"the FMU has no variable {', '.join(missing)}")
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
        if stop_time > 0:
            n = max(1, round(stop_time / step))
            for k in range(n):
                s.doStep(currentCommunicationPoint=k * step, communicationStepSize=step)
        values = s.getReal([kind[n][0] for n in outputs])
        row.update(dict(zip(outputs, values)))
        row["error"] = ""
        s.terminate()
    except Exception as e:  # an FMI call refused: fmpy raises with the status
        row.update({n: float("nan") for n in outputs})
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


def sweep(grid, client=None, fmu=FMU, progress=True, outputs=OUTPUTS, stop_time=0.0,
          step=None):
    """The rows of `grid`, in its order: on the Dask `client` (one task per point), or
    sequentially in this process when client is None (arguments as `run_point`'s)."""
    data = pathlib.Path(fmu).read_bytes()
    job = dict(outputs=outputs, stop_time=stop_time, step=step)
    if client is None:
        return [run_point(data, p, **job) for p in grid]
    from distributed import as_completed
    client.upload_file(__file__)  # the task's code, for workers that lack this folder
    remote = client.scatter(data, broadcast=True)
    import sweep as module  # the uploaded module's functions, pickled by reference
    futures = [client.submit(module.run_point, remote, p, pure=False, **job) for p in grid]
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


def parse_vary(texts):
    """--vary NAME=LO:HI[:N] → [(name, lo, hi, n or None)]."""
    out = []
    for t in texts:
        name, sep, spec = t.partition("=")
        parts = spec.split(":")
        if not sep or not name or len(parts) not in (2, 3):
            raise SystemExit(f"--vary {t!r}: expected NAME=LO:HI or NAME=LO:HI:N")
        try:
            lo, hi = float(parts[0]), float(parts[1])
            n = int(parts[2]) if len(parts) == 3 else None
        except ValueError:
            raise SystemExit(f"--vary {t!r}: LO and HI must be numbers, N an integer")
        out.append((name, lo, hi, n))
    return out


def box_grid(vary, samples=None, fixed=None, seed=1):
    """Points over the box of `vary` ([(name, lo, hi, n)]), each with the `fixed` values:
    the Cartesian grid of n values per name (n = 5 where not given), or with `samples`, a
    Latin hypercube of that many points (scipy.stats.qmc, seeded: the same points every
    run)."""
    import itertools
    import numpy as np
    fixed = dict(fixed or {})
    if samples:
        from scipy.stats import qmc
        unit = qmc.LatinHypercube(d=len(vary), seed=seed).random(samples)
        lo = np.array([v[1] for v in vary])
        hi = np.array([v[2] for v in vary])
        return [{**fixed, **{v[0]: float(x) for v, x in zip(vary, row)}}
                for row in lo + unit * (hi - lo)]
    axes = [np.linspace(lo, hi, n or 5) for _, lo, hi, n in vary]
    return [{**fixed, **{v[0]: float(x) for v, x in zip(vary, values)}}
            for values in itertools.product(*axes)]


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


def write_table(rows, path):
    """The rows as CSV at `path`: every key in the order first met, `error` last."""
    import csv
    keys = list(dict.fromkeys(k for r in rows for k in r if k != "error")) + ["error"]
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(keys)
        for r in rows:
            w.writerow([r.get(k, "") for k in keys])


def write(rows, out):
    """The autoregulation sweep's table and figure in `out`."""
    write_table(rows, out / "sweep.csv")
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


def check_names(fmu, settable, outputs):
    """Exits with the reason if the FMU lacks one of the names, or cannot set or read it,
    before any point runs."""
    import difflib
    from fmpy import read_model_description
    variables = {v.name: v for v in read_model_description(str(fmu)).modelVariables}
    wrong = []
    for name in settable:
        v = variables.get(name)
        if v is None or v.causality not in ("parameter", "input"):
            wrong.append((name, "parameter or input", [n for n, x in variables.items()
                                                        if x.causality in ("parameter", "input")]))
    for name in outputs:
        v = variables.get(name)
        if v is None or v.type != "Real":
            wrong.append((name, "Real variable", list(variables)))
    if wrong:
        lines = [f"{fmu.name} has no {what} called `{name}`"
                 + (f" (did you mean {', '.join(close)}?)"
                    if (close := difflib.get_close_matches(name, names, 3)) else "")
                 for name, what, names in wrong]
        raise SystemExit("\n".join(lines))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scheduler", help="address of a Dask scheduler (default: a LocalCluster)")
    ap.add_argument("--workers", type=int, default=2, help="workers of the LocalCluster")
    ap.add_argument("--out", type=pathlib.Path, default=ROOT / "target" / "sweep")
    ap.add_argument("--bench", action="store_true",
                    help="print the throughput in this process and with 1 and 2 workers")
    ap.add_argument("--fmu", type=pathlib.Path,
                    help="any packed FMU (default: the vessel, over the autoregulation grid)")
    ap.add_argument("--vary", action="append", default=[], metavar="NAME=LO:HI[:N]",
                    help="a parameter or input varied over [LO, HI] (SI), N values on a grid")
    ap.add_argument("--samples", type=int,
                    help="a Latin hypercube of this many points instead of the grid")
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                    help="a value every point sets")
    ap.add_argument("--outputs", help="comma-separated outputs (default: every Real output)")
    ap.add_argument("--stop-time", type=float, default=0.0,
                    help="simulate each point to this time [s] (default: its initial state)")
    ap.add_argument("--step", type=float, default=0.01, help="communication step [s]")
    args = ap.parse_args(argv)
    if args.bench:
        return bench()
    if args.fmu is None and (args.vary or args.samples or args.set):
        raise SystemExit("--vary, --samples and --set need --fmu")
    if args.fmu is not None and not args.fmu.is_file():
        raise SystemExit(f"{args.fmu}: no such FMU (cargo run --release -p fmu-build packs them)")
    if args.fmu is not None and not args.vary:
        raise SystemExit("--fmu needs at least one --vary NAME=LO:HI[:N]")
    if args.stop_time < 0 or args.step <= 0:
        raise SystemExit("--stop-time must be >= 0 and --step > 0")
    if args.fmu is None:
        fmu, grid, outputs = FMU, autoregulation_grid(), OUTPUTS
    else:
        fixed = {}
        for t in args.set:
            name, sep, value = t.partition("=")
            try:
                fixed[name] = float(value)
            except ValueError:
                raise SystemExit(f"--set {t!r}: expected NAME=VALUE (a number)")
            if not sep or not name:
                raise SystemExit(f"--set {t!r}: expected NAME=VALUE")
        fmu = args.fmu
        vary = parse_vary(args.vary)
        outputs = args.outputs.split(",") if args.outputs else None
        check_names(fmu, [v[0] for v in vary] + list(fixed), outputs or [])
        grid = box_grid(vary, args.samples, fixed)
    from distributed import Client, LocalCluster
    if args.scheduler:
        client = Client(args.scheduler)
    else:
        client = Client(LocalCluster(n_workers=args.workers, threads_per_worker=1,
                                     dashboard_address=None))
    import time
    t0 = time.time()
    rows = sweep(grid, client, fmu=fmu, outputs=outputs, stop_time=args.stop_time,
                 step=args.step)
    took = time.time() - t0
    client.close()
    if args.fmu is None:
        write(rows, args.out)
    else:
        write_table(rows, args.out / "sweep.csv")
    failed = [(i, r["error"]) for i, r in enumerate(rows) if r["error"]]
    for i, e in failed:
        print(f"point {i} refused: {e}", file=sys.stderr)
    print(f"{len(rows)} points in {took:.1f} s ({len(rows) / took:.1f} points/s), "
          f"{len(failed)} refused; wrote {args.out / 'sweep.csv'}")


if __name__ == "__main__":
    main()
