"""Fit a cerebral bed's generations by calibre (issue 27 §3): each generation's preset to
the in-vivo diameter changes of its size class, relative to MAP 100
(`data/fits/cerebral_bed_calibre.csv`, derived from `data/pial_calibre_responses.csv`;
docs/model-card-network.md §7m).

Each generation of a bed file (networks/cerebral_bed.yaml) is a segment between two
pressures, in the skull's ICP, reading the tissue PO2 and the arterial PCO2. Given those,
the vessel FMU with the segment's geometry, preset and signals is the bed FMU's segment:
its diameter is the bed's to the last digit (`python/test_calibrate_bed.py`), in 3 ms
instead of a bed start's second. So the fit runs through the vessel FMU on each
generation in situ, at the boundary conditions the bed FMU gives at each MAP of the data.
Those move when the generations change, and the bed's sizing moves with them (each
generation's load-free radius from its preset's diameter at 50 mmHg, the pial count and
the capillaries' resistance from the resting flow and its pressure split). So the fit
alternates with the sizing: fit in situ; write the generations' values
(`presets/beds/<name>.ssv`, `{label}.{parameter}`); size a new bed from them
(`examples/cerebral_bed_network.rs --generations`) and pack it
(`fmu-build --network`); read its boundary conditions and its own responses (the check
through the bed FMU); again, until the bed's responses move by less than `--tol`
percentage points.

    .venv/bin/python python/calibrate_bed.py [--rounds 4] [--name cerebral_bed_calibre]

Residuals are (model − data)/SD, with the data's spread or the derivation's (the CSV
states which). Parameters are fitted in log space within the FMU's ranges (SciPy's
`least_squares`, trust-region reflective).
"""

import argparse
import csv
import json
import os
import pathlib
import subprocess
import sys

import numpy as np
import yaml
from fmpy import read_model_description
from scipy.optimize import least_squares

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from calibrate import MMHG, PENALTY, ROOT, ModelError, SteadyVessel, write_ssv  # noqa: E402

DATA = ROOT / "data" / "fits" / "cerebral_bed_calibre.csv"
BED = ROOT / "networks" / "cerebral_bed.yaml"
BED_FMU = ROOT / "target" / "fmu" / "cerebral_bed.fmu"
GENERATOR = ROOT / "target" / "release" / "examples" / "cerebral_bed_network"
P_VC = 1.946  # mmHg: the whole-body loop's vena cava at rest, the bed file's start
P_CO2 = 40.0  # mmHg: the arterial PCO2 the bed's CO2 signal reads (the bed FMU's default)
# what each generation fits: the pSE stiffness scale sets its tone (docs/model-card-network.md
# §7m), the PKC drive's half-activation where along the pressure range it constricts; the
# pial generation's data are both at low pressure, so it fits its tone only
FITTED = {"pial": ["k_pse_bar"], "precortical": ["k_pse_bar", "chi2_k"],
          "penetrating": ["k_pse_bar", "chi2_k"]}
PATHWAYS = {"lc20": 0, "actin": 1}


def targets(path=DATA):
    """Rows of the fit data: generation, MAP and reference MAP [mmHg], change and SD
    [fraction]."""
    with open(path, newline="") as f:
        rows = [r for r in csv.DictReader(f) if r.get("generation")]
    if not rows:
        raise ValueError(f"{path}: no rows (columns generation, map_mmHg, reference_map_mmHg, change_percent, sd_percent)")
    return [{"generation": r["generation"], "map": float(r["map_mmHg"]), "ref": float(r["reference_map_mmHg"]),
             "change": float(r["change_percent"]) / 100, "sd": float(r["sd_percent"]) / 100,
             "dataset": r.get("dataset", "")} for r in rows]


