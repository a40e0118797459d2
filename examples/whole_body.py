"""A closed-loop whole-body circulation with the cerebral bed as the vessel FMU.

The lumped model is the minimal cardiovascular system model of Smith, Chase, Nokes, Shaw
and Wake (2004), "Minimal haemodynamic system model including ventricular interaction and
valve dynamics", Med Eng Phys 26:131-139, with its published parameter set (below, every
value from that paper's table, in mmHg, mL, s). Two simplifications, both stated in
docs/model-card.md §5b: the septum and the pericardium are left out (no direct
ventricular interaction: each ventricle is its free wall, P = P_free_wall + P_th), and the
valves are ideal diodes with the paper's resistances (its inertances are left out).

    left ventricle --R_av--> aorta --+-- R_rest ----------------------+--> vena cava --R_tc--> right ventricle
          ^                          +-- [FMU: cerebral bed, n_parallel |                            |
          |                              pial arteries + Windkessel] ---+                          R_pv
          +--R_mt-- pulmonary vein <----------- R_pul ----------- pulmonary artery <----------------+

The cerebral bed (an arterial preset, n_parallel of them, ending in the FMU's Windkessel
for the microcirculation) is sized once at rest so that it carries 13 % of the cardiac
output with 47.5 % of the arterial-venous pressure drop across the myogenic segment (the
arterial vasculature's share of the cortical resistance in rats, Harper et al. 1984; not
a fit), and the rest of the systemic
resistance, R_rest, is chosen so that the two in parallel give the paper's R_sys. The
master steps the loop and the FMU together at h = 1 ms: the FMU's inlet is the aortic
pressure, its venous pressure the vena cava's; its q_in leaves the aorta and its q_venous
enters the vena cava, integrated with the trapezoidal rule (as in closed_loop.py), so the
loop's blood volume is conserved up to the FMU's own mass balance.

Experiments (`main`), for three beds (`BEDS`): the thesis's tone on the small-pial-artery
preset, the calibrated rat-MCA preset (presets/fitted/, docs/model-card-calibration.md
§4) and the passive bed: cerebral blood flow against mean arterial pressure (the
pressure moved through R_rest), with the autoregulatory gain over 60-150 mmHg and the
arterial segment's share of the bed's resistance; and a thigh-cuff-release-like drop of
the arterial pressure (R_rest lowered by 40 % at once, as when the legs' vascular bed is
reopened), with the flow's response and the autoregulation index of Tiecks et al.
(1995), Stroke 26:1014-1019.

    .venv/bin/python examples/whole_body.py
"""

import pathlib

import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from cerebral_bed import (ARTERIOLAR_VOLUME, BRAIN_TISSUE, FMU, METABOLIC_FIT, MMHG, ROOT,  # noqa: E402,F401
                          SHEAR_FIT, BedFMU, GenerationsBed, VesselBed)

