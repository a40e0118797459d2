//! The thin linear-elastic wall of 1D network models in the vessel's segment (issue 17,
//! `docs/model-card-network.md` §3), against exact physics: the steady flow through a
//! compliant tube, and the pulse wave speed of the law.

use self_regulated_vessel::params::{LinearWallParams, Params};
use self_regulated_vessel::units::MMHG;
use self_regulated_vessel::vessel::{Inputs, Vessel};
use std::f64::consts::PI;

fn tube(length: f64, n: u32, dt_max: f64, wall: LinearWallParams) -> Params {
    let mut p = Params {
        active: false,
        linear_wall: Some(wall),
        ..Params::default()
    };
    p.geometry.length = length;
    p.numerics.n_elements = n;
    p.numerics.dt_max = dt_max;
    p
}

fn at(p_in: f64, p_out: f64) -> Inputs {
    Inputs {
        p_in,
        p_out,
        ..Inputs::default()
    }
}

fn beta(w: &LinearWallParams) -> f64 {
    4.0 / 3.0 * w.young * w.h0 / w.r_proximal
}

/// 1 mm radius, 2 mm... a cerebral artery of E = 1.6 MPa, h0 = 0.2 mm (CGS).
const ARTERY: LinearWallParams = LinearWallParams {
    young: 1.6e7,
    h0: 0.02,
    r_proximal: 0.1,
    r_distal: 0.1,
};

#[test]
fn steady_flow_through_the_compliant_tube_is_poiseuille_integrated_over_the_law() {
    // steady 1D momentum, ρ d(Q²/A)/dz + A dP/dz = −8πμ Q/A, with A = A0 (1 + P/β)²:
    // (A² − ρQ² A'/A) dP = −8πμQ dz integrates to
    // K − ρ Q² ln(A_in/A_out) = 8πμ L Q, K = A0² β [(1 + P_in/β)⁵ − (1 + P_out/β)⁵] / 5
    // (convection takes 4·10⁻⁵ of the Poiseuille flow here: 1 mmHg at 100 mmHg)
    let (p_in, p_out, length) = (100.5 * MMHG, 99.5 * MMHG, 5.0);
    let b = beta(&ARTERY);
    let a0 = PI * ARTERY.r_proximal.powi(2);
    let defaults = Params::default().blood;
    let (mu, rho) = (defaults.mu, defaults.rho);
    let (x_in, x_out) = (1.0 + p_in / b, 1.0 + p_out / b);
    let k = a0 * a0 * b * (x_in.powi(5) - x_out.powi(5)) / 5.0;
    let (qa, qb) = (
        rho * (x_in * x_in / (x_out * x_out)).ln(),
        8.0 * PI * mu * length,
    );
    let exact = 2.0 * k / (qb + (qb * qb + 4.0 * qa * k).sqrt());
    let mut errors = Vec::new();
    for n in [10, 40, 160] {
        let mut v = Vessel::new(tube(length, n, 5e-4, ARTERY)).unwrap();
        v.initialize(&at(p_in, p_out)).unwrap();
        let q = v.outputs().q_in;
        errors.push((q - exact) / exact);
    }
    // the uniform tube's steady state is exact up to the solver's tolerance on any grid
    // (measured 8.6·10⁻¹⁰, 8.1·10⁻¹⁰, 2.2·10⁻¹⁰)
    assert!(errors.iter().all(|e| e.abs() < 1e-8), "{errors:?}");
}

/// The time at which the pressure at node `j` first rises by `frac` of its peak rise
/// over `base` (linear interpolation between steps).
fn foot(times: &[f64], p: &[Vec<f64>], j: usize, base: f64, frac: f64) -> f64 {
    let peak = p.iter().map(|x| x[j] - base).fold(0.0, f64::max);
    let level = frac * peak;
    for k in 1..times.len() {
        let (a, b) = (p[k - 1][j] - base, p[k][j] - base);
        if a < level && b >= level {
            return times[k - 1] + (times[k] - times[k - 1]) * (level - a) / (b - a);
        }
    }
    f64::NAN
}

#[test]
fn a_pulse_travels_at_the_wave_speed_of_the_law() {
    // a soft 50 cm tube (E = 0.4 MPa, R0 = 5 mm, h0 = 0.5 mm): β = (4/3) E h0 / R0 and
    // c² = (A/ρ) dP/dA = β √(A/A0) / (2ρ) at the mean pressure P0
    let wall = LinearWallParams {
        young: 4e6,
        h0: 0.05,
        r_proximal: 0.5,
        r_distal: 0.5,
    };
    let (length, n, dt) = (50.0, 200, 2.5e-5);
    let p0 = 80.0 * MMHG;
    let rho = Params::default().blood.rho;
    let b = beta(&wall);
    let c = (b * (1.0 + p0 / b) / (2.0 * rho)).sqrt();
    let mut v = Vessel::new(tube(length, n, dt, wall)).unwrap();
    v.initialize(&at(p0, p0)).unwrap();
    // a 10 ms sin² pulse of 2 mmHg at the inlet, the outlet held at P0
    let (width, dp) = (0.01, 2.0 * MMHG);
    let pulse = |t: f64| {
        if t < width {
            p0 + dp * (PI * t / width).sin().powi(2)
        } else {
            p0
        }
    };
    let (mut times, mut p) = (vec![0.0], vec![v.state().p.clone()]);
    let h = 1e-4;
    let steps = (0.7 * length / c / h) as usize + (width / h) as usize + 50;
    for k in 0..steps {
        let t = k as f64 * h;
        let (now, next) = (at(pulse(t), p0), at(pulse(t + h), p0));
        let rate = Inputs {
            p_in: (next.p_in - now.p_in) / h,
            p_out: 0.0,
            ..Inputs::default()
        };
        v.step(
            h,
            &now,
            &Inputs {
                p_venous: 0.0,
                p_ext: 0.0,
                ..rate
            },
        )
        .unwrap();
        times.push(t + h);
        p.push(v.state().p.clone());
    }
    // foot to foot between a quarter and a half of the tube (before any reflection from
    // the outlet returns), at 10 % of each node's own peak
    let (j1, j2) = (n as usize / 4, n as usize / 2);
    let transit = foot(&times, &p, j2, p0, 0.1) - foot(&times, &p, j1, p0, 0.1);
    let expected = (j2 - j1) as f64 * length / n as f64 / c;
    // measured −0.8 % (22.56 ms against 22.75 ms, c = 5.49 m/s)
    let rel = (transit - expected) / expected;
    assert!(
        rel.abs() < 0.02,
        "transit {transit} s, L/c {expected} s ({rel:+.4})"
    );
}

#[test]
fn a_linear_elastic_wall_carries_no_tone() {
    let mut p = tube(1.0, 10, 5e-4, ARTERY);
    p.active = true;
    let e = Vessel::new(p).unwrap_err().to_string();
    assert!(e.contains("linear-elastic wall carries no tone"), "{e}");
    let mut p = tube(1.0, 10, 5e-4, ARTERY);
    p.linear_wall.as_mut().unwrap().young = 0.0;
    assert!(Vessel::new(p).unwrap_err().to_string().contains("young"));
}
