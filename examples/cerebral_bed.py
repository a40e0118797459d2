"""The cerebral beds of the whole-body loop (examples/whole_body.py), each between the
aortic and the vena-caval pressure, behind one interface (`size`, `start`, `step`,
`flows`, `sample`, `close`):

- `VesselBed`: one myogenic generation in one FMU, n_parallel vessels of a preset,
  SEGMENT_LENGTH long, ending in the FMU's Windkessel (the microcirculation);
- `GenerationsBed` (issue 16 §3): generations in series, each one FMU with its preset and
  n_parallel, joined by the junction solve of examples/network.py, the last ending in its
  Windkessel. `GENERATIONS` gives the human cortical tree from published morphometry
  (data/morphometry_human_cerebral_arteries.csv); docs/model-card.md §5b says how it is
  sized and how the rat data are carried over.
- `BedFMU` (issue 27): the human cerebral bed as one FMU (target/fmu/cerebral_bed.fmu,
  networks/cerebral_bed.yaml: these generations in one network with the skull, the
  tissue and the signals), sized in its file; `values` set its switches.

Pressures in mmHg and flows in mL/s at this interface; SI at the FMU's.
"""

import math
import pathlib
import sys

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import network  # noqa: E402
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "python"))
from calibrate import read_ssv, read_ssv_typed, write_ssv  # noqa: E402

MMHG = 133.322  # Pa
ML = 1e-6  # m3
ROOT = pathlib.Path(__file__).resolve().parents[1]
FMU = ROOT / "target" / "fmu" / "SelfRegulatedVessel.fmu"
TO_SI = MMHG / ML  # mmHg s/mL -> Pa s/m3

SEGMENT_LENGTH = 5e-3  # m: the single-generation bed's pial arteries, in series length
BED_COMPLIANCE = 0.02  # mL/mmHg: the cerebral microcirculation's (Windkessel C)

# The bed's generations, upstream to downstream (data/morphometry_human_cerebral_arteries.csv).
# The pial arteries are sized like the single-generation bed (GenerationsBed.size): they
# hold UPSTREAM_SHARE of the bed's resistance, the share of the arteries upstream of the
# 20-70 um arterioles in the rat cortex (Harper et al. 1984). The arterioles below them
# are the human cortex's: diameters and supplied areas of the meningeal arteries from
# Nonaka et al. (2003, Neuropathology, doi 10.1046/j.1440-1789.2003.00487.x), counts from
# those areas over the cortical surface of both hemispheres (2 x 973 cm2, Van Essen et al.
# 2012, Cereb Cortex 22:2241), the penetrating arterioles' count from Murray's cube law
# (Murray 1926) at their 30-40 um, their length the rat's (0.8-1 mm, Acta Anat Sinica).
# The Windkessel after them is the capillaries and veins.
CORTEX_MM2 = 2 * 973e2
GENERATIONS = [
    # name, diameter [um], count (None: sized), length [m], myogenic
    ("pial", 200.0, None, SEGMENT_LENGTH, True),
    ("precortical", 60.0, CORTEX_MM2 / 1.0, 1e-3, True),
    ("penetrating", 35.0, CORTEX_MM2 / 1.0 * (60.0 / 35.0) ** 3, 1e-3, True),
]
# morphometric count of the pial generation, for comparison with the sized one: one
# distributing artery (about 200 um) per 3.5 x 2.0 mm of cortex (Nonaka et al. 2003)
PIAL_COUNT_MORPHOMETRIC = CORTEX_MM2 / (3.5 * 2.0)
UPSTREAM = 1  # generations upstream of the 20-70 um arterioles
UPSTREAM_SHARE = 0.475  # their share of the cortical resistance at 40-180 mmHg: 45-50 %
REFERENCE_MMHG = 50.0  # a generation's diameter is its preset's active one at 50 mmHg


def preset_values(preset):
    """A preset's parameters (SI) from its SSV file (a path under presets/)."""
    return read_ssv(ROOT / "presets" / preset)


