//! Collider shapes against a tail sphere: the signed distance between the surfaces
//! (negative when they overlap) and the direction that pushes the tail out (or, for
//! `inside` shapes, back in). Formulas of `VRMC_springBone` and
//! `VRMC_springBone_extended_collider`'s reference implementations.

use crate::scene::ColliderShape;
use glam::{Mat3, Mat4, Vec3};

/// The distance and push direction of a tail sphere at `p` (world space) of radius
/// `hit_radius` against `shape` placed by the collider node's world transform `world`.
pub(crate) fn collide(
    shape: &ColliderShape,
    world: &Mat4,
    p: Vec3,
    hit_radius: f32,
) -> (f32, Vec3) {
    match *shape {
        ColliderShape::Sphere {
            offset,
            radius,
            inside,
        } => {
            let delta = p - world.transform_point3(offset);
            surface(delta, radius, hit_radius, inside)
        }
        ColliderShape::Capsule {
            offset,
            tail,
            radius,
            inside,
        } => {
            let head = world.transform_point3(offset);
            let axis = world.transform_point3(tail) - head;
            let mut delta = p - head;
            let along = axis.dot(delta);
            let len2 = axis.length_squared();
            if along > len2 {
                delta -= axis;
            } else if along > 0.0 && len2 > 0.0 {
                delta -= axis * (along / len2);
            }
            surface(delta, radius, hit_radius, inside)
        }
        ColliderShape::Plane { offset, normal } => {
            let normal_matrix = Mat3::from_mat4(*world).inverse().transpose();
            let n = (normal_matrix * normal).try_normalize().unwrap_or(normal);
            let delta = p - world.transform_point3(offset);
            (delta.dot(n) - hit_radius, n)
        }
    }
}

/// Distance and direction for a tail at `delta` from the nearest point of a sphere's or
/// capsule's axis.
fn surface(delta: Vec3, radius: f32, hit_radius: f32, inside: bool) -> (f32, Vec3) {
    let dir = delta.normalize_or_zero();
    let length = delta.length();
    if inside {
        (radius - hit_radius - length, -dir)
    } else {
        (length - radius - hit_radius, dir)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sphere_overlap_is_negative_and_pushes_outward() {
        let s = ColliderShape::Sphere {
            offset: Vec3::ZERO,
            radius: 1.0,
            inside: false,
        };
        let (d, dir) = collide(&s, &Mat4::IDENTITY, Vec3::new(0.5, 0.0, 0.0), 0.25);
        assert!((d + 0.75).abs() < 1e-6);
        assert_eq!(dir, Vec3::X);
    }

    #[test]
    fn inside_sphere_pulls_back_in() {
        let s = ColliderShape::Sphere {
            offset: Vec3::ZERO,
            radius: 1.0,
            inside: true,
        };
        let (d, dir) = collide(&s, &Mat4::IDENTITY, Vec3::new(2.0, 0.0, 0.0), 0.0);
        assert!((d + 1.0).abs() < 1e-6);
        assert_eq!(dir, Vec3::NEG_X);
    }

    #[test]
    fn capsule_measures_from_the_nearest_axis_point() {
        let c = ColliderShape::Capsule {
            offset: Vec3::ZERO,
            tail: Vec3::new(0.0, 2.0, 0.0),
            radius: 0.5,
            inside: false,
        };
        let (d, dir) = collide(&c, &Mat4::IDENTITY, Vec3::new(1.0, 1.0, 0.0), 0.0);
        assert!((d - 0.5).abs() < 1e-6);
        assert_eq!(dir, Vec3::X);
        let (d, _) = collide(&c, &Mat4::IDENTITY, Vec3::new(0.0, 3.0, 0.0), 0.0);
        assert!((d - 0.5).abs() < 1e-6);
    }

    #[test]
    fn plane_uses_the_transformed_normal() {
        let p = ColliderShape::Plane {
            offset: Vec3::ZERO,
            normal: Vec3::Z,
        };
        let world = Mat4::from_rotation_y(std::f32::consts::FRAC_PI_2);
        let (d, dir) = collide(&p, &world, Vec3::new(-1.0, 0.0, 0.0), 0.25);
        assert!((dir - Vec3::X).length() < 1e-6);
        assert!((d + 1.25).abs() < 1e-6);
    }
}
