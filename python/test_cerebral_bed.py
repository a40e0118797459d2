"""The human cerebral bed as one FMU (issue 27 §1, networks/cerebral_bed.yaml packed as
target/fmu/cerebral_bed.fmu): it validates in fmpy (FMI 2.0 and 3.0), loads with its fixed
ports, starts at the steady state of any MAP of 20-200 mmHg, equals the Python glue's bed
of the same vessels (examples/cerebral_bed.py GenerationsBed, one FMU per generation
joined by examples/network.py) at steady state within 1e-6, and runs under pulsatile
input (its speed against real time: examples/cerebral_bed_speed.py)."""

import pathlib
import re
import subprocess
import sys

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "examples"))
MMHG = 133.322  # Pa
FILE = ROOT / "networks" / "cerebral_bed.yaml"
GENERATIONS = ["pial", "precortical", "penetrating"]


def path(version=2):
    p = ROOT / "target" / "fmu" / ("fmi3" if version == 3 else "") / "cerebral_bed.fmu"
    assert p.is_file(), "run `cargo run --release -p fmu-build` first"
    return str(p)


def file_numbers(key):
    """Every value of `key` in the network file, in order."""
    return [float(m) for m in re.findall(rf"^\s*{key}: ([-+0-9.eE]+)", FILE.read_text(), re.M)]


@pytest.mark.parametrize("version", [2, 3])
def test_fmpy_validation_finds_no_problem(version):
    assert validate_fmu(path(version)) == []


def test_it_loads_with_the_fixed_ports():
    md = read_model_description(path())
    causality = {v.name: v.causality for v in md.modelVariables}
    for name in ["p_arterial", "p_venous"]:
        assert causality[name] == "input"
    for name in ["cbf", "q_venous", "icp", "v_csf"] + [f"{g}.{p}" for g in GENERATIONS
                                               for p in ("d_mean", "n_amp", "p_in")]:
        assert causality[name] == "output", name


@pytest.mark.parametrize("version", [2, 3])
def test_it_starts_at_the_steady_state_of_any_map(version):
    flows = []
    for map_mmhg in [20, 60, 90, 150, 200]:
        r = simulate_fmu(path(version), stop_time=0.02, output_interval=0.01,
                         start_values={"p_arterial": map_mmhg * MMHG},
                         output=["cbf", "q_venous", "penetrating.q_csf_absorbed", "icp"])
        # steady from the first sample: the inflow leaves through the veins and as CSF
        out = r["q_venous"][0] + r["penetrating.q_csf_absorbed"][0]
        assert out == pytest.approx(r["cbf"][0], rel=1e-8)
        assert r["icp"][-1] == pytest.approx(r["icp"][0], rel=1e-6)
        assert r["cbf"][-1] == pytest.approx(r["cbf"][0], rel=1e-6)
        flows.append(r["cbf"][0])
    # more pressure, more flow (the myogenic bed regulates only partly)
    assert all(b > a > 0 for a, b in zip(flows, flows[1:])), flows


def test_the_bed_fmu_equals_the_python_glue_at_steady_state():
    from cerebral_bed import GenerationsBed  # needs the packed vessel FMU
    from whole_body import CALIBRATED

    counts = file_numbers("n_parallel")
    (r1,), (r2,), (cc,), (p_v,) = (file_numbers(k) for k in ("R1", "R2", "Cc", "Pout"))
    # the glue's Windkessel is Z_art, C, R_VB to the venous pressure, its vessels at no
    # external pressure and without signals: the Starling outlet with the ICP fixed at 0,
    # the metabolic and CO2 signals off
    sizing = {"counts": counts, "z_art": r1, "r_vb": r2, "c_wk": cc}
    bed = GenerationsBed(CALIBRATED)
    map_mmhg = 90.0
    bed.start(sizing, map_mmhg, p_v / MMHG, True)
    glue_q = bed.flows()["in"] * 1e-6
    glue_d, glue_p = bed.sample()
    bed.close()
    out = ["cbf"] + [f"{g}.d_mean" for g in GENERATIONS] + [f"{g}.p_out" for g in GENERATIONS]
    r = simulate_fmu(path(), stop_time=1e-3, output_interval=1e-3,
                     start_values={"p_arterial": map_mmhg * MMHG, "icp_fixed": 0.0, "icp_compartment": False,
                                   "metabolic": False, "co2": False}, output=out)
    assert r["cbf"][0] == pytest.approx(glue_q, rel=1e-6)
    for k, g in enumerate(GENERATIONS):
        assert r[f"{g}.d_mean"][0] * 1e6 == pytest.approx(glue_d[k], rel=1e-6), g
        assert r[f"{g}.p_out"][0] / MMHG == pytest.approx(glue_p[k], rel=1e-6), g


