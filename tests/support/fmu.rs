//! One FMU instance driven through the exported fmi2 functions, called in-process from
//! the rlib as a C master calls them, with a logger that captures the messages.
#![allow(dead_code)]

use fmi_sys::fmi2::*;
use self_regulated_vessel::fmi as f;
use self_regulated_vessel::models::vessel::guid;
use self_regulated_vessel::variables::{self, Kind, Role};
use std::ffi::{c_char, c_void, CStr, CString};
use std::sync::Mutex;

pub const OK: fmi2Status = fmi2Status_fmi2OK;
pub const WARNING: fmi2Status = fmi2Status_fmi2Warning;
pub const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
pub const ERROR: fmi2Status = fmi2Status_fmi2Error;
pub const FATAL: fmi2Status = fmi2Status_fmi2Fatal;

/// One message received by the logger callback.
#[derive(Debug, Clone)]
pub struct Message {
    pub status: fmi2Status,
    pub category: String,
    pub text: String,
}

/// Messages of one instance (the callback's componentEnvironment).
#[derive(Default)]
pub struct Log(pub Mutex<Vec<Message>>);

/// The logger callback. `fmi2CallbackLogger` is C-variadic; the FMU always calls it as
/// `logger(env, name, status, category, "%s", message)`. On x86-64 System V a variadic
/// call passes those six pointer/integer arguments in the same registers as a
/// non-variadic one, so this six-argument function receives them unchanged.
#[cfg(all(target_arch = "x86_64", unix))]
pub unsafe extern "C" fn logger6(
    env: fmi2ComponentEnvironment,
    _name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    format: fmi2String,
    arg: *const c_char,
) {
    let s = |p: *const c_char| {
        if p.is_null() {
            String::from("<null>")
        } else {
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    let fmt = s(format);
    let text = if fmt == "%s" { s(arg) } else { fmt };
    let log = unsafe { &*(env as *const Log) };
    log.0.lock().unwrap().push(Message {
        status,
        category: s(category),
        text,
    });
}

/// Whether messages can be captured on this platform (see [`logger6`]).
pub const CAPTURE: bool = cfg!(all(target_arch = "x86_64", unix));

pub fn logger_callback() -> fmi2CallbackLogger {
    #[cfg(all(target_arch = "x86_64", unix))]
    {
        type Six = unsafe extern "C" fn(
            fmi2ComponentEnvironment,
            fmi2String,
            fmi2Status,
            fmi2String,
            fmi2String,
            *const c_char,
        );
        let six: Six = logger6;
        // SAFETY: see logger6: the FMU's only call shape matches on this ABI.
        Some(unsafe {
            std::mem::transmute::<
                Six,
                unsafe extern "C" fn(
                    fmi2ComponentEnvironment,
                    fmi2String,
                    fmi2Status,
                    fmi2String,
                    fmi2String,
                    ...
                ),
            >(six)
        })
    }
    #[cfg(not(all(target_arch = "x86_64", unix)))]
    {
        None
    }
}

/// Value reference of `name` (from the table: never hard-coded).
pub fn vr(name: &str) -> u32 {
    variables::by_name(name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .0
}

pub fn names_where(pred: impl Fn(&variables::Variable) -> bool) -> Vec<&'static str> {
    variables::TABLE
        .iter()
        .filter(|v| pred(v))
        .map(|v| v.name)
        .collect()
}

pub fn real_outputs() -> Vec<u32> {
    names_where(|v| matches!(v.role, Role::Output { .. }) && v.kind == Kind::Real)
        .into_iter()
        .map(vr)
        .collect()
}

/// One FMU instance driven through the exported C functions.
pub struct Fmu {
    pub c: fmi2Component,
    log: Box<Log>,
    _functions: Box<fmi2CallbackFunctions>,
    _name: CString,
}

impl Fmu {
    pub fn new(name: &str, logging_on: bool) -> Fmu {
        Self::try_new(name, logging_on).expect("fmi2Instantiate returned an instance")
    }

    pub fn try_new(name: &str, logging_on: bool) -> Option<Fmu> {
        Self::try_of_model(name, logging_on, guid())
    }

    /// An instance of the model whose FMI 2.0 GUID is `token`.
    pub fn try_of_model(name: &str, logging_on: bool, token: &str) -> Option<Fmu> {
        Self::try_with_resources(name, logging_on, token, "file:///nonexistent")
    }

    /// An instance of the model whose FMI 2.0 GUID is `token`, its resources folder at
    /// the URI `resources`.
    pub fn try_with_resources(
        name: &str,
        logging_on: bool,
        token: &str,
        resources: &str,
    ) -> Option<Fmu> {
        let log = Box::<Log>::default();
        let functions = Box::new(fmi2CallbackFunctions {
            logger: logger_callback(),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: &*log as *const Log as *mut c_void,
        });
        let cname = CString::new(name).unwrap();
        let g = CString::new(token).unwrap();
        let uri = CString::new(resources).unwrap();
        let c = unsafe {
            f::fmi2Instantiate(
                cname.as_ptr(),
                fmi2Type_fmi2CoSimulation,
                g.as_ptr(),
                uri.as_ptr(),
                &*functions,
                0,
                logging_on as fmi2Boolean,
            )
        };
        (!c.is_null()).then_some(Fmu {
            c,
            log,
            _functions: functions,
            _name: cname,
        })
    }

    pub fn messages(&self) -> Vec<Message> {
        self.log.0.lock().unwrap().clone()
    }

    pub fn take_messages(&self) -> Vec<Message> {
        std::mem::take(&mut *self.log.0.lock().unwrap())
    }

    /// The last message, which must exist (when messages can be captured), contain every
    /// one of `needles` and have `status`.
    pub fn expect_logged(&self, status: fmi2Status, needles: &[&str]) {
        if !CAPTURE {
            return;
        }
        let msgs = self.take_messages();
        let last = msgs
            .last()
            .unwrap_or_else(|| panic!("no message logged (expected {needles:?})"));
        assert_eq!(last.status, status, "{last:?}");
        for n in needles {
            assert!(last.text.contains(n), "`{n}` not in {:?}", last.text);
        }
    }

    pub fn setup(&self, start: f64, stop: Option<f64>) -> fmi2Status {
        self.setup_with(None, start, stop)
    }

    /// fmi2SetupExperiment with an optional tolerance.
    pub fn setup_with(&self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> fmi2Status {
        unsafe {
            f::fmi2SetupExperiment(
                self.c,
                tolerance.is_some() as fmi2Boolean,
                tolerance.unwrap_or(0.0),
                start,
                stop.is_some() as fmi2Boolean,
                stop.unwrap_or(0.0),
            )
        }
    }

    pub fn enter(&self) -> fmi2Status {
        unsafe { f::fmi2EnterInitializationMode(self.c) }
    }

    pub fn exit(&self) -> fmi2Status {
        unsafe { f::fmi2ExitInitializationMode(self.c) }
    }

    /// setup(0) + enter + exit, all OK.
    pub fn init(&self) {
        assert_eq!(self.setup(0.0, None), OK);
        assert_eq!(self.enter(), OK);
        assert_eq!(self.exit(), OK);
    }

    pub fn set_real(&self, vrs: &[u32], values: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        unsafe { f::fmi2SetReal(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn set(&self, name: &str, value: f64) -> fmi2Status {
        self.set_real(&[vr(name)], &[value])
    }

    pub fn set_integer(&self, name: &str, value: i32) -> fmi2Status {
        unsafe { f::fmi2SetInteger(self.c, &vr(name), 1, &value) }
    }

    pub fn set_boolean(&self, name: &str, value: bool) -> fmi2Status {
        let v = value as fmi2Boolean;
        unsafe { f::fmi2SetBoolean(self.c, &vr(name), 1, &v) }
    }

    /// An Integer by value reference (of any model).
    pub fn set_integer_vr(&self, vr: u32, value: i32) -> fmi2Status {
        unsafe { f::fmi2SetInteger(self.c, &vr, 1, &value) }
    }

    /// A Boolean by value reference (of any model).
    pub fn set_boolean_vr(&self, vr: u32, value: bool) -> fmi2Status {
        let v = value as fmi2Boolean;
        unsafe { f::fmi2SetBoolean(self.c, &vr, 1, &v) }
    }

    pub fn get_real(&self, vrs: &[u32]) -> (fmi2Status, Vec<f64>) {
        let mut v = vec![f64::NAN; vrs.len()];
        let s = unsafe { f::fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) };
        (s, v)
    }

    pub fn get(&self, name: &str) -> f64 {
        let (s, v) = self.get_real(&[vr(name)]);
        assert_eq!(s, OK, "get {name}");
        v[0]
    }

    pub fn outputs(&self) -> Vec<f64> {
        let (s, v) = self.get_real(&real_outputs());
        assert_eq!(s, OK, "get outputs");
        v
    }

    pub fn do_step(&self, t: f64, h: f64) -> fmi2Status {
        unsafe { f::fmi2DoStep(self.c, t, h, 1) }
    }

    pub fn set_derivatives(&self, vrs: &[u32], orders: &[i32], values: &[f64]) -> fmi2Status {
        unsafe {
            f::fmi2SetRealInputDerivatives(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                orders.as_ptr(),
                values.as_ptr(),
            )
        }
    }

    pub fn debug_logging(&self, on: bool, categories: &[&str]) -> fmi2Status {
        let owned: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c).unwrap())
            .collect();
        let ptrs: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        unsafe { f::fmi2SetDebugLogging(self.c, on as fmi2Boolean, ptrs.len(), ptrs.as_ptr()) }
    }

    pub fn last_successful_time(&self) -> (fmi2Status, f64) {
        let mut t = f64::NAN;
        let s =
            unsafe { f::fmi2GetRealStatus(self.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t) };
        (s, t)
    }

    pub fn get_state(&self) -> fmi2FMUstate {
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(unsafe { f::fmi2GetFMUstate(self.c, &mut s) }, OK);
        s
    }

    pub fn set_state(&self, s: fmi2FMUstate) -> fmi2Status {
        unsafe { f::fmi2SetFMUstate(self.c, s) }
    }

    pub fn free_state(&self, mut s: fmi2FMUstate) {
        assert_eq!(unsafe { f::fmi2FreeFMUstate(self.c, &mut s) }, OK);
        assert!(s.is_null());
    }

    pub fn serialize(&self, s: fmi2FMUstate) -> Vec<u8> {
        let mut n = 0usize;
        assert_eq!(
            unsafe { f::fmi2SerializedFMUstateSize(self.c, s, &mut n) },
            OK
        );
        let mut bytes = vec![0u8; n];
        assert_eq!(
            unsafe { f::fmi2SerializeFMUstate(self.c, s, bytes.as_mut_ptr() as *mut fmi2Byte, n) },
            OK
        );
        bytes
    }

    pub fn deserialize(&self, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate) {
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        let st = unsafe {
            f::fmi2DeSerializeFMUstate(
                self.c,
                bytes.as_ptr() as *const fmi2Byte,
                bytes.len(),
                &mut s,
            )
        };
        (st, s)
    }

    pub fn terminate(&self) -> fmi2Status {
        unsafe { f::fmi2Terminate(self.c) }
    }

    pub fn reset(&self) -> fmi2Status {
        unsafe { f::fmi2Reset(self.c) }
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { f::fmi2FreeInstance(self.c) };
    }
}

/// A serialized FMU state around `payload`: magic, version, length, payload, FNV-1a.
pub fn framed(version: u32, payload: &[u8]) -> Vec<u8> {
    let fnv = payload.iter().fold(0xcbf29ce484222325u64, |h, b| {
        (h ^ *b as u64).wrapping_mul(0x100000001b3)
    });
    let mut out = b"SRVFMUST".to_vec();
    out.extend_from_slice(&version.to_le_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(payload);
    out.extend_from_slice(&fnv.to_le_bytes());
    out
}
