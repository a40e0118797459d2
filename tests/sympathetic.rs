//! The sympathetic signal of the vessel (issue 27 §4, docs/model-card-network.md §7i): on,
//! activity constricts through the PKC pathway, more with more activity and a larger gain;
//! the cAMP pathway acts only against the signals that relax actin (here CO₂); its factor
//! is the formula's; a bad activity is refused with its name. Off or at rest it changes
//! nothing, bit for bit.

use self_regulated_vessel::params::Params;
use self_regulated_vessel::signals::co2::Co2Params;
use self_regulated_vessel::signals::sympathetic::{Pathway, SympatheticParams};
use self_regulated_vessel::units::mmhg;
use self_regulated_vessel::vessel::{Inputs, Signals, Vessel};

fn inputs(s: f64) -> Inputs {
    Inputs {
        p_in: mmhg(80.0),
        p_out: mmhg(70.0),
        signals: Signals {
            sympathetic: s,
            ..Signals::default()
        },
        ..Inputs::default()
    }
}

/// The steady mean inner diameter and the signal's factor at activity `s`.
fn at(params: Params, s: f64) -> (f64, f64) {
    let mut v = Vessel::new(params).unwrap();
    v.initialize(&inputs(s)).unwrap();
    let o = v.outputs();
    (o.d_inner_mean, o.sympathetic_factor)
}

fn sympathetic(pathway: Pathway, gain: f64) -> SympatheticParams {
    SympatheticParams {
        enabled: true,
        pathway,
        gain,
    }
}

#[test]
fn through_pkc_activity_constricts_more_with_more_activity_and_gain() {
    let p = Params {
        sympathetic: sympathetic(Pathway::Pkc, 0.5),
        ..Params::default()
    };
    let (d0, f0) = at(p, 0.0);
    assert_eq!(f0, 1.0);
    assert_eq!(d0, at(Params::default(), 0.0).0);
    let d: Vec<f64> = [0.0, 0.5, 1.0, 2.0]
        .iter()
        .map(|&s| {
            let (d, f) = at(p, s);
            assert_eq!(f, p.sympathetic.factor(s));
            d
        })
        .collect();
    assert!(d.windows(2).all(|w| w[1] < w[0]), "{d:?}");
    let stronger = Params {
        sympathetic: sympathetic(Pathway::Pkc, 0.9),
        ..p
    };
    assert!(at(stronger, 1.0).0 < d[2]);
}

#[test]
fn through_camp_it_undoes_only_the_relaxation_of_the_other_signals() {
    // alone, the cAMP pathway has nothing to undo
    let alone = Params {
        sympathetic: sympathetic(Pathway::Camp, 0.5),
        ..Params::default()
    };
    assert_eq!(at(alone, 1.0).0, at(alone, 0.0).0);
    // with the CO2 signal relaxing actin at normocapnia, it constricts back towards the
    // vessel without that signal, never beyond it
    let co2 = Co2Params {
        enabled: true,
        ..Co2Params::default()
    };
    let with = Params { co2, ..alone };
    let without_co2 = at(Params::default(), 0.0).0;
    let (relaxed, strong) = (at(with, 0.0).0, at(with, 10.0).0);
    assert!(relaxed > without_co2, "{relaxed} {without_co2}");
    assert!(at(with, 1.0).0 < relaxed);
    assert!(strong < at(with, 1.0).0 && strong >= without_co2 * (1.0 - 1e-9));
}

#[test]
fn a_bad_activity_is_refused_with_its_name() {
    let mut v = Vessel::new(Params::default()).unwrap();
    for bad in [-0.1, 10.5, f64::NAN, f64::INFINITY] {
        let e = v.initialize(&inputs(bad)).unwrap_err().to_string();
        assert!(e.contains("sympathetic"), "{bad}: {e}");
    }
}
