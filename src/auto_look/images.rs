//! The automatic look's images: a face shadow map baked from each face material's mesh and
//! a hair highlight band from each hair material's mesh (only where the model has none).

use super::ramps::{mtoon_ramps, RAMP_WIDTH};
use image::ImageEncoder;
use std::collections::HashMap;
use sumi_bake::face_mesh::{bake_face_from_mesh, FaceMeshOptions, FaceMeshReport};
use sumi_bake::face_mesh::{HeadProxy, HeadSpaceMesh};
use sumi_bake::hair_band::{bake_hair_band, HairBandOptions};
use sumi_gbuffer::scene::auto::{
    head_space_triangles, uv_set_1_user, AutoLook, FaceProjection, HeadFrame, LookImages, Role,
};
use sumi_gbuffer::scene::Scene;

/// Above this share of face texels without a mirror texel the UV layout is reported as
/// asymmetric (the map is mirrored for light from the other side).
const ASYMMETRY_NOTE: f32 = 0.2;

/// One image file of the look.
#[derive(Debug, Clone)]
pub struct MadeImage {
    /// File name, relative to the look file.
    pub file: String,
    /// PNG bytes.
    pub png: Vec<u8>,
}

/// The images made for a look, and what the bakers noticed.
#[derive(Debug, Clone, Default)]
pub struct MadeImages {
    /// Every file.
    pub files: Vec<MadeImage>,
    /// Face maps by material index (file names).
    pub face_maps: HashMap<usize, String>,
    /// Hair bands by material index (file names).
    pub hair_masks: HashMap<usize, String>,
    /// Face maps baked in the head projection, by material index.
    pub face_projections: HashMap<usize, FaceProjection>,
    /// MToon-derived ramps by material index: (atlas file, row, rows).
    pub ramps: HashMap<usize, (String, u32, u32)>,
    /// Notes: bakes that failed or warn, naming the material.
    pub notes: Vec<String>,
}

impl MadeImages {
    /// The file names as the look writer takes them.
    pub fn look_images(&self) -> LookImages {
        LookImages {
            face_maps: self.face_maps.clone(),
            hair_masks: self.hair_masks.clone(),
            face_projections: self.face_projections.clone(),
            ramps: self.ramps.clone(),
        }
    }
}

