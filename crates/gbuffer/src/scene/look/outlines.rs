//! A look file's `[[outlines]]` entries: which outlines the matched materials get (hull,
//! post, both or none) and the hull's width and colour.

use super::material_names;
use super::schema::{LookOutline, StyleName, WidthModeName};
use crate::scene::{OutlineOverride, OutlineStyle, OutlineWidthMode, Scene};
use glam::Vec3;

/// Widest hull: 1 m in world mode, the whole image height in screen mode.
const MAX_HULL_WIDTH: f32 = 1.0;

/// Checks one entry's numbers and turns it into an override.
fn entry_override(entry: &LookOutline) -> Result<OutlineOverride, String> {
    if let Some(w) = entry.width {
        if !w.is_finite() || !(0.0..=MAX_HULL_WIDTH).contains(&w) {
            return Err(format!(
                "width = {w} is outside 0..={MAX_HULL_WIDTH} (metres in world mode, a fraction of the image height in screen mode)"
            ));
        }
    }
    if let Some(c) = entry.color {
        if c.iter().any(|v| !v.is_finite() || *v < 0.0) {
            return Err(format!("color = {c:?} must be finite and not negative"));
        }
    }
    Ok(OutlineOverride {
        style: match entry.style {
            StyleName::None => OutlineStyle::None,
            StyleName::Post => OutlineStyle::Post,
            StyleName::Hull => OutlineStyle::Hull,
            StyleName::Both => OutlineStyle::Both,
        },
        width_mode: entry.width_mode.map(|m| match m {
            WidthModeName::World => OutlineWidthMode::WorldCoordinates,
            WidthModeName::Screen => OutlineWidthMode::ScreenCoordinates,
        }),
        width: entry.width,
        color: entry.color.map(Vec3::from_array),
    })
}

/// Applies `entries` in order (a later entry replaces an earlier one's choice for the
/// materials both match). A glob that matches no material is an error, as in
/// `[[materials]]`.
pub(super) fn apply(scene: &mut Scene, entries: &[LookOutline]) -> Result<(), String> {
    for (i, entry) in entries.iter().enumerate() {
        let what = |p: String| format!("outlines[{i}]: {p}");
        let glob = globset::Glob::new(&entry.pattern)
            .map_err(|e| what(format!("bad glob {:?}: {e}", entry.pattern)))?
            .compile_matcher();
        let choice = entry_override(entry).map_err(what)?;
        let mut matched = false;
        for m in scene
            .materials
            .iter_mut()
            .filter(|m| glob.is_match(&m.name))
        {
            m.outline_override = Some(choice);
            matched = true;
        }
        if !matched {
            return Err(what(format!(
                "match {:?} matches no material; the materials are {}",
                entry.pattern,
                material_names(scene)
            )));
        }
    }
    Ok(())
}
