//! Fuzz driver of the other models the binary serves (issue 30 §4): arbitrary fmi2 call
//! sequences on `Windkessel3`, `Circulation` and network FMUs of shipped files (the
//! bifurcation, the circle of Willis with myogenic beds, the human cerebral bed), with
//! arbitrary values for each model's own variables. Shared by the cargo-fuzz target
//! `model_calls` and its seeded runs and replay (`tests/model_attack.rs`). A driver
//! fails (panics) on a status outside OK/Warning/Discard/Error (fmi2Fatal: a panic caught
//! inside), on a non-finite output read with OK, on a refusal logged without a reason,
//! or on a call over its time budget.
#![allow(dead_code)]

use super::budget::timed;
use super::fmu::{Fmu, CAPTURE, DISCARD, ERROR, OK};
use super::harness::{sane, Bytes};
use super::layer::Layer;
use self_regulated_vessel::fmi::model::{Causality, Kind, Model, Var};
use self_regulated_vessel::fmi::status::Api;
use self_regulated_vessel::models::{self, network};
use self_regulated_vessel::network::Network;
use std::ffi::c_void;
use std::path::PathBuf;
use std::sync::OnceLock;
use std::time::Duration;

/// One model as a master meets it: its GUID, its resources folder, its variables, and
/// how long its calls may take.
pub struct Subject {
    pub name: &'static str,
    token: String,
    uri: String,
    pub vars: Vec<Var>,
    /// A call that may solve the initial state (ExitInitializationMode, a first read).
    init_budget: Duration,
    /// Per internal step of at most dt_max, beside a fixed [`CALL`] per call.
    substep_budget: Duration,
}

/// Budget of every call that neither initialises nor steps.
const CALL: Duration = Duration::from_secs(2);
/// Longest step the driver takes, in internal steps (longer ones are legitimate, only slow).
const MOST_SUBSTEPS: f64 = 4_000.0;

/// A shipped network file the driver uses, with its inlet files (the file as named,
/// its text), and its budgets: a call that may solve the initial state [s], an internal
/// step [ms].
struct Shipped {
    name: &'static str,
    text: &'static str,
    inlets: &'static [(&'static str, &'static str)],
    init: f64,
    substep: f64,
}

/// The shipped network files of the driver. An initialisation may take the vessel FMU's
/// budget (`harness::INIT_BUDGET`, 5 s) per active segment: at the ends of the ranges
/// the walls' steady states are slow to find. The bed's is twice that: at strong CO₂
/// dilation (`pial.k_co2` = 7 mmHg) its start takes about 4 s (14 s before the reassembled
/// root's warm start; about 440 vessel steady states on that root), where the shipped
/// bed's takes 0.9 s (docs/model-card-network.md §1d).
const NETWORKS: [Shipped; 3] = [
    Shipped {
        name: "bifurcation",
        text: include_str!("../../networks/bifurcation.yaml"),
        inlets: &[],
        init: 15.0,
        substep: 1.0,
    },
    Shipped {
        name: "circle_of_willis_beds",
        text: include_str!("../../networks/circle_of_willis_beds.yaml"),
        inlets: &[(
            "../data/alastruey2007/inlet.csv",
            include_str!("../../data/alastruey2007/inlet.csv"),
        )],
        init: 30.0,
        substep: 5.0,
    },
    Shipped {
        name: "cerebral_bed",
        text: include_str!("../../networks/cerebral_bed.yaml"),
        inlets: &[],
        init: 30.0,
        substep: 2.0,
    },
];

/// The subjects, built once per process: the two lumped models of the registry, then
/// the networks of [`NETWORKS`] (their resources folders written under the temporary
/// directory).
pub fn subjects() -> &'static [Subject] {
    static ALL: OnceLock<Vec<Subject>> = OnceLock::new();
    ALL.get_or_init(|| {
        let lumped = [
            ("Windkessel3", models::windkessel::token(Api::Fmi2)),
            ("Circulation", models::circulation::token(Api::Fmi2)),
        ];
        let mut all: Vec<Subject> = lumped
            .into_iter()
            .map(|(name, token)| {
                let model = models::by_token(Api::Fmi2, token).expect("built");
                Subject {
                    name,
                    vars: model.interface().vars.clone(),
                    token: token.into(),
                    uri: "file:///nonexistent".into(),
                    init_budget: Duration::from_secs(1),
                    substep_budget: Duration::from_micros(50),
                }
            })
            .collect();
        all.extend(NETWORKS.iter().map(|n| {
            let dir = resources(n.name, n.text, n.inlets);
            let model = network::NetworkModel::from_resources(&dir).expect("a shipped network");
            let interface = model.interface();
            Subject {
                name: n.name,
                token: interface.token(Api::Fmi2).to_string(),
                uri: format!("file://{}", dir.display()),
                vars: interface.vars.clone(),
                init_budget: Duration::from_secs_f64(n.init),
                substep_budget: Duration::from_secs_f64(n.substep * 1e-3),
            }
        }));
        all
    })
}

