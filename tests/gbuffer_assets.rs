//! The base pass on the shared third-party assets (`SUMI_SHARED_ASSETS`, else
//! `../shared/assets`; each test prints a skip message when the folder is absent):
//! Suzanne's normals, base colour and roughness/metallic at probe pixels against a CPU ray
//! cast; TextureCoordinateTest's quadrants (UV and image orientation); Fox, Godette and the
//! VRM 1.0 sample load and render validation clean.

mod common;

use common::gbuffer::{render_gbuffer, shared_assets, GBufferImages};
use glam::{Mat3, Vec2, Vec3, Vec4};
use sumi_gbuffer::camera::View;
use sumi_gbuffer::pack::srgb_decode;
use sumi_gbuffer::scene::{load, ImageData, Limits, Scene};
use sumi_gbuffer::ShadingModel;

fn load_asset(relative: &str) -> Option<Scene> {
    let path = shared_assets()?.join(relative);
    Some(load(&path, None, &Limits::default()).unwrap_or_else(|e| panic!("{e}")))
}

/// Bilinear sample (mip 0, repeat) of an sRGB-or-linear 8-bit image at glTF UV `uv`.
fn sample(image: &ImageData, uv: Vec2, srgb: bool) -> Vec4 {
    let (w, h) = (image.width as i64, image.height as i64);
    let x = uv.x * w as f32 - 0.5;
    let y = uv.y * h as f32 - 0.5;
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = (x - x0, y - y0);
    let texel = |tx: i64, ty: i64| {
        let (tx, ty) = (tx.rem_euclid(w), ty.rem_euclid(h));
        let i = ((ty * w + tx) * 4) as usize;
        let c = |k: usize| {
            let v = f32::from(image.rgba8[i + k]) / 255.0;
            if srgb && k < 3 {
                srgb_decode(v)
            } else {
                v
            }
        };
        Vec4::new(c(0), c(1), c(2), c(3))
    };
    let (x0, y0) = (x0 as i64, y0 as i64);
    let top = texel(x0, y0).lerp(texel(x0 + 1, y0), fx);
    let bottom = texel(x0, y0 + 1).lerp(texel(x0 + 1, y0 + 1), fx);
    top.lerp(bottom, fy)
}

struct Hit {
    t: f32,
    uv: Vec2,
    normal: Vec3,
    material: usize,
}

/// The nearest triangle hit along the ray through the centre of pixel (x, y).
fn ray_cast(scene: &Scene, view: &View, x: u32, y: u32) -> Option<Hit> {
    let inv = view.view_proj().inverse();
    let ndc = Vec2::new(
        (x as f32 + 0.5) / view.width as f32 * 2.0 - 1.0,
        (y as f32 + 0.5) / view.height as f32 * 2.0 - 1.0,
    );
    let near = inv.project_point3(ndc.extend(0.0));
    let far = inv.project_point3(ndc.extend(1.0));
    let dir = (far - near).normalize();
    let mut best: Option<Hit> = None;
    for inst in &scene.instances {
        let prim = &scene.primitives[inst.primitive];
        let normal_matrix = Mat3::from_mat4(inst.world).inverse().transpose();
        for tri in prim.indices.chunks_exact(3) {
            let v = [0, 1, 2].map(|k| &prim.vertices[tri[k] as usize]);
            let p = v.map(|v| inst.world.transform_point3(Vec3::from(v.position)));
            let (e1, e2) = (p[1] - p[0], p[2] - p[0]);
            let q = dir.cross(e2);
            let det = e1.dot(q);
            if det.abs() < 1e-12 {
                continue;
            }
            let s = near - p[0];
            let b1 = s.dot(q) / det;
            let r = s.cross(e1);
            let b2 = dir.dot(r) / det;
            let t = e2.dot(r) / det;
            if b1 < 0.0 || b2 < 0.0 || b1 + b2 > 1.0 || t <= 0.0 {
                continue;
            }
            if best.as_ref().is_some_and(|b| b.t <= t) {
                continue;
            }
            let b0 = 1.0 - b1 - b2;
            let uv =
                Vec2::from(v[0].uv0) * b0 + Vec2::from(v[1].uv0) * b1 + Vec2::from(v[2].uv0) * b2;
            let n = Vec3::from(v[0].normal) * b0
                + Vec3::from(v[1].normal) * b1
                + Vec3::from(v[2].normal) * b2;
            best = Some(Hit {
                t,
                uv,
                normal: (normal_matrix * n).normalize(),
                material: prim.material,
            });
        }
    }
    best
}

