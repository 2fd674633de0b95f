//! Loading glTF 2.0 (`.gltf` with separate or `data:` resources), GLB and VRM files into a
//! [`Scene`], then applying an optional look file.
//!
//! The file is parsed and schema-checked by `gltf-json`; everything else (buffers, images,
//! accessors, hierarchy) is resolved here with checked code, because the input is hostile
//! until proven otherwise.

mod accessor;
mod animation;
mod buffers;
mod glb;
mod ignored;
pub(crate) mod image;
pub(crate) mod material;
mod mesh;
mod morph;
mod mtoon_ext;
mod mtoon_v0;
mod nodes;
mod skin;
mod tangents;
pub(crate) mod toon_ext;
pub(crate) mod uri;
mod vrm;
mod vrma;
mod weights;

use crate::scene::{Limits, Material, Scene, SceneError};
use gltf::json;
use std::path::Path;
use uri::Origin;
pub use vrma::load_vrma;

/// Extensions this loader understands when a file lists them in `extensionsRequired`.
const SUPPORTED_REQUIRED: &[&str] = &[
    "KHR_lights_punctual",
    "KHR_materials_unlit",
    "KHR_texture_transform",
    "KHR_materials_emissive_strength",
    toon_ext::EXTENSION,
    mtoon_ext::EXTENSION,
    mtoon_ext::EMISSIVE_MULTIPLIER,
];

/// Loads the glTF/GLB/VRM file at `path`, then the look file `look` if given.
///
/// Every URI must be a `data:` URI or a relative path inside the model's folder; sizes are
/// capped by `limits`. Errors name the file and the glTF object at fault.
pub fn load(path: &Path, look: Option<&Path>, limits: &Limits) -> Result<Scene, SceneError> {
    let mut scene = load_gltf(path, limits)?;
    match look {
        Some(look) => crate::scene::look::apply_look(&mut scene, look, limits)?,
        None => {
            if let Some(problem) = unresolved_head(&scene) {
                return Err(SceneError::Content {
                    path: path.to_path_buf(),
                    problem,
                });
            }
        }
    }
    Ok(scene)
}

/// A toon material that names a head the scene does not have, as a message.
pub(crate) fn unresolved_head(scene: &Scene) -> Option<String> {
    scene.materials.iter().find_map(|m| {
        let name = m.toon.as_ref()?.head.as_ref()?;
        if scene.heads.iter().any(|h| &h.name == name) {
            return None;
        }
        let known: Vec<&str> = scene.heads.iter().map(|h| h.name.as_str()).collect();
        Some(format!(
            "material {:?} names head {name:?}, but the scene's heads are {known:?}",
            m.name
        ))
    })
}

/// What every part of the loader needs: the file, where its references resolve, the caps.
pub(crate) struct Ctx<'a> {
    /// The model file.
    pub path: &'a Path,
    /// Where its URIs resolve.
    pub origin: Origin,
    /// Size caps.
    pub limits: &'a Limits,
}

impl Ctx<'_> {
    /// A content error on the model file.
    pub fn content(&self, problem: impl Into<String>) -> SceneError {
        SceneError::Content {
            path: self.path.to_path_buf(),
            problem: problem.into(),
        }
    }

    /// A size-cap error on the model file.
    pub fn too_large(&self, problem: impl Into<String>) -> SceneError {
        SceneError::TooLarge {
            path: self.path.to_path_buf(),
            problem: problem.into(),
        }
    }
}

/// A glTF object's label for messages: `"material 3 (Face)"` or `"material 3"`.
pub(crate) fn label(kind: &str, index: usize, name: Option<&str>) -> String {
    match name {
        Some(name) => format!("{kind} {index} ({name})"),
        None => format!("{kind} {index}"),
    }
}

fn load_gltf(path: &Path, limits: &Limits) -> Result<Scene, SceneError> {
    load_gltf_and_root(path, limits).map(|(scene, _)| scene)
}