# Smith et al. (2004), Table of parameters (mmHg, mL, s)
SMITH = {
    "E_es_lvf": 2.8798, "V_d_lvf": 0.0, "P_0_lvf": 0.1203, "lambda_lvf": 0.033, "V_0_lvf": 0.0,
    "E_es_rvf": 0.585, "V_d_rvf": 0.0, "P_0_rvf": 0.2157, "lambda_rvf": 0.023, "V_0_rvf": 0.0,
    "E_es_ao": 0.6913, "E_es_vc": 0.0059, "E_es_pa": 0.369, "E_es_pu": 0.0073,
    "R_mt": 0.0158, "R_av": 0.018, "R_tc": 0.0237, "R_pv": 0.0055,
    "R_sys": 1.0889, "R_pul": 0.1552, "P_th": -4.0,
    "A": 1.0, "B": 80.0, "C": 0.375, "period": 0.75,
    # initial volumes of the paper's simulation
    "V_lv0": 94.6812, "V_rv0": 90.7302, "V_pa0": 43.0123, "V_pu0": 808.458,
    "V_ao0": 133.338, "V_vc0": 329.78,
}
CEREBRAL_SHARE = 0.13  # of the cardiac output at rest (adult: 12-15 %)
# share of the arterial-venous drop across the myogenic (arterial) segment: the arterial
# vasculature controls 45-50 % of the cerebral cortex's vascular resistance in rats at
# 40-180 mmHg (Harper, Bohlen & Rubin 1984, Am J Physiol 246:H17); the Windkessel stands
# for the microvasculature
SEGMENT_DROP = 0.475
CALIBRATED = "fitted/golding_1998_rat_mca.ssv"  # the rat MCA's shape (model-card-calibration §4)
# the beds: how each is built, whether it has tone, and the bed whose sizing it shares
BEDS = {
    "default": (lambda: VesselBed("small_pial.ssv", SEGMENT_DROP), True, None),  # the thesis's tone
    "calibrated": (lambda: VesselBed(CALIBRATED, SEGMENT_DROP), True, None),
    "passive": (lambda: VesselBed("small_pial.ssv", SEGMENT_DROP), False, "default"),
    # issue 16 §3: pial arteries, precortical and penetrating arterioles in series
    "generations": (lambda: GenerationsBed(CALIBRATED), True, None),
    "generations_passive": (lambda: GenerationsBed(CALIBRATED), False, "generations"),
    # issue 27: the human cerebral bed as one FMU (networks/cerebral_bed.yaml), sized in its
    # file; its mechanisms in turn: examples/cerebral_bed_validation.py
    "bed_fmu": (lambda: BedFMU(), True, None),
    # issue 19 §3: the generations with the fitted metabolic signal and the brain's tissue
    # (docs/model-card-shear.md §4; its static curve by examples/static_curve.py)
    "generations_metabolic": (lambda: GenerationsBed(CALIBRATED, options={**BRAIN_TISSUE, **METABOLIC_FIT}),
                              True, "generations"),
    # issue 19: the calibrated bed with the whole brain's tissue and the metabolic signal,
    # at the FMU's defaults (not fitted) and fitted to hypoxia (model-card-metabolic §6-§7)
    "calibrated_metabolic": (lambda: VesselBed(CALIBRATED, SEGMENT_DROP, options=BRAIN_TISSUE),
                             True, "calibrated"),
    "calibrated_metabolic_fit": (
        lambda: VesselBed(CALIBRATED, SEGMENT_DROP, options={**BRAIN_TISSUE, **METABOLIC_FIT}),
        True, "calibrated"),
    # issue 19 §3: the calibrated bed with its segment as long as the pial path must be to
    # hold the brain's arteriolar blood volume (ARTERIOLAR_VOLUME): myogenic only, with the
    # fitted shear signal, with the fitted metabolic signal and its tissue, and with both
    # (docs/model-card-shear.md §4)
    "path": (lambda: VesselBed(CALIBRATED, SEGMENT_DROP, volume_rest=ARTERIOLAR_VOLUME), True, None),
    "path_shear": (lambda: VesselBed(CALIBRATED, SEGMENT_DROP, options=SHEAR_FIT,
                                     volume_rest=ARTERIOLAR_VOLUME), True, "path"),
    "path_metabolic": (lambda: VesselBed(CALIBRATED, SEGMENT_DROP, options={**BRAIN_TISSUE, **METABOLIC_FIT},
                                         volume_rest=ARTERIOLAR_VOLUME), True, "path"),
    "path_all": (lambda: VesselBed(CALIBRATED, SEGMENT_DROP,
                                   options={**BRAIN_TISSUE, **METABOLIC_FIT, **SHEAR_FIT},
                                   volume_rest=ARTERIOLAR_VOLUME), True, "path"),
}


# The beds that are SSP systems (issue 29; systems/, docs/model-card-circulation.md): their
# experiments run the packed system (Circulation.fmu with the bed FMU) in fmpy, not this
# script's loop; the other beds have no system yet and keep the loop below.
SYSTEM_OF = {"default": "whole_body_vessel", "bed_fmu": "whole_body_cerebral_bed"}
SYSTEM_GENERATIONS = {"default": ["segment"], "bed_fmu": BedFMU.GENERATIONS}


