"""A network of vessel FMUs joined at junctions by mass conservation, driven by fmpy.

The network is declared as data (a dict, or the same as JSON):

    {"inlet": "root",                       # the node whose pressure is given
     "vessels": [
        {"name": "parent", "preset": "second_group", "from": "root", "to": "j"},
        {"name": "left", "preset": "baseline", "from": "j", "to": "out",
         "length": 1e-3, "n_parallel": 1, "parameters": {"active": True}},
        ...],
     "outlets": {"out": {"pressure": 30 * MMHG}}}  # or {"windkessel": {"z_art": ..,
                                                    #   "r_vb": .., "c_wk": .., "p_venous": ..}}

Each vessel is one FMU instance (a preset from presets/*.ssv, then its own parameters).
A node that is neither the inlet nor an outlet is a junction: its pressure is an unknown,
and the flows out of the vessels that end there equal the flows into those that start
there. An outlet ends its vessel at a given pressure or in the FMU's own Windkessel.

Coupling (docs/model-card.md §5a): an implicit junction solve per communication step.
Every vessel's step from t to t + h takes its port pressures as inputs that move linearly
from their values at t to the unknown end values (fmi2SetRealInputDerivatives); the
master saves every FMU's state at t (fmi2GetFMUstate), steps, measures the junctions'
flow imbalance at t + h, and corrects the junction pressures by Newton's method, rolling
the FMUs back (fmi2SetFMUstate) and stepping again until every junction balances to a
relative 1e-12 of the network's flow. The Jacobian is assembled from each vessel's 2 × 2
port sensitivity ∂(q_in, q_out)/∂(p_in, p_out) over the step, measured by perturbing
every vessel's two end pressures at once (the instances are independent), and reused
while Newton converges fast. No junction volume is added: mass is conserved at the
junction exactly (to the tolerance) at every communication point, and the scheme is the
vessels' own implicit scheme, so it is stable at any communication step.

    .venv/bin/python examples/network.py      # three generations of a Murray tree
    .venv/bin/python examples/network.py --write-networks   # networks/{bifurcation,murray_tree}.yaml
"""

import pathlib
import sys

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.ssp.ssd import read_ssv

MMHG = 133.322  # Pa
ROOT = pathlib.Path(__file__).resolve().parents[1]
FMU = ROOT / "target" / "fmu" / "SelfRegulatedVessel.fmu"
PRESETS = ROOT / "presets"


def preset(name):
    """A preset's parameters (SI), from its SSV file."""
    return {p.name: float(p.value) for p in read_ssv(str(PRESETS / f"{name}.ssv")).parameters}


