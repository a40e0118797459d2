//! The FMI 3.0 Co-Simulation C API (fmi3Functions.h), a second thin layer over the same
//! [`Instance`] as `fmi2`: every entry point checks its pointers, runs inside
//! `catch_unwind` and maps the instance's [`Status`] to `fmi3Status`.
//!
//! Every function of the header is exported (importers such as fmpy resolve them when
//! they load the binary); those of features this FMU does not have (Model Exchange,
//! Scheduled Execution, event mode, clocks, directional and adjoint derivatives, output
//! derivatives, per-element dependencies, and value types it has no variables of) return
//! `fmi3Error` with a logged reason, and the Model Exchange and Scheduled Execution
//! instantiation functions return NULL. FMI 3.0 Co-Simulation has no input derivatives
//! (FMI 2.0's fmi2SetRealInputDerivatives is gone): inputs hold over a step. DoStep
//! never returns early, never asks for event handling or termination.

use super::instance::{Instance, Phase};
use super::logger::{Logger, Sink};
use super::model::Kind;
use super::status::{Api, Status, ERROR, OK};
use super::{c_str, guarded, null_argument, resources, slice, slice_mut};
use fmi_sys::fmi3::*;
use std::ffi::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Run `f` on the instance behind `c` (see [`guarded`]), as an fmi3Status.
unsafe fn with(c: fmi3Instance, f: impl FnOnce(&mut Instance) -> Status) -> fmi3Status {
    unsafe { guarded(c, f) }.fmi3()
}

fn refuse(inst: &Instance, call: &str, why: &str) -> Status {
    inst.log.error(&format!("{call}: {why}"));
    ERROR
}

/// Functions of features this FMU does not have: fmi3Error with the reason logged.
macro_rules! unsupported {
    ($name:ident, $why:literal $(, $arg:ident: $ty:ty)*) => {
        /// # Safety
        /// FMI 3.0 contract (the arguments are not read).
        #[no_mangle]
        pub unsafe extern "C" fn $name(instance: fmi3Instance $(, $arg: $ty)*) -> fmi3Status {
            $(let _ = $arg;)*
            unsafe { with(instance, |inst| refuse(inst, stringify!($name), $why)) }
        }
        const _: () = {
            let _: concat_idents_type!($name) = Some($name);
        };
    };
}

/// Getters and setters of value types the FMU has no variables of.
macro_rules! absent_type {
    ($name:ident, $type:literal $(, $arg:ident: $ty:ty)*) => {
        /// # Safety
        /// FMI 3.0 contract: `valueReferences` holds `nValueReferences` elements.
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            instance: fmi3Instance,
            vr: *const fmi3ValueReference,
            nvr: usize
            $(, $arg: $ty)*
        ) -> fmi3Status {
            $(let _ = $arg;)*
            unsafe {
                with(instance, |inst| {
                    let Some(vrs) = slice(vr, nvr) else {
                        return null_argument(inst, stringify!($name), "valueReferences");
                    };
                    inst.absent_type(stringify!($name), $type, vrs)
                })
            }
        }
    };
}

