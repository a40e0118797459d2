//! The FMI 2.0 Co-Simulation C API (fmi2Functions.h). Every entry point checks its
//! pointers, runs inside `catch_unwind` (no panic crosses the C ABI) and delegates to
//! the safe [`Instance`].

use super::instance::{allowed, Instance};
use super::logger::{Logger, Sink};
use super::model::Kind;
use super::status::{Api, Status, DISCARD, ERROR, OK};
use super::{c_str, guarded, null_argument, resources, slice, slice_mut};
use fmi_sys::fmi2::*;
use std::ffi::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};

// Signature checks against the official header types.
const _: () = {
    let _: fmi2InstantiateTYPE = Some(fmi2Instantiate);
    let _: fmi2FreeInstanceTYPE = Some(fmi2FreeInstance);
    let _: fmi2SetupExperimentTYPE = Some(fmi2SetupExperiment);
    let _: fmi2DoStepTYPE = Some(fmi2DoStep);
    let _: fmi2GetRealTYPE = Some(fmi2GetReal);
    let _: fmi2SetRealTYPE = Some(fmi2SetReal);
    let _: fmi2GetIntegerTYPE = Some(fmi2GetInteger);
    let _: fmi2SetIntegerTYPE = Some(fmi2SetInteger);
    let _: fmi2GetBooleanTYPE = Some(fmi2GetBoolean);
    let _: fmi2SetBooleanTYPE = Some(fmi2SetBoolean);
    let _: fmi2GetStringTYPE = Some(fmi2GetString);
    let _: fmi2SetStringTYPE = Some(fmi2SetString);
    let _: fmi2GetFMUstateTYPE = Some(fmi2GetFMUstate);
    let _: fmi2SetFMUstateTYPE = Some(fmi2SetFMUstate);
    let _: fmi2FreeFMUstateTYPE = Some(fmi2FreeFMUstate);
    let _: fmi2SerializedFMUstateSizeTYPE = Some(fmi2SerializedFMUstateSize);
    let _: fmi2SerializeFMUstateTYPE = Some(fmi2SerializeFMUstate);
    let _: fmi2DeSerializeFMUstateTYPE = Some(fmi2DeSerializeFMUstate);
    let _: fmi2GetDirectionalDerivativeTYPE = Some(fmi2GetDirectionalDerivative);
    let _: fmi2SetRealInputDerivativesTYPE = Some(fmi2SetRealInputDerivatives);
    let _: fmi2GetRealOutputDerivativesTYPE = Some(fmi2GetRealOutputDerivatives);
    let _: fmi2CancelStepTYPE = Some(fmi2CancelStep);
    let _: fmi2GetStatusTYPE = Some(fmi2GetStatus);
    let _: fmi2GetRealStatusTYPE = Some(fmi2GetRealStatus);
    let _: fmi2GetIntegerStatusTYPE = Some(fmi2GetIntegerStatus);
    let _: fmi2GetBooleanStatusTYPE = Some(fmi2GetBooleanStatus);
    let _: fmi2GetStringStatusTYPE = Some(fmi2GetStringStatus);
    let _: fmi2SetDebugLoggingTYPE = Some(fmi2SetDebugLogging);
    let _: fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);
    let _: fmi2GetVersionTYPE = Some(fmi2GetVersion);
    let _: fmi2EnterInitializationModeTYPE = Some(fmi2EnterInitializationMode);
    let _: fmi2ExitInitializationModeTYPE = Some(fmi2ExitInitializationMode);
    let _: fmi2TerminateTYPE = Some(fmi2Terminate);
    let _: fmi2ResetTYPE = Some(fmi2Reset);
};

/// Run `f` on the instance behind `c` (see [`guarded`]), as an fmi2Status.
unsafe fn with(c: fmi2Component, f: impl FnOnce(&mut Instance) -> Status) -> fmi2Status {
    unsafe { guarded(c, f) }.fmi2()
}

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// # Safety
/// FMI 2.0 contract: valid strings and callback struct, or null (refused).
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    fmu_resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let made = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: FMI contract for the pointers (null checked).
        let callbacks = unsafe { functions.as_ref() };
        let name = unsafe { c_str(instance_name) };
        let (logger, env) = callbacks.map_or((None, std::ptr::null_mut()), |f| {
            (f.logger, f.componentEnvironment)
        });
        let log = Logger::new(
            Sink::Fmi2(logger, env),
            name.unwrap_or("?"),
            logging_on != 0,
        );
        let refuse = |why: String| {
            log.error(&format!("fmi2Instantiate: {why}"));
            std::ptr::null_mut()
        };
        if callbacks.is_none() {
            return refuse("`functions` is a null pointer".into());
        }
        let Some(name) = name else {
            return refuse("`instanceName` is null or not UTF-8".into());
        };
        if name.is_empty() {
            return refuse("`instanceName` is empty".into());
        }
        if fmu_type != fmi2Type_fmi2CoSimulation {
            let requested = if fmu_type == fmi2Type_fmi2ModelExchange {
                "fmi2ModelExchange".to_string()
            } else {
                format!("{fmu_type} (not an fmi2Type)")
            };
            return refuse(format!(
                "fmuType {requested} requested: this FMU supports Co-Simulation only"
            ));
        }
        let resources = unsafe { c_str(fmu_resource_location) }.and_then(resources::from_uri);
        let model = match super::choose_model(Api::Fmi2, unsafe { c_str(fmu_guid) }, resources) {
            Ok(m) => m,
            Err(why) => return refuse(why),
        };
        let inst = Box::new(Instance::new(log, Api::Fmi2, model));
        inst.log.event("instantiated");
        Box::into_raw(inst) as fmi2Component
    }));
    made.unwrap_or(std::ptr::null_mut())
}

