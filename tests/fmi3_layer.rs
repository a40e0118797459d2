//! The FMI 3.0 layer, called in-process as a C master calls it: the same vessel as the
//! FMI 2.0 layer bit for bit, the per-node arrays and their structural parameter,
//! Configuration Mode, the state machine, bad arguments, unsupported functions, FMU
//! state round trips and parallel instances. The seeded call-sequence fuzz of both
//! layers is in tests/bounded_work.rs (support::harness).

mod support;

use fmi_sys::fmi3::*;
use self_regulated_vessel::fmi as f;
use self_regulated_vessel::models::vessel::instantiation_token;
use self_regulated_vessel::variables::fmi3::{self as extras, NODE_ARRAYS};
use std::ffi::{c_void, CString};
use support::fmu::{real_outputs, vr, Fmu, ERROR, OK};
use support::fmu3::{logger3, Fmu3};

const MMHG: f64 = self_regulated_vessel::units::MMHG_PA;

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// The smallest and the largest value.
fn span(v: &[f64]) -> (f64, f64) {
    v.iter()
        .fold((f64::MAX, f64::MIN), |(l, h), x| (l.min(*x), h.max(*x)))
}

/// The index of the node array `name`.
fn array(name: &str) -> usize {
    NODE_ARRAYS.iter().position(|a| a.name == name).unwrap()
}

/// The thesis's inlet ramp 60 → 80 mmHg over 0.5 s, outlet 1 mmHg below.
fn ramp(t: f64) -> (f64, f64) {
    let p = (60.0 + 20.0 * (t / 0.5).clamp(0.0, 1.0)) * MMHG;
    (p, p - MMHG)
}

#[test]
fn fmi3_gives_the_fmi2_outputs_bit_for_bit() {
    let (two, three) = (Fmu::new("two", false), Fmu3::new("three", false));
    two.init();
    three.init();
    assert_eq!(
        bits(&two.outputs()),
        bits(&three.outputs()),
        "initial state"
    );
    let h = 0.005;
    for k in 0..120 {
        let t = k as f64 * h;
        let (p_in, p_out) = ramp(t + h);
        let vrs = [vr("p_in"), vr("p_out")];
        assert_eq!(two.set_real(&vrs, &[p_in, p_out]), OK);
        assert_eq!(three.set_float64(&vrs, &[p_in, p_out]), OK);
        assert_eq!(two.do_step(t, h), OK);
        let (s, last) = three.step(t, h);
        assert_eq!((s, last), (OK, two.last_successful_time().1));
        assert_eq!(bits(&two.outputs()), bits(&three.outputs()), "t = {t}");
    }
    // and the transient is a real one
    let fresh = Fmu3::new("fresh", false);
    fresh.init();
    assert!(three.get("q_in") > 1.05 * fresh.get("q_in"));
}

#[test]
fn the_node_arrays_agree_with_the_scalar_outputs() {
    let fmu = Fmu3::new("arrays", false);
    fmu.init();
    assert_eq!(fmu.set("p_in", 90.0 * MMHG), OK);
    let mut last = 0.0;
    for k in 0..20 {
        let (s, t) = fmu.step(k as f64 * 0.01, 0.01);
        assert_eq!(s, OK);
        last = t;
    }
    let n = fmu.n_nodes() as usize;
    assert_eq!(n, 11);
    let p = fmu.array(array("p_nodes"));
    let q = fmu.array(array("q_nodes"));
    let a = fmu.array(array("a_nodes"));
    let d = fmu.array(array("d_inner_nodes"));
    assert_eq!(p[0], fmu.get("p_in"));
    assert_eq!(p[n - 1], fmu.get("p_outlet"));
    assert_eq!((q[0], q[n - 1]), (fmu.get("q_in"), fmu.get("q_out")));
    assert_eq!((a[0], a[n - 1]), (fmu.get("a_in"), fmu.get("a_out")));
    let mean = fmu.get("d_inner_mean");
    let (lo, hi) = span(&d);
    assert!(lo <= mean && mean <= hi, "{lo} <= {mean} <= {hi}");
    for (di, ai) in d.iter().zip(&a) {
        // a circular lumen
        assert!((std::f64::consts::PI * di * di / 4.0 / ai - 1.0).abs() < 1e-9);
    }
    // every array and a scalar in one call, flattened in order
    let k = NODE_ARRAYS.len();
    let mut vrs: Vec<u32> = (0..k).map(extras::array_vr).collect();
    vrs.push(vr("q_in"));
    let (s, flat) = fmu.get_float64(&vrs, k * n + 1);
    assert_eq!(s, OK);
    assert_eq!(bits(&flat[..n]), bits(&p));
    assert_eq!(bits(&flat[3 * n..4 * n]), bits(&d));
    assert_eq!(flat[k * n], q[0]);
    // nValues must match what the variables hold
    let (s, _) = fmu.get_float64(&vrs, k * n);
    assert_eq!(s, ERROR);
    let (short, held) = (
        format!("nValues = {}", k * n),
        format!("{} values", k * n + 1),
    );
    fmu.expect_logged(ERROR, &[&short, &held]);
    // the independent variable is the FMU's time, lastSuccessfulTime of the last step
    assert!((last - 0.2).abs() < 1e-12, "{last}");
    assert_eq!(fmu.get_float64(&[extras::time_vr()], 1).1[0], last);
}