/// [`load_gltf`], also handing back the parsed JSON (for extensions `Scene` does not keep).
pub(crate) fn load_gltf_and_root(
    path: &Path,
    limits: &Limits,
) -> Result<(Scene, json::Root), SceneError> {
    let data = uri::read_capped(path, limits, None)?;
    let ctx = Ctx {
        path,
        origin: Origin::of(path)?,
        limits,
    };
    let (json_bytes, bin) = if glb::is_glb(&data) {
        let glb = glb::split(&data, path)?;
        (glb.json, glb.bin)
    } else {
        (&data[..], None)
    };
    let root = parse_json(json_bytes, &ctx)?;
    let buffers = buffers::resolve(&root, bin, &ctx)?;
    let images = image::decode_gltf_images(&root, &buffers, &ctx)?;
    let textures = material::textures(&root, &ctx)?;
    let mut materials = material::materials(&root, &ctx)?;
    let default_material = materials.len();
    let accessors = accessor::Accessors {
        root: &root,
        buffers: &buffers,
        ctx: &ctx,
    };
    let skins = skin::skins(&root, &accessors, &ctx)?;
    let joint_bounds = skin::joint_bounds(&root, &skins, &ctx)?;
    let built = mesh::build(
        &root,
        &buffers,
        &materials,
        default_material,
        &joint_bounds,
        &ctx,
    )?;
    if built.uses_default_material {
        materials.push(Material::default());
    }
    let has_targets = built.primitives.iter().any(|p| !p.targets.is_empty());
    let names = if has_targets {
        morph::target_names(json_bytes)
    } else {
        Vec::new()
    };
    let meshes = morph::meshes(&root, &built.by_mesh, &built.primitives, names, &ctx)?;
    let placed = nodes::place(
        &root,
        &nodes::Content {
            meshes: &meshes,
            primitives: &built.primitives,
            skins: &skins,
        },
        &ctx,
    )?;
    let animations = animation::animations(&root, &accessors, &placed.nodes, &meshes, &ctx)?;
    let heads = toon_ext::heads(&root, &ctx)?;
    let avatar = vrm::avatar(&root, &placed.nodes, &ctx)?;
    let spring_bones = vrm::spring_bones(&root, &placed.nodes, avatar.as_ref(), &ctx)?;
    let node_constraints = vrm::constraints(&root, &placed.nodes, &ctx)?;
    let ignored_extensions = ignored::extensions(&root, avatar.as_ref(), &ctx);
    let scene = Scene {
        source: path.to_path_buf(),
        primitives: built.primitives,
        instances: placed.instances,
        nodes: placed.nodes,
        meshes,
        skins,
        animations,
        materials,
        textures,
        images,
        cameras: placed.cameras,
        lights: placed.lights,
        heads,
        bounds: placed.bounds,
        // VRM 0.x avatars face -Z; VRM 1.0 (read in preference when a file has both) +Z.
        front: match &avatar {
            Some(a) if matches!(a.version, crate::scene::VrmVersion::V0 { .. }) => {
                glam::Vec3::NEG_Z
            }
            Some(_) => glam::Vec3::Z,
            None if root.extensions_used.iter().any(|e| e == "VRM") => glam::Vec3::NEG_Z,
            None => glam::Vec3::Z,
        },
        avatar,
        spring_bones,
        node_constraints,
        ignored_extensions,
    };
    Ok((scene, root))
}

/// Parses and schema-checks the JSON. This is what `gltf::Gltf::from_slice` does, minus its
/// GLB framing (see [`glb`]), plus a pre-check of what its validation indexes unchecked, and
/// with `extensionsRequired` checked against this loader rather than the `gltf` crate.
fn parse_json(bytes: &[u8], ctx: &Ctx) -> Result<json::Root, SceneError> {
    use json::validation::Validate;
    let format = |problem: String| SceneError::Format {
        path: ctx.path.to_path_buf(),
        problem,
    };
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let root: json::Root = match serde_json::from_slice(bytes) {
        Ok(root) => root,
        Err(e) => without_nodeless_channels(bytes).ok_or_else(|| format(format!("JSON: {e}")))?,
    };
    precheck(&root, ctx)?;
    let mut errors = Vec::new();
    root.validate(&root, json::Path::new, &mut |path, error| {
        errors.push((path(), error))
    });
    // Required extensions are checked below, against what this loader supports. Custom
    // attributes (`_NAME`) parse as invalid semantics without gltf's `extras` feature; they
    // are valid glTF and never read, so they are not errors.
    errors.retain(|(path, _)| {
        !path.as_str().starts_with("extensionsRequired")
            && !path.as_str().contains("<invalid semantic name>")
    });
    if !errors.is_empty() {
        let mut list: Vec<String> = errors
            .iter()
            .take(8)
            .map(|(path, error)| format!("{path}: {error}"))
            .collect();
        if errors.len() > 8 {
            list.push(format!("and {} more", errors.len() - 8));
        }
        return Err(format(format!("schema: {}", list.join("; "))));
    }
    for ext in &root.extensions_required {
        if !SUPPORTED_REQUIRED.contains(&ext.as_str()) {
            let hint = match ext.as_str() {
                "KHR_mesh_quantization" => " (quantized vertex attributes)",
                "KHR_draco_mesh_compression" | "EXT_meshopt_compression" => {
                    " (compressed geometry)"
                }
                _ => "",
            };
            return Err(format(format!(
                "requires extension {ext}{hint}, which sumi does not support"
            )));
        }
    }
    Ok(root)
}

/// The document parsed again with every animation channel that has no `target.node`
/// removed: glTF allows such channels (an extension gives their target) and they animate
/// nothing here, but `gltf-json` requires the field. `None` when that does not help.
fn without_nodeless_channels(bytes: &[u8]) -> Option<json::Root> {
    let mut value: serde_json::Value = serde_json::from_slice(bytes).ok()?;
    let mut removed = false;
    for animation in value.get_mut("animations")?.as_array_mut()? {
        if let Some(channels) = animation.get_mut("channels").and_then(|c| c.as_array_mut()) {
            let before = channels.len();
            channels.retain(|c| c.get("target").is_none_or(|t| t.get("node").is_some()));
            removed |= channels.len() != before;
        }
    }
    if !removed {
        return None;
    }
    serde_json::from_value(value).ok()
}

/// Checks what `gltf-json`'s own validation would index without a bound check (a
/// primitive's POSITION accessor).
fn precheck(root: &json::Root, ctx: &Ctx) -> Result<(), SceneError> {
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            for (semantic, accessor) in &primitive.attributes {
                if accessor.value() >= root.accessors.len() {
                    let semantic = match semantic {
                        json::validation::Checked::Valid(s) => s.to_string(),
                        json::validation::Checked::Invalid => "?".into(),
                    };
                    return Err(ctx.content(format!(
                        "{} primitive {p}: attribute {semantic} names accessor {}, but the file \
                         has {} accessors",
                        label("mesh", m, mesh.name.as_deref()),
                        accessor.value(),
                        root.accessors.len()
                    )));
                }
            }
        }
    }
    Ok(())
}
