//! Checked accessor reads: component types, normalised integers, byte strides, buffer view
//! offsets and sparse substitution, with every range proven before a byte is read.

use super::{buffers, label, Ctx};
use crate::scene::SceneError;
use gltf::json::{self, accessor::ComponentType, accessor::Type, validation::Checked};
use std::borrow::Cow;

/// Reads accessors of one document.
pub(crate) struct Accessors<'a> {
    pub root: &'a json::Root,
    pub buffers: &'a [Cow<'a, [u8]>],
    pub ctx: &'a Ctx<'a>,
}

/// Which component types a float read accepts.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum Accept {
    /// FLOAT only.
    Float,
    /// FLOAT, or normalised UNSIGNED_BYTE / UNSIGNED_SHORT.
    FloatOrUnorm,
    /// FLOAT, or normalised BYTE / SHORT / UNSIGNED_BYTE / UNSIGNED_SHORT (animation
    /// outputs for rotations and morph weights).
    FloatOrNorm,
}

fn component_size(c: ComponentType) -> usize {
    match c {
        ComponentType::I8 | ComponentType::U8 => 1,
        ComponentType::I16 | ComponentType::U16 => 2,
        ComponentType::U32 | ComponentType::F32 => 4,
    }
}

fn component_name(c: ComponentType) -> &'static str {
    match c {
        ComponentType::I8 => "BYTE",
        ComponentType::U8 => "UNSIGNED_BYTE",
        ComponentType::I16 => "SHORT",
        ComponentType::U16 => "UNSIGNED_SHORT",
        ComponentType::U32 => "UNSIGNED_INT",
        ComponentType::F32 => "FLOAT",
    }
}

fn dimensions(t: Type) -> Option<usize> {
    match t {
        Type::Scalar => Some(1),
        Type::Vec2 => Some(2),
        Type::Vec3 => Some(3),
        Type::Vec4 => Some(4),
        // Only FLOAT MAT4 is read (inverse bind matrices): no column padding.
        Type::Mat4 => Some(16),
        Type::Mat2 | Type::Mat3 => None,
    }
}

fn type_name(t: Type) -> &'static str {
    match t {
        Type::Scalar => "SCALAR",
        Type::Vec2 => "VEC2",
        Type::Vec3 => "VEC3",
        Type::Vec4 => "VEC4",
        Type::Mat2 => "MAT2",
        Type::Mat3 => "MAT3",
        Type::Mat4 => "MAT4",
    }
}

/// A component as f32 (normalised integers mapped to 0..1 or -1..1 per the glTF spec).
fn to_f32(c: ComponentType, normalized: bool, b: &[u8]) -> f32 {
    let raw = match (c, b) {
        (ComponentType::F32, &[a, b, c, d]) => return f32::from_le_bytes([a, b, c, d]),
        (ComponentType::U8, &[a]) => f32::from(a),
        (ComponentType::I8, &[a]) => f32::from(a as i8),
        (ComponentType::U16, &[a, b]) => f32::from(u16::from_le_bytes([a, b])),
        (ComponentType::I16, &[a, b]) => f32::from(i16::from_le_bytes([a, b])),
        (ComponentType::U32, &[a, b, c, d]) => u32::from_le_bytes([a, b, c, d]) as f32,
        _ => 0.0,
    };
    if !normalized {
        return raw;
    }
    match c {
        ComponentType::U8 => raw / 255.0,
        ComponentType::U16 => raw / 65535.0,
        ComponentType::I8 => (raw / 127.0).max(-1.0),
        ComponentType::I16 => (raw / 32767.0).max(-1.0),
        ComponentType::U32 | ComponentType::F32 => raw,
    }
}

/// An unsigned integer component as u32 (0 for other types, which are rejected earlier).
fn to_u32(c: ComponentType, b: &[u8]) -> u32 {
    match (c, b) {
        (ComponentType::U8, &[a]) => u32::from(a),
        (ComponentType::U16, &[a, b]) => u32::from(u16::from_le_bytes([a, b])),
        (ComponentType::U32, &[a, b, c, d]) => u32::from_le_bytes([a, b, c, d]),
        _ => 0,
    }
}

