//! Device memory limits and frame memory estimates: how much device memory a frame's
//! transient images and readback buffers need, and whether that fits the device.

use crate::format;
use ash::vk;

/// What the device can hold: its largest 2D image side and its device-local memory.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MemoryLimits {
    /// `maxImageDimension2D`.
    pub max_image_dimension_2d: u32,
    /// Size of the largest device-local heap, in bytes.
    pub heap_bytes: u64,
    /// That heap's budget for this process (`VK_EXT_memory_budget`), where the device has
    /// the extension.
    pub budget_bytes: Option<u64>,
}

impl MemoryLimits {
    /// The bytes this process may use: the budget where known, else the heap size.
    pub fn available(&self) -> u64 {
        self.budget_bytes.unwrap_or(self.heap_bytes)
    }

    /// What [`MemoryLimits::available`] is, in words ("memory budget" or "heap").
    pub fn source(&self) -> &'static str {
        match self.budget_bytes {
            Some(_) => "memory budget",
            None => "heap",
        }
    }
}

/// Reads the limits of `physical`; `budget_ext`: the device has `VK_EXT_memory_budget`.
pub(crate) fn query_limits(
    instance: &ash::Instance,
    physical: vk::PhysicalDevice,
    properties: &vk::PhysicalDeviceProperties,
    budget_ext: bool,
) -> MemoryLimits {
    let mut budget = vk::PhysicalDeviceMemoryBudgetPropertiesEXT::default();
    let mut memory = vk::PhysicalDeviceMemoryProperties2::default();
    if budget_ext {
        memory = memory.push_next(&mut budget);
    }
    // SAFETY: `physical` comes from `instance`; the chain holds a structure of an extension
    // the physical device supports.
    unsafe { instance.get_physical_device_memory_properties2(physical, &mut memory) };
    let props = memory.memory_properties;
    let heaps = &props.memory_heaps[..props.memory_heap_count as usize];
    let heap = heaps
        .iter()
        .enumerate()
        .filter(|(_, h)| h.flags.contains(vk::MemoryHeapFlags::DEVICE_LOCAL))
        .max_by_key(|(_, h)| h.size)
        .or_else(|| heaps.iter().enumerate().max_by_key(|(_, h)| h.size));
    let (index, heap_bytes) = heap.map_or((0, 0), |(i, h)| (i, h.size));
    MemoryLimits {
        max_image_dimension_2d: properties.limits.max_image_dimension2_d,
        heap_bytes,
        budget_bytes: (budget_ext && heap_bytes > 0)
            .then(|| budget.heap_budget[index])
            .filter(|&b| b > 0),
    }
}

/// Bytes a texel of `format` occupies in device memory: [`format::texel_size`], except that
/// a combined depth/stencil format holds its stencil too (`D32_SFLOAT_S8_UINT`: 8 bytes, as
/// drivers store it padded). Formats sumi does not know count 16 bytes.
pub fn memory_texel_size(format: vk::Format) -> u32 {
    match format {
        vk::Format::D32_SFLOAT_S8_UINT => 8,
        f => format::texel_size(f).unwrap_or(16),
    }
}

/// One transient image of a frame, as the estimate counts it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct EstimatedImage {
    /// The graph resource name.
    pub name: String,
    /// Its format.
    pub format: vk::Format,
    /// Width.
    pub width: u32,
    /// Height.
    pub height: u32,
    /// Device memory it needs: width x height x [`memory_texel_size`].
    pub bytes: u64,
}

/// The device memory one frame allocates for itself (not the scene's buffers and textures).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct MemoryEstimate {
    /// Every transient image the frame uses.
    pub images: Vec<EstimatedImage>,
    /// Transient buffers, in bytes.
    pub buffer_bytes: u64,
    /// Readback buffers (host-visible copies of what the frame reads back), in bytes.
    pub readback_bytes: u64,
    /// Bytes the images need once those not read back share memory by their lifetimes,
    /// as the executor places them (`GraphExecutor::alias_memory`); the read-back images
    /// count whole (a CPU device reads them in place, in memory of their own).
    pub shared_image_bytes: u64,
}

impl MemoryEstimate {
    /// Bytes of all transient images.
    pub fn image_bytes(&self) -> u64 {
        self.images.iter().map(|i| i.bytes).sum()
    }

    /// Bytes of everything: images (sharing memory as the executor places them), buffers
    /// and readbacks.
    pub fn total(&self) -> u64 {
        self.shared_image_bytes + self.buffer_bytes + self.readback_bytes
    }

    /// The image with the longest side.
    pub fn largest_image(&self) -> Option<&EstimatedImage> {
        self.images.iter().max_by_key(|i| i.width.max(i.height))
    }
}

/// Why a frame does not fit the device.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum BudgetError {
    /// An image side exceeds `maxImageDimension2D`.
    #[error(
        "image {image:?} would be {width}x{height}, above the device's maxImageDimension2D of {limit}"
    )]
    Dimension {
        /// The image.
        image: String,
        /// Its width.
        width: u32,
        /// Its height.
        height: u32,
        /// `maxImageDimension2D`.
        limit: u32,
    },
    /// The frame's memory and what is already resident exceed the heap (or budget).
    #[error(
        "the frame needs an estimated {} of device memory; the device {source_name} holds {}{}",
        size_text(*needed),
        size_text(*available),
        resident_text(*resident)
    )]
    Memory {
        /// The frame's estimate, in bytes.
        needed: u64,
        /// The heap size or budget, in bytes.
        available: u64,
        /// Bytes already allocated outside the frame (scene buffers and textures).
        resident: u64,
        /// "heap" or "memory budget".
        source_name: &'static str,
    },
}

