//! VRM 0.x materials on load: the root `VRM.materialProperties` entries, matched to the glTF
//! materials, decide each material's look. `VRM/MToon` is migrated to MToon 1.0 (and
//! overwrites the glTF fallback), `VRM/Unlit*` makes the glTF material unlit with the
//! shader's alpha mode, `VRM_USE_GLTFSHADER` and unknown shaders keep the glTF material.
//! The rules and their sources are in `docs/mtoon-import.md`.

mod convert;
mod mtoon;
mod props;
mod queue;

use super::Ctx;
use crate::scene::{AlphaMode, Material, SceneError};
use gltf::json;
use mtoon::RenderMode;
use props::Entry;
use queue::QueueMap;
use std::collections::HashMap;
use std::path::Path;

/// Applies the file's `VRM.materialProperties`, if any, to `materials` (the glTF materials,
/// in order).
pub(crate) fn migrate(
    root: &json::Root,
    materials: &mut [Material],
    texture_count: usize,
    ctx: &Ctx,
) -> Result<(), SceneError> {
    let Some(list) = root
        .extensions
        .as_ref()
        .and_then(|e| e.others.get("VRM"))
        .and_then(|vrm| vrm.get("materialProperties"))
    else {
        return Ok(());
    };
    let Some(list) = list.as_array() else {
        return Err(ctx.content("VRM.materialProperties: expected an array"));
    };
    let entries = list
        .iter()
        .enumerate()
        .map(|(i, v)| Entry::parse(i, v, texture_count, ctx))
        .collect::<Result<Vec<_>, _>>()?;
    let gltf_names: Vec<Option<&str>> = root.materials.iter().map(|m| m.name.as_deref()).collect();
    let entry_names: Vec<Option<&str>> = entries.iter().map(|e| e.name.as_deref()).collect();
    let targets = match_entries(&entry_names, &gltf_names, ctx.path);

    let mut modes = Vec::with_capacity(entries.len());
    for e in &entries {
        modes.push(match e.shader.as_deref() {
            Some("VRM/MToon") => Some(RenderMode::of(e, ctx)?),
            _ => None,
        });
    }
    let queues = QueueMap::new(entries.iter().zip(&modes).filter_map(|(e, mode)| {
        let mode = (*mode)?;
        Some((
            mode.group()?,
            e.render_queue.unwrap_or(mode.default_queue()),
        ))
    }));
    if queues.overflows() {
        tracing::warn!(
            "{}: VRM.materialProperties use more than 10 transparent render queues; MToon 1.0 \
             orders at most 10, the last ones share an offset",
            ctx.path.display()
        );
    }

    for ((entry, target), mode) in entries.iter().zip(targets).zip(modes) {
        let Some(target) = target else { continue };
        let m = &mut materials[target];
        if let Some(mode) = mode {
            mtoon::migrate(entry, mode, &queues, m, ctx)?;
            continue;
        }
        let unlit_mode = match entry.shader.as_deref() {
            Some("VRM_USE_GLTFSHADER") => continue,
            Some("VRM/UnlitTexture") => AlphaMode::Opaque,
            Some("VRM/UnlitCutout") => AlphaMode::Mask,
            Some("VRM/UnlitTransparent" | "VRM/UnlitTransparentZWrite") => AlphaMode::Blend,
            other => {
                tracing::warn!(
                    "{}: {}: unknown shader {other:?}; using the glTF material",
                    ctx.path.display(),
                    entry.label
                );
                continue;
            }
        };
        m.unlit = true;
        m.mtoon = None;
        m.alpha_mode = unlit_mode;
        if unlit_mode == AlphaMode::Mask {
            m.alpha_cutoff = entry.float("_Cutoff", m.alpha_cutoff);
        }
    }
    Ok(())
}

/// The glTF material of each entry. By name when every entry's name names exactly one
/// glTF material and no two entries share one; otherwise by index (what UniVRM and
/// three-vrm do), with a warning when the names disagree.
fn match_entries(
    entries: &[Option<&str>],
    gltf: &[Option<&str>],
    path: &Path,
) -> Vec<Option<usize>> {
    let file = path.display();
    // Name counts and first positions, computed once: linear in the lists, not quadratic.
    fn tally<'n>(names: &[Option<&'n str>]) -> HashMap<&'n str, (usize, usize)> {
        let mut map: HashMap<&str, (usize, usize)> = HashMap::new();
        for (i, n) in names.iter().enumerate() {
            if let Some(n) = n {
                map.entry(*n).or_insert((0, i)).0 += 1;
            }
        }
        map
    }
    let (in_gltf, in_entries) = (tally(gltf), tally(entries));
    let unique =
        |map: &HashMap<&str, (usize, usize)>, n: &str| map.get(n).is_some_and(|c| c.0 == 1);
    let by_name = !entries.is_empty()
        && entries
            .iter()
            .all(|e| e.is_some_and(|n| unique(&in_gltf, n) && unique(&in_entries, n)));
    if by_name {
        let targets: Vec<Option<usize>> = entries
            .iter()
            .map(|e| e.and_then(|n| in_gltf.get(n)).map(|c| c.1))
            .collect();
        if targets.iter().enumerate().any(|(i, t)| *t != Some(i)) {
            tracing::warn!(
                "{file}: VRM.materialProperties are not in glTF material order; matched by \
                 name (UniVRM and three-vrm match by index)"
            );
        }
        return targets;
    }
    if entries.iter().zip(gltf).any(|(e, g)| e != g) {
        tracing::warn!(
            "{file}: VRM.materialProperties names do not match the glTF materials' names; \
             matched by index"
        );
    }
    (0..entries.len())
        .map(|i| {
            if i < gltf.len() {
                Some(i)
            } else {
                tracing::warn!(
                    "{file}: VRM.materialProperties[{i}] has no glTF material ({} materials); \
                     ignored",
                    gltf.len()
                );
                None
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matching() {
        let path = Path::new("test.vrm");
        let (a, b, c) = (Some("A"), Some("B"), Some("C"));
        // Same order.
        assert_eq!(match_entries(&[a, b], &[a, b], path), [Some(0), Some(1)]);
        // Permuted: by name.
        assert_eq!(match_entries(&[b, a], &[a, b], path), [Some(1), Some(0)]);
        // A name missing from the glTF materials: by index.
        assert_eq!(match_entries(&[c, a], &[a, b], path), [Some(0), Some(1)]);
        // Duplicate glTF names: by index, extra entries dropped.
        assert_eq!(
            match_entries(&[a, b, c], &[a, a], path),
            [Some(0), Some(1), None]
        );
        // Unnamed entries: by index.
        assert_eq!(
            match_entries(&[None, None], &[a, b], path),
            [Some(0), Some(1)]
        );
    }
}