/// # Safety
/// `c` is null or an instance from fmi2Instantiate, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: c came from Box::into_raw in fmi2Instantiate.
        drop(unsafe { Box::from_raw(c as *mut Instance) });
    }));
}

/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    unsafe {
        with(c, |inst| {
            super::set_debug_logging(inst, "fmi2SetDebugLogging", logging_on != 0, n, categories)
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    unsafe {
        with(c, |inst| {
            inst.setup_experiment(
                (tolerance_defined != 0).then_some(tolerance),
                start_time,
                (stop_time_defined != 0).then_some(stop_time),
            )
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    unsafe { with(c, Instance::enter_initialization) }
}

/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    unsafe { with(c, Instance::exit_initialization) }
}

/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    unsafe { with(c, Instance::terminate) }
}

/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    unsafe { with(c, Instance::reset) }
}

/// Shared body of the typed getters: values are read as f64 and converted by `put`.
unsafe fn get_values<T>(
    c: fmi2Component,
    call: &str,
    kind: Kind,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    put: fn(f64) -> T,
) -> fmi2Status {
    unsafe {
        with(c, |inst| {
            let Some(vrs) = slice(vr, nvr) else {
                return null_argument(inst, call, "vr");
            };
            let Some(out) = slice_mut(value, nvr) else {
                return null_argument(inst, call, "value");
            };
            let mut tmp = Vec::with_capacity(nvr);
            let status = inst.get_scalars(call, kind, vrs, &mut tmp);
            if status == OK {
                for (o, t) in out.iter_mut().zip(tmp) {
                    *o = put(t);
                }
            }
            status
        })
    }
}

/// Shared body of the typed setters.
unsafe fn set_values<T: Copy>(
    c: fmi2Component,
    call: &str,
    kind: Kind,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    take: fn(T) -> f64,
) -> fmi2Status {
    unsafe {
        with(c, |inst| {
            let Some(vrs) = slice(vr, nvr) else {
                return null_argument(inst, call, "vr");
            };
            let Some(vals) = slice(value, nvr) else {
                return null_argument(inst, call, "value");
            };
            let vals: Vec<f64> = vals.iter().map(|v| take(*v)).collect();
            inst.set(call, kind, vrs, &vals)
        })
    }
}

/// # Safety
/// FMI 2.0 contract: arrays of `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe { get_values(c, "fmi2GetReal", Kind::Real, vr, nvr, value, |v| v) }
}

/// # Safety
/// FMI 2.0 contract: arrays of `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe {
        get_values(c, "fmi2GetInteger", Kind::Integer, vr, nvr, value, |v| {
            v as fmi2Integer
        })
    }
}

/// # Safety
/// FMI 2.0 contract: arrays of `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        get_values(c, "fmi2GetBoolean", Kind::Boolean, vr, nvr, value, |v| {
            (v != 0.0) as fmi2Boolean
        })
    }
}

/// # Safety
/// FMI 2.0 contract: arrays of `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    unsafe { set_values(c, "fmi2SetReal", Kind::Real, vr, nvr, value, |v| v) }
}

/// # Safety
/// FMI 2.0 contract: arrays of `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    unsafe {
        set_values(c, "fmi2SetInteger", Kind::Integer, vr, nvr, value, |v| {
            v as f64
        })
    }
}

/// # Safety
/// FMI 2.0 contract: arrays of `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    unsafe {
        set_values(c, "fmi2SetBoolean", Kind::Boolean, vr, nvr, value, |v| {
            (v != 0) as u8 as f64
        })
    }
}

/// # Safety
/// FMI 2.0 contract: arrays of `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    unsafe {
        with(c, |inst| {
            let Some(vrs) = slice(vr, nvr) else {
                return null_argument(inst, "fmi2GetString", "vr");
            };
            if value.is_null() && nvr > 0 {
                return null_argument(inst, "fmi2GetString", "value");
            }
            inst.strings("fmi2GetString", vrs)
        })
    }
}

