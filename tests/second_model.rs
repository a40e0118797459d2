//! The FMI layer is generic in fact (issue 20): the three-element Windkessel, a second
//! model behind the same instance, gets the layer's checks, refusals with reasons, FMU
//! state and serialization, and the two models' states and GUIDs do not mix.

mod support;

use self_regulated_vessel::models::{vessel, windkessel};
use support::fmu::{Fmu, CAPTURE, DISCARD, ERROR, OK};

fn vr(name: &str) -> u32 {
    windkessel::all_variables()
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .vr
}

fn wk(name: &str) -> Fmu {
    Fmu::try_of_model(name, true, windkessel::guid()).expect("instantiated by its GUID")
}

#[test]
fn the_guid_chooses_the_model_and_an_unknown_one_is_refused_naming_both() {
    let w = wk("wk");
    assert_eq!(w.setup(0.0, None), OK);
    w.init();
    // the Windkessel's outputs, not the vessel's: P_Z is the divider of the defaults
    let p_wk = w.get_real(&[vr("p_wk")]).1[0];
    let (p_in, p_v) = (
        w.get_real(&[vr("p_in")]).1[0],
        w.get_real(&[vr("p_venous")]).1[0],
    );
    let (z, r) = (
        w.get_real(&[vr("z_art")]).1[0],
        w.get_real(&[vr("r_vb")]).1[0],
    );
    assert!((p_wk - (p_v + (p_in - p_v) * r / (z + r))).abs() < 1e-9 * p_wk);
    assert!(Fmu::try_of_model("none", true, "{not-a-model}").is_none());
    assert_ne!(windkessel::guid(), vessel::guid());
}

#[test]
fn the_layers_checks_refuse_bad_calls_with_reasons() {
    let w = wk("wk");
    assert_eq!(w.setup(0.0, None), OK);
    // a value outside the published range, named with the range in SI
    let refused = |status, needles: &[&str]| {
        assert_eq!(status, ERROR);
        if CAPTURE {
            w.expect_logged(ERROR, needles);
        }
    };
    refused(
        w.set_real(&[vr("z_art")], &[0.0]),
        &["`z_art` = 0", "Pa·s/m³"],
    );
    // an output, and a value reference the model does not have
    refused(
        w.set_real(&[vr("q_in")], &[1.0]),
        &["`q_in` is an output and cannot be set"],
    );
    refused(
        w.set_real(&[99], &[1.0]),
        &["value reference 99 does not exist (valid: 0..8)"],
    );
    w.init();
    // a parameter is fixed after initialisation
    assert_eq!(w.set_real(&[vr("c_wk")], &[1e-8]), ERROR);
    if CAPTURE {
        w.expect_logged(ERROR, &["parameter `c_wk` is fixed"]);
    }
    // a step past the work bound is discarded with the state kept
    assert_eq!(w.set_real(&[vr("p_in")], &[12000.0]), OK);
    assert_eq!(w.do_step(0.0, 1e4), DISCARD);
    if CAPTURE {
        w.expect_logged(DISCARD, &["more than 1e6", "state kept at t = 0 s"]);
    }
    assert_eq!(w.last_successful_time(), (OK, 0.0));
    assert_eq!(w.do_step(0.0, 0.01), OK);
}

#[test]
fn fmu_state_and_serialization_restore_bit_for_bit() {
    let w = wk("wk");
    assert_eq!(w.setup(0.0, None), OK);
    w.init();
    assert_eq!(w.set_real(&[vr("p_in")], &[16000.0]), OK);
    assert_eq!(w.do_step(0.0, 0.01), OK);
    let saved = w.get_state();
    let bytes = w.serialize(saved);
    let run = |w: &Fmu| {
        let mut t = 0.01;
        let mut out = Vec::new();
        for _ in 0..20 {
            assert_eq!(w.do_step(t, 0.005), OK);
            t += 0.005;
            out.push(w.get_real(&[vr("p_wk"), vr("q_in")]).1);
        }
        out
    };
    let first = run(&w);
    assert_eq!(w.set_state(saved), OK);
    assert_eq!(run(&w), first);
    let other = wk("other");
    let (s, restored) = other.deserialize(&bytes);
    assert_eq!(s, OK);
    assert_eq!(other.set_state(restored), OK);
    assert_eq!(run(&other), first);
    // a vessel does not take the Windkessel's state (another model's GUID)
    let v = Fmu::new("vessel", true);
    assert_eq!(v.deserialize(&bytes).0, ERROR);
    if CAPTURE {
        v.expect_logged(ERROR, &["saved by another build of this FMU"]);
    }
    w.free_state(saved);
    other.free_state(restored);
}