class VesselBed:
    """One myogenic generation: n_parallel vessels of `preset` in one FMU, SEGMENT_LENGTH
    long, ending in its Windkessel, sized so that the segment takes `segment_drop` of the
    arterial-venous pressure drop at rest."""

    def __init__(self, preset, segment_drop, fmu=FMU, options=None, volume_rest=None):
        md = read_model_description(str(fmu))
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.md, self.unzipped = md, extract(str(fmu))
        self.preset, self.segment_drop = preset, segment_drop
        # FMU parameters beyond the preset (name: value as bool, int or float), set at start
        self.options = options or {}
        # the bed's lumen volume at rest [mL]: the segment is then as long as it must be to
        # hold it (size), instead of SEGMENT_LENGTH
        self.volume_rest = volume_rest
        self.fmu = None
        self.generations = ["segment"]

    def _slave(self, name, values):
        """A new FMU instance in initialization mode with the preset, SEGMENT_LENGTH and
        `values` (SI) set."""
        md = self.md
        f = FMU2Slave(guid=md.guid, unzipDirectory=self.unzipped,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        f.instantiate()
        f.setupExperiment(startTime=0.0)
        f.enterInitializationMode()
        values = {**preset_values(self.preset), "length": SEGMENT_LENGTH, **values}
        f.setReal([self.vr[k] for k in values], list(values.values()))
        return f

    def size(self, p_ao, p_vc, q_bed):
        """n_parallel and the Windkessel for a bed flow q_bed at these pressures."""
        p_wk = p_vc + (1 - self.segment_drop) * (p_ao - p_vc)

        def one_vessel(length):
            """One vessel's steady flow [mL/s], lumen volume [mL] and mean wall shear [Pa]
            with p_in = p_ao and p_out = p_wk (active)."""
            f = self._slave("sizing", {"p_in": p_ao * MMHG, "p_out": p_wk * MMHG, "length": length})
            f.exitInitializationMode()
            q1, vol, tau = f.getReal([self.vr[k] for k in ("q_in", "volume", "wall_shear")])
            f.terminate()
            f.freeInstance()
            return q1 / ML, vol / ML, tau

        length = SEGMENT_LENGTH
        q1, vol, tau = one_vessel(length)
        if self.volume_rest is not None:
            # at a given drop the steady pressure profile along z/L does not depend on L
            # (friction only; convection is 1e-4 of it here): one vessel's flow is ∝ 1/L,
            # so the count is ∝ L and the bed's volume ∝ L²
            length *= (self.volume_rest / (vol * q_bed / q1)) ** 0.5
            q1, vol, tau = one_vessel(length)
        r_vb = (p_wk - p_vc) / q_bed  # mmHg s/mL
        return {"q_bed": q_bed, "n": q_bed / q1, "r_vb": r_vb * TO_SI, "length": length,
                "z_art": 0.01 * r_vb * TO_SI, "c_wk": BED_COMPLIANCE * ML / MMHG, "volume": vol * q_bed / q1, "shear": tau}

    def start(self, sizing, p_ao, p_vc, active):
        s = sizing
        f = self._slave("cerebral_bed", {"n_parallel": s["n"], "length": s.get("length", SEGMENT_LENGTH),
                                         "z_art": s["z_art"], "r_vb": s["r_vb"],
                                         "c_wk": s["c_wk"], "p_in": p_ao * MMHG,
                                         "p_venous": p_vc * MMHG})
        flags = {"windkessel": True, "active": active,
                 **{k: v for k, v in self.options.items() if isinstance(v, bool)}}
        ints = {k: v for k, v in self.options.items() if isinstance(v, int) and not isinstance(v, bool)}
        reals = {k: float(v) for k, v in self.options.items() if isinstance(v, float)}
        f.setBoolean([self.vr[k] for k in flags], list(flags.values()))
        if ints:
            f.setInteger([self.vr[k] for k in ints], list(ints.values()))
        if reals:
            f.setReal([self.vr[k] for k in reals], list(reals.values()))
        f.exitInitializationMode()
        self.fmu, self.sizing = f, sizing

    def step(self, t, h, start, end):
        """From t to t + h with (p_ao, p_vc) ramping from `start` to `end`."""
        vr = self.vr
        self.fmu.setReal([vr["p_in"], vr["p_venous"]], [start[0] * MMHG, start[1] * MMHG])
        self.fmu.setRealInputDerivatives(
            [vr["p_in"], vr["p_venous"]], [1, 1],
            [(end[0] - start[0]) * MMHG / h, (end[1] - start[1]) * MMHG / h])
        self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)

    def flows(self):
        """Bed inflow and venous outflow [mL/s], lumen volume [mL], Windkessel pressure."""
        q_in, q_ven, vol, p_wk = self.fmu.getReal(
            [self.vr[n] for n in ("q_in", "q_venous", "volume", "p_wk")])
        return {"in": q_in / ML, "ven": q_ven / ML, "vol": vol / ML, "p_wk": p_wk / MMHG}

    def sample(self):
        """Each generation's mean inner diameter [um] and outlet pressure [mmHg]."""
        d, p_out = self.fmu.getReal([self.vr["d_inner_mean"], self.vr["p_outlet"]])
        return [d * 1e6], [p_out / MMHG]

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


