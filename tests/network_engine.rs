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
            value: 0.0,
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
        engine.step(dt, &|n| if n == 1 { end } else { p0 }).unwrap();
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
    outlet: wk2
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
        engine.step(1e-4, &|_| flow(t_end)).unwrap();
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

/// The pressure at the middle of a 50 cm linear-elastic tube (c = 5.5 m/s) after a
/// 10 ms pulse of 2 mmHg at its pressure inlet, its outlet a reflection coefficient
/// `rt`: the incident pulse's peak there, and the peak of what returns from the outlet.
fn incident_and_reflected(rt: f64) -> (f64, f64) {
    let text = format!(
        "network:\n  - label: tube\n    sn: 1\n    tn: 2\n    L: 0.5\n    R0: 0.005\n    E: 4.0e5\n    h0: 0.0005\n    M: 200\n    inlet: P\n    Rt: {rt}\n"
    );
    let dt = 2.5e-5;
    let mut engine = Engine::new(Network::parse(&text).unwrap(), &Params::default(), dt).unwrap();
    let p0 = 80.0 * MMHG;
    engine.at_rest(p0).unwrap();
    let (width, dp) = (0.01, 2.0 * MMHG);
    let pulse = |t: f64| {
        if t < width {
            p0 + dp * (std::f64::consts::PI * t / width).sin().powi(2)
        } else {
            p0
        }
    };
    // c = √(β √(A/A0)/(2ρ)) at 80 mmHg (tests/linear_wall.rs): 5.49 m/s; the middle is
    // reached at 46 ms, the outlet's reflection returns there at 137 ms, and the inlet's
    // (a pressure end) only after 182 ms
    let (mut incident, mut reflected) = (0.0f64, 0.0f64);
    for k in 0..6400 {
        let t_end = (k + 1) as f64 * dt;
        engine.step(dt, &|_| pulse(t_end)).unwrap();
        let mid = engine.vessel(0).state().p[100] - p0;
        if t_end < 0.09 {
            incident = incident.max(mid.abs());
        } else {
            reflected = if mid.abs() > reflected.abs() {
                mid
            } else {
                reflected
            };
        }
    }
    (incident, reflected)
}

#[test]
fn a_reflection_coefficient_of_0_absorbs_and_of_1_reflects() {
    let (i0, r0) = incident_and_reflected(0.0);
    let (i1, r1) = incident_and_reflected(1.0);
    let (ih, rh) = incident_and_reflected(0.5);
    // what returns, relative to what passed, is the coefficient times the friction's
    // attenuation over the 50 cm more it travelled (measured: 0.0026, 0.880, 0.445)
    assert!((r0 / i0).abs() < 0.01, "Rt = 0: {r0} of {i0}");
    let attenuation = r1 / i1;
    assert!((0.85..1.0).contains(&attenuation), "Rt = 1: {r1} of {i1}");
    let half = rh / ih / attenuation;
    assert!(
        (half - 0.5).abs() < 0.02,
        "Rt = 0.5: {rh} of {ih}, {half} once attenuated"
    );
}

