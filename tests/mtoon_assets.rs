//! The shared VRM and MToon test files through the MToon shading model on lavapipe: their
//! MToon materials write the MToon model into the G-buffer, and every lit MToon pixel
//! matches the Rust twin (shared assets from `SUMI_SHARED_ASSETS` or `../shared/assets`;
//! each test prints a skip message when the folder is absent).

mod common;

use common::avatar::{front_view, key_and_fill};
use common::gbuffer::shared_assets;
use common::lit::render_lit;
use sumi_gbuffer::scene::{self, Limits, Scene};
use sumi_gbuffer::ShadingModel;
use sumi_toon::LightingVariant;

/// See `tests/mtoon_shading.rs`: llvmpipe's sRGB decode of the base colour is about 0.15 %
/// below the exact curve.
const BOUND: f32 = 3e-3;

fn load(relative: &str) -> Option<Scene> {
    let path = shared_assets()?.join(relative);
    Some(scene::load(&path, None, &Limits::default()).expect("the shared file loads"))
}

fn check(relative: &str, min_pixels: usize) {
    let Some(scene) = load(relative) else {
        return;
    };
    let mtoon = scene.materials.iter().filter(|m| m.mtoon.is_some()).count();
    assert!(mtoon > 0, "{relative}: MToon materials read");
    let device = common::validated_device();
    let view = front_view(&scene, 256, 256);
    let lit = render_lit(
        &device,
        &scene,
        &view,
        &key_and_fill(&scene),
        LightingVariant::Fullscreen,
    );
    let (mut over, mut count) = (0, 0);
    for i in 0..lit.depth.len() {
        let Some(want) = lit.twin(i) else {
            continue;
        };
        if lit.gbuffer(i).shading_model != ShadingModel::MToon as u8 {
            continue;
        }
        count += 1;
        let e =
            (lit.hdr[i].truncate() - want).abs().max_element() / want.abs().max_element().max(1.0);
        if e > BOUND {
            over += 1;
        }
    }
    assert!(count >= min_pixels, "{relative}: {count} MToon pixels");
    // Shadow-map texels on silhouette edges may differ between GPU and twin by one compare.
    assert!(
        over * 1000 <= count * 2,
        "{relative}: {over} of {count} MToon pixels differ from the twin by more than {BOUND}"
    );
    common::assert_clean(&device);
}

#[test]
fn godette_renders_with_mtoon_and_matches_the_twin() {
    check("vrm0/Godette_vrm_v4.vrm", 3000);
}

#[test]
fn vrm1_uv_animation_test_renders_with_mtoon_and_matches_the_twin() {
    check("vrm1/VRMC_materials_mtoon_UV_Animation_Test.vrm", 1000);
}

#[test]
fn mtoon_cube_renders_with_mtoon_and_matches_the_twin() {
    check("mtoon-cube/cube.gltf", 3000);
}