// the signature check of `unsupported!` needs the TYPE alias of each name
macro_rules! concat_idents_type {
    (fmi3EnterEventMode) => {
        fmi3EnterEventModeTYPE
    };
    (fmi3EnterStepMode) => {
        fmi3EnterStepModeTYPE
    };
    (fmi3GetNumberOfVariableDependencies) => {
        fmi3GetNumberOfVariableDependenciesTYPE
    };
    (fmi3GetVariableDependencies) => {
        fmi3GetVariableDependenciesTYPE
    };
    (fmi3GetDirectionalDerivative) => {
        fmi3GetDirectionalDerivativeTYPE
    };
    (fmi3GetAdjointDerivative) => {
        fmi3GetAdjointDerivativeTYPE
    };
    (fmi3GetIntervalDecimal) => {
        fmi3GetIntervalDecimalTYPE
    };
    (fmi3GetIntervalFraction) => {
        fmi3GetIntervalFractionTYPE
    };
    (fmi3GetShiftDecimal) => {
        fmi3GetShiftDecimalTYPE
    };
    (fmi3GetShiftFraction) => {
        fmi3GetShiftFractionTYPE
    };
    (fmi3SetIntervalDecimal) => {
        fmi3SetIntervalDecimalTYPE
    };
    (fmi3SetIntervalFraction) => {
        fmi3SetIntervalFractionTYPE
    };
    (fmi3SetShiftDecimal) => {
        fmi3SetShiftDecimalTYPE
    };
    (fmi3SetShiftFraction) => {
        fmi3SetShiftFractionTYPE
    };
    (fmi3EvaluateDiscreteStates) => {
        fmi3EvaluateDiscreteStatesTYPE
    };
    (fmi3UpdateDiscreteStates) => {
        fmi3UpdateDiscreteStatesTYPE
    };
    (fmi3EnterContinuousTimeMode) => {
        fmi3EnterContinuousTimeModeTYPE
    };
    (fmi3CompletedIntegratorStep) => {
        fmi3CompletedIntegratorStepTYPE
    };
    (fmi3SetTime) => {
        fmi3SetTimeTYPE
    };
    (fmi3SetContinuousStates) => {
        fmi3SetContinuousStatesTYPE
    };
    (fmi3GetContinuousStateDerivatives) => {
        fmi3GetContinuousStateDerivativesTYPE
    };
    (fmi3GetEventIndicators) => {
        fmi3GetEventIndicatorsTYPE
    };
    (fmi3GetContinuousStates) => {
        fmi3GetContinuousStatesTYPE
    };
    (fmi3GetNominalsOfContinuousStates) => {
        fmi3GetNominalsOfContinuousStatesTYPE
    };
    (fmi3GetNumberOfEventIndicators) => {
        fmi3GetNumberOfEventIndicatorsTYPE
    };
    (fmi3GetNumberOfContinuousStates) => {
        fmi3GetNumberOfContinuousStatesTYPE
    };
    (fmi3GetOutputDerivatives) => {
        fmi3GetOutputDerivativesTYPE
    };
    (fmi3ActivateModelPartition) => {
        fmi3ActivateModelPartitionTYPE
    };
}

// Signature checks of the hand-written functions against the official header types.
const _: () = {
    let _: fmi3GetVersionTYPE = Some(fmi3GetVersion);
    let _: fmi3SetDebugLoggingTYPE = Some(fmi3SetDebugLogging);
    let _: fmi3InstantiateModelExchangeTYPE = Some(fmi3InstantiateModelExchange);
    let _: fmi3InstantiateCoSimulationTYPE = Some(fmi3InstantiateCoSimulation);
    let _: fmi3InstantiateScheduledExecutionTYPE = Some(fmi3InstantiateScheduledExecution);
    let _: fmi3FreeInstanceTYPE = Some(fmi3FreeInstance);
    let _: fmi3EnterInitializationModeTYPE = Some(fmi3EnterInitializationMode);
    let _: fmi3ExitInitializationModeTYPE = Some(fmi3ExitInitializationMode);
    let _: fmi3TerminateTYPE = Some(fmi3Terminate);
    let _: fmi3ResetTYPE = Some(fmi3Reset);
    let _: fmi3GetFloat32TYPE = Some(fmi3GetFloat32);
    let _: fmi3GetFloat64TYPE = Some(fmi3GetFloat64);
    let _: fmi3GetInt8TYPE = Some(fmi3GetInt8);
    let _: fmi3GetUInt8TYPE = Some(fmi3GetUInt8);
    let _: fmi3GetInt16TYPE = Some(fmi3GetInt16);
    let _: fmi3GetUInt16TYPE = Some(fmi3GetUInt16);
    let _: fmi3GetInt32TYPE = Some(fmi3GetInt32);
    let _: fmi3GetUInt32TYPE = Some(fmi3GetUInt32);
    let _: fmi3GetInt64TYPE = Some(fmi3GetInt64);
    let _: fmi3GetUInt64TYPE = Some(fmi3GetUInt64);
    let _: fmi3GetBooleanTYPE = Some(fmi3GetBoolean);
    let _: fmi3GetStringTYPE = Some(fmi3GetString);
    let _: fmi3GetBinaryTYPE = Some(fmi3GetBinary);
    let _: fmi3GetClockTYPE = Some(fmi3GetClock);
    let _: fmi3SetFloat32TYPE = Some(fmi3SetFloat32);
    let _: fmi3SetFloat64TYPE = Some(fmi3SetFloat64);
    let _: fmi3SetInt8TYPE = Some(fmi3SetInt8);
    let _: fmi3SetUInt8TYPE = Some(fmi3SetUInt8);
    let _: fmi3SetInt16TYPE = Some(fmi3SetInt16);
    let _: fmi3SetUInt16TYPE = Some(fmi3SetUInt16);
    let _: fmi3SetInt32TYPE = Some(fmi3SetInt32);
    let _: fmi3SetUInt32TYPE = Some(fmi3SetUInt32);
    let _: fmi3SetInt64TYPE = Some(fmi3SetInt64);
    let _: fmi3SetUInt64TYPE = Some(fmi3SetUInt64);
    let _: fmi3SetBooleanTYPE = Some(fmi3SetBoolean);
    let _: fmi3SetStringTYPE = Some(fmi3SetString);
    let _: fmi3SetBinaryTYPE = Some(fmi3SetBinary);
    let _: fmi3SetClockTYPE = Some(fmi3SetClock);
    let _: fmi3GetFMUStateTYPE = Some(fmi3GetFMUState);
    let _: fmi3SetFMUStateTYPE = Some(fmi3SetFMUState);
    let _: fmi3FreeFMUStateTYPE = Some(fmi3FreeFMUState);
    let _: fmi3SerializedFMUStateSizeTYPE = Some(fmi3SerializedFMUStateSize);
    let _: fmi3SerializeFMUStateTYPE = Some(fmi3SerializeFMUState);
    let _: fmi3DeserializeFMUStateTYPE = Some(fmi3DeserializeFMUState);
    let _: fmi3EnterConfigurationModeTYPE = Some(fmi3EnterConfigurationMode);
    let _: fmi3ExitConfigurationModeTYPE = Some(fmi3ExitConfigurationMode);
    let _: fmi3DoStepTYPE = Some(fmi3DoStep);
};

