//! Fuzz drivers shared by the cargo-fuzz targets (`fuzz/`) and their regression replay
//! (`tests/bounded_work.rs`): a byte string is decoded into FMI calls made through the
//! exported C functions of either layer ([`Layer`]: fmi2 through [`Fmu`], fmi3 through
//! [`Fmu3`]). A driver fails (panics) when a call returns `fmi2Fatal` (an
//! internal panic was caught), when an output of a successful call is not finite, or
//! when a call takes longer than its budget: [`CALL_BUDGET`] for every call,
//! [`INIT_BUDGET`] for the calls that solve the initial steady state, plus
//! [`SUBSTEP_BUDGET`] per internal step for `fmi2DoStep`; each multiplied by the vessel's
//! size relative to the default one ([`size_factor`]).
#![allow(dead_code)]

pub use super::budget::timed;
use super::fmu::{framed, real_outputs, Fmu, DISCARD, ERROR, FATAL, OK, WARNING};
use super::fmu3::Fmu3;
use super::layer::Layer;
use fmi_sys::fmi2::*;
use self_regulated_vessel::params::{Numerics, Params};
use self_regulated_vessel::variables::{self, Kind, Role, TABLE};
use std::ffi::c_void;
use std::time::Duration;

/// Most time any one call may take on a default-size vessel, whatever its arguments.
pub const CALL_BUDGET: Duration = Duration::from_secs(2);
/// Most time of a call that solves the initial steady state (fmi2ExitInitializationMode,
/// an output read in initialization mode): its iteration caps bound it at about 2.7 s of
/// CPU on the project's machine for the default size (docs/model-card.md §6).
pub const INIT_BUDGET: Duration = Duration::from_secs(5);
/// Added to a step's budget per internal step (about 100 times the cost of one).
pub const SUBSTEP_BUDGET: Duration = Duration::from_millis(2);
/// Steps needing more internal steps than this are legitimately long; the drivers skip
/// them (a step over `MAX_SUBSTEPS` is still made: it must be refused at once).
pub const LONGEST_STEP: f64 = 20_000.0;
/// Error-controlled steps longer than this are not made: their internal steps are the
/// controller's (up to 10³ per millisecond behind held inputs, docs/model-card.md §5d),
/// bounded only by the 10⁶ attempts of a call, a minute and more.
pub const LONGEST_CONTROLLED_STEP: f64 = 0.02;
/// Internal steps per millisecond an error-controlled step's budget allows.
pub const CONTROLLED_STEPS_PER_MS: f64 = 2_000.0;

/// Reads the fuzzer's bytes; past the end every read is 0.
pub struct Bytes<'a> {
    data: &'a [u8],
    pos: usize,
}

/// The parameters that set the size of the problem.
pub const SIZES: [&str; 4] = [
    "n_elements",
    "simpson_segments",
    "gauss_points",
    "picard_passes",
];

/// The point at fraction `x` of [lo, hi]: log-spaced where the range spans decades.
fn in_range(lo: f64, hi: f64, x: f64) -> f64 {
    if lo > 0.0 && hi / lo > 100.0 {
        (lo.ln() + x * (hi / lo).ln()).exp()
    } else {
        lo + x * (hi - lo)
    }
}

/// Values that break naive code: zeros, subnormals, extremes, non-finite.
const SPECIAL: [f64; 16] = [
    0.0,
    -0.0,
    5e-324,
    -5e-324,
    f64::MIN_POSITIVE,
    2.0e-308,
    1e-300,
    1e-9,
    1.0,
    -1.0,
    1e300,
    f64::MAX,
    f64::MIN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::NAN,
];

impl<'a> Bytes<'a> {
    pub fn new(data: &'a [u8]) -> Self {
        Bytes { data, pos: 0 }
    }

    pub fn done(&self) -> bool {
        self.pos >= self.data.len()
    }

    pub fn u8(&mut self) -> u8 {
        let b = self.data.get(self.pos).copied().unwrap_or(0);
        self.pos += 1;
        b
    }

    pub fn u16(&mut self) -> u16 {
        u16::from_le_bytes([self.u8(), self.u8()])
    }

    /// The arguments of a setup: (tolerance, start, stop). The start mostly 0, the stop
    /// none, a little later or a raw double; one setup in four with a tolerance of 1e-2
    /// to 1e-8 (error control).
    pub fn experiment(&mut self) -> (Option<f64>, f64, Option<f64>) {
        let start = if self.u8() < 200 { 0.0 } else { self.raw_f64() };
        let stop = match self.u8() % 3 {
            0 => None,
            1 => Some(start + self.u16() as f64 / 100.0),
            _ => Some(self.raw_f64()),
        };
        let tol = self
            .u8()
            .is_multiple_of(4)
            .then(|| 10f64.powi(-(2 + (self.u8() % 7) as i32)));
        (tol, start, stop)
    }

