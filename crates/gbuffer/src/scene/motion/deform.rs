//! The CPU reference deformation: morph targets, then linear blend skinning. The GPU
//! skinning shader is tested against this, so the formula is fixed:
//!
//! ```text
//! morph:  p' = p + Σ_k w_k·dp_k ;  n' = n + Σ_k w_k·dn_k ;  t'.xyz = t.xyz + Σ_k w_k·dt_k
//!         (t'.w = t.w)
//! skin (only when the primitive has skin weights and joint matrices are given):
//!     S = Σ_i weight_i · J[joint_i]          (slots of weight 0 skipped)
//!     p'' = S · (p', 1)
//!     n'' = cofactor(mat3(S)) · n'           (columns cross(c1,c2), cross(c2,c0), cross(c0,c1))
//!     t''.xyz = mat3(S) · t'.xyz
//! n = normalize(n'') (the rest normal if zero), t.xyz = normalize(t''.xyz) (the rest
//! tangent if zero)
//! ```
//!
//! Skinned output is in world space (the instance's node transform is not applied, as glTF
//! says); unskinned output stays in object space.

use crate::scene::{Aabb, Pose, Primitive, Scene, Vertex};
use glam::{Mat3, Mat4, Vec3};

/// The cofactor matrix of `m` (inverse-transpose times determinant): it carries normals
/// through `m` without a division, and stays right for mirroring and non-uniform scale.
pub fn cofactor(m: &Mat3) -> Mat3 {
    Mat3::from_cols(
        m.y_axis.cross(m.z_axis),
        m.z_axis.cross(m.x_axis),
        m.x_axis.cross(m.y_axis),
    )
}

/// The vertices of `primitive` morphed with `weights` (one per target; missing ones are 0)
/// and, when it has skin weights and `joints` is given, skinned with the joint matrices
/// `joints` (see [`Pose::joint_matrices`]; a joint index past them contributes nothing).
pub fn deform_primitive(
    primitive: &Primitive,
    weights: &[f32],
    joints: Option<&[Mat4]>,
) -> Vec<Vertex> {
    let active: Vec<(usize, f32)> = weights
        .iter()
        .copied()
        .enumerate()
        .filter(|&(k, w)| w != 0.0 && k < primitive.targets.len())
        .collect();
    let skin = primitive.skin.as_ref().zip(joints);
    if active.is_empty() && skin.is_none() {
        return primitive.vertices.clone();
    }
    let mut out = primitive.vertices.clone();
    for (i, v) in out.iter_mut().enumerate() {
        let rest_n = Vec3::from_array(v.normal);
        let rest_t = Vec3::from_slice(&v.tangent[..3]);
        let (mut p, mut n, mut t) = (Vec3::from_array(v.position), rest_n, rest_t);
        for &(k, w) in &active {
            let target = &primitive.targets[k];
            let delta = |d: &[[f32; 3]]| d.get(i).map_or(Vec3::ZERO, |d| Vec3::from_array(*d));
            p += w * delta(&target.positions);
            n += w * delta(&target.normals);
            t += w * delta(&target.tangents);
        }
        if let Some((skin, joints)) = skin {
            let (Some(js), Some(ws)) = (skin.joints.get(i), skin.weights.get(i)) else {
                continue;
            };
            let mut s = Mat4::ZERO;
            for (&j, &w) in js.iter().zip(ws) {
                if w == 0.0 {
                    continue;
                }
                if let Some(m) = joints.get(usize::from(j)) {
                    s += *m * w;
                }
            }
            let m3 = Mat3::from_mat4(s);
            p = s.transform_point3(p);
            n = cofactor(&m3) * n;
            t = m3 * t;
        }
        v.position = p.to_array();
        v.normal = n.try_normalize().unwrap_or(rest_n).to_array();
        let t = t.try_normalize().unwrap_or(rest_t);
        v.tangent = [t.x, t.y, t.z, v.tangent[3]];
    }
    out
}

/// The vertices of instance `instance` under `pose`: its node's morph weights from
/// `pose.weights`, and, when the instance is skinned, its skin's joint matrices under the
/// world transforms `worlds` (from [`Pose::world_transforms`]). Skinned vertices come out
/// in world space, others in object space. Empty for an instance that does not exist.
pub fn deform_instance(
    scene: &Scene,
    instance: usize,
    pose: &Pose,
    worlds: &[Mat4],
) -> Vec<Vertex> {
    let Some(inst) = scene.instances.get(instance) else {
        return Vec::new();
    };
    let Some(primitive) = scene.primitives.get(inst.primitive) else {
        return Vec::new();
    };
    let weights = pose.weights.get(inst.node).map_or(&[][..], Vec::as_slice);
    let joints = inst.skin.map(|s| Pose::joint_matrices(scene, s, worlds));
    deform_primitive(primitive, weights, joints.as_deref())
}

