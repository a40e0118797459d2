"""The whole-body loop (examples/whole_body.py): the cerebral bed carries its share of a
physiological cardiac output, the loop conserves blood, tone lowers the cerebral flow,
and the autoregulation index recovers the Tiecks template it is given."""

import pathlib
import sys

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "examples"))

import whole_body as wb  # noqa: E402


@pytest.fixture(scope="module", autouse=True)
def fmu_is_built():
    assert wb.FMU.is_file(), "run `cargo run --release -p fmu-build` first"


@pytest.fixture(scope="module")
def runs():
    out = {}
    sizing = None
    for active in (True, False):
        loop = wb.Loop(active=active, sizing=sizing)
        sizing = loop.sizing
        v0 = loop.total_volume()
        data = loop.run(4.5)
        out[active] = (loop, data, v0, loop.total_volume())
        loop.close()
    return out


def test_resting_state_is_physiological_and_the_bed_carries_its_share(runs):
    loop, data, _, _ = runs[True]
    m = wb.beat_means(data)[-2:].mean(axis=0)
    t, p_map, q_bed, d, co = m
    assert 85 < p_map < 110, p_map  # Smith et al.'s aorta: about 92-97 mmHg mean
    assert 4.5 < co * 60 / 1000 < 6.0, co  # cardiac output, L/min
    assert 0.12 < q_bed / co < 0.15, q_bed / co  # adult cerebral share 12-15 %
    assert 100 < d < 250, d  # small pial artery with tone


def test_the_loop_conserves_blood(runs):
    loop, data, v0, v1 = runs[True]
    throughput = wb.beat_means(data)[:, 4].mean() * 4.5  # mL through the heart
    assert abs(v1 - v0) < 1e-6 * throughput, (v1 - v0, throughput)


def test_tone_lowers_the_cerebral_flow(runs):
    act = wb.beat_means(runs[True][1])[-2:].mean(axis=0)
    pas = wb.beat_means(runs[False][1])[-2:].mean(axis=0)
    assert pas[3] > 1.5 * act[3]  # the passive pial artery is wider
    assert pas[2] > 1.15 * act[2]  # and the bed carries more flow


@pytest.mark.parametrize("index", [0, 3, 5, 9])
def test_the_autoregulation_index_recovers_a_template(index):
    """A synthetic thigh-cuff record: the pressure drops by 20 mmHg from 100 mmHg and the
    flow is Tiecks's template `index` for that drop; the fit returns `index`."""
    fs = 10.0
    t = np.arange(0.0, 50.0, 1 / fs)
    abp = np.where(t < 10.0, 100.0, 80.0 + 10.0 * (1 - np.exp(-(t - 10.0) / 8.0)))
    rel = t >= 10.0
    dp = (abp[rel] - 100.0) / (100.0 - 12.0)
    flow = np.ones_like(t)
    flow[rel] = wb.tiecks_response(dp, fs, *wb.TIECKS[index])
    ari, errors = wb.autoregulation_index(t, abp, flow, 10.0)
    assert ari == index, (ari, errors)


@pytest.mark.parametrize("index", range(10))
def test_a_template_settles_at_its_static_sensitivity(index):
    """Under a sustained 20 mmHg fall from 90 mmHg, Tiecks's template `index` settles at
    1 + (1 − K) dP, the static sensitivity template_static_sensitivity gives, and the
    template nearest that sensitivity is `index` again."""
    t_const, damping, gain = wb.TIECKS[index]
    fs, dp = 10.0, -20.0 / (90.0 - 12.0)
    flow = wb.tiecks_response(np.full(int(600 * fs), dp), fs, t_const, damping, gain)
    settled = (flow[-1] - 1.0) / (-20.0 / 90.0)
    if index > 0:  # ARI 0 has no damping: x2 never settles, but K = 0 ignores it
        assert abs(flow[-1] - flow[-10]) < 1e-12
    assert settled == pytest.approx(wb.template_static_sensitivity(gain), rel=1e-9)
    assert wb.template_for_static_sensitivity(settled) == index


