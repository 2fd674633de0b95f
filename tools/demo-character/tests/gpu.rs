//! The demo character's G-buffer on lavapipe (validation on): every toon model is drawn,
//! the eyebrows are in the custom depth and partly covered by the fringe by more than the
//! eyebrow pass's threshold, the hair mask lies over the face. An ignored test writes
//! preview PNGs (base colour and toon lighting without post) for eyeballing.

use glam::{Vec3, Vec4};
use std::path::PathBuf;
use sumi_core::graph::{GraphExecutor, ReadbackRegion, RenderGraph};
use sumi_core::{vk, Device, DeviceOptions};
use sumi_gbuffer::base_pass::{add_base_passes, BasePipelines};
use sumi_gbuffer::camera::View;
use sumi_gbuffer::deform::SceneGeometry;
use sumi_gbuffer::encoding::FLAG_EYEBROW;
use sumi_gbuffer::scene::{self, Limits, Scene};
use sumi_gbuffer::upload::GpuScene;
use sumi_gbuffer::{GBuffer, ShadingModel};
use sumi_toon::{LightRig, LightingVariant, ShadowSettings, ToonLighting};

fn load() -> Scene {
    let bytes = sumi_demo_character::build().expect("the generator runs");
    let dir = std::env::temp_dir().join(format!("sumi-demo-gpu-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("demo.glb");
    std::fs::write(&path, bytes).unwrap();
    let scene = scene::load(&path, None, &Limits::default()).expect("load");
    std::fs::remove_dir_all(&dir).ok();
    scene
}

fn floats(bytes: &[u8]) -> Vec<f32> {
    bytes
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect()
}

fn f16(bits: u16) -> f32 {
    let sign = if bits >> 15 == 1 { -1.0 } else { 1.0 };
    let exp = ((bits >> 10) & 0x1f) as i32;
    let man = (bits & 0x3ff) as f32;
    sign * match exp {
        0 => man / 1024.0 * 2f32.powi(-14),
        31 => f32::INFINITY,
        e => (1.0 + man / 1024.0) * 2f32.powi(e - 15),
    }
}

/// A rendered frame read back: the G-buffer, depths, and optionally the lit HDR colour.
struct Frame {
    width: u32,
    height: u32,
    targets: Vec<Vec<u8>>,
    depth: Vec<f32>,
    custom_depth: Vec<f32>,
    hdr: Option<Vec<Vec4>>,
    view: View,
}

impl Frame {
    fn gbuffer(&self, i: usize) -> GBuffer {
        let mut texels = [[0u8; 4]; sumi_gbuffer::layout::TARGETS.len()];
        for (t, target) in texels.iter_mut().zip(&self.targets) {
            t.copy_from_slice(&target[i * 4..i * 4 + 4]);
        }
        GBuffer::decode(&texels)
    }

    fn world(&self, i: usize, depth: f32) -> Vec3 {
        let (x, y) = (
            (i as u32 % self.width) as f32,
            (i as u32 / self.width) as f32,
        );
        let ndc = Vec4::new(
            (x + 0.5) / self.width as f32 * 2.0 - 1.0,
            (y + 0.5) / self.height as f32 * 2.0 - 1.0,
            depth,
            1.0,
        );
        let p = self.view.view_proj().inverse() * ndc;
        p.truncate() / p.w
    }
}

fn render(device: &Device, scene: &Scene, view: &View, rig: Option<&LightRig>) -> Frame {
    let (w, h) = (view.width, view.height);
    let mut gpu = GpuScene::upload(device, scene).expect("upload");
    gpu.set_view(view).expect("view");
    let base = BasePipelines::new(device, &gpu).expect("pipelines");
    let lighting = rig.map(|rig| {
        let mut l = ToonLighting::new(device).expect("lighting");
        l.set_lights(rig, &scene.bounds).expect("lights");
        l
    });
    let mut executor = GraphExecutor::new(device).expect("executor");
    let mut graph = RenderGraph::new();
    let shadow = lighting
        .as_ref()
        .and_then(|l| l.add_shadow_pass(&mut graph, &gpu, &base, &SceneGeometry::REST));
    let targets = add_base_passes(&mut graph, &gpu, &base, w, h);
    let hdr = lighting.as_ref().map(|l| {
        l.add_lighting_pass(
            &mut graph,
            &gpu,
            &targets,
            shadow.as_ref(),
            LightingVariant::Fullscreen,
        )
    });
    let ids: Vec<_> = targets.targets.iter().map(|t| graph.readback(t)).collect();
    let full = ReadbackRegion {
        aspect: vk::ImageAspectFlags::DEPTH,
        offset: [0, 0],
        extent: [w, h],
    };
    let depth = graph.readback_region(&targets.depth, full);
    let custom = graph.readback_region(&targets.custom_depth, full);
    let hdr_id = hdr.as_ref().map(|h| graph.readback(h));
    let frame = executor.run(graph).expect("frame");
    Frame {
        width: w,
        height: h,
        targets: ids.iter().map(|&id| frame.readback(id).to_vec()).collect(),
        depth: floats(frame.readback(depth)),
        custom_depth: floats(frame.readback(custom)),
        hdr: hdr_id.map(|id| {
            frame
                .readback(id)
                .chunks_exact(8)
                .map(|p| {
                    let c = |k: usize| f16(u16::from_le_bytes([p[k], p[k + 1]]));
                    Vec4::new(c(0), c(2), c(4), c(6))
                })
                .collect()
        }),
        view: *view,
    }
}

fn assert_clean(device: &Device) {
    let log = device.validation_log();
    assert!(device.validation_enabled(), "validation must be on");
    assert_eq!(
        log.error_count() + log.warning_count(),
        0,
        "validation messages:\n{}",
        log.report()
    );
}

#[test]
fn gbuffer_of_the_demo_character() {
    let device = Device::new(&DeviceOptions::validated()).expect("a Vulkan device (lavapipe)");
    let scene = load();
    let view = View::from_camera(&scene.cameras[0], 256, 256);
    let f = render(&device, &scene, &view, None);
    let n = (f.width * f.height) as usize;
    let covered = f.depth.iter().filter(|&&d| d < 1.0).count();
    assert!(
        covered > n / 6 && covered < n * 9 / 10,
        "the bust covers {covered} of {n} pixels"
    );
    let count = |m: ShadingModel| {
        (0..n)
            .filter(|&i| f.depth[i] < 1.0 && f.gbuffer(i).shading_model == m as u8)
            .count()
    };
    let (face, hair, body) = (
        count(ShadingModel::ToonFace),
        count(ShadingModel::ToonHair),
        count(ShadingModel::ToonBody),
    );
    assert!(
        face > 1500 && hair > 2000 && body > 3000,
        "face {face} hair {hair} body {body}"
    );

    // Eyebrows: in the custom depth; visible where the scene depth is theirs, covered where
    // the fringe is in front by more than the eyebrow pass's 1 cm.
    let (mut brow, mut visible, mut covered_by_hair) = (0, 0, 0);
    for i in 0..n {
        if f.custom_depth[i] >= 1.0 {
            continue;
        }
        brow += 1;
        let g = f.gbuffer(i);
        if g.flags & FLAG_EYEBROW != 0 {
            visible += 1;
        } else if g.shading_model == ShadingModel::ToonHair as u8 {
            let gap = (f.world(i, f.custom_depth[i]) - f.world(i, f.depth[i])).length();
            if gap > 0.011 {
                covered_by_hair += 1;
            }
        }
    }
    eprintln!(
        "face {face}, hair {hair}, body {body}; eyebrow {brow}: {visible} in sight, \
         {covered_by_hair} under the fringe"
    );
    assert!(brow > 40, "{brow} eyebrow pixels");
    assert!(
        visible > brow / 5,
        "{visible} of {brow} eyebrow pixels in sight"
    );
    assert!(
        covered_by_hair > brow / 8,
        "{covered_by_hair} of {brow} eyebrow pixels under the fringe by > 1.1 cm"
    );

    // The hair mask: on hair pixels only, and some of them right above face pixels (the
    // fringe over the forehead, which casts the hair shadow).
    let mut hair_over_face = 0;
    for i in f.width as usize..n {
        let g = f.gbuffer(i);
        if f.depth[i] < 1.0 && g.shading_model == ShadingModel::ToonFace as u8 {
            let above = f.gbuffer(i - 6 * f.width as usize);
            if above.hair_mask > 0.5 {
                hair_over_face += 1;
            }
        }
        if g.hair_mask > 0.5 {
            assert_eq!(g.shading_model, ShadingModel::ToonHair as u8);
        }
    }
    assert!(
        hair_over_face > 50,
        "{hair_over_face} face pixels under the fringe's edge"
    );

    // The nose tip projects onto a face pixel.
    let tip = sumi_demo_character::head::HEAD_CENTER.as_vec3()
        + Vec3::new(0.0, sumi_demo_character::head::NOSE_TIP as f32, 0.1);
    let (x, y, _) = view.project(tip).expect("the nose is in view");
    let i = y as usize * f.width as usize + x as usize;
    assert_eq!(f.gbuffer(i).shading_model, ShadingModel::ToonFace as u8);
    assert_clean(&device);
}

fn srgb8(l: f32) -> u8 {
    let l = l.clamp(0.0, 1.0);
    let s = if l <= 0.003_130_8 {
        12.92 * l
    } else {
        1.055 * l.powf(1.0 / 2.4) - 0.055
    };
    (s * 255.0).round() as u8
}

/// Writes `demo_base_color.png` and `demo_lit_<rig>.png` (no post passes) to
/// `$SUMI_DEMO_PREVIEW` (default: the temporary folder).
#[test]
#[ignore = "writes preview images; run with --ignored to eyeball the character"]
fn preview() {
    let dir = std::env::var_os("SUMI_DEMO_PREVIEW")
        .map(PathBuf::from)
        .unwrap_or_else(std::env::temp_dir);
    let size: u32 = std::env::var("SUMI_DEMO_PREVIEW_SIZE")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(512);
    let device = Device::new(&DeviceOptions::validated()).expect("device");
    let scene = load();
    let portrait = View::from_camera(&scene.cameras[0], size, size);
    let close = View::look_at(
        Vec3::new(0.0, 1.5, 0.75),
        Vec3::new(0.0, 1.5, 0.0),
        0.3,
        size,
        size,
    );
    let shadows = Some(ShadowSettings::default());
    let mut file_rig = LightRig::from_scene(&scene);
    file_rig.ambient = Vec3::splat(0.08);
    file_rig.main = Some(0);
    file_rig.shadows = shadows;
    let single = |d: Vec3| LightRig {
        shadows,
        ambient: Vec3::splat(0.08),
        ..LightRig::single(d)
    };
    let rigs = [
        ("file", file_rig, portrait),
        ("file_close", LightRig::from_scene(&scene), close),
        ("front_right", single(Vec3::new(-0.55, -0.35, -0.75)), close),
        ("side", single(Vec3::new(1.0, -0.2, -0.05)), close),
    ];
    for (k, (name, rig, view)) in rigs.iter().enumerate() {
        let f = render(&device, &scene, view, Some(rig));
        let save = |file: String, pixel: &dyn Fn(usize) -> [u8; 3]| {
            let mut img = image::RgbImage::new(f.width, f.height);
            for (i, p) in img.pixels_mut().enumerate() {
                *p = image::Rgb(pixel(i));
            }
            let path = dir.join(file);
            img.save(&path).unwrap();
            eprintln!("wrote {}", path.display());
        };
        if k == 0 {
            save("demo_base_color.png".into(), &|i| {
                if f.depth[i] >= 1.0 {
                    return [40, 40, 48];
                }
                f.gbuffer(i).base_color.to_array().map(srgb8)
            });
        }
        let hdr = f.hdr.as_ref().unwrap();
        save(format!("demo_lit_{name}.png"), &|i| {
            if f.depth[i] >= 1.0 {
                return [40, 40, 48];
            }
            hdr[i].truncate().to_array().map(srgb8)
        });
    }
    assert_clean(&device);
}
