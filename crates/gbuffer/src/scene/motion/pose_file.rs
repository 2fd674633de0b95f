//! Pose files: a humanoid pose and expression weights in TOML or JSON (picked by the
//! extension), described in `docs/motion-humanoid.md`:
//!
//! ```toml
//! version = 1                                       # optional; 1 is the only version
//! [bones]                                           # VRM 1.0 names (0.x names accepted)
//! leftUpperArm = { rotation = [0, 0, -0.3827, 0.9239] }  # normalized, quaternion x y z w
//! rightUpperArm = { euler = [0, 0, 45] }            # or Rx·Ry·Rz Euler angles, degrees
//! hips = { translation = [0, 0.02, 0] }             # hips offset, metres (hips only)
//! [expressions]
//! happy = 1.0                                       # weight 0..1
//! ```
//!
//! Unknown keys, unknown bone names, non-finite numbers and quaternions far from unit
//! length are errors naming the file and the key.

use super::{HumanoidPose, MotionError};
use crate::scene::HumanBone;
use glam::{Quat, Vec3};
use serde_json::{Map, Value};
use std::path::Path;

/// Largest pose file read, in bytes.
pub const MAX_POSE_FILE_BYTES: u64 = 1 << 20;
/// Most expressions a pose file may set.
const MAX_EXPRESSIONS: usize = 4096;
/// How far from 1 a quaternion's length may be (it is then normalised).
const UNIT_TOLERANCE: f32 = 0.01;
/// Largest hips offset component, metres.
const MAX_TRANSLATION: f32 = 100.0;

/// A pose file's content.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PoseFile {
    /// The humanoid pose (rotations in [`HumanBone`] order).
    pub pose: HumanoidPose,
    /// Expression weights by name, sorted by name.
    pub expressions: Vec<(String, f32)>,
}

/// Reads the pose file at `path`: `.toml` or `.json`, at most [`MAX_POSE_FILE_BYTES`].
pub fn load_pose_file(path: &Path) -> Result<PoseFile, MotionError> {
    let io = |source| MotionError::Io {
        path: path.to_path_buf(),
        source,
    };
    let json = match path.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("json") => true,
        Some(e) if e.eq_ignore_ascii_case("toml") => false,
        _ => {
            return Err(fail(
                path,
                "a pose file must end in .toml or .json".to_string(),
            ))
        }
    };
    let size = std::fs::metadata(path).map_err(io)?.len();
    if size > MAX_POSE_FILE_BYTES {
        return Err(fail(
            path,
            format!("{size} bytes, over the cap of {MAX_POSE_FILE_BYTES} for a pose file"),
        ));
    }
    let text = std::fs::read_to_string(path).map_err(io)?;
    parse_pose(&text, json, path)
}

/// Parses pose-file text (`json` picks JSON over TOML); `path` names the file in errors.
pub fn parse_pose(text: &str, json: bool, path: &Path) -> Result<PoseFile, MotionError> {
    let value: Value = if json {
        serde_json::from_str(text).map_err(|e| fail(path, format!("JSON error: {e}")))?
    } else {
        let table: toml::Value = toml::from_str(text).map_err(|e| {
            let message = crate::scene::look::toml_message(&e, text);
            fail(
                path,
                message.split_whitespace().collect::<Vec<_>>().join(" "),
            )
        })?;
        serde_json::to_value(table).map_err(|e| fail(path, format!("TOML value: {e}")))?
    };
    Reader { path }.file(&value)
}

impl PoseFile {
    /// The pose file as TOML (rotations as quaternions), which [`parse_pose`] reads back
    /// to the same values.
    pub fn to_toml(&self) -> String {
        let list = |v: &[f32]| {
            let items: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
            format!("[{}]", items.join(", "))
        };
        let mut bones: Vec<HumanBone> = self.pose.rotations.iter().map(|(b, _)| *b).collect();
        if self.pose.hips_translation.is_some() {
            bones.push(HumanBone::Hips);
        }
        bones.sort();
        bones.dedup();
        let mut out = String::from("# sumi pose\nversion = 1\n\n[bones]\n");
        for bone in bones {
            let mut fields = Vec::new();
            if let Some(q) = self.pose.rotation(bone) {
                fields.push(format!("rotation = {}", list(&q.to_array())));
            }
            if let Some(t) = self
                .pose
                .hips_translation
                .filter(|_| bone == HumanBone::Hips)
            {
                fields.push(format!("translation = {}", list(&t.to_array())));
            }
            out += &format!("{} = {{ {} }}\n", bone.name(), fields.join(", "));
        }
        out += "\n[expressions]\n";
        for (name, w) in &self.expressions {
            let key = serde_json::to_string(name).unwrap_or_default();
            out += &format!("{key} = {w:?}\n");
        }
        out
    }
}

fn fail(path: &Path, problem: String) -> MotionError {
    MotionError::PoseFile {
        path: path.to_path_buf(),
        problem,
    }
}

/// Walks the parsed value, naming each key in errors.
struct Reader<'a> {
    path: &'a Path,
}