#[no_mangle]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

/// # Safety
/// FMI 3.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: fmi3Instance,
    logging_on: fmi3Boolean,
    n: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    unsafe {
        with(instance, |inst| {
            super::set_debug_logging(inst, "fmi3SetDebugLogging", logging_on, n, categories)
        })
    }
}

const CO_SIMULATION_ONLY: &str =
    "this FMU supports Co-Simulation only (fmi3InstantiateCoSimulation)";

/// The instance for a Co-Simulation request, or the logged reason why not (`refusal`:
/// a reason known from the request alone).
#[allow(clippy::too_many_arguments)]
unsafe fn instantiate(
    call: &str,
    instance_name: fmi3String,
    token: fmi3String,
    resource_path: fmi3String,
    logging_on: bool,
    env: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    refusal: Option<&str>,
) -> fmi3Instance {
    let made = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: FMI contract for the strings (null checked).
        let name = unsafe { c_str(instance_name) };
        let log = Logger::new(
            Sink::Fmi3(log_message, env),
            name.unwrap_or("?"),
            logging_on,
        );
        let refuse = |why: String| {
            log.error(&format!("{call}: {why}"));
            std::ptr::null_mut()
        };
        if let Some(why) = refusal {
            return refuse(why.into());
        }
        let Some(name) = name else {
            return refuse("`instanceName` is null or not UTF-8".into());
        };
        if name.is_empty() {
            return refuse("`instanceName` is empty".into());
        }
        let resources = unsafe { c_str(resource_path) }.and_then(resources::from_path);
        let model = match super::choose_model(Api::Fmi3, unsafe { c_str(token) }, resources) {
            Ok(m) => m,
            Err(why) => return refuse(why),
        };
        let inst = Box::new(Instance::new(log, Api::Fmi3, model));
        inst.log.event("instantiated");
        Box::into_raw(inst) as fmi3Instance
    }));
    made.unwrap_or(std::ptr::null_mut())
}