fn median(mut v: Vec<f32>) -> f32 {
    v.sort_by(f32::total_cmp);
    v[v.len() / 2]
}

fn assert_sane_coverage(g: &GBufferImages, scene: &Scene, what: &str, min_fraction: f32) {
    let covered = g.covered();
    let total = (g.width * g.height) as usize;
    assert!(
        covered as f32 >= min_fraction * total as f32,
        "{what}: only {covered} of {total} pixels drawn"
    );
    for y in 0..g.height {
        for x in 0..g.width {
            if g.depth_at(x, y) >= 1.0 {
                continue;
            }
            let px = g.at(x, y);
            assert!(
                ShadingModel::from_id(px.shading_model).is_some(),
                "{what}: unknown model at ({x}, {y})"
            );
            assert!(
                usize::from(px.material_index) < scene.materials.len(),
                "{what}: material index {} out of range at ({x}, {y})",
                px.material_index
            );
            assert!(
                (px.normal.length() - 1.0).abs() < 1e-3,
                "{what}: normal not unit"
            );
        }
    }
}

#[test]
fn suzanne_normals_base_colour_and_pbr_match_a_cpu_ray_cast() {
    let Some(scene) = load_asset("gltf/Suzanne/Suzanne.gltf") else {
        return;
    };
    let device = common::validated_device();
    let view = View::framing(&scene.bounds, 0.0, 0.0, 40f32.to_radians(), 1.05, 384, 384);
    let g = render_gbuffer(&device, &scene, &view);
    let material = &scene.materials[0];
    let base_image = &scene.images[scene.textures[material
        .base_color_texture
        .expect("base colour texture")
        .texture]
        .image];
    let mr_image = &scene.images[scene.textures[material
        .metallic_roughness_texture
        .expect("MR texture")
        .texture]
        .image];
    let (mut normal_err, mut color_err, mut rough_err, mut metal_err) =
        (vec![], vec![], vec![], vec![]);
    let mut missed = 0;
    for py in (48..336).step_by(12) {
        for px in (48..336).step_by(12) {
            let hit = ray_cast(&scene, &view, px, py);
            let drawn = g.depth_at(px, py) < 1.0;
            let Some(hit) = hit else {
                continue;
            };
            if !drawn {
                missed += 1;
                continue;
            }
            let got = g.at(px, py);
            assert_eq!(got.shading_model, ShadingModel::DefaultLit as u8);
            assert_eq!(usize::from(got.material_index), hit.material);
            normal_err.push(got.normal.angle_between(hit.normal).to_degrees());
            let base = sample(base_image, hit.uv, true) * material.base_color_factor;
            color_err.push((got.base_color - base.truncate()).abs().max_element());
            let mr = sample(mr_image, hit.uv, false);
            rough_err.push((got.roughness - mr.y * material.roughness_factor).abs());
            metal_err.push((got.metallic - mr.z * material.metallic_factor).abs());
        }
    }
    assert!(
        normal_err.len() > 120,
        "probes hit Suzanne ({})",
        normal_err.len()
    );
    assert!(
        missed <= 3,
        "{missed} probes hit the mesh on the CPU but not on the GPU"
    );
    let (n, c, r, m) = (
        median(normal_err.clone()),
        median(color_err),
        median(rough_err),
        median(metal_err),
    );
    assert!(n < 1.0, "median normal error {n} degrees");
    assert!(
        normal_err.iter().filter(|&&e| e > 5.0).count() * 20 < normal_err.len(),
        "normals off by > 5 degrees at more than 5% of probes"
    );
    assert!(c < 0.03, "median base colour error {c}");
    assert!(r < 0.03, "median roughness error {r}");
    assert!(m < 0.03, "median metallic error {m}");
    common::assert_clean(&device);
}

