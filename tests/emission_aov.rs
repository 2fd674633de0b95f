//! The emission AOV and emission in the beauty, on lavapipe. A scene built in code with one
//! quad of every material kind (unlit, default lit, toon body, MToon; emissive factor times
//! an emissive texture or the factor alone) and a non-emissive quad: the `emission` layer is
//! factor x the sRGB-decoded texel within the G-buffer's 8-bit quantisation and 0 on
//! background and the non-emissive quad; the beauty gains exactly that emission (the same
//! scene rendered with every emissive factor 0); an unlit pixel is base + emission. Through
//! `sumi render`: a glTF's `KHR_materials_emissive_strength` and
//! `VRMC_materials_hdr_emissiveMultiplier` reach the EXR's `emission.R/G/B`.

mod common;

use common::cli::sumi;
use common::scenes::{quad, scene_of};
use glam::Vec3;
use std::path::Path;
use sumi::capture::{aov_layers, Aov, Layer};
use sumi::{Frame, FrameRequest, Renderer};
use sumi_gbuffer::camera::View;
use sumi_gbuffer::pack::srgb_decode;
use sumi_gbuffer::scene::{
    ImageData, MToonMaterial, Material, Scene, TextureRef, ToonMaterial, ToonModel,
};
use sumi_post::PostSettings;
use sumi_toon::LightRig;

const W: u32 = 128;
const H: u32 = 64;

/// The emissive textures: one texel colour each (uniform, so filtering cannot change it).
const TEXELS: [[u8; 3]; 2] = [[200, 120, 40], [60, 180, 255]];

/// Per material: name, emissive factor, emissive texture (index into [`TEXELS`]).
const EMISSIVE: [(&str, [f32; 3], Option<usize>); 5] = [
    ("Unlit", [3.0, 1.5, 0.5], Some(0)),
    ("Lit", [0.8, 0.4, 2.0], Some(1)),
    ("Body", [0.25, 0.5, 1.0], None),
    ("MToon", [1.5, 0.75, 0.25], Some(0)),
    ("Plain", [0.0, 0.0, 0.0], None),
];

/// Base colour of the unlit quad.
const UNLIT_BASE: [f32; 3] = [0.2, 0.1, 0.05];

fn uniform_image(name: &str, rgb: [u8; 3]) -> ImageData {
    ImageData {
        name: name.into(),
        width: 4,
        height: 4,
        rgba8: (0..16)
            .flat_map(|_| [rgb[0], rgb[1], rgb[2], 255])
            .collect(),
    }
}

/// The five quads in a row, the emissive factors times `scale`.
fn scene(scale: f32) -> Scene {
    let materials = EMISSIVE
        .iter()
        .map(|&(name, factor, texture)| {
            let mut m = Material {
                name: name.into(),
                emissive_factor: Vec3::from_array(factor) * scale,
                emissive_texture: texture.map(|texture| TextureRef {
                    texture,
                    ..TextureRef::default()
                }),
                ..Material::default()
            };
            match name {
                "Unlit" => {
                    m.unlit = true;
                    m.base_color_factor = Vec3::from_array(UNLIT_BASE).extend(1.0);
                }
                "Body" => m.toon = Some(ToonMaterial::new(ToonModel::Body)),
                "MToon" => m.mtoon = Some(MToonMaterial::default()),
                _ => {}
            }
            m
        })
        .collect();
    let primitives = (0..EMISSIVE.len())
        .map(|i| {
            let x = -3.2 + 1.6 * i as f32;
            quad(EMISSIVE[i].0, Vec3::new(x, 0.0, 0.0), [0.6, 1.2], i)
        })
        .collect();
    let images = TEXELS
        .iter()
        .enumerate()
        .map(|(i, &t)| uniform_image(&format!("emissive{i}"), t))
        .collect();
    scene_of(primitives, materials, images)
}