/// The facts of an accessor a read needs.
struct Meta<'r> {
    accessor: &'r json::Accessor,
    component: ComponentType,
    type_: Type,
    dims: usize,
    count: usize,
    normalized: bool,
}

impl Accessors<'_> {
    fn what(&self, index: usize, role: &str) -> String {
        let name = self
            .root
            .accessors
            .get(index)
            .and_then(|a| a.name.as_deref());
        format!("{} ({role})", label("accessor", index, name))
    }

    fn error(&self, index: usize, role: &str, problem: impl std::fmt::Display) -> SceneError {
        self.ctx
            .content(format!("{}: {problem}", self.what(index, role)))
    }

    fn meta(&self, index: usize, role: &str, max_count: u64) -> Result<Meta<'_>, SceneError> {
        let accessor = self
            .root
            .accessors
            .get(index)
            .ok_or_else(|| self.error(index, role, "does not exist"))?;
        let (Checked::Valid(component), Checked::Valid(type_)) =
            (&accessor.component_type, &accessor.type_)
        else {
            return Err(self.error(index, role, "invalid componentType or type"));
        };
        let dims = dimensions(*type_)
            .ok_or_else(|| self.error(index, role, "matrix accessors are not supported here"))?;
        if accessor.count.0 > max_count {
            return Err(self.ctx.too_large(format!(
                "{}: count {} is over the limit of {max_count}",
                self.what(index, role),
                accessor.count.0
            )));
        }
        let count = usize::try_from(accessor.count.0)
            .map_err(|_| self.error(index, role, "count does not fit in memory"))?;
        Ok(Meta {
            accessor,
            component: component.0,
            type_: *type_,
            dims,
            count,
            normalized: accessor.normalized,
        })
    }

    /// Reads every component of accessor `index` (dense part, then sparse substitution) with
    /// `convert`, as `count * dims` values.
    fn read<T: Copy + Default>(
        &self,
        index: usize,
        role: &str,
        meta: &Meta,
        convert: impl Fn(&[u8]) -> T,
    ) -> Result<Vec<T>, SceneError> {
        let accessor = meta.accessor;
        let size = component_size(meta.component);
        let elem = size * meta.dims;
        let total = meta
            .count
            .checked_mul(meta.dims)
            .ok_or_else(|| self.error(index, role, "count overflows"))?;
        let mut out = vec![T::default(); total];
        if let Some(view) = accessor.buffer_view {
            let (bytes, stride) = buffers::view(self.root, self.buffers, view.value(), self.ctx)?;
            let stride = stride.unwrap_or(elem);
            if stride < elem {
                return Err(self.error(
                    index,
                    role,
                    format!("byteStride {stride} is smaller than an element ({elem} bytes)"),
                ));
            }
            let offset = usize::try_from(accessor.byte_offset.map_or(0, |o| o.0))
                .map_err(|_| self.error(index, role, "byteOffset does not fit in memory"))?;
            if meta.count > 0 {
                let end = (meta.count - 1)
                    .checked_mul(stride)
                    .and_then(|n| n.checked_add(offset))
                    .and_then(|n| n.checked_add(elem));
                match end {
                    Some(end) if end <= bytes.len() => {}
                    _ => {
                        return Err(self.error(
                            index,
                            role,
                            format!(
                                "{} elements of {elem} bytes at offset {offset}, stride {stride} \
                                 do not fit in buffer view {} ({} bytes): out of range",
                                meta.count,
                                view.value(),
                                bytes.len()
                            ),
                        ))
                    }
                }
            }
            // Every range below is inside `bytes`: proven by the check above.
            for (i, values) in out.chunks_exact_mut(meta.dims).enumerate() {
                let start = offset + i * stride;
                let element = &bytes[start..start + elem];
                for (value, component) in values.iter_mut().zip(element.chunks_exact(size)) {
                    *value = convert(component);
                }
            }
        }
        if let Some(sparse) = &accessor.sparse {
            self.apply_sparse(index, role, meta, sparse, &mut out, &convert)?;
        }
        Ok(out)
    }

    fn apply_sparse<T: Copy>(
        &self,
        index: usize,
        role: &str,
        meta: &Meta,
        sparse: &json::accessor::sparse::Sparse,
        out: &mut [T],
        convert: &impl Fn(&[u8]) -> T,
    ) -> Result<(), SceneError> {
        let n = usize::try_from(sparse.count.0)
            .ok()
            .filter(|&n| n <= meta.count)
            .ok_or_else(|| {
                self.error(
                    index,
                    role,
                    format!(
                        "sparse count {} is over the accessor count {}",
                        sparse.count.0, meta.count
                    ),
                )
            })?;
        let Checked::Valid(index_type) = sparse.indices.component_type else {
            return Err(self.error(index, role, "invalid sparse index componentType"));
        };
        let isize_ = component_size(index_type.0);
        let elem = component_size(meta.component) * meta.dims;
        let slice = |view: usize, offset: u64, each: usize, what: &str| {
            let (bytes, _) = buffers::view(self.root, self.buffers, view, self.ctx)?;
            let start = usize::try_from(offset).ok();
            let end = start.and_then(|s| n.checked_mul(each).and_then(|len| len.checked_add(s)));
            match (start, end) {
                (Some(start), Some(end)) if end <= bytes.len() => Ok(&bytes[start..end]),
                _ => Err(self.error(
                    index,
                    role,
                    format!("sparse {what} do not fit in buffer view {view}: out of range"),
                )),
            }
        };
        let indices = slice(
            sparse.indices.buffer_view.value(),
            sparse.indices.byte_offset.0,
            isize_,
            "indices",
        )?;
        let values = slice(
            sparse.values.buffer_view.value(),
            sparse.values.byte_offset.0,
            elem,
            "values",
        )?;
        for (target, value) in indices.chunks_exact(isize_).zip(values.chunks_exact(elem)) {
            let target = to_u32(index_type.0, target) as usize;
            let slot = target
                .checked_mul(meta.dims)
                .and_then(|s| out.get_mut(s..s + meta.dims))
                .ok_or_else(|| {
                    self.error(
                        index,
                        role,
                        format!(
                            "sparse index {target} is out of range (count {})",
                            meta.count
                        ),
                    )
                })?;
            for (v, component) in slot.iter_mut().zip(value.chunks_exact(elem / meta.dims)) {
                *v = convert(component);
            }
        }
        Ok(())
    }

    /// Reads a float attribute of one of the `types` as `(dims, count * dims values)`.
    pub fn floats(
        &self,
        index: usize,
        role: &str,
        types: &[Type],
        accept: Accept,
        max_count: u64,
    ) -> Result<(usize, Vec<f32>), SceneError> {
        let meta = self.meta(index, role, max_count)?;
        let component_ok = match meta.component {
            ComponentType::F32 => true,
            ComponentType::U8 | ComponentType::U16 => accept != Accept::Float && meta.normalized,
            ComponentType::I8 | ComponentType::I16 => {
                accept == Accept::FloatOrNorm && meta.normalized
            }
            ComponentType::U32 => false,
        };
        if !types.contains(&meta.type_) || !component_ok {
            let wanted: Vec<&str> = types.iter().map(|t| type_name(*t)).collect();
            let components = match accept {
                Accept::Float => "FLOAT",
                Accept::FloatOrUnorm => "FLOAT or normalized UNSIGNED_BYTE/UNSIGNED_SHORT",
                Accept::FloatOrNorm => {
                    "FLOAT or normalized BYTE/SHORT/UNSIGNED_BYTE/UNSIGNED_SHORT"
                }
            };
            return Err(self.error(
                index,
                role,
                format!(
                    "must be {components} {}, got {}{} {} (KHR_mesh_quantization is not \
                     supported)",
                    wanted.join("/"),
                    if meta.normalized { "normalized " } else { "" },
                    component_name(meta.component),
                    type_name(meta.type_)
                ),
            ));
        }
        let (c, n) = (meta.component, meta.normalized);
        let values = self.read(index, role, &meta, |b| to_f32(c, n, b))?;
        if values.iter().any(|v| !v.is_finite()) {
            return Err(self.error(index, role, "holds a non-finite value (NaN or infinity)"));
        }
        Ok((meta.dims, values))
    }

    /// Reads a matrix accessor (FLOAT MAT4, column-major) as one matrix per element, every
    /// value finite.
    pub fn mat4s(
        &self,
        index: usize,
        role: &str,
        max_count: u64,
    ) -> Result<Vec<glam::Mat4>, SceneError> {
        let (_, values) = self.floats(index, role, &[Type::Mat4], Accept::Float, max_count)?;
        Ok(values
            .chunks_exact(16)
            .map(glam::Mat4::from_cols_slice)
            .collect())
    }

    /// Reads a JOINTS accessor (UNSIGNED_BYTE / UNSIGNED_SHORT VEC4, not normalized) as four
    /// joint indices per vertex.
    pub fn joints(
        &self,
        index: usize,
        role: &str,
        max_count: u64,
    ) -> Result<Vec<[u16; 4]>, SceneError> {
        let meta = self.meta(index, role, max_count)?;
        let ok = matches!(meta.component, ComponentType::U8 | ComponentType::U16)
            && meta.type_ == Type::Vec4
            && !meta.normalized;
        if !ok {
            return Err(self.error(
                index,
                role,
                format!(
                    "joints must be UNSIGNED_BYTE/UNSIGNED_SHORT VEC4 (not normalized), got {}{} \
                     {}",
                    if meta.normalized { "normalized " } else { "" },
                    component_name(meta.component),
                    type_name(meta.type_)
                ),
            ));
        }
        let c = meta.component;
        // Both component types fit u16.
        let values = self.read(index, role, &meta, |b| to_u32(c, b) as u16)?;
        Ok(values
            .chunks_exact(4)
            .map(|j| [j[0], j[1], j[2], j[3]])
            .collect())
    }

    /// Reads an index accessor (UNSIGNED_BYTE/SHORT/INT SCALAR).
    pub fn indices(
        &self,
        index: usize,
        role: &str,
        max_count: u64,
    ) -> Result<Vec<u32>, SceneError> {
        let meta = self.meta(index, role, max_count)?;
        let ok = matches!(
            meta.component,
            ComponentType::U8 | ComponentType::U16 | ComponentType::U32
        ) && meta.type_ == Type::Scalar;
        if !ok {
            return Err(self.error(
                index,
                role,
                format!(
                    "indices must be UNSIGNED_BYTE/SHORT/INT SCALAR, got {} {}",
                    component_name(meta.component),
                    type_name(meta.type_)
                ),
            ));
        }
        let c = meta.component;
        self.read(index, role, &meta, |b| to_u32(c, b))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalised_integers_follow_the_gltf_rules() {
        assert_eq!(to_f32(ComponentType::U8, true, &[255]), 1.0);
        assert_eq!(to_f32(ComponentType::U16, true, &[0xFF, 0xFF]), 1.0);
        assert_eq!(to_f32(ComponentType::I8, true, &[0x80]), -1.0);
        assert_eq!(to_f32(ComponentType::I16, true, &[0x01, 0x80]), -1.0);
        assert_eq!(to_f32(ComponentType::U8, false, &[7]), 7.0);
        assert_eq!(
            to_f32(ComponentType::F32, false, &1.5f32.to_le_bytes()),
            1.5
        );
        assert_eq!(to_u32(ComponentType::U16, &[1, 2]), 0x0201);
    }
}