#[test]
fn the_signalling_arrays_give_the_state_at_each_node() {
    // tone following the inlet: the vessel's one state at every node, the scalar output
    let inlet = Fmu3::new("inlet", false);
    inlet.init();
    assert_eq!(inlet.set("p_in", 90.0 * MMHG), OK);
    assert_eq!(inlet.do_step(0.0, 0.2), OK);
    for i in 0..7 {
        let xi = inlet.array(array(&format!("xi{i}_nodes")));
        let scalar = inlet.get(&format!("xi{i}"));
        assert!(xi.iter().all(|x| *x == scalar), "xi{i}: {xi:?} vs {scalar}");
    }
    // node-wise tone: each node its own state, and the scalar output their length average
    let nodewise = Fmu3::new("nodewise", false);
    assert_eq!(nodewise.set_int32("tone_mode", 1), OK);
    assert_eq!(nodewise.set("p_in", 90.0 * MMHG), OK);
    assert_eq!(nodewise.set("p_out", 30.0 * MMHG), OK);
    nodewise.init();
    let xi0 = nodewise.array(array("xi0_nodes"));
    assert!(
        xi0[0] != xi0[xi0.len() - 1],
        "the pressure falls along the vessel: {xi0:?}"
    );
    let (lo, hi) = span(&xi0);
    let scalar = nodewise.get("xi0");
    assert!(lo <= scalar && scalar <= hi, "{lo} <= {scalar} <= {hi}");
}

#[test]
fn configuration_mode_sets_the_number_of_nodes() {
    let fmu = Fmu3::new("config", true);
    assert_eq!(unsafe { f::fmi3EnterConfigurationMode(fmu.c) }, OK);
    assert_eq!(fmu.set_n_nodes(21), OK);
    assert_eq!(fmu.set_n_nodes(1), ERROR);
    fmu.expect_logged(ERROR, &["`n_nodes` = 1", "nothing was changed"]);
    assert_eq!(fmu.n_nodes(), 21);
    assert_eq!(fmu.enter(), ERROR, "initialisation from Configuration Mode");
    fmu.expect_logged(
        ERROR,
        &["fmi3EnterInitializationMode", "illegal call sequence"],
    );
    assert_eq!(unsafe { f::fmi3ExitConfigurationMode(fmu.c) }, OK);
    assert_eq!(unsafe { f::fmi3ExitConfigurationMode(fmu.c) }, ERROR);
    fmu.init();
    let n_elements = vr("n_elements");
    let mut v = 0;
    assert_eq!(
        unsafe { f::fmi3GetInt32(fmu.c, &n_elements, 1, &mut v, 1) },
        OK
    );
    assert_eq!(v, 20);
    assert_eq!(fmu.array(array("p_nodes")).len(), 21);
    // structural parameters are fixed once initialisation has begun
    assert_eq!(fmu.set_n_nodes(11), ERROR);
    fmu.expect_logged(ERROR, &["`n_nodes` is a structural parameter"]);
    assert_eq!(fmu.set_int32("n_elements", 10), ERROR);
    fmu.expect_logged(ERROR, &["`n_elements` is a structural parameter"]);
    assert_eq!(unsafe { f::fmi3EnterConfigurationMode(fmu.c) }, ERROR);
    // other parameters follow the FMI 2.0 rules: settable until initialisation ends
    let other = Fmu3::new("other", false);
    assert_eq!(other.set_int32("n_elements", 6), OK, "in Instantiated");
    assert_eq!(other.enter(), OK);
    assert_eq!(other.n_nodes(), 7);
    assert_eq!(other.set("length", 2e-3), OK);
    assert_eq!(other.set_int32("n_elements", 8), ERROR);
    assert_eq!(other.exit(), OK);
    assert_eq!(other.set("length", 3e-3), ERROR);
    other.expect_logged(ERROR, &["fixed", "fmi3ExitInitializationMode"]);
}

