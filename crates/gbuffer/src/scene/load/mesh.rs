//! Mesh primitives: attributes into interleaved vertices, indices checked and converted to
//! triangle lists, missing normals and tangents generated; skin weights
//! ([`super::weights`]) and morph targets ([`super::morph`]) read alongside and un-indexed
//! with the vertices when flat normals are generated.

use super::accessor::{Accept, Accessors};
use super::{label, morph, tangents, weights, Ctx};
use crate::scene::{Aabb, Material, Primitive, SceneError, Vertex};
use glam::Vec3;
use gltf::json::{self, accessor::Type, mesh::Mode, mesh::Semantic, validation::Checked};
use std::borrow::Cow;

/// The primitives of every mesh.
pub(crate) struct Meshes {
    /// All primitives, mesh after mesh.
    pub primitives: Vec<Primitive>,
    /// For each glTF mesh, the indices of its primitives in `primitives`.
    pub by_mesh: Vec<Vec<usize>>,
    /// Whether a primitive without a material uses the default material.
    pub uses_default_material: bool,
}

/// Running totals checked against the caps.
struct Totals {
    vertices: u64,
    indices: u64,
    morph_values: u64,
}

/// Builds the primitives of every mesh. `default_material` is the index a primitive without
/// a material gets; `joint_bounds` (from [`super::skin::joint_bounds`]) bounds each mesh's
/// joint indices.
pub(crate) fn build(
    root: &json::Root,
    buffers: &[Cow<'_, [u8]>],
    materials: &[Material],
    default_material: usize,
    joint_bounds: &[Option<(usize, String)>],
    ctx: &Ctx,
) -> Result<Meshes, SceneError> {
    let accessors = Accessors { root, buffers, ctx };
    let mut out = Meshes {
        primitives: Vec::new(),
        by_mesh: Vec::with_capacity(root.meshes.len()),
        uses_default_material: false,
    };
    let mut totals = Totals {
        vertices: 0,
        indices: 0,
        morph_values: 0,
    };
    for (m, mesh) in root.meshes.iter().enumerate() {
        let mut indices = Vec::with_capacity(mesh.primitives.len());
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            let what = format!("{} primitive {p}", label("mesh", m, mesh.name.as_deref()));
            let material = match primitive.material {
                Some(i) if i.value() < materials.len() => i.value(),
                Some(i) => {
                    return Err(
                        ctx.content(format!("{what}: material {} does not exist", i.value()))
                    )
                }
                None => {
                    out.uses_default_material = true;
                    default_material
                }
            };
            let built = build_primitive(
                &accessors,
                primitive,
                what,
                (material, materials.get(material)),
                joint_bounds.get(m).and_then(Option::as_ref),
                &mut totals,
            )?;
            indices.push(out.primitives.len());
            out.primitives.push(built);
        }
        out.by_mesh.push(indices);
    }
    Ok(out)
}

fn mode_name(mode: Mode) -> &'static str {
    match mode {
        Mode::Points => "POINTS",
        Mode::Lines => "LINES",
        Mode::LineLoop => "LINE_LOOP",
        Mode::LineStrip => "LINE_STRIP",
        Mode::Triangles => "TRIANGLES",
        Mode::TriangleStrip => "TRIANGLE_STRIP",
        Mode::TriangleFan => "TRIANGLE_FAN",
    }
}

/// Triangle-list indices for `mode`, per the glTF spec's vertex order for strips and fans.
pub(crate) fn to_triangle_list(mode: Mode, indices: Vec<u32>) -> Vec<u32> {
    match mode {
        Mode::TriangleStrip => {
            let n = indices.len().saturating_sub(2);
            let mut out = Vec::with_capacity(n * 3);
            for i in 0..n {
                // Triangle i is (v_i, v_{i+1+i%2}, v_{i+2-i%2}): every other one flipped.
                let flip = i % 2;
                out.extend([indices[i], indices[i + 1 + flip], indices[i + 2 - flip]]);
            }
            out
        }
        Mode::TriangleFan => {
            let n = indices.len().saturating_sub(2);
            let mut out = Vec::with_capacity(n * 3);
            for i in 0..n {
                out.extend([indices[i + 1], indices[i + 2], indices[0]]);
            }
            out
        }
        _ => {
            let mut indices = indices;
            indices.truncate(indices.len() / 3 * 3);
            indices
        }
    }
}