def system_run(bed, t_end, h=1e-3, factor=1.0, cuff=False, every=10):
    """`bed`'s experiment through its SSP system: the rest of the systemic resistance x
    `factor`, the thigh cuff (its parameter set: x 0.6 at 20 s) when `cuff`. Rows as
    `Loop.run`'s: t, MAP, q_bed, d, CO, p_vc, p_outlet, each generation's d, then its
    outlet pressure (mmHg, mL/s, um), every `every` steps."""
    sys.path.insert(0, str(ROOT))
    from selfreg import ssp
    system = ssp.System(ROOT / "systems" / f"{SYSTEM_OF[bed]}.ssp")
    values = system.values(["thigh_cuff"] if cuff else [], {"circulation.r_rest_factor": factor})
    r = ssp.run_fmpy(system, t_end, h, values)[1::every]
    gens = SYSTEM_GENERATIONS[bed]
    if bed == "default":
        q, d, p_out = r["bed.q_in"], [r["bed.d_inner_mean"]], [r["bed.p_outlet"]]
    else:
        q = r["bed.cbf"]
        d, p_out = [r[f"bed.{g}.d_mean"] for g in gens], [r[f"bed.{g}.p_out"] for g in gens]
    cols = [r["time"], r["circulation.p_aorta"] / MMHG, q / 1e-6, d[0] * 1e6,
            r["circulation.q_aortic_valve"] / 1e-6, r["circulation.p_vena_cava"] / MMHG, p_out[0] / MMHG]
    return np.column_stack(cols + [x * 1e6 for x in d] + [x / MMHG for x in p_out])


def driver(t, p=SMITH):
    """Ventricular activation e(t) = A exp(-B (t mod period - C)^2) (Smith et al.)."""
    tm = t % p["period"]
    return p["A"] * np.exp(-p["B"] * (tm - p["C"]) ** 2)


def free_wall(v, e, side, p=SMITH):
    """Ventricular free-wall pressure: e E_es (V - V_d) + (1 - e) P_0 (exp(λ (V - V_0)) - 1)."""
    return (e * p[f"E_es_{side}"] * (v - p[f"V_d_{side}"])
            + (1 - e) * p[f"P_0_{side}"] * np.expm1(p[f"lambda_{side}"] * (v - p[f"V_0_{side}"])))


def valve(dp, r):
    """An ideal valve with resistance r: forward flow only."""
    return max(dp, 0.0) / r