class Segment:
    """One generation of a bed file as the vessel FMU: its geometry, preset and signals."""

    def __init__(self, segment, vessel):
        self.label, self.vessel = segment["label"], vessel
        values = {"length": float(segment["L"]), "r_outer_lf": float(segment["Rlf"]),
                  "n_elements": int(segment["M"])}
        values.update({k: float(v) for k, v in (segment.get("parameters") or {}).items()})
        met, co2 = segment.get("metabolic"), segment.get("co2")
        if met:
            values.update({"metabolic": True, "met_pathway": PATHWAYS[met["pathway"]],
                           "k_po2_met": float(met["K"]), "n_po2_met": float(met["n"]),
                           "gain_met": float(met["gain"]), "tau_met": float(met["tau"])})
        if co2:
            values.update({"co2": True, "co2_pathway": PATHWAYS[co2["pathway"]],
                           "k_co2": float(co2["K"]), "n_co2": float(co2["n"]), "gain_co2": float(co2["gain"])})
        self.values = values

    def diameter(self, changes, bc):
        """Mean inner diameter [µm] with `changes` to its parameters at the boundary
        conditions `bc` (p_in, p_out, ICP, tissue PO2 [mmHg])."""
        p_in, p_out, icp, po2 = bc
        self.vessel.initialise({**self.values, **changes, "active": True},
                               {"p_in": p_in * MMHG, "p_out": p_out * MMHG, "p_ext": icp * MMHG,
                                "p_o2_tissue": po2 * MMHG, "p_co2_arterial": P_CO2 * MMHG})
        return self.vessel._get(["d_inner_mean"])["d_inner_mean"] * 1e6


def bed_state(fmu, maps, labels, values=None):
    """The bed FMU's steady state at each MAP [mmHg] with its parameters `values`: each
    generation's boundary conditions (p_in, p_out, ICP, tissue PO2 [mmHg]) and mean inner
    diameter [µm]."""
    sys.path.insert(0, str(ROOT / "examples"))
    from cerebral_bed import BedFMU

    out = {}
    for m in maps:
        bed = BedFMU(fmu=fmu, values=values)
        bed.start({}, m, P_VC, True)
        names = [f"{g}.{k}" for g in labels for k in ("p_in", "p_out", "d_mean", "po2_tissue")] + ["icp"]
        o = dict(zip(names, bed.fmu.getReal([bed.vr[n] for n in names])))
        bed.close()
        icp = o["icp"] / MMHG
        out[m] = {g: ((o[f"{g}.p_in"] / MMHG, o[f"{g}.p_out"] / MMHG, icp, o[f"{g}.po2_tissue"] / MMHG),
                      o[f"{g}.d_mean"] * 1e6) for g in labels}
    return out


def changes_of(rows, diameter):
    """Each row's relative change from its reference MAP, `diameter(generation, MAP)`."""
    return np.array([diameter(r["generation"], r["map"]) / diameter(r["generation"], r["ref"]) - 1 for r in rows])


def fit_generation(segment, names, rows, state):
    """Least squares of one generation's `names` (log space) to its `rows` at the bed
    boundary conditions `state`; returns the fitted values and the residuals [SD]."""
    lo, hi = zip(*(segment.vessel.bounds(n) for n in names))
    x0 = np.log([min(max(segment.values.get(n, segment.vessel.default(n)), a * 1.0001), b / 1.0001)
                 for n, a, b in zip(names, lo, hi)])
    want = np.array([r["change"] for r in rows])
    sd = np.array([r["sd"] for r in rows])

    def residuals(x):
        changes = dict(zip(names, np.exp(x)))
        try:
            got = changes_of(rows, lambda g, m: segment.diameter(changes, state[m][g][0]))
        except ModelError:
            return np.full(len(rows), PENALTY)
        return (got - want) / sd

    sol = least_squares(residuals, x0, bounds=(np.log(lo), np.log(hi)), x_scale=1.0, diff_step=1e-4)
    return dict(zip(names, np.exp(sol.x))), sol.fun


def size_and_pack(name):
    """Size a bed with the generations of presets/beds/<name>.ssv and pack it; returns
    its network file and FMU."""
    out = ROOT / "networks" / "candidates" / f"{name}.yaml"
    out.parent.mkdir(exist_ok=True)
    if not GENERATOR.is_file():
        subprocess.run(["cargo", "build", "--release", "--example", "cerebral_bed_network"], cwd=ROOT, check=True)
    subprocess.run([str(GENERATOR), "--generations", f"beds/{name}", "--project", name, "--out", str(out)],
                   cwd=ROOT, check=True)
    # the Linux binary only, unless asked otherwise: the candidate is for this machine's check
    env = {**os.environ, "FMU_PLATFORMS": os.environ.get("FMU_PLATFORMS", "linux64")}
    subprocess.run(["cargo", "run", "--release", "-q", "-p", "fmu-build", "--", "--network", str(out)],
                   cwd=ROOT, check=True, stdout=subprocess.DEVNULL, env=env)
    return out, ROOT / "target" / "fmu" / f"{name}.fmu"