BED_FMU = ROOT / "target" / "fmu" / "cerebral_bed.fmu"


def _surge_data():
    """Cassaglia et al. 2008 (data/sympathetic_cerebral.csv): the MAP rise [%] of their
    mechanical hypertension and the cervical sympathetic activity's rise [%] with it."""
    import csv
    with open(ROOT / "data" / "sympathetic_cerebral.csv") as f:
        rows = {r["quantity"]: float(r["value"]) for r in csv.DictReader(f)
                if r["dataset"] == "cassaglia_2008" and r["condition"].startswith("mechanical")}
    return rows["MAP change [%]"], rows["SNA change [%]"]


SURGE_MAP_RISE, SURGE_SNA_RISE = _surge_data()
# The whole-body rule's mean pressure: the aortic pressure through a first-order lag of
# this time constant [s] (a choice: the nerves follow the beat-averaged pressure within
# seconds; the data give steady levels only)
SURGE_TAU = 2.0


def sympathetic_activity(map_mmhg, map_rest):
    """The sympathetic input the whole-body rule gives at mean pressure `map_mmhg` (issue
    27 §4; docs/model-card-network.md §7i): none at or below rest (the nerves did not fire
    in hypotension, 9 of 10 lambs), rising in proportion to the rise of MAP above rest,
    1 at Cassaglia et al.'s surge (MAP +43 %, the activity +53 %, taken as the activity of
    the stimulation the gains are fitted to)."""
    return max(0.0, map_mmhg / map_rest - 1.0) / (SURGE_MAP_RISE / 100.0)


class BedFMU:
    """The cerebral bed FMU between the aortic and the vena-caval pressure (its ports
    p_arterial and p_venous), its FMU parameters `values` (SI; Booleans as bool) set at
    start. Its size is its file's: `size` reports the flow it carries at rest.
    `surge_rule`: its `sympathetic` input follows `sympathetic_activity` of the aortic
    pressure (lagged by SURGE_TAU) against the pressure it starts at."""

    GENERATIONS = ["pial", "precortical", "penetrating"]

    def __init__(self, fmu=BED_FMU, values=None, surge_rule=False):
        md = read_model_description(str(fmu))
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.md, self.unzipped = md, extract(str(fmu))
        self.values = values or {}
        self.fmu = None
        self.generations = list(self.GENERATIONS)
        self.surge_rule, self.map_rest, self.map_lagged = surge_rule, None, None

    def _slave(self, p_ao, p_vc):
        md = self.md
        f = FMU2Slave(guid=md.guid, unzipDirectory=self.unzipped,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="cerebral_bed")
        f.instantiate()
        f.setupExperiment(startTime=0.0)
        f.enterInitializationMode()
        flags = {k: v for k, v in self.values.items() if isinstance(v, bool)}
        reals = {"p_arterial": p_ao * MMHG, "p_venous": p_vc * MMHG,
                 **{k: float(v) for k, v in self.values.items() if not isinstance(v, bool)}}
        if flags:
            f.setBoolean([self.vr[k] for k in flags], list(flags.values()))
        f.setReal([self.vr[k] for k in reals], list(reals.values()))
        f.exitInitializationMode()
        return f

    def size(self, p_ao, p_vc, q_bed):
        """The bed's own steady flow at these pressures [mL/s] (its sizing is its file's)."""
        f = self._slave(p_ao, p_vc)
        q = f.getReal([self.vr["cbf"]])[0] / ML
        f.terminate()
        f.freeInstance()
        return {"q_bed": q, "c_wk": 0.0}

    def start(self, sizing, p_ao, p_vc, active):
        if not active:
            raise ValueError("the bed FMU has no passive form yet")
        self.fmu, self.sizing = self._slave(p_ao, p_vc), sizing
        self.map_rest = self.map_lagged = p_ao

    def step(self, t, h, start, end):
        """From t to t + h with (p_ao, p_vc) ramping from `start` to `end`."""
        if self.surge_rule:
            self.map_lagged += (0.5 * (start[0] + end[0]) - self.map_lagged) * (1.0 - math.exp(-h / SURGE_TAU))
            s = sympathetic_activity(self.map_lagged, self.map_rest)
            self.fmu.setReal([self.vr["sympathetic"]], [s])
        vr = [self.vr["p_arterial"], self.vr["p_venous"]]
        self.fmu.setReal(vr, [start[0] * MMHG, start[1] * MMHG])
        self.fmu.setRealInputDerivatives(
            vr, [1, 1], [(end[0] - start[0]) * MMHG / h, (end[1] - start[1]) * MMHG / h])
        self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)

    def flows(self):
        """Bed inflow and outflow (venous blood and absorbed CSF) [mL/s], the blood and
        CSF it holds [mL]."""
        names = ("cbf", "q_venous", "penetrating.q_csf_absorbed", "blood_volume", "v_csf")
        q_in, q_ven, q_csf, vol, v_csf = self.fmu.getReal([self.vr[n] for n in names])
        return {"in": q_in / ML, "ven": (q_ven + q_csf) / ML, "vol": (vol + v_csf) / ML, "p_wk": 0.0}

    def sample(self):
        """Each generation's mean inner diameter [um] and outlet pressure [mmHg]."""
        names = [f"{g}.d_mean" for g in self.generations] + [f"{g}.p_out" for g in self.generations]
        out = self.fmu.getReal([self.vr[n] for n in names])
        n = len(self.generations)
        return [d * 1e6 for d in out[:n]], [p / MMHG for p in out[n:]]

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


