//! Physical device selection: prefer a discrete GPU, fall back to lavapipe, or obey a forced choice.

use crate::error::{CoreError, Result, VkContext};
use ash::vk;
use std::ffi::CStr;

/// Which physical device to use.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum DeviceSelector {
    /// The best suitable device: discrete, then integrated, virtual, CPU (lavapipe).
    #[default]
    Auto,
    /// The device at this index of `vkEnumeratePhysicalDevices`.
    Index(usize),
    /// The first suitable device whose name contains this text (case-insensitive).
    Name(String),
}

impl DeviceSelector {
    /// Parses the `SUMI_DEVICE` syntax: a number is an index, anything else a name fragment,
    /// an empty string or `auto` is [`DeviceSelector::Auto`].
    pub fn parse(text: &str) -> Self {
        let text = text.trim();
        if text.is_empty() || text.eq_ignore_ascii_case("auto") {
            DeviceSelector::Auto
        } else if let Ok(index) = text.parse() {
            DeviceSelector::Index(index)
        } else {
            DeviceSelector::Name(text.to_string())
        }
    }
}

/// What sumi knows about one physical device while choosing.
#[derive(Debug, Clone)]
pub struct Candidate {
    /// The device name (`deviceName`).
    pub name: String,
    /// Its type.
    pub kind: vk::PhysicalDeviceType,
    /// `Ok(queue family)` if it can run sumi, or why not.
    pub suitability: std::result::Result<u32, String>,
}

fn type_rank(kind: vk::PhysicalDeviceType) -> u32 {
    match kind {
        vk::PhysicalDeviceType::DISCRETE_GPU => 0,
        vk::PhysicalDeviceType::INTEGRATED_GPU => 1,
        vk::PhysicalDeviceType::VIRTUAL_GPU => 2,
        vk::PhysicalDeviceType::CPU => 3,
        _ => 4,
    }
}