class Network:
    """Vessel FMUs joined at junctions; see the module docstring for the description."""

    def __init__(self, description, fmu=FMU, tol=1e-12):
        self.desc = description
        self.tol = tol
        self.md = read_model_description(str(fmu))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.kind = {v.name: v.type for v in self.md.modelVariables}
        self.unzipped = extract(str(fmu))
        self.vessels = description["vessels"]
        self.outlets = description.get("outlets", {})
        nodes = {v["from"] for v in self.vessels} | {v["to"] for v in self.vessels}
        self.junctions = sorted(nodes - {description["inlet"]} - set(self.outlets))
        self.jindex = {j: i for i, j in enumerate(self.junctions)}
        self.fmus = []
        for v in self.vessels:
            s = FMU2Slave(guid=self.md.guid, unzipDirectory=self.unzipped,
                          modelIdentifier=self.md.coSimulation.modelIdentifier,
                          instanceName=v["name"])
            s.instantiate()
            self.fmus.append(s)
        self.jac = None
        self.p_outlets = {}  # outlets' pressures given by the master (step), else described
        self.stats = {"steps": 0, "newton": 0, "jacobians": 0}

    # -- parameters and ports ------------------------------------------------------

    def _parameters(self, v):
        p = dict(preset(v["preset"])) if "preset" in v else {}
        for key in ("length", "n_parallel"):
            if key in v:
                p[key] = v[key]
        p.update(v.get("parameters", {}))
        out = self.outlets.get(v["to"], {})
        if "windkessel" in out:
            p["windkessel"] = True
            p.update({k: out["windkessel"][k] for k in ("z_art", "r_vb", "c_wk")})
        return p

    def _set(self, s, values):
        for name, x in values.items():
            kind = self.kind[name]
            if kind == "Real":
                s.setReal([self.vr[name]], [float(x)])
            elif kind == "Boolean":
                s.setBoolean([self.vr[name]], [bool(x)])
            else:
                s.setInteger([self.vr[name]], [int(x)])

    def _port(self, node, p_nodes, p_inlet, p_outlets=None):
        """Pressure at a node: the inlet's, a junction's, or an outlet's (`p_outlets`
        where it gives the node, else the description's)."""
        if node == self.desc["inlet"]:
            return p_inlet
        if node in self.jindex:
            return p_nodes[self.jindex[node]]
        if p_outlets and node in p_outlets:
            return p_outlets[node]
        out = self.outlets[node]
        return out["pressure"] if "pressure" in out else out["windkessel"]["p_venous"]

    def _ports(self, v, p_nodes, p_inlet, p_outlets=None):
        """(p_in, name, value) inputs of vessel v for node pressures p_nodes."""
        p_in = self._port(v["from"], p_nodes, p_inlet, p_outlets)
        p_end = self._port(v["to"], p_nodes, p_inlet, p_outlets)
        wk = "windkessel" in self.outlets.get(v["to"], {})
        return {"p_in": p_in, ("p_venous" if wk else "p_out"): p_end}

    def _flows(self):
        """(q_in, q_out) of every vessel (q_out: into the Windkessel's venous side when on)."""
        rows = []
        for v, s in zip(self.vessels, self.fmus):
            wk = "windkessel" in self.outlets.get(v["to"], {})
            q_in, q_out, q_ven = s.getReal([self.vr["q_in"], self.vr["q_out"], self.vr["q_venous"]])
            rows.append((q_in, q_ven if wk else q_out))
        return np.array(rows)

    def residual(self, flows):
        """Flow imbalance at each junction: in from the vessels ending there minus out."""
        f = np.zeros(len(self.junctions))
        for (q_in, q_out), v in zip(flows, self.vessels):
            if v["to"] in self.jindex:
                f[self.jindex[v["to"]]] += q_out
            if v["from"] in self.jindex:
                f[self.jindex[v["from"]]] -= q_in
        return f

    def _assemble(self, sens):
        """Junction Jacobian from each vessel's port sensitivities sens[k] =
        [[dq_in/dp_in, dq_in/dp_out], [dq_out/dp_in, dq_out/dp_out]]."""
        n = len(self.junctions)
        a = np.zeros((n, n))
        for v, s in zip(self.vessels, sens):
            i_from, i_to = self.jindex.get(v["from"]), self.jindex.get(v["to"])
            for row, sign, q in ((i_to, 1.0, 1), (i_from, -1.0, 0)):
                if row is None:
                    continue
                if i_from is not None:
                    a[row, i_from] += sign * s[q][0]
                if i_to is not None:
                    a[row, i_to] += sign * s[q][1]
        return a

    # -- initialisation --------------------------------------------------------------

    def _init_all(self, p_nodes, p_inlet):
        """Every FMU reset and initialised to its steady state for these node pressures."""
        for v, s in zip(self.vessels, self.fmus):
            s.reset()
            s.setupExperiment(startTime=0.0)
            s.enterInitializationMode()
            self._set(s, self._parameters(v))
            self._set(s, self._ports(v, p_nodes, p_inlet))
            s.exitInitializationMode()
        return self._flows()

    def steady_state(self, p_inlet, guess=None, max_iter=50):
        """The network's steady state built from single-vessel steady states: junction
        pressures by Newton's method on the junction balances (each evaluation initialises
        every FMU to its steady state). Leaves every FMU initialised there."""
        p = np.array(guess if guess is not None else self._guess(p_inlet), dtype=float)
        for _ in range(max_iter):
            flows = self._init_all(p, p_inlet)
            f = self.residual(flows)
            scale = np.abs(flows).max()
            if len(p) == 0 or np.abs(f).max() <= 1e-12 * scale:
                break
            a = np.zeros((len(p), len(p)))
            for j in range(len(p)):
                dp = 1e-6 * max(abs(p[j]), MMHG)
                q = p.copy()
                q[j] += dp
                a[:, j] = (self.residual(self._init_all(q, p_inlet)) - f) / dp
            p = p - np.linalg.solve(a, f)
        else:
            raise RuntimeError("network steady state: no convergence")
        self._init_all(p, p_inlet)
        self.p, self.p_inlet, self.t, self.p_outlets = p, p_inlet, 0.0, {}
        self.flows = self._flows()
        return p

    def _guess(self, p_inlet):
        """Junction pressures between the inlet and the lowest outlet, by depth."""
        outs = [self._port(o, [], p_inlet) for o in self.outlets]
        low = min(outs) if outs else 0.0
        depth = {self.desc["inlet"]: 0}
        for _ in self.vessels:
            for v in self.vessels:
                if v["from"] in depth:
                    depth[v["to"]] = depth[v["from"]] + 1
        dmax = max(depth.values())
        return [p_inlet - (p_inlet - low) * depth[j] / (dmax + 1) for j in self.junctions]

    # -- time stepping -------------------------------------------------------------

    def _step_all(self, t, h, p_end, p_inlet_end, p_outlets_end=None):
        """Every FMU from its state at t (restored) to t + h, ports ramping to p_end."""
        for v, s, st in zip(self.vessels, self.fmus, self.saved):
            s.setFMUstate(st)
            start = self._ports(v, self.p, self.p_inlet, self.p_outlets)
            end = self._ports(v, p_end, p_inlet_end, p_outlets_end)
            self._set(s, start)
            names = list(start)
            s.setRealInputDerivatives([self.vr[n] for n in names], [1] * len(names),
                                      [(end[n] - start[n]) / h for n in names])
            s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        self.stats["steps"] += 1
        return self._flows()

    def _sensitivities(self, t, h, p_end, p_inlet_end, p_outlets_end, base):
        """Each vessel's ∂(q_in, q_out)/∂(end p_in, end p_out) over this step: two extra
        steps of every vessel, one with every end inlet pressure raised, one with every
        end outlet pressure raised."""
        dp = 1e-4 * MMHG
        sens = np.zeros((len(self.vessels), 2, 2))
        for col in range(2):
            for v, s, st in zip(self.vessels, self.fmus, self.saved):
                s.setFMUstate(st)
                start = self._ports(v, self.p, self.p_inlet, self.p_outlets)
                end = self._ports(v, p_end, p_inlet_end, p_outlets_end)
                names = list(start)
                end[names[col]] += dp
                self._set(s, start)
                s.setRealInputDerivatives([self.vr[n] for n in names], [1] * len(names),
                                          [(end[n] - start[n]) / h for n in names])
                s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            sens[:, :, col] = (self._flows() - base) / dp
        self.stats["jacobians"] += 1
        return sens

    def step(self, h, p_inlet_end, p_outlets_end=None):
        """One communication step to t + h with the inlet at p_inlet_end and the outlets
        given in p_outlets_end (node: pressure) at their end values, each ramping from
        its value at t; an outlet given once keeps its last value until given again, the
        others are as described."""
        t = self.t
        p_outlets_end = {**self.p_outlets, **(p_outlets_end or {})}
        self.saved = [s.getFMUstate() for s in self.fmus]
        p = self.p.copy()
        flows = self._step_all(t, h, p, p_inlet_end, p_outlets_end)
        scale = max(np.abs(flows).max(), 1e-300)
        f = self.residual(flows)
        rate = None
        for it in range(30):
            if len(p) == 0 or np.abs(f).max() <= self.tol * scale:
                break
            if self.jac is None or (rate is not None and rate > 0.1):
                self.jac = self._assemble(
                    self._sensitivities(t, h, p, p_inlet_end, p_outlets_end, flows))
            p = p - np.linalg.solve(self.jac, f)
            flows = self._step_all(t, h, p, p_inlet_end, p_outlets_end)
            f_new = self.residual(flows)
            rate = np.abs(f_new).max() / max(np.abs(f).max(), 1e-300)
            f = f_new
            self.stats["newton"] += 1
        else:
            raise RuntimeError(f"junction solve did not converge at t = {t}: {f}")
        for s, st in zip(self.fmus, self.saved):
            s.freeFMUstate(st)
        self.p, self.p_inlet, self.t, self.flows = p, p_inlet_end, t + h, flows
        self.p_outlets = dict(p_outlets_end)
        return flows

    def outputs(self, names):
        return np.array([s.getReal([self.vr[n] for n in names]) for s in self.fmus])

    def close(self):
        for s in self.fmus:
            s.terminate()
            s.freeInstance()


