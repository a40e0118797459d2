//! The exported fmi2 functions called in-process (from the rlib), as a C master calls
//! them: random call sequences (no unwinding, sensible statuses), bad input, logging
//! categories, input derivatives, cancel/reset and parallel instances.

mod support;

use fmi_sys::fmi2::*;
use self_regulated_vessel::fmi as f;
use self_regulated_vessel::models::vessel::guid;
use self_regulated_vessel::variables::{self, Kind, Role};
use std::ffi::{CStr, CString};
use support::fmu::*;

const MMHG_PA: f64 = self_regulated_vessel::units::MMHG_PA;

/// The default inputs plus `p_in` (mmHg), `p_out = p_in - 1 mmHg`.
fn set_p_in(fmu: &Fmu, p_in_mmhg: f64) {
    let vrs = [vr("p_in"), vr("p_out")];
    let vals = [p_in_mmhg * MMHG_PA, (p_in_mmhg - 1.0) * MMHG_PA];
    assert_eq!(fmu.set_real(&vrs, &vals), OK);
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// A run of `steps` (communication step sizes) from an initialised instance, the inlet
/// following `p_in(t)` (mmHg) at each communication point; outputs after each step.
fn run(fmu: &Fmu, t0: f64, steps: &[f64], p_in: impl Fn(f64) -> f64) -> Vec<f64> {
    let mut t = t0;
    let mut all = Vec::new();
    for &h in steps {
        set_p_in(fmu, p_in(t + h));
        assert_eq!(fmu.do_step(t, h), OK, "step at t = {t}");
        t += h;
        all.extend(fmu.outputs());
    }
    all
}

fn ramp(t: f64) -> f64 {
    60.0 + 20.0 * (t / 0.5).clamp(0.0, 1.0)
}

// ---------------------------------------------------------------------------------
// bad input

#[test]
fn non_finite_and_inadmissible_values_are_refused_naming_variable_and_value() {
    let fmu = Fmu::new("bad", false);
    assert_eq!(fmu.setup(0.0, None), OK);
    assert_eq!(fmu.enter(), OK);
    let before = fmu.outputs();
    let cases: &[(&str, f64, &str)] = &[
        ("p_in", f64::NAN, "NaN"),
        ("p_out", f64::INFINITY, "inf"),
        ("p_ext", f64::NEG_INFINITY, "-inf"),
        ("p_in", 1500.0 * MMHG_PA, "199983"),
        ("p_venous", -60.0 * MMHG_PA, "-7999"),
        ("length", -0.001, "-0.001"),
        ("length", 0.0, "0"),
        ("length", f64::NAN, "NaN"),
        ("thickness_ratio", -0.2, "-0.2"),
        ("thickness_ratio", 2.5, "2.5"),
        ("r_outer_lf", -1e-4, "-0.0001"),
        ("mu", f64::INFINITY, "inf"),
        ("rho", 0.0, "0"),
        ("dt_max", -1e-3, "-0.001"),
        ("alpha", 1.5, "1.5"),
    ];
    for (name, value, shown) in cases {
        assert_eq!(fmu.set(name, *value), ERROR, "{name} = {value}");
        fmu.expect_logged(ERROR, &[&format!("`{name}`"), shown]);
    }
    // every Real parameter and input refuses a non-finite value, naming itself
    for name in names_where(|v| v.kind == Kind::Real && !matches!(v.role, Role::Output { .. })) {
        for bad in [f64::NAN, f64::INFINITY] {
            assert_eq!(fmu.set(name, bad), ERROR, "{name} = {bad}");
            fmu.expect_logged(ERROR, &[&format!("`{name}`")]);
        }
    }
    // a parameter checked under another internal name is still named as the master set it
    if variables::by_name("n_amp_max").is_some() {
        assert_eq!(fmu.set("n_amp_max", 1.5), ERROR);
        fmu.expect_logged(ERROR, &["`n_amp_max` = 1.5", "nothing was changed"]);
    }
    // integers and booleans out of their range
    for (name, value) in [
        ("n_elements", 0),
        ("n_elements", -1),
        ("simpson_segments", 3),
    ] {
        assert_eq!(fmu.set_integer(name, value), ERROR, "{name} = {value}");
        fmu.expect_logged(ERROR, &[&format!("`{name}`"), &value.to_string()]);
    }
    // a negative length among valid values: all or nothing
    let vrs = [vr("p_in"), vr("length")];
    assert_eq!(fmu.set_real(&vrs, &[70.0 * MMHG_PA, -0.1]), ERROR);
    fmu.expect_logged(ERROR, &["`length`", "-0.1", "nothing was changed"]);
    assert_eq!(fmu.get("p_in"), 60.0 * MMHG_PA);
    // nothing changed: the same outputs, and the instance initialises and steps
    assert_eq!(bits(&fmu.outputs()), bits(&before));
    assert_eq!(fmu.exit(), OK);
    assert_eq!(fmu.do_step(0.0, 0.01), OK);
    // the same refusals in step mode, and a parameter is fixed after initialisation
    assert_eq!(fmu.set("p_in", f64::NAN), ERROR);
    fmu.expect_logged(ERROR, &["`p_in`", "NaN"]);
    assert_eq!(fmu.set("length", 0.002), ERROR);
    fmu.expect_logged(ERROR, &["`length`", "fixed"]);
    assert_eq!(fmu.do_step(0.01, 0.01), OK);
}

#[test]
fn unknown_value_references_and_wrong_types_are_refused() {
    let fmu = Fmu::new("vr", false);
    fmu.init();
    let n = variables::TABLE.len() as u32;
    for bad in [n, n + 1, u32::MAX] {
        let (s, _) = fmu.get_real(&[vr("q_in"), bad]);
        assert_eq!(s, ERROR);
        fmu.expect_logged(ERROR, &[&format!("value reference {bad}")]);
        assert_eq!(fmu.set_real(&[bad], &[1.0]), ERROR);
        fmu.expect_logged(ERROR, &[&format!("value reference {bad}")]);
        let mut i = 0;
        assert_eq!(unsafe { f::fmi2GetInteger(fmu.c, &bad, 1, &mut i) }, ERROR);
        let mut b = 0;
        assert_eq!(unsafe { f::fmi2GetBoolean(fmu.c, &bad, 1, &mut b) }, ERROR);
        let mut p: fmi2String = std::ptr::null();
        assert_eq!(unsafe { f::fmi2GetString(fmu.c, &bad, 1, &mut p) }, ERROR);
        let d = 1.0;
        let o = 1;
        assert_eq!(
            unsafe { f::fmi2SetRealInputDerivatives(fmu.c, &bad, 1, &o, &d) },
            ERROR
        );
    }
    // an output cannot be set; a Real is not read as an Integer
    assert_eq!(fmu.set("q_in", 1.0), ERROR);
    fmu.expect_logged(ERROR, &["`q_in`", "output"]);
    let mut i = 0;
    assert_eq!(
        unsafe { f::fmi2GetInteger(fmu.c, &vr("p_in"), 1, &mut i) },
        ERROR
    );
    fmu.expect_logged(ERROR, &["`p_in`", "Real"]);
    // no String variables
    let s = c"x".as_ptr();
    assert_eq!(
        unsafe { f::fmi2SetString(fmu.c, &vr("p_in"), 1, &s) },
        ERROR
    );
    // still usable
    assert_eq!(fmu.do_step(0.0, 0.01), OK);
    assert!(fmu.outputs().iter().all(|x| x.is_finite()));
}

#[test]
fn null_pointers_are_refused() {
    let null = std::ptr::null_mut();
    // a null instance: every function returns fmi2Error, nothing is dereferenced
    unsafe {
        assert_eq!(f::fmi2SetupExperiment(null, 0, 0.0, 0.0, 0, 0.0), ERROR);
        assert_eq!(f::fmi2EnterInitializationMode(null), ERROR);
        assert_eq!(f::fmi2DoStep(null, 0.0, 1.0, 1), ERROR);
        assert_eq!(
            f::fmi2GetReal(null, std::ptr::null(), 0, null as *mut f64),
            ERROR
        );
        assert_eq!(f::fmi2Reset(null), ERROR);
        assert_eq!(f::fmi2Terminate(null), ERROR);
        assert_eq!(f::fmi2CancelStep(null), ERROR);
        assert_eq!(f::fmi2SetDebugLogging(null, 1, 0, std::ptr::null()), ERROR);
        f::fmi2FreeInstance(null);
    }
    // instantiation with null or wrong arguments gives no instance
    let g = CString::new(guid()).unwrap();
    let functions = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: null,
    };
    unsafe {
        let cs = fmi2Type_fmi2CoSimulation;
        let me = fmi2Type_fmi2ModelExchange;
        let n = c"i".as_ptr();
        let nul = std::ptr::null();
        assert!(f::fmi2Instantiate(nul, cs, g.as_ptr(), nul, &functions, 0, 0).is_null());
        assert!(f::fmi2Instantiate(c"".as_ptr(), cs, g.as_ptr(), nul, &functions, 0, 0).is_null());
        assert!(f::fmi2Instantiate(n, cs, nul, nul, &functions, 0, 0).is_null());
        assert!(f::fmi2Instantiate(n, cs, c"{x}".as_ptr(), nul, &functions, 0, 0).is_null());
        assert!(f::fmi2Instantiate(n, me, g.as_ptr(), nul, &functions, 0, 0).is_null());
        assert!(f::fmi2Instantiate(n, cs, g.as_ptr(), nul, std::ptr::null(), 0, 0).is_null());
        let c = f::fmi2Instantiate(n, cs, g.as_ptr(), nul, &functions, 0, 0);
        assert!(!c.is_null(), "a null resource location is fine");
        f::fmi2FreeInstance(c);
    }
    // null arrays with n > 0, null out-pointers
    let fmu = Fmu::new("null", false);
    fmu.init();
    let v = vr("q_in");
    let mut x = 0.0;
    unsafe {
        assert_eq!(f::fmi2GetReal(fmu.c, std::ptr::null(), 1, &mut x), ERROR);
        fmu.expect_logged(ERROR, &["`vr`", "null"]);
        assert_eq!(f::fmi2GetReal(fmu.c, &v, 1, std::ptr::null_mut()), ERROR);
        fmu.expect_logged(ERROR, &["`value`", "null"]);
        assert_eq!(
            f::fmi2SetReal(fmu.c, &vr("p_in"), 1, std::ptr::null()),
            ERROR
        );
        assert_eq!(
            f::fmi2SetInteger(fmu.c, std::ptr::null(), 2, std::ptr::null()),
            ERROR
        );
        assert_eq!(
            f::fmi2SetBoolean(fmu.c, std::ptr::null(), 1, std::ptr::null()),
            ERROR
        );
        assert_eq!(f::fmi2GetString(fmu.c, &v, 1, std::ptr::null_mut()), ERROR);
        let d = 0.0;
        assert_eq!(
            f::fmi2SetRealInputDerivatives(fmu.c, &vr("p_in"), 1, std::ptr::null(), &d),
            ERROR
        );
        assert_eq!(f::fmi2SetDebugLogging(fmu.c, 1, 2, std::ptr::null()), ERROR);
        let cats = [std::ptr::null()];
        assert_eq!(f::fmi2SetDebugLogging(fmu.c, 1, 1, cats.as_ptr()), ERROR);
        fmu.expect_logged(ERROR, &["categories[0]"]);
        assert_eq!(f::fmi2GetFMUstate(fmu.c, std::ptr::null_mut()), ERROR);
        assert_eq!(f::fmi2SetFMUstate(fmu.c, std::ptr::null_mut()), ERROR);
        assert_eq!(f::fmi2FreeFMUstate(fmu.c, std::ptr::null_mut()), ERROR);
        let mut size = 0;
        assert_eq!(
            f::fmi2SerializedFMUstateSize(fmu.c, std::ptr::null_mut(), &mut size),
            ERROR
        );
        let st = fmu.get_state();
        assert_eq!(
            f::fmi2SerializedFMUstateSize(fmu.c, st, std::ptr::null_mut()),
            ERROR
        );
        assert_eq!(f::fmi2SerializedFMUstateSize(fmu.c, st, &mut size), OK);
        assert_eq!(
            f::fmi2SerializeFMUstate(fmu.c, st, std::ptr::null_mut(), size),
            ERROR
        );
        let mut out: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(
            f::fmi2DeSerializeFMUstate(fmu.c, std::ptr::null(), 10, &mut out),
            ERROR
        );
        let bytes = fmu.serialize(st);
        assert_eq!(
            f::fmi2DeSerializeFMUstate(
                fmu.c,
                bytes.as_ptr() as _,
                bytes.len(),
                std::ptr::null_mut()
            ),
            ERROR
        );
        let mut t = 0.0;
        assert_eq!(f::fmi2GetRealStatus(fmu.c, 2, std::ptr::null_mut()), ERROR);
        assert_eq!(
            f::fmi2GetRealStatus(fmu.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t),
            OK
        );
        fmu.free_state(st);
        // zero-length requests with null arrays are fine
        assert_eq!(
            f::fmi2GetReal(fmu.c, std::ptr::null(), 0, std::ptr::null_mut()),
            OK
        );
        assert_eq!(
            f::fmi2SetReal(fmu.c, std::ptr::null(), 0, std::ptr::null()),
            OK
        );
    }
    assert_eq!(fmu.do_step(0.0, 0.01), OK, "still usable");
}

