//! Writes an automatic look as an ordinary, commented look file that a user can edit.

use super::{AutoLook, FaceProjection, MaterialRole, Role};
use crate::scene::{Material, Scene, ToonModel};
use std::collections::HashMap;
use std::fmt::Write;

/// The name of the head frame the automatic look adds.
pub const AUTO_HEAD: &str = "auto_head";

/// Face smoothing the automatic look sets (a soft, one-texel-wide terminator).
const FACE_SMOOTHING: f32 = 0.02;
/// Hair highlight settings of the automatic look.
const HAIR_SHININESS: f32 = 24.0;
const HAIR_EDGES: [f32; 2] = [0.35, 0.55];
const HAIR_INTENSITY: f32 = 0.6;

/// Images made for the look, by material index: file names relative to the look file.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LookImages {
    /// Face shadow maps baked from the face meshes.
    pub face_maps: HashMap<usize, String>,
    /// Hair highlight bands made from the hair meshes.
    pub hair_masks: HashMap<usize, String>,
    /// Face maps baked in the head projection (the face's own UVs were mirrored or
    /// asymmetric), with the projection.
    pub face_projections: HashMap<usize, FaceProjection>,
    /// Ramps made from MToon's shading: (atlas file, row, rows).
    pub ramps: HashMap<usize, (String, u32, u32)>,
}

/// The look file text for `auto` on `scene`. `source` names the model in the header.
/// Keys the model's own toon data already sets (a face map, a highlight mask) are left out,
/// so the model's authored inputs stay; materials without a role get no entry and keep their
/// authored look.
pub fn write_look(scene: &Scene, auto: &AutoLook, images: &LookImages, source: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Automatic toon look for {source}, written by `sumi look --auto`."
    );
    s.push_str(
        "# Each material's role was inferred from its name, the humanoid and the first-person\n\
         # annotations; the reason is above each entry. Edit freely: `model = \"authored\"`\n\
         # keeps a material's own (MToon or glTF) look, `model = \"face\" | \"hair\" |\n\
         # \"eyebrow\" | \"body\"` picks one of sumi's toon models (docs/toon-materials.md).\n",
    );
    for line in auto.fallbacks() {
        let _ = writeln!(s, "# Fallback: {line}");
    }
    let head_ok = match &auto.head {
        Ok(head) => {
            let _ = writeln!(s, "\n# The head frame, from {}.", head.source);
            s.push_str("[[heads]]\n");
            let _ = writeln!(s, "name = {}", quote(AUTO_HEAD));
            let _ = writeln!(s, "node = {}", quote(&head.node_name));
            let _ = writeln!(s, "front = {}", vec3(head.local_front.to_array()));
            let _ = writeln!(s, "right = {}", vec3(head.local_right.to_array()));
            true
        }
        Err(_) => false,
    };
    for m in &auto.materials {
        let Some(role) = m.role else {
            if m.evidence.vertices > 0 {
                let _ = writeln!(
                    s,
                    "\n# {:?}: no role ({}); it keeps its authored look.",
                    m.name, m.reason
                );
            }
            continue;
        };
        let material = &scene.materials[m.material];
        entry(&mut s, m, role, material, images, head_ok);
    }
    s
}

/// One `[[materials]]` entry.
fn entry(
    s: &mut String,
    m: &MaterialRole,
    role: Role,
    material: &Material,
    images: &LookImages,
    head_ok: bool,
) {
    let toon = material.toon.as_ref();
    let _ = writeln!(s, "\n# {:?}: {role} ({}).", m.name, m.reason);
    s.push_str("[[materials]]\n");
    let _ = writeln!(s, "match = {}", quote(&globset::escape(&m.name)));
    let face_map = images.face_maps.get(&m.material);
    let has_face_map = toon.is_some_and(|t| t.face_sdf.is_some()) || face_map.is_some();
    let model = match role {
        Role::Face if head_ok && has_face_map => ToonModel::Face,
        Role::Face => {
            s.push_str("# No face shadow map could be made: drawn with the body model.\n");
            ToonModel::Body
        }
        Role::Hair => ToonModel::Hair,
        Role::Eyebrow | Role::Eyelash => ToonModel::Eyebrow,
        _ => ToonModel::Body,
    };
    let _ = writeln!(s, "model = {}", quote(model_name(model)));
    if model != ToonModel::Hair && toon.is_none_or(|t| t.ramp.is_none()) {
        if let Some((file, row, rows)) = images.ramps.get(&m.material) {
            let _ = writeln!(
                s,
                "ramp = {{ image = {}, row = {row}, rows = {rows} }}  # from its MToon shade colour, shift and toony",
                quote(file)
            );
        }
    }
    if model == ToonModel::Face {
        if toon.is_none_or(|t| t.head.is_none()) {
            let _ = writeln!(s, "head = {}", quote(super::AUTO_HEAD));
        }
        if let Some(file) = face_map {
            let _ = writeln!(s, "face_shadow_map = {}", quote(file));
            let _ = writeln!(s, "face_shadow_smoothing = {FACE_SMOOTHING}");
            if let Some(p) = images.face_projections.get(&m.material) {
                let _ = writeln!(
                    s,
                    "face_shadow_projection = {{ centre = {}, half_size = {} }}",
                    vec3(p.centre),
                    round6(p.half_size)
                );
            }
        }
    }
    if model == ToonModel::Hair && toon.is_none_or(|t| t.highlight_mask.is_none()) {
        if let Some(file) = images.hair_masks.get(&m.material) {
            let _ = writeln!(s, "highlight_mask = {}", quote(file));
        }
        let _ = writeln!(s, "shininess = {HAIR_SHININESS}");
        let _ = writeln!(
            s,
            "highlight_edges = [{}, {}]",
            HAIR_EDGES[0], HAIR_EDGES[1]
        );
        let _ = writeln!(s, "highlight_intensity = {HAIR_INTENSITY}");
    }
    if toon.is_none() {
        if matches!(
            role,
            Role::Eye | Role::Eyebrow | Role::Eyelash | Role::Mouth
        ) {
            // Rim light on eyes and lines reads as a grey halo.
            s.push_str("rim_color = [0.0, 0.0, 0.0]\n");
        }
        if let Some(mtoon) = &material.mtoon {
            let c = mtoon.outline_color.to_array();
            if c.iter().all(|v| v.is_finite() && *v >= 0.0) {
                let _ = writeln!(s, "outline_color = {}", vec3(c));
            }
        }
    }
}

/// The look-file name of a toon model.
fn model_name(model: ToonModel) -> &'static str {
    match model {
        ToonModel::Body => "body",
        ToonModel::Face => "face",
        ToonModel::Hair => "hair",
        ToonModel::Eyebrow => "eyebrow",
    }
}

/// A TOML basic string.
fn quote(text: &str) -> String {
    toml::Value::String(text.to_string()).to_string()
}

fn vec3(v: [f32; 3]) -> String {
    format!("[{}, {}, {}]", round6(v[0]), round6(v[1]), round6(v[2]))
}

/// A number rounded to 6 decimals, written so TOML reads it as a float.
fn round6(x: f32) -> String {
    let r = (x * 1e6).round() / 1e6;
    let r = if r == 0.0 { 0.0 } else { r };
    format!("{r:?}")
}
