//! The base pass on lavapipe with a scene built in code: shading models, flags, stencil
//! bits, material values, face SDF samples, the eyebrow custom depth and the hair depth,
//! checked through the pixel inspector; every debug view against its Rust twin.

mod common;

use common::scenes::{horizontal_ramp, quad, scene_of};
use glam::Vec3;
use sumi_core::graph::{GraphExecutor, ReadbackRegion, RenderGraph};
use sumi_core::vk;
use sumi_gbuffer::base_pass::{add_base_passes, BasePipelines};
use sumi_gbuffer::camera::View;
use sumi_gbuffer::debug_view::{
    add_debug_view, view_color, DebugView, DebugViewPipeline, DepthDisplay,
};
use sumi_gbuffer::encoding::{
    FLAG_CASTS_HAIR_SHADOW, FLAG_EYEBROW, FLAG_OUTLINE, FLAG_RECEIVES_HAIR_SHADOW,
};
use sumi_gbuffer::gpu_types::{STENCIL_EYEBROW, STENCIL_FACE, STENCIL_HAIR, STENCIL_TOON};
use sumi_gbuffer::inspect::{add_pixel_readback, PixelInfo};
use sumi_gbuffer::scene::{Material, Scene, TextureRef, ToonMaterial, ToonModel};
use sumi_gbuffer::upload::GpuScene;
use sumi_gbuffer::{GBuffer, ShadingModel};

const W: u32 = 128;
const H: u32 = 128;

fn toon(name: &str, model: ToonModel) -> Material {
    Material {
        name: name.into(),
        toon: Some(ToonMaterial::new(model)),
        ..Material::default()
    }
}

/// A face quad with a face SDF ramp, an eyebrow on it, a hair band covering the top of the
/// brow, and a default-lit prop to the side.
fn test_scene() -> Scene {
    let mut face = toon("Face", ToonModel::Face);
    if let Some(t) = face.toon.as_mut() {
        t.face_sdf = Some(TextureRef::default());
    }
    let prop = Material {
        name: "Prop".into(),
        metallic_factor: 0.8,
        roughness_factor: 0.3,
        base_color_factor: glam::Vec4::new(0.2, 0.5, 0.9, 1.0),
        ..Material::default()
    };
    scene_of(
        vec![
            quad("face", Vec3::ZERO, [1.5, 1.5], 0),
            quad("brow", Vec3::new(0.6, 0.8, 0.05), [0.3, 0.3], 1),
            quad("hair", Vec3::new(0.0, 1.2, 0.2), [1.5, 0.35], 2),
            quad("prop", Vec3::new(1.8, -1.6, 0.0), [0.28, 0.28], 3),
        ],
        vec![
            face,
            toon("Brow", ToonModel::Eyebrow),
            toon("Hair", ToonModel::Hair),
            prop,
        ],
        vec![horizontal_ramp("face sdf ramp", 64, 4)],
    )
}

fn view() -> View {
    View::look_at(
        Vec3::new(0.0, 0.0, 5.0),
        Vec3::ZERO,
        45f32.to_radians(),
        W,
        H,
    )
}

fn pixel_of(view: &View, p: Vec3) -> (u32, u32) {
    let (x, y, _) = view.project(p).expect("in front of the camera");
    (x as u32, y as u32)
}

struct Rendered {
    probes: Vec<PixelInfo>,
    targets: Vec<Vec<u8>>,
    depths: [Vec<u8>; 3],
    views: Vec<(DebugView, Vec<u8>)>,
}

fn render(device: &sumi_core::Device, scene: &Scene, probes: &[(u32, u32)]) -> Rendered {
    let mut gpu = GpuScene::upload(device, scene).expect("upload");
    gpu.set_view(&view()).expect("view");
    let pipelines = BasePipelines::new(device, &gpu).expect("pipelines");
    let debug = DebugViewPipeline::new(device).expect("debug pipeline");
    let mut executor = GraphExecutor::new(device).expect("executor");
    let depth_display = DepthDisplay {
        near: gpu.view.near,
        far: gpu.view.far,
        show_near: 4.0,
        show_far: 6.0,
    };
    let mut graph = RenderGraph::new();
    let targets = add_base_passes(&mut graph, &gpu, &pipelines, W, H);
    let readbacks: Vec<_> = probes
        .iter()
        .map(|&(x, y)| add_pixel_readback(&mut graph, &targets, x, y).expect("probe"))
        .collect();
    let full = |aspect| ReadbackRegion {
        aspect,
        offset: [0, 0],
        extent: [W, H],
    };
    let target_ids: Vec<_> = targets.targets.iter().map(|t| graph.readback(t)).collect();
    let depth = vk::ImageAspectFlags::DEPTH;
    let depth_ids = [
        graph.readback_region(&targets.depth, full(depth)),
        graph.readback_region(&targets.custom_depth, full(depth)),
        graph.readback_region(&targets.hair_depth, full(depth)),
    ];
    let view_ids: Vec<_> = DebugView::ALL
        .iter()
        .map(|&v| {
            let image = add_debug_view(&mut graph, &debug, &targets, v, depth_display);
            (v, graph.readback(&image))
        })
        .collect();
    let frame = executor.run(graph).expect("frame");
    Rendered {
        probes: readbacks.iter().map(|r| r.decode(&frame, &gpu)).collect(),
        targets: target_ids
            .iter()
            .map(|&id| frame.readback(id).to_vec())
            .collect(),
        depths: depth_ids.map(|id| frame.readback(id).to_vec()),
        views: view_ids
            .into_iter()
            .map(|(v, id)| (v, frame.readback(id).to_vec()))
            .collect(),
    }
}

