//! MToon on load: `VRMC_materials_mtoon` 1.0 read field by field, VRM 0.x
//! `materialProperties` migrated to MToon 1.0, emissive multipliers, and malformed MToon
//! refused with named errors. Uses the shared assets (skipped when absent). CPU only.

mod scene_support;

use glam::{Vec2, Vec3, Vec4};
use scene_support::*;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use sumi_gbuffer::scene::{
    self, AlphaMode, Limits, MToonMaterial, MToonSource, Material, OutlineWidthMode, Scene,
    SceneError,
};

fn load(path: &Path) -> Result<Scene, SceneError> {
    scene::load(path, None, &Limits::default())
}

fn material<'a>(scene: &'a Scene, name: &str) -> &'a Material {
    scene
        .materials
        .iter()
        .find(|m| m.name == name)
        .unwrap_or_else(|| panic!("no material {name:?}"))
}

fn mtoon<'a>(scene: &'a Scene, name: &str) -> &'a MToonMaterial {
    material(scene, name)
        .mtoon
        .as_ref()
        .unwrap_or_else(|| panic!("material {name:?} has no MToon"))
}

fn close(a: f32, b: f32) -> bool {
    (a - b).abs() < 1e-5
}

fn close3(a: Vec3, b: Vec3) -> bool {
    (a - b).abs().max_element() < 1e-5
}

/// A `.gltf` with its relative buffers inlined as `data:` URIs and its images replaced by
/// 1x1 PNGs, so it can be mutated and written anywhere.
fn self_contained(path: &Path) -> Value {
    let mut doc: Value = serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap();
    let dir = path.parent().unwrap();
    for b in doc["buffers"].as_array_mut().unwrap() {
        let uri = b["uri"].as_str().unwrap().to_string();
        let bytes = std::fs::read(dir.join(uri)).unwrap();
        b["uri"] = json!(format!(
            "data:application/octet-stream;base64,{}",
            base64(&bytes)
        ));
    }
    let pixel = format!("data:image/png;base64,{}", base64(&png(1, 1, [255; 4])));
    let images = doc.get_mut("images").and_then(Value::as_array_mut);
    for image in images.into_iter().flatten() {
        *image = json!({ "uri": pixel });
    }
    doc
}

/// The JSON and BIN chunks of a GLB file.
fn glb_chunks(bytes: &[u8]) -> (Value, Vec<u8>) {
    assert_eq!(&bytes[..4], b"glTF");
    let u32_at = |at: usize| u32::from_le_bytes(bytes[at..at + 4].try_into().unwrap()) as usize;
    let json_len = u32_at(12);
    let json = serde_json::from_slice(&bytes[20..20 + json_len]).unwrap();
    let bin_at = 20 + json_len;
    let bin = if bin_at + 8 <= bytes.len() {
        let len = u32_at(bin_at);
        bytes[bin_at + 8..bin_at + 8 + len].to_vec()
    } else {
        Vec::new()
    };
    (json, bin)
}

/// `src` (a GLB) with its JSON chunk changed by `edit`, written to `dir` as `name`: the GLB
/// is re-framed (JSON padded with spaces to 4 bytes, lengths fixed).
fn repack(src: &Path, dir: &TempDir, name: &str, edit: impl FnOnce(&mut Value)) -> PathBuf {
    let (mut json, bin) = glb_chunks(&std::fs::read(src).unwrap());
    edit(&mut json);
    dir.write(name, glb(&json, &bin))
}

fn cube_path() -> Option<PathBuf> {
    Some(shared_assets()?.join("mtoon-cube/cube.gltf"))
}

fn godette_path() -> Option<PathBuf> {
    Some(shared_assets()?.join("vrm0/Godette_vrm_v4.vrm"))
}