#[test]
fn calls_in_the_wrong_state_are_refused() {
    let fmu = Fmu::new("seq", false);
    // instantiated: no step, no reading, no exit, no terminate
    assert_eq!(fmu.do_step(0.0, 0.01), ERROR);
    fmu.expect_logged(
        ERROR,
        &["fmi2DoStep", "illegal call sequence", "Instantiated"],
    );
    let (s, _) = fmu.get_real(&[vr("q_in")]);
    assert_eq!(s, ERROR);
    assert_eq!(fmu.exit(), ERROR);
    assert_eq!(fmu.terminate(), ERROR);
    assert_eq!(fmu.last_successful_time().0, ERROR);
    assert_eq!(fmu.setup(0.0, None), OK);
    assert_eq!(fmu.enter(), OK);
    // initialisation mode: no setup, no second enter, no step
    assert_eq!(fmu.setup(0.0, None), ERROR);
    fmu.expect_logged(ERROR, &["fmi2SetupExperiment", "InitializationMode"]);
    assert_eq!(fmu.enter(), ERROR);
    assert_eq!(fmu.do_step(0.0, 0.01), ERROR);
    assert_eq!(fmu.exit(), OK);
    // step mode: no setup, enter, exit
    assert_eq!(fmu.setup(0.0, None), ERROR);
    assert_eq!(fmu.enter(), ERROR);
    assert_eq!(fmu.exit(), ERROR);
    assert_eq!(fmu.do_step(0.0, 0.01), OK);
    assert_eq!(fmu.terminate(), OK);
    // terminated: reading yes; setting, stepping, terminating again no
    let _ = fmu.outputs();
    assert_eq!(fmu.set("p_in", 70.0 * MMHG_PA), ERROR);
    fmu.expect_logged(ERROR, &["fmi2SetReal", "Terminated"]);
    assert_eq!(fmu.do_step(0.01, 0.01), ERROR);
    assert_eq!(fmu.terminate(), ERROR);
    assert_eq!(fmu.last_successful_time(), (OK, 0.01));
    // reset makes it new
    assert_eq!(fmu.reset(), OK);
    fmu.init();
    assert_eq!(fmu.do_step(0.0, 0.01), OK);
}

