//! CPU tests of the twins on small synthetic inputs.

use super::outline::{coverage, edges, side_kind, word_material};
use super::{linear_depth, FrameInputs};
use crate::gpu_types::{KIND_INNER, KIND_OUTER};
use crate::outline::{depth_mapping, edge_constants, line_reach};
use crate::output::{display_bytes, srgb_encode, tonemap};
use crate::settings::{OutlineParams, OutputParams, Tonemap};
use glam::{Mat4, Vec3, Vec4};
use sumi_gbuffer::encoding::{ShadingModel, FLAG_OUTLINE};
use sumi_gbuffer::gpu_types::{FrameUniforms, MaterialParams, STENCIL_TOON};
use sumi_gbuffer::GBuffer;

fn pixel(material: u16, normal: Vec3) -> GBuffer {
    GBuffer {
        base_color: Vec3::splat(0.5),
        ao: 1.0,
        normal,
        shading_model: ShadingModel::ToonBody as u8,
        flags: FLAG_OUTLINE,
        roughness: 0.5,
        metallic: 0.0,
        material_index: material,
        shadow_mask: 1.0,
        face_sdf: 0.0,
        face_sdf_mirrored: 0.0,
        highlight_mask: 1.0,
        outline_id: 1,
        lines_mask: 0.0,
        hair_mask: 0.0,
        emission: glam::Vec3::ONE,
    }
}

fn frame(width: u32, height: u32, proj: Mat4) -> FrameUniforms {
    let (w, h) = (width as f32, height as f32);
    FrameUniforms {
        proj: proj.to_cols_array_2d(),
        view: Mat4::IDENTITY.to_cols_array_2d(),
        view_proj: proj.to_cols_array_2d(),
        inv_view_proj: proj.inverse().to_cols_array_2d(),
        camera_position: [0.0, 0.0, 0.0, 1.0],
        viewport: [w, h, 1.0 / w, 1.0 / h],
        params: [0.1, 100.0, h / 1080.0, 0.0],
    }
}

fn perspective() -> Mat4 {
    glam::camera::rh::proj::vulkan::perspective(1.0, 1.0, 0.1, 100.0)
}

/// The device depth of a point at linear depth `z` under `proj`.
fn device_depth(proj: Mat4, z: f32) -> f32 {
    let clip = proj * Vec4::new(0.0, 0.0, -z, 1.0);
    clip.z / clip.w
}

#[test]
fn depth_mapping_is_inverse_linear_depth_or_linear_depth() {
    let persp = perspective();
    let f = frame(4, 4, persp);
    let [a, b] = depth_mapping(&f.proj);
    for z in [0.2f32, 1.0, 7.5, 60.0] {
        let d = device_depth(persp, z);
        assert!((linear_depth(&f, d) / z - 1.0).abs() < 1e-4);
        assert!(((a * d + b) * z - 1.0).abs() < 1e-3, "1/z at {z}");
    }
    let ortho = glam::camera::rh::proj::vulkan::orthographic(-1.0, 1.0, -1.0, 1.0, 0.5, 20.0);
    let f = frame(4, 4, ortho);
    let [a, b] = depth_mapping(&f.proj);
    for z in [0.6f32, 3.0, 19.0] {
        let d = device_depth(ortho, z);
        assert!((a * d + b - z).abs() < 1e-4, "z at {z}");
        assert!((linear_depth(&f, d) - z).abs() < 1e-4);
    }
}

#[test]
fn line_reach_follows_the_output_height() {
    assert_eq!(line_reach(0.0, 1080), 0);
    assert_eq!(line_reach(2.0, 1080), 2);
    assert_eq!(line_reach(2.0, 2160), 3);
    assert_eq!(line_reach(3.0, 1080), 3);
    assert_eq!(line_reach(4.0, 540), 2);
}

/// A 16 x 12 frame: a toon square (material 1) in front of a toon backdrop (material 0)
/// whose right half is a crease (normals 90 degrees apart), on the background at the top row.
struct Synthetic {
    frame: FrameUniforms,
    gbuffer: Vec<GBuffer>,
    depth: Vec<f32>,
    stencil: Vec<u8>,
    materials: Vec<MaterialParams>,
}

const W: u32 = 16;
const H: u32 = 12;

fn synthetic() -> Synthetic {
    let proj = perspective();
    let (near, far) = (device_depth(proj, 2.0), device_depth(proj, 5.0));
    let mut s = Synthetic {
        frame: frame(W, H, proj),
        gbuffer: Vec::new(),
        depth: Vec::new(),
        stencil: Vec::new(),
        materials: vec![MaterialParams::default(); 2],
    };
    for (i, m) in s.materials.iter_mut().enumerate() {
        m.ids[0] = ShadingModel::ToonBody as u32 | u32::from(FLAG_OUTLINE) << 4;
        m.outline = [0.1, 0.2, 0.3 + i as f32 * 0.1, 2.0 * 1080.0 / H as f32];
    }
    for y in 0..H {
        for x in 0..W {
            let square = (4..8).contains(&x) && (4..8).contains(&y);
            let normal = if x >= 12 { Vec3::X } else { Vec3::Z };
            let bg = y == 0;
            s.gbuffer.push(pixel(u16::from(square), normal));
            s.depth.push(if bg {
                1.0
            } else if square {
                near
            } else {
                far
            });
            s.stencil.push(if bg { 0 } else { STENCIL_TOON as u8 });
        }
    }
    s
}

