//! The master's logger callback (FMI 2.0's variadic `fmi2CallbackLogger` or FMI 3.0's
//! `fmi3LogMessageCallback`), with the log categories of modelDescription.xml.

use super::status::Status;
pub use super::status::{DISCARD, ERROR, FATAL, OK, WARNING};
use fmi_sys::fmi2::{fmi2CallbackLogger, fmi2ComponentEnvironment};
use fmi_sys::fmi3::{fmi3InstanceEnvironment, fmi3LogMessageCallback};
use std::ffi::CString;

/// Log categories declared in both model descriptions and honoured by
/// `fmi2SetDebugLogging` / `fmi3SetDebugLogging`.
pub const LOG_CATEGORIES: [(&str, &str); 7] = [
    (
        "logEvents",
        "Initialisation, steps, resets and state changes",
    ),
    (
        "logStepStatistics",
        "Internal steps of each fmi2DoStep with a tolerance (error-controlled steps)",
    ),
    ("logStatusWarning", "Calls returning fmi2Warning"),
    (
        "logStatusDiscard",
        "Steps returning fmi2Discard (the master may retry smaller)",
    ),
    ("logStatusError", "Calls returning fmi2Error"),
    ("logStatusFatal", "Calls returning fmi2Fatal"),
    ("logAll", "Everything"),
];

/// Where messages go: the callback of the API the instance was created through.
#[derive(Clone, Copy)]
pub enum Sink {
    None,
    Fmi2(fmi2CallbackLogger, fmi2ComponentEnvironment),
    Fmi3(fmi3LogMessageCallback, fmi3InstanceEnvironment),
}

impl Sink {
    fn is_some(&self) -> bool {
        match self {
            Sink::None => false,
            Sink::Fmi2(cb, _) => cb.is_some(),
            Sink::Fmi3(cb, _) => cb.is_some(),
        }
    }
}

/// The categories the FMU logs under (declared in [`LOG_CATEGORIES`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    Events,
    /// Internal-step statistics of the error-controlled steps.
    StepStatistics,
    Warning,
    Discard,
    Error,
    Fatal,
}

impl Category {
    pub const ALL: [Category; 6] = [
        Category::Events,
        Category::StepStatistics,
        Category::Warning,
        Category::Discard,
        Category::Error,
        Category::Fatal,
    ];

    /// The standard's category name (FMI 2.0 section 2.2.4).
    pub fn name(self) -> &'static str {
        match self {
            Category::Events => "logEvents",
            Category::StepStatistics => "logStepStatistics",
            Category::Warning => "logStatusWarning",
            Category::Discard => "logStatusDiscard",
            Category::Error => "logStatusError",
            Category::Fatal => "logStatusFatal",
        }
    }

    /// Index in [`LOG_CATEGORIES`] (every category is declared: tested).
    fn index(self) -> usize {
        category_index(self.name()).unwrap_or(LOG_CATEGORIES.len())
    }
}

fn category_index(name: &str) -> Option<usize> {
    LOG_CATEGORIES.iter().position(|(n, _)| *n == name)
}

/// `logAll`: an alias for every category, not a switch of its own.
const LOG_ALL: &str = "logAll";
/// Categories of status reports (not debug messages): on from instantiation whatever
/// `loggingOn`, switched only when named (or by a call without categories).
const STATUS_REPORTS: [Category; 2] = [Category::Error, Category::Fatal];

pub struct Logger {
    sink: Sink,
    name: CString,
    /// Which categories reach the master (index as LOG_CATEGORIES; the `logAll` entry is
    /// unused; one spare entry for an undeclared category, never used).
    enabled: [bool; LOG_CATEGORIES.len() + 1],
}

/// A C string without interior NULs.
fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).unwrap_or_default()
}

impl Logger {
    /// `on` (fmi2Instantiate's loggingOn) switches the debug categories; errors and fatal
    /// errors are reported from the start (as the Reference FMUs do).
    pub fn new(sink: Sink, name: &str, on: bool) -> Self {
        let mut enabled = [on; LOG_CATEGORIES.len() + 1];
        for c in STATUS_REPORTS {
            enabled[c.index()] = true;
        }
        Logger {
            sink,
            name: c_string(name),
            enabled,
        }
    }

    pub fn instance_name(&self) -> &str {
        self.name.to_str().unwrap_or("")
    }