#[test]
fn do_step_checks_the_communication_point_step_size_and_stop_time() {
    let fmu = Fmu::new("time", false);
    assert_eq!(fmu.setup(1.0, Some(1.05)), OK);
    assert_eq!(fmu.enter(), OK);
    assert_eq!(fmu.exit(), OK);
    assert_eq!(fmu.last_successful_time(), (OK, 1.0));
    for (t, h, needle) in [
        (0.0, 0.01, "currentCommunicationPoint 0"),
        (f64::NAN, 0.01, "NaN"),
        (1.0, 0.0, "communicationStepSize 0"),
        (1.0, -0.01, "-0.01"),
        (1.0, f64::INFINITY, "inf"),
        (1.0, f64::NAN, "NaN"),
        (1.0, 0.1, "stopTime 1.05"),
    ] {
        assert_eq!(fmu.do_step(t, h), ERROR, "t = {t}, h = {h}");
        fmu.expect_logged(ERROR, &["fmi2DoStep", needle]);
    }
    // nothing happened; steps up to the stop time are fine
    assert_eq!(fmu.last_successful_time(), (OK, 1.0));
    assert_eq!(fmu.do_step(1.0, 0.03), OK);
    assert_eq!(fmu.do_step(1.03, 0.02), OK);
    assert_eq!(fmu.do_step(1.05, 1e-3), ERROR);
    assert_eq!(fmu.terminate(), OK);
    // a stop time before the start time is refused
    let fmu = Fmu::new("stop", false);
    assert_eq!(fmu.setup(1.0, Some(0.5)), ERROR);
    fmu.expect_logged(ERROR, &["stopTime 0.5"]);
    assert_eq!(fmu.setup(f64::NAN, None), ERROR);
    assert_eq!(fmu.setup(0.0, None), OK);
}

#[test]
fn pressures_the_wall_cannot_carry_discard_the_step_and_keep_the_state() {
    // a passive wall without fibres (k1 = 0: a neo-Hookean tube) carries 10 mmHg, not 20
    let weak = |fmu: &Fmu| {
        assert_eq!(fmu.setup(0.0, None), OK);
        assert_eq!(fmu.enter(), OK);
        assert_eq!(fmu.set("k1", 0.0), OK);
        assert_eq!(fmu.set_boolean("active", false), OK);
    };
    let fmu = Fmu::new("weak", true);
    weak(&fmu);
    set_p_in(&fmu, 10.0);
    assert_eq!(fmu.exit(), OK);
    assert_eq!(fmu.do_step(0.0, 0.01), OK);
    let saved = fmu.get_state();
    let before = fmu.outputs();
    set_p_in(&fmu, 100.0);
    fmu.take_messages();
    assert_eq!(fmu.do_step(0.01, 0.01), DISCARD);
    fmu.expect_logged(
        DISCARD,
        &["fmi2DoStep", "discarded", "can carry", "p_in = 13332.2 Pa"],
    );
    // the state is as before the step
    assert_eq!(bits(&fmu.outputs()), bits(&before));
    assert_eq!(fmu.last_successful_time(), (OK, 0.01));
    // inputs cannot change in stepFailed; a smaller step with the same inputs discards too
    assert_eq!(fmu.set("p_in", 10.0 * MMHG_PA), ERROR);
    assert_eq!(fmu.do_step(0.01, 0.001), DISCARD);
    // restoring the saved state continues the run
    assert_eq!(fmu.set_state(saved), OK);
    set_p_in(&fmu, 12.0);
    assert_eq!(fmu.do_step(0.01, 0.01), OK);
    fmu.free_state(saved);
    assert_eq!(fmu.terminate(), OK);

    // at initialisation the steady state cannot be solved: fmi2Error, then reset
    let fmu = Fmu::new("weak-init", false);
    weak(&fmu);
    assert_eq!(fmu.exit(), ERROR);
    fmu.expect_logged(
        ERROR,
        &[
            "fmi2ExitInitializationMode",
            "can carry",
            "p_in = 7999.32 Pa",
        ],
    );
    assert_eq!(fmu.do_step(0.0, 0.01), ERROR);
    assert_eq!(fmu.reset(), OK);
    fmu.init();
    assert_eq!(fmu.do_step(0.0, 0.01), OK);
}

#[test]
fn a_tiny_internal_step_discards_instead_of_running_for_ever() {
    let fmu = Fmu::new("dt", true);
    assert_eq!(fmu.setup(0.0, None), OK);
    assert_eq!(fmu.enter(), OK);
    // below the admissible range: refused, naming the parameter
    assert_eq!(fmu.set("dt_max", 1e-300), ERROR);
    fmu.expect_logged(ERROR, &["dt_max", "[1e-7, 1]"]);
    assert_eq!(fmu.set("dt_max", 1e-7), OK);
    assert_eq!(fmu.exit(), OK);
    let t0 = std::time::Instant::now();
    fmu.take_messages();
    // 2 s at 1e-7 s would be 2e7 internal steps: discarded at once, retry smaller
    assert_eq!(fmu.do_step(0.0, 2.0), DISCARD);
    fmu.expect_logged(DISCARD, &["internal steps", "dt_max"]);
    assert!(t0.elapsed().as_secs_f64() < 1.0);
    assert_eq!(fmu.last_successful_time(), (OK, 0.0));
}

#[test]
fn status_queries_and_unsupported_functions() {
    let fmu = Fmu::new("status", false);
    fmu.init();
    assert_eq!(fmu.do_step(0.0, 0.02), OK);
    assert_eq!(fmu.last_successful_time(), (OK, 0.02));
    let mut b = 7;
    let kind = fmi2StatusKind_fmi2Terminated;
    assert_eq!(unsafe { f::fmi2GetBooleanStatus(fmu.c, kind, &mut b) }, OK);
    assert_eq!(b, 0, "the FMU never asks to stop");
    let mut s = 0;
    let kind = fmi2StatusKind_fmi2DoStepStatus;
    assert_eq!(unsafe { f::fmi2GetStatus(fmu.c, kind, &mut s) }, DISCARD);
    let mut i = 0;
    assert_eq!(
        unsafe { f::fmi2GetIntegerStatus(fmu.c, kind, &mut i) },
        DISCARD
    );
    let mut p: fmi2String = std::ptr::null();
    let kind = fmi2StatusKind_fmi2PendingStatus;
    assert_eq!(
        unsafe { f::fmi2GetStringStatus(fmu.c, kind, &mut p) },
        DISCARD
    );
    let v = vr("q_in");
    let mut x = 0.0;
    let o = 1;
    assert_eq!(
        unsafe { f::fmi2GetRealOutputDerivatives(fmu.c, &v, 1, &o, &mut x) },
        ERROR
    );
    let k = vr("p_in");
    let dv = 1.0;
    assert_eq!(
        unsafe { f::fmi2GetDirectionalDerivative(fmu.c, &v, 1, &k, 1, &dv, &mut x) },
        ERROR
    );
    assert_eq!(unsafe { CStr::from_ptr(f::fmi2GetVersion()) }, c"2.0");
    assert_eq!(
        unsafe { CStr::from_ptr(f::fmi2GetTypesPlatform()) },
        c"default"
    );
    assert_eq!(fmu.do_step(0.02, 0.02), OK);
}

// ---------------------------------------------------------------------------------
// steps: variable sizes, cancel, reset, FMU state

#[test]
fn variable_communication_steps_equal_uniform_steps() {
    // steps that are multiples of dt_max (5e-4 s) take the same internal steps whatever
    // their grouping: the outputs at common points agree (to the time arithmetic)
    let dt = 5e-4;
    let uniform = Fmu::new("uniform", false);
    uniform.init();
    let variable = Fmu::new("variable", false);
    variable.init();
    let (mut tu, mut tv) = (0.0, 0.0);
    let mut compared = 0;
    for k in [1u32, 3, 8, 2, 40, 1, 7, 20] {
        let h = k as f64 * dt;
        set_p_in(&variable, 75.0);
        assert_eq!(variable.do_step(tv, h), OK);
        tv += h;
        for _ in 0..k {
            set_p_in(&uniform, 75.0);
            assert_eq!(uniform.do_step(tu, dt), OK);
            tu += dt;
        }
        for (a, b) in variable.outputs().iter().zip(uniform.outputs()) {
            assert!((a - b).abs() <= 1e-9 * b.abs() + 1e-300, "{a} vs {b}");
        }
        compared += 1;
    }
    assert_eq!(compared, 8);
    assert!((tu - tv).abs() < 1e-12);
}