/// A resources folder of network file `text` and its inlet files, as the FMU packs them.
fn resources(name: &str, text: &str, inlets: &[(&str, &str)]) -> PathBuf {
    let dir = std::env::temp_dir()
        .join(format!("srv-model-calls-{}", std::process::id()))
        .join(name);
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    std::fs::write(dir.join(network::FILE), text).expect("written");
    let net = Network::parse(text).expect("a shipped network");
    for (n, _, file, _) in net.inlet_files() {
        let (_, t) = inlets
            .iter()
            .find(|(f, _)| *f == file)
            .expect("the inlet file is given");
        let path = dir.join(network::inlet_resource(n));
        std::fs::create_dir_all(path.parent().expect("in the folder")).expect("a folder");
        std::fs::write(path, t).expect("written");
    }
    dir
}

impl Subject {
    pub fn open(&self, logging_on: bool) -> Fmu {
        Fmu::try_with_resources(self.name, logging_on, &self.token, &self.uri)
            .expect("fmi2Instantiate returned an instance")
    }

    fn var(&self, name: &str) -> Option<&Var> {
        self.vars.iter().find(|v| v.name == name)
    }

    fn settable(&self) -> Vec<&Var> {
        self.vars
            .iter()
            .filter(|v| v.in_api(Api::Fmi2) && v.causality != Causality::Output)
            .collect()
    }

    pub fn real_outputs(&self) -> Vec<u32> {
        self.vars
            .iter()
            .filter(|v| v.causality == Causality::Output && v.kind == Kind::Real)
            .map(|v| v.vr)
            .collect()
    }
}

/// A call's status, which must be one a sane FMU returns, and (where the logger's
/// messages can be read) a reason logged with every Error, and with every Discard when
/// logging is on (Discards are a debug category, `logStatusDiscard`).
fn checked(fmu: &Fmu, logging: bool, what: &str, s: u32) -> u32 {
    if std::env::var_os("MODEL_CALLS_TRACE").is_some() {
        eprintln!("{what} -> {s}");
        for m in fmu.messages() {
            eprintln!("    {}", m.text);
        }
    }
    let s = sane(what, s);
    let msgs = fmu.take_messages();
    let reported = s == ERROR || (s == DISCARD && logging);
    if CAPTURE && reported {
        let last = msgs
            .last()
            .unwrap_or_else(|| panic!("{what} returned {s} without a message"));
        assert!(!last.text.trim().is_empty(), "{what}: an empty message");
    }
    s
}

/// The driver: subject chosen by the first byte, then up to 64 calls (each call and
/// its messages printed when `MODEL_CALLS_TRACE` is set).
pub fn model_calls(data: &[u8]) {
    let mut b = Bytes::new(data);
    let all = subjects();
    let subject = &all[b.u8() as usize % all.len()];
    calls_on(subject, &mut b);
}