/// Bakes the face maps and hair bands of `auto`'s face and hair materials; file names start
/// with `prefix`. A material that already has its map in the model gets none; a bake that
/// fails is a note, not an error (the material falls back to another model).
pub fn make_images(scene: &Scene, auto: &AutoLook, prefix: &str) -> MadeImages {
    let mut made = MadeImages::default();
    if let Some((pixels, rows, by_material)) = mtoon_ramps(scene, auto) {
        let file = format!("{prefix}ramps.png");
        match encode_rgba(&pixels, RAMP_WIDTH, rows) {
            Ok(png) => {
                for (m, row) in by_material {
                    made.ramps.insert(m, (file.clone(), row, rows));
                }
                made.files.push(MadeImage { file, png });
            }
            Err(e) => made
                .notes
                .push(format!("ramps: {e}; the built-in ramp is used")),
        }
    }
    let Ok(head) = &auto.head else {
        return made;
    };
    let mut face_proxy = None;
    for m in auto.with_role(Role::Face) {
        let toon = scene.materials[m.material].toon.as_ref();
        let mesh = face_mesh_of(scene, m.material, head);
        let Some(proxy) = HeadProxy::from_face_bounds(&mesh) else {
            made.notes.push(format!(
                "face shadow map of {:?}: its mesh has no extent; drawn with the body model",
                m.name
            ));
            continue;
        };
        face_proxy.get_or_insert(proxy);
        if toon.is_some_and(|t| t.face_sdf.is_some()) {
            continue;
        }
        let baked = bake_face_from_mesh(&mesh, &proxy, &FaceMeshOptions::default());
        let baked = match baked {
            Ok(bake) if unusable_uvs(&bake.report) => {
                let r = &bake.report;
                let why = format!(
                    "its UVs are {} ({} of {} texels shared by two triangles, {:.0}% without a \
                     mirror texel u -> 1 - u)",
                    if r.overlapping_texels * 20 > r.covered_texels {
                        "mirrored"
                    } else {
                        "asymmetric"
                    },
                    r.overlapping_texels,
                    r.covered_texels,
                    r.asymmetry * 100.0
                );
                let material = &scene.materials[m.material];
                match (uv_set_1_user(material), projected(&mesh)) {
                    (None, Some((projection, mesh))) => {
                        made.notes.push(format!(
                            "face shadow map of {:?}: {why}, so it is baked in the head \
                             projection (UV set 1) instead",
                            m.name
                        ));
                        made.face_projections.insert(m.material, projection);
                        bake_face_from_mesh(&mesh, &proxy, &FaceMeshOptions::default())
                    }
                    (slot, _) => {
                        made.notes.push(format!(
                            "face shadow map of {:?}: {why}; the head projection cannot be \
                             used ({}), so light from one side reads a map that does not fit",
                            m.name,
                            slot.map_or("the face has no extent".to_string(), |s| format!(
                                "its {s} reads UV set 1"
                            ))
                        ));
                        Ok(bake)
                    }
                }
            }
            other => other,
        };
        match baked {
            Ok(bake) => match bake.map.to_png16_bytes() {
                Ok(png) => {
                    let file = format!("{prefix}face_map.{}.png", file_safe(&m.name, m.material));
                    made.face_maps.insert(m.material, file.clone());
                    made.files.push(MadeImage { file, png });
                }
                Err(e) => made
                    .notes
                    .push(format!("face shadow map of {:?}: {e}", m.name)),
            },
            Err(e) => made.notes.push(format!(
                "face shadow map of {:?}: not baked ({e}); drawn with the body model",
                m.name
            )),
        }
    }
    for m in auto.with_role(Role::Hair) {
        let toon = scene.materials[m.material].toon.as_ref();
        if toon.is_some_and(|t| t.highlight_mask.is_some()) {
            continue;
        }
        let mesh = face_mesh_of(scene, m.material, head);
        let Some(proxy) = face_proxy.or_else(|| HeadProxy::from_face_bounds(&mesh)) else {
            continue;
        };
        match bake_hair_band(&mesh, &proxy, &HairBandOptions::default())
            .and_then(|b| b.to_png_bytes())
        {
            Ok(png) => {
                let file = format!("{prefix}hair_band.{}.png", file_safe(&m.name, m.material));
                made.hair_masks.insert(m.material, file.clone());
                made.files.push(MadeImage { file, png });
            }
            Err(e) => made.notes.push(format!(
                "hair highlight band of {:?}: not made ({e}); the highlight is unmasked",
                m.name
            )),
        }
    }
    made
}

/// Whether a face's own UVs cannot carry a mirrored face map: many texels shared by two
/// triangles (mirrored halves) or many without a mirror texel.
fn unusable_uvs(r: &FaceMeshReport) -> bool {
    r.overlapping_texels * 20 > r.covered_texels || r.asymmetry > ASYMMETRY_NOTE
}

/// The face mesh with its UVs replaced by the head projection, and the projection.
fn projected(mesh: &HeadSpaceMesh) -> Option<(FaceProjection, HeadSpaceMesh)> {
    let projection = FaceProjection::fit(&mesh.positions)?;
    let mut out = mesh.clone();
    out.uvs = mesh.positions.iter().map(|p| projection.uv(*p)).collect();
    // Only the triangles that face the front: the back of a whole-head mesh projects onto
    // the same texels as the face.
    out.indices = mesh
        .indices
        .chunks_exact(3)
        .filter(|t| {
            let z: f32 = t
                .iter()
                .filter_map(|&i| mesh.normals.get(i as usize))
                .map(|n| n[2])
                .sum();
            z > 0.0
        })
        .flatten()
        .copied()
        .collect();
    Some((projection, out))
}

/// RGBA8 pixels as PNG bytes.
fn encode_rgba(pixels: &[u8], width: u32, height: u32) -> Result<Vec<u8>, image::ImageError> {
    let mut out = Vec::new();
    image::codecs::png::PngEncoder::new(&mut out).write_image(
        pixels,
        width,
        height,
        image::ExtendedColorType::Rgba8,
    )?;
    Ok(out)
}

/// The triangles of `material` in the rest pose and `head`'s space, as the bakers take them.
pub fn face_mesh_of(scene: &Scene, material: usize, head: &HeadFrame) -> HeadSpaceMesh {
    let t = head_space_triangles(scene, material, head);
    HeadSpaceMesh {
        positions: t.positions,
        normals: t.normals,
        uvs: t.uvs,
        indices: t.indices,
    }
}

/// A file-name-safe form of a material name, with its index so names stay unique.
fn file_safe(name: &str, index: usize) -> String {
    let cleaned: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .take(48)
        .collect();
    format!("{index}_{cleaned}")
}