# The whole brain's tissue for a bed that carries the cerebral flow (issue 19's tissue
# compartment; data/metabolic_cerebral.csv, data/morphometry_human_cerebral_arteries.csv):
# 717 mL/min of CBF at a perfusion of about 58 mL/min/100 mL (Zarrinkoob et al. 2015:
# 55 and 61 in men and women) is about 1240 mL of brain; its CMRO2 at 156 umol/100 g/min
# (Sokoloff, 3.49 mL O2/100 g/min at 22.4 mL/mmol); capillary and venous blood 3 % of it
# (a choice).
BRAIN_ML = 717.0 / 58.0 * 100.0
# The metabolic signal fitted to the human CBF response to isocapnic hypoxia (Harris et al.
# 2013: x1.154 at PaO2 52 mmHg) by examples/fit_metabolic.py on this bed: the actin
# pathway, n = 8 and g = 1 chosen (a shallower n or the LC20 pathway cannot reach the
# response, or only with the signal near saturation at rest), K fitted
# (docs/model-card-metabolic.md §7).
# Its time constant is fitted (fit_metabolic.py --tau) so that the bed's CBF after a step
# of the arterial PO2 from 95 to 52 mmHg rises with Harris et al.'s rate constant,
# 0.0035 s-1 (their 185 s delay is not modelled).
# Both fitted signal sets are SSP parameter sets in presets/signals/, written by their fit
# scripts (--write), for any SSP tool to apply on top of a vessel preset.
SIGNALS = ROOT / "presets" / "signals"


def write_signal_set(name, description, values):
    """A fitted signal set `values` (SI; bool, int or float) as presets/signals/<name>.ssv,
    with the units of the packed FMU's model description (the fit scripts' --write)."""
    path = SIGNALS / f"{name}.ssv"
    path.parent.mkdir(parents=True, exist_ok=True)
    write_ssv(path, name, description, values, read_model_description(str(FMU)))
    print("wrote", path)


def write_bed_set(name, description, values):
    """A parameter set of the bed FMU `values` (its names, SI) fitted through it, as
    presets/signals/<name>.ssv with the units of its model description (--write)."""
    path = SIGNALS / f"{name}.ssv"
    write_ssv(path, name, description, values, read_model_description(str(BED_FMU)))
    print("wrote", path)


