"""The cerebral bed FMU against data it was not fitted to (issue 27 §5), one row per
mechanism switched on in turn (docs/model-card-network.md §7h):

- the static sensitivity of CBF to MAP, (ΔCBF/CBF₀)/(ΔMAP/MAP₀) from MAP₀ = 90 mmHg, for
  falls (90→70, 90→60) and rises (90→110, 130, 150), each point a steady start of the FMU
  at that MAP with the loop's resting venous pressure; against Wang & Payne 2024
  (data/static_autoregulation_human.csv: 1.47 ± 0.71 falls, 0.37 ± 0.38 rises) and the
  width of the ±5 % plateau around 90 mmHg (about 20 mmHg, 80-100);
- the thigh-cuff ARI in the whole-body loop (examples/whole_body.py with the bed FMU:
  R_rest × 0.6 at 20 s, Tiecks' templates), against 3-7;
- the CO₂ reactivity at MAP 90 (PaCO₂ 35 → 45 mmHg, %/mmHg), against the fitted 3.65;
- resting CBF, ICP and tissue PO₂ at the loop's resting MAP.

The last row adds the sympathetic signal (issue 27 §4), its input driven by the
whole-body surge rule (examples/cerebral_bed.py `sympathetic_activity`: none at or below
the resting MAP, rising with MAP above it): in the static curve at each MAP's activity, in
the loop from the lagged aortic pressure.

Writes target/cerebral_bed/validation.csv, validation.md and the figure
docs/figures/cerebral_bed_static.png (the static curves with the meta-analysis's band).

    .venv/bin/python examples/cerebral_bed_validation.py [--no-ari] [--fmu BED.fmu]

With `--fmu`, another bed FMU with the same ports (e.g. a calibre fit's candidate,
python/calibrate_bed.py): its table and figures go to target/cerebral_bed/<its name>/.
"""

import pathlib
import sys
import time

import numpy as np
from fmpy import extract, read_model_description, simulate_fmu

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "examples"))
from cerebral_bed import BED_FMU, BedFMU, sympathetic_activity  # noqa: E402
import whole_body as wb  # noqa: E402

MMHG = 133.322
P_VC = 0.0059 * 329.78  # the loop's vena-caval pressure at its start [mmHg]
MAP_REST = 0.6913 * 133.338
FALLS, RISES = (70.0, 60.0), (110.0, 130.0, 150.0)
# the mechanisms in turn (the bed's FMU parameters, and whether the sympathetic input
# follows the whole-body surge rule); shear only in a bed that carries it (the shipped
# one does not: `mechanism_rows`)
OFF = {"sympathetic_signal": False}
ROWS = [
    ("myogenic", {**OFF, "metabolic": False, "co2": False, "icp_compartment": False, "icp_fixed": 0.0}, False),
    ("+ metabolic", {**OFF, "metabolic": True, "co2": False, "icp_compartment": False, "icp_fixed": 0.0}, False),
    ("+ CO2", {**OFF, "metabolic": True, "co2": True, "icp_compartment": False, "icp_fixed": 0.0}, False),
    ("+ ICP/veins", {**OFF, "metabolic": True, "co2": True, "icp_compartment": True}, False),
    ("+ sympathetic", {"metabolic": True, "co2": True, "icp_compartment": True}, True),
]
PEOPLE = {"fall": (1.47, 0.71), "rise": (0.37, 0.38)}


def mechanism_rows(unzipped):
    """ROWS for the bed in `unzipped`: with a `shear` switch (a bed whose generations
    carry the shear signal, `cerebral_bed_network --shear`), the myogenic row without it,
    then "+ shear" and every later row with it, in the issue's order."""
    names = {v.name for v in read_model_description(unzipped).modelVariables}
    if "shear" not in names:
        return ROWS
    (name, values, rule), rest = ROWS[0], ROWS[1:]
    return ([(name, {**values, "shear": False}, rule), ("+ shear", {**values, "shear": True}, rule)]
            + [(n, {**v, "shear": True}, r) for n, v, r in rest])


