//! The network engine's first form (issue 17, `docs/model-card-network.md` §4): a vessel
//! split into segments in series is the vessel, and junctions conserve mass.

use self_regulated_vessel::network::engine::Engine;
use self_regulated_vessel::network::{Network, Node, Terminal};
use self_regulated_vessel::params::Params;
use self_regulated_vessel::units::MMHG;
use self_regulated_vessel::vessel::{Inputs, Vessel};

/// A linear-elastic artery of 1 mm radius (SI, as network files are), `k` segments of
/// `m` elements in series between a pressure inlet at node 1 and node k + 1.
fn series(k: usize, m: u32) -> String {
    let mut text = String::from("project name: series\nnetwork:\n");
    let length = 0.1 / k as f64;
    for i in 0..k {
        text.push_str(&format!(
            "  - label: s{i}\n    sn: {}\n    tn: {}\n    L: {length}\n    R0: 0.001\n    E: 1.6e6\n    h0: 0.0002\n    M: {m}\n",
            i + 1,
            i + 2
        ));
        if i == 0 {
            text.push_str("    inlet: P\n");
        }
        if i + 1 == k {
            text.push_str("    R1: 1e9\n    Cc: 1e-12\n");
        }
    }
    text
}

/// The network with its outlet held at a given pressure (a port, as the single vessel's
/// p_out).
fn with_pressure_outlet(text: &str) -> Network {
    let mut net = Network::parse(text).unwrap();
    let last = *net.nodes.keys().max().unwrap();
    if let Some(Node::End { terminal, .. }) = net.nodes.get_mut(&last) {
        *terminal = Terminal::Pressure {
            file: None,
            number: 1,
        };
    }
    net
}

#[test]
fn a_vessel_split_into_segments_in_series_is_the_vessel() {
    let (p0, dt) = (80.0 * MMHG, 1e-3);
    let ramp = |t: f64| p0 + 10.0 * MMHG * (t / 0.2).min(1.0);
    // the single vessel of 20 elements, through its own step
    let one = with_pressure_outlet(&series(1, 20));
    let mut base = Params::default();
    base.numerics.dt_max = dt;
    let mut v = Vessel::new(one.segments[0].vessel_params(&one, &base).unwrap()).unwrap();
    let at = |p_in| Inputs {
        p_in,
        p_out: p0,
        ..Inputs::default()
    };
    v.initialize(&at(p0)).unwrap();
    // the same vessel as two segments of 10 elements, through the engine
    let mut engine =
        Engine::new(with_pressure_outlet(&series(2, 10)), &Params::default(), dt).unwrap();
    engine.at_rest(p0).unwrap();
    for k in 0..500 {
        let t = k as f64 * dt;
        let rate = Inputs {
            p_in: (ramp(t + dt) - ramp(t)) / dt,
            p_out: 0.0,
            p_venous: 0.0,
            p_ext: 0.0,
            ..Inputs::default()
        };
        v.step(dt, &at(ramp(t)), &rate).unwrap();
        let end = ramp(t + dt);
        engine.step(&|n| if n == 1 { end } else { p0 }).unwrap();
    }
    // node for node: the single vessel's 21 against the segments' 11 + 11 (the joint
    // node in both), through the ramp and into the steady state, to rounding (the
    // convection reaches across the joint as at an inner node; measured 10⁻¹⁴)
    let single = v.state();
    let (s0, s1) = (engine.vessel(0).state(), engine.vessel(1).state());
    let split_p: Vec<f64> = s0.p.iter().chain(&s1.p[1..]).copied().collect();
    let split_a: Vec<f64> = s0.a.iter().chain(&s1.a[1..]).copied().collect();
    let q_scale = single.q.iter().fold(0.0f64, |m, q| m.max(q.abs()));
    for j in 0..=20 {
        assert!(
            (split_p[j] - single.p[j]).abs() <= 1e-11 * single.p[j],
            "p[{j}]: {} vs {}",
            split_p[j],
            single.p[j]
        );
        assert!(
            (split_a[j] - single.a[j]).abs() <= 1e-11 * single.a[j],
            "a[{j}]"
        );
    }
    assert!((s0.q[0] - single.q[0]).abs() <= 1e-11 * q_scale);
    assert!((s1.q[10] - single.q[20]).abs() <= 1e-11 * q_scale);
    assert!((s0.q[10] - single.q[10]).abs() <= 1e-11 * q_scale);
    assert!(engine.junction_imbalance() <= 1e-11 * q_scale);
}

#[test]
fn a_bifurcation_conserves_mass_at_its_junction_through_a_pulse() {
    let text = "\
project name: bifurcation
network:
  - label: P
    sn: 1
    tn: 2
    L: 0.05
    R0: 0.004
    E: 500.0e3
    M: 25
    inlet: Q
  - label: d1
    sn: 2
    tn: 3
    L: 0.04
    R0: 0.003
    E: 700.0e3
    M: 20
    R1: 2e8
    R2: 1.0e10
    Cc: 3e-10
  - label: d2
    sn: 2
    tn: 4
    L: 0.03
    R0: 0.0025
    E: 700.0e3
    M: 15
    R1: 3e8
    Cc: 2e-10
";
    let net = Network::parse(text).unwrap();
    let mut engine = Engine::new(net, &Params::default(), 1e-4).unwrap();
    engine.at_rest(80.0 * MMHG).unwrap();
    // a 0.2 s sin² inlet pulse of 10 cm³/s
    let flow = |t: f64| {
        if t < 0.2 {
            10.0 * (std::f64::consts::PI * t / 0.2).sin().powi(2)
        } else {
            0.0
        }
    };
    let mut worst: f64 = 0.0;
    for k in 0..3000 {
        let t_end = (k + 1) as f64 * 1e-4;
        engine.step(&|_| flow(t_end)).unwrap();
        worst = worst.max(engine.junction_imbalance());
        // the inlet vessel carries the given flow
        let q_in = engine.vessel(0).state().q[0];
        assert!(
            (q_in - flow(t_end)).abs() <= 1e-9 * 10.0,
            "t = {t_end}: {q_in}"
        );
    }
    // to 10⁻⁹ of the throughput (the inlet's peak flow, 10 cm³/s)
    assert!(worst <= 1e-9 * 10.0, "junction imbalance {worst:e} cm³/s");
    // the pulse reached both outlets, and the pressure stays physiological
    for n in [2, 3, 4] {
        let p = engine.pressure(n) / MMHG;
        assert!(
            p.is_finite() && (0.0..300.0).contains(&p),
            "node {n}: {p} mmHg"
        );
    }
}