/// A 37 ms sin² pulse of 2 mmHg (most of its energy at 10-40 Hz, the circle of Willis's
/// resonances) enters the same tube, now of 1 mm elements (openBF's circle's grid) at
/// Δt = 10⁻⁴ s (ours), with a fortieth of blood's viscosity, and rings for 1 s between the
/// inlet, held at its pressure, and a closed end: its height at the middle in the last
/// 90 ms over its height in the first pass (a pass every 91 ms).
#[test]
fn a_pulse_ringing_for_a_second_loses_what_friction_takes_and_little_more() {
    let mu = 1e-4;
    let text = format!(
        "blood:\n  rho: 1060.0\n  mu: {mu:e}\nnetwork:\n  - label: tube\n    sn: 1\n    tn: 2\n    L: 0.5\n    R0: 0.005\n    E: 4.0e5\n    h0: 0.0005\n    M: 500\n    inlet: P\n    Rt: 1.0\n"
    );
    let dt = 1e-4;
    let mut engine = Engine::new(Network::parse(&text).unwrap(), &Params::default(), dt).unwrap();
    let p0 = 80.0 * MMHG;
    engine.at_rest(p0).unwrap();
    let width = 0.037;
    let pulse =
        |t: f64| p0 + 2.0 * MMHG * (std::f64::consts::PI * t.min(width) / width).sin().powi(2);
    let (mut first, mut last) = (0.0f64, 0.0f64);
    for k in 0..10_000 {
        let t_end = (k + 1) as f64 * dt;
        engine.step(dt, &|_| pulse(t_end)).unwrap();
        let mid = (engine.vessel(0).state().p[250] - p0).abs();
        if t_end < 0.09 {
            first = first.max(mid);
        } else if t_end > 0.91 {
            last = last.max(mid);
        }
    }
    // a linear wave loses e^(−4μt/(ρR²)) to Poiseuille friction: 0.985 over 1 s at R = 5 mm
    let friction = (-4.0 * mu / (1060.0 * 0.005f64.powi(2))).exp();
    let kept = last / first;
    // measured 0.980; a scheme of openBF's kind keeps 0.50-0.62 on this grid
    // (examples/openbf_scheme_damping.py): 2 % per second is what the circle's ringing allows
    assert!(
        kept > friction - 0.02 && kept < friction + 0.01,
        "the pulse keeps {kept:.4} of its height, friction alone {friction:.4}"
    );
}

#[test]
fn a_failed_step_leaves_every_vessel_as_before_it() {
    // a stiff segment, then a very soft one whose lumen closes at about −2.6 Pa: both ends
    // at −40 mmHg are carried by the first and collapse the second, after the first has
    // stepped
    let text = "\
network:
  - label: stiff
    sn: 1
    tn: 2
    L: 0.05
    R0: 0.001
    E: 1.6e6
    h0: 0.0002
    M: 10
    inlet: P
  - label: soft
    sn: 2
    tn: 3
    L: 0.05
    R0: 0.005
    E: 1.0e3
    h0: 0.00001
    M: 10
    R1: 1e9
    Cc: 1e-12
";
    let mut engine = Engine::new(with_pressure_outlet(text), &Params::default(), 1e-3).unwrap();
    engine.at_rest(0.0).unwrap();
    engine.step(1e-3, &|_| 0.0).unwrap();
    let before: Vec<_> = (0..2).map(|k| engine.vessel(k).state().clone()).collect();
    let (t, p2) = (engine.time(), engine.pressure(2));
    let e = engine.step(1e-3, &|_| -40.0 * MMHG).unwrap_err();
    assert!(e.starts_with("soft"), "{e}");
    for (k, s) in before.iter().enumerate() {
        assert_eq!(engine.vessel(k).state(), s, "segment {k}");
    }
    assert_eq!((engine.time(), engine.pressure(2)), (t, p2));
    // and the engine goes on from there
    engine.step(1e-3, &|_| 0.0).unwrap();
}

#[test]
fn an_external_pressure_shifts_the_transmural_pressure_and_nothing_else() {
    // the file's `Pext` reaches the segment: with it, the steady state at inlet pressure
    // p is the one without it at p − Pext (the same area and flow), the Windkessel's
    // venous pressure shifted alike
    let steady = |p_ext: f64, p_in: f64, p_venous: f64| {
        let text = series(2, 10)
            .replace("    M: 10\n", &format!("    M: 10\n    Pext: {p_ext}\n"))
            .replace("    R1: 1e9\n", "    R1: 1e7\n    R2: 1e9\n");
        let mut e = Engine::new(Network::parse(&text).unwrap(), &Params::default(), 1e-3).unwrap();
        e.at_rest(0.0).unwrap();
        assert!(e.set_venous(3, p_venous));
        e.steady(&|_| p_in).unwrap();
        let st = e.vessel(1).state();
        (e.flow(0, 0), st.a[st.a.len() - 1])
    };
    let (shift, p_in, p_v) = (1333.22, 60.0 * MMHG, 10.0 * MMHG);
    let (q0, a0) = steady(0.0, p_in, p_v);
    let (q1, a1) = steady(shift / 10.0, p_in + shift, p_v + shift);
    assert!((q1 / q0 - 1.0).abs() < 1e-9, "{q1} against {q0}");
    assert!((a1 / a0 - 1.0).abs() < 1e-9, "{a1} against {a0}");
    // and it matters: the same inlet pressure with Pext narrows the vessel
    let (_, a2) = steady(shift / 10.0, p_in, p_v);
    assert!(a2 < a0 * (1.0 - 1e-4), "{a2} against {a0}");
}