def calibrate_bed(name, rounds, tol, data=DATA, bed=BED, fmu=BED_FMU, log=print):
    rows = targets(data)
    maps = sorted({r["map"] for r in rows} | {r["ref"] for r in rows})
    vessel = SteadyVessel()
    report, fitted, previous = {"rounds": []}, {}, None
    for k in range(rounds + 1):  # each round's bed is evaluated, the last one's too
        segments = {s["label"]: Segment(s, vessel) for s in yaml.safe_load(bed.read_text())["network"]}
        for label, seg in segments.items():  # the bed file's values are the previous round's
            seg.values.update({n: v for (g, n), v in fitted.items() if g == label})
        state = bed_state(fmu, maps, list(segments))
        bed_changes = changes_of(rows, lambda g, m: state[m][g][1])
        log(f"round {k}: {bed.name}: the bed's changes " +
            ", ".join(f"{r['generation']}@{r['map']:g} {c:+.3f} ({r['change']:+.2f})" for r, c in zip(rows, bed_changes)))
        entry = {"bed": os.path.relpath(bed, ROOT), "bed_changes": bed_changes.tolist(),
                 "bed_residuals_sd": ((bed_changes - [r["change"] for r in rows]) / [r["sd"] for r in rows]).tolist()}
        report["rounds"].append(entry)
        if previous is not None and np.max(np.abs(bed_changes - previous)) < tol:
            log(f"converged: the bed's changes moved by under {tol:.3f}")
            report["converged"] = True
            break
        if k == rounds:
            log(f"not converged in {rounds} rounds: the bed's changes still move")
            report["converged"] = False
            break
        previous = bed_changes
        for label, names in FITTED.items():
            own = [r for r in rows if r["generation"] == label]
            values, res = fit_generation(segments[label], names, own, state)
            fitted.update({(label, n): v for n, v in values.items()})
            log(f"  {label}: " + ", ".join(f"{n} {v:.5g}" for n, v in values.items()) +
                "; residuals " + ", ".join(f"{x:+.2f}" for x in res) + " SD")
            entry.setdefault("fit", {})[label] = {"values": values, "residuals_sd": res.tolist()}
        ssv = ROOT / "presets" / "beds" / f"{name}.ssv"
        write_ssv(ssv, name, f"Each generation's values fitted by python/calibrate_bed.py to {data.name}",
                  {f"{g}.{n}": v for (g, n), v in fitted.items()}, read_model_description(str(fmu)))
        bed, fmu = size_and_pack(name)
    report["rows"] = rows
    report["fitted"] = {f"{g}.{n}": v for (g, n), v in fitted.items()}
    return report


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--data", type=pathlib.Path, default=DATA)
    ap.add_argument("--name", default="cerebral_bed_calibre")
    ap.add_argument("--rounds", type=int, default=4, help="fits and sizings at most (each sized bed is evaluated)")
    ap.add_argument("--tol", type=float, default=0.002, help="the bed's changes' convergence [fraction]")
    ap.add_argument("--bed", type=pathlib.Path, default=BED, help="the bed file to start from")
    ap.add_argument("--fmu", type=pathlib.Path, default=BED_FMU, help="its packed FMU")
    ap.add_argument("--out", type=pathlib.Path, default=ROOT / "target" / "calibration")
    a = ap.parse_args(argv)
    report = calibrate_bed(a.name, a.rounds, a.tol, a.data, a.bed.resolve(), a.fmu)
    a.out.mkdir(parents=True, exist_ok=True)
    (a.out / f"{a.name}_report.json").write_text(json.dumps(report, indent=1, default=float))


if __name__ == "__main__":
    main()