    pub fn raw_f64(&mut self) -> f64 {
        f64::from_bits(u64::from_le_bytes(std::array::from_fn(|_| self.u8())))
    }

    /// A value for variable `v` (SI): a special value, a raw double, a point of its
    /// range (log-spaced where it spans decades), or its start value scaled.
    pub fn value_for(&mut self, v: &variables::Variable) -> f64 {
        let sel = self.u8();
        if SIZES.contains(&v.name) && sel >= 32 {
            // the work is linear in these: up to 4 times the default keeps runs short
            return (v.start().unwrap_or(1.0) * (0.25 + 3.75 * (sel - 32) as f64 / 223.0)).round();
        }
        self.value_of(sel, v.si_range(), v.start())
    }

    /// A value for a variable of SI range `range` and start value `start` (of any model),
    /// chosen as [`Bytes::value_for`] does.
    pub fn value_in(&mut self, range: Option<(f64, f64)>, start: Option<f64>) -> f64 {
        let sel = self.u8();
        self.value_of(sel, range, start)
    }

    fn value_of(&mut self, sel: u8, range: Option<(f64, f64)>, start: Option<f64>) -> f64 {
        match sel {
            0..=31 => SPECIAL[sel as usize % SPECIAL.len()],
            32..=47 => self.raw_f64(),
            48..=191 => match range {
                Some((lo, hi)) => {
                    // a little beyond either end, too
                    let x = -0.02 + 1.04 * self.u16() as f64 / u16::MAX as f64;
                    in_range(lo, hi, x)
                }
                None => self.raw_f64(),
            },
            _ => {
                let start = start.unwrap_or(1.0);
                start * (1.0 + (self.u8() as f64 - 128.0) / 64.0)
            }
        }
    }
}

/// A status an FMU may return; `fmi2Fatal` means a panic was caught inside.
pub fn sane(what: &str, s: fmi2Status) -> fmi2Status {
    assert!(
        [OK, WARNING, DISCARD, ERROR].contains(&s),
        "{what} returned status {s} (fmi2Fatal = {FATAL}: an internal failure)"
    );
    s
}

fn timed_call(what: &str, call: impl FnOnce() -> fmi2Status) -> fmi2Status {
    sane(what, timed(what, CALL_BUDGET, call))
}

/// The work of a call relative to the default vessel: nodes / 11 × quadrature points
/// across the wall / the default's × linearisation passes (at least 1), read from the
/// instance where its state allows.
pub fn size_factor<L: Layer>(fmu: &L) -> f64 {
    let int = |name: &str, default: f64| {
        let vr = variables::by_name(name).unwrap().0;
        fmu.get_int(vr).map_or(default, |v| v as f64)
    };
    let nodes = int("n_elements", 10.0) + 1.0;
    let defaults = Params::default().numerics;
    let numerics = Numerics {
        simpson_segments: int("simpson_segments", defaults.simpson_segments as f64) as u32,
        gauss_points: int("gauss_points", defaults.gauss_points as f64) as u32,
        ..defaults
    };
    let points = numerics.rule().points() as f64 / defaults.rule().points() as f64;
    (nodes / 11.0 * points * int("picard_passes", 1.0)).max(1.0)
}

/// A call that may solve the initial steady state, timed against [`INIT_BUDGET`].
fn timed_init<L: Layer>(fmu: &L, what: &str, call: impl FnOnce() -> fmi2Status) -> fmi2Status {
    let budget = INIT_BUDGET.mul_f64(size_factor(fmu));
    sane(what, timed(what, budget, call))
}

fn vr_of(index: u8) -> u32 {
    index as u32 % TABLE.len() as u32
}

/// Current value of a Real variable, if the instance's state lets it be read.
fn real<L: Layer>(fmu: &L, name: &str) -> Option<f64> {
    let vr = variables::by_name(name)?.0;
    let (s, v) = fmu.get_reals(&[vr]);
    (s == OK).then_some(v[0])
}

/// Every Real output; when the read succeeds, each must be finite.
fn read_outputs<L: Layer>(fmu: &L) {
    let vrs = real_outputs();
    let mut v = Vec::new();
    let s = timed_init(fmu, "Get*(outputs)", || {
        let (s, got) = fmu.get_reals(&vrs);
        v = got;
        s
    });
    if s == OK {
        for (x, vr) in v.iter().zip(&vrs) {
            assert!(x.is_finite(), "output {} = {x}", TABLE[*vr as usize].name);
        }
    }
}

