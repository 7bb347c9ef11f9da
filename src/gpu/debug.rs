//! Validation-layer messages: logged, and counted so tests can require a clean run.

use ash::vk;
use std::ffi::{c_void, CStr};
use std::sync::Mutex;

/// Collected validation messages of one [`crate::gpu::Context`].
#[derive(Debug, Default)]
pub struct ValidationReport {
    messages: Mutex<Vec<String>>,
}

impl ValidationReport {
    /// Warnings and errors reported so far (info and verbose messages are not kept).
    pub fn messages(&self) -> Vec<String> {
        self.messages
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .clone()
    }

    /// The number of warnings and errors reported so far (cheaper than `messages().len()`).
    pub fn count(&self) -> usize {
        self.messages
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .len()
    }

    fn push(&self, message: String) {
        self.messages
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .push(message);
    }
}

pub(crate) fn messenger_info(
    report: &ValidationReport,
) -> vk::DebugUtilsMessengerCreateInfoEXT<'_> {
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
        .pfn_user_callback(Some(callback))
        .user_data(report as *const ValidationReport as *mut c_void)
}

unsafe extern "system" fn callback(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    kind: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    user: *mut c_void,
) -> vk::Bool32 {
    // SAFETY: the layer passes a valid callback-data struct for the duration of the call, and
    // `user` is the `ValidationReport` boxed in the context, which outlives the messenger.
    let (data, report) = unsafe { (&*data, &*(user as *const ValidationReport)) };
    let message = if data.p_message.is_null() {
        String::from("(no message)")
    } else {
        // SAFETY: non-null `p_message` is a NUL-terminated string owned by the layer.
        unsafe { CStr::from_ptr(data.p_message) }
            .to_string_lossy()
            .into_owned()
    };
    // The loader itself reports harmless GENERAL notes (e.g. about layer manifests) at WARNING;
    // only validation and performance findings count against a run.
    if kind == vk::DebugUtilsMessageTypeFlagsEXT::GENERAL {
        log::debug!("vulkan: {message}");
        return vk::FALSE;
    }
    if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR) {
        log::error!("validation: {message}");
    } else {
        log::warn!("validation: {message}");
    }
    report.push(message);
    vk::FALSE
}