/// # Safety
/// FMI 3.0 contract: valid strings or null (refused). `eventModeUsed` must be false
/// (hasEventMode = false: refused otherwise, as the standard asks); `earlyReturnAllowed`
/// changes nothing (the FMU never returns early); it provides no intermediate update,
/// so the required intermediate variables and the callback are not used.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    _early_return_allowed: fmi3Boolean,
    _required_intermediate_variables: *const fmi3ValueReference,
    _n_required_intermediate_variables: usize,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _intermediate_update: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    unsafe {
        instantiate(
            "fmi3InstantiateCoSimulation",
            instance_name,
            instantiation_token,
            resource_path,
            logging_on,
            instance_environment,
            log_message,
            event_mode_used.then_some(
                "eventModeUsed = true, but this FMU has no Event Mode (hasEventMode = false)",
            ),
        )
    }
}

/// # Safety
/// FMI 3.0 contract. Always NULL: Co-Simulation only.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    unsafe {
        instantiate(
            "fmi3InstantiateModelExchange",
            instance_name,
            instantiation_token,
            resource_path,
            logging_on,
            instance_environment,
            log_message,
            Some(CO_SIMULATION_ONLY),
        )
    }
}

/// # Safety
/// FMI 3.0 contract. Always NULL: Co-Simulation only.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _clock_update: fmi3ClockUpdateCallback,
    _lock_preemption: fmi3LockPreemptionCallback,
    _unlock_preemption: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    unsafe {
        instantiate(
            "fmi3InstantiateScheduledExecution",
            instance_name,
            instantiation_token,
            resource_path,
            logging_on,
            instance_environment,
            log_message,
            Some(CO_SIMULATION_ONLY),
        )
    }
}

/// # Safety
/// `instance` is null or from fmi3InstantiateCoSimulation, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    if instance.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: instance came from Box::into_raw in fmi3InstantiateCoSimulation.
        drop(unsafe { Box::from_raw(instance as *mut Instance) });
    }));
}

/// # Safety
/// FMI 3.0 contract. The tolerance switches the steps to error control, as FMI 2.0's
/// fmi2SetupExperiment does; a stop time is enforced by fmi3DoStep.
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: fmi3Instance,
    tolerance_defined: fmi3Boolean,
    tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> fmi3Status {
    unsafe {
        with(instance, |inst| {
            let s = inst.setup_experiment(
                tolerance_defined.then_some(tolerance),
                start_time,
                stop_time_defined.then_some(stop_time),
            );
            if s != OK {
                return s;
            }
            inst.enter_initialization()
        })
    }
}

/// # Safety
/// FMI 3.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status {
    unsafe { with(instance, Instance::exit_initialization) }
}

/// # Safety
/// FMI 3.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
    unsafe { with(instance, Instance::terminate) }
}

/// # Safety
/// FMI 3.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
    unsafe { with(instance, Instance::reset) }
}

/// # Safety
/// FMI 3.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    unsafe { with(instance, Instance::enter_configuration) }
}

/// # Safety
/// FMI 3.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi3ExitConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    unsafe { with(instance, Instance::exit_configuration) }
}

/// Shared body of the typed getters: `nValues` values (arrays flattened) read as f64
/// and converted by `put`.
#[allow(clippy::too_many_arguments)]
unsafe fn get_values<T>(
    instance: fmi3Instance,
    call: &str,
    kind: Kind,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut T,
    n_values: usize,
    put: fn(f64) -> T,
) -> fmi3Status {
    unsafe {
        with(instance, |inst| {
            let Some(vrs) = slice(vr, nvr) else {
                return null_argument(inst, call, "valueReferences");
            };
            let Some(out) = slice_mut(values, n_values) else {
                return null_argument(inst, call, "values");
            };
            let mut flat = Vec::with_capacity(n_values);
            let status = inst.get(call, kind, vrs, &mut flat);
            if status != OK {
                return status;
            }
            if flat.len() != n_values {
                return refuse(
                    inst,
                    call,
                    &format!(
                        "nValues = {n_values}, but the {nvr} variables hold {} values",
                        flat.len()
                    ),
                );
            }
            for (o, v) in out.iter_mut().zip(flat) {
                *o = put(v);
            }
            OK
        })
    }
}

