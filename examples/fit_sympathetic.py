"""Fit the sympathetic signal's gains to the cat pial arteries' constriction, through the
cerebral bed FMU's interface (issue 27 §4; docs/model-card-network.md §7i).

The data (data/pial_calibre_responses.csv, `cat_sympathetic_pial`: 13 cats, closed
window, cervical sympathetic stimulation, mean ± SE): arteries over 150 um constricted
13.1 ± 1.4 %, arteries of 150 um and under 7.3 ± 0.8 %. The bed's pial generation (200
um) takes the first, its precortical arterioles (60 um, on the surface too) the second;
its penetrating arterioles have no signal: parenchymal arterioles lack the perivascular
nerves of the superior cervical ganglion, which stop at the brain's surface (a choice
stated in the model card). The stimulation's activity is `sympathetic` = 1.

Each value is the bed FMU's steady state at the whole-body loop's rest (its file's start:
MAP 92.18 mmHg, vena cava 1.95 mmHg), every mechanism on, with `sympathetic` = 1 against
0: the relative change of each generation's mean inner diameter. Two gains, two data:
a root of both at once (scipy.optimize.least_squares within the gains' range, which
reports the residual where a datum is out of reach).

Then the checks, not fitted (data/sympathetic_cerebral.csv): the CBF change the same
activity gives at rest (Heistad et al. 1978, cats: -3 ± 3 %, not significant) and in
acute severe hypertension (-29 ± 7 %), and the fall of pressure at the pial arteries'
outlet (Baumbach & Heistad 1983: stimulation lowered the pial artery pressure, CBF
unchanged).

    .venv/bin/python examples/fit_sympathetic.py [--write]   # --write: presets/signals/sympathetic_cat.ssv
"""

import csv
import pathlib
import sys

import numpy as np
from scipy.optimize import least_squares

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from cerebral_bed import MMHG, ROOT, BedFMU, write_bed_set  # noqa: E402

DATA = ROOT / "data" / "pial_calibre_responses.csv"
CHECKS = ROOT / "data" / "sympathetic_cerebral.csv"
# the innervated generations and the size class of the data each takes
INNERVATED = {"pial": "> 150 um", "precortical": "<= 150 um"}
GAIN_RANGE = (0.0, 0.999)
# the bed file's start (networks/cerebral_bed.yaml, the whole-body loop's rest) [mmHg]
P_AO, P_VC = 92.177, 1.946
# Heistad et al. 1978's "acute severe hypertension": its MAP is not in the stored
# abstract; 160 mmHg, the top of the range the validation sweeps, is a choice
P_HIGH = 160.0


def targets():
    """Each innervated generation's diameter change at sympathetic = 1 [fraction]."""
    with open(DATA) as f:
        rows = [r for r in csv.DictReader(f)
                if r["dataset"] == "cat_sympathetic_pial" and r["vessel"] == "pial arteries"]
    by_size = {r["size_class"]: float(r["diameter_change_percent"]) / 100.0 for r in rows}
    return {g: by_size[size] for g, size in INNERVATED.items()}


def steady(gains, activity, p_ao=P_AO):
    """The bed's steady state at `p_ao` [mmHg] with `gains` and sympathetic `activity`:
    each generation's mean inner diameter [um] and pressure at its outlet [mmHg], CBF [mL/s]."""
    values = {f"{g}.gain_sympathetic": float(x) for g, x in gains.items()}
    bed = BedFMU(values={**values, "sympathetic": float(activity)})
    bed.start({}, p_ao, P_VC, True)
    d, p = bed.sample()
    q = bed.flows()["in"]
    bed.close()
    return d, p, q


def changes(gains, p_ao=P_AO):
    """Relative changes of the diameters, the pressures and CBF from sympathetic 0 to 1."""
    d0, p0, q0 = steady(gains, 0.0, p_ao)
    d1, p1, q1 = steady(gains, 1.0, p_ao)
    return (np.array(d1) / np.array(d0) - 1.0, np.array(p1) - np.array(p0), q1 / q0 - 1.0)


def fit():
    want = targets()
    names = list(INNERVATED)
    index = {g: BedFMU.GENERATIONS.index(g) for g in names}

    def residual(x):
        dd, _, _ = changes(dict(zip(names, x)))
        return [dd[index[g]] - want[g] for g in names]

    sol = least_squares(residual, x0=[0.3, 0.15], bounds=GAIN_RANGE, xtol=1e-10, ftol=1e-10)
    return dict(zip(names, sol.x)), dict(zip(names, sol.fun)), want


def checks():
    with open(CHECKS) as f:
        return list(csv.DictReader(f))


def main():
    gains, res, want = fit()
    dd, dp, dq = changes(gains)
    print("sympathetic = 1 at rest (MAP %.1f mmHg), everything on:" % P_AO)
    for k, g in enumerate(BedFMU.GENERATIONS):
        fitted = f" (fitted to {100 * want[g]:+.1f} %, gain {gains[g]:.4f}, residual {100 * res[g]:+.2f} points)" if g in gains else ""
        print(f"  {g:12s} diameter {100 * dd[k]:+6.2f} %, outlet pressure {dp[k]:+6.2f} mmHg{fitted}")
    _, _, dq_high = changes(gains, P_HIGH)
    rows = {r["condition"]: r for r in checks() if r["dataset"] == "heistad_1978" and r["species"] == "cat"}
    for label, got, key in (("at rest", dq, "normal pressure"), (f"at MAP {P_HIGH:.0f}", dq_high, "acute severe hypertension")):
        r = rows[key]
        print(f"  CBF {label}: {100 * got:+.1f} %  (Heistad 1978 cats, {key}: {r['value']} ± {r['spread']} % {r['spread_kind']})")
    if "--write" in sys.argv:
        values = {f"{g}.gain_sympathetic": float(x) for g, x in gains.items()}
        desc = ("The sympathetic signal's gains fitted to the cat pial arteries' constriction on "
                "sympathetic stimulation (-13.1 % over 150 um: pial; -7.3 % at 150 um and under: "
                "precortical) by examples/fit_sympathetic.py through the cerebral bed FMU; apply to it")
        write_bed_set("sympathetic_cat", desc, values)


if __name__ == "__main__":
    main()