#[test]
fn mtoon_cube_every_field() {
    let Some(path) = cube_path() else { return };
    let scene = load(&path).unwrap();
    let m = material(&scene, "Cube Material");
    assert!(!m.unlit);
    let t = m.mtoon.as_ref().unwrap();
    assert_eq!(t.source, MToonSource::Vrm1);
    assert!(!t.transparent_with_z_write);
    assert_eq!(t.render_queue_offset, 0);
    assert!(close3(t.shade_color, Vec3::new(0.9, 0.5, 0.4)));
    let shade = t.shade_multiply_texture.unwrap();
    assert_eq!((shade.texture, shade.tex_coord), (2, 0));
    assert_eq!(t.shading_shift, 0.0);
    assert_eq!(t.shading_shift_texture, None);
    assert_eq!(t.shading_shift_texture_scale, 1.0);
    assert_eq!(t.shading_toony, 0.5);
    // The file writes the pre-release `giIntensityFactor`, which 1.0 readers ignore.
    assert_eq!(t.gi_equalization, 0.9);
    assert_eq!(t.matcap_factor, Vec3::ONE);
    assert_eq!(t.matcap_texture.unwrap().texture, 0);
    assert_eq!(t.rim_color, Vec3::ZERO);
    assert_eq!(t.rim_multiply_texture.unwrap().texture, 1);
    assert_eq!(t.rim_lighting_mix, 0.0);
    assert_eq!(t.rim_fresnel_power, 5.0);
    assert_eq!(t.rim_lift, 0.0);
    assert_eq!(t.outline_width_mode, OutlineWidthMode::WorldCoordinates);
    assert!(close(t.outline_width, 0.02));
    assert_eq!(t.outline_width_texture.unwrap().texture, 1);
    assert!(close3(t.outline_color, Vec3::new(1.0, 0.5, 0.0)));
    assert_eq!(t.outline_lighting_mix, 0.0);
    assert_eq!(t.uv_animation_mask_texture.unwrap().texture, 1);
    assert_eq!(t.uv_scroll_speed, Vec2::ZERO);
    assert_eq!(t.uv_rotation_speed, 0.0);
    assert!(!t.has_uv_animation());
    // The glTF side is untouched.
    assert_eq!(m.base_color_texture.unwrap().texture, 2);
    assert_eq!(m.normal_texture.unwrap().texture, 3);
}

#[test]
fn mtoon_shift_texture_transform_and_queue() {
    let Some(path) = cube_path() else { return };
    let dir = TempDir::new("mtoon-shift");
    let mut doc = self_contained(&path);
    let ext = &mut doc["materials"][0]["extensions"]["VRMC_materials_mtoon"];
    ext["shadingShiftTexture"] = json!({
        "index": 3, "scale": 0.25,
        "extensions": {"KHR_texture_transform": {"offset": [0.5, 0.25], "scale": [2, 2]}}
    });
    ext["giEqualizationFactor"] = json!(0.3);
    ext["uvAnimationRotationSpeedFactor"] = json!(1.5);
    ext["transparentWithZWrite"] = json!(true);
    ext["renderQueueOffsetNumber"] = json!(20);
    doc["materials"][0]["alphaMode"] = json!("BLEND");
    doc["materials"][0]["extensions"]["KHR_materials_unlit"] = json!({});
    let scene = load(&write_json(&dir, "shift.gltf", &doc)).unwrap();
    let m = material(&scene, "Cube Material");
    assert!(!m.unlit, "MToon takes precedence over KHR_materials_unlit");
    let t = m.mtoon.as_ref().unwrap();
    let shift = t.shading_shift_texture.unwrap();
    assert_eq!(shift.texture, 3);
    assert_eq!(shift.transform.offset, Vec2::new(0.5, 0.25));
    assert_eq!(shift.transform.scale, Vec2::new(2.0, 2.0));
    assert_eq!(t.shading_shift_texture_scale, 0.25);
    assert!(close(t.gi_equalization, 0.3));
    assert_eq!(t.uv_rotation_speed, 1.5);
    assert!(t.transparent_with_z_write);
    assert_eq!(
        t.render_queue_offset, 9,
        "clamped to 0..=9 for BLEND + z-write"
    );
    // Without z-write the range is -9..=0; OPAQUE allows only 0.
    let ext = &mut doc["materials"][0]["extensions"]["VRMC_materials_mtoon"];
    ext["transparentWithZWrite"] = json!(false);
    ext["renderQueueOffsetNumber"] = json!(-20);
    let scene = load(&write_json(&dir, "blend.gltf", &doc)).unwrap();
    assert_eq!(mtoon(&scene, "Cube Material").render_queue_offset, -9);
    doc["materials"][0]["alphaMode"] = json!("OPAQUE");
    let scene = load(&write_json(&dir, "opaque.gltf", &doc)).unwrap();
    assert_eq!(mtoon(&scene, "Cube Material").render_queue_offset, 0);
}

