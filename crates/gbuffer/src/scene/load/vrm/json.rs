//! A path-carrying reader over the VRM extension's JSON: every value is deserialized with
//! serde one field at a time, so an error names the field's full path
//! (`VRMC_vrm.humanoid.humanBones.leftHand.node: ...`).

use crate::scene::load::Ctx;
use crate::scene::{SceneError, VrmEnum};
use serde::de::DeserializeOwned;
use serde_json::{Map, Value};

/// A JSON object and its path from the extension's root.
pub(crate) struct Obj<'a> {
    map: &'a Map<String, Value>,
    path: String,
    ctx: &'a Ctx<'a>,
}

/// The JSON type of `v`, for messages.
fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

impl<'a> Obj<'a> {
    /// `value` as an object at `path`.
    pub fn new(value: &'a Value, path: String, ctx: &'a Ctx<'a>) -> Result<Obj<'a>, SceneError> {
        match value {
            Value::Object(map) => Ok(Obj { map, path, ctx }),
            other => Err(ctx.content(format!("{path}: expected an object, found {}", kind(other)))),
        }
    }

    /// The path of `key` in the object.
    pub fn at(&self, key: &str) -> String {
        format!("{}.{key}", self.path)
    }

    /// An error about `key`.
    pub fn fail(&self, key: &str, problem: impl std::fmt::Display) -> SceneError {
        self.ctx.content(format!("{}: {problem}", self.at(key)))
    }

    /// An error about the object itself.
    pub fn fail_here(&self, problem: impl std::fmt::Display) -> SceneError {
        self.ctx.content(format!("{}: {problem}", self.path))
    }

    /// An error about the field at `path` (a path built from this object's).
    pub fn fail_at(&self, path: &str, problem: impl std::fmt::Display) -> SceneError {
        self.ctx.content(format!("{path}: {problem}"))
    }

    /// A size-cap error about `key`.
    pub fn too_large(&self, key: &str, problem: impl std::fmt::Display) -> SceneError {
        self.ctx.too_large(format!("{}: {problem}", self.at(key)))
    }

    /// The raw value of `key` (`null` counts as absent).
    pub fn raw(&self, key: &str) -> Option<&'a Value> {
        self.map.get(key).filter(|v| !v.is_null())
    }

    /// `key` deserialized as `T`, or `None` when absent.
    pub fn opt<T: DeserializeOwned>(&self, key: &str) -> Result<Option<T>, SceneError> {
        match self.raw(key) {
            None => Ok(None),
            Some(v) => T::deserialize(v).map(Some).map_err(|e| self.fail(key, e)),
        }
    }

    /// `key` deserialized as `T`; an error when absent.
    pub fn req<T: DeserializeOwned>(&self, key: &str) -> Result<T, SceneError> {
        self.opt(key)?
            .ok_or_else(|| self.fail(key, "missing (required)"))
    }

    /// A finite number `key`, or `default` when absent.
    pub fn num(&self, key: &str, default: f32) -> Result<f32, SceneError> {
        let v = self.opt::<f32>(key)?.unwrap_or(default);
        if !v.is_finite() {
            return Err(self.fail(key, "is not a finite 32-bit number"));
        }
        Ok(v)
    }

    /// A list of `N` finite numbers `key`, or `None` when absent.
    pub fn nums<const N: usize>(&self, key: &str) -> Result<Option<[f32; N]>, SceneError> {
        let Some(v) = self.opt::<Vec<f32>>(key)? else {
            return Ok(None);
        };
        let Ok(v) = <[f32; N]>::try_from(v.as_slice()) else {
            return Err(self.fail(key, format!("has {} numbers, expected {N}", v.len())));
        };
        if v.iter().any(|x| !x.is_finite()) {
            return Err(self.fail(key, "holds a value that is not a finite 32-bit number"));
        }
        Ok(Some(v))
    }

    /// A boolean `key`, false when absent.
    pub fn flag(&self, key: &str) -> Result<bool, SceneError> {
        Ok(self.opt::<bool>(key)?.unwrap_or(false))
    }

    /// An enum `key` spelled as in [`VrmEnum::NAMES`], or `None` when absent.
    pub fn name<E: VrmEnum>(&self, key: &str) -> Result<Option<E>, SceneError> {
        let Some(s) = self.opt::<String>(key)? else {
            return Ok(None);
        };
        E::from_vrm_name(&s).map(Some).ok_or_else(|| {
            self.fail(
                key,
                format!("unknown value {s:?} (expected one of: {})", E::expected()),
            )
        })
    }

    /// An index `key` below `count`; `what` names the indexed objects (`"node"`).
    pub fn index(&self, key: &str, count: usize, what: &str) -> Result<usize, SceneError> {
        let i: usize = self.req(key)?;
        check_index(i, count, what).map_err(|p| self.fail(key, p))?;
        Ok(i)
    }

    /// An optional index `key` below `count`.
    pub fn opt_index(
        &self,
        key: &str,
        count: usize,
        what: &str,
    ) -> Result<Option<usize>, SceneError> {
        match self.opt::<usize>(key)? {
            None => Ok(None),
            Some(i) => {
                check_index(i, count, what).map_err(|p| self.fail(key, p))?;
                Ok(Some(i))
            }
        }
    }

    /// The object `key`, or `None` when absent.
    pub fn child(&self, key: &str) -> Result<Option<Obj<'a>>, SceneError> {
        self.raw(key)
            .map(|v| Obj::new(v, self.at(key), self.ctx))
            .transpose()
    }

    /// The object `key`; an error when absent.
    pub fn req_child(&self, key: &str) -> Result<Obj<'a>, SceneError> {
        self.child(key)?
            .ok_or_else(|| self.fail(key, "missing (required)"))
    }

    /// The array of objects `key` (empty when absent), at most `cap` long.
    pub fn list(&self, key: &str, cap: usize) -> Result<Vec<Obj<'a>>, SceneError> {
        let Some(v) = self.raw(key) else {
            return Ok(Vec::new());
        };
        let Value::Array(items) = v else {
            return Err(self.fail(key, format!("expected an array, found {}", kind(v))));
        };
        if items.len() > cap {
            return Err(self.too_large(
                key,
                format!("{} entries, more than the cap of {cap}", items.len()),
            ));
        }
        items
            .iter()
            .enumerate()
            .map(|(i, item)| Obj::new(item, format!("{}[{i}]", self.at(key)), self.ctx))
            .collect()
    }

    /// The entries of the object `key` whose values are objects (empty when absent), at
    /// most `cap` of them.
    pub fn entries(&self, key: &str, cap: usize) -> Result<Vec<(&'a str, Obj<'a>)>, SceneError> {
        let Some(map) = self.child(key)? else {
            return Ok(Vec::new());
        };
        if map.map.len() > cap {
            return Err(self.too_large(
                key,
                format!("{} entries, more than the cap of {cap}", map.map.len()),
            ));
        }
        map.map
            .iter()
            .map(|(k, v)| Ok((k.as_str(), Obj::new(v, map.at(k), self.ctx)?)))
            .collect()
    }
}

/// Checks `i < count`, as a message naming `what`.
pub(crate) fn check_index(i: usize, count: usize, what: &str) -> Result<(), String> {
    if i >= count {
        let plural = match (count, what.ends_with('h')) {
            (1, _) => "",
            (_, true) => "es",
            _ => "s",
        };
        return Err(format!(
            "{what} {i} does not exist ({count} {what}{plural})"
        ));
    }
    Ok(())
}