/// Shared body of the typed setters: every settable variable is a scalar, so
/// `nValues` must equal `nValueReferences`.
#[allow(clippy::too_many_arguments)]
unsafe fn set_values<T: Copy>(
    instance: fmi3Instance,
    call: &str,
    kind: Kind,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const T,
    n_values: usize,
    take: fn(T) -> f64,
) -> fmi3Status {
    unsafe {
        with(instance, |inst| {
            let Some(vrs) = slice(vr, nvr) else {
                return null_argument(inst, call, "valueReferences");
            };
            let Some(vals) = slice(values, n_values) else {
                return null_argument(inst, call, "values");
            };
            if n_values != nvr {
                return refuse(
                    inst,
                    call,
                    &format!("nValues = {n_values} for {nvr} scalar variables (no settable variable is an array)"),
                );
            }
            let vals: Vec<f64> = vals.iter().map(|v| take(*v)).collect();
            inst.set(call, kind, vrs, &vals)
        })
    }
}

/// # Safety
/// FMI 3.0 contract: `valueReferences` of `nValueReferences`, `values` of `nValues`.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetFloat64(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    unsafe {
        get_values(
            instance,
            "fmi3GetFloat64",
            Kind::Real,
            vr,
            nvr,
            values,
            n_values,
            |v| v,
        )
    }
}

/// # Safety
/// FMI 3.0 contract: `valueReferences` of `nValueReferences`, `values` of `nValues`.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetFloat64(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    unsafe {
        set_values(
            instance,
            "fmi3SetFloat64",
            Kind::Real,
            vr,
            nvr,
            values,
            n_values,
            |v| v,
        )
    }
}

/// # Safety
/// FMI 3.0 contract: `valueReferences` of `nValueReferences`, `values` of `nValues`.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetInt32(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Int32,
    n_values: usize,
) -> fmi3Status {
    unsafe {
        get_values(
            instance,
            "fmi3GetInt32",
            Kind::Integer,
            vr,
            nvr,
            values,
            n_values,
            |v| v as fmi3Int32,
        )
    }
}

/// # Safety
/// FMI 3.0 contract: `valueReferences` of `nValueReferences`, `values` of `nValues`.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetInt32(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Int32,
    n_values: usize,
) -> fmi3Status {
    unsafe {
        set_values(
            instance,
            "fmi3SetInt32",
            Kind::Integer,
            vr,
            nvr,
            values,
            n_values,
            |v| v as f64,
        )
    }
}

/// # Safety
/// FMI 3.0 contract: `valueReferences` of `nValueReferences`, `values` of `nValues`.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetBoolean(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Boolean,
    n_values: usize,
) -> fmi3Status {
    unsafe {
        get_values(
            instance,
            "fmi3GetBoolean",
            Kind::Boolean,
            vr,
            nvr,
            values,
            n_values,
            |v| v != 0.0,
        )
    }
}

/// # Safety
/// FMI 3.0 contract: `valueReferences` of `nValueReferences`, `values` of `nValues`.
/// The values are read as bytes (any non-zero byte is true), so a C caller's byte
/// other than 0 or 1 is not undefined behaviour here.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetBoolean(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Boolean,
    n_values: usize,
) -> fmi3Status {
    unsafe {
        set_values(
            instance,
            "fmi3SetBoolean",
            Kind::Boolean,
            vr,
            nvr,
            values as *const u8,
            n_values,
            |v| (v != 0) as u8 as f64,
        )
    }
}

/// # Safety
/// FMI 3.0 contract: `valueReferences` of `nValueReferences`, `values` of `nValues`.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetUInt64(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3UInt64,
    n_values: usize,
) -> fmi3Status {
    let call = "fmi3GetUInt64";
    unsafe {
        with(instance, |inst| {
            let Some(vrs) = slice(vr, nvr) else {
                return null_argument(inst, call, "valueReferences");
            };
            let Some(out) = slice_mut(values, n_values) else {
                return null_argument(inst, call, "values");
            };
            if n_values != nvr {
                return refuse(
                    inst,
                    call,
                    &format!("nValues = {n_values} for {nvr} scalar variables"),
                );
            }
            let mut flat = Vec::with_capacity(nvr);
            let status = inst.get_scalars(call, Kind::UInt64, vrs, &mut flat);
            if status == OK {
                for (o, v) in out.iter_mut().zip(flat) {
                    *o = v as fmi3UInt64;
                }
            }
            status
        })
    }
}

