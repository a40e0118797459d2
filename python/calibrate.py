"""Fit the vessel FMU to a pressure-diameter data set, through the FMU's own interface
(issue 16): every model value is the steady state the FMU's initialisation finds at that
pressure, so a user calibrates exactly the binary they will run.

    .venv/bin/python python/calibrate.py data/knot_nelson_1998_rat_pca.csv \\
        --passive r_outer_lf,c,k1,k2 --active chi5_k,n_amp_max --name my_vessel \\
        --out target/calibration

The data set is a CSV with the columns `pressure_mmHg`, `passive_d_um` (Ca2+-free),
`active_d_um`, optionally `passive_sd_um`, `active_sd_um` and `source`; empty cells are
missing values. Parameters are named by their FMI variable names and kept within the
ranges the FMU publishes (modelDescription.xml). The passive wall is fitted first (with
`active = false`, the FMU's Ca2+-free wall), then the active parameters with the wall
fixed. Fitting is bounded least squares (SciPy's `least_squares`, trust-region
reflective) from several starts, on the residuals (model - data)/SD (SD: the data's, else
2 % of the diameter, the scatter of a myograph's diameter reading). Parameters whose
range spans more than a decade and is positive are fitted in log space.

A parameter the data leave unidentified (its 1-sigma uncertainty from the Jacobian at the
optimum exceeds a factor e, or its column is numerically dependent on the others) is
reported, fixed at its fitted value and the fit repeated without it.

What a fitted vessel must also do, and the tool checks:
- a smooth curve: no switch in the active diameter over 10-160 mmHg at 2 mmHg spacing. A
  step of more than 2 % is a switch unless it is within the passive curve's own step
  there plus 2 %, or it shrinks when the spacing is halved (a smooth curve's step halves,
  a switch's does not: docs/model-card-calibration.md §1). A fit that meets its data
  through a switch fails;
- a single stable steady state: at every 20 mmHg from 20 to 140 mmHg, after a step of
  +-20 mmHg (0.5 s ramp), a transient of 60 s settles to the state initialisation finds,
  within 1e-3; the settling time (to within 1 % of the change) is stated.

Outputs (in --out): `<name>.ssv` (an SSP parameter set like presets/*.ssv), a residual
table `<name>_residuals.csv`, a figure `<name>.png` (data with error bars, the fitted
passive and active curves, tone against pressure) and `<name>_report.json`.
"""

import argparse
import csv
import json
import math
import pathlib
import sys
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
FMU = ROOT / "target" / "fmu" / "SelfRegulatedVessel.fmu"
MMHG = 133.322  # Pa
DEFAULT_SD = 0.02  # relative diameter scatter where the data give no SD
SMOOTH_STEP = 2.0  # mmHg
SMOOTH_LIMIT = 0.02  # largest relative jump between neighbours
PENALTY = 1e3  # residual of a point the FMU refuses (a parameter set outside its model)
STABILITY_PRESSURES = (20.0, 40.0, 60.0, 80.0, 100.0, 120.0, 140.0)  # mmHg


class ModelError(RuntimeError):
    """The FMU refused a parameter set or pressure: its reason."""


# fmpy's native logger proxy (fmpy.logging.addLoggerProxy) keeps one process-wide pointer
# to the last Python logger it was given, used by every FMU instance whose callbacks go
# through the proxy (fmpy's default callbacks too). A logger that dies with its
# SteadyVessel would leave that pointer dangling, and the next FMU message from any
# instance would crash the process. So there is one logger for the process's lifetime: it
# hands errors to the live SteadyVessel of that instance name and prints the others, as
# fmpy's default logger does.
_REASONS = {}  # instance name (bytes) -> a live SteadyVessel's list of error messages
_LOGGER = None


def _process_logger():
    global _LOGGER
    if _LOGGER is None:
        from fmpy.fmi2 import fmi2CallbackLoggerTYPE

        def logger(_env, name, status, _category, message):
            reasons = _REASONS.get(name)
            text = message.decode("utf-8", "replace")
            if reasons is None:
                print(f"[{status}] {text}")
            elif status >= 2:
                reasons.append(text)

        _LOGGER = fmi2CallbackLoggerTYPE(logger)
    return _LOGGER