def test_the_autoregulatory_gain_is_0_for_a_pressure_passive_bed_and_1_for_perfect_regulation():
    maps = np.array([50.0, 70.0, 90.0, 120.0, 160.0])
    p_vc, p_out = np.full(5, 5.0), 5.0 + 0.5 * (maps - 5.0)

    def curve(cbf):
        return np.column_stack([maps, cbf, np.ones(5), np.ones(5), p_vc, p_out])

    assert wb.regulation(curve(10.0 * maps / 90.0))["gain"] == pytest.approx(0.0, abs=1e-12)
    perfect = wb.regulation(curve(np.full(5, 10.0)))
    assert perfect["gain"] == pytest.approx(1.0) and perfect["worst"] == pytest.approx(0.0)
    # the segment takes half the drop at every pressure: half of the resistance and its change
    assert perfect["segment_share"] == pytest.approx(0.5)
    assert perfect["segment_share_of_change"] == pytest.approx(0.5)
    with pytest.raises(ValueError, match="covers"):
        wb.regulation(curve(10.0 * maps / 90.0)[:3])


# -- the bed of generations in series (issue 16 §3; examples/cerebral_bed.py) --------------


@pytest.fixture(scope="module")
def generations():
    loop = wb.Loop(active=True, bed="generations")
    v0 = loop.total_volume()
    data = loop.run(1.5)
    yield loop, data, v0, loop.total_volume()
    loop.close()


def test_the_generations_bed_is_sized_to_its_flow_and_its_upstream_share(generations):
    """At the sizing's rest state (the bed's steady state at the loop's initial pressures),
    the bed carries CEREBRAL_SHARE of the output, the pial generation holds UPSTREAM_SHARE
    of the arterial-venous drop, the other generations keep their morphometric counts."""
    import cerebral_bed as cb
    fresh = wb.Loop(active=True, sizing=generations[0].sizing, bed="generations")
    try:
        pr = fresh.pressures(0.0)
        q_bed = wb.CEREBRAL_SHARE * (pr["ao"] - pr["vc"]) / wb.SMITH["R_sys"]
        flows = fresh.bed.flows()
        assert flows["in"] == pytest.approx(q_bed, rel=1e-8)
        assert flows["ven"] == pytest.approx(q_bed, rel=1e-8)  # steady: what enters leaves
        _, p_out = fresh.bed.sample()
        share = (pr["ao"] - p_out[0]) / (pr["ao"] - pr["vc"])
        assert share == pytest.approx(cb.UPSTREAM_SHARE, rel=1e-6)
        assert fresh.sizing["counts"][1:] == [g[2] for g in cb.GENERATIONS[1:]]
    finally:
        fresh.close()


def test_a_generation_scaled_to_its_diameter_has_it_at_the_reference_pressure():
    """The preset scaled by r_outer_lf (thickness_ratio fixed) keeps its stretches at a
    pressure, so each generation's active diameter at REFERENCE_MMHG is its morphometric
    diameter (what GenerationsBed relies on)."""
    import cerebral_bed as cb
    import network
    bed = cb.GenerationsBed(wb.CALIBRATED)
    p = cb.REFERENCE_MMHG * cb.MMHG
    for k, (name, d_um, *_rest) in enumerate(cb.GENERATIONS):
        v = bed._vessel(k, 1.0, True, "a", "b")
        net = network.Network({"inlet": "a", "outlets": {"b": {"pressure": p}}, "vessels": [v]})
        net.steady_state(p)
        d = net.outputs(["d_inner_mean"])[0][0]
        net.close()
        assert d * 1e6 == pytest.approx(d_um, rel=1e-6), name


