//! A look file assigning face / eyebrow / hair / body to a small glTF scene (written by the
//! test) drives the right shading models, flags and stencil bits at probe pixels, and the
//! eyebrow custom depth holds only eyebrows.

mod common;

use common::gbuffer::render_gbuffer;
use glam::Vec3;
use sumi_gbuffer::camera::View;
use sumi_gbuffer::encoding::{FLAG_EYEBROW, FLAG_OUTLINE, FLAG_RECEIVES_HAIR_SHADOW};
use sumi_gbuffer::gpu_types::{STENCIL_EYEBROW, STENCIL_FACE, STENCIL_HAIR, STENCIL_TOON};
use sumi_gbuffer::scene::{load, Limits};
use sumi_gbuffer::ShadingModel;

/// (node/material name, centre, half width, half height)
const QUADS: [(&str, [f32; 3], f32, f32); 5] = [
    ("Face", [0.0, 0.0, 0.0], 1.2, 1.2),
    ("Brow", [0.5, 0.7, 0.05], 0.3, 0.25),
    ("Hair", [0.0, 1.1, 0.2], 1.3, 0.3),
    ("Body", [0.0, -1.6, 0.0], 1.2, 0.35),
    ("Prop", [1.7, 0.0, 0.0], 0.3, 0.3),
];

const LOOK: &str = r#"
[[heads]]
name = "head"
node = "HeadNode"
front = [0.0, 0.0, 1.0]
right = [-1.0, 0.0, 0.0]

[[materials]]
match = "Face*"
model = "face"
head = "head"

[[materials]]
match = "Brow*"
model = "eyebrow"

[[materials]]
match = "Hair*"
model = "hair"

[[materials]]
match = "Body*"
model = "body"
outline = false
"#;

#[test]
fn look_file_drives_models_flags_stencil_and_the_eyebrow_custom_depth() {
    let dir = std::env::temp_dir().join(format!("sumi-look-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let model = dir.join("quads.glb");
    let look = dir.join("quads.look.toml");
    std::fs::write(&model, common::glb::quads_glb(&QUADS)).unwrap();
    std::fs::write(&look, LOOK).unwrap();
    let scene = load(&model, Some(&look), &Limits::default()).unwrap_or_else(|e| panic!("{e}"));
    std::fs::remove_dir_all(&dir).ok();

    let device = common::validated_device();
    let (w, h) = (160, 160);
    let view = View::look_at(
        Vec3::new(0.0, 0.0, 6.0),
        Vec3::ZERO,
        45f32.to_radians(),
        w,
        h,
    );
    let g = render_gbuffer(&device, &scene, &view);
    let probe = |p: [f32; 3]| {
        let (x, y, _) = view.project(Vec3::from(p)).unwrap();
        let (x, y) = (x as u32, y as u32);
        (
            g.at(x, y),
            u32::from(g.stencil[(y * w + x) as usize]),
            g.custom_depth[(y * w + x) as usize],
        )
    };
    let name = |i: u16| g.material_names[usize::from(i)].as_str();

    let (face, stencil, custom) = probe([-0.6, -0.3, 0.0]);
    assert_eq!(face.shading_model, ShadingModel::ToonFace as u8);
    assert_eq!(name(face.material_index), "Face_mat");
    assert_eq!(face.flags, FLAG_RECEIVES_HAIR_SHADOW | FLAG_OUTLINE);
    assert_eq!(stencil, STENCIL_FACE | STENCIL_TOON);
    assert_eq!(custom, 1.0);

    let (brow, stencil, custom) = probe([0.5, 0.55, 0.05]);
    assert_eq!(brow.shading_model, ShadingModel::ToonBody as u8);
    assert_eq!(brow.flags & FLAG_EYEBROW, FLAG_EYEBROW);
    assert_eq!(stencil, STENCIL_EYEBROW | STENCIL_TOON);
    assert!(custom < 1.0);

    let (hair, stencil, custom) = probe([0.5, 0.88, 0.2]);
    assert_eq!(hair.shading_model, ShadingModel::ToonHair as u8);
    assert_eq!(stencil, STENCIL_HAIR | STENCIL_TOON);
    assert!(
        custom < 1.0,
        "the brow under the fringe is in the custom depth"
    );

    let (body, stencil, _) = probe([0.0, -1.6, 0.0]);
    assert_eq!(body.shading_model, ShadingModel::ToonBody as u8);
    assert_eq!(
        body.flags & FLAG_OUTLINE,
        0,
        "the look turned the outline off"
    );
    assert_eq!(stencil, STENCIL_TOON);

    let (prop, stencil, _) = probe([1.7, 0.0, 0.0]);
    assert_eq!(
        prop.shading_model,
        ShadingModel::DefaultLit as u8,
        "unmatched materials stay default lit"
    );
    assert_eq!(stencil, 0);

    // The custom depth holds eyebrows only: wherever it is written the pixel is an eyebrow
    // or hair covering one, and every visible eyebrow pixel is in it at its scene depth.
    let mut written = 0;
    for i in 0..(w * h) as usize {
        let (x, y) = (i as u32 % w, i as u32 / w);
        let px = g.at(x, y);
        let stencil = u32::from(g.stencil[i]);
        if g.custom_depth[i] < 1.0 {
            written += 1;
            assert!(
                stencil & (STENCIL_EYEBROW | STENCIL_HAIR) != 0,
                "custom depth at ({x}, {y}) over a non-eyebrow pixel (stencil {stencil})"
            );
        }
        if px.flags & FLAG_EYEBROW != 0 && g.depth[i] < 1.0 {
            assert!(
                (g.custom_depth[i] - g.depth[i]).abs() < 1e-6,
                "eyebrow pixel ({x}, {y}) missing from the custom depth"
            );
        }
    }
    assert!(
        written > 100,
        "the brow is in the custom depth ({written} texels)"
    );
    common::assert_clean(&device);
}