/// One frame of `scene` with its G-buffer (the emission target only with `emission`).
fn render(device: &sumi_core::Device, scene: Scene, emission: bool) -> Frame {
    let mut renderer = Renderer::new(device, scene).unwrap();
    let view = View::look_at(
        Vec3::new(0.0, 0.0, 5.0),
        Vec3::ZERO,
        45f32.to_radians(),
        W,
        H,
    );
    renderer.set_view(&view).unwrap();
    renderer.set_lights(&LightRig::key_fill_rim()).unwrap();
    let request = FrameRequest {
        gbuffer: true,
        emission,
        post: PostSettings::none(),
        ..FrameRequest::new(W, H)
    };
    renderer.render(&request).unwrap()
}

fn channel<'a>(layers: &'a [Layer], layer: &str, name: &str) -> &'a [f32] {
    let l = layers
        .iter()
        .find(|l| l.name == layer)
        .unwrap_or_else(|| panic!("no layer {layer}"));
    let c = l.channels.iter().find(|c| c.0 == name);
    &c.unwrap_or_else(|| panic!("no channel {layer}.{name}")).1
}

/// Material `m`'s expected emission and its tolerance: one 8-bit sRGB step of the
/// texel (the G-buffer stores the emission texel as sRGB8) times the factor.
fn expected(m: usize) -> (Vec3, Vec3) {
    let (_, factor, texture) = EMISSIVE[m];
    let factor = Vec3::from_array(factor);
    let Some(t) = texture else {
        return (factor, Vec3::splat(1e-5));
    };
    let decode = |t: [u8; 3], step: f32| {
        Vec3::from_array(t.map(|c| srgb_decode((f32::from(c) + step) / 255.0)))
    };
    let texel = decode(TEXELS[t], 0.0);
    let step = decode(TEXELS[t], 1.0) - texel;
    (factor * texel, factor * step + Vec3::splat(1e-5))
}

fn close(a: Vec3, b: Vec3, tolerance: Vec3) -> bool {
    (a - b).abs().cmple(tolerance).all()
}

#[test]
fn the_emission_aov_is_factor_times_texel_and_the_beauty_adds_it_for_every_material_kind() {
    let device = common::validated_device();
    let lit = render(&device, scene(1.0), true);
    let dark = render(&device, scene(0.0), false);
    common::assert_clean(&device);

    let aovs = [Aov::Albedo, Aov::Material, Aov::Emission];
    let layers = aov_layers(&lit, &aovs);
    let rgb = |layer: &str, i: usize| {
        Vec3::new(
            channel(&layers, layer, "R")[i],
            channel(&layers, layer, "G")[i],
            channel(&layers, layer, "B")[i],
        )
    };
    let material = channel(&layers, "material", "index");
    let (on, off) = (lit.beauty(), dark.beauty());
    let mut seen = [0usize; EMISSIVE.len()];
    let mut background = 0;
    for i in 0..lit.pixel_count() {
        let emission = rgb("emission", i);
        if material[i] < 0.0 {
            assert_eq!(emission, Vec3::ZERO, "pixel {i}: background emits nothing");
            background += 1;
            continue;
        }
        let m = material[i] as usize;
        seen[m] += 1;
        let (want, tolerance) = expected(m);
        assert!(
            close(emission, want, tolerance),
            "pixel {i} ({}): emission {emission}, want {want} +- {tolerance}",
            EMISSIVE[m].0
        );
        // What the beauty gains from the emissive factors is the AOV, within the half-float
        // beauty's rounding and the quantisation step: lavapipe's sRGB decode of the emission
        // target is an approximation (up to ~1/5 of an 8-bit step off the exact decode).
        let (a, b) = (Vec3::from_slice(&on[i]), Vec3::from_slice(&off[i]));
        let half = (a.abs() + b.abs()) * 1e-3 + Vec3::splat(1e-3);
        assert!(
            close(a - b, emission, tolerance + half),
            "pixel {i} ({}): beauty gains {}, emission {emission}",
            EMISSIVE[m].0,
            a - b
        );
        if EMISSIVE[m].0 == "Unlit" {
            // One 8-bit sRGB step of the base colour is under 3 % of it plus 1e-3.
            let base = rgb("albedo", i);
            let step = Vec3::from_array(UNLIT_BASE) * 0.03 + Vec3::splat(1e-3);
            assert!(close(base, Vec3::from_array(UNLIT_BASE), step), "{base}");
            assert!(
                close(a, base + emission, step + tolerance + half),
                "pixel {i}: unlit beauty {a} is base {base} + emission {emission}"
            );
        }
    }
    for (count, (name, ..)) in seen.iter().zip(EMISSIVE) {
        assert!(*count > 100, "{name} covers {count} pixels");
    }
    assert!(background > 1000, "{background} background pixels");

    // Without the emission readback the target stays on the GPU and the layer is left out.
    let g = dark.gbuffer.as_ref().unwrap();
    assert!(!g.has_emission());
    assert!(aov_layers(&dark, &aovs)
        .iter()
        .all(|l| l.name != "emission"));
    assert!(lit.gbuffer.as_ref().unwrap().has_emission());
    common::drop_and_assert_clean(device);
}