/// A step of `h` from the FMU's time (or from `t` if given), timed against its budget
/// (skipped when it would legitimately run long). `controlled`: the instance was set up
/// with a tolerance.
fn step<L: Layer>(fmu: &L, t: Option<f64>, h: f64, controlled: bool) -> Option<fmi2Status> {
    let now = fmu.time();
    let t = t.unwrap_or(if now.is_finite() { now } else { 0.0 });
    let dt_max = real(fmu, "dt_max").unwrap_or(f64::NAN);
    let substeps = (h / dt_max).ceil();
    let max = self_regulated_vessel::vessel::MAX_SUBSTEPS;
    if controlled && h > LONGEST_CONTROLLED_STEP && h.is_finite() {
        return None;
    }
    if !controlled && substeps > LONGEST_STEP && substeps <= max {
        return None;
    }
    let k = if controlled && h.is_finite() && h > 0.0 {
        (h * 1e3 * CONTROLLED_STEPS_PER_MS).max(1.0)
    } else if substeps.is_finite() && substeps <= max {
        substeps.max(1.0)
    } else {
        1.0
    };
    let budget = (CALL_BUDGET + SUBSTEP_BUDGET.mul_f64(k)).mul_f64(size_factor(fmu));
    let s = timed("DoStep", budget, || fmu.do_step(t, h));
    Some(sane("DoStep", s))
}

/// Driver (a): an arbitrary call sequence with arbitrary values for every variable,
/// through the fmi2 functions.
pub fn call_sequence(data: &[u8]) {
    call_sequence_on::<Fmu>(data)
}

/// Driver (a) through the fmi3 functions.
pub fn call_sequence3(data: &[u8]) {
    call_sequence_on::<Fmu3>(data)
}

fn call_sequence_on<L: Layer>(data: &[u8]) {
    let mut b = Bytes::new(data);
    let fmu = L::open("fuzz", b.u8() & 1 == 1);
    let mut saved: Option<*mut c_void> = None;
    let mut controlled = false;
    let mut saved_controlled = false;
    let mut calls = 0;
    while !b.done() && calls < 64 {
        calls += 1;
        match b.u8() % 16 {
            0 => {
                let (tol, start, stop) = b.experiment();
                if timed_call("setup", || fmu.setup_with(tol, start, stop)) == OK {
                    controlled = tol.is_some();
                }
            }
            1 => {
                timed_call("EnterInitializationMode", || fmu.enter());
            }
            2 => {
                timed_init(&fmu, "ExitInitializationMode", || fmu.exit());
            }
            3 | 4 => {
                let vr = vr_of(b.u8());
                let v = &TABLE[vr as usize];
                let value = b.value_for(v);
                // integers truncated toward zero, as a master casting a double would
                let value = if v.kind == Kind::Integer {
                    value.trunc()
                } else {
                    value
                };
                sane("Set*", fmu.set_scalar(vr, v.kind, value));
            }
            5 => read_outputs(&fmu),
            6..=8 => {
                let h = match b.u8() % 5 {
                    0 => b.value_for(&TABLE[variables::by_name("dt_max").unwrap().0 as usize]),
                    1 => b.raw_f64(),
                    // a master's tiny steps: 1 ms down to 1e-16 s (issue 18)
                    2 => 10f64.powi(-(3 + (b.u8() % 14) as i32)),
                    _ => 0.005 * (1 + b.u8() % 20) as f64,
                };
                let t = b.u8().is_multiple_of(8).then(|| b.raw_f64());
                step(&fmu, t, h, controlled);
            }
            9 => {
                let mut s = saved.take().unwrap_or(std::ptr::null_mut());
                let st = timed_call("GetFMUstate", || fmu.get_state_into(&mut s));
                saved = (st == OK).then_some(s);
                saved_controlled = controlled;
            }
            10 => {
                if let Some(s) = saved {
                    // a state carries its tolerance: restored, the steps are as
                    // error-controlled as they were when it was saved
                    if timed_call("SetFMUstate", || fmu.set_state(s)) == OK {
                        controlled = saved_controlled;
                    }
                }
            }
            11 => {
                if let Some((st, bytes)) = saved.and_then(|s| fmu.serialize_raw(s)) {
                    sane("SerializeFMUstate", st);
                    let (st, mut back) = fmu.deserialize(&bytes);
                    sane("DeSerializeFMUstate", st);
                    if st == OK {
                        fmu.free_state_raw(&mut back);
                    }
                }
            }
            12 => {
                if timed_call("Reset", || fmu.reset()) == OK {
                    controlled = false;
                }
            }
            13 => {
                timed_call("Terminate", || fmu.terminate());
            }
            14 => {
                // the budget of a call that may solve the initial steady state (an array read)
                timed_init(&fmu, "the layer's own call", || {
                    let (what, s) = fmu.own_call(&mut b);
                    sane(what, s)
                });
            }
            _ => {
                // the drugs: switched at any communication point
                let name = ["calcium_free", "h1152", "gf109203x"][b.u8() as usize % 3];
                sane("SetBoolean", fmu.set_boolean(name, b.u8() & 1 == 1));
            }
        }
    }
    if let Some(mut s) = saved {
        fmu.free_state_raw(&mut s);
    }
}