def murray_tree(generations=3, parent="second_group", length_per_radius=10.0, outlet_mmhg=30.0):
    """A symmetric bifurcating tree: each daughter's load-free radius is the parent's
    times 2^(-1/3) (Murray's law: r_p^3 = 2 r_d^3), length ten radii, terminal vessels to
    a pressure. The parent is the `parent` preset; the others scale its geometry."""
    base = preset(parent)
    vessels = []
    for g in range(generations):
        r = base["r_outer_lf"] * 2.0 ** (-g / 3.0)
        for k in range(2 ** g):
            # vessel k of generation g starts where its parent (k // 2 of g - 1) ends
            vessels.append({"name": f"g{g}v{k}", "preset": parent,
                            "from": "root" if g == 0 else f"n{g}_{k // 2}",
                            "to": f"n{g + 1}_{k}" if g + 1 < generations else "out",
                            "length": length_per_radius * r,
                            "parameters": {"r_outer_lf": r}})
    return {"inlet": "root", "vessels": vessels, "outlets": {"out": {"pressure": outlet_mmhg * MMHG}}}


def bifurcation():
    """A parent (the second vessel group) and two daughters (the baseline vessel and the
    small pial artery) to a common outlet pressure."""
    return {"inlet": "root", "outlets": {"out": {"pressure": 30.0 * MMHG}}, "vessels": [
        {"name": "parent", "preset": "second_group", "from": "root", "to": "j"},
        {"name": "baseline", "preset": "baseline", "from": "j", "to": "out"},
        {"name": "small_pial", "preset": "small_pial", "from": "j", "to": "out"}]}