#[test]
fn texture_coordinate_test_quadrants_show_their_texture_regions_in_place() {
    let Some(scene) = load_asset("gltf/TextureCoordinateTest.glb") else {
        return;
    };
    let device = common::validated_device();
    let (w, h) = (1024, 1024);
    let view = View::framing(&scene.bounds, 0.0, 0.0, 40f32.to_radians(), 1.0, w, h);
    let g = render_gbuffer(&device, &scene, &view);
    let expected_quadrant = [
        ("TopLeftMat", false, false),
        ("TopRightMat", true, false),
        ("BottomLeftMat", false, true),
        ("BottomRightMat", true, true),
    ];
    for (name, right, bottom) in expected_quadrant {
        let material = scene.material_by_name(name).expect(name);
        let prim = scene
            .primitives
            .iter()
            .find(|p| p.material == material)
            .expect("a quad for the material");
        let texture = scene.materials[material]
            .base_color_texture
            .expect("texture");
        let image = &scene.images[scene.textures[texture.texture].image];
        let factor = scene.materials[material].base_color_factor.truncate();
        // Map UV to position with the quad's first three vertices (an affine map).
        let v = &prim.vertices;
        let (p0, p1, p2) = (
            Vec3::from(v[0].position),
            Vec3::from(v[1].position),
            Vec3::from(v[2].position),
        );
        let (t0, t1, t2) = (
            Vec2::from(v[0].uv0),
            Vec2::from(v[1].uv0),
            Vec2::from(v[2].uv0),
        );
        let m = glam::Mat2::from_cols(t1 - t0, t2 - t0).inverse();
        let at_uv = |uv: Vec2| {
            let ab = m * (uv - t0);
            p0 + (p1 - p0) * ab.x + (p2 - p0) * ab.y
        };
        let (mut err, mut samples) = (0.0, 0);
        let (mut telling, mut matches, mut flipped_matches) = (0, 0, 0);
        let (umin, umax) = v.iter().fold((1.0f32, 0.0f32), |(a, b), v| {
            (a.min(v.uv0[0]), b.max(v.uv0[0]))
        });
        let (vmin, vmax) = v.iter().fold((1.0f32, 0.0f32), |(a, b), v| {
            (a.min(v.uv0[1]), b.max(v.uv0[1]))
        });
        for j in 1..32 {
            for i in 1..32 {
                let uv = Vec2::new(
                    umin + (umax - umin) * i as f32 / 32.0,
                    vmin + (vmax - vmin) * j as f32 / 32.0,
                );
                let (x, y, _) = view.project(at_uv(uv)).expect("visible");
                let (x, y) = (x as u32, y as u32);
                let got = g.at(x, y);
                assert_eq!(
                    got.material_index as usize, material,
                    "{name} at its place ({x}, {y})"
                );
                assert_eq!(x >= w / 2, right, "{name} is on the expected side");
                assert_eq!(y >= h / 2, bottom, "{name} is at the expected height");
                // The UV the GPU interpolated: the CPU ray cast through the pixel centre.
                let hit = ray_cast(&scene, &view, x, y).expect("the pixel centre hits the quad");
                assert_eq!(hit.material, material);
                let uv = hit.uv;
                let want = factor * sample(image, uv, true).truncate();
                let flipped = factor * sample(image, Vec2::new(uv.x, 1.0 - uv.y), true).truncate();
                let e = (got.base_color - want).abs().max_element();
                err += e;
                samples += 1;
                // Where the texture and its vertical mirror differ, only one can match.
                if (want - flipped).abs().max_element() > 0.2 {
                    telling += 1;
                    matches += usize::from(e < 0.1);
                    flipped_matches +=
                        usize::from((got.base_color - flipped).abs().max_element() < 0.1);
                }
            }
        }
        let err = err / samples as f32;
        assert!(err < 0.05, "{name}: mean base colour error {err}");
        assert!(
            telling >= 10,
            "{name}: the texture region has ink to tell orientation ({telling})"
        );
        assert!(
            matches * 10 >= telling * 8,
            "{name}: {matches} of {telling} inked samples match"
        );
        assert!(
            flipped_matches * 10 <= telling * 3,
            "{name}: a V-flipped image matches {flipped_matches} of {telling}"
        );
    }
    common::assert_clean(&device);
}

#[test]
fn fox_godette_and_the_vrm1_sample_load_and_render() {
    let device = common::validated_device();
    for (file, yaw, min_fraction) in [
        ("gltf/Fox.glb", 90f32, 0.05),
        ("vrm0/Godette_vrm_v4.vrm", 0.0, 0.05),
        ("vrm1/VRMC_materials_mtoon_UV_Animation_Test.vrm", 0.0, 0.01),
    ] {
        let Some(scene) = load_asset(file) else {
            return;
        };
        let view = View::framing(
            &scene.bounds,
            yaw.to_radians(),
            0.0,
            35f32.to_radians(),
            1.05,
            256,
            256,
        );
        let g = render_gbuffer(&device, &scene, &view);
        assert_sane_coverage(&g, &scene, file, min_fraction);
    }
    common::assert_clean(&device);
}