/// A valid serialized FMU state of an initialised default instance after one step
/// (through the fmi2 functions).
pub fn valid_state_bytes() -> Vec<u8> {
    valid_state_bytes_of::<Fmu>()
}

fn valid_state_bytes_of<L: Layer>() -> Vec<u8> {
    let fmu = L::open("seed", false);
    fmu.init();
    assert_eq!(fmu.do_step(0.0, 0.01), OK);
    let mut s = std::ptr::null_mut();
    assert_eq!(fmu.get_state_into(&mut s), OK);
    let (st, bytes) = fmu.serialize_raw(s).expect("a state's size");
    assert_eq!(st, OK);
    assert_eq!(fmu.free_state_raw(&mut s), OK);
    bytes
}

/// Driver (b): arbitrary bytes to `fmi2DeSerializeFMUstate` (raw, or as the payload of a
/// correctly framed state so that the checks behind the frame are reached), then, when
/// accepted, the state is set and stepped.
pub fn deserialize(data: &[u8]) {
    deserialize_on::<Fmu>(data)
}

/// Driver (b) through `fmi3DeserializeFMUState`.
pub fn deserialize3(data: &[u8]) {
    deserialize_on::<Fmu3>(data)
}

fn deserialize_on<L: Layer>(data: &[u8]) {
    let fmu = L::open("fuzz-state", false);
    fmu.init();
    let (mode, rest) = data.split_first().unwrap_or((&0, &[]));
    let bytes = match mode % 3 {
        0 => rest.to_vec(),
        1 => framed(1, rest),
        _ => {
            // a valid state's payload with the fuzzer's bytes written over part of it
            let valid = valid_state_bytes_of::<L>();
            let payload = &valid[20..valid.len() - 8];
            let mut p = payload.to_vec();
            let mut b = Bytes::new(rest);
            while !b.done() && !p.is_empty() {
                let at = b.u16() as usize % p.len();
                p[at] = b.u8();
            }
            framed(1, &p)
        }
    };
    let (st, mut state) = timed("DeSerializeFMUstate", CALL_BUDGET, || {
        fmu.deserialize(&bytes)
    });
    if sane("DeSerializeFMUstate", st) != OK {
        return;
    }
    if timed_call("SetFMUstate", || fmu.set_state(state)) == OK {
        read_outputs(&fmu);
        step(&fmu, None, 0.01, false);
        read_outputs(&fmu);
    }
    fmu.free_state_raw(&mut state);
}

/// Driver (c): a parameter set (every parameter and input drawn from the bytes, mostly
/// within or near its range) through initialisation and a few steps (fmi2).
pub fn parameter_set(data: &[u8]) {
    parameter_set_on::<Fmu>(data)
}

/// Driver (c) through the fmi3 functions.
pub fn parameter_set3(data: &[u8]) {
    parameter_set_on::<Fmu3>(data)
}

fn parameter_set_on<L: Layer>(data: &[u8]) {
    let mut b = Bytes::new(data);
    let fmu = L::open("fuzz-params", false);
    timed_call("setup", || fmu.setup(0.0, None));
    timed_call("EnterInitializationMode", || fmu.enter());
    for (vr, v) in TABLE.iter().enumerate() {
        if matches!(v.role, Role::Output { .. }) || b.u8() < 128 {
            continue; // keep the default
        }
        let vr = vr as u32;
        let value = match b.u8() % 8 {
            _ if SIZES.contains(&v.name) => b.value_for(v),
            0 => b.value_for(v),
            _ => {
                // within the range: log-spaced where it spans decades
                let x = b.u16() as f64 / u16::MAX as f64;
                match v.si_range() {
                    Some((lo, hi)) => in_range(lo, hi, x),
                    None => (x > 0.5) as u8 as f64,
                }
            }
        };
        sane("Set*", fmu.set_scalar(vr, v.kind, value));
    }
    if timed_init(&fmu, "ExitInitializationMode", || fmu.exit()) != OK {
        // refused with a reason: the instance must be usable again after a reset
        assert_eq!(timed_call("Reset", || fmu.reset()), OK);
        fmu.init();
        assert_eq!(fmu.do_step(0.0, 0.01), OK, "default vessel after a reset");
        return;
    }
    read_outputs(&fmu);
    for _ in 0..3 {
        if step(&fmu, None, 0.01, false) != Some(OK) {
            break;
        }
        read_outputs(&fmu);
    }
}