impl Synthetic {
    fn inputs(&self) -> FrameInputs<'_> {
        FrameInputs {
            width: W,
            height: H,
            frame: &self.frame,
            materials: &self.materials,
            gbuffer: &self.gbuffer,
            depth: &self.depth,
            custom_depth: None,
            hair_depth: None,
            stencil: Some(&self.stencil),
        }
    }
}

#[test]
fn edge_detector_marks_silhouettes_at_the_owner_and_creases_as_inner_lines() {
    let s = synthetic();
    let params = OutlineParams::default();
    let c = edge_constants(Some(&params), None, &s.frame.proj);
    let e = edges(&s.inputs(), &c);
    let at = |x: u32, y: u32| e[(y * W + x) as usize];
    // The square's border: owned by the square (nearer), outer kind, its material.
    for k in 4..8 {
        assert_eq!(
            side_kind(at(4, k)[0], 0),
            KIND_OUTER,
            "left side of (4, {k})"
        );
        assert_eq!(
            side_kind(at(7, k)[0], 1),
            KIND_OUTER,
            "right side of (7, {k})"
        );
        assert_eq!(side_kind(at(k, 4)[0], 2), KIND_OUTER, "top of ({k}, 4)");
        assert_eq!(side_kind(at(k, 7)[0], 3), KIND_OUTER, "bottom of ({k}, 7)");
        assert_eq!(word_material(at(4, k)[0]), 1);
        // The backdrop next to it owns nothing there.
        assert_eq!(side_kind(at(3, k)[0], 1), 0);
    }
    // The square's interior and the flat backdrop: nothing.
    assert_eq!(at(5, 5)[0] >> 16, 0);
    assert_eq!(at(2, 9)[0] >> 16, 0);
    // The backdrop against the background row: outer lines on the row below it.
    assert_eq!(side_kind(at(2, 1)[0], 2), KIND_OUTER);
    // The crease between x = 11 and x = 12 (equal depth: the left pixel owns it).
    for y in 2..H {
        assert_eq!(side_kind(at(11, y)[0], 1), KIND_INNER, "crease at row {y}");
        assert_eq!(side_kind(at(12, y)[0], 0), 0);
    }
    // Widths: 2 px at 1080p for H = 12 -> the material width scaled back, outer x1, inner x0.5.
    let widths = at(4, 5)[1];
    assert_eq!(widths & 255, 2 * crate::gpu_types::WIDTH_UNITS);
    assert_eq!((widths >> 8) & 255, crate::gpu_types::WIDTH_UNITS);
}

#[test]
fn coverage_of_a_straight_edge_is_the_line_width_across() {
    let s = synthetic();
    let params = OutlineParams {
        inner: crate::settings::LineKind {
            enabled: false,
            width_scale: 0.5,
        },
        ..OutlineParams::default()
    };
    let c = edge_constants(Some(&params), None, &s.frame.proj);
    let e = edges(&s.inputs(), &c);
    let reach = line_reach(2.0 * 1080.0 / H as f32 * 1.5, H);
    // Across the square's left edge (x = 4), row 6: a 2 px line centred on the boundary.
    let row: Vec<f32> = (0..W as i32)
        .map(|x| coverage(&e, W, H, reach, 0.0, x, 6).map_or(0.0, |(c, _)| c))
        .collect();
    assert!(
        (row[3] - 1.0).abs() < 1e-4 && (row[4] - 1.0).abs() < 1e-4,
        "{row:?}"
    );
    assert!(row[2] < 1e-4 && row[5] < 1e-4, "{row:?}");
    let total: f32 = row[..6].iter().sum();
    assert!((total - 2.0).abs() < 1e-3, "{row:?}");
}

#[test]
fn output_transform_curves() {
    assert_eq!(srgb_encode(0.0), 0.0);
    assert!((srgb_encode(1.0) - 1.0).abs() < 1e-6);
    assert!((srgb_encode(0.5) - 0.735_357).abs() < 1e-5);
    assert!((srgb_encode(0.0031308) - 0.040_45).abs() < 1e-5);
    let none = OutputParams::default();
    assert_eq!(
        display_bytes(Vec4::new(0.5, 0.0, 1.0, 1.0), &none),
        [188, 0, 255, 255]
    );
    assert_eq!(
        display_bytes(Vec4::new(4.0, -1.0, 0.0, 0.25), &none),
        [255, 0, 0, 64]
    );
    let brighter = OutputParams {
        exposure: 1.0,
        ..none
    };
    assert_eq!(
        display_bytes(Vec4::new(0.25, 0.0, 0.0, 1.0), &brighter)[0],
        188
    );
    for curve in [Tonemap::AcesFitted, Tonemap::AgX] {
        let mut last = -1.0f32;
        for i in 0..200 {
            let x = (i as f32 * 0.1 - 10.0).exp2();
            let y = tonemap(Vec3::splat(x), curve).x;
            assert!(y >= last - 1e-5, "{curve:?} decreases at {x}");
            assert!(y <= 1.05, "{curve:?}({x}) = {y}");
            last = y;
        }
        assert!(last > 0.8, "{curve:?} highlights reach {last}");
        let mid = tonemap(Vec3::splat(0.18), curve).x;
        assert!((0.05..0.35).contains(&mid), "{curve:?} middle grey {mid}");
    }
}