fn f32_at(bytes: &[u8], i: usize) -> f32 {
    f32::from_le_bytes(bytes[i * 4..i * 4 + 4].try_into().unwrap())
}

#[test]
fn base_pass_writes_models_flags_stencil_and_custom_depths() {
    let device = common::validated_device();
    let scene = test_scene();
    let v = view();
    let face_point = Vec3::new(-0.5, -0.5, 0.0);
    let probes = [
        pixel_of(&v, face_point),
        pixel_of(&v, Vec3::new(0.6, 0.6, 0.05)),
        pixel_of(&v, Vec3::new(0.6, 1.0, 0.2)),
        pixel_of(&v, Vec3::new(-1.0, 1.3, 0.2)),
        pixel_of(&v, Vec3::new(1.8, -1.6, 0.0)),
        (1, 1),
    ];
    let r = render(&device, &scene, &probes);
    let [face, brow, brow_under_hair, hair, prop, background] = &r.probes[..] else {
        panic!("six probes");
    };

    assert_eq!(face.model, Some(ShadingModel::ToonFace));
    assert_eq!(face.material.as_deref(), Some("Face"));
    assert_eq!(face.gbuffer.flags, FLAG_RECEIVES_HAIR_SHADOW | FLAG_OUTLINE);
    assert_eq!(u32::from(face.stencil), STENCIL_FACE | STENCIL_TOON);
    assert!(
        face.gbuffer.normal.distance(Vec3::Z) < 0.01,
        "{:?}",
        face.gbuffer.normal
    );
    assert_eq!(face.gbuffer.outline_id, 1);
    let u = (face_point.x + 1.5) / 3.0;
    let expected_sdf = ((u * 64.0 - 0.5) / 63.0).clamp(0.0, 1.0);
    let expected_mirrored = (((1.0 - u) * 64.0 - 0.5) / 63.0).clamp(0.0, 1.0);
    assert!(
        (face.gbuffer.face_sdf - expected_sdf).abs() < 0.03,
        "sdf {} vs {expected_sdf}",
        face.gbuffer.face_sdf
    );
    assert!(
        (face.gbuffer.face_sdf_mirrored - expected_mirrored).abs() < 0.03,
        "mirrored sdf {} vs {expected_mirrored}",
        face.gbuffer.face_sdf_mirrored
    );
    assert_eq!(face.custom_depth, 1.0, "no eyebrow at the face probe");
    assert_eq!(face.hair_depth, 1.0, "no hair at the face probe");
    let world = face.world_position.expect("face is not background");
    assert!(world.distance(face_point) < 0.05, "reconstructed {world}");

    assert_eq!(brow.model, Some(ShadingModel::ToonBody));
    assert_eq!(brow.gbuffer.flags & FLAG_EYEBROW, FLAG_EYEBROW);
    assert_eq!(u32::from(brow.stencil), STENCIL_EYEBROW | STENCIL_TOON);
    assert!(
        (brow.custom_depth - brow.depth).abs() < 1e-6,
        "custom depth = scene depth on a visible brow"
    );

    assert_eq!(brow_under_hair.model, Some(ShadingModel::ToonHair));
    assert_eq!(
        u32::from(brow_under_hair.stencil),
        STENCIL_HAIR | STENCIL_TOON
    );
    assert!(
        brow_under_hair.custom_depth < 1.0,
        "the brow is in the custom depth under the hair"
    );
    assert!(
        brow_under_hair.custom_depth > brow_under_hair.depth,
        "the hair is in front of the brow"
    );
    assert!((brow_under_hair.hair_depth - brow_under_hair.depth).abs() < 1e-6);

    assert_eq!(hair.model, Some(ShadingModel::ToonHair));
    assert_eq!(
        hair.gbuffer.flags & FLAG_CASTS_HAIR_SHADOW,
        FLAG_CASTS_HAIR_SHADOW
    );
    assert_eq!(hair.gbuffer.hair_mask, 1.0);
    assert_eq!(hair.custom_depth, 1.0);

    assert_eq!(prop.model, Some(ShadingModel::DefaultLit));
    assert_eq!(prop.stencil, 0);
    assert!((prop.gbuffer.roughness - 0.3).abs() < 1.0 / 255.0);
    assert!((prop.gbuffer.metallic - 0.8).abs() < 1.0 / 255.0);
    assert!(prop.gbuffer.base_color.distance(Vec3::new(0.2, 0.5, 0.9)) < 0.01);
    assert_eq!(prop.gbuffer.hair_mask, 0.0);
    assert_eq!(prop.gbuffer.outline_id, 0);

    assert!(background.is_background());
    assert_eq!(background.material, None);
    assert_eq!(background.stencil, 0);

    // The custom depth holds eyebrows only: every written texel lies inside the brow quad.
    let (bx0, by0) = pixel_of(&v, Vec3::new(0.3 - 0.01, 1.1 + 0.01, 0.05));
    let (bx1, by1) = pixel_of(&v, Vec3::new(0.9 + 0.01, 0.5 - 0.01, 0.05));
    let mut written = 0;
    for i in 0..(W * H) as usize {
        if f32_at(&r.depths[1], i) < 1.0 {
            written += 1;
            let (x, y) = (i as u32 % W, i as u32 / W);
            assert!(
                (bx0..=bx1 + 1).contains(&x) && (by0..=by1 + 1).contains(&y),
                "custom depth written at ({x}, {y}) outside the brow"
            );
        }
    }
    assert!(
        written > 50,
        "the brow covers its pixels in the custom depth ({written})"
    );
    common::assert_clean(&device);
}