METABOLIC_FIT = read_ssv_typed(SIGNALS / "metabolic_harris_2013.ssv")
# The shear signal fitted to the flow-induced constriction of the isolated rat MCA (Bryan et
# al. 2001: 8 % at 20 dyn/cm2) by examples/fit_shear.py at 85 mmHg: the PKC pathway, n = 2
# and g = 1 chosen (g < 1 or the ROK pathway cannot reach the datum), K fitted
# (docs/model-card-shear.md §3).
SHEAR_FIT = read_ssv_typed(SIGNALS / "shear_bryan_2001.ssv")
# The CO2 signal fitted to the awake human CBF reactivity (3.65 %/mmHg) on the path bed by
# examples/fit_co2.py: actin, g = 1, n = 16 chosen (no shallower n reaches the datum), K
# fitted (docs/model-card-co2.md).
CO2_FIT = read_ssv_typed(SIGNALS / "co2_awake.ssv")
BRAIN_TISSUE = {"metabolic": True, "tissue": True,
                "cmro2": 156e-3 * 22.4 / 100.0 * BRAIN_ML / 60.0 * 1e-6,  # mmol x mL/mmol, m3 O2/s
                "tissue_volume": BRAIN_ML * 1e-6, "tissue_blood_volume": 0.03 * BRAIN_ML * 1e-6}

# The brain's arteriolar blood volume: 0.96 +/- 0.18 mL/100 mL of human grey matter (Hua
# et al. 2009, data/blood_volume_cerebral.csv), over the brain of BRAIN_ML. A bed whose one
# generation carries the arteries' share of the drop in SEGMENT_LENGTH holds 0.19 mL and
# has a wall shear of 50 Pa, which saturates the shear signal at every pressure; the "path"
# beds make the segment as long as the pial path must be to hold the measured volume, and
# the shear follows (6.5 Pa; the in vivo arteriolar range is 1-5 Pa, Reneman & Hoeks 2008;
# docs/model-card-shear.md §4).
ARTERIOLAR_VOLUME = 0.96e-2 * BRAIN_ML  # mL


