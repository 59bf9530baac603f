//! Messages to the master's logger callback, filtered by the categories the master switched on
//! (`loggingOn` at instantiation, then `fmi2SetDebugLogging`). Errors and warnings are sent
//! whenever their category is on, which it is by default even with `loggingOn = false`: a
//! master that refuses a call must be told why.

use super::abi::{CallbackFunctions, ComponentEnvironment, LogMessageCallback, Status};
use std::ffi::{c_int, c_void, CString};

/// The log categories every limbic FMU declares, with their descriptions.
pub const CATEGORIES: [(&str, &str); 4] = [
    (
        "logStatusError",
        "Why a call returned fmi2Error or fmi2Fatal (on unless switched off)",
    ),
    (
        "logStatusWarning",
        "Why a call returned fmi2Warning, and data kept out of learning (on unless switched off)",
    ),
    (
        "logEvents",
        "Episode boundaries, learning and restored states (with loggingOn)",
    ),
    (
        "logFmiCalls",
        "Every FMI call and its arguments (with loggingOn)",
    ),
];

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    Error = 0,
    Warning = 1,
    Events = 2,
    Calls = 3,
}

/// Where messages go: FMI 2.0's printf-style callback (with the instance name) or FMI 3.0's
/// plain one (the message as it is, the instance environment first).
#[derive(Clone, Copy)]
enum Sink {
    None,
    Fmi2(CallbackFunctions),
    Fmi3(*mut c_void, LogMessageCallback),
}

/// The master's callback and the switches that filter what reaches it.
pub struct Logger {
    sink: Sink,
    instance_name: CString,
    enabled: [bool; 4],
}

// SAFETY: the callback and its environment pointer belong to the master, which by instantiating
// promised they can be called for this instance; limbic calls them from whichever thread is
// making an FMI call on the instance, as the standard allows.
unsafe impl Send for Logger {}

impl Logger {
    pub fn new(callbacks: Option<CallbackFunctions>, instance_name: &str, on: bool) -> Self {
        Logger {
            sink: callbacks.map_or(Sink::None, Sink::Fmi2),
            instance_name: to_c_string(instance_name),
            enabled: [true, true, on, on],
        }
    }

    /// A logger for an FMI 3.0 instance: `logMessage` with the master's `instanceEnvironment`.
    pub fn new_fmi3(
        environment: *mut c_void,
        callback: LogMessageCallback,
        instance_name: &str,
        on: bool,
    ) -> Self {
        Logger {
            sink: Sink::Fmi3(environment, callback),
            instance_name: to_c_string(instance_name),
            enabled: [true, true, on, on],
        }
    }

    /// `fmi2SetDebugLogging`: with no categories, every category follows `on` (errors and
    /// warnings stay on); otherwise just the named ones. Unknown names are returned.
    /// Switch `categories` (all of them when empty) on or off. Unknown names are returned and
    /// nothing is changed then: a refused call changes nothing.
    pub fn set(&mut self, on: bool, categories: &[String]) -> Vec<String> {
        if categories.is_empty() {
            self.enabled = [true, true, on, on];
            return Vec::new();
        }
        let index = |c: &str| CATEGORIES.iter().position(|(n, _)| *n == c);
        let unknown: Vec<String> = categories
            .iter()
            .filter(|c| *c != "logAll" && index(c).is_none())
            .cloned()
            .collect();
        if !unknown.is_empty() {
            return unknown;
        }
        for c in categories {
            match index(c) {
                Some(i) => self.enabled[i] = on,
                None => self.enabled = [on; 4],
            }
        }
        unknown
    }

    pub fn enabled(&self, category: Category) -> bool {
        self.enabled[category as usize]
    }

    pub fn log(&self, status: Status, category: Category, message: &str) {
        if !self.enabled(category) {
            return;
        }
        let category = to_c_string(CATEGORIES[category as usize].0);
        match self.sink {
            Sink::None => {}
            Sink::Fmi2(CallbackFunctions {
                logger: Some(logger),
                component_environment,
                ..
            }) => {
                let message = to_c_string(&message.replace('%', "%%"));
                // SAFETY: the master gave this callback for this instance; every string is
                // NUL-terminated and outlives the call.
                unsafe {
                    logger(
                        component_environment as ComponentEnvironment,
                        self.instance_name.as_ptr(),
                        status as c_int,
                        category.as_ptr(),
                        message.as_ptr(),
                    );
                }
            }
            Sink::Fmi2(_) => {}
            Sink::Fmi3(environment, Some(logger)) => {
                let message = to_c_string(message);
                // SAFETY: as above (FMI 3.0's callback is not printf-style: no escaping).
                unsafe {
                    logger(
                        environment,
                        status as c_int,
                        category.as_ptr(),
                        message.as_ptr(),
                    )
                };
            }
            Sink::Fmi3(_, None) => {}
        }
    }

    pub fn error(&self, message: &str) {
        self.log(Status::Error, Category::Error, message);
    }

    pub fn warning(&self, message: &str) {
        self.log(Status::Warning, Category::Warning, message);
    }

    pub fn event(&self, message: &str) {
        self.log(Status::Ok, Category::Events, message);
    }
}

/// A C string with any interior NUL replaced, so that no message is ever lost to one.
fn to_c_string(s: &str) -> CString {
    CString::new(s.replace('\0', "\u{FFFD}")).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Found while writing the FMI fuzz test: fmi2SetDebugLogging with a known and an unknown
    /// category returned fmi2Error but had already switched the known one.
    #[test]
    fn a_refused_category_list_changes_no_switch() {
        let mut log = Logger::new(None, "test", false);
        let before = log.enabled;
        let unknown = log.set(true, &["logEvents".into(), "logNothing".into()]);
        assert_eq!(unknown, vec!["logNothing".to_string()]);
        assert_eq!(log.enabled, before);
        assert!(log.set(true, &["logEvents".into()]).is_empty());
        assert!(log.enabled(Category::Events));
    }
}