class SteadyVessel:
    """One FMU instance, reset and initialised for each (parameters, pressure)."""

    def __init__(self, fmu=FMU):
        from ctypes import byref
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave, defaultCallbacks, fmi2CallbackFunctions
        from fmpy.logging import addLoggerProxy

        self.md = read_model_description(str(fmu))
        self.variables = {v.name: v for v in self.md.modelVariables}
        self.reasons = []
        self.name = f"calibrate-{id(self)}"
        _REASONS[self.name.encode()] = self.reasons
        self._callbacks = fmi2CallbackFunctions()
        self._callbacks.logger = _process_logger()
        self._callbacks.allocateMemory = defaultCallbacks.allocateMemory
        self._callbacks.freeMemory = defaultCallbacks.freeMemory
        addLoggerProxy(byref(self._callbacks))
        self.s = FMU2Slave(guid=self.md.guid, unzipDirectory=extract(str(fmu)),
                           modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=self.name)
        self.s.instantiate(callbacks=self._callbacks)
        self.initialised = False

    def __del__(self):
        _REASONS.pop(self.name.encode(), None)

    def bounds(self, name):
        v = self.variables.get(name)
        if v is None or v.type != "Real" or v.causality != "parameter":
            known = ", ".join(n for n, w in self.variables.items() if w.type == "Real" and w.causality == "parameter")
            raise ValueError(f"`{name}` is not a Real parameter of the FMU (its Real parameters: {known})")
        return float(v.min), float(v.max)

    def default(self, name):
        return float(self.variables[name].start)

    def _set(self, values):
        for name, value in values.items():
            v = self.variables[name]
            if v.type == "Boolean":
                self.s.setBoolean([v.valueReference], [bool(value)])
            elif v.type == "Integer":
                self.s.setInteger([v.valueReference], [int(value)])
            else:
                self.s.setReal([v.valueReference], [float(value)])

    def _get(self, names):
        return dict(zip(names, self.s.getReal([self.variables[n].valueReference for n in names])))

    def initialise(self, params, inputs):
        """Reset, set `params` then `inputs` (by FMI name, SI) and initialise."""
        if self.initialised:
            self.s.reset()
        self.initialised = True
        self.reasons.clear()
        try:
            self.s.setupExperiment(startTime=0.0)
            self.s.enterInitializationMode()
            self._set(params)
            self._set(inputs)
            self.s.exitInitializationMode()
        except Exception as e:  # fmpy raises on an error status: the FMU logged why
            raise ModelError("; ".join(self.reasons) or str(e)) from None

    def start(self, params, p_mmhg, passive):
        """Initialise at `p_mmhg` (both ends: a myograph's no-flow vessel)."""
        # a myograph vessel at one pressure: uniform, two elements suffice
        self.initialise({"n_elements": 2, **params, "active": not passive},
                        {"p_in": p_mmhg * MMHG, "p_out": p_mmhg * MMHG})

    def steady(self, params, p_mmhg, passive=False):
        """Steady inner diameter [µm], n_AMp and active stress at `p_mmhg`."""
        self.start(params, p_mmhg, passive)
        o = self._get(["d_inner_mean", "n_amp", "active_stress"])
        return {"d_um": o["d_inner_mean"] * 1e6, "n_amp": o["n_amp"], "active_stress": o["active_stress"]}

    def settle(self, params, p_from, p_to, duration=60.0, h=0.05):
        """From the steady state at p_from, a 0.5 s ramp to p_to, then held: the diameter
        [µm] at the end and the settling time [s] (last time outside 1 % of the change)."""
        self.start(params, p_from, passive=False)
        vr = [self.variables[n].valueReference for n in ("p_in", "p_out")]
        d_vr = self.variables["d_inner_mean"].valueReference
        d0 = self.s.getReal([d_vr])[0]
        t, trace = 0.0, []
        try:
            while t < duration - 1e-9:
                p = p_from + (p_to - p_from) * min((t + h) / 0.5, 1.0)
                self.s.setReal(vr, [p * MMHG, p * MMHG])
                self.s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
                t += h
                trace.append((t, self.s.getReal([d_vr])[0]))
        except Exception as e:
            raise ModelError("; ".join(self.reasons) or str(e)) from None
        d_end = trace[-1][1]
        band = 0.01 * max(abs(d_end - d0), 1e-3 * abs(d_end))
        outside = [tt for tt, d in trace if abs(d - d_end) > band]
        return d_end * 1e6, (outside[-1] if outside else 0.0)