#[test]
fn calls_in_the_wrong_state_and_unsupported_functions_are_refused_with_a_reason() {
    let fmu = Fmu3::new("states", false);
    assert_eq!(fmu.do_step(0.0, 0.01), ERROR);
    fmu.expect_logged(
        ERROR,
        &["fmi3DoStep", "illegal call sequence", "Instantiated"],
    );
    assert_eq!(fmu.get_float64(&[vr("q_in")], 1).0, ERROR);
    fmu.init();
    assert_eq!(fmu.enter(), ERROR);
    let unsupported: [(&str, unsafe extern "C" fn(fmi3Instance) -> fmi3Status); 4] = [
        ("fmi3EnterStepMode", f::fmi3EnterStepMode),
        ("fmi3EnterEventMode", f::fmi3EnterEventMode),
        ("fmi3EvaluateDiscreteStates", f::fmi3EvaluateDiscreteStates),
        (
            "fmi3EnterContinuousTimeMode",
            f::fmi3EnterContinuousTimeMode,
        ),
    ];
    for (name, call) in unsupported {
        assert_eq!(unsafe { call(fmu.c) }, ERROR, "{name}");
        fmu.expect_logged(ERROR, &[name]);
    }
    assert_eq!(unsafe { f::fmi3SetTime(fmu.c, 1.0) }, ERROR);
    fmu.expect_logged(ERROR, &["fmi3SetTime", "Model Exchange"]);
    let s = unsafe { f::fmi3GetNumberOfVariableDependencies(fmu.c, 0, std::ptr::null_mut()) };
    assert_eq!(s, ERROR);
    fmu.expect_logged(ERROR, &["providesPerElementDependencies = false"]);
    let (o, mut v) = (1i32, 0.0);
    let s = unsafe { f::fmi3GetOutputDerivatives(fmu.c, &vr("q_in"), 1, &o, &mut v, 1) };
    assert_eq!(s, ERROR);
    fmu.expect_logged(ERROR, &["maxOutputDerivativeOrder = 0"]);
    // value types without variables: nothing to do for none, refused for any
    let mut x = 0.0f32;
    assert_eq!(
        unsafe { f::fmi3GetFloat32(fmu.c, std::ptr::null(), 0, &mut x, 0) },
        OK
    );
    assert_eq!(
        unsafe { f::fmi3GetFloat32(fmu.c, &vr("q_in"), 1, &mut x, 1) },
        ERROR
    );
    fmu.expect_logged(ERROR, &["`q_in`", "is Float64, not Float32"]);
    let mut s = std::ptr::null();
    assert_eq!(
        unsafe { f::fmi3GetString(fmu.c, &extras::n_nodes_vr(), 1, &mut s, 1) },
        ERROR
    );
    fmu.expect_logged(ERROR, &["`n_nodes`", "is UInt64, not String"]);
    // wrong types, unknown references, outputs and time are not set
    assert_eq!(fmu.set_int32("length", 1), ERROR);
    fmu.expect_logged(ERROR, &["`length`", "is Float64, not Int32"]);
    let bad = extras::vr_end();
    assert_eq!(fmu.set_float64(&[bad], &[1.0]), ERROR);
    fmu.expect_logged(ERROR, &[&format!("value reference {bad} does not exist")]);
    // between the shared table and the FMI 3.0-only block
    let gap = self_regulated_vessel::variables::TABLE.len() as u32;
    assert_eq!(fmu.get_float64(&[gap], 1).0, ERROR);
    let valid = format!("valid: 0..{} and 1000..{}", gap - 1, bad - 1);
    fmu.expect_logged(
        ERROR,
        &[&format!("value reference {gap} does not exist"), &valid],
    );
    assert_eq!(fmu.set_float64(&[extras::time_vr()], &[1.0]), ERROR);
    fmu.expect_logged(ERROR, &["independent variable"]);
    assert_eq!(fmu.set_float64(&[extras::array_vr(0)], &[1.0]), ERROR);
    fmu.expect_logged(ERROR, &["`p_nodes` is an output"]);
    assert_eq!(fmu.set_float64(&[vr("p_in")], &[1.0, 2.0]), ERROR);
    fmu.expect_logged(ERROR, &["nValues = 2 for 1 scalar"]);
    assert_eq!(fmu.set("p_in", f64::NAN), ERROR);
    fmu.expect_logged(ERROR, &["`p_in`", "not a finite number"]);
    // the run goes on after refused calls
    assert_eq!(fmu.do_step(0.0, 0.01), OK);
    assert_eq!(fmu.terminate(), OK);
    assert_eq!(fmu.do_step(0.01, 0.01), ERROR);
    assert_eq!(fmu.reset(), OK);
    fmu.init();
    assert_eq!(fmu.do_step(0.0, 0.01), OK);
}

