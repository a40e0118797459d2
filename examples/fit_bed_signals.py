"""Fit the cerebral bed's metabolic and CO2 signals in the bed they run in, jointly,
through the bed FMU's interface (issue 27; docs/model-card-network.md §7j).

The signals were fitted each on a one-vessel bed of the whole-body loop
(examples/fit_metabolic.py on the calibrated bed, examples/fit_co2.py on the path bed).
In the human bed of three generations with the skull they miss their own data: the CO2
reactivity is 3.30 %/mmHg against the 3.65 it was fitted to (model card §7h). Here both
half-activations are fitted at once in the bed FMU, every mechanism on (the skull, the
shared tissue; no sympathetic activity), at the loop's rest (the file's start: MAP 92.18,
vena cava 1.95 mmHg), to the same two data as before:

- Harris et al. 2013 (data/hypoxia_cbf_human.csv): CBF x1.154 at an arterial PO2 of 52
  mmHg against 95 (isocapnic);
- the awake CO2 reactivity (data/metabolic_cerebral.csv): 3.65 % CBF per mmHg of PaCO2,
  the central difference over 35-45 mmHg.

Two parameters, two data: K_met (`{g}.k_po2_met`) and K_CO2 (`{g}.k_co2`), one value each
for every generation (the data are whole-brain flows), solved together (each signal's
response depends on the other's: both act on actin polymerisation and multiply).
Everything else is kept: the pathways (actin), Hill exponents (8 and 16), gains (1) and
the metabolic time constant, as chosen and fitted before (model-card-metabolic §7,
model-card-co2 §2). Bounded least squares (SciPy) on the residuals relative to each
target's response (ΔCBF 15.4 %, 3.65 %/mmHg), from the shipped values. Each response has
a largest value over its K (fit_metabolic.py, fit_co2.py), and those scripts took the
root below it; in this bed no pair of roots lies below both peaks (at the CO2 root below
its peak the hypoxic response's largest value is x1.106), so the script reports on which
side of each peak the fit lies.

Fitted here, so no longer a check of the validation table: the CO2 reactivity (a fit
target since issue 19). Not fitted: everything in examples/cerebral_bed_validation.py
but that column, and Shapiro et al. 1970 (x1.43 at PaO2 37 with mild hypocapnia), printed.

    .venv/bin/python examples/fit_bed_signals.py [--write]   # --write: presets/signals/cerebral_bed_signals.ssv
"""

import pathlib
import sys

import numpy as np
from fmpy import read_model_description
from scipy.optimize import least_squares

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from cerebral_bed import BED_FMU, MMHG, BedFMU, write_bed_set  # noqa: E402
import fit_co2  # noqa: E402
import fit_metabolic  # noqa: E402

P_AO, P_VC = 92.177, 1.946  # the bed file's start [mmHg]
NORMOXIA, NORMOCAPNIA = 95.0, 40.0  # mmHg, the FMU's defaults
NAMES = ("k_po2_met", "k_co2")


def cbf(ks, po2=NORMOXIA, pco2=NORMOCAPNIA):
    """The bed's steady CBF [mL/s] with the half-activations `ks` [mmHg] in every generation."""
    values = {f"{g}.{n}": k * MMHG for g in BedFMU.GENERATIONS for n, k in zip(NAMES, ks)}
    bed = BedFMU(values={**values, "p_o2_arterial": po2 * MMHG, "p_co2_arterial": pco2 * MMHG})
    bed.start({}, P_AO, P_VC, True)
    q = bed.flows()["in"]
    bed.close()
    return q


def responses(ks):
    """The hypoxic CBF ratio at Harris's PO2 and the CO2 reactivity [%/mmHg]."""
    (po2, _, _, _), _ = fit_metabolic.targets()
    q = cbf(ks)
    hypoxia = cbf(ks, po2=po2) / q
    reactivity = 100.0 * (cbf(ks, pco2=45.0) - cbf(ks, pco2=35.0)) / 10.0 / q
    return hypoxia, reactivity


def shipped():
    """The file's half-activations [mmHg] (the same in every generation)."""
    md = read_model_description(str(BED_FMU))
    start = {v.name: float(v.start) for v in md.modelVariables if v.type == "Real" and v.start is not None}
    return [start[f"pial.{n}"] / MMHG for n in NAMES]


def fit():
    """Both half-activations at once: bounded least squares (SciPy) on the residuals
    relative to each target's response, from the shipped values."""
    (_, ratio, _, _), _ = fit_metabolic.targets()
    react = 100.0 * fit_co2.target()

    def residual(ks):
        h, r = responses(ks)
        return [(h - ratio) / (ratio - 1.0), (r - react) / react]

    x0 = shipped()
    sol = least_squares(residual, x0=x0, bounds=([5.0, 20.0], [80.0, 80.0]),
                        x_scale=[1.0, 0.3], diff_step=1e-4, xtol=1e-9, ftol=1e-10)
    return x0, sol


def sides(ks, dk=0.05):
    """Which side of its peak each signal's response is at `ks` (+1: rising, below the
    peak; -1: past it): the hypoxic ratio over K_met, the reactivity over K_CO2."""
    (po2, _, _, _), _ = fit_metabolic.targets()

    def hyp(k):
        return cbf([k, ks[1]], po2=po2) / cbf([k, ks[1]])

    def react(k):
        return responses([ks[0], k])[1]

    return (np.sign(hyp(ks[0] + dk) - hyp(ks[0] - dk)), np.sign(react(ks[1] + dk) - react(ks[1] - dk)))


def main():
    (po2, ratio, lo, hi), (po2_s, ratio_s) = fit_metabolic.targets()
    react = 100.0 * fit_co2.target()
    x0, sol = fit()
    x = sol.x
    for label, ks in (("shipped", x0), ("fitted in the bed", x)):
        h, r = responses(ks)
        print(f"{label:18s} K_met {ks[0]:6.2f} mmHg, K_CO2 {ks[1]:6.3f} mmHg: hypoxia x{h:.4f} "
              f"(Harris x{ratio:.3f}, 95 % CI {lo:.3f}-{hi:.3f}), CO2 {r:.3f} %/mmHg (target {react:.2f})",
              flush=True)
    print(f"residuals (relative to each response): {np.round(sol.fun, 6).tolist()}")
    side = sides(x)
    words = {1.0: "below its peak (rising)", -1.0: "past its peak (falling)", 0.0: "at its peak"}
    print(f"the hypoxic response over K_met is {words[side[0]]}; the CO2 reactivity over K_CO2 "
          f"is {words[side[1]]}; the CO2 signal is {100 / (1 + (x[1] / NORMOCAPNIA) ** 16):.2f} % on at "
          "normocapnia")
    shapiro = cbf(x, po2=po2_s) / cbf(x)
    print(f"check, not fitted: x{shapiro:.3f} at PaO2 {po2_s:.0f} (Shapiro et al. 1970: x{ratio_s:.2f} "
          "with mild hypocapnia)")
    if "--write" in sys.argv:
        values = {f"{g}.{n}": float(k * MMHG) for g in BedFMU.GENERATIONS for n, k in zip(NAMES, x)}
        desc = ("The cerebral bed's metabolic and CO2 half-activations fitted jointly in the bed FMU "
                "(Harris et al. 2013 hypoxia, the awake CO2 reactivity) by examples/fit_bed_signals.py; "
                "apply to cerebral_bed.fmu")
        write_bed_set("cerebral_bed_signals", desc, values)


if __name__ == "__main__":
    main()
