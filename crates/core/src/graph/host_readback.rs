//! In-place readbacks on a CPU device: a read-back colour image is rendered into linear,
//! mapped memory and the host reads its texels there, with no copy to a readback buffer.
//!
//! On a CPU implementation (lavapipe) every image already lives in host memory and linear
//! tiling is its native layout, so the copy that a readback records is a plain memcpy of the
//! whole image on the queue's one thread (2.5 ms for a 1080p RGBA16F frame) plus a second
//! buffer of the image's size. A GPU keeps the copy: rendering to linear memory there is slow.

use super::access::Access;
use super::builder::{RenderGraph, ResourceKind};
use crate::device::Device;
use crate::format;
use ash::vk;
use std::collections::HashMap;

/// Per resource: whether its readback is served in place this frame.
pub(crate) type InPlace = Vec<bool>;

/// Which readbacks of `graph` may be read in place on `device`, before usage is known: a
/// whole-image readback of a transient colour image that no later pass touches and nothing
/// else reads back. Their readback passes are switched to [`Access::HostRead`]; with
/// `allow` false every readback is a copy.
pub(crate) fn plan(device: &Device, graph: &mut RenderGraph<'_>, allow: bool) -> InPlace {
    let mut in_place = vec![false; graph.resources.len()];
    if !allow || device.properties.device_type != vk::PhysicalDeviceType::CPU {
        set_accesses(graph, &in_place);
        return in_place;
    }
    let mut readbacks_of = vec![0u32; graph.resources.len()];
    for &(resource, _) in &graph.readbacks {
        readbacks_of[resource.0 as usize] += 1;
    }
    for (index, pass) in graph.passes.iter().enumerate() {
        let Some(id) = pass.readback else { continue };
        let (resource, region) = graph.readbacks[id.0];
        let r = resource.0 as usize;
        let colour = match &graph.resources[r].kind {
            ResourceKind::TransientImage(t) => {
                format::primary_aspect(t.format) == vk::ImageAspectFlags::COLOR
            }
            _ => false,
        };
        let used_later = graph.passes[index + 1..]
            .iter()
            .any(|p| p.uses.iter().any(|u| u.resource == resource));
        in_place[r] = colour && region.is_none() && readbacks_of[r] == 1 && !used_later;
    }
    set_accesses(graph, &in_place);
    in_place
}

/// Gives every readback pass the access its resource's plan needs.
pub(crate) fn set_accesses(graph: &mut RenderGraph<'_>, in_place: &InPlace) {
    for pass in &mut graph.passes {
        if pass.readback.is_none() {
            continue;
        }
        for u in &mut pass.uses {
            u.access = if in_place[u.resource.0 as usize] {
                Access::HostRead
            } else {
                Access::TransferSrc
            };
        }
    }
}

/// Whether linear images of `format` support `usage` on `device` (cached per pair).
pub(crate) fn linear_supported(
    device: &Device,
    cache: &mut HashMap<(vk::Format, vk::ImageUsageFlags), bool>,
    format: vk::Format,
    usage: vk::ImageUsageFlags,
) -> bool {
    *cache.entry((format, usage)).or_insert_with(|| {
        // SAFETY: valid instance and physical device.
        unsafe {
            device
                .instance()
                .get_physical_device_image_format_properties(
                    device.physical,
                    format,
                    vk::ImageType::TYPE_2D,
                    vk::ImageTiling::LINEAR,
                    usage,
                    vk::ImageCreateFlags::empty(),
                )
                .is_ok()
        }
    })
}

/// Tightly packed rows from `texels` laid out with `pitch` bytes per row.
pub(crate) fn pack_rows(texels: &[u8], pitch: usize, row_bytes: usize, rows: usize) -> Vec<u8> {
    let mut packed = Vec::with_capacity(row_bytes * rows);
    for row in texels.chunks(pitch.max(1)).take(rows) {
        packed.extend_from_slice(&row[..row_bytes.min(row.len())]);
    }
    packed
}

#[cfg(test)]
mod tests {
    use super::pack_rows;

    #[test]
    fn pack_rows_drops_the_padding_of_each_row() {
        let texels = [1, 2, 3, 0, 4, 5, 6, 0, 7, 8, 9];
        assert_eq!(pack_rows(&texels, 4, 3, 3), [1, 2, 3, 4, 5, 6, 7, 8, 9]);
        assert_eq!(pack_rows(&texels, 4, 3, 2), [1, 2, 3, 4, 5, 6]);
    }
}