fn calls_on(subject: &Subject, b: &mut Bytes) {
    let logging = b.u8() & 1 == 1;
    let fmu = subject.open(logging);
    fmu.take_messages();
    let settable = subject.settable();
    let outputs = subject.real_outputs();
    let inputs: Vec<&Var> = settable
        .iter()
        .copied()
        .filter(|v| v.causality == Causality::Input && v.kind == Kind::Real)
        .collect();
    let mut saved: Option<*mut c_void> = None;
    let mut calls = 0;
    while !b.done() && calls < 64 {
        calls += 1;
        match b.u8() % 14 {
            0 => {
                let (tol, start, stop) = b.experiment();
                let s = timed("setup", CALL, || fmu.setup_with(tol, start, stop));
                checked(&fmu, logging, "SetupExperiment", s);
            }
            1 => {
                let s = timed("EnterInitializationMode", CALL, || fmu.enter());
                checked(&fmu, logging, "EnterInitializationMode", s);
            }
            2 => {
                let s = timed("ExitInitializationMode", subject.init_budget, || fmu.exit());
                checked(&fmu, logging, "ExitInitializationMode", s);
            }
            3..=5 if !settable.is_empty() => {
                let v = settable[b.u8() as usize % settable.len()];
                let value = b.value_in(v.si_range(), v.start);
                if std::env::var_os("MODEL_CALLS_TRACE").is_some() {
                    eprintln!("{}: {} = {value}", subject.name, v.name);
                }
                let s = timed("Set*", subject.init_budget, || match v.kind {
                    Kind::Real => fmu.set_real(&[v.vr], &[value]),
                    Kind::Boolean => fmu.set_boolean_vr(v.vr, value != 0.0),
                    // a master casting a double: truncated, saturated
                    _ => fmu.set_integer_vr(v.vr, value as i32),
                });
                checked(&fmu, logging, "Set*", s);
            }
            6 => {
                let (s, v) = timed("GetReal(outputs)", subject.init_budget, || {
                    fmu.get_real(&outputs)
                });
                if checked(&fmu, logging, "GetReal", s) == OK {
                    for (x, vr) in v.iter().zip(&outputs) {
                        assert!(x.is_finite(), "{}: output {vr} = {x}", subject.name);
                    }
                }
            }
            7..=9 => {
                let h = match b.u8() % 5 {
                    0 => b.raw_f64(),
                    1 => 10f64.powi(-(3 + (b.u8() % 14) as i32)),
                    _ => 0.001 * (1 + b.u8() % 50) as f64,
                };
                step(subject, &fmu, logging, h);
            }
            10 => {
                let mut s = saved.take().unwrap_or(std::ptr::null_mut());
                let st = timed("GetFMUstate", CALL, || fmu.get_state_into(&mut s));
                saved = (checked(&fmu, logging, "GetFMUstate", st) == OK).then_some(s);
            }
            11 => {
                if let Some(s) = saved {
                    let st = timed("SetFMUstate", CALL, || fmu.set_state(s));
                    checked(&fmu, logging, "SetFMUstate", st);
                }
                if let Some((st, bytes)) = saved.and_then(|s| fmu.serialize_raw(s)) {
                    checked(&fmu, logging, "SerializeFMUstate", st);
                    let (st, mut back) =
                        timed("DeSerializeFMUstate", CALL, || fmu.deserialize(&bytes));
                    if checked(&fmu, logging, "DeSerializeFMUstate", st) == OK {
                        fmu.free_state_raw(&mut back);
                    }
                }
            }
            12 if !inputs.is_empty() => {
                let v = inputs[b.u8() as usize % inputs.len()];
                let order = [1, 1, 2, 0, 3][b.u8() as usize % 5];
                let value = b.value_in(None, Some(1.0));
                let s = fmu.set_derivatives(&[v.vr], &[order], &[value]);
                checked(&fmu, logging, "SetRealInputDerivatives", s);
            }
            _ => {
                let (what, s) = if b.u8() & 1 == 0 {
                    ("Reset", timed("Reset", CALL, || fmu.reset()))
                } else {
                    ("Terminate", timed("Terminate", CALL, || fmu.terminate()))
                };
                checked(&fmu, logging, what, s);
            }
        }
    }
    if let Some(mut s) = saved {
        fmu.free_state_raw(&mut s);
    }
}

/// A step of `h` from the FMU's time, timed against its budget; skipped when it would
/// take more than [`MOST_SUBSTEPS`] internal steps (legitimate, only slow).
fn step(subject: &Subject, fmu: &Fmu, logging: bool, h: f64) {
    let dt_max = subject
        .var("dt_max")
        .and_then(|v| {
            let (s, x) = fmu.get_real(&[v.vr]);
            fmu.take_messages();
            (s == OK).then_some(x[0])
        })
        .unwrap_or(f64::NAN);
    let substeps = (h / dt_max).ceil();
    if substeps > MOST_SUBSTEPS && substeps <= self_regulated_vessel::vessel::MAX_SUBSTEPS {
        return;
    }
    let (s, t) = fmu.last_successful_time();
    fmu.take_messages();
    let t = if s == OK && t.is_finite() { t } else { 0.0 };
    let k = if substeps.is_finite() && substeps <= MOST_SUBSTEPS {
        substeps.max(1.0)
    } else {
        1.0
    };
    let budget = CALL + subject.substep_budget.mul_f64(k);
    if std::env::var_os("MODEL_CALLS_TRACE").is_some() {
        eprintln!("{}: DoStep({t}, {h})", subject.name);
    }
    let s = timed("DoStep", budget, || fmu.do_step(t, h));
    checked(fmu, logging, "DoStep", s);
}