#[test]
fn null_pointers_are_refused() {
    let fmu = Fmu3::new("nulls", false);
    fmu.init();
    let null_vr: *const u32 = std::ptr::null();
    let mut v = [0.0; 2];
    assert_eq!(
        unsafe { f::fmi3GetFloat64(fmu.c, null_vr, 2, v.as_mut_ptr(), 2) },
        ERROR
    );
    fmu.expect_logged(ERROR, &["`valueReferences` is a null pointer"]);
    let vrs = [vr("q_in")];
    assert_eq!(
        unsafe { f::fmi3GetFloat64(fmu.c, vrs.as_ptr(), 1, std::ptr::null_mut(), 1) },
        ERROR
    );
    fmu.expect_logged(ERROR, &["`values` is a null pointer"]);
    let (mut e, mut t) = (false, false);
    let s = unsafe {
        f::fmi3DoStep(
            fmu.c,
            0.0,
            0.01,
            false,
            &mut e,
            &mut t,
            std::ptr::null_mut(),
            std::ptr::null_mut(),
        )
    };
    assert_eq!(s, ERROR);
    fmu.expect_logged(ERROR, &["fmi3DoStep", "null pointer"]);
    assert_eq!(
        unsafe { f::fmi3GetFMUState(fmu.c, std::ptr::null_mut()) },
        ERROR
    );
    assert_eq!(
        unsafe { f::fmi3SetFMUState(fmu.c, std::ptr::null_mut()) },
        ERROR
    );
    assert_eq!(
        unsafe {
            f::fmi3DoStep(
                std::ptr::null_mut(),
                0.0,
                0.01,
                false,
                &mut e,
                &mut t,
                &mut e,
                &mut 0.0,
            )
        },
        ERROR
    );
    assert_eq!(
        unsafe { f::fmi3ExitInitializationMode(std::ptr::null_mut()) },
        ERROR
    );
    unsafe { f::fmi3FreeInstance(std::ptr::null_mut()) };
    // the instance is unharmed
    assert_eq!(fmu.do_step(0.0, 0.01), OK);
}

/// Instantiation through an `fmi3Instantiate*` call, with its logged messages.
fn instantiate(kind: &str, name: &str, token: &str) -> (fmi3Instance, Vec<String>) {
    instantiate_with(kind, name, token, false)
}