/// A scratch folder, removed when dropped.
struct TempDir(std::path::PathBuf);

impl Drop for TempDir {
    fn drop(&mut self) {
        std::fs::remove_dir_all(&self.0).ok();
    }
}

#[test]
fn sumi_render_writes_the_emission_layer_with_the_strength_and_hdr_multiplier() {
    let dir = TempDir(std::env::temp_dir().join(format!("sumi-emission-{}", std::process::id())));
    std::fs::create_dir_all(&dir.0).unwrap();
    let quads = [
        ("Lamp", [-1.2, 0.0, 0.0], 0.5, 0.8),
        ("Neon", [0.0, 0.0, 0.0], 0.5, 0.8),
        ("Plain", [1.2, 0.0, 0.0], 0.5, 0.8),
    ];
    let materials = [
        r#"{"name":"Lamp_mat","emissiveFactor":[0.5,0.25,1.0],"extensions":{"KHR_materials_unlit":{},"KHR_materials_emissive_strength":{"emissiveStrength":4.0}}}"#,
        r#"{"name":"Neon_mat","emissiveFactor":[1.0,0.5,0.0],"extensions":{"VRMC_materials_hdr_emissiveMultiplier":{"emissiveMultiplier":3.0}}}"#,
        r#"{"name":"Plain_mat"}"#,
    ]
    .map(String::from);
    let model = dir.0.join("emissive.glb");
    let glb = common::glb::quads_glb_with_materials(&quads, &materials);
    std::fs::write(&model, glb).unwrap();
    let out = dir.0.join("frame.exr");
    let run = sumi(&[
        "render",
        &model.to_string_lossy(),
        "-o",
        &out.to_string_lossy(),
        "--size",
        "96x48",
        "--data-window",
        "full",
        "--aov",
        "emission,material",
    ]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "sumi failed: {stderr}");
    assert!(!stderr.contains("Validation"), "validation: {stderr}");
    assert!(!stderr.contains("no emission layer"), "{stderr}");
    let image = exr::prelude::read_all_flat_layers_from_file(Path::new(&out)).unwrap();
    let list = &image.layer_data[0].channel_data.list;
    let plane = |name: &str| {
        let c = list.iter().find(|c| c.name.to_string() == name);
        let c = c.unwrap_or_else(|| panic!("no channel {name}"));
        (0..96 * 48)
            .map(|i| c.sample_data.value_by_flat_index(i).to_f32())
            .collect::<Vec<f32>>()
    };
    let (r, g, b, material) = (
        plane("emission.R"),
        plane("emission.G"),
        plane("emission.B"),
        plane("material.index"),
    );
    let want = [
        Vec3::new(2.0, 1.0, 4.0),
        Vec3::new(3.0, 1.5, 0.0),
        Vec3::ZERO,
    ];
    let mut seen = [0; 3];
    for i in 0..96 * 48 {
        let got = Vec3::new(r[i], g[i], b[i]);
        let want = match material[i] {
            m if m < 0.0 => Vec3::ZERO,
            m => {
                seen[m as usize] += 1;
                want[m as usize]
            }
        };
        assert!(
            close(got, want, want * 2e-3 + Vec3::splat(1e-4)),
            "pixel {i} (material {}): emission {got}, want {want}",
            material[i]
        );
    }
    assert!(seen.iter().all(|&n| n > 50), "every quad is seen: {seen:?}");
}
