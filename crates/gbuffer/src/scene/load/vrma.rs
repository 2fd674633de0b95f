//! VRMA clips: a glTF/GLB loaded like any scene, plus its `VRMC_vrm_animation` extension
//! (which humanoid bone, expression and lookAt each node is). Every index is checked and
//! errors name the field.

use super::label;
use crate::scene::motion::vrma::VrmaClip;
use crate::scene::{Animation, ExpressionPreset, HumanBone, Limits, SceneError, VrmEnum};
use serde_json::{Map, Value};
use std::path::Path;

/// The extension's name.
const EXTENSION: &str = "VRMC_vrm_animation";
/// The `specVersion`s read.
const SPEC_VERSIONS: &[&str] = &["1.0", "1.0-draft"];
/// Most expressions a clip may map.
const MAX_EXPRESSIONS: usize = 4096;

/// Loads the VRMA clip at `path`: the scene (nodes and animations), the first animation and
/// the extension's bone, expression and lookAt nodes.
pub fn load_vrma(path: &Path, limits: &Limits) -> Result<VrmaClip, SceneError> {
    let (mut scene, root) = super::load_gltf_and_root(path, limits)?;
    let fail = |problem: String| SceneError::Content {
        path: path.to_path_buf(),
        problem,
    };
    let ext = root
        .extensions
        .as_ref()
        .and_then(|e| e.others.get(EXTENSION))
        .ok_or_else(|| fail(format!("no {EXTENSION} extension: not a VRM animation")))?;
    let reader = Reader {
        nodes: scene.nodes.len(),
        fail: &fail,
    };
    let ext = reader.object(ext, EXTENSION)?;
    for key in ext.keys() {
        if ![
            "specVersion",
            "humanoid",
            "expressions",
            "lookAt",
            "extensions",
            "extras",
        ]
        .contains(&key.as_str())
        {
            return Err(fail(format!("{EXTENSION}.{key}: unknown key")));
        }
    }
    match ext.get("specVersion").and_then(Value::as_str) {
        Some(v) if SPEC_VERSIONS.contains(&v) => {}
        other => {
            return Err(fail(format!(
                "{EXTENSION}.specVersion: {other:?} is not one of {SPEC_VERSIONS:?}"
            )))
        }
    }
    let bones = reader.bones(ext)?;
    let expressions = reader.expressions(ext)?;
    let look_at = match ext.get("lookAt") {
        Some(v) => {
            let at = format!("{EXTENSION}.lookAt");
            Some(reader.node(reader.object(v, &at)?, &at)?)
        }
        None => None,
    };
    scene.ignored_extensions.retain(|e| e != EXTENSION);
    let animation = scene
        .animations
        .first()
        .cloned()
        .unwrap_or_else(|| Animation {
            name: label("animation", 0, None),
            channels: Vec::new(),
            duration: 0.0,
        });
    Ok(VrmaClip {
        scene,
        animation,
        bones,
        expressions,
        look_at,
    })
}

/// Reads the extension's JSON, naming fields in errors.
struct Reader<'a> {
    nodes: usize,
    fail: &'a dyn Fn(String) -> SceneError,
}

impl Reader<'_> {
    fn object<'v>(&self, v: &'v Value, at: &str) -> Result<&'v Map<String, Value>, SceneError> {
        v.as_object()
            .ok_or_else(|| (self.fail)(format!("{at}: expected an object")))
    }

    /// The checked `node` field of `obj`.
    fn node(&self, obj: &Map<String, Value>, at: &str) -> Result<usize, SceneError> {
        let node = obj
            .get("node")
            .and_then(Value::as_u64)
            .ok_or_else(|| (self.fail)(format!("{at}.node: expected a node index")))?;
        usize::try_from(node)
            .ok()
            .filter(|&n| n < self.nodes)
            .ok_or_else(|| {
                (self.fail)(format!(
                    "{at}.node: node {node} is out of range (the file has {} nodes)",
                    self.nodes
                ))
            })
    }

    fn bones(&self, ext: &Map<String, Value>) -> Result<Vec<(HumanBone, usize)>, SceneError> {
        let at = format!("{EXTENSION}.humanoid");
        let humanoid = ext
            .get("humanoid")
            .ok_or_else(|| (self.fail)(format!("{at}: missing (it is required)")))?;
        let at = format!("{at}.humanBones");
        let bones = self
            .object(humanoid, &at)?
            .get("humanBones")
            .ok_or_else(|| (self.fail)(format!("{at}: missing (it is required)")))?;
        let mut out: Vec<(HumanBone, usize)> = Vec::new();
        for (name, value) in self.object(bones, &at)? {
            let here = format!("{at}.{name}");
            let bone = HumanBone::from_name(name).ok_or_else(|| {
                (self.fail)(format!(
                    "{here}: unknown bone (expected a VRM 1.0 bone name)"
                ))
            })?;
            let node = self.node(self.object(value, &here)?, &here)?;
            if let Some((other, _)) = out.iter().find(|(_, n)| *n == node) {
                return Err((self.fail)(format!(
                    "{here}.node: node {node} is already bone {}",
                    other.name()
                )));
            }
            out.push((bone, node));
        }
        if !out.iter().any(|(b, _)| *b == HumanBone::Hips) {
            return Err((self.fail)(format!("{at}: the hips bone is required")));
        }
        out.sort_by_key(|(b, _)| *b);
        Ok(out)
    }

    fn expressions(&self, ext: &Map<String, Value>) -> Result<Vec<(String, usize)>, SceneError> {
        let Some(expressions) = ext.get("expressions") else {
            return Ok(Vec::new());
        };
        let at = format!("{EXTENSION}.expressions");
        let expressions = self.object(expressions, &at)?;
        let mut out = Vec::new();
        for group in ["preset", "custom"] {
            let Some(v) = expressions.get(group) else {
                continue;
            };
            let at = format!("{at}.{group}");
            for (name, value) in self.object(v, &at)? {
                let here = format!("{at}.{name}");
                let preset = ExpressionPreset::from_vrm_name(name);
                if group == "preset" && preset.is_none() {
                    return Err((self.fail)(format!(
                        "{here}: unknown preset (expected one of {})",
                        ExpressionPreset::expected()
                    )));
                }
                if group == "custom" && preset.is_some() {
                    return Err((self.fail)(format!(
                        "{here}: a custom expression may not take a preset's name"
                    )));
                }
                out.push((name.clone(), self.node(self.object(value, &here)?, &here)?));
                if out.len() > MAX_EXPRESSIONS {
                    return Err((self.fail)(format!(
                        "{at}: more than the cap of {MAX_EXPRESSIONS} expressions"
                    )));
                }
            }
        }
        Ok(out)
    }
}