/// # Safety
/// FMI 2.0 contract: arrays of `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    unsafe {
        with(c, |inst| {
            let Some(vrs) = slice(vr, nvr) else {
                return null_argument(inst, "fmi2SetString", "vr");
            };
            if value.is_null() && nvr > 0 {
                return null_argument(inst, "fmi2SetString", "value");
            }
            inst.strings("fmi2SetString", vrs)
        })
    }
}

/// # Safety
/// FMI 2.0 contract: `state` points to a state slot (null or a state of this instance).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    unsafe {
        with(c, |inst| {
            super::get_fmu_state(inst, "fmi2GetFMUstate", state)
        })
    }
}

/// # Safety
/// FMI 2.0 contract: `state` from fmi2GetFMUstate / fmi2DeSerializeFMUstate.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    unsafe {
        with(c, |inst| {
            super::set_fmu_state(inst, "fmi2SetFMUstate", state)
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        with(c, |inst| {
            super::free_fmu_state(inst, "fmi2FreeFMUstate", state)
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    unsafe {
        with(c, |inst| {
            super::serialized_size(inst, "fmi2SerializedFMUstateSize", state, size)
        })
    }
}

/// # Safety
/// FMI 2.0 contract: `bytes` holds `size` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    unsafe {
        with(c, |inst| {
            super::serialize_state(inst, "fmi2SerializeFMUstate", state, bytes as *mut u8, size)
        })
    }
}

/// # Safety
/// FMI 2.0 contract: `bytes` holds `size` readable bytes.
#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        with(c, |inst| {
            super::deserialize_state(
                inst,
                "fmi2DeSerializeFMUstate",
                bytes as *const u8,
                size,
                state,
            )
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _unknown: *const fmi2ValueReference,
    _n_unknown: usize,
    _known: *const fmi2ValueReference,
    _n_known: usize,
    _dv_known: *const fmi2Real,
    _dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        with(c, |inst| {
            inst.log.error("fmi2GetDirectionalDerivative: not provided (providesDirectionalDerivative = false)");
            ERROR
        })
    }
}

/// # Safety
/// FMI 2.0 contract: arrays of `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    unsafe {
        with(c, |inst| {
            let call = "fmi2SetRealInputDerivatives";
            let Some(vrs) = slice(vr, nvr) else {
                return null_argument(inst, call, "vr");
            };
            let Some(orders) = slice(order, nvr) else {
                return null_argument(inst, call, "order");
            };
            let Some(values) = slice(value, nvr) else {
                return null_argument(inst, call, "value");
            };
            inst.set_input_derivatives(vrs, orders, values)
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        with(c, |inst| {
            inst.log
                .error("fmi2GetRealOutputDerivatives: not provided (maxOutputDerivativeOrder = 0)");
            ERROR
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    _no_set_fmu_state_prior: fmi2Boolean,
) -> fmi2Status {
    unsafe {
        with(c, |inst| {
            inst.do_step(current_communication_point, communication_step_size)
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    unsafe {
        with(c, |inst| {
            inst.log.error(
                "fmi2CancelStep: no step is in progress (fmi2DoStep is synchronous and never returns fmi2Pending)",
            );
            ERROR
        })
    }
}

/// Shared body of the status getters.
unsafe fn status<T>(
    c: fmi2Component,
    call: &str,
    value: *mut T,
    get: impl FnOnce(&Instance) -> Option<T>,
) -> fmi2Status {
    unsafe {
        with(c, |inst| {
            if let Err(s) = inst.check(call, allowed::STATUS) {
                return s;
            }
            if value.is_null() {
                return null_argument(inst, call, "value");
            }
            match get(inst) {
                Some(v) => {
                    *value = v;
                    OK
                }
                None => {
                    inst.log.discard(&format!(
                        "{call}: this status kind is not available (fmi2DoStep is synchronous)"
                    ));
                    DISCARD
                }
            }
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    _kind: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    unsafe { status(c, "fmi2GetStatus", value, |_| None) }
}

/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        status(c, "fmi2GetRealStatus", value, |inst| {
            (kind == fmi2StatusKind_fmi2LastSuccessfulTime).then(|| inst.last_successful_time())
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    _kind: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe { status(c, "fmi2GetIntegerStatus", value, |_| None) }
}

/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        status(c, "fmi2GetBooleanStatus", value, |_| {
            // the FMU never asks the master to stop
            (kind == fmi2StatusKind_fmi2Terminated).then_some(fmi2False as fmi2Boolean)
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    _kind: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    unsafe { status(c, "fmi2GetStringStatus", value, |_| None) }
}
