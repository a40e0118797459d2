//! The human cerebral bed as one network FMU (issue 27 §1, `networks/cerebral_bed.yaml`):
//! generations of active segments in series into a Starling outlet, its fixed port
//! names, its steady start at any MAP of 20-200 mmHg (a fixed point of the transient
//! step, mass conserved through every generation and the outlet), the Starling law, and
//! the file's new keys refused with their lines where wrong.

use self_regulated_vessel::fmi::logger::{Logger, Sink};
use self_regulated_vessel::fmi::model::{Causality, Model};
use self_regulated_vessel::models::network::NetworkModel;
use self_regulated_vessel::network::engine::Engine;
use self_regulated_vessel::network::{Network, Node, Terminal};
use self_regulated_vessel::params::Params;
use self_regulated_vessel::units::{Unit, MMHG};

fn shipped() -> String {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/networks/cerebral_bed.yaml");
    std::fs::read_to_string(path).expect("networks/cerebral_bed.yaml")
}

/// The shipped bed's engine at rest, its file's venous pressure behind it.
fn bed() -> Engine {
    let net = Network::parse(&shipped()).expect("the shipped file");
    let p_v = match net.outlets().next() {
        Some((_, _, Terminal::Starling { p_out, .. })) => *p_out,
        other => panic!("a Starling outlet, not {other:?}"),
    };
    let mut e = Engine::new(net, &Params::default(), 1e-3).unwrap();
    e.at_rest(0.0).unwrap();
    let last = *e.network().nodes.keys().last().unwrap();
    assert!(e.set_venous(last, Unit::Pressure.from_si(p_v)));
    e
}

/// The shipped bed's engine at the steady state of arterial pressure `map` [mmHg] (its
/// intracranial compartment's too).
fn steady_bed(map: f64) -> Engine {
    let mut e = bed();
    e.steady(&|_| map * MMHG).unwrap();
    e
}

/// The causality of the variable `name` of an interface.
fn causality_of(iface: &self_regulated_vessel::fmi::model::Interface, name: &str) -> Causality {
    iface
        .vars
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .causality
}

#[test]
fn the_bed_has_its_fixed_port_names() {
    let m = NetworkModel::from_text(&shipped()).unwrap();
    let iface = m.interface();
    let causality = |name: &str| causality_of(&iface, name);
    for name in [
        "p_arterial",
        "p_venous",
        "p_o2_arterial",
        "p_co2_arterial",
        "sympathetic",
    ] {
        assert_eq!(causality(name), Causality::Input, "{name}");
    }
    for name in ["cbf", "q_venous", "icp", "v_csf", "po2_tissue"] {
        assert_eq!(causality(name), Causality::Output, "{name}");
    }
    for name in [
        "icp_fixed",
        "icp_compartment",
        "metabolic",
        "co2",
        "sympathetic_signal",
    ] {
        assert_eq!(causality(name), Causality::Parameter, "{name}");
    }
    // each generation's diameter, tone and inlet pressure follow its label
    for g in ["pial", "precortical", "penetrating"] {
        for port in ["d_mean", "n_amp", "p_in"] {
            assert_eq!(causality(&format!("{g}.{port}")), Causality::Output);
        }
    }
    // the renamed variables are gone under their generated names
    assert!(!iface.vars.iter().any(|v| v.name == "pial.p_inlet"));
}

