//! The automatic look's bakes on the demo bust's real meshes (no device): with its
//! hand-made maps taken away, the face shadow map baked from its face mesh agrees with the
//! hand-made one, and its hair gets an angel-ring band round the crown.

use std::path::Path;
use sumi::auto_look::make_images;
use sumi_gbuffer::scene::auto::{AutoLook, Role};
use sumi_gbuffer::scene::{self, Limits, Scene};

fn demo() -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/demo.glb");
    scene::load(&path, None, &Limits::default()).unwrap()
}

fn gray16(png: &[u8]) -> (u32, Vec<f32>) {
    let image = image::load_from_memory(png).unwrap().into_luma16();
    let values = image.pixels().map(|p| p.0[0] as f32 / 65535.0).collect();
    (image.width(), values)
}

#[test]
fn the_demo_face_map_baked_from_its_mesh_matches_the_hand_made_one() {
    let mut scene = demo();
    let auto = AutoLook::infer(&scene);
    let face = auto.with_role(Role::Face).next().unwrap().material;
    let authored = scene.materials[face]
        .toon
        .as_ref()
        .unwrap()
        .face_sdf
        .unwrap();
    let authored_image = &scene.images[scene.textures[authored.texture].image];
    let (aw, ah) = (authored_image.width, authored_image.height);
    let authored_values: Vec<f32> = authored_image
        .rgba8
        .chunks_exact(4)
        .map(|p| p[0] as f32 / 255.0)
        .collect();
    scene.materials[face].toon.as_mut().unwrap().face_sdf = None;
    let made = make_images(&scene, &auto, "");
    assert!(
        made.face_projections.is_empty(),
        "the demo's face UVs are symmetric: {:?}",
        made.notes
    );
    let file = &made.face_maps[&face];
    let png = &made.files.iter().find(|f| &f.file == file).unwrap().png;
    let (w, baked) = gray16(png);
    let h = baked.len() as u32 / w;
    // Compare where the face has texels (the baked map's gutter copies edge values; the
    // hand-made map paints the whole square), sampling the baked map at the authored texel.
    let sample = |x: u32, y: u32| {
        let bx = ((x as f32 + 0.5) / aw as f32 * w as f32) as u32;
        let by = ((y as f32 + 0.5) / ah as f32 * h as f32) as u32;
        baked[(by.min(h - 1) * w + bx.min(w - 1)) as usize]
    };
    let (mut sum, mut count, mut close) = (0.0f32, 0usize, 0usize);
    for y in (0..ah).step_by(2) {
        for x in (aw / 8..aw * 7 / 8).step_by(2) {
            let a = authored_values[(y * aw + x) as usize];
            let b = sample(x, y);
            sum += (a - b).abs();
            count += 1;
            close += usize::from((a - b).abs() < 0.15);
        }
    }
    let mean = sum / count as f32;
    eprintln!(
        "demo face map: mean |baked - hand-made| {mean:.3}, {:.1}% within 0.15",
        close as f32 * 100.0 / count as f32
    );
    assert!(mean < 0.12, "mean difference {mean}");
    assert!(
        close * 10 > count * 7,
        "{close} of {count} texels within 0.15"
    );
}

#[test]
fn the_demo_hair_gets_an_angel_ring_band_when_it_has_no_mask() {
    let mut scene = demo();
    let auto = AutoLook::infer(&scene);
    let hair = auto.with_role(Role::Hair).next().unwrap().material;
    scene.materials[hair].toon.as_mut().unwrap().highlight_mask = None;
    let made = make_images(&scene, &auto, "x.");
    let file = made.hair_masks.get(&hair).expect("a band for the hair");
    assert!(file.starts_with("x.hair_band."), "{file}");
    let png = &made.files.iter().find(|f| &f.file == file).unwrap().png;
    let image = image::load_from_memory(png).unwrap().into_luma8();
    let lit = image.pixels().filter(|p| p.0[0] > 200).count();
    let dark = image.pixels().filter(|p| p.0[0] < 50).count();
    let total = image.pixels().count();
    assert!(
        lit * 50 > total,
        "some of the hair is in the band: {lit} of {total}"
    );
    assert!(
        dark * 4 > total,
        "most of the hair is outside it: {dark} of {total}"
    );
    assert!(made.face_maps.is_empty(), "the demo keeps its own face map");
}