fn instantiate_with(
    kind: &str,
    name: &str,
    token: &str,
    event_mode_used: bool,
) -> (fmi3Instance, Vec<String>) {
    let log = Box::<support::fmu::Log>::default();
    let env = &*log as *const support::fmu::Log as *mut c_void;
    let (n, t) = (CString::new(name).unwrap(), CString::new(token).unwrap());
    let c = unsafe {
        match kind {
            "cs" => f::fmi3InstantiateCoSimulation(
                n.as_ptr(),
                t.as_ptr(),
                std::ptr::null(),
                false,
                false,
                event_mode_used,
                true,
                std::ptr::null(),
                0,
                env,
                Some(logger3),
                None,
            ),
            "me" => f::fmi3InstantiateModelExchange(
                n.as_ptr(),
                t.as_ptr(),
                std::ptr::null(),
                false,
                false,
                env,
                Some(logger3),
            ),
            _ => f::fmi3InstantiateScheduledExecution(
                n.as_ptr(),
                t.as_ptr(),
                std::ptr::null(),
                false,
                false,
                env,
                Some(logger3),
                None,
                None,
                None,
            ),
        }
    };
    let texts = log
        .0
        .lock()
        .unwrap()
        .iter()
        .map(|m| m.text.clone())
        .collect();
    (c, texts)
}

#[test]
fn instantiation_checks_the_interface_type_and_the_token() {
    for kind in ["me", "se"] {
        let (c, log) = instantiate(kind, "x", instantiation_token());
        assert!(c.is_null(), "{kind}");
        assert!(
            log.iter().any(|m| m.contains("Co-Simulation only")),
            "{log:?}"
        );
    }
    let (c, log) = instantiate("cs", "x", self_regulated_vessel::models::vessel::guid());
    assert!(c.is_null());
    assert!(
        log.iter().any(|m| m.contains("instantiationToken")),
        "{log:?}"
    );
    let (c, log) = instantiate("cs", "", instantiation_token());
    assert!(c.is_null());
    assert!(
        log.iter().any(|m| m.contains("`instanceName` is empty")),
        "{log:?}"
    );
    // Event Mode cannot be used: the FMU has none (hasEventMode = false)
    let (c, log) = instantiate_with("cs", "x", instantiation_token(), true);
    assert!(c.is_null());
    assert!(
        log.iter().any(|m| m.contains("eventModeUsed = true")),
        "{log:?}"
    );
    // earlyReturnAllowed requested: accepted, and never needed
    let (c, _) = instantiate("cs", "x", instantiation_token());
    assert!(!c.is_null());
    unsafe { f::fmi3FreeInstance(c) };
}

/// Ten steps of 20 ms from `from`: the bits of every output and of the areas.
fn run(fmu: &Fmu3, from: f64) -> Vec<u64> {
    let mut out = Vec::new();
    for k in 0..10 {
        assert_eq!(fmu.do_step(from + k as f64 * 0.02, 0.02), OK);
        out.extend(bits(&fmu.outputs()));
        out.extend(bits(&fmu.array(array("a_nodes"))));
    }
    out
}

#[test]
fn fmu_states_round_trip_bit_for_bit_and_carry_their_interface() {
    let fmu = Fmu3::new("state", false);
    fmu.init();
    assert_eq!(fmu.set("p_in", 85.0 * MMHG), OK);
    assert_eq!(fmu.do_step(0.0, 0.05), OK);
    let s = fmu.get_state();
    let first = run(&fmu, 0.05);
    assert_eq!(fmu.set_state(s), OK);
    assert_eq!(run(&fmu, 0.05), first, "restored in place");
    let bytes = fmu.serialize(s);
    fmu.free_state(s);
    let other = Fmu3::new("other", false);
    let (st, back) = other.deserialize(&bytes);
    assert_eq!(st, OK);
    assert_eq!(other.set_state(back), OK);
    other.free_state(back);
    assert_eq!(
        run(&other, 0.05),
        first,
        "deserialized into another instance"
    );
    // a state of the FMI 2.0 interface is not one of the FMI 3.0 interface
    let two = Fmu::new("two", false);
    two.init();
    let s2 = two.get_state();
    let bytes2 = two.serialize(s2);
    two.free_state(s2);
    assert_eq!(other.deserialize(&bytes2).0, ERROR);
    other.expect_logged(ERROR, &["another build", instantiation_token()]);
    assert_eq!(two.deserialize(&bytes).0, ERROR);
}

