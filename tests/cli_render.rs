//! End-to-end tests of `sumi render`, `sumi inspect` and `sumi info` on a scene written by
//! the test (quads with a look file): EXR layers and channel names read back with the exr
//! crate and `exrheader`, frame ranges, turntables, PNG output, and the error cases.

mod common;

use common::cli::sumi;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const QUADS: [(&str, [f32; 3], f32, f32); 3] = [
    ("Face", [0.0, 0.0, 0.0], 1.0, 1.0),
    ("Hair", [0.0, 0.9, 0.2], 1.1, 0.3),
    ("Prop", [1.6, -0.8, 0.0], 0.3, 0.3),
];

const LOOK: &str = r#"
[[materials]]
match = "Face*"
model = "face"

[[materials]]
match = "Hair*"
model = "hair"
"#;

struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Scratch {
        let dir = std::env::temp_dir().join(format!("sumi-render-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("quads.glb"), common::glb::quads_glb(&QUADS)).unwrap();
        std::fs::write(dir.join("quads.look.toml"), LOOK).unwrap();
        Scratch(dir)
    }
    fn path(&self, name: &str) -> String {
        self.0.join(name).to_string_lossy().into_owned()
    }
    fn files(&self) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(&self.0)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| !n.starts_with("quads."))
            .collect();
        v.sort();
        v
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn ok(out: &Output) -> String {
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "sumi failed: {stderr}");
    assert!(
        !stderr.contains("Validation"),
        "validation messages: {stderr}"
    );
    stderr
}

fn read_exr(path: &Path) -> exr::prelude::FlatImage {
    exr::prelude::read_all_flat_layers_from_file(path).unwrap()
}

fn channel<'a>(image: &'a exr::prelude::FlatImage, name: &str) -> &'a exr::prelude::FlatSamples {
    let layer = &image.layer_data[0];
    &layer
        .channel_data
        .list
        .iter()
        .find(|c| c.name.to_string() == name)
        .unwrap_or_else(|| panic!("no channel {name}"))
        .sample_data
}

#[test]
fn render_writes_a_multilayer_exr_that_the_exr_crate_and_exrheader_read() {
    let s = Scratch::new("exr");
    let (model, look, out) = (
        s.path("quads.glb"),
        s.path("quads.look.toml"),
        s.path("frame.exr"),
    );
    ok(&sumi(&[
        "render",
        &model,
        "--look",
        &look,
        "-o",
        &out,
        "--size",
        "96x64",
        "--all-aovs",
        "--preview",
    ]));
    assert_eq!(
        s.files(),
        ["frame.exr", "frame.png"],
        "no temporary file left behind"
    );
    let image = read_exr(Path::new(&out));
    let names: Vec<String> = image.layer_data[0]
        .channel_data
        .list
        .iter()
        .map(|c| c.name.to_string())
        .collect();
    for expected in [
        "R",
        "G",
        "B",
        "A",
        "Z",
        "albedo.R",
        "albedo.G",
        "albedo.B",
        "N.X",
        "N.Y",
        "N.Z",
        "shading.model",
        "shading.flags",
        "lines.outline",
        "lines.lines",
        "lines.hair",
        "material.index",
        "ao.Y",
        "emission.R",
        "emission.G",
        "emission.B",
    ] {
        assert!(
            names.iter().any(|n| n == expected),
            "channel {expected} in {names:?}"
        );
    }
    let at = |name: &str, x: usize, y: usize| {
        channel(&image, name)
            .value_by_flat_index(y * 96 + x)
            .to_f32()
    };
    // Centre: the face quad, lit, facing the camera; corner: background.
    assert_eq!(at("A", 48, 40), 1.0);
    assert_eq!(at("A", 1, 1), 0.0);
    assert!(at("R", 48, 40) > 0.05, "the face is lit");
    assert!((at("N.Z", 48, 40) - 1.0).abs() < 0.01);
    assert_eq!(
        at("shading.model", 48, 40),
        3.0,
        "toon face from the look file"
    );
    assert!(at("Z", 48, 40).is_finite() && at("Z", 48, 40) > 0.0);
    assert!(at("Z", 1, 1).is_infinite(), "background depth is infinite");
    assert_eq!(at("material.index", 1, 1), -1.0);
    assert_eq!(at("emission.R", 48, 40), 0.0, "the quads do not emit");
    let header = Command::new("exrheader")
        .arg(&out)
        .output()
        .expect("exrheader is installed by tools/setup.sh");
    assert!(header.status.success());
    let text = String::from_utf8_lossy(&header.stdout);
    for needle in [
        "albedo.R",
        "N.X",
        "worldToCamera",
        "worldToNDC",
        "comments",
        "run-length",
    ] {
        assert!(text.contains(needle), "exrheader shows {needle}:\n{text}");
    }
}