#[test]
fn cancel_step_is_refused_and_the_run_goes_on() {
    let fmu = Fmu::new("cancel", false);
    assert_eq!(unsafe { f::fmi2CancelStep(fmu.c) }, ERROR);
    fmu.init();
    assert_eq!(fmu.do_step(0.0, 0.01), OK);
    let before = fmu.outputs();
    assert_eq!(unsafe { f::fmi2CancelStep(fmu.c) }, ERROR);
    fmu.expect_logged(ERROR, &["fmi2CancelStep", "no step is in progress"]);
    assert_eq!(bits(&fmu.outputs()), bits(&before));
    assert_eq!(fmu.do_step(0.01, 0.01), OK);
}

#[test]
fn reset_returns_to_the_exact_initial_state() {
    let fresh = Fmu::new("fresh", false);
    let fresh_state = fresh.get_state();
    let fresh_bytes = fresh.serialize(fresh_state);
    fresh.free_state(fresh_state);

    let fmu = Fmu::new("reset", false);
    fmu.init();
    let initial = fmu.outputs();
    let steps = [0.01, 0.03, 0.005, 0.1];
    let first = run(&fmu, 0.0, &steps, ramp);
    // change everything that can change, then reset
    assert_eq!(fmu.terminate(), OK);
    assert_eq!(fmu.reset(), OK);
    let st = fmu.get_state();
    assert_eq!(
        fmu.serialize(st),
        fresh_bytes,
        "reset = freshly instantiated"
    );
    fmu.free_state(st);
    assert_eq!(fmu.setup(2.0, Some(3.0)), OK);
    assert_eq!(fmu.enter(), OK);
    assert_eq!(fmu.set("length", 0.002), OK);
    assert_eq!(fmu.set_boolean("windkessel", true), OK);
    assert_eq!(fmu.set_integer("n_elements", 4), OK);
    assert_eq!(fmu.exit(), OK);
    let d = [1e3];
    assert_eq!(fmu.set_derivatives(&[vr("p_in")], &[1], &d), OK);
    assert_eq!(fmu.do_step(2.0, 0.01), OK);
    assert_eq!(fmu.reset(), OK);
    let st = fmu.get_state();
    assert_eq!(fmu.serialize(st), fresh_bytes, "reset after a changed run");
    fmu.free_state(st);
    // and the rerun is bit for bit the first run
    fmu.init();
    assert_eq!(bits(&fmu.outputs()), bits(&initial));
    assert_eq!(bits(&run(&fmu, 0.0, &steps, ramp)), bits(&first));
    // reset straight from initialisation mode and from a failed initialisation
    assert_eq!(fmu.reset(), OK);
    assert_eq!(fmu.setup(0.0, None), OK);
    assert_eq!(fmu.enter(), OK);
    assert_eq!(fmu.reset(), OK);
    fmu.init();
    assert_eq!(bits(&fmu.outputs()), bits(&initial));
}

/// FMU state bytes with a valid frame around `payload` (the documented layout of
/// `src/fmi/snapshot.rs`: magic, version, length, payload, FNV-1a-64).
fn payload_json(bytes: &[u8]) -> serde_json::Value {
    serde_json::from_slice(&bytes[20..bytes.len() - 8]).expect("JSON payload")
}

#[test]
fn fmu_state_round_trips_bit_for_bit_across_instances() {
    let a = Fmu::new("a", false);
    a.init();
    let mut t = 0.0;
    for h in [1e-3, 7e-3, 2.5e-2, 1e-4] {
        set_p_in(&a, ramp(t + h));
        assert_eq!(a.do_step(t, h), OK);
        t += h;
    }
    let saved = a.get_state();
    let bytes = a.serialize(saved);
    let steps = [3e-3, 0.05, 0.2, 1e-3];
    let first = run(&a, t, &steps, ramp);
    // restore into the same instance
    assert_eq!(a.set_state(saved), OK);
    assert_eq!(bits(&run(&a, t, &steps, ramp)), bits(&first));
    // get into an existing state object (reused), restore, rerun
    let mut reuse = saved;
    assert_eq!(unsafe { f::fmi2GetFMUstate(a.c, &mut reuse) }, OK);
    assert_eq!(reuse, saved, "the master's state object is reused");
    a.free_state(saved);
    // deserialize into a fresh instance that was never initialised
    let b = Fmu::new("b", false);
    let (s, restored) = b.deserialize(&bytes);
    assert_eq!(s, OK);
    assert_eq!(b.set_state(restored), OK);
    assert_eq!(bits(&run(&b, t, &steps, ramp)), bits(&first));
    // the size is stable and the bytes reproduce
    assert_eq!(b.serialize(restored), bytes);
    b.free_state(restored);
}

#[test]
fn foreign_truncated_or_corrupted_fmu_states_are_refused() {
    let fmu = Fmu::new("bytes", false);
    fmu.init();
    assert_eq!(fmu.do_step(0.0, 0.01), OK);
    let st = fmu.get_state();
    let good = fmu.serialize(st);
    let mut json = payload_json(&good);
    let mut bad: Vec<(&str, Vec<u8>)> = vec![
        ("empty", vec![]),
        ("truncated", good[..good.len() - 1].to_vec()),
        ("half", good[..good.len() / 2].to_vec()),
        ("padded", [good.clone(), vec![0]].concat()),
        (
            "foreign",
            b"<fmiModelDescription/> not a state at all".to_vec(),
        ),
        ("version", framed(1, &good[20..good.len() - 8])),
        ("future version", framed(99, &good[20..good.len() - 8])),
    ];
    let mut flipped = good.clone();
    let mid = flipped.len() / 2;
    flipped[mid] ^= 0x20;
    bad.push(("flipped byte", flipped));
    // well framed but from another build, or not fitting the vessel
    let mut other = json.clone();
    other["guid"] = serde_json::json!("{00000000-0000-0000-0000-000000000000}");
    bad.push((
        "other GUID",
        framed(2, &serde_json::to_vec(&other).unwrap()),
    ));
    let mut no_xi = json.clone();
    no_xi["snapshot"]["vessel"]["xi"] = serde_json::json!([]);
    bad.push((
        "no signalling state",
        framed(2, &serde_json::to_vec(&no_xi).unwrap()),
    ));
    let mut short = json.clone();
    short["snapshot"]["vessel"]["p"]
        .as_array_mut()
        .unwrap()
        .pop();
    bad.push((
        "short vector",
        framed(2, &serde_json::to_vec(&short).unwrap()),
    ));
    let mut more = json.clone();
    more["snapshot"]["params"]["numerics"]["n_elements"] = serde_json::json!(11);
    bad.push((
        "other node count",
        framed(2, &serde_json::to_vec(&more).unwrap()),
    ));
    let mut invalid = json.clone();
    invalid["snapshot"]["params"]["geometry"]["length"] = serde_json::json!(-1.0);
    let invalid = framed(2, &serde_json::to_vec(&invalid).unwrap());
    json["snapshot"]["unknown_field"] = serde_json::json!(1);
    bad.push((
        "unknown field",
        framed(2, &serde_json::to_vec(&json).unwrap()),
    ));
    let before = fmu.outputs();
    for (what, bytes) in &bad {
        let (s, out) = fmu.deserialize(bytes);
        assert_eq!(s, ERROR, "{what}");
        assert!(out.is_null(), "{what}: no state object made");
        fmu.expect_logged(ERROR, &["fmi2DeSerializeFMUstate"]);
    }
    // invalid parameters deserialize but cannot be set
    let (s, out) = fmu.deserialize(&invalid);
    if s == OK {
        assert_eq!(fmu.set_state(out), ERROR);
        fmu.expect_logged(ERROR, &["fmi2SetFMUstate", "length"]);
        fmu.free_state(out);
    } else {
        assert_eq!(s, ERROR);
    }
    // a bad buffer size
    let mut small = vec![0u8; good.len() - 1];
    let s = unsafe { f::fmi2SerializeFMUstate(fmu.c, st, small.as_mut_ptr() as _, small.len()) };
    assert_eq!(s, ERROR);
    fmu.expect_logged(ERROR, &["smaller"]);
    // the instance is untouched and goes on
    assert_eq!(bits(&fmu.outputs()), bits(&before));
    assert_eq!(fmu.do_step(0.01, 0.01), OK);
    fmu.free_state(st);
}

