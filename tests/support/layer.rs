//! What the fuzz drivers of [`super::harness`] need of an FMU instance, for both C
//! layers: [`Fmu`] (fmi2) and [`Fmu3`] (fmi3). The statuses are the same numbers in both.
#![allow(dead_code)]

use super::fmu::{Fmu, OK};
use super::fmu3::Fmu3;
use super::harness::Bytes;
use fmi_sys::fmi2::*;
use self_regulated_vessel::fmi as f;
use self_regulated_vessel::variables::{fmi3 as extras, Kind, TABLE};
use std::ffi::c_void;

pub trait Layer: Sized {
    fn open(name: &str, logging_on: bool) -> Self;
    /// Start and stop time (fmi2SetupExperiment; fmi3EnterInitializationMode).
    fn setup(&self, start: f64, stop: Option<f64>) -> u32;
    /// [`Layer::setup`] with a relative tolerance (error-controlled internal steps).
    fn setup_with(&self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> u32;
    fn enter(&self) -> u32;
    fn exit(&self) -> u32;
    fn init(&self);
    fn reset(&self) -> u32;
    fn terminate(&self) -> u32;
    /// One table variable of `kind`, set from an f64 as the layer's type.
    fn set_scalar(&self, vr: u32, kind: Kind, value: f64) -> u32;
    fn get_reals(&self, vrs: &[u32]) -> (u32, Vec<f64>);
    fn get_int(&self, vr: u32) -> Option<i32>;
    /// The FMU's time where the state allows reading it, else NaN.
    fn time(&self) -> f64;
    fn do_step(&self, t: f64, h: f64) -> u32;
    fn get_state_into(&self, s: &mut *mut c_void) -> u32;
    fn set_state(&self, s: *mut c_void) -> u32;
    /// The serialized bytes of `s` (None when the size is refused), with the status of
    /// the serialization.
    fn serialize_raw(&self, s: *mut c_void) -> Option<(u32, Vec<u8>)>;
    fn deserialize(&self, bytes: &[u8]) -> (u32, *mut c_void);
    fn free_state_raw(&self, s: &mut *mut c_void) -> u32;
    fn set_boolean(&self, name: &str, value: bool) -> u32;
    /// A call only this layer has, chosen and filled from `b` (fmi2: input derivatives;
    /// fmi3: Configuration Mode, n_nodes, the node arrays), with its status.
    fn own_call(&self, b: &mut Bytes) -> (&'static str, u32);
}

impl Layer for Fmu {
    fn open(name: &str, logging_on: bool) -> Self {
        Fmu::new(name, logging_on)
    }
    fn setup(&self, start: f64, stop: Option<f64>) -> u32 {
        Fmu::setup(self, start, stop)
    }
    fn setup_with(&self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> u32 {
        Fmu::setup_with(self, tolerance, start, stop)
    }
    fn enter(&self) -> u32 {
        Fmu::enter(self)
    }
    fn exit(&self) -> u32 {
        Fmu::exit(self)
    }
    fn init(&self) {
        Fmu::init(self)
    }
    fn reset(&self) -> u32 {
        Fmu::reset(self)
    }
    fn terminate(&self) -> u32 {
        Fmu::terminate(self)
    }
    fn set_scalar(&self, vr: u32, kind: Kind, value: f64) -> u32 {
        match kind {
            Kind::Real => unsafe { f::fmi2SetReal(self.c, &vr, 1, &value) },
            Kind::Integer => {
                let i = value.round().clamp(i32::MIN as f64, i32::MAX as f64) as i32;
                unsafe { f::fmi2SetInteger(self.c, &vr, 1, &i) }
            }
            Kind::Boolean => {
                let x = (value != 0.0) as fmi2Boolean;
                unsafe { f::fmi2SetBoolean(self.c, &vr, 1, &x) }
            }
            Kind::UInt64 => unreachable!("FMI 2.0 has no UInt64 variables"),
        }
    }
    fn get_reals(&self, vrs: &[u32]) -> (u32, Vec<f64>) {
        self.get_real(vrs)
    }
    fn get_int(&self, vr: u32) -> Option<i32> {
        let mut v = 0;
        (unsafe { f::fmi2GetInteger(self.c, &vr, 1, &mut v) } == OK).then_some(v)
    }
    fn time(&self) -> f64 {
        let (s, t) = self.last_successful_time();
        if s == OK {
            t
        } else {
            f64::NAN
        }
    }
    fn do_step(&self, t: f64, h: f64) -> u32 {
        Fmu::do_step(self, t, h)
    }
    fn get_state_into(&self, s: &mut *mut c_void) -> u32 {
        unsafe { f::fmi2GetFMUstate(self.c, s) }
    }
    fn set_state(&self, s: *mut c_void) -> u32 {
        Fmu::set_state(self, s)
    }
    fn serialize_raw(&self, s: *mut c_void) -> Option<(u32, Vec<u8>)> {
        let mut n = 0usize;
        if unsafe { f::fmi2SerializedFMUstateSize(self.c, s, &mut n) } != OK {
            return None;
        }
        let mut bytes = vec![0u8; n];
        let st =
            unsafe { f::fmi2SerializeFMUstate(self.c, s, bytes.as_mut_ptr() as *mut fmi2Byte, n) };
        Some((st, bytes))
    }
    fn deserialize(&self, bytes: &[u8]) -> (u32, *mut c_void) {
        Fmu::deserialize(self, bytes)
    }
    fn free_state_raw(&self, s: &mut *mut c_void) -> u32 {
        unsafe { f::fmi2FreeFMUstate(self.c, s) }
    }
    fn set_boolean(&self, name: &str, value: bool) -> u32 {
        Fmu::set_boolean(self, name, value)
    }
    fn own_call(&self, b: &mut Bytes) -> (&'static str, u32) {
        let vr = b.u8() as u32 % TABLE.len() as u32;
        let order = [1, 1, 1, 0, 2, -1][b.u8() as usize % 6];
        let value = b.value_for(&TABLE[vr as usize]) * 1e-3;
        (
            "fmi2SetRealInputDerivatives",
            self.set_derivatives(&[vr], &[order], &[value]),
        )
    }
}

impl Layer for Fmu3 {
    fn open(name: &str, logging_on: bool) -> Self {
        Fmu3::new(name, logging_on)
    }
    fn setup(&self, start: f64, stop: Option<f64>) -> u32 {
        self.enter_with(None, start, stop)
    }
    fn setup_with(&self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> u32 {
        self.enter_with(tolerance, start, stop)
    }
    fn enter(&self) -> u32 {
        Fmu3::enter(self)
    }
    fn exit(&self) -> u32 {
        Fmu3::exit(self)
    }
    fn init(&self) {
        Fmu3::init(self)
    }
    fn reset(&self) -> u32 {
        Fmu3::reset(self)
    }
    fn terminate(&self) -> u32 {
        Fmu3::terminate(self)
    }
    fn set_scalar(&self, vr: u32, kind: Kind, value: f64) -> u32 {
        match kind {
            Kind::Real => unsafe { f::fmi3SetFloat64(self.c, &vr, 1, &value, 1) },
            Kind::Integer => {
                let i = value.round().clamp(i32::MIN as f64, i32::MAX as f64) as i32;
                unsafe { f::fmi3SetInt32(self.c, &vr, 1, &i, 1) }
            }
            Kind::Boolean => {
                let x = value != 0.0;
                unsafe { f::fmi3SetBoolean(self.c, &vr, 1, &x, 1) }
            }
            Kind::UInt64 => {
                let n = value.max(0.0) as u64;
                unsafe { f::fmi3SetUInt64(self.c, &vr, 1, &n, 1) }
            }
        }
    }
    fn get_reals(&self, vrs: &[u32]) -> (u32, Vec<f64>) {
        self.get_float64(vrs, vrs.len())
    }
    fn get_int(&self, vr: u32) -> Option<i32> {
        let mut v = 0;
        (unsafe { f::fmi3GetInt32(self.c, &vr, 1, &mut v, 1) } == OK).then_some(v)
    }
    fn time(&self) -> f64 {
        let (s, t) = self.get_float64(&[extras::time_vr()], 1);
        if s == OK {
            t[0]
        } else {
            f64::NAN
        }
    }
    fn do_step(&self, t: f64, h: f64) -> u32 {
        Fmu3::do_step(self, t, h)
    }
    fn get_state_into(&self, s: &mut *mut c_void) -> u32 {
        unsafe { f::fmi3GetFMUState(self.c, s) }
    }
    fn set_state(&self, s: *mut c_void) -> u32 {
        Fmu3::set_state(self, s)
    }
    fn serialize_raw(&self, s: *mut c_void) -> Option<(u32, Vec<u8>)> {
        let mut n = 0usize;
        if unsafe { f::fmi3SerializedFMUStateSize(self.c, s, &mut n) } != OK {
            return None;
        }
        let mut bytes = vec![0u8; n];
        let st = unsafe { f::fmi3SerializeFMUState(self.c, s, bytes.as_mut_ptr(), n) };
        Some((st, bytes))
    }
    fn deserialize(&self, bytes: &[u8]) -> (u32, *mut c_void) {
        Fmu3::deserialize(self, bytes)
    }
    fn free_state_raw(&self, s: &mut *mut c_void) -> u32 {
        unsafe { f::fmi3FreeFMUState(self.c, s) }
    }
    fn set_boolean(&self, name: &str, value: bool) -> u32 {
        Fmu3::set_boolean(self, name, value)
    }
    fn own_call(&self, b: &mut Bytes) -> (&'static str, u32) {
        match b.u8() % 4 {
            0 => ("fmi3EnterConfigurationMode", unsafe {
                f::fmi3EnterConfigurationMode(self.c)
            }),
            1 => ("fmi3ExitConfigurationMode", unsafe {
                f::fmi3ExitConfigurationMode(self.c)
            }),
            2 => {
                // n_nodes from the bytes: mostly near the default, sometimes anything
                let n = match b.u8() {
                    0..=31 => b.u16() as u64 * 1000,
                    x => 2 + x as u64 / 8,
                };
                ("fmi3SetUInt64", self.set_n_nodes(n))
            }
            _ => {
                // the node arrays, with the right or a wrong number of values
                let vrs: Vec<u32> = (0..extras::NODE_ARRAYS.len())
                    .map(extras::array_vr)
                    .collect();
                let mut n = 0;
                let sn = unsafe { f::fmi3GetUInt64(self.c, &extras::n_nodes_vr(), 1, &mut n, 1) };
                let n_values =
                    if sn == OK { n as usize * vrs.len() } else { 0 } + (b.u8() % 2) as usize;
                let (s, v) = self.get_float64(&vrs, n_values);
                if s == OK {
                    assert!(v.iter().all(|x| x.is_finite()), "node arrays {v:?}");
                }
                ("fmi3GetFloat64(arrays)", s)
            }
        }
    }
}