#[test]
fn its_steady_state_conserves_mass_and_obeys_the_outlet_at_any_map() {
    for map in [20.0, 50.0, 90.0, 140.0, 200.0] {
        let e = steady_bed(map);
        let net = e.network();
        let n = net.segments.len();
        let q = e.flow(0, 0);
        assert!(q > 0.0, "MAP {map}: {q}");
        // the same flow through every generation, in and out (steady: no storage)
        for k in 0..n {
            let last = e.vessel(k).n_nodes() - 1;
            for j in [0, last] {
                assert!(
                    (e.flow(k, j) / q - 1.0).abs() < 1e-8,
                    "MAP {map}: segment {k} node {j}: {} against {q}",
                    e.flow(k, j)
                );
            }
        }
        // the outlet: R1 and R2 in series to the larger of ICP and the venous pressure,
        // and the CSF formed from the capillaries, (p − ICP)/R_f, as much as is absorbed
        let (&node, _) = net
            .nodes
            .iter()
            .find(|(_, nd)| {
                matches!(
                    nd,
                    Node::End {
                        terminal: Terminal::Starling { .. },
                        ..
                    }
                )
            })
            .unwrap();
        let Some((
            _,
            _,
            &Terminal::Starling {
                r1,
                r2,
                p_out,
                csf: Some(csf),
                ..
            },
        )) = net.outlets().next()
        else {
            unreachable!()
        };
        let skull = e.skull().unwrap();
        let (r, p) = (Unit::Resistance, Unit::Pressure);
        let back = skull.icp.max(p.from_si(p_out));
        let blood = (e.pressure(node) - back) / r.from_si(r1 + r2);
        let formed = (e.pressure(node) - skull.icp) / r.from_si(csf.r_f);
        assert!(
            ((blood + formed) / q - 1.0).abs() < 1e-8,
            "MAP {map}: {blood} + {formed} against {q}"
        );
        let venous = e.outlet(node).unwrap().venous_flow();
        assert!(
            (venous / blood - 1.0).abs() < 1e-8,
            "MAP {map}: {venous} against {blood}"
        );
        let absorbed = skull.absorption(p.from_si(p_out));
        assert!(
            (absorbed / formed - 1.0).abs() < 1e-9,
            "MAP {map}: {absorbed} against {formed}"
        );
        // the pressure falls along the bed
        let p: Vec<f64> = net.nodes.keys().map(|&nd| e.pressure(nd)).collect();
        assert!(p.windows(2).all(|w| w[1] < w[0]), "MAP {map}: {p:?}");
    }
}

#[test]
fn the_steady_state_is_a_fixed_point_of_the_transient_step() {
    let mut e = steady_bed(90.0);
    let q0: Vec<f64> = (0..3).map(|k| e.flow(k, 0)).collect();
    let d0: Vec<f64> = (0..3).map(|k| e.vessel(k).outputs().d_inner_mean).collect();
    for _ in 0..200 {
        e.step(1e-3, &|_| 90.0 * MMHG).unwrap();
    }
    for k in 0..3 {
        let (q, d) = (e.flow(k, 0), e.vessel(k).outputs().d_inner_mean);
        // the steady solve stops at 1e-13 of its scale; the transient's BDF2 holds it
        assert!(
            (q / q0[k] - 1.0).abs() < 1e-6,
            "segment {k}: {q} against {}",
            q0[k]
        );
        assert!(
            (d / d0[k] - 1.0).abs() < 1e-7,
            "segment {k}: {d} against {}",
            d0[k]
        );
    }
    assert!(e.junction_imbalance() < 1e-9 * q0[0]);
}

#[test]
fn the_bridging_veins_drain_to_the_larger_of_icp_and_the_sinus_pressure() {
    let mut e = bed();
    assert!(e.fix_icp(9.5 * MMHG));
    e.steady(&|_| 90.0 * MMHG).unwrap();
    let node = *e.network().nodes.keys().last().unwrap();
    let q_icp = e.flow(0, 0);
    // the sinus pressure under the ICP changes nothing; above it, it is the back pressure
    assert!(e.set_venous(node, 5.0 * MMHG));
    e.steady(&|_| 90.0 * MMHG).unwrap();
    assert!((e.flow(0, 0) / q_icp - 1.0).abs() < 1e-9);
    assert!(e.set_venous(node, 20.0 * MMHG));
    e.steady(&|_| 90.0 * MMHG).unwrap();
    assert!(
        e.flow(0, 0) < 0.95 * q_icp,
        "{} against {q_icp}",
        e.flow(0, 0)
    );
    assert_eq!(e.outlet(node).unwrap().back_pressure(), 20.0 * MMHG);
    // a higher ICP lowers the flow as a higher sinus pressure does
    assert!(e.set_venous(node, 2.0 * MMHG));
    assert!(e.fix_icp(20.0 * MMHG));
    e.steady(&|_| 90.0 * MMHG).unwrap();
    assert_eq!(e.outlet(node).unwrap().back_pressure(), 20.0 * MMHG);
    assert!(e.flow(0, 0) < 0.95 * q_icp);
}

#[test]
fn the_fmu_starts_at_the_steady_state_of_its_start_inputs() {
    let mut m = NetworkModel::from_text(&shipped()).unwrap();
    let iface = m.interface();
    let var = |name: &str| iface.vars.iter().find(|v| v.name == name).unwrap();
    m.set(&[(var("p_arterial"), 60.0 * MMHG)], false).unwrap();
    m.build(0.0).unwrap();
    let mut out = Vec::new();
    m.get(
        &[
            var("cbf"),
            var("q_venous"),
            var("penetrating.q_csf_absorbed"),
        ],
        &mut out,
    );
    let e = steady_bed(60.0);
    assert!((out[0] / e.flow(0, 0) - 1.0).abs() < 1e-12, "{out:?}");
    // what enters leaves: blood through the veins, the CSF it formed into the sinus
    assert!(((out[1] + out[2]) / out[0] - 1.0).abs() < 1e-8, "{out:?}");
}

