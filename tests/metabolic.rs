//! The metabolic signal and the tissue's O₂ balance (issue 19, docs/model-card-metabolic.md):
//! off, they (and the shear signal, tests/shear.rs) change nothing, bit for bit, whatever their parameters and inputs; on, a
//! lower tissue PO₂ dilates; with the compartment on, the initialisation is the joint
//! steady state of vessel and tissue, and transients keep the O₂ balance step by step.

use self_regulated_vessel::params::Params;
use self_regulated_vessel::signals::co2::Co2Params;
use self_regulated_vessel::signals::metabolic::{MetabolicParams, Pathway, TissueParams};
use self_regulated_vessel::signals::shear::{Pathway as ShearPathway, ShearParams};
use self_regulated_vessel::signals::sympathetic::{
    Pathway as SympatheticPathway, SympatheticParams,
};
use self_regulated_vessel::units::{mmhg, MMHG};
use self_regulated_vessel::vessel::{Inputs, Outputs, Signals, Vessel};

fn inputs(p_in: f64, p_out: f64, signals: Signals) -> Inputs {
    Inputs {
        p_in: mmhg(p_in),
        p_out: mmhg(p_out),
        signals,
        ..Inputs::default()
    }
}

/// Steady state at 80/70 mmHg, then 2 s of a ramp to 100/70 mmHg in 10 ms steps: the
/// outputs after each.
fn run(params: Params, signals: Signals) -> Vec<Outputs> {
    let start = inputs(80.0, 70.0, signals);
    let end = inputs(100.0, 70.0, signals);
    let mut v = Vessel::new(params).unwrap();
    v.initialize(&start).unwrap();
    let mut out = vec![v.outputs()];
    let h = 0.01;
    let rate = start.rate_towards(&end, 2.0);
    for k in 0..200 {
        v.step(h, &start.advanced(&rate, k as f64 * h), &rate)
            .unwrap();
        out.push(v.outputs());
    }
    out
}

/// The bits of the outputs that existed before issue 19.
fn bits(o: &[Outputs]) -> Vec<u64> {
    o.iter()
        .flat_map(|o| {
            let mut v = vec![
                o.q_in,
                o.q_out,
                o.q_venous,
                o.a_in,
                o.a_out,
                o.a_mean,
                o.d_inner_mean,
                o.d_outer_mean,
                o.compliance,
                o.resistance,
                o.volume,
                o.p_outlet,
                o.p_wk,
                o.f_actin,
                o.n_amp,
                o.u_fs,
                o.active_stress,
                o.k_pse,
            ];
            v.extend(o.xi);
            v
        })
        .map(f64::to_bits)
        .collect()
}

#[test]
fn off_the_options_change_nothing_bit_for_bit() {
    let base = run(Params::default(), Signals::default());
    let mut other = Params {
        metabolic: MetabolicParams {
            enabled: false,
            pathway: Pathway::Actin,
            k_po2: mmhg(40.0),
            n: 7.0,
            gain: 0.9,
            tau: 30.0,
        },
        ..Params::default()
    };
    other.tissue.cmro2 = 1.0;
    other.tissue.p50 = mmhg(30.0);
    other.co2 = Co2Params {
        enabled: false,
        pathway: Pathway::Lc20,
        k_co2: mmhg(20.0),
        n: 9.0,
        gain: 1.0,
    };
    other.shear = ShearParams {
        enabled: false,
        pathway: ShearPathway::Rok,
        k_shear: 3.0,
        n: 6.0,
        gain: 1.0,
    };
    let signals = Signals {
        p_o2_tissue: mmhg(2.0),
        p_o2_arterial: mmhg(400.0),
        p_co2_arterial: mmhg(80.0),
        sympathetic: 3.0,
    };
    other.sympathetic = SympatheticParams {
        enabled: false,
        pathway: SympatheticPathway::Camp,
        gain: 0.9,
    };
    let off = run(other, signals);
    assert_eq!(bits(&base), bits(&off));
    assert!(off.iter().all(|o| o.met_factor == 1.0
        && o.o2_delivery == 0.0
        && o.shear_factor == 1.0
        && o.co2_factor == 1.0));
}

fn metabolic() -> Params {
    Params {
        metabolic: MetabolicParams {
            enabled: true,
            ..MetabolicParams::default()
        },
        ..Params::default()
    }
}

#[test]
fn a_lower_tissue_po2_dilates_through_either_pathway() {
    for pathway in [Pathway::Lc20, Pathway::Actin] {
        let mut p = metabolic();
        p.metabolic.pathway = pathway;
        let diameters: Vec<f64> = [40.0, 15.0, 5.0]
            .iter()
            .map(|&po2| {
                let signals = Signals {
                    p_o2_tissue: mmhg(po2),
                    ..Signals::default()
                };
                let mut v = Vessel::new(p).unwrap();
                v.initialize(&inputs(80.0, 70.0, signals)).unwrap();
                let o = v.outputs();
                assert_eq!(o.met_factor, p.metabolic.factor(mmhg(po2)));
                assert!((o.po2_tissue - mmhg(po2)).abs() < 1e-9);
                o.d_inner_mean
            })
            .collect();
        assert!(
            diameters.windows(2).all(|w| w[1] > w[0]),
            "{pathway:?}: diameters at 40, 15, 5 mmHg: {diameters:?}"
        );
    }
}

