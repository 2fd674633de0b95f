//! Expression material binds applied to a material: the colours and texture transforms a
//! pose sets (`Pose::material_colors`, `Pose::texture_transforms`).

use super::Pose;
use crate::scene::{Material, MaterialColorType, TextureRef};

/// The materials a pose changes, in index order, each once.
pub fn bound_materials(pose: &Pose) -> Vec<usize> {
    let mut out: Vec<usize> = pose
        .material_colors
        .iter()
        .map(|c| c.material)
        .chain(pose.texture_transforms.iter().map(|t| t.material))
        .collect();
    out.sort_unstable();
    out.dedup();
    out
}

/// Material `index` (`material`) as `pose` sets it: its bound colours replaced, and every
/// texture's offset and scale set by a texture-transform bind (rotation kept).
pub fn posed_material(material: &Material, index: usize, pose: &Pose) -> Material {
    let mut m = material.clone();
    for c in pose.material_colors.iter().filter(|c| c.material == index) {
        let rgb = c.value.truncate();
        match c.kind {
            MaterialColorType::Color => m.base_color_factor = c.value,
            MaterialColorType::EmissionColor => m.emissive_factor = rgb,
            MaterialColorType::ShadeColor => {
                if let Some(t) = &mut m.mtoon {
                    t.shade_color = rgb;
                }
            }
            MaterialColorType::MatcapColor => {
                if let Some(t) = &mut m.mtoon {
                    t.matcap_factor = rgb;
                }
            }
            MaterialColorType::RimColor => {
                if let Some(t) = &mut m.mtoon {
                    t.rim_color = rgb;
                }
            }
            MaterialColorType::OutlineColor => {
                if let Some(t) = &mut m.mtoon {
                    t.outline_color = rgb;
                }
            }
        }
    }
    for t in pose
        .texture_transforms
        .iter()
        .filter(|t| t.material == index)
    {
        let set = |r: &mut Option<TextureRef>| {
            if let Some(r) = r {
                r.transform.offset = t.offset;
                r.transform.scale = t.scale;
            }
        };
        set(&mut m.base_color_texture);
        set(&mut m.metallic_roughness_texture);
        set(&mut m.normal_texture);
        set(&mut m.occlusion_texture);
        set(&mut m.emissive_texture);
        if let Some(mtoon) = &mut m.mtoon {
            set(&mut mtoon.shade_multiply_texture);
            set(&mut mtoon.shading_shift_texture);
            set(&mut mtoon.rim_multiply_texture);
            set(&mut mtoon.outline_width_texture);
            set(&mut mtoon.uv_animation_mask_texture);
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::motion::{MaterialColorValue, TextureTransformValue};
    use crate::scene::{MToonMaterial, Scene, TextureTransform};
    use glam::{Vec2, Vec3, Vec4};

    #[test]
    fn binds_replace_colours_and_texture_offsets() {
        let mut material = Material {
            mtoon: Some(MToonMaterial::default()),
            base_color_texture: Some(TextureRef {
                texture: 0,
                tex_coord: 0,
                transform: TextureTransform {
                    rotation: 0.5,
                    ..TextureTransform::default()
                },
            }),
            ..Material::default()
        };
        material.name = "face".into();
        let mut pose = Pose::rest(&Scene::default());
        pose.material_colors.push(MaterialColorValue {
            material: 2,
            kind: MaterialColorType::ShadeColor,
            value: Vec4::new(0.1, 0.2, 0.3, 1.0),
        });
        pose.material_colors.push(MaterialColorValue {
            material: 2,
            kind: MaterialColorType::Color,
            value: Vec4::new(1.0, 0.0, 0.0, 0.5),
        });
        pose.texture_transforms.push(TextureTransformValue {
            material: 2,
            scale: Vec2::new(0.5, 0.5),
            offset: Vec2::new(0.25, 0.0),
        });
        assert_eq!(bound_materials(&pose), vec![2]);
        let posed = posed_material(&material, 2, &pose);
        assert_eq!(posed.base_color_factor, Vec4::new(1.0, 0.0, 0.0, 0.5));
        assert_eq!(
            posed.mtoon.as_ref().map(|t| t.shade_color),
            Some(Vec3::new(0.1, 0.2, 0.3))
        );
        let transform = posed.base_color_texture.map(|t| t.transform);
        assert_eq!(
            transform,
            Some(TextureTransform {
                offset: Vec2::new(0.25, 0.0),
                rotation: 0.5,
                scale: Vec2::new(0.5, 0.5),
            })
        );
        // Another material index is untouched.
        assert_eq!(posed_material(&material, 1, &pose), material);
    }
}