/// The shipped file with `from` replaced by `to` (once), parsed.
fn edited(from: &str, to: &str) -> Result<NetworkModel, String> {
    let text = shipped();
    assert!(text.contains(from), "{from}");
    NetworkModel::from_text(&text.replacen(from, to, 1))
}

/// The line (1-based) of the first occurrence of `what` in the shipped file.
fn line_of(what: &str) -> usize {
    shipped().lines().position(|l| l.contains(what)).unwrap() + 1
}

#[test]
fn wrong_keys_are_refused_with_their_lines() {
    let chi = line_of("chi1_k:");
    let tissue = line_of("  segment: penetrating");
    let cases = [
        (
            "  segment: penetrating",
            "  segment: arteriole",
            tissue,
            "not a vessel's label",
        ),
        ("      chi1_k:", "      chi1_kk:", chi, "not a parameter"),
        ("      chi1_k:", "      q_in:", chi, "not a parameter"),
        (
            "    parameters: #",
            "    parameters:\n      length: 0.004 #",
            line_of("label: pial"),
            "set by the network",
        ),
        ("      chi1_k:", "      active:", chi, "`true` or `false`"),
        (
            "initial: steady",
            "initial: now",
            line_of("initial:"),
            "`rest`, `steady` or `periodic`",
        ),
        (
            "  cbf: pial.q_in",
            "  cbf: pial.q_inn",
            line_of("cbf:"),
            "no variable",
        ),
        (
            "  cbf: pial.q_in",
            "  dt_max: pial.q_in",
            line_of("cbf:"),
            "already the name",
        ),
        (
            "    outlet: starling",
            "    outlet: wk3",
            line_of("ICP:"),
            "`starling` outlet's",
        ),
    ];
    for (from, to, at, why) in cases {
        let e = match edited(from, to) {
            Ok(_) => panic!("{to}: accepted"),
            Err(e) => e,
        };
        assert!(
            e.contains(&format!("line {at}:")) && e.contains(why),
            "{to}: {e}"
        );
    }
    // a number out of its range names the parameter and its range
    let e = edited("      chi1_n:", "      chi1_n: -5 #").err().unwrap();
    assert!(
        e.contains(&format!("line {}", line_of("chi1_n:"))) && e.contains("chi1_n"),
        "{e}"
    );
}

#[test]
fn the_resting_icp_is_physiological_and_rises_with_the_map() {
    // not fitted: the CSF balance of Ursino & Lodi's resistances at the bed's capillary
    // pressure and the loop's venous pressure; supine adults 7-15 mmHg
    let icp = |map: f64| steady_bed(map).skull().unwrap().icp / MMHG;
    let rest = icp(92.18);
    assert!((7.0..=15.0).contains(&rest), "{rest}");
    assert!(icp(60.0) < rest && rest < icp(150.0));
}

#[test]
fn blood_and_csf_are_conserved_through_a_pressure_surge() {
    let mut e = steady_bed(90.0);
    let node = *e.network().nodes.keys().last().unwrap();
    let volume = |e: &Engine| e.blood_volume() + e.skull().unwrap().v_csf;
    let v0 = volume(&e);
    let (dt, steps) = (1e-3, 3000);
    let map = |t: f64| (90.0 + 40.0 * (t / 1.0).min(1.0)) * MMHG;
    let mut net_in = 0.0;
    let out = |e: &Engine| e.outlet(node).unwrap().venous_flow() + e.skull().unwrap().absorbed;
    for i in 1..=steps {
        let before = e.flow(0, 0) - out(&e);
        e.step(dt, &|_| map(i as f64 * dt)).unwrap();
        let after = e.flow(0, 0) - out(&e);
        // the step's net inflow by the trapezoid (the BDF2 steps' own bookkeeping differs
        // from it by their truncation error)
        net_in += 0.5 * dt * (before + after);
    }
    let stored = volume(&e) - v0;
    // the surge stored blood (vessels distended, ICP up)
    assert!(stored > 1e-3, "{stored}");
    assert!(e.skull().unwrap().icp > steady_bed(90.0).skull().unwrap().icp);
    // what came in and did not leave is what is stored, up to the one linearisation
    // pass's loss of ½ A'' δP² per step, all of one sign: relative to the stored volume
    // A'·ΔP about |A''/A'| δP ≲ 1.3e-3 for |A''/A'| ≲ 1/(30 mmHg) and δP = 0.04 mmHg per
    // step (tests/pulsatile.rs makes the same bound)
    let defect = (net_in - stored).abs() / stored;
    assert!(defect < 1.3e-3, "{net_in} against {stored}: {defect:e}");
    // the CSF's own balance is exact: its volume is the sum of what formed and was absorbed
    println!("mass defect {defect:e} of the stored {stored} mL");
}