def test_the_loop_with_the_generations_bed_conserves_blood(generations):
    loop, data, v0, v1 = generations
    throughput = wb.beat_means(data)[:, 4].mean() * 1.5
    assert abs(v1 - v0) < 1e-6 * throughput, (v1 - v0, throughput)
    # pressures fall along the generations and every generation carries flow
    m = data[-1]
    n = len(loop.bed.generations)
    p_out = m[7 + n: 7 + 2 * n]
    assert m[1] > p_out[0] > p_out[1] > p_out[2] > m[5], m


def test_a_path_bed_holds_the_arteriolar_volume():
    """The "path" beds (issue 19 §3): the segment is as long as it must be for the bed to
    hold the brain's arteriolar blood volume at rest (docs/model-card-shear.md §4)."""
    import cerebral_bed as cb
    loop = wb.Loop(bed="path")
    s = loop.sizing
    # one vessel's volume is not exactly ∝ L (the sizing's one correction): within 1 %
    assert s["volume"] == pytest.approx(cb.ARTERIOLAR_VOLUME, rel=0.01)
    assert loop.bed.flows()["vol"] == pytest.approx(s["volume"], rel=0.01)
    # Poiseuille: V = 2 mu Q dP / tau^2 whatever the radius, so the shear is fixed by the volume
    assert 3.0 < s["shear"] < 10.0, s["shear"]  # Pa
    loop.close()


def test_every_generation_with_the_tissue_reaches_the_same_tissue_po2(generations):
    """generations_metabolic (issue 19 §3): each generation's FMU has the whole tissue and
    carries the bed's flow, so at the bed's steady state their tissue PO2s agree; the
    signal dilates, so the bed carries more than without it at the same pressures."""
    loop = wb.Loop(active=True, sizing=generations[0].sizing, bed="generations_metabolic")
    try:
        net = loop.bed.net
        po2 = net.outputs(["po2_tissue"])[:, 0]
        assert len(po2) == 3 and 20 * wb.MMHG < po2[0] < 60 * wb.MMHG, po2
        assert np.ptp(po2) <= 1e-6 * po2[0], po2
        plain = wb.Loop(active=True, sizing=generations[0].sizing, bed="generations")
        try:
            assert loop.bed.flows()["in"] > plain.bed.flows()["in"]
        finally:
            plain.close()
    finally:
        loop.close()


# -- the cerebral bed FMU in the loop (issue 27; examples/cerebral_bed.py BedFMU) ---------


def bed_fmu_run(values):
    """1.5 s of the loop with the bed FMU (`values` its parameters): the loop's volume
    change, the bed's volume swing, the run, the sizing."""
    import cerebral_bed as cb
    wb.BEDS["_bed_fmu"] = (lambda: cb.BedFMU(values=values), True, None)
    loop = wb.Loop(active=True, bed="_bed_fmu")
    v0 = loop.total_volume()
    bed = []
    data = loop.run(1.5, on_step=lambda lp, t: bed.append(lp.q["vol"]))
    v1 = loop.total_volume()
    loop.close()
    return v1 - v0, max(bed) - min(bed), data, loop.sizing


def test_the_loop_with_the_bed_fmu_carries_its_share_and_conserves_blood_and_csf():
    dv, swing, data, sizing = bed_fmu_run({})
    # sized in its file at the loop's start: 13 % of the output there
    assert sizing["q_bed"] * 60 == pytest.approx(646.3, rel=1e-3)
    m = data[-1]
    n = 3
    p_out = m[7 + n: 7 + 2 * n]
    assert m[1] > p_out[0] > p_out[1] > p_out[2] > m[5], m
    # the bed's balance loses ½ A'' δP² per internal step, all of one sign (its one
    # linearisation pass, docs/model-card-network.md §7g): a loss of first order in the
    # step, which halves with it (no leak would), below 1 % of the bed's volume swing
    dv_half, _, _, _ = bed_fmu_run({"dt_max": 5e-4})
    assert 0.4 < dv_half / dv < 0.6, (dv, dv_half)
    assert abs(dv) < 1e-2 * swing, (dv, swing)
