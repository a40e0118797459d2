"""The calibre fit of a bed's generations (python/calibrate_bed.py, issue 27 §3): each
generation in situ through the vessel FMU is the bed FMU's segment, the fit recovers a
generation's known values, and bad data are refused with a reason."""

import pathlib
import sys

import pytest
import yaml

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "python"))
import calibrate_bed as cb  # noqa: E402
from calibrate import read_ssv_typed  # noqa: E402


@pytest.fixture(scope="module")
def shipped():
    assert cb.BED_FMU.is_file(), "run `cargo run --release -p fmu-build` first"
    vessel = cb.SteadyVessel()
    segments = {s["label"]: cb.Segment(s, vessel) for s in yaml.safe_load(cb.BED.read_text())["network"]}
    return segments, cb.bed_state(cb.BED_FMU, (40.0, 100.0, 160.0), list(segments))


def test_a_generation_in_situ_is_the_bed_fmus_segment(shipped):
    """At the bed's own boundary conditions the vessel FMU with the segment's geometry,
    preset and signals gives the bed FMU's diameter: the same equations, one segment."""
    segments, state = shipped
    for m, at in state.items():
        for label, seg in segments.items():
            bc, d_bed = at[label]
            assert seg.diameter({}, bc) == pytest.approx(d_bed, rel=1e-9), (label, m)


def test_the_fit_recovers_a_generations_known_values(shipped):
    """Targets made by the segment itself with k_pse_bar × 3 and chi2_k × 0.8 (SD 1
    percentage point) are fitted from the shipped values, and both are recovered."""
    segments, state = shipped
    seg = segments["precortical"]
    truth = {"k_pse_bar": 3 * seg.values["k_pse_bar"], "chi2_k": 0.8 * seg.values["chi2_k"]}
    rows = [{"generation": "precortical", "map": m, "ref": 100.0, "sd": 0.01, "change": 0.0} for m in (40.0, 160.0)]
    made = cb.changes_of(rows, lambda g, m: seg.diameter(truth, state[m][g][0]))
    for r, c in zip(rows, made):
        r["change"] = c
    values, res = cb.fit_generation(seg, ["k_pse_bar", "chi2_k"], rows, state)
    assert max(abs(x) for x in res) < 1e-3
    for n, v in truth.items():
        assert values[n] == pytest.approx(v, rel=1e-3), n


def test_an_empty_data_set_is_refused_with_its_columns(tmp_path):
    f = tmp_path / "empty.csv"
    f.write_text("generation,map_mmHg,reference_map_mmHg,change_percent,sd_percent\n")
    with pytest.raises(ValueError, match="no rows"):
        cb.targets(f)


def test_the_shipped_fit_data_name_their_sources():
    rows = cb.targets()
    assert {r["generation"] for r in rows} == set(cb.FITTED)
    assert all(r["dataset"] and r["sd"] > 0 for r in rows)


def test_the_candidate_bed_carries_the_fitted_values():
    """networks/candidates/cerebral_bed_calibre.yaml (written by the fit's last sizing)
    sets each generation's fitted values of presets/beds/cerebral_bed_calibre.ssv."""
    fitted = read_ssv_typed(ROOT / "presets" / "beds" / "cerebral_bed_calibre.ssv")
    text = (ROOT / "networks" / "candidates" / "cerebral_bed_calibre.yaml").read_text()
    segments = {s["label"]: s for s in yaml.safe_load(text)["network"]}
    assert len(fitted) == sum(len(v) for v in cb.FITTED.values())
    for name, value in fitted.items():
        label, parameter = name.split(".", 1)
        assert float(segments[label]["parameters"][parameter]) == pytest.approx(value, rel=1e-12), name


def test_without_rounds_the_tool_reports_the_beds_own_changes(shipped):
    """No fit and no sizing: one evaluation of the shipped bed through its FMU, reported as
    not converged, its changes those of the bed's own diameters."""
    segments, state = shipped
    logged = []
    report = cb.calibrate_bed("unused", 0, 0.002, log=logged.append)
    assert report["converged"] is False and len(report["rounds"]) == 1
    rows = report["rows"]
    want = [state[r["map"]][r["generation"]][1] / state[r["ref"]][r["generation"]][1] - 1
            for r in rows if r["map"] in state]
    got = [c for r, c in zip(rows, report["rounds"][0]["bed_changes"]) if r["map"] in state]
    assert got == pytest.approx(want, rel=1e-12) and len(got) >= 5
    assert not (ROOT / "presets" / "beds" / "unused.ssv").exists()
