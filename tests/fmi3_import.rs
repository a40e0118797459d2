//! The packed FMI 3.0 FMU loaded as a master loads it, through the `fmi` importer
//! crate's FMI 3 support: its model description, every function of fmi3Functions.h
//! exported by the binary, and a run of the thesis's transient equal to the in-process
//! FMI 2.0 layer's.

mod support;

use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{CoSimulation, Common, Fmi3Model, GetSet};
use fmi::traits::FmiImport;
use self_regulated_vessel::models::vessel::instantiation_token;
use self_regulated_vessel::variables::fmi3 as extras;
use support::fmu::{Fmu, OK};
use support::{fmu3_path, rel, vr};

const MMHG: f64 = self_regulated_vessel::units::MMHG_PA;

fn import() -> Fmi3Import {
    fmi::import::from_path(fmu3_path()).expect("the FMI 3.0 FMU loads")
}

#[test]
fn the_model_description_is_the_fmi3_one() {
    let import = import();
    let md = import.model_description();
    assert_eq!(md.fmi_version, "3.0");
    assert_eq!(md.instantiation_token, instantiation_token());
    assert_eq!(md.model_name, "SelfRegulatedVessel");
}

/// Every function of fmi3Functions.h resolves in the packed binary.
#[test]
fn the_binary_exports_every_fmi3_function() {
    let import = import();
    let lib = import
        .shared_lib_path("SelfRegulatedVessel")
        .expect("binary for this platform");
    assert!(
        lib.ends_with("binaries/x86_64-linux/SelfRegulatedVessel.so"),
        "{}",
        lib.display()
    );
    let lib = import.archive_path().join(lib);
    let b = unsafe { fmi_sys::fmi3::Fmi3Binding::new(&lib) }.expect("the binary loads");
    macro_rules! exported {
        ($($f:ident),*) => {
            let missing: Vec<&str> = [$((stringify!($f), b.$f.is_ok())),*]
                .into_iter()
                .filter(|(_, ok)| !ok)
                .map(|(f, _)| f)
                .collect();
            assert!(missing.is_empty(), "not exported: {missing:?}");
        };
    }
    exported!(
        fmi3GetVersion,
        fmi3SetDebugLogging,
        fmi3InstantiateModelExchange,
        fmi3InstantiateCoSimulation,
        fmi3InstantiateScheduledExecution,
        fmi3FreeInstance,
        fmi3EnterInitializationMode,
        fmi3ExitInitializationMode,
        fmi3EnterEventMode,
        fmi3Terminate,
        fmi3Reset,
        fmi3GetFloat32,
        fmi3GetFloat64,
        fmi3GetInt8,
        fmi3GetUInt8,
        fmi3GetInt16,
        fmi3GetUInt16,
        fmi3GetInt32,
        fmi3GetUInt32,
        fmi3GetInt64,
        fmi3GetUInt64,
        fmi3GetBoolean,
        fmi3GetString,
        fmi3GetBinary,
        fmi3GetClock,
        fmi3SetFloat32,
        fmi3SetFloat64,
        fmi3SetInt8,
        fmi3SetUInt8,
        fmi3SetInt16,
        fmi3SetUInt16,
        fmi3SetInt32,
        fmi3SetUInt32,
        fmi3SetInt64,
        fmi3SetUInt64,
        fmi3SetBoolean,
        fmi3SetString,
        fmi3SetBinary,
        fmi3SetClock,
        fmi3GetNumberOfVariableDependencies,
        fmi3GetVariableDependencies,
        fmi3GetFMUState,
        fmi3SetFMUState,
        fmi3FreeFMUState,
        fmi3SerializedFMUStateSize,
        fmi3SerializeFMUState,
        fmi3DeserializeFMUState,
        fmi3GetDirectionalDerivative,
        fmi3GetAdjointDerivative,
        fmi3EnterConfigurationMode,
        fmi3ExitConfigurationMode,
        fmi3GetIntervalDecimal,
        fmi3GetIntervalFraction,
        fmi3GetShiftDecimal,
        fmi3GetShiftFraction,
        fmi3SetIntervalDecimal,
        fmi3SetIntervalFraction,
        fmi3SetShiftDecimal,
        fmi3SetShiftFraction,
        fmi3EvaluateDiscreteStates,
        fmi3UpdateDiscreteStates,
        fmi3EnterContinuousTimeMode,
        fmi3CompletedIntegratorStep,
        fmi3SetTime,
        fmi3SetContinuousStates,
        fmi3GetContinuousStateDerivatives,
        fmi3GetEventIndicators,
        fmi3GetContinuousStates,
        fmi3GetNominalsOfContinuousStates,
        fmi3GetNumberOfEventIndicators,
        fmi3GetNumberOfContinuousStates,
        fmi3EnterStepMode,
        fmi3GetOutputDerivatives,
        fmi3DoStep,
        fmi3ActivateModelPartition
    );
}

#[test]
fn the_importer_steps_the_thesis_transient_like_the_fmi2_layer() {
    let import = import();
    let mut inst = import
        .instantiate_cs("vessel", false, true, false, false, &[])
        .expect("instantiated");
    let two = Fmu::new("two", false);
    two.init();
    inst.enter_initialization_mode(None, 0.0, None).unwrap();
    inst.exit_initialization_mode().unwrap();
    let outputs = support::fmu::real_outputs();
    let h = 0.01;
    let mut worst = 0.0f64;
    let mut q = Vec::new();
    for k in 0..100 {
        let t = k as f64 * h;
        let p_in = (60.0 + 20.0 * ((t + h) / 0.5).min(1.0)) * MMHG;
        let ports = [vr("p_in"), vr("p_out")];
        inst.set_float64(&ports, &[p_in, p_in - MMHG]).unwrap();
        assert_eq!(two.set_real(&ports, &[p_in, p_in - MMHG]), OK);
        let (mut event, mut terminate, mut early, mut last) = (true, true, true, 0.0);
        inst.do_step(
            t,
            h,
            true,
            &mut event,
            &mut terminate,
            &mut early,
            &mut last,
        )
        .unwrap();
        assert!(!event && !terminate && !early);
        assert!((last - (t + h)).abs() < 1e-12, "lastSuccessfulTime {last}");
        assert_eq!(two.do_step(t, h), OK);
        let mut got = vec![0.0; outputs.len()];
        inst.get_float64(&outputs, &mut got).unwrap();
        for (a, b) in got.iter().zip(two.outputs()) {
            worst = worst.max(rel(*a, b).min((a - b).abs()));
        }
        q.push(got[0]);
    }
    // the same code in the packed binary and in the test's rlib: rounding at most
    assert!(worst < 1e-12, "largest difference {worst}");
    assert!(
        q[60] > 1.05 * q[0],
        "a real transient: {} -> {}",
        q[0],
        q[60]
    );
    let mut n = [0u64];
    inst.get_uint64(&[extras::n_nodes_vr()], &mut n).unwrap();
    let mut p = vec![0.0; n[0] as usize];
    inst.get_float64(&[extras::array_vr(0)], &mut p).unwrap();
    assert!(
        (p[0] / MMHG - 80.0).abs() < 1e-9 && p.windows(2).all(|w| w[1] < w[0]),
        "{p:?}"
    );
    inst.terminate().unwrap();
}