/// Picks the index of the device to use among `candidates`. Pure, so it is unit-tested.
pub fn choose(candidates: &[Candidate], selector: &DeviceSelector) -> Result<usize> {
    let describe = || {
        candidates
            .iter()
            .enumerate()
            .map(|(i, c)| match &c.suitability {
                Ok(_) => format!("{i}: {}", c.name),
                Err(why) => format!("{i}: {} (unsuitable: {why})", c.name),
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    if candidates.is_empty() {
        return Err(CoreError::NoDevice(
            "the Vulkan loader reports no physical device (Debian: install mesa-vulkan-drivers \
             for lavapipe)"
                .into(),
        ));
    }
    let forced = |wanted: String, found: Option<usize>| match found {
        Some(i) => match &candidates[i].suitability {
            Ok(_) => Ok(i),
            Err(why) => Err(CoreError::NoDevice(format!(
                "forced device {} is unsuitable: {why}",
                candidates[i].name
            ))),
        },
        None => Err(CoreError::ForcedDeviceMissing {
            wanted,
            available: describe(),
        }),
    };
    match selector {
        DeviceSelector::Index(i) => forced(i.to_string(), (*i < candidates.len()).then_some(*i)),
        DeviceSelector::Name(fragment) => {
            let lower = fragment.to_lowercase();
            let found = candidates
                .iter()
                .position(|c| c.name.to_lowercase().contains(&lower) && c.suitability.is_ok())
                .or_else(|| {
                    candidates
                        .iter()
                        .position(|c| c.name.to_lowercase().contains(&lower))
                });
            forced(fragment.clone(), found)
        }
        DeviceSelector::Auto => candidates
            .iter()
            .enumerate()
            .filter(|(_, c)| c.suitability.is_ok())
            .min_by_key(|(i, c)| (type_rank(c.kind), *i))
            .map(|(i, _)| i)
            .ok_or_else(|| CoreError::NoDevice(describe())),
    }
}

/// Reads what sumi needs to know of a physical device.
pub(crate) fn inspect(instance: &ash::Instance, physical: vk::PhysicalDevice) -> Result<Candidate> {
    // SAFETY: `physical` comes from this instance.
    let props = unsafe { instance.get_physical_device_properties(physical) };
    let name = props
        .device_name_as_c_str()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|_| "<unnamed>".into());
    Ok(Candidate {
        name,
        kind: props.device_type,
        suitability: suitability(instance, physical, &props)?,
    })
}

fn suitability(
    instance: &ash::Instance,
    physical: vk::PhysicalDevice,
    props: &vk::PhysicalDeviceProperties,
) -> Result<std::result::Result<u32, String>> {
    if props.api_version < vk::API_VERSION_1_3 {
        return Ok(Err(format!(
            "Vulkan {}.{} < 1.3",
            vk::api_version_major(props.api_version),
            vk::api_version_minor(props.api_version)
        )));
    }
    // SAFETY: `physical` comes from this instance.
    let extensions = unsafe { instance.enumerate_device_extension_properties(physical) }
        .vk("vkEnumerateDeviceExtensionProperties")?;
    for needed in REQUIRED_EXTENSIONS {
        if !extensions
            .iter()
            .any(|e| e.extension_name_as_c_str().ok() == Some(*needed))
        {
            return Ok(Err(format!("missing {}", needed.to_string_lossy())));
        }
    }
    let mut f13 = vk::PhysicalDeviceVulkan13Features::default();
    let mut features = vk::PhysicalDeviceFeatures2::default().push_next(&mut f13);
    // SAFETY: `physical` comes from this instance; the chain is valid.
    unsafe { instance.get_physical_device_features2(physical, &mut features) };
    if f13.dynamic_rendering == vk::FALSE || f13.synchronization2 == vk::FALSE {
        return Ok(Err("no dynamicRendering or synchronization2".into()));
    }
    // SAFETY: `physical` comes from this instance.
    let families = unsafe { instance.get_physical_device_queue_family_properties(physical) };
    let wanted = vk::QueueFlags::GRAPHICS | vk::QueueFlags::COMPUTE;
    Ok(families
        .iter()
        .position(|f| f.queue_flags.contains(wanted) && f.timestamp_valid_bits > 0)
        .or_else(|| families.iter().position(|f| f.queue_flags.contains(wanted)))
        .map(|i| i as u32)
        .ok_or_else(|| "no graphics+compute queue family".to_string()))
}

/// Device extensions sumi requires.
pub(crate) const REQUIRED_EXTENSIONS: &[&CStr] = &[ash::khr::push_descriptor::NAME];

#[cfg(test)]
mod tests {
    use super::*;

    fn cand(name: &str, kind: vk::PhysicalDeviceType, ok: bool) -> Candidate {
        Candidate {
            name: name.into(),
            kind,
            suitability: if ok { Ok(0) } else { Err("old".into()) },
        }
    }

    #[test]
    fn auto_prefers_discrete_then_falls_back_to_cpu() {
        let cpu = cand("llvmpipe", vk::PhysicalDeviceType::CPU, true);
        let gpu = cand("NVIDIA", vk::PhysicalDeviceType::DISCRETE_GPU, true);
        let igpu = cand("Intel", vk::PhysicalDeviceType::INTEGRATED_GPU, true);
        let old_gpu = cand("Old", vk::PhysicalDeviceType::DISCRETE_GPU, false);
        let sel = DeviceSelector::Auto;
        assert_eq!(
            choose(&[cpu.clone(), igpu.clone(), gpu.clone()], &sel).unwrap(),
            2
        );
        assert_eq!(choose(&[cpu.clone(), igpu], &sel).unwrap(), 1);
        assert_eq!(choose(&[old_gpu.clone(), cpu], &sel).unwrap(), 1);
        assert!(matches!(
            choose(&[old_gpu], &sel),
            Err(CoreError::NoDevice(_))
        ));
        assert!(matches!(choose(&[], &sel), Err(CoreError::NoDevice(_))));
    }

    #[test]
    fn forced_choice_by_name_or_index() {
        let list = [
            cand("NVIDIA", vk::PhysicalDeviceType::DISCRETE_GPU, true),
            cand("llvmpipe (LLVM 15)", vk::PhysicalDeviceType::CPU, true),
        ];
        assert_eq!(
            choose(&list, &DeviceSelector::parse("LLVMpipe")).unwrap(),
            1
        );
        assert_eq!(choose(&list, &DeviceSelector::parse("0")).unwrap(), 0);
        let missing = choose(&list, &DeviceSelector::parse("radeon")).unwrap_err();
        assert!(missing.to_string().contains("radeon"), "{missing}");
        assert!(missing.to_string().contains("llvmpipe"), "{missing}");
        assert!(choose(&list, &DeviceSelector::Index(7)).is_err());
        assert_eq!(DeviceSelector::parse(" auto "), DeviceSelector::Auto);
    }
}
