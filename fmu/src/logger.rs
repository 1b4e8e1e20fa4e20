//! Messages to the importer's `fmi2CallbackLogger`, always through a `"%s"` format, filtered
//! by the log categories declared in modelDescription.xml (`fmi2SetDebugLogging`).

use crate::fmi2_types::{Fmi2CallbackLogger, Fmi2ComponentEnvironment, Fmi2Status};
use std::ffi::CString;

/// A declared log category: name and description (modelDescription.xml `<LogCategories>`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LogCategory {
    /// Category name passed to the logger.
    pub name: &'static str,
    /// Description in the XML.
    pub description: &'static str,
}

/// Errors (fmi2Error/fmi2Fatal), including illegal calls and invalid arguments.
pub const LOG_STATUS_ERROR: usize = 0;
/// Warnings (fmi2Warning).
pub const LOG_STATUS_WARNING: usize = 1;
/// Every FMI function call with its arguments.
pub const LOG_FMI_CALLS: usize = 2;
/// State-machine transitions and steps.
pub const LOG_EVENTS: usize = 3;

/// The categories every FMU of this layer declares, indexed by the `LOG_*` constants.
pub const LOG_CATEGORIES: [LogCategory; 4] = [
    LogCategory {
        name: "logStatusError",
        description: "Errors: illegal calls, invalid arguments, failed computations",
    },
    LogCategory {
        name: "logStatusWarning",
        description: "Warnings",
    },
    LogCategory {
        name: "logFmiCalls",
        description: "Every FMI function call",
    },
    LogCategory {
        name: "logEvents",
        description: "State-machine transitions",
    },
];

/// The importer's logger, its environment, the instance name and the enabled categories.
#[derive(Debug)]
pub struct Logger {
    callback: Fmi2CallbackLogger,
    environment: Fmi2ComponentEnvironment,
    instance_name: CString,
    enabled: [bool; LOG_CATEGORIES.len()],
}

// SAFETY: the environment pointer is only handed back to the importer's callback; FMI
// leaves synchronisation of one instance to the importer, and an instance is used by one
// thread at a time.
unsafe impl Send for Logger {}

impl Logger {
    /// A logger with errors always enabled, and every category enabled when `logging_on`.
    pub fn new(
        callback: Fmi2CallbackLogger,
        environment: Fmi2ComponentEnvironment,
        instance_name: &str,
        logging_on: bool,
    ) -> Self {
        let mut enabled = [logging_on; LOG_CATEGORIES.len()];
        enabled[LOG_STATUS_ERROR] = true;
        Logger {
            callback,
            environment,
            instance_name: to_c_string(instance_name),
            enabled,
        }
    }

    /// The instance name as given to `fmi2Instantiate`.
    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("")
    }

    /// Whether `category` (a `LOG_*` index) is enabled.
    pub fn is_enabled(&self, category: usize) -> bool {
        self.enabled.get(category).copied().unwrap_or(false)
    }

    /// Enables or disables every category (`fmi2SetDebugLogging` with `nCategories == 0`).
    pub fn set_all(&mut self, on: bool) {
        self.enabled = [on; LOG_CATEGORIES.len()];
    }

    /// Enables or disables the category `name`; false if no such category is declared.
    pub fn set_category(&mut self, name: &str, on: bool) -> bool {
        match LOG_CATEGORIES.iter().position(|c| c.name == name) {
            Some(i) => {
                self.enabled[i] = on;
                true
            }
            None => false,
        }
    }

    /// Sends `message` in `category` with `status`, if the category is enabled.
    pub fn log(&self, category: usize, status: Fmi2Status, message: &str) {
        if self.is_enabled(category) {
            send(
                self.callback,
                self.environment,
                &self.instance_name,
                category,
                status,
                message,
            );
        }
    }

    /// Logs an error (category `logStatusError`).
    pub fn error(&self, message: &str) {
        self.log(LOG_STATUS_ERROR, Fmi2Status::Error, message);
    }
}

/// Calls the C logger as `logger(env, name, status, category, "%s", message)` so that a
/// `%` in the message is never interpreted as a format directive.
pub(crate) fn send(
    callback: Fmi2CallbackLogger,
    environment: Fmi2ComponentEnvironment,
    instance_name: &CString,
    category: usize,
    status: Fmi2Status,
    message: &str,
) {
    let Some(logger) = callback else { return };
    let category_name = to_c_string(
        LOG_CATEGORIES
            .get(category)
            .map(|c| c.name)
            .unwrap_or("logStatusError"),
    );
    let text = to_c_string(message);
    // SAFETY: every pointer is a valid NUL-terminated string alive for the call; the
    // format consumes exactly one `const char*` argument.
    unsafe {
        logger(
            environment,
            instance_name.as_ptr(),
            status,
            category_name.as_ptr(),
            c"%s".as_ptr(),
            text.as_ptr(),
        );
    }
}

/// A C string of `text` with interior NUL bytes replaced by U+FFFD.
pub fn to_c_string(text: &str) -> CString {
    CString::new(text.replace('\0', "\u{FFFD}")).unwrap_or_default()
}
