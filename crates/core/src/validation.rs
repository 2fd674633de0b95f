//! The debug messenger: counts and keeps every validation message so tests can assert on them.

use ash::vk;
use std::ffi::CStr;
use std::sync::{Arc, Mutex};

/// How serious a validation message is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Severity {
    /// Verbose diagnostics.
    Verbose,
    /// Informational messages.
    Info,
    /// Possible misuse.
    Warning,
    /// A spec violation or a synchronization hazard.
    Error,
}

/// One message the validation layer sent.
#[derive(Debug, Clone)]
pub struct ValidationMessage {
    /// Its severity.
    pub severity: Severity,
    /// The message ID name, e.g. `SYNC-HAZARD-READ-AFTER-WRITE`.
    pub id: String,
    /// The full text.
    pub text: String,
}

/// The shared record of validation messages of one instance.
///
/// Clone the `Arc` before dropping the device to inspect the messages sent during
/// device destruction (leaked-object reports).
#[derive(Debug, Default)]
pub struct ValidationLog {
    messages: Mutex<Vec<ValidationMessage>>,
}

impl ValidationLog {
    /// Every message kept so far (info and verbose messages are not kept).
    pub fn messages(&self) -> Vec<ValidationMessage> {
        self.lock().clone()
    }

    /// Number of error-severity messages.
    pub fn error_count(&self) -> usize {
        self.count(Severity::Error)
    }

    /// Number of warning-severity messages.
    pub fn warning_count(&self) -> usize {
        self.count(Severity::Warning)
    }

    /// Messages whose ID contains `SYNC-HAZARD`.
    pub fn sync_hazards(&self) -> Vec<ValidationMessage> {
        self.lock()
            .iter()
            .filter(|m| m.id.contains("SYNC-HAZARD"))
            .cloned()
            .collect()
    }

    /// Forgets all messages kept so far.
    pub fn clear(&self) {
        self.lock().clear();
    }

    /// A one-message-per-line summary of warnings and errors, for test failure output.
    pub fn report(&self) -> String {
        self.lock()
            .iter()
            .map(|m| format!("[{:?}] {}: {}", m.severity, m.id, m.text))
            .collect::<Vec<_>>()
            .join("\n")
    }

    fn count(&self, severity: Severity) -> usize {
        self.lock()
            .iter()
            .filter(|m| m.severity == severity)
            .count()
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Vec<ValidationMessage>> {
        self.messages.lock().unwrap_or_else(|p| p.into_inner())
    }

    fn push(&self, message: ValidationMessage) {
        self.lock().push(message);
    }
}

/// The messenger create info whose callback writes into `log`.
///
/// `log` must outlive the messenger; the instance keeps an `Arc` of it.
pub(crate) fn messenger_info(
    log: &Arc<ValidationLog>,
) -> vk::DebugUtilsMessengerCreateInfoEXT<'static> {
    vk::DebugUtilsMessengerCreateInfoEXT::default()
        .message_severity(
            vk::DebugUtilsMessageSeverityFlagsEXT::WARNING
                | vk::DebugUtilsMessageSeverityFlagsEXT::ERROR,
        )
        .message_type(
            vk::DebugUtilsMessageTypeFlagsEXT::GENERAL
                | vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION
                | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE,
        )
        .pfn_user_callback(Some(debug_callback))
        .user_data(Arc::as_ptr(log) as *mut std::ffi::c_void)
}

unsafe extern "system" fn debug_callback(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    _types: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    user: *mut std::ffi::c_void,
) -> vk::Bool32 {
    if data.is_null() || user.is_null() {
        return vk::FALSE;
    }
    // SAFETY: the layer passes valid callback data; `user` is the `ValidationLog` that the
    // instance keeps alive for as long as the messenger exists.
    let (data, log) = unsafe { (&*data, &*(user as *const ValidationLog)) };
    let text = |p: *const std::ffi::c_char| {
        if p.is_null() {
            String::new()
        } else {
            // SAFETY: non-null strings from the layer are NUL-terminated.
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    let severity = if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR) {
        Severity::Error
    } else if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::WARNING) {
        Severity::Warning
    } else if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::INFO) {
        Severity::Info
    } else {
        Severity::Verbose
    };
    let message = ValidationMessage {
        severity,
        id: text(data.p_message_id_name),
        text: text(data.p_message),
    };
    match severity {
        Severity::Error => tracing::error!(target: "vulkan", "{}: {}", message.id, message.text),
        Severity::Warning => tracing::warn!(target: "vulkan", "{}: {}", message.id, message.text),
        _ => tracing::debug!(target: "vulkan", "{}: {}", message.id, message.text),
    }
    log.push(message);
    vk::FALSE
}