// ---------------------------------------------------------------------------------
// logging

/// Categories of the messages one action produces.
fn categories_of(fmu: &Fmu, action: impl FnOnce(&Fmu)) -> Vec<String> {
    fmu.take_messages();
    action(fmu);
    fmu.take_messages()
        .into_iter()
        .map(|m| m.category)
        .collect()
}

/// An action that logs one message of each kind the FMU emits: an event (reset), an
/// error (a step at the wrong time) and a discard (a step too large for dt_max).
fn one_of_each(fmu: &Fmu) {
    assert_eq!(fmu.reset(), OK);
    fmu.init();
    assert_eq!(fmu.do_step(5.0, 0.01), ERROR);
    assert_eq!(fmu.do_step(0.0, 1e4), DISCARD);
}

#[test]
fn log_categories_are_declared_and_honoured() {
    if !CAPTURE {
        return;
    }
    let xml = self_regulated_vessel::models::vessel::xml();
    for c in [
        "logEvents",
        "logStatusWarning",
        "logStatusDiscard",
        "logStatusError",
        "logStatusFatal",
        "logAll",
    ] {
        assert!(
            xml.contains(&format!("<Category name=\"{c}\"")),
            "{c} declared"
        );
    }
    let fmu = Fmu::new("log", false);
    let events = "logEvents".to_string();
    let errors = "logStatusError".to_string();
    let discards = "logStatusDiscard".to_string();
    // loggingOn = false: only errors
    let got = categories_of(&fmu, one_of_each);
    assert!(!got.contains(&events), "{got:?}");
    assert!(got.contains(&errors), "{got:?}");
    // all on
    assert_eq!(fmu.debug_logging(true, &[]), OK);
    let got = categories_of(&fmu, one_of_each);
    for c in [&events, &errors, &discards] {
        assert!(got.contains(c), "{c} in {got:?}");
    }
    // one category off: silenced, the others not
    assert_eq!(fmu.debug_logging(false, &["logEvents"]), OK);
    let got = categories_of(&fmu, one_of_each);
    assert!(!got.contains(&events), "{got:?}");
    assert!(got.contains(&errors) && got.contains(&discards), "{got:?}");
    assert_eq!(fmu.debug_logging(false, &["logStatusError"]), OK);
    let got = categories_of(&fmu, one_of_each);
    assert!(!got.contains(&errors) && got.contains(&discards), "{got:?}");
    // on with a list: only those debug categories
    assert_eq!(fmu.debug_logging(true, &["logEvents"]), OK);
    let got = categories_of(&fmu, one_of_each);
    assert!(got.contains(&events) && !got.contains(&discards), "{got:?}");
    assert!(
        !got.contains(&errors),
        "errors stay off until switched on: {got:?}"
    );
    assert_eq!(
        fmu.debug_logging(true, &["logStatusDiscard", "logStatusError"]),
        OK
    );
    let got = categories_of(&fmu, one_of_each);
    assert!(!got.contains(&events) && got.contains(&discards), "{got:?}");
    assert!(got.contains(&errors), "{got:?}");
    // logAll is every category
    assert_eq!(fmu.debug_logging(false, &["logAll"]), OK);
    assert!(categories_of(&fmu, one_of_each).is_empty());
    assert_eq!(fmu.debug_logging(true, &["logAll"]), OK);
    let got = categories_of(&fmu, one_of_each);
    for c in [&events, &errors, &discards] {
        assert!(got.contains(c), "{c} in {got:?}");
    }
    // all off
    assert_eq!(fmu.debug_logging(false, &[]), OK);
    assert!(categories_of(&fmu, one_of_each).is_empty());
    // every message carries a declared category and the matching status
    assert_eq!(fmu.debug_logging(true, &[]), OK);
    fmu.take_messages();
    one_of_each(&fmu);
    for m in fmu.messages() {
        let expected = match m.category.as_str() {
            "logEvents" => OK,
            "logStatusWarning" => WARNING,
            "logStatusDiscard" => DISCARD,
            "logStatusError" => ERROR,
            "logStatusFatal" => FATAL,
            other => panic!("undeclared category {other}"),
        };
        assert_eq!(m.status, expected, "{m:?}");
    }
}

#[test]
fn unknown_log_categories_are_refused_and_change_nothing() {
    let fmu = Fmu::new("cat", true);
    fmu.init();
    assert_eq!(
        fmu.debug_logging(true, &["logEvents", "logNonsense"]),
        ERROR
    );
    fmu.expect_logged(ERROR, &["logNonsense", "unknown log category"]);
    assert_eq!(
        fmu.debug_logging(false, &["logevents"]),
        ERROR,
        "case matters"
    );
    fmu.take_messages();
    if CAPTURE {
        // still all on (loggingOn = true at instantiation)
        assert_eq!(fmu.reset(), OK);
        let got: Vec<String> = fmu
            .take_messages()
            .into_iter()
            .map(|m| m.category)
            .collect();
        assert_eq!(got, ["logEvents"]);
    }
    assert_eq!(fmu.debug_logging(true, &["logStatusFatal"]), OK);
}

// ---------------------------------------------------------------------------------
// input derivatives

/// Root-mean-square difference of `a` against `b`, relative to the RMS of `b`.
fn rms_rel(a: &[f64], b: &[f64]) -> f64 {
    let d: f64 = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum();
    let n: f64 = b.iter().map(|y| y * y).sum();
    (d / n).sqrt()
}

/// Inlet flow and mean area at every multiple of `every` s up to `t_end`, the inlet
/// following [`ramp`] from communication points `h` apart, stair-stepped (the value at
/// the start of each step) or with its first derivative.
fn ramp_run(h: f64, with_derivatives: bool, every: f64, t_end: f64) -> Vec<f64> {
    let fmu = Fmu::new("ramp", false);
    fmu.init();
    let slope = 20.0 / 0.5 * MMHG_PA; // Pa/s while the ramp lasts
    let n = (t_end / h).round() as usize;
    let per = (every / h).round() as usize;
    let mut out = Vec::new();
    let v_in = [vr("p_in"), vr("p_out")];
    for k in 0..n {
        let t = k as f64 * h;
        set_p_in(&fmu, ramp(t));
        if with_derivatives {
            let rate = if t < 0.5 - 1e-12 { slope } else { 0.0 };
            assert_eq!(fmu.set_derivatives(&v_in, &[1, 1], &[rate, rate]), OK);
        }
        assert_eq!(fmu.do_step(t, h), OK);
        if (k + 1) % per == 0 {
            out.push(fmu.get("q_in"));
            out.push(fmu.get("a_mean"));
        }
    }
    out
}

#[test]
fn input_derivatives_follow_a_ramp_between_communication_points() {
    let (every, t_end) = (0.05, 1.0);
    let fine = ramp_run(1e-4, false, every, t_end);
    let coarse_stair = ramp_run(0.05, false, every, t_end);
    let coarse_ramp = ramp_run(0.05, true, every, t_end);
    let e_stair = rms_rel(&coarse_stair, &fine);
    let e_ramp = rms_rel(&coarse_ramp, &fine);
    println!("relative RMS error vs the fine stair run: stair {e_stair:.3e}, ramp {e_ramp:.3e}");
    assert!(e_ramp < 0.1 * e_stair, "ramp {e_ramp} vs stair {e_stair}");
    // and a derivative applies to one step only: the next step without one holds the input
    let fmu = Fmu::new("hold", false);
    fmu.init();
    let p0 = fmu.get("p_in");
    assert_eq!(fmu.set_derivatives(&[vr("p_in")], &[1], &[1000.0]), OK);
    assert_eq!(fmu.do_step(0.0, 0.01), OK);
    assert!(
        (fmu.get("p_in") - (p0 + 10.0)).abs() < 1e-9,
        "advanced to the step end"
    );
    assert_eq!(fmu.do_step(0.01, 0.01), OK);
    assert!((fmu.get("p_in") - (p0 + 10.0)).abs() < 1e-9, "then held");
}

