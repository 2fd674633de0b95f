//! Camera, light, inspect and look-file numbers are checked for range and finiteness: each
//! bad value is refused in one line naming the option (or key), the value and the range,
//! before any rendering, and no output file is written.

mod common;

use common::cli::sumi;
use std::path::PathBuf;

struct Scratch(PathBuf);

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn scratch(name: &str) -> Scratch {
    let dir = std::env::temp_dir().join(format!("sumi-values-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let quads = [("Face", [0.0, 0.0, 0.0], 1.0, 1.0)];
    std::fs::write(dir.join("quad.glb"), common::glb::quads_glb(&quads)).unwrap();
    Scratch(dir)
}

/// Runs `sumi` and checks it fails in one line that contains every needle, leaving no `out`.
fn refused(args: &[&str], out: &std::path::Path, needles: &[&str]) {
    let result = sumi(args);
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert!(!result.status.success(), "{args:?} must fail");
    let text: Vec<&str> = stderr.lines().filter(|l| !l.trim().is_empty()).collect();
    assert!(
        text.iter().any(|l| needles.iter().all(|n| l.contains(n))),
        "{args:?}: a line naming {needles:?} in:\n{stderr}"
    );
    assert!(!out.exists(), "{args:?} left {}", out.display());
}

#[test]
fn camera_and_light_values_out_of_range_are_refused() {
    let s = scratch("camera");
    let model = s.0.join("quad.glb");
    let out = s.0.join("out.png");
    let (model, out_s) = (model.to_string_lossy(), out.to_string_lossy());
    let cases: [(&[&str], &[&str]); 10] = [
        (&["--fov", "0"], &["--fov", "0", "1..=170"]),
        (&["--fov", "190"], &["--fov", "190", "1..=170"]),
        (&["--yaw", "inf"], &["--yaw", "inf", "-3600..=3600"]),
        (&["--yaw", "nan"], &["--yaw", "nan"]),
        (&["--pitch", "95"], &["--pitch", "95", "-89..=89"]),
        (
            &["--distance", "0"],
            &["--distance", "0", "0.001..=1000000"],
        ),
        (&["--ambient", "-1"], &["--ambient", "-1", "0..=1000"]),
        (&["--ambient", "nan"], &["--ambient", "nan"]),
        (&["--ambient-ground", "1e40"], &["--ambient-ground", "1e40"]),
        (&["--light-yaw", "1e9"], &["--light-yaw", "1e9"]),
    ];
    for (extra, needles) in cases {
        let mut args = vec!["render", &*model, "-o", &*out_s, "--size", "32x32"];
        args.extend_from_slice(extra);
        refused(&args, &out, needles);
    }
    // The same parsers serve `inspect`, which also refuses a pixel outside the image.
    let inspect = ["inspect", &*model, "--size", "32x32", "--pixel", "32,4"];
    refused(&inspect, &out, &["--pixel 32,4", "32x32"]);
    let inspect = [
        "inspect", &*model, "--size", "32x32", "--pixel", "4,4", "--fov", "0",
    ];
    refused(&inspect, &out, &["--fov", "1..=170"]);
}

#[test]
fn look_file_numbers_out_of_range_are_refused() {
    let s = scratch("look");
    let model = s.0.join("quad.glb");
    let out = s.0.join("out.png");
    let look = s.0.join("bad.look.toml");
    let cases = [
        ("shininess = nan", "shininess is NaN"),
        ("outline_width = -1.0", "outline_width is -1"),
        ("shadow_mask_alpha = 2.0", "shadow_mask_alpha is 2"),
        ("rim_color = [0.5, inf, 0.5]", "rim_color[1] is inf"),
        ("highlight_edges = [0.2, 7.0]", "highlight_edges[1] is 7"),
    ];
    for (line, needle) in cases {
        let text = format!("[[materials]]\nmatch = \"Face*\"\nmodel = \"face\"\n{line}\n");
        std::fs::write(&look, text).unwrap();
        let args = [
            "render",
            &*model.to_string_lossy(),
            "--look",
            &*look.to_string_lossy(),
            "-o",
            &*out.to_string_lossy(),
            "--size",
            "32x32",
        ];
        refused(&args, &out, &["bad.look.toml", needle]);
    }
}

#[test]
fn bench_counts_out_of_range_are_refused() {
    let s = scratch("bench");
    let none = s.0.join("nothing");
    let cases: [(&[&str], &[&str]); 5] = [
        (&["--frames", "0"], &["--frames", "1..=100000"]),
        (&["--warmup", "-1"], &["--warmup"]),
        (&["--lights", "0"], &["--lights", "1..=64"]),
        (&["--lights", "65"], &["--lights", "1..=64"]),
        (&["--soak", "0"], &["--soak", "1..=1000000"]),
    ];
    for (extra, needles) in cases {
        let mut args = vec!["bench"];
        args.extend_from_slice(extra);
        refused(&args, &none, needles);
    }
}