/// Two linear-elastic segments in series, 3 mm and then 1.5 mm in radius (a quarter of
/// the lumen past their joint), between a pressure inlet raised from 90 to 92 mmHg over
/// 0.1 s and an outlet held at 90 mmHg, after 2 s (the steady flow, 0.35 m/s in the
/// narrow one): the static pressure at the joint's two sides, the total pressure
/// P + ρu²/2 at them, and the flows, with the file's `solver: joints`.
fn across_a_joint(joints: &str) -> ([f64; 2], [f64; 2], [f64; 2]) {
    let vessel = |i: u32, r0: f64, ends: &str| {
        format!("  - label: s{i}\n    sn: {}\n    tn: {}\n    L: 0.05\n    R0: {r0}\n    E: 4.0e5\n    h0: 0.0003\n    M: 20\n{ends}", i + 1, i + 2)
    };
    let text = format!(
        "solver:\n  joints: {joints}\nnetwork:\n{}{}",
        vessel(0, 0.003, "    inlet: P\n"),
        vessel(1, 0.0015, "    R1: 1e9\n    Cc: 1e-12\n")
    );
    let net = with_pressure_outlet(&text);
    let rho = net.rho * 1e-3; // g/cm³, as the engine's pressures are dyn/cm²
    let dt = 1e-4;
    let mut engine = Engine::new(net, &Params::default(), dt).unwrap();
    let p0 = 90.0 * MMHG;
    engine.at_rest(p0).unwrap();
    for k in 0..20_000 {
        let t = (k + 1) as f64 * dt;
        let p_in = p0 + 2.0 * MMHG * (t / 0.1).min(1.0);
        engine
            .step(dt, &|n| if n == 1 { p_in } else { p0 })
            .unwrap();
    }
    let (a, b) = (engine.vessel(0).state(), engine.vessel(1).state());
    let end = a.p.len() - 1;
    let (ua, ub) = (a.q[end] / a.a[end], b.q[0] / b.a[0]);
    (
        [a.p[end], b.p[0]],
        [a.p[end] + 0.5 * rho * ua * ua, b.p[0] + 0.5 * rho * ub * ub],
        [a.q[end], b.q[0]],
    )
}

#[test]
fn a_joint_keeps_the_static_pressure_or_with_joints_total_the_total_pressure() {
    let (p, total, q) = across_a_joint("static");
    assert!((p[0] - p[1]).abs() < 1e-9 * p[0], "static: {p:?}");
    let jump = total[1] - total[0]; // ρ(u_b² − u_a²)/2: the dynamic pressure gained
    assert!(
        jump > 0.3 * MMHG,
        "the narrow vessel's dynamic pressure: {jump}"
    );
    let (p, total, q_total) = across_a_joint("total");
    // the static pressure falls by the dynamic pressure gained, to the lag of one step
    // (the jump is taken from the velocities at the step's start) and the flow's residue
    let drop = p[0] - p[1];
    eprintln!(
        "static drop {:.4} mmHg, total-pressure residue {:.2e} of it, dynamic gain {:.4} mmHg",
        drop / MMHG,
        (total[0] - total[1]) / drop,
        jump / MMHG
    );
    assert!(
        (total[0] - total[1]).abs() < 1e-3 * drop && drop > 0.3 * MMHG,
        "total: static {p:?}, total {total:?}"
    );
    // mass either way, and the joint's drop takes that much less flow through the pair
    for q in [q, q_total] {
        assert!((q[0] - q[1]).abs() < 1e-9 * q[0].abs(), "flows {q:?}");
    }
    assert!(q_total[0] < q[0], "{q_total:?} against {q:?}");
}