/// # Safety
/// FMI 3.0 contract: `valueReferences` of `nValueReferences`, `values` of `nValues`.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetUInt64(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3UInt64,
    n_values: usize,
) -> fmi3Status {
    let call = "fmi3SetUInt64";
    unsafe {
        with(instance, |inst| {
            let Some(vrs) = slice(vr, nvr) else {
                return null_argument(inst, call, "valueReferences");
            };
            let Some(vals) = slice(values, n_values) else {
                return null_argument(inst, call, "values");
            };
            if n_values != nvr {
                return refuse(
                    inst,
                    call,
                    &format!("nValues = {n_values} for {nvr} scalar variables"),
                );
            }
            let vals: Vec<f64> = vals.iter().map(|v| *v as f64).collect();
            inst.set(call, Kind::UInt64, vrs, &vals)
        })
    }
}

absent_type!(fmi3GetFloat32, "Float32", _v: *mut fmi3Float32, _n: usize);
absent_type!(fmi3SetFloat32, "Float32", _v: *const fmi3Float32, _n: usize);
absent_type!(fmi3GetInt8, "Int8", _v: *mut fmi3Int8, _n: usize);
absent_type!(fmi3SetInt8, "Int8", _v: *const fmi3Int8, _n: usize);
absent_type!(fmi3GetUInt8, "UInt8", _v: *mut fmi3UInt8, _n: usize);
absent_type!(fmi3SetUInt8, "UInt8", _v: *const fmi3UInt8, _n: usize);
absent_type!(fmi3GetInt16, "Int16", _v: *mut fmi3Int16, _n: usize);
absent_type!(fmi3SetInt16, "Int16", _v: *const fmi3Int16, _n: usize);
absent_type!(fmi3GetUInt16, "UInt16", _v: *mut fmi3UInt16, _n: usize);
absent_type!(fmi3SetUInt16, "UInt16", _v: *const fmi3UInt16, _n: usize);
absent_type!(fmi3GetUInt32, "UInt32", _v: *mut fmi3UInt32, _n: usize);
absent_type!(fmi3SetUInt32, "UInt32", _v: *const fmi3UInt32, _n: usize);
absent_type!(fmi3GetInt64, "Int64", _v: *mut fmi3Int64, _n: usize);
absent_type!(fmi3SetInt64, "Int64", _v: *const fmi3Int64, _n: usize);
absent_type!(fmi3GetString, "String", _v: *mut fmi3String, _n: usize);
absent_type!(fmi3SetString, "String", _v: *const fmi3String, _n: usize);
absent_type!(fmi3GetBinary, "Binary", _s: *mut usize, _v: *mut fmi3Binary, _n: usize);
absent_type!(fmi3SetBinary, "Binary", _s: *const usize, _v: *const fmi3Binary, _n: usize);
absent_type!(fmi3GetClock, "Clock", _v: *mut fmi3Clock);
absent_type!(fmi3SetClock, "Clock", _v: *const fmi3Clock);

/// # Safety
/// FMI 3.0 contract: `state` points to a state slot (null or a state of this instance).
#[no_mangle]
pub unsafe extern "C" fn fmi3GetFMUState(
    instance: fmi3Instance,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    unsafe {
        with(instance, |inst| {
            super::get_fmu_state(inst, "fmi3GetFMUState", state)
        })
    }
}

/// # Safety
/// FMI 3.0 contract: `state` from fmi3GetFMUState / fmi3DeserializeFMUState.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetFMUState(
    instance: fmi3Instance,
    state: fmi3FMUState,
) -> fmi3Status {
    unsafe {
        with(instance, |inst| {
            super::set_fmu_state(inst, "fmi3SetFMUState", state)
        })
    }
}

/// # Safety
/// FMI 3.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi3FreeFMUState(
    instance: fmi3Instance,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    unsafe {
        with(instance, |inst| {
            super::free_fmu_state(inst, "fmi3FreeFMUState", state)
        })
    }
}

/// # Safety
/// FMI 3.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    instance: fmi3Instance,
    state: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    unsafe {
        with(instance, |inst| {
            super::serialized_size(inst, "fmi3SerializedFMUStateSize", state, size)
        })
    }
}