def start(unzipped, map_mmhg, names, values=None):
    """The outputs `names` (SI) of the bed's steady start at MAP `map_mmhg` with the loop's
    resting venous pressure and its parameters and inputs `values`."""
    start = {"p_arterial": map_mmhg * MMHG, "p_venous": P_VC * MMHG, **(values or {})}
    r = simulate_fmu(unzipped, stop_time=1e-3, output_interval=1e-3, start_values=start,
                     output=names)
    return [r[n][0] for n in names]


def steady(unzipped, map_mmhg, values, extra=None, rule=False):
    """The bed's steady state at MAP `map_mmhg`: CBF [mL/s], ICP, tissue PO2 [mmHg]; with
    `rule`, at the sympathetic activity the surge rule gives at that MAP (against the
    loop's resting MAP)."""
    if rule:
        extra = {"sympathetic": sympathetic_activity(map_mmhg, MAP_REST), **(extra or {})}
    q, icp, po2 = start(unzipped, map_mmhg, ["cbf", "icp", "po2_tissue"], {**values, **(extra or {})})
    return q * 1e6, icp / MMHG, po2 / MMHG


def plateau(maps, cbf, q90):
    """The MAP range around 90 mmHg over which CBF stays within ±5 % of its value at 90."""
    inside = np.abs(cbf / q90 - 1.0) <= 0.05
    i = int(np.argmin(np.abs(maps - 90.0)))
    lo = hi = i
    while lo > 0 and inside[lo - 1]:
        lo -= 1
    while hi < len(maps) - 1 and inside[hi + 1]:
        hi += 1
    return maps[lo], maps[hi]


def ari(values, rule=False, fmu=BED_FMU):
    """The thigh-cuff ARI of the bed FMU in the whole-body loop (whole_body.py's protocol),
    and the beat means; with `rule`, the sympathetic input follows the surge rule."""
    wb.BEDS["_validation"] = (lambda: BedFMU(fmu=fmu, values=values, surge_rule=rule), True, None)
    loop = wb.Loop(bed="_validation")
    t_release, h = 20.0, 1e-3

    def release(lp, t):
        if abs(t - t_release) < 0.5 * h:
            lp.r_rest *= 0.6

    data = loop.run(t_release + 40.0, h, on_step=release)
    loop.close()
    bm = wb.beat_means(data)
    index, _ = wb.autoregulation_index(bm[:, 0], bm[:, 1], bm[:, 2], t_release)
    return index, bm