# The inlet pressure a network file of a demo starts at where its description gives none
# [Pa]: 60 mmHg against the demos' 30 mmHg outlets, the pressure of the README's and the
# fmi-sim test's runs, so that the FMU carries flow with nothing set
INLET_START = 60.0 * MMHG


def network_file(desc, name, fmu=FMU):
    """The network of a master description as a network file of the network FMU
    (openBF's YAML with our keys, docs/model-card-network.md §1): every vessel an `hgo`
    segment of its preset with the vessel FMU's defaults where the description gives
    none (length, elements, blood), its outlet a given pressure (`outlet: pressure`; a
    shared outlet node becomes one outlet node per vessel, all at that pressure). Only
    given-pressure inlets and outlets: what `fmu-build` packs, and
    python/test_network_fmu.py runs against this master. The file starts at the steady
    state of its inlet's start pressure (`Pin`: the description's `inlet_pressure`, else
    INLET_START)."""
    md = read_model_description(str(fmu))
    start = {v.name: float(v.start) for v in md.modelVariables
             if v.start is not None and (v.type == "Real" or v.name == "n_elements")}
    nodes = {desc["inlet"]: 1}
    for v in desc["vessels"]:
        for key in ("from", "to"):
            if v[key] not in desc["outlets"]:
                nodes.setdefault(v[key], len(nodes) + 1)
    lines = [f"# {name}: generated by examples/network.py (network_file) from its master",
             "# description; python/test_network_fmu.py compares the two.",
             f"project name: {name}", "", "blood:",
             f"  rho: {start['rho']!r}", f"  mu: {start['mu']!r}", "",
             "# with nothing set it starts at the steady state of its inlet's Pin (issue 28 §1)",
             "solver:", "  initial: steady", "", "network:"]
    for v in desc["vessels"]:
        p = dict(preset(v["preset"]))
        p.update(v.get("parameters", {}))
        if v["to"] in desc["outlets"]:
            out = len(nodes) + 1
            nodes[(v["name"], "out")] = out
        else:
            out = nodes[v["to"]]
        lines += [f"  - label: {v['name']}", f"    sn: {nodes[v['from']]}", f"    tn: {out}",
                  f"    L: {float(v.get('length', start['length']))!r}", "    wall: hgo",
                  f"    preset: {v['preset']}", f"    Rlf: {float(p['r_outer_lf'])!r}",
                  f"    M: {int(start['n_elements'])}"]
        if v["from"] == desc["inlet"]:
            lines += ["    inlet: P", f"    Pin: {float(desc.get('inlet_pressure', INLET_START))!r}"]
        if v["to"] in desc["outlets"]:
            lines += ["    outlet: pressure", f"    Pout: {float(desc['outlets'][v['to']]['pressure'])!r}"]
        lines.append("")
    return "\n".join(lines)


def write_network_files():
    """networks/bifurcation.yaml and networks/murray_tree.yaml from the demos' networks."""
    for desc, name in ((bifurcation(), "bifurcation"), (murray_tree(generations=3), "murray_tree")):
        path = ROOT / "networks" / f"{name}.yaml"
        path.write_text(network_file(desc, name))
        print(f"wrote {path}")


