//! What the two C layers share about a call's outcome: a version-neutral status, mapped
//! to `fmi2Status` or `fmi3Status` at each layer, and which API an instance serves (for
//! the function names in logged reasons).

/// The outcome of a call (FMI 2.0 section 2.1.3, FMI 3.0 section 2.2.3: the same five).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
}

pub const OK: Status = Status::Ok;
pub const WARNING: Status = Status::Warning;
pub const DISCARD: Status = Status::Discard;
pub const ERROR: Status = Status::Error;
pub const FATAL: Status = Status::Fatal;

impl Status {
    pub fn fmi2(self) -> fmi_sys::fmi2::fmi2Status {
        use fmi_sys::fmi2::*;
        match self {
            Status::Ok => fmi2Status_fmi2OK,
            Status::Warning => fmi2Status_fmi2Warning,
            Status::Discard => fmi2Status_fmi2Discard,
            Status::Error => fmi2Status_fmi2Error,
            Status::Fatal => fmi2Status_fmi2Fatal,
        }
    }

    pub fn fmi3(self) -> fmi_sys::fmi3::fmi3Status {
        use fmi_sys::fmi3::*;
        match self {
            Status::Ok => fmi3Status_fmi3OK,
            Status::Warning => fmi3Status_fmi3Warning,
            Status::Discard => fmi3Status_fmi3Discard,
            Status::Error => fmi3Status_fmi3Error,
            Status::Fatal => fmi3Status_fmi3Fatal,
        }
    }
}

/// The C API an instance was created through.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Api {
    Fmi2,
    Fmi3,
}

impl Api {
    /// The exported name of function `f` ("DoStep" → "fmi2DoStep").
    pub fn call(self, f: &str) -> String {
        match self {
            Api::Fmi2 => format!("fmi2{f}"),
            Api::Fmi3 => format!("fmi3{f}"),
        }
    }

    /// The call that sets tolerance, start and stop time.
    pub fn setup_call(self) -> String {
        match self {
            Api::Fmi2 => self.call("SetupExperiment"),
            Api::Fmi3 => self.call("EnterInitializationMode"),
        }
    }
}