def main(with_ari=True, fmu=BED_FMU):
    shipped = pathlib.Path(fmu).resolve() == BED_FMU.resolve()
    out = ROOT / "target" / "cerebral_bed" / ("" if shipped else pathlib.Path(fmu).stem)
    out.mkdir(parents=True, exist_ok=True)
    figures = ROOT / "docs" / "figures" if shipped else out
    unzipped = extract(str(fmu))
    maps = np.arange(50.0, 161.0, 5.0)
    rows, curves, cuffs = [], {}, {}
    for name, values, rule in mechanism_rows(unzipped):
        t0 = time.perf_counter()
        cbf = np.array([steady(unzipped, m, values, rule=rule)[0] for m in maps])
        q90 = cbf[maps == 90.0][0]
        sens = {m: (cbf[maps == m][0] / q90 - 1.0) / ((m - 90.0) / 90.0) for m in FALLS + RISES}
        lo, hi = plateau(maps, cbf, q90)
        q35 = steady(unzipped, 90.0, values, {"p_co2_arterial": 35.0 * MMHG})[0]
        q45 = steady(unzipped, 90.0, values, {"p_co2_arterial": 45.0 * MMHG})[0]
        reactivity = 100.0 * (q45 - q35) / 10.0 / q90
        q_rest, icp, po2 = steady(unzipped, MAP_REST, values, rule=rule)
        index, bm = ari(values, rule, fmu) if with_ari else (float("nan"), None)
        curves[name], cuffs[name] = (maps, cbf / q90), bm
        rows.append({"mechanisms": name, **{f"s_{int(m)}": sens[m] for m in FALLS + RISES},
                     "plateau_lo": lo, "plateau_hi": hi, "ari": index,
                     "ari_of_static_fall": wb.template_for_static_sensitivity(sens[70.0]),
                     "co2_pct_per_mmHg": reactivity,
                     "cbf_rest_mL_min": q_rest * 60.0, "icp_rest_mmHg": icp, "po2_tissue_rest_mmHg": po2})
        print(f"{name:12} " + " ".join(f"{k} {v:.2f}" if isinstance(v, float) else f"{k} {v}"
                                       for k, v in rows[-1].items() if k != "mechanisms")
              + f"  ({time.perf_counter() - t0:.0f} s)", flush=True)
    keys = list(rows[0])
    with open(out / "validation.csv", "w") as f:
        f.write(",".join(keys) + "\n")
        for r in rows:
            f.write(",".join(str(r[k]) for k in keys) + "\n")
    with open(out / "validation.md", "w") as f:
        f.write("| mechanisms | 90→70 | 90→60 | 90→110 | 90→130 | 90→150 | ±5 % plateau [mmHg] | ARI "
                "| ARI of the static fall | CO₂ [%/mmHg] | CBF at rest [mL/min] | ICP [mmHg] "
                "| tissue PO₂ [mmHg] |\n")
        f.write("|" + "---|" * 13 + "\n")
        for r in rows:
            f.write(f"| {r['mechanisms']} | {r['s_70']:.2f} | {r['s_60']:.2f} | {r['s_110']:.2f} | "
                    f"{r['s_130']:.2f} | {r['s_150']:.2f} | {r['plateau_lo']:.0f}-{r['plateau_hi']:.0f} | "
                    f"{r['ari']} | {r['ari_of_static_fall']} | {r['co2_pct_per_mmHg']:.2f} | {r['cbf_rest_mL_min']:.0f} | "
                    f"{r['icp_rest_mmHg']:.1f} | {r['po2_tissue_rest_mmHg']:.1f} |\n")
    name = pathlib.Path(fmu).name
    figure(curves, cuffs, figures, name)
    # the shipped bed was not fitted to the cat data; a calibre fit's candidate was
    generations_figure(unzipped, figures, name + (" (not fitted)" if shipped else ""))
    return rows