class Loop:
    """The lumped loop with a cerebral bed (`BEDS`, examples/cerebral_bed.py)."""

    def __init__(self, active=True, sizing=None, bed="default"):
        self.p = dict(SMITH)
        self.v = {k: self.p[f"V_{k}0"] for k in ("lv", "rv", "pa", "pu", "ao", "vc")}
        self.bed = BEDS[bed][0]()
        p_ao, p_vc = self.pressures(0.0)["ao"], self.pressures(0.0)["vc"]
        q_bed = CEREBRAL_SHARE * (p_ao - p_vc) / self.p["R_sys"]  # mL/s
        self.sizing = sizing or self.bed.size(p_ao, p_vc, q_bed)
        self.r_rest = 1.0 / (1.0 / self.p["R_sys"] - self.sizing["q_bed"] / (p_ao - p_vc))
        self.bed.start(self.sizing, p_ao, p_vc, active)
        self.t = 0.0
        self.q = self.bed.flows()

    def pressures(self, t):
        e, p, v = driver(t, self.p), self.p, self.v
        return {"lv": free_wall(v["lv"], e, "lvf") + p["P_th"],
                "rv": free_wall(v["rv"], e, "rvf") + p["P_th"],
                "pa": p["E_es_pa"] * v["pa"] + p["P_th"],
                "pu": p["E_es_pu"] * v["pu"] + p["P_th"],
                "ao": p["E_es_ao"] * v["ao"],
                "vc": p["E_es_vc"] * v["vc"]}

    def lumped_flows(self, pr):
        p = self.p
        return {"mt": valve(pr["pu"] - pr["lv"], p["R_mt"]),
                "av": valve(pr["lv"] - pr["ao"], p["R_av"]),
                "tc": valve(pr["vc"] - pr["rv"], p["R_tc"]),
                "pv": valve(pr["rv"] - pr["pa"], p["R_pv"]),
                "rest": (pr["ao"] - pr["vc"]) / self.r_rest,
                "pul": (pr["pa"] - pr["pu"]) / p["R_pul"]}

    def step(self, h):
        """One step of h: Heun's method for the compartments, the FMU stepped with its
        inputs ramping linearly between the predicted pressures (input derivatives)."""
        t, v0 = self.t, dict(self.v)
        pr0 = self.pressures(t)
        f0 = self.lumped_flows(pr0)

        def rates(f, q_in, q_ven):
            return {"lv": f["mt"] - f["av"], "ao": f["av"] - f["rest"] - q_in,
                    "vc": f["rest"] + q_ven - f["tc"], "rv": f["tc"] - f["pv"],
                    "pa": f["pv"] - f["pul"], "pu": f["pul"] - f["mt"]}

        d0 = rates(f0, self.q["in"], self.q["ven"])
        self.v = {k: v0[k] + h * d0[k] for k in v0}
        pr1 = self.pressures(t + h)
        self.bed.step(t, h, (pr0["ao"], pr0["vc"]), (pr1["ao"], pr1["vc"]))
        q1 = self.bed.flows()
        d1 = rates(self.lumped_flows(pr1), q1["in"], q1["ven"])
        self.v = {k: v0[k] + 0.5 * h * (d0[k] + d1[k]) for k in v0}
        self.q, self.t = q1, t + h
        return pr0, f0

    def total_volume(self):
        """Blood in the compartments, the vessels' lumen and the bed's Windkessel (mL)."""
        c_wk = self.sizing["c_wk"] / (1e-6 / MMHG)
        return sum(self.v.values()) + self.q["vol"] + c_wk * self.q["p_wk"]

    def run(self, t_end, h=1e-3, every=10, on_step=None):
        """Runs to t_end; samples (t, p_ao, q_bed, d_inner, CO, p_vc, p_outlet, then each
        generation's d_inner and outlet pressure) every `every` steps (d_inner and
        p_outlet: the first generation's, the segment of a one-generation bed)."""
        rows = []
        n = int(round((t_end - self.t) / h))
        for k in range(n):
            if on_step is not None:
                on_step(self, self.t)
            pr, f = self.step(h)
            if k % every == 0:
                d, p_out = self.bed.sample()
                rows.append((self.t, pr["ao"], self.q["in"], d[0], f["av"], pr["vc"], p_out[0], *d, *p_out))
        return np.array(rows)

    def close(self):
        self.bed.close()


def resting_state(bed):
    """The sizing of `bed` (its own, or that of the bed it shares it with) and the loop's
    resting mean aortic and venous pressures [mmHg]: beat means of the last 4 of 8 beats."""
    _, _, sized_as = BEDS[bed]
    loop = Loop(bed=sized_as or bed)
    data = loop.run(6.0)
    m = beat_means(data, col=(1, 5))[-4:].mean(axis=0)
    sizing = loop.sizing
    loop.close()
    return sizing, m[1], m[2]


def beat_means(data, period=SMITH["period"], col=(1, 2, 3, 4)):
    """Means over each whole beat of the sampled columns (t in column 0)."""
    t = data[:, 0]
    beats = np.floor((t - t[0]) / period).astype(int)
    out = []
    for b in range(beats.max()):
        sel = beats == b
        out.append([t[sel].mean()] + [data[sel, c].mean() for c in col])
    return np.array(out)


# Tiecks et al. (1995): the ten template responses, ARI 0 (none) to 9 (strongest)
TIECKS = [(2.00, 0.00, 0.00), (2.00, 1.60, 0.20), (2.00, 1.50, 0.40), (2.00, 1.15, 0.60),
          (2.00, 0.90, 0.80), (1.90, 0.75, 0.90), (1.60, 0.65, 0.94), (1.20, 0.55, 0.96),
          (0.87, 0.52, 0.97), (0.65, 0.50, 0.98)]