#[test]
fn vrm1_uv_animation() {
    let Some(assets) = shared_assets() else {
        return;
    };
    let scene = load(&assets.join("vrm1/VRMC_materials_mtoon_UV_Animation_Test.vrm")).unwrap();
    for (name, scroll, rotation) in [
        ("ScrollX", Vec2::new(1.0, 0.0), 0.0),
        ("ScrollY", Vec2::new(0.0, 1.0), 0.0),
        ("ScrollRot", Vec2::ZERO, 1.0),
    ] {
        let m = material(&scene, name);
        assert!(
            !m.unlit,
            "{name}: MToon takes precedence over KHR_materials_unlit"
        );
        assert!(m.double_sided);
        let t = m.mtoon.as_ref().unwrap();
        assert_eq!(t.source, MToonSource::Vrm1);
        assert_eq!(t.uv_scroll_speed, scroll, "{name}");
        assert_eq!(t.uv_rotation_speed, rotation, "{name}");
        assert!(t.has_uv_animation());
        assert_eq!(t.shade_color, Vec3::ONE);
        assert_eq!(
            t.shade_multiply_texture.map(|r| r.texture),
            m.base_color_texture.map(|r| r.texture)
        );
    }
}

/// The documented 0.x → 1.0 shading formulas, written out again for the tests.
fn toony_shift(toony0: f32, shift0: f32) -> (f32, f32) {
    let (min, max) = (shift0, 1.0 + (shift0 - 1.0) * toony0);
    (
        ((2.0 - (max - min)) / 2.0).clamp(0.0, 1.0),
        (-(max + min) / 2.0).clamp(-1.0, 1.0),
    )
}