#[test]
fn the_compartment_switched_off_fixes_the_icp() {
    let mut m = NetworkModel::from_text(&shipped()).unwrap();
    let iface = m.interface();
    let var = |name: &str| iface.vars.iter().find(|v| v.name == name).unwrap();
    m.set(
        &[
            (var("icp_compartment"), 0.0),
            (var("icp_fixed"), 12.0 * MMHG),
        ],
        false,
    )
    .unwrap();
    m.build(0.0).unwrap();
    let mut out = Vec::new();
    m.get(&[var("icp"), var("v_csf")], &mut out);
    assert_eq!(out, vec![12.0 * MMHG, 0.0]);
    let logger = Logger::new(Sink::None, "cerebral_bed", false);
    m.step(1.0, None, &logger, "").unwrap();
    out.clear();
    m.get(&[var("icp"), var("v_csf")], &mut out);
    assert_eq!(out, vec![12.0 * MMHG, 0.0]);
}

#[test]
fn one_tissue_is_read_by_every_generation_and_steady_for_the_bed_flow() {
    let e = steady_bed(90.0);
    let [tissue] = e.network().tissue.as_slice() else {
        panic!("the shipped bed has one tissue")
    };
    let (params, seg) = (tissue.params, tissue.segment);
    assert_eq!(tissue.readers, vec![2, 1, 0], "every generation reads it");
    let t = e.shared_tissue()[0];
    let last = e.vessel(seg).n_nodes() - 1;
    // the tissue's O₂ balance holds at the bed's flow: delivery = consumption
    let q = e.flow(seg, last);
    let balance = params.balance(t.po2, q, t.p_a);
    assert!(
        balance.abs() < 1e-9 * params.consumption(t.po2),
        "{balance}"
    );
    // every generation's metabolic signal reads that PO₂ (one vessel's outputs)
    for k in 0..3 {
        let po2 = e.vessel(k).outputs().po2_tissue;
        assert!(
            (po2 / t.po2 - 1.0).abs() < 1e-12,
            "segment {k}: {po2} against {}",
            t.po2
        );
    }
}

/// The FMU's steady CBF [m³/s] at MAP `map` [mmHg] with `values` set (SI).
fn fmu_cbf(map: f64, values: &[(&str, f64)]) -> f64 {
    fmu_outputs(map, values, &["cbf"])[0] * Unit::Flow.si_per_cgs()
}

#[test]
fn hypoxia_and_hypercapnia_dilate_the_bed_and_the_switches_take_the_signals_out() {
    let pa = 133.322;
    let rest = fmu_cbf(90.0, &[]);
    // isocapnic hypoxia (PaO2 50 mmHg) and hypercapnia (PaCO2 50 mmHg) raise CBF
    assert!(fmu_cbf(90.0, &[("p_o2_arterial", 50.0 * pa)]) > 1.05 * rest);
    assert!(fmu_cbf(90.0, &[("p_co2_arterial", 50.0 * pa)]) > 1.1 * rest);
    // with both signals off, neither PO2 nor PCO2 moves the flow
    let off = [("metabolic", 0.0), ("co2", 0.0)];
    let base = fmu_cbf(90.0, &off);
    let moved = fmu_cbf(
        90.0,
        &[
            off[0],
            off[1],
            ("p_o2_arterial", 50.0 * pa),
            ("p_co2_arterial", 50.0 * pa),
        ],
    );
    assert_eq!(moved, base);
    assert!((base / rest - 1.0).abs() > 1e-3, "{base} against {rest}");
}

/// The FMU's steady outputs `names` at MAP `map` [mmHg] with `values` set (SI).
fn fmu_outputs(map: f64, values: &[(&str, f64)], names: &[&str]) -> Vec<f64> {
    outputs_of(&shipped(), map, values, names)
}