def test_it_follows_a_pulsatile_input():
    t = np.linspace(0.0, 3.0, 301)
    p = (90.0 + 20.0 * np.sin(2 * np.pi * t / 0.8)) * MMHG
    signal = np.array(list(zip(t, p)), dtype=[("time", float), ("p_arterial", float)])
    r = simulate_fmu(path(), stop_time=3.0, output_interval=0.01, input=signal,
                     start_values={"p_arterial": p[0]}, output=["cbf", "pial.d_mean"])
    # the pulse moves the flow, in phase with the pressure within the beat
    assert r["cbf"].max() > 1.1 * r["cbf"].min()
    assert np.corrcoef(np.interp(r["time"], t, p), r["cbf"])[0, 1] > 0.9


def test_the_shipped_file_is_what_its_generator_sizes():
    exe = ROOT / "target" / "release" / "examples" / "cerebral_bed_network"
    if not exe.is_file():  # cargo test --release builds the examples
        subprocess.run(["cargo", "build", "--release", "--example", "cerebral_bed_network"],
                       cwd=ROOT, check=True)
    done = subprocess.run([str(exe)], capture_output=True, text=True, timeout=300, check=True)
    number = r"[-+]?\d+\.?\d*(?:e[-+]?\d+)?"
    written, shipped = done.stdout, FILE.read_text()
    stale = ("networks/cerebral_bed.yaml is stale: run "
             "`cargo run --release --example cerebral_bed_network -- --write`")
    # the same text, the same numbers to the sizing's own tolerance (its roots stop at
    # 1e-10 of the flow)
    assert re.sub(number, "#", written) == re.sub(number, "#", shipped), stale
    for a, b in zip(re.findall(number, written), re.findall(number, shipped)):
        assert float(a) == pytest.approx(float(b), rel=1e-9, abs=1e-12), stale


def test_the_surge_rule_is_silent_in_hypotension_and_one_at_the_published_surge():
    # Cassaglia et al. 2008 (data/sympathetic_cerebral.csv): MAP +43 %, activity +53 %
    # (s = 1); no rise in hypotension
    from cerebral_bed import sympathetic_activity
    assert sympathetic_activity(60.0, 92.0) == 0.0
    assert sympathetic_activity(92.0, 92.0) == 0.0
    assert sympathetic_activity(92.0 * 1.43, 92.0) == pytest.approx(1.0, rel=1e-12)
    assert sympathetic_activity(92.0 * 1.215, 92.0) == pytest.approx(0.5, rel=1e-12)


@pytest.mark.parametrize("version", [2, 3])
def test_the_sympathetic_input_constricts_the_pial_arteries_as_the_cats(version):
    # the gains fitted through this FMU (presets/signals/sympathetic_cat.ssv) reproduce
    # the cat pial arteries' constriction at sympathetic = 1: -13.1 % over 150 um (pial),
    # -7.3 % at 150 um and under (precortical); the fit's residual is below 0.01 points
    names = ["pial.d_mean", "precortical.d_mean"]

    def diameters(s):
        r = simulate_fmu(path(version), stop_time=1e-3, output_interval=1e-3,
                         start_values={"p_arterial": 92.177 * MMHG, "p_venous": 1.946 * MMHG,
                                       "sympathetic": s}, output=names)
        return np.array([r[n][0] for n in names])

    change = 100 * (diameters(1.0) / diameters(0.0) - 1)
    assert change == pytest.approx([-13.1, -7.3], abs=0.05)


def test_the_shipped_bed_meets_the_data_its_signals_were_fitted_to_in_it():
    # examples/fit_bed_signals.py fits K_met and K_CO2 in this bed, and the generator
    # resizes the bed with them; the shipped file is their fixed point (5 rounds, the
    # last moving the responses by < 0.1 %): Harris et al. 2013 x1.154 at PaO2 52 mmHg
    # and the awake CO2 reactivity 3.65 %/mmHg, each within 0.5 % of its response
    import fit_bed_signals as f
    hypoxia, reactivity = f.responses(f.shipped())
    assert hypoxia - 1.0 == pytest.approx(0.154, rel=5e-3)
    assert reactivity == pytest.approx(3.65, rel=5e-3)


def test_the_generations_have_no_dilatory_reserve_left_at_map_40():
    """Model card §7m (examples/bed_tone_reserve.py): at MAP 40 every generation sits on
    the passive curve of its preset (tone within 1 % of none), and at MAP 100 the
    arterioles keep under a third of the tone the preset has in vitro at the same pressure:
    the signals take the rest. The passive diameters come from the vessel FMU's own
    Ca²⁺-free wall, so the comparison is one model against itself."""
    import bed_tone_reserve as r

    preset = r.Preset()
    states = r.bed_states(maps=(40.0, 100.0))
    for g in r.GENERATIONS:
        assert abs(preset.tone(g, *states[40.0][g])[0]) < 0.01, g
    for g in ("precortical", "penetrating"):
        bed, vitro = preset.tone(g, *states[100.0][g])
        assert bed < vitro / 3, g
