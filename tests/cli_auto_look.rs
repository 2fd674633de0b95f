//! `sumi look --auto`, `--look auto`, `sumi info --look auto` and `sumi bake face` on real
//! avatars: the written look file reproduces the automatic look exactly, the cache is keyed
//! by the file's content, and models without a head or a face material render with a clear
//! message saying what falls back.

mod common;

use common::cli::{fresh_dir, sumi_with};
use std::path::{Path, PathBuf};

fn assets() -> Option<PathBuf> {
    common::gbuffer::shared_assets()
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// Runs sumi with the cache in `cache`, asserting success; returns (stdout, stderr).
fn run_ok(args: &[&str], cache: &Path) -> (String, String) {
    let out = sumi_with(args, &[("SUMI_CACHE_DIR", cache)]);
    assert!(out.status.success(), "{args:?}: {}", text(&out.stderr));
    for bad in ["VUID", "THREADING", "SYNC-HAZARD"] {
        assert!(!text(&out.stderr).contains(bad), "{}", text(&out.stderr));
    }
    (text(&out.stdout), text(&out.stderr))
}

fn entries(cache: &Path) -> usize {
    std::fs::read_dir(cache.join("auto-look"))
        .map(|d| {
            d.filter_map(Result::ok)
                .filter(|e| e.path().is_dir())
                .count()
        })
        .unwrap_or(0)
}

#[test]
fn the_written_look_renders_exactly_as_the_automatic_look() {
    let Some(assets) = assets() else { return };
    let dir = fresh_dir("auto_look_written");
    let cache = dir.join("cache");
    let model = assets.join("vrm0/Godette_vrm_v4.vrm");
    let model = model.to_str().unwrap();
    let look = dir.join("godette.look.toml");
    let (out, _) = run_ok(
        &["look", "--auto", model, "-o", look.to_str().unwrap()],
        &cache,
    );
    assert!(
        out.contains("\"Face\": face (material name \"Face\" contains \"face\""),
        "{out}"
    );
    assert!(out.contains("head       node \"head_Armature\""), "{out}");
    let written = std::fs::read_to_string(&look).unwrap();
    assert!(
        written.contains("face_shadow_map = \"godette.face_map.0_Face.png\""),
        "{written}"
    );
    assert!(dir.join("godette.face_map.0_Face.png").is_file());
    assert!(
        written.contains("ramp = { image = \"godette.ramps.png\", row = 0, rows = 2 }"),
        "the two MToon materials get ramps from their shade colours: {written}"
    );
    assert!(dir.join("godette.ramps.png").is_file());
    assert_eq!(
        entries(&cache),
        0,
        "`sumi look` writes beside its output, not the cache"
    );

    let from_file = dir.join("file.exr");
    let from_auto = dir.join("auto.exr");
    let common = ["--portrait", "--size", "96x96", "--lights", "single"];
    let mut args = vec!["render", model, "--look", look.to_str().unwrap()];
    args.extend(common);
    args.extend(["-o", from_file.to_str().unwrap()]);
    run_ok(&args, &cache);
    let mut args = vec!["render", model, "--look", "auto"];
    args.extend(common);
    args.extend(["-o", from_auto.to_str().unwrap()]);
    let (_, err) = run_ok(&args, &cache);
    assert!(
        err.contains("head projection"),
        "the mirrored face UVs are reported: {err}"
    );
    assert_eq!(entries(&cache), 1);
    assert_eq!(
        std::fs::read(&from_file).unwrap(),
        std::fs::read(&from_auto).unwrap(),
        "the look file and --look auto give the same image"
    );
    let plain = dir.join("plain.exr");
    let mut args = vec!["render", model];
    args.extend(common);
    args.extend(["-o", plain.to_str().unwrap()]);
    run_ok(&args, &cache);
    assert_ne!(
        std::fs::read(&plain).unwrap(),
        std::fs::read(&from_auto).unwrap(),
        "the automatic look differs from the authored MToon look"
    );

    // The cache is keyed by content: a copy under another name reuses the entry.
    let copy = dir.join("copy.vrm");
    std::fs::copy(model, &copy).unwrap();
    let (out, _) = run_ok(&["info", copy.to_str().unwrap(), "--look", "auto"], &cache);
    assert_eq!(entries(&cache), 1);
    assert!(out.contains("role       [1] \"Body\": skin"), "{out}");
    assert!(out.contains("fallback   hair highlight band"), "{out}");
}

#[test]
fn models_without_a_face_or_a_head_render_and_say_what_falls_back() {
    let Some(assets) = assets() else { return };
    let dir = fresh_dir("auto_look_fallbacks");
    let cache = dir.join("cache");
    let cases = [
        (
            "vrm1/VRMC_materials_mtoon_UV_Animation_Test.vrm",
            "face shadow map: not made (no material has the face role)",
        ),
        (
            "mtoon-cube/cube.gltf",
            "face shadow map: not made (the model is not a VRM avatar and has no head frame",
        ),
    ];
    for (i, (file, message)) in cases.iter().enumerate() {
        let model = assets.join(file);
        let out = dir.join(format!("{i}.exr"));
        let (_, err) = run_ok(
            &[
                "render",
                model.to_str().unwrap(),
                "--look",
                "auto",
                "--size",
                "48x48",
                "-o",
                out.to_str().unwrap(),
            ],
            &cache,
        );
        assert!(err.contains(message), "{file}: {err}");
        assert!(out.is_file(), "{file}: the render is not stopped");
    }
}

#[test]
fn bake_face_writes_the_map_or_says_why_not() {
    let Some(assets) = assets() else { return };
    let dir = fresh_dir("auto_look_bake");
    let map = dir.join("face.png");
    let model = assets.join("vrm0/Godette_vrm_v4.vrm");
    let (out, _) = run_ok(
        &[
            "bake",
            "face",
            model.to_str().unwrap(),
            "-o",
            map.to_str().unwrap(),
            "--size",
            "128",
        ],
        &dir,
    );
    assert!(out.contains("overlapping"), "{out}");
    let image = image::open(&map).unwrap();
    assert_eq!((image.width(), image.height()), (128, 128));
    assert!(matches!(image, image::DynamicImage::ImageLuma16(_)));

    let cube = assets.join("mtoon-cube/cube.gltf");
    let out = sumi_with(
        &[
            "bake",
            "face",
            cube.to_str().unwrap(),
            "-o",
            map.to_str().unwrap(),
        ],
        &[],
    );
    assert!(!out.status.success());
    let err = text(&out.stderr);
    assert!(
        err.contains("cube.gltf: no face shadow map: the model is not a VRM avatar"),
        "{err}"
    );
    let out = sumi_with(
        &[
            "bake",
            "face",
            model.to_str().unwrap(),
            "-o",
            map.to_str().unwrap(),
            "--material",
            "Nope",
        ],
        &[],
    );
    assert!(
        text(&out.stderr).contains("--material \"Nope\""),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn a_damaged_or_unwritable_cache_does_not_stop_the_render() {
    let Some(assets) = assets() else { return };
    let dir = fresh_dir("auto_look_cache");
    let cache = dir.join("cache");
    let model = assets.join("vrm0/Godette_vrm_v4.vrm");
    let render = |cache: &Path, out: &str| {
        let out = dir.join(out);
        let (_, err) = run_ok(
            &[
                "render",
                model.to_str().unwrap(),
                "--look",
                "auto",
                "--size",
                "48x48",
                "-o",
                out.to_str().unwrap(),
            ],
            cache,
        );
        (std::fs::read(out).unwrap(), err)
    };
    let (first, _) = render(&cache, "first.exr");
    // Damage the entry: its face map goes missing.
    let entry = std::fs::read_dir(cache.join("auto-look"))
        .unwrap()
        .next()
        .unwrap()
        .unwrap()
        .path();
    std::fs::remove_file(entry.join("face_map.0_Face.png")).unwrap();
    let (again, err) = render(&cache, "again.exr");
    assert!(err.contains("remaking it"), "{err}");
    assert_eq!(first, again, "the remade entry gives the same image");
    assert!(
        entry.join("face_map.0_Face.png").is_file(),
        "the entry is whole again"
    );
    // A cache folder that cannot be made (a file is in the way).
    let blocked = dir.join("blocked");
    std::fs::write(&blocked, b"a file").unwrap();
    let (uncached, err) = render(&blocked, "uncached.exr");
    assert!(
        err.contains("cache:") && err.contains("without caching"),
        "{err}"
    );
    assert_eq!(first, uncached);
}