/// [`fmu_outputs`] of the network `text`.
fn outputs_of(text: &str, map: f64, values: &[(&str, f64)], names: &[&str]) -> Vec<f64> {
    let mut m = NetworkModel::from_text(text).unwrap();
    let iface = m.interface();
    let var = |name: &str| iface.vars.iter().find(|v| v.name == name).unwrap();
    let mut writes = vec![(var("p_arterial"), map * MMHG)];
    for &(name, x) in values {
        let v = var(name);
        writes.push((v, x / v.si_per_cgs()));
    }
    m.set(&writes, false).unwrap();
    m.build(0.0).unwrap();
    let vars: Vec<_> = names.iter().map(|n| var(n)).collect();
    let mut out = Vec::new();
    m.get(&vars, &mut out);
    out
}

#[test]
fn the_sympathetic_input_constricts_the_innervated_generations_as_fitted() {
    let names = ["pial.d_mean", "precortical.d_mean", "cbf"];
    let rest = fmu_outputs(92.177, &[], &names);
    // no activity is no signal, bit for bit
    let off = fmu_outputs(92.177, &[("sympathetic_signal", 0.0)], &names);
    assert_eq!(rest, off);
    // the activity of the stimulation reproduces the cat pial arteries' constriction the
    // gains were fitted to (presets/signals/sympathetic_cat.ssv, examples/
    // fit_sympathetic.py through the FMU): -13.1 % over 150 µm, -7.3 % at 150 µm and
    // under; the fit's residual is below 0.01 points, so 0.05 points is the FMU drifting
    // from the fit
    let on = fmu_outputs(92.177, &[("sympathetic", 1.0)], &names);
    let change = |k: usize| 100.0 * (on[k] / rest[k] - 1.0);
    assert!((change(0) + 13.1).abs() < 0.05, "pial {}", change(0));
    assert!((change(1) + 7.3).abs() < 0.05, "precortical {}", change(1));
    assert!(on[2] < rest[2]);
    // the switch takes the signal out whatever the activity
    let switched = fmu_outputs(
        92.177,
        &[("sympathetic", 1.0), ("sympathetic_signal", 0.0)],
        &names,
    );
    assert_eq!(switched, rest);
    // a gain of 0 is no signal; a larger gain constricts more
    let none = fmu_outputs(
        92.177,
        &[
            ("sympathetic", 1.0),
            ("pial.gain_sympathetic", 0.0),
            ("precortical.gain_sympathetic", 0.0),
        ],
        &names,
    );
    assert_eq!(none, rest);
    let more = fmu_outputs(
        92.177,
        &[("sympathetic", 1.0), ("pial.gain_sympathetic", 0.6)],
        &names,
    );
    assert!(more[0] < on[0], "{more:?} against {on:?}");
}

#[test]
fn a_sympathetic_activity_out_of_range_is_refused_with_its_name() {
    let m = NetworkModel::from_text(&shipped()).unwrap();
    let iface = m.interface();
    let var = iface.vars.iter().find(|v| v.name == "sympathetic").unwrap();
    // what the FMI layer checks before it writes (Var::admissible)
    for bad in [-0.5, 11.0, f64::NAN] {
        let e = var.admissible(bad).unwrap_err();
        assert!(e.contains("`sympathetic`"), "{bad}: {e}");
    }
    assert!(var.admissible(1.0).is_ok());
    // and the file's gain out of its range names its line
    let at = line_of("sympathetic: {pathway: camp");
    // a leading 1 makes the fitted gain (0.1-0.5, written as 4.29...e-1) 1.4 or more
    let e = edited(
        "sympathetic: {pathway: camp, gain: ",
        "sympathetic: {pathway: camp, gain: 1",
    )
    .err()
    .unwrap();
    assert!(
        e.contains(&format!("line {at}:")) && e.contains("sympathetic.gain"),
        "{e}"
    );
    let e = edited(
        "sympathetic: {pathway: camp",
        "sympathetic: {pathway: alpha",
    )
    .err()
    .unwrap();
    assert!(
        e.contains(&format!("line {at}:")) && e.contains("`pkc` or `camp`"),
        "{e}"
    );
}