#[test]
fn input_derivatives_are_checked() {
    let fmu = Fmu::new("der", true);
    fmu.init();
    let p_in = [vr("p_in")];
    assert_eq!(fmu.set_derivatives(&p_in, &[2], &[1.0]), ERROR);
    fmu.expect_logged(ERROR, &["order 2", "`p_in`"]);
    assert_eq!(fmu.set_derivatives(&p_in, &[0], &[1.0]), ERROR);
    assert_eq!(fmu.set_derivatives(&p_in, &[1], &[f64::NAN]), ERROR);
    fmu.expect_logged(ERROR, &["`p_in`", "NaN"]);
    assert_eq!(fmu.set_derivatives(&[vr("q_in")], &[1], &[1.0]), ERROR);
    fmu.expect_logged(ERROR, &["`q_in`", "not an input"]);
    assert_eq!(fmu.set_derivatives(&[vr("length")], &[1], &[1.0]), ERROR);
    for name in names_where(|v| matches!(v.role, Role::Input { .. }) && v.kind != Kind::Real) {
        assert_eq!(
            fmu.set_derivatives(&[vr(name)], &[1], &[1.0]),
            ERROR,
            "{name}"
        );
    }
    // a ramp that leaves the admissible range discards the step, the state is kept
    let before = fmu.outputs();
    fmu.take_messages();
    assert_eq!(fmu.set_derivatives(&p_in, &[1], &[1e9]), OK);
    assert_eq!(fmu.do_step(0.0, 0.01), DISCARD);
    fmu.expect_logged(DISCARD, &["p_in", "at the step end"]);
    assert_eq!(bits(&fmu.outputs()), bits(&before));
    assert_eq!(fmu.do_step(0.0, 1e-6), OK, "a smaller step stays in range");
}

// ---------------------------------------------------------------------------------
// concurrency

/// One complete run of instance `k` (its own inlet pressure and parameters).
/// Instance `k` of a batch: its own size and pressures, a drug switched on half-way
/// (none, H1152, GF109203X or calcium-free, by k).
fn run_instance(k: usize) -> Vec<u64> {
    let fmu = Fmu::new(&format!("parallel{k}"), false);
    assert_eq!(fmu.setup(0.0, None), OK);
    assert_eq!(fmu.enter(), OK);
    assert_eq!(fmu.set_integer("n_elements", 4 + (k % 8) as i32), OK);
    let base = 50.0 + 2.5 * (k % 25) as f64;
    set_p_in(&fmu, base);
    assert_eq!(fmu.exit(), OK);
    let steps = vec![0.01; 30];
    let mut out = run(&fmu, 0.0, &steps, |t| base + 40.0 * t);
    if let Some(drug) = [None, Some("h1152"), Some("gf109203x"), Some("calcium_free")][k % 4] {
        assert_eq!(fmu.set_boolean(drug, true), OK);
    }
    out.extend(run(&fmu, 0.3, &steps, |t| base + 40.0 * t));
    assert_eq!(fmu.terminate(), OK);
    bits(&out)
}

#[test]
fn parallel_instances_equal_sequential_runs() {
    // 100 instances on 8 threads (each a batch of 12-13, interleaved) against the same
    // runs one after the other
    let n = 100;
    let sequential: Vec<Vec<u64>> = (0..n).map(run_instance).collect();
    let parallel: Vec<Vec<u64>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..8)
            .map(|t| s.spawn(move || (t..n).step_by(8).map(run_instance).collect::<Vec<_>>()))
            .collect();
        let mut all = vec![Vec::new(); n];
        for (t, h) in handles.into_iter().enumerate() {
            for (j, r) in h.join().unwrap().into_iter().enumerate() {
                all[t + 8 * j] = r;
            }
        }
        all
    });
    for (k, (a, b)) in sequential.iter().zip(&parallel).enumerate() {
        assert!(
            a == b,
            "instance {k} differs between sequential and parallel runs"
        );
    }
    assert_ne!(
        sequential[0], sequential[1],
        "the runs differ from each other"
    );
}

// ---------------------------------------------------------------------------------
// random call sequences

mod fuzz {
    use super::*;
    use proptest::prelude::*;

    /// The FMI 2.0 Co-Simulation states, as the standard's state machine moves them.
    #[derive(Debug, Clone, Copy, PartialEq)]
    enum Phase {
        Instantiated,
        Init,
        StepComplete,
        StepFailed,
        Terminated,
        Error,
    }
    use Phase::*;

    /// A value for a variable: relative to its start value, or special.
    #[derive(Debug, Clone, Copy)]
    enum Value {
        Start(f64),
        Abs(f64),
        Mmhg(f64),
    }

    fn value() -> impl Strategy<Value = Value> {
        prop_oneof![
            4 => prop::sample::select(vec![1.0, 0.5, 0.9, 1.1, 2.0, 0.0, -1.0]).prop_map(Value::Start),
            2 => prop::sample::select(vec![
                0.0, 1.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e300, -1e300,
                f64::MIN_POSITIVE, 3.0,
            ])
            .prop_map(Value::Abs),
            2 => (-60.0..1100.0f64).prop_map(Value::Mmhg),
        ]
    }

    fn resolve(vr: u32, v: Value) -> f64 {
        let var = variables::by_vr(vr);
        match v {
            Value::Start(f) => var.and_then(|v| v.start()).unwrap_or(1.0) * f,
            Value::Abs(x) => x,
            Value::Mmhg(p) => p * MMHG_PA,
        }
    }

    fn any_vr() -> impl Strategy<Value = u32> {
        let n = variables::TABLE.len() as u32;
        prop_oneof![10 => 0..n, 1 => n..n + 3, 1 => Just(u32::MAX)]
    }

    fn integer() -> impl Strategy<Value = i32> {
        prop::sample::select(vec![
            -1,
            0,
            1,
            2,
            3,
            4,
            8,
            10,
            20,
            10001,
            i32::MAX,
            i32::MIN,
        ])
    }

    fn step_size() -> impl Strategy<Value = f64> {
        prop::sample::select(vec![
            1e-4,
            1e-3,
            5e-3,
            1e-2,
            0.05,
            0.0,
            -1e-3,
            f64::NAN,
            f64::INFINITY,
            1e-300,
        ])
    }

    #[derive(Debug, Clone, Copy)]
    enum When {
        Now,
        Later,
        Zero,
        Nan,
    }

    #[derive(Debug, Clone, Copy)]
    enum Mangle {
        None,
        Truncate(usize),
        Flip(usize),
        Pad,
    }

    #[derive(Debug, Clone)]
    enum Op {
        Setup(f64, Option<f64>),
        Enter,
        Exit,
        Terminate,
        Reset,
        SetReal(Vec<(u32, Value)>),
        SetInteger(u32, i32),
        SetBoolean(u32, i32),
        GetReal(Vec<u32>),
        GetInteger(u32),
        GetBoolean(u32),
        GetString(u32),
        DoStep(When, f64),
        Derivative(u32, i32, Value),
        GetState(usize),
        SetState(usize),
        FreeState(usize),
        Serialize(usize, usize, Mangle),
        DebugLogging(bool, Vec<&'static str>),
        Status(u32),
        CancelStep,
        NullArray,
    }