    /// fmi2SetDebugLogging (FMI 2.0 section 2.1.5):
    /// - no categories: every category on (`on`) or off (`!on`);
    /// - `on` with categories: only the listed debug categories are output (the other
    ///   debug categories are switched off); the status reports `logStatusError` and
    ///   `logStatusFatal` change only when listed;
    /// - `!on` with categories: the listed ones are switched off, the others unchanged.
    ///
    /// `logAll` stands for every category. An unknown name changes nothing.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        let mut listed = [false; LOG_CATEGORIES.len() + 1];
        for c in categories {
            let i = category_index(c).ok_or_else(|| {
                let known: Vec<&str> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
                format!(
                    "unknown log category \"{c}\" (declared: {})",
                    known.join(", ")
                )
            })?;
            if *c == LOG_ALL {
                listed = [true; LOG_CATEGORIES.len() + 1];
            } else {
                listed[i] = true;
            }
        }
        if categories.is_empty() {
            self.enabled = [on; LOG_CATEGORIES.len() + 1];
        } else if on {
            for (i, e) in self.enabled.iter_mut().enumerate() {
                let status_report = STATUS_REPORTS.iter().any(|c| c.index() == i);
                if listed[i] {
                    *e = true;
                } else if !status_report {
                    *e = false;
                }
            }
        } else {
            for (e, l) in self.enabled.iter_mut().zip(listed) {
                if l {
                    *e = false;
                }
            }
        }
        Ok(())
    }

    /// Whether a message of `category` reaches the master.
    pub fn wants(&self, category: Category) -> bool {
        self.sink.is_some() && self.enabled[category.index()]
    }

    pub fn log(&self, status: Status, category: Category, message: &str) {
        if !self.wants(category) {
            return;
        }
        let cat = c_string(category.name());
        let msg = c_string(message);
        match self.sink {
            Sink::None => {}
            // SAFETY: the callback is the master's fmi2CallbackLogger; the message is
            // passed as the argument of a "%s" format, never as a format itself.
            Sink::Fmi2(Some(cb), env) => unsafe {
                cb(
                    env,
                    self.name.as_ptr(),
                    status.fmi2(),
                    cat.as_ptr(),
                    c"%s".as_ptr(),
                    msg.as_ptr(),
                )
            },
            // SAFETY: the master's fmi3LogMessageCallback; the message is plain text.
            Sink::Fmi3(Some(cb), env) => unsafe {
                cb(env, status.fmi3(), cat.as_ptr(), msg.as_ptr())
            },
            Sink::Fmi2(None, _) | Sink::Fmi3(None, _) => {}
        }
    }

    pub fn event(&self, message: &str) {
        self.log(OK, Category::Events, message);
    }

    pub fn error(&self, message: &str) {
        self.log(ERROR, Category::Error, message);
    }

    /// The message is made only if the category is logged.
    pub fn step_statistics(&self, message: impl FnOnce() -> String) {
        if self.wants(Category::StepStatistics) {
            self.log(OK, Category::StepStatistics, &message());
        }
    }

    pub fn discard(&self, message: &str) {
        self.log(DISCARD, Category::Discard, message);
    }

    pub fn warning(&self, message: &str) {
        self.log(WARNING, Category::Warning, message);
    }

    pub fn fatal(&self, message: &str) {
        self.log(FATAL, Category::Fatal, message);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_category_is_declared() {
        for c in Category::ALL {
            assert!(
                category_index(c.name()).is_some(),
                "{} undeclared",
                c.name()
            );
        }
        assert!(category_index(LOG_ALL).is_some());
    }

    fn on(l: &Logger) -> Vec<&'static str> {
        Category::ALL
            .into_iter()
            .filter(|c| l.enabled[c.index()])
            .map(Category::name)
            .collect()
    }

    #[test]
    fn debug_logging_follows_the_standard() {
        let mut l = Logger::new(Sink::None, "x", false);
        assert_eq!(on(&l), ["logStatusError", "logStatusFatal"]);
        l.set_debug_logging(true, &[]).unwrap();
        assert_eq!(on(&l).len(), Category::ALL.len());
        l.set_debug_logging(false, &["logEvents"]).unwrap();
        assert!(!on(&l).contains(&"logEvents"));
        // on with a list: only those debug categories; status reports unchanged
        l.set_debug_logging(true, &["logStatusDiscard"]).unwrap();
        assert_eq!(
            on(&l),
            ["logStatusDiscard", "logStatusError", "logStatusFatal"]
        );
        l.set_debug_logging(false, &["logStatusError"]).unwrap();
        assert_eq!(on(&l), ["logStatusDiscard", "logStatusFatal"]);
        // an unknown name changes nothing
        assert!(l.set_debug_logging(true, &["logEvents", "nope"]).is_err());
        assert_eq!(on(&l), ["logStatusDiscard", "logStatusFatal"]);
        l.set_debug_logging(true, &["logAll"]).unwrap();
        assert_eq!(on(&l).len(), Category::ALL.len());
        l.set_debug_logging(false, &["logAll"]).unwrap();
        assert!(on(&l).is_empty());
    }
}