@dataclass
class Data:
    pressure: np.ndarray
    passive: np.ndarray
    passive_sd: np.ndarray
    active: np.ndarray
    active_sd: np.ndarray
    source: list = field(default_factory=list)

    @staticmethod
    def read(path):
        def num(row, key):
            v = (row.get(key) or "").strip()
            return float(v) if v else math.nan

        with open(path, newline="") as f:
            rows = [r for r in csv.DictReader(f) if (r.get("pressure_mmHg") or "").strip()]
        if not rows:
            raise ValueError(f"{path}: no data rows (columns pressure_mmHg, passive_d_um, active_d_um, ...)")
        col = lambda k: np.array([num(r, k) for r in rows])
        d = Data(col("pressure_mmHg"), col("passive_d_um"), col("passive_sd_um"),
                 col("active_d_um"), col("active_sd_um"), [r.get("source", "") for r in rows])
        # where the data give no SD: DEFAULT_SD of the diameter
        d.passive_sd = np.where(np.isfinite(d.passive_sd), d.passive_sd, DEFAULT_SD * d.passive)
        d.active_sd = np.where(np.isfinite(d.active_sd), d.active_sd, DEFAULT_SD * d.active)
        if np.any(d.pressure < 0) or np.any(d.pressure > 1000):
            raise ValueError(f"{path}: pressures must be within 0-1000 mmHg")
        return d


class Transform:
    """Fit coordinates: log for positive parameters whose range spans a decade or more."""

    def __init__(self, vessel, names):
        self.names = list(names)
        self.bounds = [vessel.bounds(n) for n in self.names]
        self.log = [lo > 0 and hi / lo >= 10 for lo, hi in self.bounds]

    def to_x(self, values):
        return np.array([math.log(values[n]) if g else values[n] for n, g in zip(self.names, self.log)])

    def to_values(self, x):
        return {n: (math.exp(xi) if g else xi) for n, g, xi in zip(self.names, self.log, x)}

    def box(self):
        lo = [math.log(a) if g else a for (a, _), g in zip(self.bounds, self.log)]
        hi = [math.log(b) if g else b for (_, b), g in zip(self.bounds, self.log)]
        return np.array(lo), np.array(hi)


def residuals(vessel, base, values, data, passive):
    """(model - data)/SD at every pressure where the data have a value."""
    d, sd = (data.passive, data.passive_sd) if passive else (data.active, data.active_sd)
    params = {**base, **values}
    out = []
    for p, di, si in zip(data.pressure, d, sd):
        if not math.isfinite(di):
            continue
        try:
            out.append((vessel.steady(params, p, passive)["d_um"] - di) / si)
        except ModelError:
            out.append(PENALTY)
    return np.array(out)


def unidentified(jac, tr, x):
    """Indices of parameters the data do not determine. First the rank of the Jacobian of
    the SD-scaled residuals (QR with column pivoting: the columns beyond the rank, at
    10⁻⁸ of the largest pivot, depend on the others; more parameters than data points
    leave at least the excess); then, for a full-rank Jacobian, a 1-sigma uncertainty
    above 1 in fit coordinates (a factor e in log space)."""
    from scipy.linalg import qr

    _, r, order = qr(jac, mode="economic", pivoting=True)
    diag = np.abs(np.diag(r)) if r.size else np.zeros(0)
    rank = int(np.sum(diag > 1e-8 * diag[0])) if diag.size and diag[0] > 0 else 0
    if rank < jac.shape[1]:
        return sorted(int(i) for i in order[rank:])
    sigma = np.sqrt(np.maximum(np.diag(np.linalg.inv(jac.T @ jac)), 0.0))
    scale = np.where(tr.log, 1.0, np.maximum(np.abs(x), 1e-12))
    return [i for i, sg in enumerate(sigma / scale) if sg > 1.0]


def fit_stage(vessel, data, base, names, passive, starts, rng, log=print):
    """Bounded least squares from `starts` starts; returns fitted values, the fixed
    (unidentified) ones with their reasons, and the cost."""
    from scipy.optimize import least_squares

    names = list(names)
    fixed = {}
    while names:
        tr = Transform(vessel, names)
        lo, hi = tr.box()
        x_base = np.clip(tr.to_x({n: base[n] for n in names}), lo, hi)
        best = None
        for k in range(starts):
            # the first start from the base values, the others spread about them
            x0 = x_base if k == 0 else np.clip(x_base + rng.uniform(-0.5, 0.5, x_base.size) * np.minimum(hi - lo, 2.0), lo, hi)
            r = least_squares(lambda x: residuals(vessel, base, tr.to_values(x), data, passive), x0,
                              bounds=(lo, hi), x_scale="jac", diff_step=1e-6, xtol=1e-12, ftol=1e-12, gtol=1e-12)
            log(f"  start {k + 1}/{starts}: cost {r.cost:.6g} ({r.nfev} evaluations)")
            if best is None or r.cost < best.cost:
                best = r
        bad = unidentified(best.jac, tr, best.x)
        if not bad:
            return tr.to_values(best.x), fixed, best.cost
        values = tr.to_values(best.x)
        for i in bad:
            fixed[names[i]] = values[names[i]]
            base = {**base, names[i]: values[names[i]]}
            log(f"  warning: the data leave `{names[i]}` unidentified; fixed at {values[names[i]]:.6g}")
        names = [n for i, n in enumerate(names) if i not in bad]
    return {}, fixed, 0.5 * float(np.sum(residuals(vessel, base, {}, data, passive) ** 2))