/// # Safety
/// FMI 3.0 contract: `serializedState` holds `size` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: fmi3Instance,
    state: fmi3FMUState,
    bytes: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    unsafe {
        with(instance, |inst| {
            super::serialize_state(inst, "fmi3SerializeFMUState", state, bytes, size)
        })
    }
}

/// # Safety
/// FMI 3.0 contract: `serializedState` holds `size` readable bytes.
#[no_mangle]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: fmi3Instance,
    bytes: *const fmi3Byte,
    size: usize,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    unsafe {
        with(instance, |inst| {
            super::deserialize_state(inst, "fmi3DeserializeFMUState", bytes, size, state)
        })
    }
}

/// # Safety
/// FMI 3.0 contract: the four out-arguments point to writable values. The step is made
/// as in FMI 2.0 (inputs held over it); it never returns early, needs no event handling
/// and never asks to terminate; `lastSuccessfulTime` is the FMU's time after the call
/// (the step's start when it was discarded).
#[no_mangle]
pub unsafe extern "C" fn fmi3DoStep(
    instance: fmi3Instance,
    current_communication_point: fmi3Float64,
    communication_step_size: fmi3Float64,
    _no_set_fmu_state_prior_to_current_point: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    unsafe {
        with(instance, |inst| {
            let call = "fmi3DoStep";
            if event_handling_needed.is_null()
                || terminate_simulation.is_null()
                || early_return.is_null()
                || last_successful_time.is_null()
            {
                return null_argument(
                    inst,
                    call,
                    "eventHandlingNeeded, terminateSimulation, earlyReturn or lastSuccessfulTime",
                );
            }
            let s = inst.do_step(current_communication_point, communication_step_size);
            *event_handling_needed = false;
            *terminate_simulation = false;
            *early_return = false;
            *last_successful_time = inst.last_successful_time();
            s
        })
    }
}

/// Whether the instance is in a phase from which FMI 3.0's Step Mode is reached.
fn stepping(inst: &Instance) -> bool {
    matches!(inst.phase, Phase::StepComplete | Phase::StepFailed)
}

/// # Safety
/// FMI 3.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterStepMode(instance: fmi3Instance) -> fmi3Status {
    unsafe {
        with(instance, |inst| {
            let why = if stepping(inst) {
                "already in Step Mode: this FMU has no Event Mode (hasEventMode = false)"
            } else {
                "this FMU has no Event Mode (hasEventMode = false): fmi3ExitInitializationMode enters Step Mode"
            };
            refuse(inst, "fmi3EnterStepMode", why)
        })
    }
}

