//! Extensions a file uses that this loader does not read: listed on the scene and logged,
//! never fatal (the required ones are refused by the JSON check before this).

use super::{Ctx, SUPPORTED_REQUIRED};
use crate::scene::{Avatar, VrmVersion};
use gltf::json::Root;

/// Extensions read besides those of [`SUPPORTED_REQUIRED`].
const READ_TOO: &[&str] = &[
    "VRM",
    "VRMC_vrm",
    "VRMC_springBone",
    "VRMC_springBone_extended_collider",
    "VRMC_node_constraint",
    // Read by `load_vrma` (a VRMA clip is a glTF file with this extension).
    "VRMC_vrm_animation",
];

/// The `extensionsUsed` entries not read, each logged with `tracing::warn!`. `VRM` counts
/// as not read when a `VRMC_vrm` avatar was read instead.
pub(crate) fn extensions(root: &Root, avatar: Option<&Avatar>, ctx: &Ctx) -> Vec<String> {
    let v1 = avatar.is_some_and(|a| a.version == VrmVersion::V1);
    let mut out: Vec<String> = Vec::new();
    for ext in &root.extensions_used {
        let read = SUPPORTED_REQUIRED.contains(&ext.as_str()) || READ_TOO.contains(&ext.as_str());
        if (read && !(v1 && ext == "VRM")) || out.contains(ext) {
            continue;
        }
        tracing::warn!(
            "{}: extension {ext} is not read by sumi; ignored",
            ctx.path.display()
        );
        out.push(ext.clone());
    }
    out
}
