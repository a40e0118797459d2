//! The two C APIs of the FMU, thin layers over the same [`instance::Instance`] (which
//! serves any [`model::Model`]): FMI 2.0
//! Co-Simulation (`fmi2Functions.h`, module `fmi2`) and FMI 3.0 Co-Simulation
//! (`fmi3Functions.h`, module `fmi3`). One binary exports both sets of symbols; which
//! FMU it is in is said by the modelDescription.xml beside it. What the layers share is
//! here and in the submodules: the panic guard, the pointer checks, the state machine,
//! the logger, the FMU state and its serialization, the variable dispatch.

pub mod fmi2;
pub mod fmi3;
pub mod instance;
pub mod logger;
pub mod model;
pub mod resources;
pub mod snapshot;
pub mod status;

pub use fmi2::*;
pub use fmi3::*;

use instance::{Instance, Phase, Snapshot};
use status::{Api, Status, ERROR, FATAL};
use std::ffi::{c_char, c_void, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Run `f` on the instance behind `c`, turning a null instance into an error and a
/// panic into a fatal error (the instance is then unusable, as both standards say).
unsafe fn guarded(c: *mut c_void, f: impl FnOnce(&mut Instance) -> Status) -> Status {
    if c.is_null() {
        return ERROR;
    }
    // SAFETY: a non-null instance is one the layer's Instantiate returned, not yet freed.
    let inst = unsafe { &mut *(c as *mut Instance) };
    match catch_unwind(AssertUnwindSafe(|| f(&mut *inst))) {
        Ok(status) => status,
        Err(p) => {
            let msg = panic_message(p.as_ref());
            let _ = catch_unwind(AssertUnwindSafe(|| {
                inst.phase = Phase::Error;
                inst.log.fatal(&format!("internal error: {msg}"));
            }));
            FATAL
        }
    }
}

/// `n` elements at `p` (an empty slice for n = 0, None for a null pointer otherwise).
unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: the caller passes an array of n elements (FMI contract).
        Some(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: as `slice`.
        Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

unsafe fn c_str<'a>(p: *const c_char) -> Option<&'a str> {
    if p.is_null() {
        None
    } else {
        // SAFETY: FMI strings are NUL-terminated.
        unsafe { CStr::from_ptr(p) }.to_str().ok()
    }
}

/// The model a master asks for by the GUID or instantiationToken `token` of its model
/// description, built from the FMU's `resources` folder; else why not.
fn choose_model(
    api: Api,
    token: Option<&str>,
    resources: Option<std::path::PathBuf>,
) -> Result<Box<dyn model::Model>, String> {
    let what = match api {
        Api::Fmi2 => "GUID",
        Api::Fmi3 => "instantiationToken",
    };
    let Some(token) = token else {
        return Err(format!("{what} is a null pointer"));
    };
    match crate::models::instantiate(api, token, resources.as_deref()) {
        Some(Ok(m)) => Ok(m),
        Some(Err(why)) => Err(format!("the model cannot be built from its resources: {why}")),
        None => Err(format!(
            "{what} \"{token}\" does not match any model of this binary ({}): modelDescription.xml from another build?",
            crate::models::tokens(api)
        )),
    }
}

fn null_argument(inst: &Instance, call: &str, what: &str) -> Status {
    inst.log
        .error(&format!("{call}: `{what}` is a null pointer"));
    ERROR
}

/// The debug-logging switch of both layers: category names checked, then applied.
unsafe fn set_debug_logging(
    inst: &mut Instance,
    call: &str,
    logging_on: bool,
    n: usize,
    categories: *const *const c_char,
) -> Status {
    let Some(ptrs) = (unsafe { slice(categories, n) }) else {
        return null_argument(inst, call, "categories");
    };
    let mut names = Vec::with_capacity(n);
    for (i, p) in ptrs.iter().enumerate() {
        match unsafe { c_str(*p) } {
            Some(s) => names.push(s),
            None => {
                inst.log.error(&format!(
                    "{call}: `categories[{i}]` is a null pointer or not UTF-8"
                ));
                return ERROR;
            }
        }
    }
    // fault injection for the platform tests only (feature `panic-probe`, never in the
    // packed FMU): a panic inside a call, which `guarded` must turn into a fatal error
    #[cfg(feature = "panic-probe")]
    if names.iter().any(|n| *n == "panicProbe") {
        panic!("panic probe: this test build panics on purpose");
    }
    match inst.log.set_debug_logging(logging_on, &names) {
        Ok(()) => status::OK,
        Err(e) => {
            inst.log.error(&format!("{call}: {e}"));
            ERROR
        }
    }
}

/// Get FMU state: a new snapshot in `*state`, or the master's earlier one overwritten.
unsafe fn get_fmu_state(inst: &mut Instance, call: &str, state: *mut *mut c_void) -> Status {
    if let Err(s) = inst.check(call, instance::allowed::FMU_STATE) {
        return s;
    }
    if state.is_null() {
        return null_argument(inst, call, "FMUstate");
    }
    let snap = inst.snapshot();
    unsafe {
        if (*state).is_null() {
            *state = Box::into_raw(Box::new(snap)) as *mut c_void;
        } else {
            *(*state as *mut Snapshot) = snap;
        }
    }
    status::OK
}

unsafe fn set_fmu_state(inst: &mut Instance, call: &str, state: *mut c_void) -> Status {
    if let Err(s) = inst.check(call, instance::allowed::FMU_STATE) {
        return s;
    }
    if state.is_null() {
        return null_argument(inst, call, "FMUstate");
    }
    // SAFETY: a state from this layer's Get/DeserializeFMUstate (FMI contract).
    let snap = unsafe { &*(state as *const Snapshot) };
    match inst.restore(snap) {
        Ok(()) => status::OK,
        Err(e) => {
            inst.log.error(&format!("{call}: {e}"));
            ERROR
        }
    }
}

unsafe fn free_fmu_state(inst: &mut Instance, call: &str, state: *mut *mut c_void) -> Status {
    if state.is_null() {
        return null_argument(inst, call, "FMUstate");
    }
    unsafe {
        if !(*state).is_null() {
            drop(Box::from_raw(*state as *mut Snapshot));
            *state = std::ptr::null_mut();
        }
    }
    status::OK
}

unsafe fn serialized_size(
    inst: &mut Instance,
    call: &str,
    state: *mut c_void,
    size: *mut usize,
) -> Status {
    if state.is_null() || size.is_null() {
        return null_argument(inst, call, "FMUstate or size");
    }
    let snap = unsafe { &*(state as *const Snapshot) };
    match snapshot::serialize(snap, inst.model.as_ref(), inst.token()) {
        Ok(data) => {
            unsafe { *size = data.len() };
            status::OK
        }
        Err(e) => {
            inst.log.error(&format!("{call}: {e}"));
            ERROR
        }
    }
}

unsafe fn serialize_state(
    inst: &mut Instance,
    call: &str,
    state: *mut c_void,
    bytes: *mut u8,
    size: usize,
) -> Status {
    if state.is_null() {
        return null_argument(inst, call, "FMUstate");
    }
    let snap = unsafe { &*(state as *const Snapshot) };
    let data = match snapshot::serialize(snap, inst.model.as_ref(), inst.token()) {
        Ok(d) => d,
        Err(e) => {
            inst.log.error(&format!("{call}: {e}"));
            return ERROR;
        }
    };
    if size < data.len() {
        inst.log.error(&format!(
            "{call}: buffer of {size} bytes is smaller than the {} needed",
            data.len()
        ));
        return ERROR;
    }
    let Some(out) = (unsafe { slice_mut(bytes, data.len()) }) else {
        return null_argument(inst, call, "serializedState");
    };
    out.copy_from_slice(&data);
    status::OK
}

unsafe fn deserialize_state(
    inst: &mut Instance,
    call: &str,
    bytes: *const u8,
    size: usize,
    state: *mut *mut c_void,
) -> Status {
    if state.is_null() {
        return null_argument(inst, call, "FMUstate");
    }
    let Some(data) = (unsafe { slice(bytes, size) }) else {
        return null_argument(inst, call, "serializedState");
    };
    let snap = match snapshot::deserialize(data, inst.model.as_ref(), inst.token()) {
        Ok(s) => s,
        Err(e) => {
            inst.log.error(&format!("{call}: {e}"));
            return ERROR;
        }
    };
    unsafe {
        if (*state).is_null() {
            *state = Box::into_raw(Box::new(snap)) as *mut c_void;
        } else {
            *(*state as *mut Snapshot) = snap;
        }
    }
    status::OK
}