/// World bounds of every instance under `pose` (`worlds` from [`Pose::world_transforms`]):
/// skinned instances from their deformed world-space vertices, others from their morphed
/// vertices under the node's world transform (or the primitive's bounds when nothing
/// morphs it). What framing and shadow maps follow while the model moves.
pub fn posed_bounds(scene: &Scene, pose: &Pose, worlds: &[Mat4]) -> Aabb {
    let joints: Vec<Vec<Mat4>> = (0..scene.skins.len())
        .map(|s| Pose::joint_matrices(scene, s, worlds))
        .collect();
    let mut bounds = Aabb::EMPTY;
    for inst in &scene.instances {
        let Some(primitive) = scene.primitives.get(inst.primitive) else {
            continue;
        };
        let weights = pose.weights.get(inst.node).map_or(&[][..], Vec::as_slice);
        let skin = inst.skin.and_then(|s| joints.get(s)).map(Vec::as_slice);
        let world = worlds.get(inst.node).copied().unwrap_or(inst.world);
        let morphs = weights
            .iter()
            .take(primitive.targets.len())
            .any(|&w| w != 0.0);
        let skinned = skin.is_some() && primitive.skin.is_some();
        if !morphs && !skinned {
            bounds = bounds.union(&primitive.bounds.transformed(&world));
            continue;
        }
        let mut local = Aabb::EMPTY;
        for v in deform_primitive(primitive, weights, skin) {
            local.add_point(Vec3::from_array(v.position));
        }
        let placed = if skinned {
            local
        } else {
            local.transformed(&world)
        };
        bounds = bounds.union(&placed);
    }
    bounds
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{MorphTarget, SkinWeights, MAX_INFLUENCES};

    fn triangle() -> Primitive {
        let v = |x: f32, y: f32| Vertex {
            position: [x, y, 0.0],
            normal: [0.0, 0.0, 1.0],
            tangent: [1.0, 0.0, 0.0, 1.0],
            ..Vertex::default()
        };
        Primitive {
            vertices: vec![v(0.0, 0.0), v(1.0, 0.0), v(0.0, 1.0)],
            indices: vec![0, 1, 2],
            ..Primitive::default()
        }
    }

    #[test]
    fn cofactor_is_det_times_inverse_transpose() {
        let m = Mat3::from_cols(
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(0.5, 3.0, 0.0),
            Vec3::new(0.0, 1.0, 4.0),
        );
        let expected = m.inverse().transpose() * m.determinant();
        assert!(cofactor(&m).abs_diff_eq(expected, 1e-5));
    }

    #[test]
    fn morph_adds_weighted_displacements() {
        let mut p = triangle();
        p.targets = vec![MorphTarget {
            positions: vec![[0.0, 0.0, 2.0]; 3],
            ..MorphTarget::default()
        }];
        let out = deform_primitive(&p, &[0.25], None);
        assert_eq!(out[1].position, [1.0, 0.0, 0.5]);
        assert_eq!(deform_primitive(&p, &[], None), p.vertices);
    }

    #[test]
    fn skin_blends_joint_matrices_and_carries_normals_by_the_cofactor() {
        let mut p = triangle();
        let mut joints = [0u16; MAX_INFLUENCES];
        joints[1] = 1;
        let mut weights = [0.0; MAX_INFLUENCES];
        weights[0] = 0.5;
        weights[1] = 0.5;
        p.skin = Some(SkinWeights {
            joints: vec![joints; 3],
            weights: vec![weights; 3],
        });
        // Joint 0 identity, joint 1 scales x by 3: S = diag(2, 1, 1).
        let j = [Mat4::IDENTITY, Mat4::from_scale(Vec3::new(3.0, 1.0, 1.0))];
        let out = deform_primitive(&p, &[], Some(&j));
        assert_eq!(out[1].position, [2.0, 0.0, 0.0]);
        assert_eq!(out[0].normal, [0.0, 0.0, 1.0]);
        assert_eq!(out[0].tangent, [1.0, 0.0, 0.0, 1.0]);
        // Without joint matrices the primitive is not skinned.
        assert_eq!(deform_primitive(&p, &[], None), p.vertices);
    }
}