#[test]
fn a_frame_range_writes_one_file_per_frame_and_a_turntable_turns() {
    let s = Scratch::new("range");
    let model = s.path("quads.glb");
    ok(&sumi(&[
        "render",
        &model,
        "-o",
        &s.path("f_##.exr"),
        "--size",
        "48x32",
        "--frames",
        "1..3",
    ]));
    assert_eq!(s.files(), ["f_01.exr", "f_02.exr", "f_03.exr"]);
    ok(&sumi(&[
        "render",
        &model,
        "-o",
        &s.path("t_#.png"),
        "--size",
        "48x32",
        "--turntable",
        "4",
        "--frames",
        "0..1",
    ]));
    let a = image::open(s.0.join("t_0.png")).unwrap().to_rgba8();
    let b = image::open(s.0.join("t_1.png")).unwrap().to_rgba8();
    assert_eq!(a.dimensions(), (48, 32));
    assert_ne!(a.as_raw(), b.as_raw(), "a quarter turn changes the view");
}

#[test]
fn inspect_prints_the_pixel_and_info_the_materials() {
    let s = Scratch::new("inspect");
    let (model, look) = (s.path("quads.glb"), s.path("quads.look.toml"));
    let out = sumi(&[
        "inspect", &model, "--look", &look, "--size", "96x64", "--pixel", "48,40",
    ]);
    ok(&out);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("Face_mat") && text.contains("ToonFace"),
        "{text}"
    );
    assert!(text.contains("lit value"), "{text}");
    let out = sumi(&["info", &model, "--look", &look]);
    ok(&out);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("Hair_mat") && text.contains("ToonHair"),
        "{text}"
    );
    assert!(
        text.contains("Prop_mat") && text.contains("DefaultLit"),
        "{text}"
    );
}

#[test]
fn errors_are_one_line_with_the_right_exit_code_and_leave_nothing_behind() {
    let s = Scratch::new("errors");
    let model = s.path("quads.glb");
    // Bad arguments: exit code 2.
    for args in [
        vec!["render", model.as_str()],
        vec!["render", model.as_str(), "-o", "x.exr", "--size", "0x5"],
        vec!["render", model.as_str(), "-o", "x.exr", "--frames", "3..1"],
        vec!["render", model.as_str(), "-o", "x.exr", "--aov", "nonsense"],
    ] {
        let out = sumi(&args);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let fails = |args: &[&str], needle: &str| {
        let out = sumi(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {stderr}");
        assert_eq!(stderr.trim().lines().count(), 1, "one line: {stderr}");
        assert!(
            stderr.contains(needle),
            "{args:?}: {stderr:?} names {needle:?}"
        );
    };
    let missing = s.path("missing.glb");
    fails(&["render", &missing, "-o", &s.path("a.exr")], "missing.glb");
    let broken = s.path("broken.glb");
    std::fs::write(&broken, b"glTF\x02\0\0\0garbage").unwrap();
    fails(&["render", &broken, "-o", &s.path("b.exr")], "broken.glb");
    std::fs::remove_file(&broken).unwrap();
    let file_as_folder = s.path("plain.txt");
    std::fs::write(&file_as_folder, "x").unwrap();
    fails(
        &["render", &model, "-o", &format!("{file_as_folder}/c.exr")],
        "plain.txt",
    );
    std::fs::remove_file(&file_as_folder).unwrap();
    fails(
        &[
            "render",
            &model,
            "-o",
            &s.path("no_pattern.exr"),
            "--frames",
            "1..2",
        ],
        "#",
    );
    fails(&["render", &model, "-o", &s.path("d.tiff")], ".exr or .png");
    assert!(s.files().is_empty(), "nothing left behind: {:?}", s.files());
}

#[test]
fn the_same_render_writes_the_same_bytes_every_time() {
    // The MToon cube has textures with mips and every pass of the frame: any race between
    // upload, pipeline creation and rendering shows up as differing files.
    let Some(assets) = common::gbuffer::shared_assets() else {
        return;
    };
    let model = assets.join("mtoon-cube/cube.gltf");
    let dir = common::cli::fresh_dir("same-bytes");
    let files: Vec<Vec<u8>> = (0..3)
        .map(|i| {
            let out = dir.join(format!("cube{i}.exr"));
            common::cli::sumi_ok(&[
                "render",
                model.to_str().unwrap(),
                "-o",
                out.to_str().unwrap(),
                "--size",
                "96x96",
                "--aov",
                "normal",
            ]);
            std::fs::read(&out).unwrap()
        })
        .collect();
    assert!(files.windows(2).all(|w| w[0] == w[1]), "the renders differ");
    let _ = std::fs::remove_dir_all(&dir);
}