class GenerationsBed:
    """`generations` in series (name, diameter [um], count or None, length [m], myogenic),
    each n_parallel vessels of `preset` scaled to its diameter, joined at junctions by
    examples/network.py; the last ends in the bed's Windkessel (the capillaries and veins)."""

    def __init__(self, preset, generations=GENERATIONS, fmu=FMU, options=None):
        self.fmu_path, self.preset, self.gens = fmu, preset, generations
        # FMU parameters beyond the preset for every generation (issue 19's signals: each
        # generation carries the bed's flow, so each has the whole tissue), set at start
        self.options = options or {}
        self.generations = [g[0] for g in generations]
        self.base = preset_values(preset)
        md = read_model_description(str(fmu))
        start = {v.name: v.start for v in md.modelVariables}
        self.r_ref = self.base.get("r_outer_lf", float(start["r_outer_lf"]))
        self.d_ref = self._reference_diameter()
        self.net = None

    def _vessel(self, k, n, active, frm, to, options=None):
        name, d, _, length, myogenic = self.gens[k]
        # the preset's wall and tone scaled to the diameter (thickness_ratio is a
        # ratio: the wall's stretches at a pressure, and so its relative shape, keep)
        return {"name": name, "preset": self.preset.removesuffix(".ssv"), "from": frm, "to": to,
                "length": length, "n_parallel": n,
                "parameters": {**(options or {}), "r_outer_lf": self.r_ref * d * 1e-6 / self.d_ref,
                               "active": bool(active and myogenic)}}

    def _reference_diameter(self):
        """The preset's active inner diameter [m] at REFERENCE_MMHG without flow."""
        p = REFERENCE_MMHG * MMHG
        net = network.Network({"inlet": "a", "outlets": {"b": {"pressure": p}}, "vessels": [
            {"name": "ref", "preset": self.preset.removesuffix(".ssv"), "from": "a", "to": "b"}]},
            fmu=self.fmu_path)
        net.steady_state(p)
        d = net.outputs(["d_inner_mean"])[0][0]
        net.close()
        return d

    def _description(self, ks, counts, active, windkessel=None, p_end=None, options=None):
        """The generations ks in series from node g{ks[0]} (the last to a pressure p_end
        or into the Windkessel), each with `options`."""
        vessels = [self._vessel(k, counts[k], active, f"g{k}", f"g{k + 1}", options) for k in ks]
        end = f"g{ks[-1] + 1}"
        out = {"windkessel": windkessel} if windkessel else {"pressure": p_end}
        return {"inlet": f"g{ks[0]}", "vessels": vessels, "outlets": {end: out}}

    @staticmethod
    def _secant(f, x0, x1, tol=1e-10, max_iter=40):
        """A root of f by the secant method in log x (x > 0)."""
        import math
        u0, u1 = math.log(x0), math.log(x1)
        f0, f1 = f(x0), f(x1)
        for _ in range(max_iter):
            if abs(f1) < tol:
                return math.exp(u1)
            u0, u1, f0 = u1, u1 - f1 * (u1 - u0) / (f1 - f0), f1
            f1 = f(math.exp(u1))
        raise RuntimeError("bed sizing: no convergence")

    def size(self, p_ao, p_vc, q_bed):
        """The pial arteries' count and the Windkessel's resistance such that, at rest
        (tone on), the bed carries q_bed and the generations upstream of the precortical
        arterioles hold UPSTREAM_SHARE of its resistance."""
        counts = [g[2] for g in self.gens]
        p_mid = p_vc + (1.0 - UPSTREAM_SHARE) * (p_ao - p_vc)
        wk = {"z_art": 0.0, "r_vb": 0.0, "c_wk": BED_COMPLIANCE * ML / MMHG, "p_venous": p_vc * MMHG}
        down = list(range(UPSTREAM, len(self.gens)))
        net = network.Network(self._description(down, counts, True, windkessel=wk), fmu=self.fmu_path)

        def q_down(r_vb):  # mL/s through the downstream generations from p_mid
            wk.update(r_vb=r_vb * TO_SI, z_art=0.01 * r_vb * TO_SI)
            net.steady_state(p_mid * MMHG)
            return net.flows[0][0] / ML

        r_vb = self._secant(lambda r: q_down(r) / q_bed - 1.0, 0.5 * (p_mid - p_vc) / q_bed,
                            0.4 * (p_mid - p_vc) / q_bed)
        net.close()
        up = list(range(UPSTREAM))
        desc = self._description(up, counts, True, p_end=p_mid * MMHG)
        net = network.Network(desc, fmu=self.fmu_path)

        def q_up(n0):
            desc["vessels"][0]["n_parallel"] = n0
            net.steady_state(p_ao * MMHG)
            return net.flows[0][0] / ML

        counts[0] = self._secant(lambda n: q_up(n) / q_bed - 1.0, 300.0, 3000.0)
        net.close()
        return {"q_bed": q_bed, "counts": counts, "r_vb": r_vb * TO_SI, "z_art": 0.01 * r_vb * TO_SI,
                "c_wk": BED_COMPLIANCE * ML / MMHG}

    def start(self, sizing, p_ao, p_vc, active):
        s = sizing
        wk = {"z_art": s["z_art"], "r_vb": s["r_vb"], "c_wk": s["c_wk"], "p_venous": p_vc * MMHG}
        desc = self._description(list(range(len(self.gens))), s["counts"], active, windkessel=wk,
                                 options=self.options)
        self.net = network.Network(desc, fmu=self.fmu_path)
        self.net.steady_state(p_ao * MMHG)
        self.end = f"g{len(self.gens)}"
        self.sizing = sizing

    def step(self, t, h, start, end):
        """From t to t + h with (p_ao, p_vc) ramping from `start` to `end` (the junction
        pressures by the master's implicit solve)."""
        net = self.net
        net.p_inlet, net.p_outlets = start[0] * MMHG, {self.end: start[1] * MMHG}
        net.step(h, end[0] * MMHG, {self.end: end[1] * MMHG})

    def flows(self):
        out = self.net.outputs(["q_in", "q_venous", "volume", "p_wk"])
        return {"in": out[0][0] / ML, "ven": out[-1][1] / ML, "vol": out[:, 2].sum() / ML,
                "p_wk": out[-1][3] / MMHG}

    def sample(self):
        out = self.net.outputs(["d_inner_mean", "p_outlet"])
        return list(out[:, 0] * 1e6), list(out[:, 1] / MMHG)

    def close(self):
        self.net.close()
