//! ID mattes on lavapipe with validation: the ID pass's object, material and humanoid-bone
//! ids per pixel, and Cryptomatte layers checked against the format's definition (MurmurHash3
//! ids, float encoding, ranked coverage from supersamples, the manifest in the header, the
//! same bytes on every run).

mod common;

use common::scenes::{quad, scene_of};
use glam::{Vec3, Vec4};
use sumi::capture::cryptomatte::{layer_key, name_id};
use sumi::renderer::{FrameRequest, Renderer};
use sumi_gbuffer::camera::View;
use sumi_gbuffer::scene::{HumanBone, Material, Pose};

#[test]
fn the_id_pass_gives_each_pixel_its_object_and_material() {
    let device = common::validated_device();
    let material = |name: &str| Material {
        name: name.into(),
        base_color_factor: Vec4::ONE,
        ..Material::default()
    };
    let scene = scene_of(
        vec![
            quad("left", Vec3::new(-0.6, 0.0, 0.0), [0.4, 0.4], 1),
            quad("right", Vec3::new(0.6, 0.0, 0.2), [0.4, 0.4], 0),
        ],
        vec![material("m0"), material("m1")],
        vec![],
    );
    let view = View::look_at(
        Vec3::new(0.0, 0.0, 4.0),
        Vec3::ZERO,
        40f32.to_radians(),
        96,
        64,
    );
    let mut renderer = Renderer::new(&device, scene).unwrap();
    renderer.set_view(&view).unwrap();
    let request = FrameRequest {
        ids: true,
        ..FrameRequest::new(96, 64)
    };
    let frame = renderer.render(&request).unwrap();
    let ids = frame.ids.as_ref().expect("an ID image");
    let at = |p: Vec3| {
        let (x, y, _) = view.project(p).unwrap();
        ids[y as usize * 96 + x as usize]
    };
    assert_eq!(
        at(Vec3::new(-0.6, 0.0, 0.0)),
        [1, 0, 2],
        "instance 0, no bone, material 1"
    );
    assert_eq!(
        at(Vec3::new(0.6, 0.0, 0.2)),
        [2, 0, 1],
        "instance 1, material 0"
    );
    assert_eq!(ids[0], [0, 0, 0], "background");
    drop(renderer);
    common::drop_and_assert_clean(device);
}

#[test]
fn godettes_head_pixels_carry_the_head_bone() {
    let Some(assets) = common::gbuffer::shared_assets() else {
        return;
    };
    let device = common::validated_device();
    let path = assets.join("vrm0/Godette_vrm_v4.vrm");
    let mut renderer = Renderer::load(&device, &path, None).unwrap();
    let scene = renderer.scene();
    let head = scene
        .avatar
        .as_ref()
        .and_then(|a| a.humanoid.node(HumanBone::Head))
        .expect("a head bone");
    let worlds = Pose::rest(scene).world_transforms(scene);
    let head_at = worlds[head].transform_point3(Vec3::ZERO) + Vec3::Y * 0.12;
    let bounds = renderer.bounds();
    let front = scene.front;
    let yaw = front.x.atan2(front.z);
    let view = View::framing(&bounds, yaw, 0.0, 30f32.to_radians(), 1.05, 128, 256);
    renderer.set_view(&view).unwrap();
    let frame = renderer
        .render(&FrameRequest {
            ids: true,
            ..FrameRequest::new(128, 256)
        })
        .unwrap();
    let ids = frame.ids.unwrap();
    let (x, y, _) = view.project(head_at).unwrap();
    let bone = ids[y as usize * 128 + x as usize][1];
    assert_eq!(bone, HumanBone::Head as u32 + 1, "the face's pixel");
    let mut bones: Vec<u32> = ids.iter().map(|p| p[1]).filter(|&b| b != 0).collect();
    bones.sort_unstable();
    bones.dedup();
    assert!(bones.len() >= 10, "{} distinct bones seen", bones.len());
    drop(renderer);
    common::drop_and_assert_clean(device);
}

/// Text attribute `name` of the first layer of an EXR.
fn text_attribute(image: &exr::prelude::FlatImage, name: &str) -> Option<String> {
    image.layer_data[0]
        .attributes
        .other
        .iter()
        .find(|(k, _)| k.to_string().as_str() == name)
        .and_then(|(_, v)| match v {
            exr::meta::attribute::AttributeValue::Text(t) => Some(t.to_string()),
            _ => None,
        })
}

#[test]
fn cryptomatte_layers_follow_the_definition_and_are_reproducible() {
    let dir = common::cli::fresh_dir("crypto");
    let quads = [
        ("Face", [0.0f32, 0.0, 0.0], 1.0f32, 1.0f32),
        ("Prop", [0.9, -0.4, 0.1], 0.2, 0.2),
    ];
    let model = dir.join("quads.glb");
    std::fs::write(&model, common::glb::quads_glb(&quads)).unwrap();
    let render = |name: &str| {
        let out = dir.join(name);
        common::cli::sumi_ok(&[
            "render",
            model.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--size",
            "48x32",
            "--fov",
            "60",
            "--supersample",
            "2",
            "--data-window",
            "full",
            "--aov",
            "cryptomatte,object",
        ]);
        out
    };
    let a = render("a.exr");
    let b = render("b.exr");
    assert_eq!(
        std::fs::read(&a).unwrap(),
        std::fs::read(&b).unwrap(),
        "same bytes"
    );
    let image = exr::prelude::read_all_flat_layers_from_file(&a).unwrap();
    for layer in ["CryptoObject", "CryptoMaterial"] {
        let key = layer_key(layer);
        let get = |what: &str| {
            text_attribute(&image, &format!("cryptomatte/{key}/{what}"))
                .unwrap_or_else(|| panic!("no cryptomatte/{key}/{what}"))
        };
        assert_eq!(get("name"), layer);
        assert_eq!(get("hash"), "MurmurHash3_32");
        assert_eq!(get("conversion"), "uint32_to_float32");
        let manifest: serde_json::Value = serde_json::from_str(&get("manifest")).unwrap();
        for (name, hex) in manifest.as_object().unwrap() {
            assert_eq!(
                hex.as_str().unwrap(),
                format!("{:08x}", name_id(name)),
                "{name}"
            );
        }
    }
    let channel = |name: &str| common::forward::exr_channel(&a, name);
    let (id0, cov0, cov1) = (
        channel("CryptoObject00.R"),
        channel("CryptoObject00.G"),
        channel("CryptoObject00.A"),
    );
    let face = name_id("FaceNode");
    let centre = 16 * 48 + 20;
    assert_eq!(
        id0[centre].to_bits(),
        face,
        "the face quad's id at the centre"
    );
    assert_eq!(cov0[centre], 1.0);
    let mut partial = 0;
    for i in 0..id0.len() {
        assert!(cov0[i] + cov1[i] <= 1.0 + 1e-6);
        assert!(cov0[i] >= cov1[i], "ranked by coverage");
        if cov0[i] > 0.0 && cov0[i] < 1.0 {
            partial += 1;
        }
    }
    assert!(
        partial > 0,
        "edge pixels share their coverage (supersampled)"
    );
    let objects = channel("object.id");
    assert_eq!(objects[centre], 1.0, "object.id: instance 0 + 1");
    let _ = std::fs::remove_dir_all(&dir);
}
