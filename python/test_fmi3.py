"""The FMI 3.0 FMU (target/fmu/fmi3/SelfRegulatedVessel.fmu) as Python users and
command-line masters load it: fmpy validates it, its variables are the FMI 2.0 FMU's
plus the per-node arrays, fmpy's simulate_fmu gives the FMI 2.0 FMU's outputs for the
thesis transient, and fmi-sim runs it."""

import os
import pathlib
import re
import subprocess
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from test_fmpy import MMHG, signals

ROOT = pathlib.Path(__file__).resolve().parents[1]
FMU2 = ROOT / "target" / "fmu" / "SelfRegulatedVessel.fmu"
FMU3 = ROOT / "target" / "fmu" / "fmi3" / "SelfRegulatedVessel.fmu"
FMI_SIM = ROOT / "target" / "tools" / "bin" / "fmi-sim"
ARRAYS = ["p_nodes", "q_nodes", "a_nodes", "d_inner_nodes"] + [f"xi{i}_nodes" for i in range(7)]


@pytest.fixture(scope="module", autouse=True)
def fmus_are_there():
    for fmu in [FMU2, FMU3]:
        assert fmu.is_file(), f"{fmu} missing: run `cargo run --release -p fmu-build`"


def test_fmpy_validation_finds_no_problem():
    assert validate_fmu(str(FMU3)) == []


def test_the_variables_are_the_fmi2_ones_plus_the_arrays():
    md2, md3 = read_model_description(str(FMU2)), read_model_description(str(FMU3))
    assert md3.fmiVersion == "3.0" and md3.coSimulation.modelIdentifier == md2.coSimulation.modelIdentifier
    v3 = {v.name: v for v in md3.modelVariables}
    types = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean"}
    for v in md2.modelVariables:
        w = v3[v.name]
        assert (w.valueReference, w.type, w.description) == (v.valueReference, types[v.type], v.description)
        assert w.start == v.start, v.name
        # the unit through the declared type (FMI 3.0), the same as FMI 2.0's
        unit = w.declaredType.unit if w.declaredType is not None else None
        assert unit == v.unit, v.name
        expected = "structuralParameter" if v.name == "n_elements" else v.causality
        assert w.causality == expected, v.name
    n_nodes = v3["n_nodes"]
    assert (n_nodes.type, n_nodes.causality, n_nodes.start) == ("UInt64", "structuralParameter", "11")
    for name in ARRAYS:
        [dim] = v3[name].dimensions
        assert dim.variable is n_nodes and v3[name].causality == "output"
    assert v3["time"].causality == "independent"
    # the FMI 3.0-only variables from value reference 1000 on, after the shared ones
    shared = max(v.valueReference for v in md2.modelVariables)
    own = sorted(v3[n].valueReference for n in ["time", "n_nodes"] + ARRAYS)
    assert shared < 1000 and own == list(range(1000, 1000 + len(own)))


def test_the_binaries_are_in_the_fmi3_platform_folders():
    with zipfile.ZipFile(FMU3) as z:
        names = z.namelist()
    assert "binaries/x86_64-linux/SelfRegulatedVessel.so" in names
    # no FMI 2.0 folder names, no universal macOS binary
    assert not [n for n in names if re.match(r"binaries/(linux64|win64|darwin64)/", n)], names


def test_each_fmi3_binary_is_the_fmi2_fmus():
    """Linux and Windows: the same files; macOS: the two slices of the FMI 2.0 FMU's
    universal dylib, present together (FMU_REQUIRE_PLATFORMS names those that must be)."""
    with zipfile.ZipFile(FMU2) as z2, zipfile.ZipFile(FMU3) as z3:
        two, three = set(z2.namelist()), set(z3.namelist())
        for old, new in [("linux64/SelfRegulatedVessel.so", "x86_64-linux/SelfRegulatedVessel.so"),
                         ("win64/SelfRegulatedVessel.dll", "x86_64-windows/SelfRegulatedVessel.dll")]:
            old, new = "binaries/" + old, "binaries/" + new
            assert (old in two) == (new in three), (old, new)
            if old in two:
                assert z2.read(old) == z3.read(new), new
        slices = {f"binaries/{a}-darwin/SelfRegulatedVessel.dylib" for a in ["x86_64", "aarch64"]}
        assert len(slices & three) in (0, 2)
        if "binaries/darwin64/SelfRegulatedVessel.dylib" in two:
            assert slices <= three
    required = set(filter(None, os.environ.get("FMU_REQUIRE_PLATFORMS", "").split(",")))
    folders = {"win64": ["x86_64-windows"], "darwin64": ["x86_64-darwin", "aarch64-darwin"]}
    for platform in required:
        for folder in folders.get(platform, []):
            assert any(n.startswith(f"binaries/{folder}/") for n in three), folder


def test_simulate_fmu_gives_the_fmi2_outputs_for_the_thesis_transient():
    """The 60 -> 80 mmHg ramp over 0.5 s, the whole 12.5 s, 1 ms communication steps: the
    same binary behind both interfaces, so every output agrees to rounding."""
    stop, h = 12.5, 1e-3
    t = np.arange(0.0, stop + 1e-9, h)
    md2 = read_model_description(str(FMU2))
    outputs = [v.name for v in md2.modelVariables if v.causality == "output"]
    kw = dict(stop_time=stop, output_interval=h, input=signals(t), output=outputs)
    r2 = simulate_fmu(str(FMU2), **kw)
    r3 = simulate_fmu(str(FMU3), **kw)
    assert len(r3) == len(r2) == int(round(stop / h)) + 1
    for name in outputs:
        np.testing.assert_allclose(r3[name], r2[name], rtol=1e-12, atol=0.0, err_msg=name)
    assert r3["q_in"][500] > 1.05 * r3["q_in"][0]  # a real transient


