//! Vulkan instance creation: loader, validation layer, synchronization validation, messenger.

use crate::error::{CoreError, Result, VkContext};
use crate::validation::{messenger_info, ValidationLog};
use ash::vk;
use std::ffi::CStr;
use std::sync::Arc;

const VALIDATION_LAYER: &CStr = c"VK_LAYER_KHRONOS_validation";

/// Instance-level state: the loader entry, the instance and the debug messenger.
pub(crate) struct InstanceParts {
    pub entry: ash::Entry,
    pub instance: ash::Instance,
    pub debug_utils: Option<DebugUtils>,
    pub validation: bool,
}

/// The debug-utils instance functions and the messenger created with them.
pub(crate) struct DebugUtils {
    pub loader: ash::ext::debug_utils::Instance,
    pub messenger: vk::DebugUtilsMessengerEXT,
}

/// Loads the Vulkan loader at run time.
pub(crate) fn load_entry() -> Result<ash::Entry> {
    // SAFETY: loading libvulkan runs its initialisers; it is the documented way to use ash.
    unsafe { ash::Entry::load() }.map_err(|e| CoreError::Loader(e.to_string()))
}

/// Whether the Khronos validation layer is installed.
pub(crate) fn validation_layer_available(entry: &ash::Entry) -> Result<bool> {
    // SAFETY: plain enumeration call.
    let layers = unsafe { entry.enumerate_instance_layer_properties() }
        .vk("vkEnumerateInstanceLayerProperties")?;
    Ok(layers
        .iter()
        .any(|l| l.layer_name_as_c_str().ok() == Some(VALIDATION_LAYER)))
}

/// Creates the instance. With `validation`, enables the Khronos layer with synchronization
/// validation and a messenger that writes into `log`.
pub(crate) fn create_instance(
    entry: ash::Entry,
    app_name: &CStr,
    validation: bool,
    log: &Arc<ValidationLog>,
) -> Result<InstanceParts> {
    if validation && !validation_layer_available(&entry)? {
        return Err(CoreError::NoDevice(
            "validation was requested but VK_LAYER_KHRONOS_validation is not installed \
             (Debian: vulkan-validationlayers; or set SUMI_VALIDATION=0)"
                .into(),
        ));
    }
    let app = vk::ApplicationInfo::default()
        .application_name(app_name)
        .engine_name(c"sumi")
        .api_version(vk::API_VERSION_1_3);
    let layers = [VALIDATION_LAYER.as_ptr()];
    let extensions = [ash::ext::debug_utils::NAME.as_ptr()];
    let enabled_features = [vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
    let mut features =
        vk::ValidationFeaturesEXT::default().enabled_validation_features(&enabled_features);
    let mut messenger_ci = messenger_info(log);
    let mut info = vk::InstanceCreateInfo::default().application_info(&app);
    if validation {
        info = info
            .enabled_layer_names(&layers)
            .enabled_extension_names(&extensions)
            .push_next(&mut features)
            .push_next(&mut messenger_ci);
    } else if debug_utils_available(&entry)? {
        info = info.enabled_extension_names(&extensions);
    }
    let debug_utils_on = validation || debug_utils_available(&entry)?;
    // SAFETY: every pointer in `info` refers to locals that live until the call returns.
    let instance = unsafe { entry.create_instance(&info, None) }.vk("vkCreateInstance")?;
    let debug_utils = if debug_utils_on {
        let loader = ash::ext::debug_utils::Instance::new(&entry, &instance);
        let messenger = if validation {
            // SAFETY: the log outlives the messenger (the device keeps the Arc).
            unsafe { loader.create_debug_utils_messenger(&messenger_info(log), None) }
                .vk("vkCreateDebugUtilsMessengerEXT")?
        } else {
            vk::DebugUtilsMessengerEXT::null()
        };
        Some(DebugUtils { loader, messenger })
    } else {
        None
    };
    Ok(InstanceParts {
        entry,
        instance,
        debug_utils,
        validation,
    })
}

fn debug_utils_available(entry: &ash::Entry) -> Result<bool> {
    // SAFETY: plain enumeration call.
    let exts = unsafe { entry.enumerate_instance_extension_properties(None) }
        .vk("vkEnumerateInstanceExtensionProperties")?;
    Ok(exts
        .iter()
        .any(|e| e.extension_name_as_c_str().ok() == Some(ash::ext::debug_utils::NAME)))
}

impl InstanceParts {
    /// Destroys the messenger and the instance.
    ///
    /// # Safety
    /// Every child object of the instance must already be destroyed.
    pub unsafe fn destroy(&mut self) {
        if let Some(du) = self.debug_utils.take() {
            if du.messenger != vk::DebugUtilsMessengerEXT::null() {
                // SAFETY: created by this loader, destroyed once.
                unsafe { du.loader.destroy_debug_utils_messenger(du.messenger, None) };
            }
        }
        // SAFETY: the caller guarantees no child object is left.
        unsafe { self.instance.destroy_instance(None) };
    }
}
