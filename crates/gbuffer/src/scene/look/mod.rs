//! Look files: TOML that assigns toon models and inputs to a model's materials by name glob,
//! and head frames by node name, without editing the model. See `docs/toon-materials.md`.

pub mod auto;
mod face_projection;
mod outlines;
mod schema;

use crate::scene::load::{image, material, toon_ext, unresolved_head, uri};
use crate::scene::{
    Filter, Head, Limits, RampRef, SamplerInfo, Scene, SceneError, Texture, TextureRef,
    TextureTransform, ToonMaterial, ToonModel, Wrap,
};
use glam::Vec3;
use schema::{LookFile, LookMaterial, LookModel, LookTexture};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// How many material names an error about a glob lists.
const NAMES_SHOWN: usize = 8;

/// Most `[[heads]]` and most `[[materials]]` entries a look file may have: every material
/// entry's glob is matched against every material, so the count is capped.
pub(crate) const MAX_LOOK_ENTRIES: usize = 4096;

/// Largest look file, in bytes: look files are hand-written, and parsed TOML takes about a
/// hundred times its text in memory, so the general `max_file_bytes` cap is too loose here.
pub(crate) const MAX_LOOK_BYTES: u64 = 4 << 20;

/// Applies the look file at `look_path` to `scene`: head frames, then toon inputs on every
/// material a `[[materials]]` glob matches (later entries override earlier keys; a material
/// that already has toon data from the glTF starts from it). Images the look names are
/// loaded relative to the look file's folder, with the same path rules as model URIs.
pub fn apply_look(scene: &mut Scene, look_path: &Path, limits: &Limits) -> Result<(), SceneError> {
    let look_err = |problem: String| SceneError::Look {
        path: look_path.to_path_buf(),
        problem,
    };
    let look_limits = Limits {
        max_file_bytes: limits.max_file_bytes.min(MAX_LOOK_BYTES),
        ..*limits
    };
    let bytes = uri::read_capped(look_path, &look_limits, None).map_err(|e| match e {
        SceneError::TooLarge { .. } => look_err(format!(
            "the file is over the look-file cap of {MAX_LOOK_BYTES} bytes"
        )),
        other => other,
    })?;
    let text = String::from_utf8(bytes).map_err(|_| look_err("the file is not UTF-8".into()))?;
    let look: LookFile = toml::from_str(&text).map_err(|e| look_err(toml_message(&e, &text)))?;
    let origin = uri::Origin::of(look_path)?;
    for (key, count) in [
        ("heads", look.heads.len()),
        ("materials", look.materials.len()),
        ("outlines", look.outlines.len()),
    ] {
        if count > MAX_LOOK_ENTRIES {
            return Err(look_err(format!(
                "{count} [[{key}]] entries, more than the cap of {MAX_LOOK_ENTRIES}"
            )));
        }
    }

    // Maps built once, so that many heads and nodes cost linear time, not quadratic.
    let mut node_names: HashMap<&str, usize> = HashMap::with_capacity(scene.nodes.len());
    for (i, n) in scene.nodes.iter().enumerate() {
        node_names.entry(n.name.as_str()).or_insert(i);
    }
    let mut resolved = Vec::with_capacity(look.heads.len());
    for (i, h) in look.heads.iter().enumerate() {
        let head = resolve_head(scene, &node_names, h)
            .map_err(|p| look_err(format!("heads[{i}]: {p}")))?;
        resolved.push(head);
    }
    let mut head_at: HashMap<String, usize> = scene
        .heads
        .iter()
        .enumerate()
        .map(|(i, h)| (h.name.clone(), i))
        .collect();
    for head in resolved {
        match head_at.get(&head.name) {
            Some(&at) => scene.heads[at] = head,
            None => {
                head_at.insert(head.name.clone(), scene.heads.len());
                scene.heads.push(head);
            }
        }
    }

    let mut matchers = Vec::with_capacity(look.materials.len());
    for (i, entry) in look.materials.iter().enumerate() {
        let glob = globset::Glob::new(&entry.pattern)
            .map_err(|e| look_err(format!("materials[{i}]: bad glob {:?}: {e}", entry.pattern)))?
            .compile_matcher();
        if !scene.materials.iter().any(|m| glob.is_match(&m.name)) {
            return Err(look_err(format!(
                "materials[{i}]: match {:?} matches no material; the materials are {}",
                entry.pattern,
                material_names(scene)
            )));
        }
        matchers.push(glob);
    }

    let mut loader = Loader {
        origin,
        look_path,
        limits,
        images: HashMap::new(),
        textures: HashMap::new(),
        decoded: scene.images.iter().map(|i| i.rgba8.len() as u64).sum(),
    };
    let mut projections = Vec::new();
    for m in 0..scene.materials.len() {
        let name = scene.materials[m].name.clone();
        let mut merged: Option<LookMaterial> = None;
        let mut patterns = Vec::new();
        for (entry, glob) in look.materials.iter().zip(&matchers) {
            if glob.is_match(&name) {
                patterns.push(entry.pattern.as_str());
                merged
                    .get_or_insert_with(LookMaterial::default)
                    .overlay(entry);
            }
        }
        let Some(merged) = merged else {
            continue;
        };
        if merged.model == Some(LookModel::Authored) {
            // The material keeps what the model file gives it; the entry's other keys are
            // for the toon models and do not apply.
            continue;
        }
        let existing = scene.materials[m].toon.clone();
        let toon = apply_entry(existing, &merged, scene, &mut loader).map_err(|e| match e {
            Failure::Look(p) => look_err(format!(
                "material {name:?} (matched by {}): {p}",
                patterns.join(", ")
            )),
            Failure::Scene(e) => e,
        })?;
        scene.materials[m].toon = Some(toon);
        if let Some(p) = merged.face_shadow_projection {
            projections.push((m, name, p));
        }
    }
    if let Some(problem) = unresolved_head(scene) {
        return Err(look_err(problem));
    }
    for (m, name, p) in projections {
        let projection = auto::FaceProjection {
            centre: p.centre,
            half_size: p.half_size,
        };
        face_projection::apply(scene, m, projection)
            .map_err(|problem| look_err(format!("material {name:?}: {problem}")))?;
    }
    outlines::apply(scene, &look.outlines).map_err(look_err)
}