#[test]
fn debug_views_match_their_rust_twin() {
    let device = common::validated_device();
    let r = render(&device, &test_scene(), &[]);
    let v = view();
    let display = DepthDisplay {
        near: v.near,
        far: v.far,
        show_near: 4.0,
        show_far: 6.0,
    };
    for (view, pixels) in &r.views {
        let mut worst = 0.0f32;
        let mut nonzero = 0;
        for i in 0..(W * H) as usize {
            let mut texels = [[0u8; 4]; sumi_gbuffer::layout::TARGETS.len()];
            for (t, target) in texels.iter_mut().zip(&r.targets) {
                t.copy_from_slice(&target[i * 4..i * 4 + 4]);
            }
            let g = GBuffer::decode(&texels);
            let depths = [0, 1, 2].map(|k| f32_at(&r.depths[k], i));
            let want = view_color(*view, &g, depths, &display);
            let got = Vec3::new(
                f32::from(pixels[i * 4]),
                f32::from(pixels[i * 4 + 1]),
                f32::from(pixels[i * 4 + 2]),
            ) / 255.0;
            if got.max_element() > 0.0 {
                nonzero += 1;
            }
            worst = worst.max((got - want).abs().max_element());
        }
        assert!(
            worst <= 1.5 / 255.0,
            "{} view differs from its twin by {worst}",
            view.name()
        );
        let blank_ok = matches!(view, DebugView::LinesMask);
        assert!(blank_ok || nonzero > 0, "{} view is all black", view.name());
    }
    common::assert_clean(&device);
}

/// Without the depth prepass (what a deferred frame of a dense mesh skips, `prepass_pays`)
/// the base pass writes the depth itself, nearest fragment last: its colour targets, depth
/// and stencil equal those drawn after the prepass, for the demo bust (43k triangles) and
/// Godette (layered hair, alpha-tested and double-sided materials).
#[test]
fn the_gbuffer_is_the_same_with_and_without_the_depth_prepass() {
    let device = common::validated_device();
    let demo = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/demo.glb");
    let mut models = vec![demo];
    if let Some(shared) = common::gbuffer::shared_assets() {
        models.push(shared.join("vrm0/Godette_vrm_v4.vrm"));
    }
    for path in models {
        let scene = sumi_gbuffer::scene::load(&path, None, &Default::default()).unwrap();
        let view = common::avatar::front_view(&scene, 320, 240);
        let with = common::gbuffer::render_gbuffer_with(&device, &scene, &view, Some(true));
        let without = common::gbuffer::render_gbuffer_with(&device, &scene, &view, Some(false));
        let name = path.display();
        assert!(with.covered() > 2000, "{name}: {} pixels", with.covered());
        assert_eq!(with.depth, without.depth, "{name}: depth");
        assert_eq!(with.stencil, without.stencil, "{name}: stencil");
        for (t, (a, b)) in with.targets.iter().zip(&without.targets).enumerate() {
            assert!(a == b, "{name}: target {t}");
        }
    }
    common::assert_clean(&device);
}