def generations_figure(unzipped, folder, name):
    """Each generation's diameter against MAP, relative to MAP 100 mmHg, beside the cat
    pial data, and the ICP, vein and capillary pressures against MAP; the bed `name`
    (the shipped one carries the rat MCA's law, not fitted to them), every mechanism on."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    gens = ["pial", "precortical", "penetrating"]
    maps = np.arange(30.0, 201.0, 10.0)
    names = [f"{g}.d_mean" for g in gens] + ["icp", "penetrating.p_veins", "penetrating.p_out"]
    rows = np.array([start(unzipped, m, names) for m in maps])
    ref = rows[maps == 100.0][0]
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(13, 4.8))
    for k, g in enumerate(gens):
        d100 = ref[k] * 1e6
        ax.plot(maps, 100 * (rows[:, k] / ref[k] - 1), f"C{k}-o", ms=3, label=f"{g} ({d100:.0f} µm at 100 mmHg)")
    # cat pial vessels (data/pial_calibre_responses.csv): Auer et al. 1987, the 1979
    # haemorrhage study (maximal dilatation at MAP 30-39, plotted at 35)
    ax.errorbar([40], [43], yerr=[4.6], fmt="ks", label="Auer 1987, small arteries (cat)")
    ax.errorbar([40], [30], yerr=[1.9], fmt="k^", label="Auer 1987, large arteries (cat)")
    ax.errorbar([160], [-13], yerr=[2.3], fmt="ks")
    ax.plot([35], [93], "kv", label="haemorrhage 1979, < 50 µm (cat)")
    ax.plot([35], [56], "kD", label="haemorrhage 1979, > 50 µm (cat)")
    ax.axvspan(110, 160, color="C0", alpha=0.06, label="Kontos 1978: only > 200 µm adjust")
    ax.axhline(0.0, color="0.5", lw=0.8)
    ax.set_xlabel("MAP [mmHg]")
    ax.set_ylabel("diameter change from MAP 100 mmHg [%]")
    ax.set_title(f"generations of {name} against cat pial vessels")
    ax.legend(fontsize=7)
    for k, (label, col) in enumerate((("ICP", 3), ("veins (capacitor)", 4), ("capillaries' entry", 5))):
        bx.plot(maps, rows[:, col] / MMHG, f"C{k + 3}-o", ms=3, label=label)
    bx.axhspan(7, 15, color="0.9", label="supine ICP, 7-15 mmHg")
    bx.axhline(P_VC, color="0.5", lw=0.8, ls="--", label="sinus (vena cava) pressure")
    bx.set_xlabel("MAP [mmHg]")
    bx.set_ylabel("pressure [mmHg]")
    bx.set_title("the skull and the veins (steady states)")
    bx.legend(fontsize=7)
    fig.tight_layout()
    path = folder / "cerebral_bed_generations.png"
    fig.savefig(path, dpi=110)
    print("wrote", path)


def tiecks_fit(bm, t_release=20.0, ccp=12.0, window=30.0):
    """The ARI of the beat means `bm` and its Tiecks template's flow (relative to the
    baseline) on the fit's 10 Hz grid (whole_body.autoregulation_index's fit)."""
    index, _ = wb.autoregulation_index(bm[:, 0], bm[:, 1], bm[:, 2], t_release, ccp, window)
    fs = 10.0
    tt = np.arange(t_release, t_release + window, 1 / fs)
    p0 = wb.baseline(bm[:, 0], bm[:, 1], t_release)
    dp = (np.interp(tt, bm[:, 0], bm[:, 1]) - p0) / (p0 - ccp)
    return index, tt, wb.tiecks_response(dp, fs, *wb.TIECKS[index])


def figure(curves, cuffs, folder, name):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    panels = 2 if any(c is not None for c in cuffs.values()) else 1
    fig, axes = plt.subplots(1, panels, figsize=(6.5 * panels, 4.8), squeeze=False)
    ax = axes[0][0]
    m = np.linspace(50.0, 160.0, 111)
    for side, sel in (("fall", m <= 90.0), ("rise", m >= 90.0)):
        mean, sd = PEOPLE[side]
        x = (m[sel] - 90.0) / 90.0
        ax.fill_between(m[sel], 1 + (mean - sd) * x, 1 + (mean + sd) * x, color="0.85",
                        label="healthy adults, mean ± SD slopes (Wang & Payne 2024)" if side == "fall" else None)
        ax.plot(m[sel], 1 + mean * x, color="0.5", lw=1)
    for k, (name, (maps, rel)) in enumerate(curves.items()):
        ax.plot(maps, rel, f"C{k}-o", ms=3, label=name)
    ax.axhspan(0.95, 1.05, color="C2", alpha=0.08)
    ax.set_xlabel("MAP [mmHg]")
    ax.set_ylabel("CBF / CBF at 90 mmHg (steady)")
    ax.set_title(f"{name}: static curve, mechanisms in turn")
    ax.legend(fontsize=7, loc="upper left")
    if panels == 2:
        ax = axes[0][1]
        for k, (name, bm) in enumerate(cuffs.items()):
            if bm is not None:
                base = bm[(bm[:, 0] > 15) & (bm[:, 0] < 20), 2].mean()
                ax.plot(bm[:, 0] - 20.0, bm[:, 2] / base, f"C{k}-", label=name)
                # the Tiecks template of its ARI, driven by its own pressure drop
                index, tt, fit = tiecks_fit(bm)
                ax.plot(tt - 20.0, fit * wb.baseline(bm[:, 0], bm[:, 2], 20.0) / base, f"C{k}:",
                        lw=1.2, label=f"{name}: Tiecks ARI {index}")
        ax.axvline(0.0, color="0.5", lw=0.8)
        ax.set_xlabel("time after the cuff release [s]")
        ax.set_ylabel("CBF / baseline (beat means)")
        ax.set_title("thigh cuff in the whole-body loop, with each run's Tiecks fit (dotted)")
        ax.legend(fontsize=7)
    fig.tight_layout()
    path = folder / "cerebral_bed_static.png"
    fig.savefig(path, dpi=110)
    print("wrote", path)


if __name__ == "__main__":
    fmu = sys.argv[sys.argv.index("--fmu") + 1] if "--fmu" in sys.argv else BED_FMU
    main(with_ari="--no-ari" not in sys.argv, fmu=fmu)