/// A TOML error as one line: `line L, column C: message`.
pub(crate) fn toml_message(e: &toml::de::Error, text: &str) -> String {
    let message = e.message().trim();
    match e.span() {
        Some(span) => {
            let before = text.get(..span.start).unwrap_or(text);
            let line = before.matches('\n').count() + 1;
            let column = before.len() - before.rfind('\n').map_or(0, |n| n + 1) + 1;
            format!("TOML error at line {line}, column {column}: {message}")
        }
        None => format!("TOML error: {message}"),
    }
}

pub(super) fn material_names(scene: &Scene) -> String {
    let mut names: Vec<String> = scene
        .materials
        .iter()
        .take(NAMES_SHOWN)
        .map(|m| format!("{:?}", m.name))
        .collect();
    if scene.materials.len() > NAMES_SHOWN {
        names.push(format!("... ({} in all)", scene.materials.len()));
    }
    if names.is_empty() {
        "(none)".into()
    } else {
        names.join(", ")
    }
}

fn resolve_head(
    scene: &Scene,
    node_names: &HashMap<&str, usize>,
    h: &schema::LookHead,
) -> Result<Head, String> {
    let node = node_names.get(h.node.as_str()).copied().ok_or_else(|| {
        let similar: Vec<&str> = scene
            .nodes
            .iter()
            .map(|n| n.name.as_str())
            .filter(|n| n.to_ascii_lowercase().contains("head"))
            .take(NAMES_SHOWN)
            .collect();
        format!(
            "node {:?} not found (nodes named like \"head\": {similar:?})",
            h.node
        )
    })?;
    let (local_front, local_right) = toon_ext::check_head_vectors(
        h.front.unwrap_or([0.0, 0.0, 1.0]),
        h.right.unwrap_or([-1.0, 0.0, 0.0]),
    )?;
    Ok(Head {
        name: h.name.clone().unwrap_or_else(|| h.node.clone()),
        node,
        local_front,
        local_right,
    })
}

/// Why one material's entry failed: a look problem (to be prefixed with the material) or a
/// loading error that already names its file.
enum Failure {
    Look(String),
    Scene(SceneError),
}

impl From<SceneError> for Failure {
    fn from(e: SceneError) -> Self {
        Failure::Scene(e)
    }
}

/// Loads the look's images once each and makes textures of them.
struct Loader<'a> {
    origin: uri::Origin,
    look_path: &'a Path,
    limits: &'a Limits,
    /// Canonical path -> index into `Scene::images`.
    images: HashMap<PathBuf, usize>,
    /// (canonical path, is a ramp) -> index into `Scene::textures`.
    textures: HashMap<(PathBuf, bool), usize>,
    /// RGBA8 bytes of every image of the scene so far (for `Limits::max_image_bytes`).
    decoded: u64,
}

/// How ramps are sampled: linear along the ramp, clamped, no mipmaps.
const RAMP_SAMPLER: SamplerInfo = SamplerInfo {
    mag: Filter::Linear,
    min: Filter::Linear,
    mipmap: None,
    wrap_u: Wrap::ClampToEdge,
    wrap_v: Wrap::ClampToEdge,
};