def smoothness(vessel, params, lo=10.0, hi=160.0, step=SMOOTH_STEP):
    """The active curve every `step` mmHg and its switches. A step of more than
    SMOOTH_LIMIT between neighbours is a switch only if it neither stays within the passive
    curve's own step there plus SMOOTH_LIMIT (below ~20 mmHg the passive wall itself rises
    ~4 % per 2 mmHg) nor shrinks when the spacing is halved (a smooth curve's step halves;
    a switch's stays in one half: more than 3/4 of it). Returns the pressures, diameters,
    the largest relative step, where, and the switches as (pressure, step, the larger
    half-step's share)."""
    p = np.arange(lo, hi + 1e-9, step)
    d = np.array([vessel.steady(params, x)["d_um"] for x in p])
    jumps = np.abs(np.diff(d)) / d[:-1]
    switches = []
    for i in np.flatnonzero(jumps > SMOOTH_LIMIT):
        a, b = p[i], p[i + 1]
        passive = [vessel.steady(params, x, passive=True)["d_um"] for x in (a, b)]
        if jumps[i] <= abs(passive[1] - passive[0]) / passive[0] + SMOOTH_LIMIT:
            continue
        mid = vessel.steady(params, 0.5 * (a + b))["d_um"]
        share = max(abs(mid - d[i]), abs(d[i + 1] - mid)) / abs(d[i + 1] - d[i])
        if share > 0.75:
            switches.append((float(a), float(jumps[i]), float(share)))
    return p, d, float(jumps.max()), float(p[int(jumps.argmax())]), switches


def stability(vessel, params, pressures):
    """At each pressure, ±20 mmHg steps (within 10-160): the settled diameter against the
    initialised one, and the settling times."""
    rows = []
    for p in pressures:
        d_init = vessel.steady(params, p)["d_um"]
        for q in (p - 20.0, p + 20.0):
            if not 10.0 <= q <= 160.0:
                continue
            d_end, t_settle = vessel.settle(params, q, p)
            rows.append({"pressure_mmHg": p, "from_mmHg": q, "initialised_um": d_init, "settled_um": d_end,
                         "rel_difference": abs(d_end / d_init - 1.0), "settling_s": t_settle})
    return rows