fn srgb(c: f64) -> f32 {
    let c = c as f32;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

fn srgb3(v: &Value) -> Vec3 {
    Vec3::new(
        srgb(v[0].as_f64().unwrap()),
        srgb(v[1].as_f64().unwrap()),
        srgb(v[2].as_f64().unwrap()),
    )
}

#[test]
fn godette_migration() {
    let Some(path) = godette_path() else { return };
    let scene = load(&path).unwrap();
    let (json, _) = glb_chunks(&std::fs::read(&path).unwrap());
    let props = json["extensions"]["VRM"]["materialProperties"]
        .as_array()
        .unwrap();
    // Which materials are MToon.
    for name in ["GodotLogo", "Backpack"] {
        assert_eq!(material(&scene, name).mtoon, None, "{name} keeps glTF");
    }
    assert_eq!(material(&scene, "GodotLogo").alpha_mode, AlphaMode::Blend);
    assert!(
        material(&scene, "GodotLogo").unlit,
        "GodotLogo's glTF is unlit"
    );
    for (i, name) in [(0, "Face"), (1, "Body")] {
        let p = &props[i];
        assert_eq!(p["name"], name);
        let floats = &p["floatProperties"];
        let vectors = &p["vectorProperties"];
        let f = |k: &str| floats[k].as_f64().unwrap() as f32;
        let m = material(&scene, name);
        assert!(
            !m.unlit,
            "{name}: the unlit glTF material is only a fallback"
        );
        assert_eq!(m.alpha_mode, AlphaMode::Opaque);
        assert!(!m.double_sided);
        assert_eq!(m.base_color_factor, Vec4::ONE);
        assert_eq!(m.base_color_texture.unwrap().texture, 0);
        assert_eq!(m.emissive_factor, Vec3::ZERO);
        let t = m.mtoon.as_ref().unwrap();
        assert_eq!(t.source, MToonSource::Vrm0Migrated);
        let (toony, shift) = toony_shift(f("_ShadeToony"), f("_ShadeShift"));
        assert!(close(t.shading_toony, toony), "{name}: {}", t.shading_toony);
        assert!(close(t.shading_shift, shift), "{name}: {}", t.shading_shift);
        assert!(close(t.gi_equalization, 1.0 - f("_IndirectLightIntensity")));
        assert!(close3(t.shade_color, srgb3(&vectors["_ShadeColor"])));
        assert!(close3(t.rim_color, srgb3(&vectors["_RimColor"])));
        assert!(close3(t.outline_color, srgb3(&vectors["_OutlineColor"])));
        assert_eq!(t.shade_multiply_texture.unwrap().texture, 0);
        assert!(close(t.rim_fresnel_power, f("_RimFresnelPower")));
        assert_eq!(t.rim_lighting_mix, 1.0);
        assert_eq!(t.matcap_factor, Vec3::ZERO, "no _SphereAdd");
        assert_eq!(t.outline_width_mode, OutlineWidthMode::ScreenCoordinates);
        assert!(close(t.outline_width, f("_OutlineWidth") * 0.005));
        assert!(close(t.outline_lighting_mix, f("_OutlineLightingMix")));
        assert_eq!(t.render_queue_offset, 0);
        assert!(!t.has_uv_animation());
    }
    // Hand-checked: Face has _ShadeToony 0.8, _ShadeShift -0.45: min -0.45,
    // max = lerp(1, -0.45, 0.8) = -0.16, toony' = (2 - 0.29) / 2 = 0.855,
    // shift' = 0.61 / 2 = 0.305. _IndirectLightIntensity 0.25 → giEqualization 0.75.
    // Outline 0.25 (screen) → 0.00125. Body's outline colour G 0.79216 (sRGB 202/255) →
    // 0.590619 linear.
    let face = mtoon(&scene, "Face");
    assert!(close(face.shading_toony, 0.855));
    assert!(close(face.shading_shift, 0.305));
    assert!(close(face.gi_equalization, 0.75));
    assert!(close(face.outline_width, 0.00125));
    assert!((mtoon(&scene, "Body").outline_color.y - 0.590_619).abs() < 1e-5);
}

#[test]
fn godette_variants() {
    let Some(path) = godette_path() else { return };
    let dir = TempDir::new("godette");
    let out = repack(&path, &dir, "variants.vrm", |json| {
        let props = &mut json["extensions"]["VRM"]["materialProperties"];
        // Entries out of glTF order are matched by name.
        props.as_array_mut().unwrap().swap(0, 1);
        let body = &mut props[0];
        let floats = &mut body["floatProperties"];
        floats["_BlendMode"] = json!(2);
        floats["_CullMode"] = json!(0);
        floats["_OutlineWidthMode"] = json!(1);
        floats["_OutlineWidth"] = json!(0.3);
        floats["_OutlineColorMode"] = json!(0);
        floats["_UvAnimScrollX"] = json!(0.25);
        floats["_UvAnimScrollY"] = json!(0.5);
        floats["_UvAnimRotation"] = json!(0.25);
        body["vectorProperties"]["_MainTex"] = json!([0.1, 0.2, 2.0, 0.5]);
        body["vectorProperties"]["_Color"] = json!([0.5, 0.5, 0.5, 0.5]);
        body["vectorProperties"]["_EmissionColor"] = json!([0.5, 0.25, 0.0, 1.0]);
        body["textureProperties"]["_SphereAdd"] = json!(1);
        body["textureProperties"]["_UvAnimMaskTexture"] = json!(2);
        body["renderQueue"] = json!(3000);
        let face = &mut props[1];
        face["floatProperties"]["_BlendMode"] = json!(2);
        face["renderQueue"] = json!(2990);
        props[2]["shader"] = json!("VRM/UnlitCutout");
        props[2]["floatProperties"]["_Cutoff"] = json!(0.3);
        props[3]["shader"] = json!("Custom/Toon");
    });
    let scene = load(&out).unwrap();
    let body = material(&scene, "Body");
    assert_eq!(body.alpha_mode, AlphaMode::Blend);
    assert!(body.double_sided);
    let c = 0.214_041;
    assert!(
        (body.base_color_factor - Vec4::new(c, c, c, 0.5))
            .abs()
            .max_element()
            < 1e-5
    );
    assert!(
        close3(body.emissive_factor, Vec3::new(0.5, 0.25, 0.0)),
        "linear"
    );
    let base = body.base_color_texture.unwrap();
    assert_eq!(base.transform.scale, Vec2::new(2.0, 0.5));
    assert!(close(base.transform.offset.x, 0.1) && close(base.transform.offset.y, 0.3));
    let t = mtoon(&scene, "Body");
    assert_eq!(t.shade_multiply_texture.unwrap().transform, base.transform);
    assert_eq!(
        t.uv_animation_mask_texture.unwrap().transform,
        base.transform
    );
    assert_eq!(t.matcap_texture.unwrap().texture, 1);
    assert_eq!(t.matcap_texture.unwrap().transform, Default::default());
    assert_eq!(t.matcap_factor, Vec3::ONE);
    assert_eq!(t.outline_width_mode, OutlineWidthMode::WorldCoordinates);
    assert!(close(t.outline_width, 0.003));
    assert_eq!(t.outline_lighting_mix, 0.0, "fixed colour mode");
    assert_eq!(t.uv_scroll_speed, Vec2::new(0.25, -0.5));
    assert!(close(t.uv_rotation_speed, std::f32::consts::FRAC_PI_2));
    assert!(!t.transparent_with_z_write);
    // Transparent queues 2990 (Face) and 3000 (Body) keep their order.
    assert_eq!(t.render_queue_offset, 0);
    assert_eq!(mtoon(&scene, "Face").render_queue_offset, -1);
    let logo = material(&scene, "GodotLogo");
    assert_eq!((logo.alpha_mode, logo.alpha_cutoff), (AlphaMode::Mask, 0.3));
    assert!(logo.unlit && logo.mtoon.is_none());
    let backpack = material(&scene, "Backpack");
    assert!(
        backpack.mtoon.is_none() && !backpack.unlit,
        "unknown shader keeps glTF"
    );
}

#[test]
fn emissive_strength_and_multiplier() {
    let Some(assets) = shared_assets() else {
        return;
    };
    let path = assets.join("three-vrm/mtoon/khr-materials-emissive-strength-test.gltf");
    let scene = load(&path).unwrap();
    let hdr = Vec3::new(10.0, 5.0, 0.0);
    assert!(close3(
        material(&scene, "Standard HDR emissive").emissive_factor,
        hdr
    ));
    assert!(close3(
        material(&scene, "MToon HDR emissive").emissive_factor,
        hdr
    ));
    assert!(mtoon(&scene, "MToon HDR emissive").shade_color == Vec3::ZERO);
    let plain = Vec3::new(1.0, 0.5, 0.0);
    assert!(close3(
        material(&scene, "MToon emissive").emissive_factor,
        plain
    ));
    assert!(close3(
        mtoon(&scene, "MToon diffuse").shade_color,
        Vec3::new(0.5, 0.25, 0.0)
    ));
    // VRMC_materials_hdr_emissiveMultiplier multiplies too (with the strength, if both).
    let dir = TempDir::new("emissive");
    let mut doc = self_contained(&path);
    let multiplier = json!({"emissiveMultiplier": 3.0});
    doc["materials"][4]["extensions"]["VRMC_materials_hdr_emissiveMultiplier"] = multiplier.clone();
    doc["materials"][5]["extensions"]["VRMC_materials_hdr_emissiveMultiplier"] = multiplier;
    doc["extensionsRequired"] = json!(["VRMC_materials_hdr_emissiveMultiplier"]);
    let scene = load(&write_json(&dir, "multiplier.gltf", &doc)).unwrap();
    assert!(close3(
        material(&scene, "MToon emissive").emissive_factor,
        plain * 3.0
    ));
    assert!(close3(
        material(&scene, "MToon HDR emissive").emissive_factor,
        hdr * 3.0
    ));
}

/// The cube with its MToon extension changed by `edit`, written to `dir`.
fn cube_variant(dir: &TempDir, name: &str, edit: impl FnOnce(&mut Value)) -> Option<PathBuf> {
    let mut doc = self_contained(&cube_path()?);
    edit(&mut doc["materials"][0]["extensions"]["VRMC_materials_mtoon"]);
    Some(write_json(dir, name, &doc))
}

#[test]
fn malformed_vrm1() {
    let dir = TempDir::new("mtoon-bad");
    let cases: [(&str, Value, &[&str]); 8] = [
        (
            "shadeColorFactor",
            json!("red"),
            &[
                "material 0 (Cube Material)",
                "VRMC_materials_mtoon.shadeColorFactor",
                "invalid type",
            ],
        ),
        (
            "shadingToonyFactor",
            json!(1e39),
            &["VRMC_materials_mtoon.shadingToonyFactor", "not a finite"],
        ),
        (
            "rimMultiplyTexture",
            json!({"index": 99}),
            &[
                "VRMC_materials_mtoon.rimMultiplyTexture",
                "texture 99 does not exist",
            ],
        ),
        (
            "outlineWidthMode",
            json!("pixels"),
            &["VRMC_materials_mtoon.outlineWidthMode", "unknown variant"],
        ),
        (
            "renderQueueOffsetNumber",
            json!(2.5),
            &[
                "VRMC_materials_mtoon.renderQueueOffsetNumber",
                "invalid type",
            ],
        ),
        (
            "outlineColorFactor",
            json!([1.0, 0.5]),
            &["VRMC_materials_mtoon.outlineColorFactor", "length 2"],
        ),
        (
            "shadingShiftTexture",
            json!({"index": 0, "scale": "big"}),
            &["VRMC_materials_mtoon.shadingShiftTexture", "invalid type"],
        ),
        (
            "matcapTexture",
            json!({"index": 0, "extensions": {"KHR_texture_transform": {"rotation": "x"}}}),
            &[
                "VRMC_materials_mtoon.matcapTexture",
                "KHR_texture_transform",
            ],
        ),
    ];
    for (i, (key, value, words)) in cases.into_iter().enumerate() {
        let name = format!("bad{i}.gltf");
        let Some(path) = cube_variant(&dir, &name, |ext| ext[key] = value) else {
            return;
        };
        expect_error(load(&path), &name, words);
    }
    let Some(path) = cube_variant(&dir, "not-object.gltf", |ext| *ext = json!([1])) else {
        return;
    };
    expect_error(
        load(&path),
        "not-object.gltf",
        &["VRMC_materials_mtoon", "object"],
    );
    let mut doc = self_contained(&cube_path().unwrap());
    doc["materials"][0]["extensions"]["VRMC_materials_hdr_emissiveMultiplier"] =
        json!({"emissiveMultiplier": "bright"});
    let path = write_json(&dir, "mult.gltf", &doc);
    expect_error(
        load(&path),
        "mult.gltf",
        &["VRMC_materials_hdr_emissiveMultiplier"],
    );
}

#[test]
fn malformed_vrm0() {
    let Some(path) = godette_path() else { return };
    let dir = TempDir::new("godette-bad");
    type Edit = fn(&mut Value);
    let cases: [(Edit, &[&str]); 7] = [
        (
            |p| p[1]["floatProperties"]["_ShadeToony"] = json!("soft"),
            &["VRM.materialProperties[1] (Body).floatProperties._ShadeToony: expected a number"],
        ),
        (
            |p| p[0]["textureProperties"]["_MainTex"] = json!(42),
            &[
                "VRM.materialProperties[0] (Face).textureProperties._MainTex",
                "texture 42 does not exist",
            ],
        ),
        (
            |p| p[0]["floatProperties"]["_ShadeShift"] = json!(1e39),
            &[
                "materialProperties[0] (Face).floatProperties._ShadeShift",
                "not a finite",
            ],
        ),
        (
            |p| p[1]["vectorProperties"]["_ShadeColor"] = json!([1, "x", 0, 1]),
            &[
                "materialProperties[1] (Body).vectorProperties._ShadeColor",
                "expected a number",
            ],
        ),
        (
            |p| p[0]["floatProperties"]["_BlendMode"] = json!(7),
            &[
                "materialProperties[0] (Face).floatProperties._BlendMode",
                "not one of",
            ],
        ),
        (
            |p| p[0]["textureProperties"]["_BumpMap"] = json!(-1),
            &[
                "(Face).textureProperties._BumpMap",
                "expected a texture index",
            ],
        ),
        (
            |p| *p = json!({"Face": {}}),
            &["VRM.materialProperties", "expected an array"],
        ),
    ];
    for (i, (edit, words)) in cases.into_iter().enumerate() {
        let name = format!("bad{i}.vrm");
        let out = repack(&path, &dir, &name, |json| {
            edit(&mut json["extensions"]["VRM"]["materialProperties"])
        });
        expect_error(load(&out), &name, words);
    }
}