impl Loader<'_> {
    fn texture(
        &mut self,
        scene: &mut Scene,
        reference: &str,
        ramp: bool,
    ) -> Result<usize, SceneError> {
        let path = self.origin.canonical_path(reference)?;
        if let Some(&t) = self.textures.get(&(path.clone(), ramp)) {
            return Ok(t);
        }
        let image = match self.images.get(&path) {
            Some(&i) => i,
            None => {
                let bytes =
                    uri::read_capped(&path, self.limits, Some((self.look_path, reference)))?;
                let name = format!("look image {reference}");
                let decoded =
                    image::decode(&bytes, &name, self.look_path, self.limits, self.decoded)?;
                self.decoded += decoded.rgba8.len() as u64;
                scene.images.push(decoded);
                self.images.insert(path.clone(), scene.images.len() - 1);
                scene.images.len() - 1
            }
        };
        let sampler = if ramp {
            RAMP_SAMPLER
        } else {
            material::default_sampler()
        };
        scene.textures.push(Texture { image, sampler });
        self.textures.insert((path, ramp), scene.textures.len() - 1);
        Ok(scene.textures.len() - 1)
    }

    fn texture_ref(
        &mut self,
        scene: &mut Scene,
        t: &Option<LookTexture>,
        key: &str,
    ) -> Result<Option<TextureRef>, Failure> {
        let Some(t) = t else {
            return Ok(None);
        };
        if t.tex_coord > 1 {
            return Err(Failure::Look(format!(
                "{key}: tex_coord {} is not 0 or 1",
                t.tex_coord
            )));
        }
        Ok(Some(TextureRef {
            texture: self.texture(scene, &t.image, false)?,
            tex_coord: t.tex_coord,
            transform: TextureTransform::default(),
        }))
    }
}

/// Changes the model of `t`, re-deriving the model-dependent flags that still hold the old
/// model's defaults.
fn change_model(t: &mut ToonMaterial, model: ToonModel) {
    let (old, new) = (ToonMaterial::new(t.model), ToonMaterial::new(model));
    if t.hair_mask == old.hair_mask {
        t.hair_mask = new.hair_mask;
    }
    if t.receives_hair_shadow == old.receives_hair_shadow {
        t.receives_hair_shadow = new.receives_hair_shadow;
    }
    if t.receives_shadows == old.receives_shadows {
        t.receives_shadows = new.receives_shadows;
    }
    t.model = model;
}

fn set<T>(slot: &mut T, value: Option<T>) {
    if let Some(v) = value {
        *slot = v;
    }
}

fn apply_entry(
    existing: Option<ToonMaterial>,
    e: &LookMaterial,
    scene: &mut Scene,
    loader: &mut Loader,
) -> Result<ToonMaterial, Failure> {
    let model = match e.model {
        Some(LookModel::Toon(m)) => Some(ToonModel::from(m)),
        Some(LookModel::Authored) | None => None,
    };
    let mut t = match (existing, model) {
        (Some(t), None) => t,
        (Some(mut t), Some(m)) => {
            if t.model != m {
                change_model(&mut t, m);
            }
            t
        }
        (None, Some(m)) => ToonMaterial::new(m),
        (None, None) => {
            return Err(Failure::Look(
                "no `model` given, and the glTF has no toon data for it".into(),
            ))
        }
    };
    if let Some(ramp) = &e.ramp {
        toon_ext::check_ramp(ramp.row, ramp.rows).map_err(Failure::Look)?;
        t.ramp = Some(RampRef {
            texture: loader.texture(scene, &ramp.image, true)?,
            row: ramp.row,
            rows: ramp.rows,
        });
    }
    if e.shadow_mask.is_some() {
        t.shadow_mask = loader.texture_ref(scene, &e.shadow_mask, "shadow_mask")?;
    }
    if e.ao.is_some() {
        t.ao = loader.texture_ref(scene, &e.ao, "ao")?;
    }
    if e.face_shadow_map.is_some() {
        t.face_sdf = loader.texture_ref(scene, &e.face_shadow_map, "face_shadow_map")?;
    }
    if e.highlight_mask.is_some() {
        t.highlight_mask = loader.texture_ref(scene, &e.highlight_mask, "highlight_mask")?;
    }
    if e.lines_mask.is_some() {
        t.lines_mask = loader.texture_ref(scene, &e.lines_mask, "lines_mask")?;
    }
    set(&mut t.shadow_mask_alpha, e.shadow_mask_alpha);
    set(&mut t.ao_intensity, e.ao_intensity);
    set(&mut t.sdf_smoothing, e.face_shadow_smoothing);
    if e.head.is_some() {
        t.head = e.head.clone();
    }
    set(&mut t.highlight_intensity, e.highlight_intensity);
    set(&mut t.shininess, e.shininess);
    set(&mut t.highlight_edges, e.highlight_edges);
    set(&mut t.rim_color, e.rim_color.map(Vec3::from_array));
    set(&mut t.rim_exponent, e.rim_exponent);
    set(&mut t.rim_threshold, e.rim_threshold);
    set(&mut t.outline_color, e.outline_color.map(Vec3::from_array));
    set(&mut t.outline_width, e.outline_width);
    set(&mut t.outline, e.outline);
    set(&mut t.hair_mask, e.hair_mask);
    set(&mut t.receives_hair_shadow, e.receives_hair_shadow);
    set(&mut t.receives_shadows, e.receives_shadows);
    t.check_numbers(false).map_err(Failure::Look)?;
    Ok(t)
}