def master_run(desc, p0, ramp, h, steps):
    """The Python master from rest at p0 (every FMU's steady state at uniform pressure),
    each FMU stepping once per communication step (dt_max = h) with one Picard pass, as
    the network engine does: q_in, q_out, d_inner_mean of every vessel after each step."""
    net = Network(desc)
    for v in net.vessels:
        v.setdefault("parameters", {}).update({"dt_max": h, "picard_passes": 1})
    p = np.full(len(net.junctions), p0)
    net._init_all(p, p0)
    net.p, net.p_inlet, net.t = p, p0, 0.0
    rows = []
    for k in range(steps):
        net.step(h, ramp((k + 1) * h))
        rows.append(net.outputs(["q_in", "q_out", "d_inner_mean"]))
    net.close()
    return np.array(rows)


def network_fmu_run(fmu, labels, p0, ramp, h, steps):
    """The network FMU at path `fmu` from rest at p0, its inlet following `ramp` (the value
    at each step's end), dt_max = h: the same outputs as master_run."""
    md = read_model_description(fmu)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu),
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="network")
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    inlet = next(v.name for v in md.modelVariables if v.name.endswith(".p_inlet"))
    s.setReal([vr["dt_max"], vr["p_initial"], vr[inlet]], [h, p0, p0])
    s.exitInitializationMode()
    names = [[f"{l}.q_in", f"{l}.q_out", f"{l}.d_mean"] for l in labels]
    rows = []
    for k in range(steps):
        s.setReal([vr[inlet]], [ramp((k + 1) * h)])
        s.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
        rows.append([s.getReal([vr[n] for n in row]) for row in names])
    s.terminate()
    s.freeInstance()
    return np.array(rows)


def demo(desc, name, shown, t_end=20.0, h=5e-3):
    """Steady state at 60 mmHg, then the root ramps to 80 mmHg over 0.5 s; writes
    target/network/<name>.csv and .png (diameters of the `shown` vessels, a dict of index
    to label, and the root flow)."""
    net = Network(desc)
    p = net.steady_state(60.0 * MMHG)
    print(f"{name}: steady junction pressures [mmHg]:", np.round(p / MMHG, 3))
    names = ["d_inner_mean", "q_in"]
    rows = [[0.0] + list(net.outputs(names)[:, 0]) + list(net.outputs(names)[:, 1])]
    n = int(round(t_end / h))
    for k in range(n):
        t = (k + 1) * h
        net.step(h, (60.0 + 20.0 * min(t / 0.5, 1.0)) * MMHG)
        if k % 10 == 9:
            out = net.outputs(names)
            rows.append([t] + list(out[:, 0]) + list(out[:, 1]))
        if k % 400 == 399:
            print(f"  t = {t:5.1f} s  root flow {out[0, 1] * 1e12:9.2f} nL/s  diameters [um] "
                  + " ".join(f"{out[i, 0] * 1e6:6.1f}" for i in shown))
    net.close()
    data = np.array(rows)
    out_dir = ROOT / "target" / "network"
    out_dir.mkdir(parents=True, exist_ok=True)
    vessels = [v["name"] for v in desc["vessels"]]
    header = "time," + ",".join(f"d_{v}" for v in vessels) + "," + ",".join(f"q_{v}" for v in vessels)
    np.savetxt(out_dir / f"{name}.csv", data, delimiter=",", header=header, comments="")
    print(f"  wrote {out_dir / name}.csv; master stats {net.stats}")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("  matplotlib not installed: no figure")
        return
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    for i, label in shown.items():
        ax[0].plot(data[:, 0], data[:, 1 + i] * 1e6, label=label)
    ax[0].set_xlabel("time [s]")
    ax[0].set_ylabel("inner diameter [µm]")
    ax[0].legend()
    ax[1].plot(data[:, 0], data[:, 1 + len(vessels)] * 1e12)
    ax[1].set_xlabel("time [s]")
    ax[1].set_ylabel("root flow [nL/s]")
    fig.suptitle(f"{name}: root 60 → 80 mmHg over 0.5 s, myogenic tone on")
    fig.tight_layout()
    fig.savefig(out_dir / f"{name}.png", dpi=110)
    plt.close(fig)
    print(f"  wrote {out_dir / name}.png")


def main():
    demo(bifurcation(), "bifurcation",
         shown={0: "parent (second group)", 1: "baseline", 2: "small pial"})
    demo(murray_tree(generations=3), "murray_tree",
         shown={0: "generation 0", 1: "generation 1", 3: "generation 2"})


if __name__ == "__main__":
    if sys.argv[1:] == ["--write-networks"]:
        write_network_files()
    else:
        main()