#[test]
fn tolerance_and_stop_time_act_as_in_fmi2() {
    let (two, three) = (Fmu::new("two", false), Fmu3::new("three", false));
    assert_eq!(two.setup_with(Some(1e-4), 0.0, Some(0.1)), OK);
    assert_eq!(two.enter(), OK);
    assert_eq!(two.exit(), OK);
    assert_eq!(three.enter_with(Some(1e-4), 0.0, Some(0.1)), OK);
    assert_eq!(three.exit(), OK);
    for fmu_set in [two.set("p_in", 80.0 * MMHG), three.set("p_in", 80.0 * MMHG)] {
        assert_eq!(fmu_set, OK);
    }
    assert_eq!(two.do_step(0.0, 0.1), OK);
    assert_eq!(three.do_step(0.0, 0.1), OK);
    assert_eq!(
        bits(&two.outputs()),
        bits(&three.outputs()),
        "error-controlled steps"
    );
    assert_eq!(three.do_step(0.1, 0.01), ERROR);
    three.expect_logged(ERROR, &["past the stopTime", "fmi3EnterInitializationMode"]);
    let bad = Fmu3::new("bad", false);
    assert_eq!(bad.enter_with(Some(2.0), 0.0, None), ERROR);
    bad.expect_logged(ERROR, &["fmi3EnterInitializationMode", "tolerance"]);
}

/// A run of instance `k` through the layer `k` picks (its own size and pressure).
fn run_instance(k: usize) -> Vec<u64> {
    let p = (55.0 + 3.0 * (k % 10) as f64) * MMHG;
    let n = 4 + (k % 6) as i32;
    let mut out = Vec::new();
    if k.is_multiple_of(2) {
        let fmu = Fmu3::new(&format!("p{k}"), false);
        assert_eq!(fmu.set_int32("n_elements", n), OK);
        assert_eq!(fmu.set("p_in", p), OK);
        fmu.init();
        for j in 0..20 {
            assert_eq!(fmu.do_step(j as f64 * 0.01, 0.01), OK);
            out.extend(bits(&fmu.outputs()));
        }
    } else {
        let fmu = Fmu::new(&format!("p{k}"), false);
        assert_eq!(fmu.set_integer("n_elements", n), OK);
        assert_eq!(fmu.set("p_in", p), OK);
        fmu.init();
        for j in 0..20 {
            assert_eq!(fmu.do_step(j as f64 * 0.01, 0.01), OK);
            out.extend(bits(&fmu.outputs()));
        }
    }
    out
}

#[test]
fn parallel_instances_of_both_layers_equal_sequential_runs() {
    let n = 24;
    let sequential: Vec<Vec<u64>> = (0..n).map(run_instance).collect();
    let parallel: Vec<Vec<u64>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..n).map(|k| s.spawn(move || run_instance(k))).collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert!(
        sequential == parallel,
        "parallel runs differ from sequential ones"
    );
    // instance k (fmi3) and k + 1 differ in layer, size and pressure; 0 and 10 only in layer
    assert_eq!(sequential[0].len(), real_outputs().len() * 20);
}

#[test]
fn debug_logging_categories_are_those_of_fmi2() {
    let fmu = Fmu3::new("log", false);
    assert_eq!(fmu.debug_logging(true, &["logEvents"]), OK);
    fmu.take_messages();
    fmu.init();
    let msgs = fmu.take_messages();
    assert!(
        !msgs.is_empty() && msgs.iter().all(|m| m.category == "logEvents"),
        "{msgs:?}"
    );
    assert_eq!(fmu.debug_logging(true, &["nope"]), ERROR);
    fmu.expect_logged(
        ERROR,
        &["fmi3SetDebugLogging", "unknown log category \"nope\""],
    );
}