def tiecks_response(dp, fs, t_const, damping, gain):
    """The template's normalised flow 1 + dP - K x2 for normalised pressures dp sampled at
    fs (Tiecks et al. 1995, second-order model: x2' = (x1 - 2 D x2)/T, x1' = (dP - x2)/T)."""
    x1 = x2 = 0.0
    out = np.empty(len(dp))
    for k, d in enumerate(dp):
        x2 = x2 + (x1 - 2 * damping * x2) / (fs * t_const)
        x1 = x1 + (d - x2) / (fs * t_const)
        out[k] = 1 + d - gain * x2
    return out


def template_static_sensitivity(gain, map0=90.0, ccp=12.0):
    """The static sensitivity (ΔCBF/CBF₀)/(ΔMAP/MAP₀) at which Tiecks' template of gain K
    settles under a sustained step of MAP from map0: at rest x1 = 2 D x2 and x2 = dP, so
    the flow tends to 1 + (1 − K) dP with dP = ΔMAP/(MAP₀ − CCP), whatever T and D."""
    return (1.0 - gain) * map0 / (map0 - ccp)


def template_for_static_sensitivity(sensitivity, map0=90.0, ccp=12.0):
    """The template (ARI 0..9) whose settled response is nearest a static sensitivity: the
    ARI of a bed whose flow has reached its static value within the cuff's fit window."""
    s = [template_static_sensitivity(k, map0, ccp) for _, _, k in TIECKS]
    return int(np.argmin(np.abs(np.array(s) - sensitivity)))


def baseline(t, y, t_release, period=SMITH["period"]):
    """Mean of the last three samples (beat means, timed at their beats' middle) of beats
    that ended before the release."""
    return y[t <= t_release - 0.5 * period][-3:].mean()


def autoregulation_index(t, abp, flow, t_release, ccp=12.0, window=30.0):
    """ARI: the template (ARI 0..9) whose response to the measured pressure drop best
    matches, in least squares, the measured flow over `window` seconds after the release
    (pressure and flow beat-averaged, resampled at 10 Hz); with the errors of all ten."""
    fs = 10.0
    p0, q0 = baseline(t, abp, t_release), baseline(t, flow, t_release)
    tt = np.arange(t_release, t_release + window, 1 / fs)
    dp = (np.interp(tt, t, abp) - p0) / (p0 - ccp)
    v = np.interp(tt, t, flow) / q0
    errors = np.array([np.mean((tiecks_response(dp, fs, *tdk) - v) ** 2) for tdk in TIECKS])
    i = int(np.argmin(errors))
    return i, errors


def at_map(curve, col, map_mmhg):
    """A beat-mean curve's column `col` at a mean arterial pressure (linear in MAP)."""
    order = np.argsort(curve[:, 0])
    return float(np.interp(map_mmhg, curve[order, 0], curve[order, col]))


def regulation(curve):
    """Over MAP 60-150 mmHg, of a CBF-MAP curve (rows: MAP, CBF, d, CO, p_vc, p_outlet):
    the autoregulatory gain G = 1 - (ΔCBF/CBF)/(ΔMAP/MAP), with CBF and MAP at 90 mmHg as
    the reference (0: flow follows pressure, 1: perfect regulation); the largest deviation
    of CBF from its value at 90 mmHg; the arterial segment's share of the bed's resistance
    at 90 mmHg and its share of the resistance's change from 60 to 150 mmHg. The curve
    must reach within 5 mmHg of both ends (the range used is returned); it is not
    extrapolated."""
    lo, hi = max(60.0, curve[:, 0].min()), min(150.0, curve[:, 0].max())
    if lo > 60.0 + 5.0 or hi < 150.0 - 5.0:
        raise ValueError(f"the CBF-MAP curve covers {lo:.0f}-{hi:.0f} mmHg, not 60-150 mmHg")
    q60, q90, q150 = (at_map(curve, 1, m) for m in (lo, 90.0, hi))
    gain = 1.0 - ((q150 - q60) / q90) / ((hi - lo) / 90.0)
    inside = (curve[:, 0] >= lo) & (curve[:, 0] <= hi)
    grid = np.concatenate([[lo, hi], curve[inside, 0]])
    worst = max(abs(at_map(curve, 1, m) / q90 - 1.0) for m in grid)

    def resistances(m):
        q, p_vc, p_out = at_map(curve, 1, m), at_map(curve, 4, m), at_map(curve, 5, m)
        return (m - p_out) / q, (m - p_vc) / q  # segment, whole bed (mmHg s/mL)

    seg90, bed90 = resistances(90.0)
    (seg60, bed60), (seg150, bed150) = resistances(lo), resistances(hi)
    return {"range": (lo, hi), "gain": gain, "worst": worst, "segment_share": seg90 / bed90,
            "segment_share_of_change": (seg150 - seg60) / (bed150 - bed60)}