/// A bed of 400 default vessels perfusing 0.05 cm³ of tissue at a cortical CMRO2
/// (3.5 mL O2/100 g/min), the metabolic signal on.
fn bed() -> Params {
    let mut p = metabolic();
    p.n_parallel = 400.0;
    p.tissue = TissueParams {
        enabled: true,
        cmro2: 3.5 / 100.0 / 60.0 * 0.05,
        volume: 0.05,
        blood_volume: 0.05 * 0.03,
        ..TissueParams::default()
    };
    p
}

#[test]
fn with_the_tissue_the_initialisation_is_the_joint_steady_state() {
    let p = bed();
    let mut v = Vessel::new(p).unwrap();
    let at = inputs(80.0, 70.0, Signals::default());
    v.initialize(&at).unwrap();
    let o = v.outputs();
    let t = &p.tissue;
    let p_a = at.signals.p_o2_arterial;
    // the tissue is steady at the vessel's flow ...
    let balance = t.balance(o.po2_tissue, o.q_in, p_a);
    assert!(
        balance.abs() <= 1e-9 * o.o2_delivery,
        "{balance} of {}",
        o.o2_delivery
    );
    assert!((o.o2_consumption - t.consumption(o.po2_tissue)).abs() <= 1e-15);
    // ... and the vessel's tone reads that PO2 (signal on, a PO2 between 0 and arterial)
    assert!(o.po2_tissue > 0.0 && o.po2_tissue < p_a);
    assert_eq!(o.met_factor, p.metabolic.factor(o.po2_tissue));
    // a step from there stays there
    let before = o.po2_tissue;
    v.step(1.0, &at, &at.rate_towards(&at, 1.0)).unwrap();
    let drift = (v.outputs().po2_tissue - before).abs();
    assert!(
        drift <= 1e-7 * before,
        "PO2 drifted by {} mmHg",
        drift / MMHG
    );
}

#[test]
fn a_transient_keeps_the_tissue_o2_balance_step_by_step() {
    // one internal step per call (h = dt_max), so each step's end flow is seen here
    let p = bed();
    let t = p.tissue;
    let h = p.numerics.dt_max;
    let mut v = Vessel::new(p).unwrap();
    let start = inputs(80.0, 70.0, Signals::default());
    v.initialize(&start).unwrap();
    let p_a = start.signals.p_o2_arterial;
    let po2_0 = v.outputs().po2_tissue;
    let end = inputs(110.0, 70.0, Signals::default());
    let rate = start.rate_towards(&end, 0.5);
    let (mut inflow, mut net) = (0.0, 0.0);
    for k in 0..2000 {
        let now = if k < 1000 {
            start.advanced(&rate, k as f64 * h)
        } else {
            end
        };
        let r = if k < 1000 {
            rate
        } else {
            end.rate_towards(&end, 1.0)
        };
        v.step(h, &now, &r).unwrap();
        let o = v.outputs();
        inflow += h * o.o2_delivery;
        net += h * t.balance(o.po2_tissue, o.q_in, p_a);
    }
    let po2 = v.outputs().po2_tissue;
    let change = t.store(po2) - t.store(po2_0);
    assert!(
        (change - net).abs() <= 1e-9 * inflow,
        "store change {change}, fluxes {net}, of {inflow} delivered"
    );
    // the pressure rise brought more flow and more O2
    assert!(po2 > po2_0, "PO2 {} -> {} mmHg", po2_0 / MMHG, po2 / MMHG);
}

#[test]
fn a_lagged_signal_follows_a_po2_step_with_its_time_constant() {
    let mut p = metabolic();
    p.metabolic.tau = 10.0;
    let m = p.metabolic;
    let at = |po2: f64| Signals {
        p_o2_tissue: mmhg(po2),
        ..Signals::default()
    };
    let mut v = Vessel::new(p).unwrap();
    let start = inputs(80.0, 70.0, at(40.0));
    v.initialize(&start).unwrap();
    let a0 = m.activation(mmhg(40.0));
    assert_eq!(
        v.outputs().met_factor,
        m.factor_at(a0),
        "starts at its equilibrium"
    );
    // the tissue PO2 drops to 5 mmHg and is held: a(t) = A + (a0 - A) e^(-t/tau)
    let low = inputs(80.0, 70.0, at(5.0));
    let target = m.activation(mmhg(5.0));
    let still = low.rate_towards(&low, 1.0);
    for k in 0..10 {
        v.step(1.0, &low, &still).unwrap();
        let t = (k + 1) as f64;
        let a = target + (a0 - target) * (-t / m.tau).exp();
        let f = v.outputs().met_factor;
        assert!(
            (f - m.factor_at(a)).abs() < 1e-12,
            "t = {t}: {f} against {}",
            m.factor_at(a)
        );
    }
}