    fn op() -> impl Strategy<Value = Op> {
        let slot = 0..3usize;
        let cats = prop::sample::select(vec![
            "logEvents",
            "logStatusWarning",
            "logStatusDiscard",
            "logStatusError",
            "logStatusFatal",
            "logAll",
            "logBogus",
        ]);
        prop_oneof![
            2 => (prop::sample::select(vec![0.0, 1.0, -5.0, f64::NAN]),
                  prop::option::of(prop::sample::select(vec![0.5, 2.0, 100.0, f64::NAN])))
                .prop_map(|(a, b)| Op::Setup(a, b)),
            3 => Just(Op::Enter),
            3 => Just(Op::Exit),
            1 => Just(Op::Terminate),
            1 => Just(Op::Reset),
            6 => prop::collection::vec((any_vr(), value()), 0..4).prop_map(Op::SetReal),
            2 => (any_vr(), integer()).prop_map(|(v, i)| Op::SetInteger(v, i)),
            2 => (any_vr(), prop::sample::select(vec![0, 1, 2, -1])).prop_map(|(v, b)| Op::SetBoolean(v, b)),
            4 => prop::collection::vec(any_vr(), 0..6).prop_map(Op::GetReal),
            1 => any_vr().prop_map(Op::GetInteger),
            1 => any_vr().prop_map(Op::GetBoolean),
            1 => any_vr().prop_map(Op::GetString),
            8 => (prop_oneof![8 => Just(When::Now), 1 => Just(When::Later), 1 => Just(When::Zero),
                              1 => Just(When::Nan)], step_size())
                .prop_map(|(w, h)| Op::DoStep(w, h)),
            2 => (any_vr(), prop::sample::select(vec![1, 1, 1, 0, 2, -1]), value())
                .prop_map(|(v, o, x)| Op::Derivative(v, o, x)),
            2 => slot.clone().prop_map(Op::GetState),
            2 => slot.clone().prop_map(Op::SetState),
            1 => slot.clone().prop_map(Op::FreeState),
            2 => (slot.clone(), slot,
                  prop_oneof![3 => Just(Mangle::None), 1 => (0..4000usize).prop_map(Mangle::Truncate),
                              1 => (0..4000usize).prop_map(Mangle::Flip), 1 => Just(Mangle::Pad)])
                .prop_map(|(a, b, m)| Op::Serialize(a, b, m)),
            1 => (any::<bool>(), prop::collection::vec(cats, 0..3)).prop_map(|(on, c)| Op::DebugLogging(on, c)),
            1 => (0..6u32).prop_map(Op::Status),
            1 => Just(Op::CancelStep),
            1 => Just(Op::NullArray),
        ]
    }

    /// A master driving one instance, with the standard's state machine alongside.
    struct Master {
        fmu: Fmu,
        phase: Phase,
        slots: [(fmi2FMUstate, Phase); 3],
    }

    fn legal(phase: Phase, allowed: &[Phase]) -> bool {
        allowed.contains(&phase)
    }

    const SET: &[Phase] = &[Instantiated, Init, StepComplete];
    const GET: &[Phase] = &[Init, StepComplete, StepFailed, Terminated, Error];
    const STATUS: &[Phase] = &[StepComplete, StepFailed, Terminated];

    impl Master {
        fn now(&self) -> f64 {
            let (s, t) = self.fmu.last_successful_time();
            if s == OK {
                t
            } else {
                0.0
            }
        }

        /// Perform `op`; check the status against the state machine; advance it.
        fn apply(&mut self, op: &Op) -> Result<(), TestCaseError> {
            let fmu = &self.fmu;
            let p = self.phase;
            // (status, whether the call was legal in this state)
            let (s, is_legal) = match op {
                Op::Setup(a, b) => (fmu.setup(*a, *b), legal(p, &[Instantiated])),
                Op::Enter => (fmu.enter(), legal(p, &[Instantiated])),
                Op::Exit => (fmu.exit(), legal(p, &[Init])),
                Op::Terminate => (fmu.terminate(), legal(p, &[StepComplete, StepFailed])),
                Op::Reset => (fmu.reset(), true),
                Op::SetReal(pairs) => {
                    let vrs: Vec<u32> = pairs.iter().map(|(v, _)| *v).collect();
                    let vals: Vec<f64> = pairs.iter().map(|(v, x)| resolve(*v, *x)).collect();
                    (fmu.set_real(&vrs, &vals), legal(p, SET) || vrs.is_empty())
                }
                Op::SetInteger(v, i) => {
                    (unsafe { f::fmi2SetInteger(fmu.c, v, 1, i) }, legal(p, SET))
                }
                Op::SetBoolean(v, b) => {
                    (unsafe { f::fmi2SetBoolean(fmu.c, v, 1, b) }, legal(p, SET))
                }
                Op::GetReal(vrs) => {
                    let (s, vals) = fmu.get_real(vrs);
                    if s == OK {
                        prop_assert!(vals.iter().all(|x| x.is_finite()), "{vals:?}");
                    }
                    (s, legal(p, GET) || vrs.is_empty())
                }
                Op::GetInteger(v) => {
                    let mut x = 0;
                    (
                        unsafe { f::fmi2GetInteger(fmu.c, v, 1, &mut x) },
                        legal(p, GET),
                    )
                }
                Op::GetBoolean(v) => {
                    let mut x = 0;
                    (
                        unsafe { f::fmi2GetBoolean(fmu.c, v, 1, &mut x) },
                        legal(p, GET),
                    )
                }
                Op::GetString(v) => {
                    let mut x: fmi2String = std::ptr::null();
                    (
                        unsafe { f::fmi2GetString(fmu.c, v, 1, &mut x) },
                        legal(p, GET),
                    )
                }
                Op::DoStep(when, h) => {
                    let t = match when {
                        When::Now => self.now(),
                        When::Later => self.now() + 1.0,
                        When::Zero => 0.0,
                        When::Nan => f64::NAN,
                    };
                    (fmu.do_step(t, *h), legal(p, &[StepComplete, StepFailed]))
                }
                Op::Derivative(v, o, x) => (
                    fmu.set_derivatives(&[*v], &[*o], &[resolve(*v, *x)]),
                    legal(p, SET),
                ),
                Op::GetState(i) => {
                    let mut st = self.slots[*i].0;
                    let s = unsafe { f::fmi2GetFMUstate(fmu.c, &mut st) };
                    if s == OK {
                        self.slots[*i] = (st, p);
                    }
                    (s, true)
                }
                Op::SetState(i) => {
                    let (st, sp) = self.slots[*i];
                    let s = fmu.set_state(st);
                    if st.is_null() {
                        prop_assert_eq!(s, ERROR);
                    }
                    if s == OK {
                        self.phase = if sp == StepFailed { StepComplete } else { sp };
                    }
                    (s, true)
                }
                Op::FreeState(i) => {
                    let mut st = self.slots[*i].0;
                    let s = unsafe { f::fmi2FreeFMUstate(fmu.c, &mut st) };
                    prop_assert_eq!(s, OK);
                    self.slots[*i].0 = st;
                    (s, true)
                }
                Op::Serialize(from, to, mangle) => {
                    let (st, sp) = self.slots[*from];
                    if st.is_null() {
                        let mut n = 0;
                        let s = unsafe { f::fmi2SerializedFMUstateSize(fmu.c, st, &mut n) };
                        prop_assert_eq!(s, ERROR);
                        (s, true)
                    } else {
                        let mut bytes = fmu.serialize(st);
                        let mangled = match mangle {
                            Mangle::None => false,
                            Mangle::Truncate(n) => {
                                bytes.truncate(n % bytes.len());
                                true
                            }
                            Mangle::Flip(n) => {
                                let i = n % bytes.len();
                                bytes[i] ^= 0x01;
                                true
                            }
                            Mangle::Pad => {
                                bytes.push(b' ');
                                true
                            }
                        };
                        let mut out = self.slots[*to].0;
                        let s = unsafe {
                            f::fmi2DeSerializeFMUstate(
                                fmu.c,
                                bytes.as_ptr() as _,
                                bytes.len(),
                                &mut out,
                            )
                        };
                        if mangled {
                            // a flipped bit in a JSON digit still fails the checksum
                            prop_assert_eq!(s, ERROR, "{:?} accepted", mangle);
                        } else {
                            prop_assert_eq!(s, OK);
                            self.slots[*to] = (out, sp);
                        }
                        (s, true)
                    }
                }
                Op::DebugLogging(on, cats) => {
                    let s = fmu.debug_logging(*on, cats);
                    let expect = if cats.contains(&"logBogus") {
                        ERROR
                    } else {
                        OK
                    };
                    prop_assert_eq!(s, expect);
                    (s, true)
                }
                Op::Status(kind) => {
                    let mut t = 0.0;
                    (
                        unsafe { f::fmi2GetRealStatus(fmu.c, *kind, &mut t) },
                        legal(p, STATUS),
                    )
                }
                Op::CancelStep => (unsafe { f::fmi2CancelStep(fmu.c) }, false),
                Op::NullArray => (
                    unsafe { f::fmi2GetReal(fmu.c, std::ptr::null(), 2, std::ptr::null_mut()) },
                    false,
                ),
            };
            prop_assert!(
                [OK, WARNING, DISCARD, ERROR].contains(&s),
                "{op:?} in {p:?} returned status {s}"
            );
            if !is_legal {
                prop_assert_eq!(s, ERROR, "{:?} is illegal in {:?}", op, p);
                return Ok(());
            }
            // the state machine
            match (op, s) {
                (Op::Enter, OK) => self.phase = Init,
                (Op::Exit, OK) => self.phase = StepComplete,
                (Op::Exit, ERROR) => self.phase = Error,
                (Op::Terminate, OK) => self.phase = Terminated,
                (Op::Reset, _) => {
                    prop_assert_eq!(s, OK);
                    self.phase = Instantiated
                }
                (Op::DoStep(..), OK) => self.phase = StepComplete,
                (Op::DoStep(..), DISCARD) => self.phase = StepFailed,
                _ => {}
            }
            Ok(())
        }
    }