def write_ssv(path, name, description, values, md):
    """An SSP 1.0 parameter set of `values` (SI; a bool is written as Boolean, an int as
    Integer, a float as Real with its unit from the model description `md`). For a
    system's set, `md` maps each component's name to its model description and the
    values are named `component.variable`."""
    ns_ssv = "http://ssp-standard.org/SSP1/SystemStructureParameterValues"
    ns_ssc = "http://ssp-standard.org/SSP1/SystemStructureCommon"
    ET.register_namespace("ssv", ns_ssv)
    ET.register_namespace("ssc", ns_ssc)
    mds = md if isinstance(md, dict) else {None: md}
    variables = {(f"{c}.{v.name}" if c else v.name): v for c, d in mds.items() for v in d.modelVariables}
    root = ET.Element(f"{{{ns_ssv}}}ParameterSet", {"version": "1.0", "name": name, "description": description})
    params = ET.SubElement(root, f"{{{ns_ssv}}}Parameters")
    units = set()
    for n in sorted(values):
        p = ET.SubElement(params, f"{{{ns_ssv}}}Parameter", {"name": n})
        v = values[n]
        if isinstance(v, bool):
            ET.SubElement(p, f"{{{ns_ssv}}}Boolean", {"value": "true" if v else "false"})
            continue
        if isinstance(v, int):
            ET.SubElement(p, f"{{{ns_ssv}}}Integer", {"value": str(v)})
            continue
        attrs = {"value": repr(float(v))}
        unit = variables[n].unit
        if unit:
            attrs["unit"] = unit
            units.add(unit)
        ET.SubElement(p, f"{{{ns_ssv}}}Real", attrs)
    if units:
        block = ET.SubElement(root, f"{{{ns_ssv}}}Units")
        defs = {u.name: u.baseUnit for d in mds.values() for u in d.unitDefinitions}
        for u in sorted(units):
            unit = ET.SubElement(block, f"{{{ns_ssc}}}Unit", {"name": u})
            b = defs.get(u)
            exps = {k: getattr(b, k) for k in ("kg", "m", "s", "A", "K", "mol", "cd", "rad")} if b else {}
            ET.SubElement(unit, f"{{{ns_ssc}}}BaseUnit", {k: str(v) for k, v in exps.items() if v})
    ET.indent(root)
    pathlib.Path(path).write_text('<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n")


def read_ssv(path):
    """The Real parameter values of an SSV file (fmpy's SSP reader), SI as written."""
    return {k: v for k, v in read_ssv_typed(path).items() if isinstance(v, float)}


def read_ssv_typed(path):
    """Every parameter of an SSV file as written: Boolean as bool, Integer as int, Real as
    float (SI)."""
    from fmpy.ssp.ssd import read_ssv as fmpy_read_ssv

    typed = {"Boolean": lambda v: v.strip().lower() in ("true", "1"), "Integer": int, "Real": float}
    return {p.name: typed[p.type](p.value) for p in fmpy_read_ssv(str(path)).parameters}


def figure(path, data, vessel, params, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    p = np.arange(10.0, 160.0 + 1e-9, 2.0)
    passive = np.array([vessel.steady(params, x, passive=True)["d_um"] for x in p])
    active = np.array([vessel.steady(params, x)["d_um"] for x in p])
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4))
    for d, sd, fmt, color, label in ((data.passive, data.passive_sd, "s", "tab:blue", "data, Ca²⁺-free"),
                                     (data.active, data.active_sd, "o", "tab:red", "data, active")):
        ok = np.isfinite(d)
        if ok.any():
            ax.errorbar(data.pressure[ok], d[ok], yerr=sd[ok], fmt=fmt, color=color, label=label)
    ax.plot(p, passive, color="tab:blue", label="fit, passive")
    ax.plot(p, active, color="tab:red", label="fit, active")
    ax.set(xlabel="pressure [mmHg]", ylabel="inner diameter [µm]", title=title)
    ax.legend(fontsize=8)
    bx.plot(p, 100 * (1 - active / passive), color="k", label="fit")
    both = np.isfinite(data.active) & np.isfinite(data.passive)
    if both.any():  # tone needs both diameters at a pressure
        bx.plot(data.pressure[both], 100 * (1 - data.active[both] / data.passive[both]), "o", color="tab:red",
                label="data")
    bx.set(xlabel="pressure [mmHg]", ylabel="tone [% of passive diameter]")
    bx.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def calibrate(data_path, passive_names, active_names, name, out, base_ssv=None, starts=3, seed=1,
              fmu=FMU, checks=True, log=print, start=None, fixed=None):
    """The whole calibration: fits, identifiability, checks, outputs. Returns the report.
    `base_ssv`: a parameter set the fit starts from and keeps; `fixed`: parameter values
    set and kept (over the FMU's defaults and `base_ssv`); `start`: start values of
    fitted parameters."""
    vessel = SteadyVessel(fmu)
    data = Data.read(data_path)
    rng = np.random.default_rng(seed)
    for n in list(passive_names) + list(active_names):
        vessel.bounds(n)  # a clear error for a name that is not a fittable parameter
    base = {n: vessel.default(n) for n in set(passive_names) | set(active_names)}
    if base_ssv:
        base.update(read_ssv(base_ssv))
    for n, value in {**(fixed or {}), **(start or {})}.items():
        lo, hi = vessel.bounds(n)
        if not lo <= value <= hi:
            raise ValueError(f"start value {n} = {value} is outside the FMU's range [{lo}, {hi}]")
        base[n] = value
    report = {"data": str(data_path), "name": name, "fixed": {}}
    # the passive wall first, then the tone with the wall fixed
    for stage, names, passive in (("passive", passive_names, True), ("active", active_names, False)):
        if not names:
            continue
        log(f"{stage}: {', '.join(names)}")
        values, unidentified_values, cost = fit_stage(vessel, data, base, names, passive, starts, rng, log)
        base.update(values)
        base.update(unidentified_values)
        report["fixed"].update(unidentified_values)
        report[f"{stage}_cost"] = cost
    report["parameters"] = base
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for i, p in enumerate(data.pressure):
        row = {"pressure_mmHg": p}
        for kind, d, sd in (("passive", data.passive, data.passive_sd), ("active", data.active, data.active_sd)):
            if math.isfinite(d[i]):
                m = vessel.steady(base, p, passive=kind == "passive")["d_um"]
                row.update({f"{kind}_data_um": d[i], f"{kind}_sd_um": sd[i], f"{kind}_model_um": m,
                            f"{kind}_residual_sd": (m - d[i]) / sd[i]})
        rows.append(row)
    keys = sorted({k for r in rows for k in r}, key=lambda k: (k != "pressure_mmHg", k))
    with open(out / f"{name}_residuals.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    report["residuals"] = rows
    report["within_sd"] = all(abs(r.get(f"{k}_residual_sd", 0.0)) <= 1.0 for r in rows for k in ("passive", "active"))
    if checks:
        _, _, jump, at, switches = smoothness(vessel, base)
        report["smoothness"] = {"largest_jump": jump, "at_mmHg": at, "switches": switches, "ok": not switches}
        verdict = "ok" if not switches else "FAILED: a switch, not a smooth curve, at " + ", ".join(
            f"{a:g}-{a + SMOOTH_STEP:g} mmHg ({100 * j:.1f} %, {100 * sh:.0f} % of it in one half of the interval)"
            for a, j, sh in switches)
        log(f"smoothness: largest step {100 * jump:.2f} % per {SMOOTH_STEP:g} mmHg at {at:g} mmHg ({verdict})")
        st = stability(vessel, base, STABILITY_PRESSURES)
        report["stability"] = st
        worst = max(r["rel_difference"] for r in st)
        report["stability_ok"] = worst <= 1e-3
        report["settling_s"] = max(r["settling_s"] for r in st)
        log(f"stability: settled within {worst:.1e} of the initial state; settling time up to {report['settling_s']:.1f} s")
        report["ok"] = report["smoothness"]["ok"] and report["stability_ok"]
    write_ssv(out / f"{name}.ssv", name, f"Fitted to {pathlib.Path(data_path).name} by python/calibrate.py",
              {k: v for k, v in base.items() if vessel.variables[k].type == "Real"}, vessel.md)
    figure(out / f"{name}.png", data, vessel, base, name)
    (out / f"{name}_report.json").write_text(json.dumps(report, indent=1, default=float))
    return report


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("data", help="CSV: pressure_mmHg, passive_d_um, active_d_um[, passive_sd_um, active_sd_um, source]")
    ap.add_argument("--passive", default="r_outer_lf,c,k1,k2", help="passive wall parameters to fit (FMI names, comma-separated; '' for none)")
    ap.add_argument("--active", default="chi5_k,n_amp_max", help="active parameters to fit ('' for none)")
    ap.add_argument("--base", help="an SSV parameter set to start from (e.g. presets/baseline.ssv)")
    ap.add_argument("--name", default="fitted_vessel")
    ap.add_argument("--out", default=str(ROOT / "target" / "calibration"))
    ap.add_argument("--set", default="", help="parameters set and kept, e.g. chi6_n=4")
    ap.add_argument("--start", default="", help="start values of fitted parameters, e.g. chi6_n=3,chi6_k=0.8")
    ap.add_argument("--starts", type=int, default=3)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--fmu", default=str(FMU))
    ap.add_argument("--no-checks", action="store_true", help="skip the smoothness and stability checks")
    a = ap.parse_args(argv)
    split = lambda s: [x for x in s.split(",") if x]
    try:
        values = lambda s: {k: float(v) for k, v in (x.split("=", 1) for x in split(s))}
        report = calibrate(a.data, split(a.passive), split(a.active), a.name, a.out, a.base, a.starts, a.seed,
                           a.fmu, not a.no_checks, start=values(a.start), fixed=values(a.set))
    except (ValueError, ModelError, FileNotFoundError) as e:
        print(f"calibrate: {e}", file=sys.stderr)
        return 2
    print(f"wrote {a.out}/{a.name}.ssv, _residuals.csv, .png, _report.json")
    for k, v in report["parameters"].items():
        print(f"  {k} = {v:.6g}")
    print(f"within the data's SD at every point: {report['within_sd']}")
    return 0 if report.get("ok", True) else 1


if __name__ == "__main__":
    sys.exit(main())