#[test]
fn each_segment_publishes_its_parameters_and_signal_constants_as_the_file_would_set_them() {
    let m = NetworkModel::from_text(&shipped()).unwrap();
    let iface = m.interface();
    let causality = |name: &str| causality_of(&iface, name);
    for g in ["pial", "precortical", "penetrating"] {
        for name in [
            "chi2_k",
            "n_ac",
            "k_po2_met",
            "tau_met",
            "k_co2",
            "gain_co2",
        ] {
            assert_eq!(causality(&format!("{g}.{name}")), Causality::Parameter);
        }
    }
    // the sympathetic gain only where the file gives the signal
    assert_eq!(causality("pial.gain_sympathetic"), Causality::Parameter);
    assert!(!iface
        .vars
        .iter()
        .any(|v| v.name == "penetrating.gain_sympathetic"));
    // setting them through the FMU is the file edited: a signal's constant and a
    // parameter of the file's `parameters`, the same steady state bit for bit
    let k_co2 = 5.2e3; // Pa
    let chi2_k = 0.65;
    let tuned = fmu_outputs(
        92.177,
        &[("precortical.k_co2", k_co2), ("pial.chi2_k", chi2_k)],
        &["cbf", "pial.d_mean"],
    );
    let text = shipped();
    // the precortical (second) CO2 map's K, up to its comma
    let co2 = "co2: {pathway: actin, K: ";
    let at = text.match_indices(co2).nth(1).unwrap().0 + co2.len();
    let end = at + text[at..].find(',').unwrap();
    let mut edited = text.clone();
    edited.replace_range(at..end, &format!("{k_co2:e}"));
    let edited = edited.replacen(
        "      chi2_k: 6.092776661589322e-1",
        &format!("      chi2_k: {chi2_k:e}"),
        1,
    );
    let mut m = NetworkModel::from_text(&edited).unwrap();
    let iface = m.interface();
    let var = |name: &str| iface.vars.iter().find(|v| v.name == name).unwrap();
    m.set(&[(var("p_arterial"), 92.177 * MMHG)], false).unwrap();
    m.build(0.0).unwrap();
    let mut out = Vec::new();
    m.get(&[var("cbf"), var("pial.d_mean")], &mut out);
    assert_eq!(tuned, out);
    assert_ne!(tuned, fmu_outputs(92.177, &[], &["cbf", "pial.d_mean"]));
}

/// The shipped bed with the fitted shear signal (`presets/signals/shear_bryan_2001.ssv`)
/// on every generation, as `cerebral_bed_network --shear` writes it (unsized here).
fn with_shear() -> String {
    shipped().replace(
        "    co2: {",
        "    shear: {pathway: pkc, K: 1.6064382290183812, n: 2, gain: 1}\n    co2: {",
    )
}

/// The steady CBF [m³/s] at MAP 90 mmHg of the network `text` with `values` set (SI).
fn cbf_of(text: &str, values: &[(&str, f64)]) -> f64 {
    outputs_of(text, 90.0, values, &["cbf"])[0] * Unit::Flow.si_per_cgs()
}

#[test]
fn the_shear_switch_takes_the_signal_out_and_the_shipped_bed_has_none() {
    let shipped_iface = NetworkModel::from_text(&shipped()).unwrap().interface();
    assert!(!shipped_iface.vars.iter().any(|v| v.name == "shear"));
    let text = with_shear();
    let iface = NetworkModel::from_text(&text).unwrap().interface();
    let switch = iface
        .vars
        .iter()
        .find(|v| v.name == "shear")
        .expect("the switch");
    assert_eq!(switch.start, Some(1.0));
    assert_eq!(text.matches("shear: {").count(), 3);
    // off, the bed is the shipped one to the bit; on, the fitted constrictor (PKC)
    // narrows the flowing bed
    let off = cbf_of(&text, &[("shear", 0.0)]);
    assert_eq!(off, cbf_of(&shipped(), &[]));
    let on = cbf_of(&text, &[]);
    assert!(on < 0.99 * off, "{on} against {off}");
    // the candidate `cerebral_bed_network --shear` wrote (model card §7h) carries the
    // same signal on its three generations and publishes the switch
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/networks/candidates/cerebral_bed_shear.yaml"
    );
    let candidate = std::fs::read_to_string(path).expect("the shear candidate");
    let line = "    shear: {pathway: pkc, K: 1.6064382290183812e0, n: 2e0, gain: 1e0}";
    assert_eq!(candidate.matches(line).count(), 3, "{line}");
    let iface = NetworkModel::from_text(&candidate).unwrap().interface();
    assert!(iface.vars.iter().any(|v| v.name == "shear"));
}