    impl Drop for Master {
        fn drop(&mut self) {
            for (st, _) in &mut self.slots {
                unsafe { f::fmi2FreeFMUstate(self.fmu.c, st) };
            }
        }
    }

    /// `cases` random cases (or $PROPTEST_CASES), no persistence file, bounded shrinking.
    fn config(cases: u32, max_shrink_iters: u32) -> ProptestConfig {
        ProptestConfig {
            cases: std::env::var("PROPTEST_CASES")
                .ok()
                .and_then(|n| n.parse().ok())
                .unwrap_or(cases),
            failure_persistence: None,
            max_shrink_iters,
            ..ProptestConfig::default()
        }
    }

    proptest! {
        #![proptest_config(config(256, 2000))]

        #[test]
        fn random_call_sequences_never_unwind_and_return_sensible_statuses(
            logging in any::<bool>(),
            initialised in any::<bool>(),
            ops in prop::collection::vec(op(), 1..40),
        ) {
            let mut m = Master {
                fmu: Fmu::new("fuzz", logging),
                phase: Instantiated,
                slots: [(std::ptr::null_mut(), Instantiated); 3],
            };
            if initialised {
                m.fmu.init();
                m.phase = StepComplete;
            }
            for op in &ops {
                m.apply(op)?;
            }
            for msg in m.fmu.messages() {
                prop_assert!(msg.status != FATAL, "{msg:?}");
                prop_assert!(!msg.text.contains("internal error"), "{msg:?}");
            }
        }
    }

    /// A value for every parameter: Reals scaled from their start by 1/2 to 2 (or kept),
    /// Booleans and small Integers at random.
    fn parameters() -> impl Strategy<Value = Vec<(u32, f64)>> {
        let params: Vec<(u32, &'static variables::Variable)> = variables::TABLE
            .iter()
            .enumerate()
            .filter(|(_, v)| matches!(v.role, Role::Parameter { .. }))
            .map(|(i, v)| (i as u32, v))
            .collect();
        let n = params.len();
        (
            prop::collection::vec(-1.0..1.0f64, n),
            prop::collection::vec(any::<bool>(), n),
            prop::collection::vec(0..7i32, n),
        )
            .prop_map(move |(scale, keep, ints)| {
                params
                    .iter()
                    .enumerate()
                    .filter(|(k, _)| !keep[*k] || scale[*k] > 0.75)
                    .map(|(k, (vr, v))| {
                        let x = match v.kind {
                            Kind::Real => v.start().unwrap_or(1.0) * 2f64.powf(scale[k]),
                            Kind::Boolean => (scale[k] > 0.0) as u8 as f64,
                            Kind::Integer => ints[k] as f64,
                            Kind::UInt64 => unreachable!("not in the FMI 2.0 table"),
                        };
                        (*vr, x)
                    })
                    .collect()
            })
    }

    fn set_any(fmu: &Fmu, vr: u32, x: f64) -> fmi2Status {
        let v = variables::by_vr(vr).unwrap();
        unsafe {
            match v.kind {
                Kind::Real => f::fmi2SetReal(fmu.c, &vr, 1, &x),
                Kind::Integer => f::fmi2SetInteger(fmu.c, &vr, 1, &(x as i32)),
                Kind::Boolean => f::fmi2SetBoolean(fmu.c, &vr, 1, &(x as i32)),
                Kind::UInt64 => unreachable!("not in the FMI 2.0 table"),
            }
        }
    }

    proptest! {
        #![proptest_config(config(32, 500))]

        /// Random admissible-looking models driven by random inputs: every step is OK
        /// (finite outputs) or discarded with the state exactly as before it.
        #[test]
        fn random_models_step_or_discard_with_the_state_kept(
            params in parameters(),
            steps in prop::collection::vec(
                (-50.0..1000.0f64, -50.0..1000.0f64, -50.0..200.0f64, -50.0..100.0f64,
                 prop::collection::vec(any::<bool>(), 3), 1e-4..0.1f64),
                1..6),
        ) {
            let fmu = Fmu::new("model", false);
            prop_assert_eq!(fmu.setup(0.0, None), OK);
            prop_assert_eq!(fmu.enter(), OK);
            for (vr, x) in &params {
                let s = set_any(&fmu, *vr, *x);
                prop_assert!(s == OK || s == ERROR, "set {} = {x}: {s}", variables::TABLE[*vr as usize].name);
            }
            let s = fmu.exit();
            prop_assert!(s == OK || s == ERROR, "exit: {}", s);
            if s == ERROR {
                prop_assert_eq!(fmu.reset(), OK);
                return Ok(());
            }
            let pressures: Vec<u32> = ["p_in", "p_out", "p_venous", "p_ext"].map(vr).to_vec();
            let flags: Vec<u32> = names_where(|v| {
                matches!(v.role, Role::Input { .. }) && v.kind == Kind::Boolean
            })
            .into_iter()
            .map(vr)
            .collect();
            let mut t = 0.0;
            for (p_in, p_out, p_venous, p_ext, on, h) in &steps {
                let p = [*p_in, *p_out, *p_venous, *p_ext].map(|x| x * MMHG_PA);
                prop_assert_eq!(fmu.set_real(&pressures, &p), OK);
                let b: Vec<fmi2Boolean> = flags.iter().zip(on.iter().cycle()).map(|(_, x)| *x as fmi2Boolean).collect();
                prop_assert_eq!(unsafe { f::fmi2SetBoolean(fmu.c, flags.as_ptr(), flags.len(), b.as_ptr()) }, OK);
                let before = fmu.outputs();
                match fmu.do_step(t, *h) {
                    OK => {
                        t += h;
                        let (s, out) = fmu.get_real(&real_outputs());
                        prop_assert_eq!(s, OK);
                        prop_assert!(out.iter().all(|x| x.is_finite()), "{:?}", out);
                    }
                    DISCARD => {
                        prop_assert_eq!(bits(&fmu.outputs()), bits(&before), "state kept");
                        prop_assert_eq!(fmu.last_successful_time(), (OK, t));
                        break;
                    }
                    other => prop_assert!(false, "step returned {}", other),
                }
            }
            prop_assert_eq!(fmu.terminate(), OK);
        }
    }
}