fn build_primitive(
    accessors: &Accessors,
    primitive: &json::mesh::Primitive,
    what: String,
    (material_index, material): (usize, Option<&Material>),
    joint_bound: Option<&(usize, String)>,
    totals: &mut Totals,
) -> Result<Primitive, SceneError> {
    let ctx = accessors.ctx;
    let limits = ctx.limits;
    let mode = match primitive.mode {
        Checked::Valid(m @ (Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan)) => m,
        Checked::Valid(m) => {
            return Err(ctx.content(format!(
                "{what}: unsupported primitive mode {} (only triangles, strips and fans)",
                mode_name(m)
            )))
        }
        Checked::Invalid => return Err(ctx.content(format!("{what}: invalid primitive mode"))),
    };
    let attribute = |s: Semantic| {
        primitive
            .attributes
            .get(&Checked::Valid(s))
            .map(|i| i.value())
    };
    let vertex_room = limits.max_vertices.saturating_sub(totals.vertices);
    let position = attribute(Semantic::Positions)
        .ok_or_else(|| ctx.content(format!("{what}: no POSITION attribute")))?;
    let (_, positions) = accessors.floats(
        position,
        &format!("POSITION of {what}"),
        &[Type::Vec3],
        Accept::Float,
        vertex_room,
    )?;
    let count = positions.len() / 3;
    if u32::try_from(count).is_err() {
        return Err(ctx.too_large(format!(
            "{what}: {count} vertices do not fit 32-bit indices"
        )));
    }
    // Reads an optional attribute that must have one value per vertex.
    let optional = |s: Semantic, types: &[Type], accept: Accept| {
        let Some(index) = attribute(s.clone()) else {
            return Ok(None);
        };
        let role = format!("{} of {what}", s.to_string());
        let (dims, values) = accessors.floats(index, &role, types, accept, vertex_room)?;
        if values.len() / dims != count {
            return Err(ctx.content(format!(
                "accessor {index} ({role}): count {} differs from POSITION's {count}",
                values.len() / dims
            )));
        }
        Ok(Some((dims, values)))
    };
    let normals = optional(Semantic::Normals, &[Type::Vec3], Accept::Float)?;
    let tangents = optional(Semantic::Tangents, &[Type::Vec4], Accept::Float)?;
    let uv0 = optional(Semantic::TexCoords(0), &[Type::Vec2], Accept::FloatOrUnorm)?;
    let uv1 = optional(Semantic::TexCoords(1), &[Type::Vec2], Accept::FloatOrUnorm)?;
    let colors = optional(
        Semantic::Colors(0),
        &[Type::Vec3, Type::Vec4],
        Accept::FloatOrUnorm,
    )?;

    let mut vertices = vec![Vertex::default(); count];
    let mut bounds = Aabb::EMPTY;
    for (i, v) in vertices.iter_mut().enumerate() {
        let at = |values: &[f32], dims: usize, k: usize| values[i * dims + k];
        v.position = [0, 1, 2].map(|k| at(&positions, 3, k));
        bounds.add_point(Vec3::from_array(v.position));
        v.normal = match &normals {
            Some((_, n)) => Vec3::from_array([0, 1, 2].map(|k| at(n, 3, k)))
                .normalize_or(Vec3::Z)
                .to_array(),
            None => [0.0, 0.0, 1.0],
        };
        if let Some((_, t)) = &tangents {
            let w = if at(t, 4, 3) < 0.0 { -1.0 } else { 1.0 };
            let xyz = Vec3::from_array([0, 1, 2].map(|k| at(t, 4, k)))
                .normalize_or(Vec3::from_array(v.normal).any_orthonormal_vector());
            v.tangent = [xyz.x, xyz.y, xyz.z, w];
        }
        v.uv0 = match &uv0 {
            Some((_, uv)) => [at(uv, 2, 0), at(uv, 2, 1)],
            None => [0.0, 0.0],
        };
        v.uv1 = match &uv1 {
            Some((_, uv)) => [at(uv, 2, 0), at(uv, 2, 1)],
            None => v.uv0,
        };
        v.color = match &colors {
            Some((3, c)) => [at(c, 3, 0), at(c, 3, 1), at(c, 3, 2), 1.0],
            Some((dims, c)) => [0, 1, 2, 3].map(|k| at(c, *dims, k)),
            None => [1.0; 4],
        };
    }

    let mut skin = weights::read(accessors, primitive, &what, count, joint_bound)?;
    let mut targets = morph::read(accessors, primitive, &what, count, &mut totals.morph_values)?;

    let index_room = limits.max_indices.saturating_sub(totals.indices);
    let raw_indices = match primitive.indices {
        Some(index) => {
            let role = format!("indices of {what}");
            let indices = accessors.indices(index.value(), &role, index_room)?;
            if let Some((at, &bad)) = indices
                .iter()
                .enumerate()
                .find(|(_, &i)| i as usize >= count)
            {
                return Err(ctx.content(format!(
                    "accessor {} ({role}): index {at} is {bad}, beyond the vertex count {count}",
                    index.value()
                )));
            }
            indices
        }
        None => (0..count as u32).collect(),
    };
    if mode == Mode::Triangles && raw_indices.len() % 3 != 0 {
        tracing::warn!(
            "{}: {what}: {} indices is not a multiple of 3; the last triangle is dropped",
            ctx.path.display(),
            raw_indices.len()
        );
    }
    let mut indices = to_triangle_list(mode, raw_indices);
    // Flat normals un-index the primitive: one vertex per index. Checked before allocating.
    let final_vertices = if normals.is_none() {
        indices.len()
    } else {
        vertices.len()
    };
    totals.vertices = totals.vertices.saturating_add(final_vertices as u64);
    totals.indices = totals.indices.saturating_add(indices.len() as u64);
    if totals.vertices > limits.max_vertices {
        return Err(ctx.too_large(format!(
            "{what}: {} vertices in all, the limit (max_vertices) is {}",
            totals.vertices, limits.max_vertices
        )));
    }
    if totals.indices > limits.max_indices {
        return Err(ctx.too_large(format!(
            "{what}: {} indices in all, the limit (max_indices) is {}",
            totals.indices, limits.max_indices
        )));
    }
    if normals.is_none() {
        // Vertex k becomes old vertex indices[k]: skin weights and targets follow.
        skin = skin.map(|s| weights::remap(s, &indices));
        targets = morph::remap(targets, &indices);
        tangents::flat_normals(&mut vertices, &mut indices);
    }
    if tangents.is_none() {
        match material.and_then(|m| m.normal_texture) {
            Some(normal_map) => {
                tangents::generate_tangents(&mut vertices, &indices, normal_map.tex_coord)
            }
            None => tangents::fallback_tangents(&mut vertices),
        }
    }
    Ok(Primitive {
        name: what,
        vertices,
        indices,
        material: material_index,
        bounds,
        skin,
        targets,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strips_and_fans_follow_the_spec_order() {
        assert_eq!(
            to_triangle_list(Mode::TriangleStrip, vec![0, 1, 2, 3, 4]),
            vec![0, 1, 2, 1, 3, 2, 2, 3, 4]
        );
        assert_eq!(
            to_triangle_list(Mode::TriangleFan, vec![0, 1, 2, 3]),
            vec![1, 2, 0, 2, 3, 0]
        );
        assert_eq!(
            to_triangle_list(Mode::TriangleStrip, vec![0, 1]),
            Vec::<u32>::new()
        );
        assert_eq!(
            to_triangle_list(Mode::Triangles, vec![0, 1, 2, 3]),
            vec![0, 1, 2]
        );
    }
}