def generation_shares(curve, generations):
    """Each generation's share of the bed's resistance at MAP 90 mmHg and of its change
    from 60 to 150 mmHg, and its diameter at 60 and 150 mmHg, from a CBF-MAP curve whose
    columns 6.. are the generations' diameters, then their outlet pressures."""
    n = len(generations)
    lo, hi = max(60.0, curve[:, 0].min()), min(150.0, curve[:, 0].max())

    def drops(m):  # each generation's pressure drop and the bed's, at MAP m
        p = [m] + [at_map(curve, 6 + n + k, m) for k in range(n)]
        return np.diff(p) * -1.0, m - at_map(curve, 4, m)

    q = {m: at_map(curve, 1, m) for m in (lo, 90.0, hi)}
    (g90, b90), (glo, blo), (ghi, bhi) = (drops(m) for m in (90.0, lo, hi))
    change = ghi / q[hi] - glo / q[lo]
    return {g: (g90[k] / b90, change[k] / (bhi / q[hi] - blo / q[lo]),
                at_map(curve, 6 + k, lo), at_map(curve, 6 + k, hi))
            for k, g in enumerate(generations)}


def main(beds=None):
    out_dir = ROOT / "target" / "whole_body"
    out_dir.mkdir(parents=True, exist_ok=True)
    h = 1e-3
    factors = [0.45, 0.6, 0.8, 1.0, 1.3, 1.7, 2.2, 3.0]
    curves, responses, sizings, summary = {}, {}, {}, {}
    beds = beds or list(BEDS)
    for bed in beds:
        _, active, sized_as = BEDS[bed]
        # a passive bed is its toned bed with the tone off (the same vessels)
        if sized_as is not None and sized_as not in sizings:
            toned = Loop(active=True, bed=sized_as)
            sizings[sized_as] = toned.sizing
            toned.close()
        sizing = sizings.get(sized_as)
        # 1. cerebral flow against mean arterial pressure
        rows = []
        for fct in factors:
            if bed in SYSTEM_OF:
                data = system_run(bed, 30.0, h, factor=fct)
            else:
                loop = Loop(active=active, sizing=sizing, bed=bed)
                sizing = sizings[bed] = loop.sizing
                loop.r_rest *= fct
                data = loop.run(30.0, h)
                loop.close()
            m = beat_means(data, col=tuple(range(1, data.shape[1])))[-5:].mean(axis=0)
            rows.append(m[1:])
            print(f"{bed:10} R_rest x{fct:4.2f}: MAP {m[1]:6.1f} mmHg  CBF {m[2] * 60:7.1f} mL/min  "
                  f"d {m[3]:6.1f} um  CO {m[4] * 60 / 1000:5.2f} L/min  share {m[2] / m[4] * 100:5.1f} %",
                  flush=True)
        curves[bed] = np.array(rows)
        gens = SYSTEM_GENERATIONS[bed] if bed in SYSTEM_OF else loop.bed.generations
        np.savetxt(out_dir / f"cbf_map_{bed}.csv", curves[bed], delimiter=",", comments="",
                   header=",".join(["map_mmHg", "cbf_mL_s", "d_inner_um", "co_mL_s", "p_venous_mmHg",
                                    "p_outlet_mmHg"] + [f"d_{g}_um" for g in gens]
                                   + [f"p_out_{g}_mmHg" for g in gens]))
        # 2. thigh-cuff-release-like pressure drop
        t_release = 20.0
        if bed in SYSTEM_OF:
            data = system_run(bed, t_release + 40.0, h, cuff=True)
        else:
            loop = Loop(active=active, sizing=sizing, bed=bed)

            def release(lp, t):
                if abs(t - t_release) < 0.5 * h:
                    lp.r_rest *= 0.6

            data = loop.run(t_release + 40.0, h, on_step=release)
            loop.close()
        bm = beat_means(data)
        ari, err = autoregulation_index(bm[:, 0], bm[:, 1], bm[:, 2], t_release)
        after = (bm[:, 0] > t_release) & (bm[:, 0] < t_release + 3)
        drop = baseline(bm[:, 0], bm[:, 1], t_release) - bm[after][:, 1].min()
        responses[bed] = (bm, ari)
        np.savetxt(out_dir / f"thigh_cuff_{bed}.csv", bm,
                   delimiter=",", header="t,map_mmHg,cbf_mL_s,d_inner_um,co_mL_s", comments="")
        try:
            summary[bed] = {**regulation(curves[bed]), "ari": ari, "drop": drop,
                            "generations": generation_shares(curves[bed], gens)}
        except ValueError as e:  # the loop did not reach the range: no gain, no shares
            summary[bed] = {"ari": ari, "drop": drop, "generations": {}}
            print(f"{bed:10} thigh cuff: MAP drop {drop:.1f} mmHg, ARI = {ari}; no gain: {e}", flush=True)
            continue
        r = summary[bed]
        print(f"{bed:10} thigh cuff: MAP drop {drop:.1f} mmHg, ARI = {ari}; over MAP 60-150: gain G = "
              f"{r['gain']:.2f} (MAP {r['range'][0]:.0f}-{r['range'][1]:.0f}), CBF within {100 * r['worst']:.0f} % of its value at 90 mmHg; arterial "
              f"segment {100 * r['segment_share']:.0f} % of the bed's resistance at 90 mmHg, "
              f"{100 * r['segment_share_of_change']:.0f} % of its change", flush=True)
        if len(gens) > 1:
            for g, (share, change, d60, d150) in r["generations"].items():
                print(f"{'':10}   {g:12} {100 * share:5.1f} % of the resistance at 90 mmHg, "
                      f"{100 * change:5.1f} % of its change; d {d60:6.1f} -> {d150:6.1f} um (MAP 60 -> 150)")
    figures(beds, out_dir)
    return summary