impl Reader<'_> {
    fn fail(&self, key: &str, problem: impl std::fmt::Display) -> MotionError {
        fail(self.path, format!("{key}: {problem}"))
    }

    fn object<'v>(&self, v: &'v Value, key: &str) -> Result<&'v Map<String, Value>, MotionError> {
        v.as_object()
            .ok_or_else(|| self.fail(key, "expected a table (object)"))
    }

    fn file(&self, v: &Value) -> Result<PoseFile, MotionError> {
        let top = v
            .as_object()
            .ok_or_else(|| fail(self.path, "a pose file is a table (object)".into()))?;
        let mut out = PoseFile::default();
        for (key, value) in top {
            match key.as_str() {
                "version" => {
                    if value.as_u64() != Some(1) {
                        return Err(self.fail("version", "the only pose-file version is 1"));
                    }
                }
                "bones" => self.bones(self.object(value, "bones")?, &mut out.pose)?,
                "expressions" => {
                    out.expressions = self.expressions(self.object(value, "expressions")?)?
                }
                _ => {
                    return Err(self.fail(
                        key,
                        "unknown key (a pose file has version, bones, expressions)",
                    ))
                }
            }
        }
        Ok(out)
    }

    fn bones(&self, map: &Map<String, Value>, pose: &mut HumanoidPose) -> Result<(), MotionError> {
        let mut seen: Vec<HumanBone> = Vec::new();
        for (name, value) in map {
            let key = format!("bones.{name}");
            let bone = HumanBone::from_name(name)
                .or_else(|| HumanBone::from_v0_name(name))
                .ok_or_else(|| {
                    self.fail(
                        &key,
                        "unknown bone (VRM 1.0 names such as hips, leftUpperArm, \
                         leftThumbMetacarpal; VRM 0.x names are accepted too)",
                    )
                })?;
            if seen.contains(&bone) {
                return Err(self.fail(&key, format!("bone {} is given twice", bone.name())));
            }
            seen.push(bone);
            let fields = self.object(value, &key)?;
            let mut rotation = None;
            for (field, v) in fields {
                let at = format!("{key}.{field}");
                match field.as_str() {
                    "rotation" | "euler" if rotation.is_some() => {
                        return Err(self.fail(&at, "give either rotation or euler, not both"))
                    }
                    "rotation" => rotation = Some(self.quaternion(v, &at)?),
                    "euler" => {
                        let [x, y, z] = self.numbers::<3>(v, &at)?;
                        rotation = Some(
                            Quat::from_rotation_x(x.to_radians())
                                * Quat::from_rotation_y(y.to_radians())
                                * Quat::from_rotation_z(z.to_radians()),
                        );
                    }
                    "translation" if bone != HumanBone::Hips => {
                        return Err(self.fail(&at, "only the hips may be translated"))
                    }
                    "translation" => {
                        let t = Vec3::from_array(self.numbers::<3>(v, &at)?);
                        if t.abs().max_element() > MAX_TRANSLATION {
                            return Err(self.fail(
                                &at,
                                format!("over {MAX_TRANSLATION} m from the rest position"),
                            ));
                        }
                        pose.hips_translation = Some(t);
                    }
                    _ => {
                        return Err(self.fail(
                            &at,
                            "unknown key (a bone has rotation, euler or translation)",
                        ))
                    }
                }
            }
            if let Some(q) = rotation {
                pose.rotations.push((bone, q));
            }
        }
        pose.rotations.sort_by_key(|(b, _)| *b);
        Ok(())
    }

    fn quaternion(&self, v: &Value, key: &str) -> Result<Quat, MotionError> {
        let q = Quat::from_array(self.numbers::<4>(v, key)?);
        let length = q.length();
        if length < 1e-6 {
            return Err(self.fail(key, "a zero quaternion is no rotation"));
        }
        if (length - 1.0).abs() > UNIT_TOLERANCE {
            return Err(self.fail(
                key,
                format!("not a unit quaternion (length {length}); give x, y, z, w of length 1"),
            ));
        }
        Ok(if (length - 1.0).abs() > 1e-6 {
            q.normalize()
        } else {
            q
        })
    }

    fn numbers<const N: usize>(&self, v: &Value, key: &str) -> Result<[f32; N], MotionError> {
        let list = v
            .as_array()
            .filter(|a| a.len() == N)
            .ok_or_else(|| self.fail(key, format!("expected a list of {N} numbers")))?;
        let mut out = [0.0; N];
        for (o, item) in out.iter_mut().zip(list) {
            *o = self.finite(item, key)?;
        }
        Ok(out)
    }

    fn finite(&self, v: &Value, key: &str) -> Result<f32, MotionError> {
        let n = match v {
            Value::Number(n) => n.as_f64().unwrap_or(f64::NAN),
            // TOML's nan and inf have no JSON form and arrive as null.
            Value::Null => f64::NAN,
            _ => return Err(self.fail(key, "expected a number")),
        };
        let f = n as f32;
        if !f.is_finite() {
            return Err(self.fail(key, format!("{n} is not a finite number")));
        }
        Ok(f)
    }

    fn expressions(&self, map: &Map<String, Value>) -> Result<Vec<(String, f32)>, MotionError> {
        if map.len() > MAX_EXPRESSIONS {
            return Err(self.fail(
                "expressions",
                format!("more than the cap of {MAX_EXPRESSIONS} expressions"),
            ));
        }
        let mut out = Vec::with_capacity(map.len());
        for (name, value) in map {
            let key = format!("expressions.{name}");
            let w = self.finite(value, &key)?;
            if !(0.0..=1.0).contains(&w) {
                return Err(self.fail(&key, format!("weight {w} is outside 0..1")));
            }
            out.push((name.clone(), w));
        }
        out.sort_by(|a, b| a.0.cmp(&b.0));
        Ok(out)
    }
}