def test_the_node_arrays_along_the_vessel():
    t = np.arange(0.0, 1.0 + 1e-9, 1e-2)
    res = simulate_fmu(str(FMU3), stop_time=1.0, output_interval=1e-2, input=signals(t),
                       output=["p_in", "p_outlet", "q_in", "a_in", "d_inner_mean", "xi5"] + ARRAYS)
    p, q, a, d = (res[n] for n in ARRAYS[:4])
    assert p.shape == (len(res), 11)
    np.testing.assert_array_equal(p[:, 0], res["p_in"])
    np.testing.assert_array_equal(p[:, -1], res["p_outlet"])
    np.testing.assert_array_equal(q[:, 0], res["q_in"])
    np.testing.assert_array_equal(a[:, 0], res["a_in"])
    assert np.all(np.diff(p[-1]) < 0)  # the pressure falls along the vessel
    np.testing.assert_allclose(np.pi * d ** 2 / 4, a, rtol=1e-9)
    assert np.all((d.min(axis=1) <= res["d_inner_mean"]) & (res["d_inner_mean"] <= d.max(axis=1)))
    # tone following the inlet: the vessel's signalling state at every node
    np.testing.assert_array_equal(res["xi5_nodes"][:, 0], res["xi5"])
    np.testing.assert_array_equal(res["xi5_nodes"].min(axis=1), res["xi5_nodes"].max(axis=1))


def test_a_structural_parameter_changes_the_vessel():
    """n_nodes (structural parameter) as a start value: fmpy 0.3.32 sizes its output
    arrays from the XML's start value, so the arrays are not read here; the scalar
    outputs show a vessel of 40 elements, which carries the same steady flow to within
    its discretisation."""
    t = np.array([0.0, 1.0])
    kw = dict(stop_time=0.01, output_interval=0.01, input=signals(t), output=["q_in"])
    coarse = simulate_fmu(str(FMU3), **kw)["q_in"][-1]
    fine = simulate_fmu(str(FMU3), start_values={"n_nodes": 41}, **kw)["q_in"][-1]
    assert fine != coarse and abs(fine / coarse - 1) < 0.05


def fmi_sim(tmp_path, fmu, inputs, stop, step, env=None):
    out = tmp_path / f"{fmu.stem}-{fmu.parent.name}.csv"
    cmd = [str(FMI_SIM), "--model", str(fmu), "-i", str(inputs), "-o", str(out),
           "co-simulation", "-f", str(stop), "--step", str(step), "--output-interval", str(step),
           "-n", "0"]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=300, env=env)
    return done, out


def without_arrays(fmu, dest):
    """A copy of the FMI 3.0 FMU without the node arrays in its modelDescription.xml (the
    same binary): fmi-sim 0.7 reads every output as one value."""
    md = read_model_description(str(fmu))
    drop = {str(v.valueReference) for v in md.modelVariables if v.name in ARRAYS}
    with zipfile.ZipFile(fmu) as z:
        files = {n: z.read(n) for n in z.namelist()}
    xml = files["modelDescription.xml"].decode()
    xml = re.sub(r'\s*<Float64 name="(%s)".*?</Float64>' % "|".join(ARRAYS), "", xml, flags=re.S)
    xml = re.sub(r'\s*<(Output|InitialUnknown) valueReference="(%s)"[^>]*/>' % "|".join(drop), "", xml)
    files["modelDescription.xml"] = xml.encode()
    with zipfile.ZipFile(dest, "w") as z:
        for n, data in files.items():
            z.writestr(n, data)
    return dest


def test_fmi_sim_runs_it_like_the_fmi2_fmu(tmp_path):
    assert FMI_SIM.is_file(), "run `scripts/setup --python` (installs fmi-sim)"
    p = lambda mmhg: mmhg * MMHG
    inputs = tmp_path / "ramp.csv"
    with open(inputs, "w") as f:
        f.write("time,p_in,p_out\n")
        for t, mmhg in [(0.0, 60), (0.5, 80), (12.5, 80)]:
            f.write(f"{t!r},{p(mmhg)!r},{p(mmhg) - MMHG!r}\n")
    # fmi-sim 0.7 asks for one value of each output, arrays too: refused with the reason
    # (the FMU's messages reach fmi-sim's log at level info)
    done, _ = fmi_sim(tmp_path, FMU3, inputs, 0.1, 1e-3, env={**os.environ, "RUST_LOG": "info"})
    assert done.returncode != 0
    assert "nValues = 1, but the 1 variables hold 11 values" in done.stdout + done.stderr
    stripped = tmp_path / "fmi3" / "SelfRegulatedVessel.fmu"
    stripped.parent.mkdir()
    runs = []
    for fmu in [FMU2, without_arrays(FMU3, stripped)]:
        done, out = fmi_sim(tmp_path, fmu, inputs, 2.0, 1e-3)
        assert done.returncode == 0, done.stderr[-2000:]
        runs.append(np.genfromtxt(out, delimiter=",", names=True))
    r2, r3 = runs
    assert len(r3) == 2001
    for name in ["q_in", "q_out", "d_inner_mean", "xi5", "volume"]:
        # rounding of fmi-sim's CSV text, as in test_fmi_sim.py
        np.testing.assert_allclose(r3[name], r2[name], rtol=1e-9, err_msg=name)