def load(bed, out_dir):
    """A bed's CBF-MAP curve, its generations' names and its thigh-cuff beat means, from
    the CSVs `main` wrote."""
    path = out_dir / f"cbf_map_{bed}.csv"
    header = path.read_text().splitlines()[0].split(",")
    gens = [h[2:-3] for h in header[6:] if h.startswith("d_")]
    curve = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    bm = np.loadtxt(out_dir / f"thigh_cuff_{bed}.csv", delimiter=",", skiprows=1, ndmin=2)
    return curve, gens or ["segment"], bm


def figures(beds, out_dir):
    """The figures of the beds' runs, from their CSVs (so they can be redrawn without
    running again: `whole_body.py --figures [bed ...]`)."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib not installed: no figures")
        return
    curves, responses, summary = {}, {}, {}
    for b in beds:
        curve, gens, bm = load(b, out_dir)
        curves[b] = curve
        responses[b] = (bm, autoregulation_index(bm[:, 0], bm[:, 1], bm[:, 2], 20.0)[0])
        try:
            summary[b] = {**regulation(curve),
                          "generations": generation_shares(curve, gens) if len(gens) > 1 else {}}
        except ValueError:  # the curve does not cover 60-150 mmHg (main said so)
            summary[b] = {"gain": float("nan"), "generations": {}}

    def figure(name, title, panels):
        """Two panels; each a list of (x, y, style, label) curves and its axis labels."""
        fig, ax = plt.subplots(1, 2, figsize=(10, 4))
        for a, (curves_, xlabel, ylabel) in zip(ax, panels):
            for x, y, style, label in curves_:
                a.plot(x, y, style, label=label)
            a.set_xlabel(xlabel)
            a.set_ylabel(ylabel)
            # below the axes, so that it hides no curve
            a.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.22))
        fig.suptitle(title)
        fig.tight_layout()
        fig.savefig(out_dir / name, dpi=110, bbox_inches="tight")
        plt.close(fig)

    style = {"default": "o-", "calibrated": "^-", "passive": "s--", "generations": "D-",
             "generations_passive": "x--", "calibrated_metabolic": "v-", "calibrated_metabolic_fit": "P-",
             "path": "^--", "path_shear": "<-", "path_metabolic": ">-", "path_all": "*-",
             "generations_metabolic": "d-", "bed_fmu": "h-"}
    label = {"default": "thesis tone (small pial preset)", "calibrated": "calibrated (rat MCA shape)",
             "passive": "passive", "generations": "calibrated generations (pial, precortical, penetrating)",
             "generations_passive": "generations, passive",
             "calibrated_metabolic": "calibrated + metabolic signal and tissue (defaults, not fitted)",
             "calibrated_metabolic_fit": "calibrated + metabolic signal fitted to hypoxia, and tissue",
             "path": "pial path holding the arteriolar volume, myogenic only", "path_shear": "path + shear (fitted)",
             "path_metabolic": "path + metabolic (fitted) and tissue", "path_all": "path + shear + metabolic",
             "generations_metabolic": "generations + metabolic (fitted) and tissue",
             "bed_fmu": "human cerebral bed FMU (issue 27), 30 s per point"}
    lab = {b: f"{label[b]}, G = {summary[b]['gain']:.2f}" for b in beds}
    figure("cbf_map.png", "Whole-body loop (Smith et al. 2004) with the cerebral bed FMU", [
        ([(curves[b][:, 0], curves[b][:, 1] * 60, style[b], lab[b]) for b in beds],
         "mean arterial pressure [mmHg]", "cerebral blood flow [mL/min]"),
        ([(curves[b][:, 0], curves[b][:, 2], style[b], label[b]) for b in beds],
         "mean arterial pressure [mmHg]", "arterial segment inner diameter [µm]")])

    def base(bm):
        return baseline(bm[:, 0], bm[:, 2], 20.0)

    lab = {b: f"{label[b]} (ARI {responses[b][1]})" for b in beds}
    line = {"default": "-", "calibrated": "-.", "passive": "--", "generations": "-",
            "generations_passive": ":", "calibrated_metabolic": "--", "calibrated_metabolic_fit": "-",
            "path": "--", "path_shear": "-.", "path_metabolic": ":", "path_all": "-",
            "generations_metabolic": "-.", "bed_fmu": "-"}
    figure("thigh_cuff.png", "Sudden arterial pressure drop (R_rest × 0.6 at 20 s), beat means", [
        ([(responses[b][0][:, 0], responses[b][0][:, 1], line[b], lab[b]) for b in beds],
         "time [s]", "mean arterial pressure [mmHg]"),
        ([(responses[b][0][:, 0], responses[b][0][:, 2] / base(responses[b][0]), line[b], lab[b])
          for b in beds],
         "time [s]", "cerebral blood flow / baseline")])
    multi = [b for b in beds if summary[b]["generations"]]
    if multi:
        fig, ax = plt.subplots(1, 1, figsize=(6, 4))
        for b in multi:
            c = curves[b]
            for k, g in enumerate(summary[b]["generations"]):
                d90 = at_map(c, 6 + k, 90.0)
                ax.plot(c[:, 0], c[:, 6 + k] / d90, f"C{k}{'-o' if BEDS[b][1] else '--x'}",
                        label=f"{g} ({'tone' if BEDS[b][1] else 'passive'}, {d90:.0f} µm at 90 mmHg)")
        ax.set_xlabel("mean arterial pressure [mmHg]")
        ax.set_ylabel("inner diameter / its value at MAP 90 mmHg")
        ax.set_title("Each generation of the bed against MAP")
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(out_dir / "generations.png", dpi=110)
        plt.close(fig)
    print("wrote", out_dir)


if __name__ == "__main__":
    args = sys.argv[1:]
    if args[:1] == ["--figures"]:
        figures(args[1:] or list(BEDS), ROOT / "target" / "whole_body")
    else:
        main(args)
