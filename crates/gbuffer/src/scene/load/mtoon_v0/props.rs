//! One VRM 0.x `materialProperties` entry with its property maps checked: floats are finite
//! 32-bit numbers, vectors arrays of them, textures indices of existing textures. Errors
//! name the entry and the property, e.g.
//! `VRM.materialProperties[1] (Hair).floatProperties._ShadeToony: expected a number`.

use super::super::Ctx;
use crate::scene::SceneError;
use serde_json::{Map, Value};
use std::collections::BTreeMap;

/// A checked `materialProperties` entry.
pub(super) struct Entry {
    /// `VRM.materialProperties[i]` or `VRM.materialProperties[i] (name)`, for messages.
    pub label: String,
    /// `name`.
    pub name: Option<String>,
    /// `shader`.
    pub shader: Option<String>,
    /// `renderQueue`.
    pub render_queue: Option<i64>,
    floats: BTreeMap<String, f32>,
    vectors: BTreeMap<String, Vec<f32>>,
    textures: BTreeMap<String, usize>,
}

fn object<'v>(
    entry: &'v Map<String, Value>,
    key: &str,
    label: &str,
    ctx: &Ctx,
) -> Result<Option<&'v Map<String, Value>>, SceneError> {
    match entry.get(key) {
        None | Some(Value::Null) => Ok(None),
        Some(Value::Object(o)) => Ok(Some(o)),
        Some(_) => Err(ctx.content(format!("{label}.{key}: expected an object"))),
    }
}

fn string(
    entry: &Map<String, Value>,
    key: &str,
    label: &str,
    ctx: &Ctx,
) -> Result<Option<String>, SceneError> {
    match entry.get(key) {
        None | Some(Value::Null) => Ok(None),
        Some(Value::String(s)) => Ok(Some(s.clone())),
        Some(_) => Err(ctx.content(format!("{label}.{key}: expected a string"))),
    }
}

/// A JSON number as a finite `f32`, or the problem.
fn finite(value: &Value) -> Result<f32, String> {
    let x = value.as_f64().ok_or("expected a number")?;
    let y = x as f32;
    if y.is_finite() {
        Ok(y)
    } else {
        Err(format!("{x} is not a finite 32-bit number"))
    }
}

impl Entry {
    /// Checks entry `index` of `materialProperties`.
    pub fn parse(
        index: usize,
        value: &Value,
        texture_count: usize,
        ctx: &Ctx,
    ) -> Result<Entry, SceneError> {
        let mut label = format!("VRM.materialProperties[{index}]");
        let Some(obj) = value.as_object() else {
            return Err(ctx.content(format!("{label}: expected an object")));
        };
        let name = string(obj, "name", &label, ctx)?;
        if let Some(name) = &name {
            label = format!("{label} ({name})");
        }
        let shader = string(obj, "shader", &label, ctx)?;
        let render_queue =
            match obj.get("renderQueue") {
                None | Some(Value::Null) => None,
                Some(v) => Some(v.as_i64().ok_or_else(|| {
                    ctx.content(format!("{label}.renderQueue: expected an integer"))
                })?),
            };
        let err = |map: &str, key: &str, problem: String| {
            ctx.content(format!("{label}.{map}.{key}: {problem}"))
        };
        let mut floats = BTreeMap::new();
        for (key, v) in object(obj, "floatProperties", &label, ctx)?
            .into_iter()
            .flatten()
        {
            let x = finite(v).map_err(|p| err("floatProperties", key, p))?;
            floats.insert(key.clone(), x);
        }
        let mut vectors = BTreeMap::new();
        for (key, v) in object(obj, "vectorProperties", &label, ctx)?
            .into_iter()
            .flatten()
        {
            let bad = || {
                err(
                    "vectorProperties",
                    key,
                    "expected an array of numbers".into(),
                )
            };
            let items = v.as_array().ok_or_else(bad)?;
            let xs = items
                .iter()
                .map(finite)
                .collect::<Result<Vec<f32>, String>>()
                .map_err(|p| err("vectorProperties", key, p))?;
            vectors.insert(key.clone(), xs);
        }
        let mut textures = BTreeMap::new();
        for (key, v) in object(obj, "textureProperties", &label, ctx)?
            .into_iter()
            .flatten()
        {
            let t = v
                .as_u64()
                .ok_or_else(|| err("textureProperties", key, "expected a texture index".into()))?;
            let t = usize::try_from(t).unwrap_or(usize::MAX);
            if t >= texture_count {
                return Err(err(
                    "textureProperties",
                    key,
                    format!("texture {t} does not exist ({texture_count} textures)"),
                ));
            }
            textures.insert(key.clone(), t);
        }
        Ok(Entry {
            label,
            name,
            shader,
            render_queue,
            floats,
            vectors,
            textures,
        })
    }

    /// An error about `floatProperties.key`.
    pub fn float_error(&self, key: &str, problem: impl std::fmt::Display, ctx: &Ctx) -> SceneError {
        ctx.content(format!("{}.floatProperties.{key}: {problem}", self.label))
    }

    /// `floatProperties.key`, or `default` when absent.
    pub fn float(&self, key: &str, default: f32) -> f32 {
        self.floats.get(key).copied().unwrap_or(default)
    }

    /// `floatProperties.key` when present.
    pub fn float_opt(&self, key: &str) -> Option<f32> {
        self.floats.get(key).copied()
    }

    /// `floatProperties.key` as one of `0..count` (an enum stored as a float).
    pub fn choice(
        &self,
        key: &str,
        default: u32,
        count: u32,
        ctx: &Ctx,
    ) -> Result<u32, SceneError> {
        let Some(x) = self.float_opt(key) else {
            return Ok(default);
        };
        if x.fract() != 0.0 || x < 0.0 || x >= count as f32 {
            return Err(self.float_error(key, format!("{x} is not one of 0..{}", count - 1), ctx));
        }
        Ok(x as u32)
    }

    /// `vectorProperties.key` as RGBA (3 components: alpha 1), or `default` when absent.
    pub fn color(&self, key: &str, default: [f32; 4], ctx: &Ctx) -> Result<[f32; 4], SceneError> {
        match self.vectors.get(key).map(Vec::as_slice) {
            None => Ok(default),
            Some([r, g, b]) => Ok([*r, *g, *b, 1.0]),
            Some([r, g, b, a]) => Ok([*r, *g, *b, *a]),
            Some(_) => Err(ctx.content(format!(
                "{}.vectorProperties.{key}: expected 3 or 4 numbers",
                self.label
            ))),
        }
    }

    /// `vectorProperties.key` as four numbers (a texture's offset and scale), when present.
    pub fn vec4(&self, key: &str, ctx: &Ctx) -> Result<Option<[f32; 4]>, SceneError> {
        match self.vectors.get(key).map(Vec::as_slice) {
            None => Ok(None),
            Some([a, b, c, d]) => Ok(Some([*a, *b, *c, *d])),
            Some(_) => Err(ctx.content(format!(
                "{}.vectorProperties.{key}: expected 4 numbers",
                self.label
            ))),
        }
    }

    /// `textureProperties.key` (an index of an existing texture), when present.
    pub fn texture(&self, key: &str) -> Option<usize> {
        self.textures.get(key).copied()
    }
}
