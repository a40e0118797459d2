"""The second model behind the same FMI layer (issue 20): Windkessel3.fmu, packed from
the vessel's binary, validates and runs in fmpy (FMI 2.0 and 3.0) and under fmi-sim, and
its pressure step relaxes as the exact exponential of a three-element Windkessel."""

import csv
import pathlib
import subprocess

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

ROOT = pathlib.Path(__file__).resolve().parents[1]
FMU2 = ROOT / "target" / "fmu" / "Windkessel3.fmu"
FMU3 = ROOT / "target" / "fmu" / "fmi3" / "Windkessel3.fmu"
VESSEL = ROOT / "target" / "fmu" / "SelfRegulatedVessel.fmu"
FMI_SIM = ROOT / "target" / "tools" / "bin" / "fmi-sim"
MMHG = 133.322  # Pa


@pytest.fixture(params=[FMU2, FMU3], ids=["fmi2", "fmi3"])
def fmu(request):
    assert request.param.is_file(), "run `cargo run --release -p fmu-build` first"
    return str(request.param)


def start(md, name):
    return float(next(v for v in md.modelVariables if v.name == name).start)


def exact(md, p0, p1, t):
    """P_Z after a step of the inlet pressure from p0 to p1 at t = 0, from the steady
    state: C dP/dt = (p_in - P)/Z - (P - p_v)/R."""
    z, r, c, pv = (start(md, n) for n in ("z_art", "r_vb", "c_wk", "p_venous"))
    steady = lambda p: pv + (p - pv) * r / (z + r)
    tau = c * z * r / (z + r)
    return steady(p1) + (steady(p0) - steady(p1)) * np.exp(-t / tau), tau


def test_fmpy_validation_finds_no_problem(fmu):
    assert validate_fmu(fmu) == []


def test_the_model_is_the_windkessel_not_the_vessel(fmu):
    md = read_model_description(fmu)
    vessel = read_model_description(str(VESSEL))
    assert md.modelName == "Windkessel3" and md.coSimulation.modelIdentifier == "Windkessel3"
    assert md.guid != vessel.guid
    names = {v.name for v in md.modelVariables}
    assert {"p_in", "p_venous", "q_in", "q_venous", "p_wk", "z_art", "r_vb", "c_wk"} <= names


def step_response(fmu, dt_max):
    """A step of the inlet pressure from its start value to 140 mmHg at t0 = 0.1 s
    (fmpy holds each input over a communication step of 1 ms): P_Z after the step, the
    exact solution, and the relative error."""
    md = read_model_description(fmu)
    p0, pv, p1, t0 = start(md, "p_in"), start(md, "p_venous"), 140 * MMHG, 0.1
    signal = np.array([(0.0, p0, pv), (t0, p0, pv), (t0, p1, pv), (1.0, p1, pv)],
                      dtype=[("time", float), ("p_in", float), ("p_venous", float)])
    res = simulate_fmu(fmu, stop_time=0.6, output_interval=1e-3, step_size=1e-3,
                       input=signal, output=["p_wk", "q_in", "q_venous"],
                       start_values={"dt_max": dt_max})
    after = res["time"] > t0 + 1e-9
    want, tau = exact(md, p0, p1, res["time"][after] - t0)
    before, _ = exact(md, p0, p0, 0.0)
    err = np.abs(res["p_wk"][after] - want) / abs(want[-1] - before)
    return md, res, after, before, err, tau


def test_a_pressure_step_relaxes_as_the_exact_exponential(fmu):
    md, res, after, before, err, tau = step_response(fmu, 1e-3)
    assert np.allclose(res["p_wk"][~after], before, rtol=1e-12)
    # BDF2 across the input's jump is first order there: an error below half the
    # step's share dt/tau = 0.014 of the relaxation (measured 3.4e-3), which then
    # decays as the solution does, with exp(-t/tau) (measured 2.3e-5 after 5 tau)
    assert err.max() < 0.5 * 1e-3 / tau, err.max()
    late = res["time"][after] - 0.1 > 5 * tau
    assert err[late].max() < 1.5 * err.max() * np.exp(-5), err[late].max()
    # and it converges as the internal steps shrink (measured 3.4e-3 -> 1.4e-3)
    *_, finer, _ = step_response(fmu, 2.5e-4)
    assert finer.max() < 0.5 * err.max(), (finer.max(), err.max())
    # the flows obey Ohm's law on each resistor
    z, r, pv = start(md, "z_art"), start(md, "r_vb"), start(md, "p_venous")
    assert np.allclose(res["q_in"][after], (140 * MMHG - res["p_wk"][after]) / z, rtol=1e-9)
    assert np.allclose(res["q_venous"], (res["p_wk"] - pv) / r, rtol=1e-9)


def test_fmi_sim_runs_it(tmp_path):
    assert FMI_SIM.is_file(), "run `scripts/setup --python` (installs fmi-sim)"
    inputs = tmp_path / "in.csv"
    inputs.write_text(f"time,p_in\n0.0,{120 * MMHG!r}\n2.0,{120 * MMHG!r}\n")
    out = tmp_path / "out.csv"
    done = subprocess.run(
        [str(FMI_SIM), "--model", str(FMU2), "-i", str(inputs), "-o", str(out),
         "co-simulation", "-f", "1.0", "--step", "0.001", "--output-interval", "0.001", "-n", "0"],
        capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    with open(out) as f:
        rows = list(csv.DictReader(f))
    md = read_model_description(str(FMU2))
    want, _ = exact(md, start(md, "p_in"), 120 * MMHG, 1.0)
    got = float(rows[-1]["p_wk"])
    assert abs(got - want) < 1e-6 * want, (got, want)
