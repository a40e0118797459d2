//! One FMU instance driven through the exported fmi3 functions, called in-process from
//! the rlib as a C master calls them, with a logger that captures the messages. The
//! methods mirror [`super::fmu::Fmu`]'s (fmi3Status has the same values as fmi2Status).
#![allow(dead_code)]

use super::fmu::{real_outputs, vr, Log, Message, OK};
use fmi_sys::fmi3::*;
use self_regulated_vessel::fmi as f;
use self_regulated_vessel::models::vessel::instantiation_token;
use std::ffi::{c_void, CStr, CString};

/// The logger callback (FMI 3.0's is not variadic: captured on every platform).
pub unsafe extern "C" fn logger3(
    env: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
) {
    let s = |p: fmi3String| {
        if p.is_null() {
            String::from("<null>")
        } else {
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    let log = unsafe { &*(env as *const Log) };
    log.0.lock().unwrap().push(Message {
        status,
        category: s(category),
        text: s(message),
    });
}

/// One FMI 3.0 Co-Simulation instance.
pub struct Fmu3 {
    pub c: fmi3Instance,
    log: Box<Log>,
    _name: CString,
}

impl Fmu3 {
    pub fn new(name: &str, logging_on: bool) -> Fmu3 {
        Self::try_new(name, logging_on, instantiation_token())
            .expect("fmi3InstantiateCoSimulation returned an instance")
    }

    pub fn try_new(name: &str, logging_on: bool, token: &str) -> Option<Fmu3> {
        let log = Box::<Log>::default();
        let cname = CString::new(name).unwrap();
        let t = CString::new(token).unwrap();
        let c = unsafe {
            f::fmi3InstantiateCoSimulation(
                cname.as_ptr(),
                t.as_ptr(),
                c"file:///nonexistent".as_ptr(),
                false,
                logging_on,
                false,
                false,
                std::ptr::null(),
                0,
                &*log as *const Log as *mut c_void,
                Some(logger3),
                None,
            )
        };
        (!c.is_null()).then_some(Fmu3 {
            c,
            log,
            _name: cname,
        })
    }

    pub fn messages(&self) -> Vec<Message> {
        self.log.0.lock().unwrap().clone()
    }

    pub fn take_messages(&self) -> Vec<Message> {
        std::mem::take(&mut *self.log.0.lock().unwrap())
    }

    /// The last message must exist, contain every one of `needles` and have `status`.
    pub fn expect_logged(&self, status: fmi3Status, needles: &[&str]) {
        let msgs = self.take_messages();
        let last = msgs
            .last()
            .unwrap_or_else(|| panic!("no message logged (expected {needles:?})"));
        assert_eq!(last.status, status, "{last:?}");
        for n in needles {
            assert!(last.text.contains(n), "`{n}` not in {:?}", last.text);
        }
    }

    /// fmi3EnterInitializationMode with an optional tolerance and stop time.
    pub fn enter_with(&self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> fmi3Status {
        unsafe {
            f::fmi3EnterInitializationMode(
                self.c,
                tolerance.is_some(),
                tolerance.unwrap_or(0.0),
                start,
                stop.is_some(),
                stop.unwrap_or(0.0),
            )
        }
    }

    pub fn enter(&self) -> fmi3Status {
        self.enter_with(None, 0.0, None)
    }

    pub fn exit(&self) -> fmi3Status {
        unsafe { f::fmi3ExitInitializationMode(self.c) }
    }

    pub fn init(&self) {
        assert_eq!(self.enter(), OK);
        assert_eq!(self.exit(), OK);
    }

    pub fn set_float64(&self, vrs: &[u32], values: &[f64]) -> fmi3Status {
        unsafe {
            f::fmi3SetFloat64(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        }
    }

    pub fn set(&self, name: &str, value: f64) -> fmi3Status {
        self.set_float64(&[vr(name)], &[value])
    }

    pub fn set_int32(&self, name: &str, value: i32) -> fmi3Status {
        unsafe { f::fmi3SetInt32(self.c, &vr(name), 1, &value, 1) }
    }

    pub fn set_boolean(&self, name: &str, value: bool) -> fmi3Status {
        unsafe { f::fmi3SetBoolean(self.c, &vr(name), 1, &value, 1) }
    }

    /// fmi3GetFloat64 of `vrs` into `n_values` values.
    pub fn get_float64(&self, vrs: &[u32], n_values: usize) -> (fmi3Status, Vec<f64>) {
        let mut v = vec![f64::NAN; n_values];
        let s =
            unsafe { f::fmi3GetFloat64(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), n_values) };
        (s, v)
    }

    pub fn get(&self, name: &str) -> f64 {
        let (s, v) = self.get_float64(&[vr(name)], 1);
        assert_eq!(s, OK, "get {name}");
        v[0]
    }

    pub fn outputs(&self) -> Vec<f64> {
        let vrs = real_outputs();
        let (s, v) = self.get_float64(&vrs, vrs.len());
        assert_eq!(s, OK, "get outputs");
        v
    }

    pub fn n_nodes(&self) -> u64 {
        let vr = self_regulated_vessel::variables::fmi3::n_nodes_vr();
        let mut n = 0;
        assert_eq!(unsafe { f::fmi3GetUInt64(self.c, &vr, 1, &mut n, 1) }, OK);
        n
    }

    pub fn set_n_nodes(&self, n: u64) -> fmi3Status {
        let vr = self_regulated_vessel::variables::fmi3::n_nodes_vr();
        unsafe { f::fmi3SetUInt64(self.c, &vr, 1, &n, 1) }
    }

    /// The node array `i` of [`self_regulated_vessel::variables::fmi3::NODE_ARRAYS`].
    pub fn array(&self, i: usize) -> Vec<f64> {
        let vr = self_regulated_vessel::variables::fmi3::array_vr(i);
        let (s, v) = self.get_float64(&[vr], self.n_nodes() as usize);
        assert_eq!(s, OK, "get array {i}");
        v
    }

    /// fmi3DoStep; returns the status and lastSuccessfulTime, and checks the flags.
    pub fn step(&self, t: f64, h: f64) -> (fmi3Status, f64) {
        let (mut event, mut terminate, mut early, mut last) = (true, true, true, f64::NAN);
        let s = unsafe {
            f::fmi3DoStep(
                self.c,
                t,
                h,
                true,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        };
        assert!(!event && !terminate && !early, "fmi3DoStep flags");
        (s, last)
    }

    pub fn do_step(&self, t: f64, h: f64) -> fmi3Status {
        self.step(t, h).0
    }

    pub fn get_state(&self) -> fmi3FMUState {
        let mut s: fmi3FMUState = std::ptr::null_mut();
        assert_eq!(unsafe { f::fmi3GetFMUState(self.c, &mut s) }, OK);
        s
    }

    pub fn set_state(&self, s: fmi3FMUState) -> fmi3Status {
        unsafe { f::fmi3SetFMUState(self.c, s) }
    }

    pub fn free_state(&self, mut s: fmi3FMUState) {
        assert_eq!(unsafe { f::fmi3FreeFMUState(self.c, &mut s) }, OK);
        assert!(s.is_null());
    }

    pub fn serialize(&self, s: fmi3FMUState) -> Vec<u8> {
        let mut n = 0usize;
        assert_eq!(
            unsafe { f::fmi3SerializedFMUStateSize(self.c, s, &mut n) },
            OK
        );
        let mut bytes = vec![0u8; n];
        assert_eq!(
            unsafe { f::fmi3SerializeFMUState(self.c, s, bytes.as_mut_ptr(), n) },
            OK
        );
        bytes
    }

    pub fn deserialize(&self, bytes: &[u8]) -> (fmi3Status, fmi3FMUState) {
        let mut s: fmi3FMUState = std::ptr::null_mut();
        let st = unsafe { f::fmi3DeserializeFMUState(self.c, bytes.as_ptr(), bytes.len(), &mut s) };
        (st, s)
    }

    pub fn terminate(&self) -> fmi3Status {
        unsafe { f::fmi3Terminate(self.c) }
    }

    pub fn reset(&self) -> fmi3Status {
        unsafe { f::fmi3Reset(self.c) }
    }

    pub fn debug_logging(&self, on: bool, categories: &[&str]) -> fmi3Status {
        let owned: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c).unwrap())
            .collect();
        let ptrs: Vec<fmi3String> = owned.iter().map(|c| c.as_ptr()).collect();
        unsafe { f::fmi3SetDebugLogging(self.c, on, ptrs.len(), ptrs.as_ptr()) }
    }
}

impl Drop for Fmu3 {
    fn drop(&mut self) {
        unsafe { f::fmi3FreeInstance(self.c) };
    }
}