unsupported!(
    fmi3EnterEventMode,
    "this FMU has no events (hasEventMode = false)"
);
unsupported!(
    fmi3GetNumberOfVariableDependencies,
    "providesPerElementDependencies = false: the dependencies are in modelDescription.xml",
    _vr: fmi3ValueReference,
    _n: *mut usize
);
unsupported!(
    fmi3GetVariableDependencies,
    "providesPerElementDependencies = false: the dependencies are in modelDescription.xml",
    _dependent: fmi3ValueReference,
    _element_of_dependent: *mut usize,
    _independents: *mut fmi3ValueReference,
    _element_of_independents: *mut usize,
    _kinds: *mut fmi3DependencyKind,
    _n: usize
);
unsupported!(
    fmi3GetDirectionalDerivative,
    "not provided (providesDirectionalDerivatives = false)",
    _unknowns: *const fmi3ValueReference,
    _n_unknowns: usize,
    _knowns: *const fmi3ValueReference,
    _n_knowns: usize,
    _seed: *const fmi3Float64,
    _n_seed: usize,
    _sensitivity: *mut fmi3Float64,
    _n_sensitivity: usize
);
unsupported!(
    fmi3GetAdjointDerivative,
    "not provided (providesAdjointDerivatives = false)",
    _unknowns: *const fmi3ValueReference,
    _n_unknowns: usize,
    _knowns: *const fmi3ValueReference,
    _n_knowns: usize,
    _seed: *const fmi3Float64,
    _n_seed: usize,
    _sensitivity: *mut fmi3Float64,
    _n_sensitivity: usize
);
unsupported!(
    fmi3GetOutputDerivatives,
    "not provided (maxOutputDerivativeOrder = 0)",
    _vr: *const fmi3ValueReference,
    _nvr: usize,
    _orders: *const fmi3Int32,
    _values: *mut fmi3Float64,
    _n_values: usize
);
unsupported!(fmi3GetIntervalDecimal, "this FMU has no clocks", _vr: *const fmi3ValueReference, _nvr: usize, _intervals: *mut fmi3Float64, _qualifiers: *mut fmi3IntervalQualifier);
unsupported!(fmi3GetIntervalFraction, "this FMU has no clocks", _vr: *const fmi3ValueReference, _nvr: usize, _counters: *mut fmi3UInt64, _resolutions: *mut fmi3UInt64, _qualifiers: *mut fmi3IntervalQualifier);
unsupported!(fmi3GetShiftDecimal, "this FMU has no clocks", _vr: *const fmi3ValueReference, _nvr: usize, _shifts: *mut fmi3Float64);
unsupported!(fmi3GetShiftFraction, "this FMU has no clocks", _vr: *const fmi3ValueReference, _nvr: usize, _counters: *mut fmi3UInt64, _resolutions: *mut fmi3UInt64);
unsupported!(fmi3SetIntervalDecimal, "this FMU has no clocks", _vr: *const fmi3ValueReference, _nvr: usize, _intervals: *const fmi3Float64);
unsupported!(fmi3SetIntervalFraction, "this FMU has no clocks", _vr: *const fmi3ValueReference, _nvr: usize, _counters: *const fmi3UInt64, _resolutions: *const fmi3UInt64);
unsupported!(fmi3SetShiftDecimal, "this FMU has no clocks", _vr: *const fmi3ValueReference, _nvr: usize, _shifts: *const fmi3Float64);
unsupported!(fmi3SetShiftFraction, "this FMU has no clocks", _vr: *const fmi3ValueReference, _nvr: usize, _counters: *const fmi3UInt64, _resolutions: *const fmi3UInt64);
unsupported!(
    fmi3EvaluateDiscreteStates,
    "this FMU has no discrete states (providesEvaluateDiscreteStates = false)"
);
unsupported!(
    fmi3UpdateDiscreteStates,
    "this FMU has no events or discrete states (hasEventMode = false)",
    _need_update: *mut fmi3Boolean,
    _terminate: *mut fmi3Boolean,
    _nominals_changed: *mut fmi3Boolean,
    _values_changed: *mut fmi3Boolean,
    _next_event_time_defined: *mut fmi3Boolean,
    _next_event_time: *mut fmi3Float64
);
unsupported!(
    fmi3EnterContinuousTimeMode,
    "Model Exchange is not supported (Co-Simulation only)"
);
unsupported!(fmi3CompletedIntegratorStep, "Model Exchange is not supported (Co-Simulation only)", _no_set: fmi3Boolean, _enter_event_mode: *mut fmi3Boolean, _terminate: *mut fmi3Boolean);
unsupported!(fmi3SetTime, "Model Exchange is not supported (Co-Simulation only)", _time: fmi3Float64);
unsupported!(fmi3SetContinuousStates, "Model Exchange is not supported (Co-Simulation only)", _x: *const fmi3Float64, _n: usize);
unsupported!(fmi3GetContinuousStateDerivatives, "Model Exchange is not supported (Co-Simulation only)", _dx: *mut fmi3Float64, _n: usize);
unsupported!(fmi3GetEventIndicators, "Model Exchange is not supported (Co-Simulation only)", _z: *mut fmi3Float64, _n: usize);
unsupported!(fmi3GetContinuousStates, "Model Exchange is not supported (Co-Simulation only)", _x: *mut fmi3Float64, _n: usize);
unsupported!(fmi3GetNominalsOfContinuousStates, "Model Exchange is not supported (Co-Simulation only)", _nominals: *mut fmi3Float64, _n: usize);
unsupported!(fmi3GetNumberOfEventIndicators, "Model Exchange is not supported (Co-Simulation only)", _n: *mut usize);
unsupported!(fmi3GetNumberOfContinuousStates, "Model Exchange is not supported (Co-Simulation only)", _n: *mut usize);
unsupported!(fmi3ActivateModelPartition, "Scheduled Execution is not supported (Co-Simulation only)", _clock: fmi3ValueReference, _time: fmi3Float64);