fn resident_text(resident: u64) -> String {
    match resident {
        0 => String::new(),
        r => format!(", of which the scene already uses {}", size_text(r)),
    }
}

/// Checks that every image of `estimate` fits `maxImageDimension2D` and that the estimate
/// plus `resident` bytes (the scene's own buffers and textures) fit the heap or budget.
pub fn check_budget(
    estimate: &MemoryEstimate,
    limits: &MemoryLimits,
    resident: u64,
) -> Result<(), BudgetError> {
    if let Some(big) = estimate.largest_image() {
        if big.width.max(big.height) > limits.max_image_dimension_2d {
            return Err(BudgetError::Dimension {
                image: big.name.clone(),
                width: big.width,
                height: big.height,
                limit: limits.max_image_dimension_2d,
            });
        }
    }
    let needed = estimate.total();
    let available = limits.available();
    if needed.saturating_add(resident) > available {
        return Err(BudgetError::Memory {
            needed,
            available,
            resident,
            source_name: limits.source(),
        });
    }
    Ok(())
}

/// A byte count for people: `4.1 GiB`, `37.5 MiB`, `12 KiB`.
pub fn size_text(bytes: u64) -> String {
    const KIB: f64 = 1024.0;
    let b = bytes as f64;
    if b >= KIB * KIB * KIB {
        format!("{:.1} GiB", b / (KIB * KIB * KIB))
    } else if b >= KIB * KIB {
        format!("{:.1} MiB", b / (KIB * KIB))
    } else {
        format!("{:.0} KiB", (b / KIB).ceil())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image(name: &str, format: vk::Format, width: u32, height: u32) -> EstimatedImage {
        EstimatedImage {
            name: name.into(),
            format,
            width,
            height,
            bytes: u64::from(width) * u64::from(height) * u64::from(memory_texel_size(format)),
        }
    }

    const LAVAPIPE: MemoryLimits = MemoryLimits {
        max_image_dimension_2d: 16384,
        heap_bytes: 2 << 30,
        budget_bytes: None,
    };

    #[test]
    fn texel_sizes_count_the_stencil_of_combined_formats() {
        assert_eq!(memory_texel_size(vk::Format::D32_SFLOAT_S8_UINT), 8);
        assert_eq!(memory_texel_size(vk::Format::D32_SFLOAT), 4);
        assert_eq!(memory_texel_size(vk::Format::R16G16B16A16_SFLOAT), 8);
        assert_eq!(memory_texel_size(vk::Format::R8_UNORM), 1);
    }

    #[test]
    fn a_frame_over_the_heap_is_refused_with_the_estimate_and_the_heap() {
        let estimate = MemoryEstimate {
            images: vec![image("hdr", vk::Format::R16G16B16A16_SFLOAT, 16384, 16384)],
            buffer_bytes: 0,
            readback_bytes: 16384 * 16384 * 8,
            shared_image_bytes: 16384 * 16384 * 8,
        };
        assert_eq!(estimate.total(), 4 << 30);
        let e = check_budget(&estimate, &LAVAPIPE, 0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "the frame needs an estimated 4.0 GiB of device memory; the device heap holds 2.0 GiB"
        );
        let small = MemoryEstimate {
            images: vec![image("hdr", vk::Format::R16G16B16A16_SFLOAT, 1024, 1024)],
            shared_image_bytes: 1024 * 1024 * 8,
            ..Default::default()
        };
        assert!(check_budget(&small, &LAVAPIPE, 1 << 30).is_ok());
        let e = check_budget(&small, &LAVAPIPE, (2 << 30) - 1024).unwrap_err();
        assert!(e.to_string().contains("the scene already uses"), "{e}");
    }

    #[test]
    fn a_side_over_the_limit_is_refused_naming_the_image() {
        let estimate = MemoryEstimate {
            images: vec![image("gbuffer color", vk::Format::R8G8B8A8_UNORM, 32768, 8)],
            ..Default::default()
        };
        let e = check_budget(&estimate, &LAVAPIPE, 0).unwrap_err();
        assert!(matches!(e, BudgetError::Dimension { limit: 16384, .. }));
        assert!(e.to_string().contains("\"gbuffer color\""), "{e}");
        let budgeted = MemoryLimits {
            budget_bytes: Some(1 << 20),
            ..LAVAPIPE
        };
        assert_eq!(budgeted.available(), 1 << 20);
        assert_eq!(budgeted.source(), "memory budget");
    }

    #[test]
    fn sizes_read_in_the_largest_unit() {
        assert_eq!(size_text(4_402_341_478), "4.1 GiB");
        assert_eq!(size_text(3 << 20), "3.0 MiB");
        assert_eq!(size_text(1000), "1 KiB");
    }
}
