//! The ramp baker: semantics of stops and feathers, the atlas files, and the errors.

mod common;

use std::collections::BTreeSet;

use sumi_bake::ramp::{
    bake_ramp_file, bake_ramps, evaluate, linear_to_srgb, sidecar_path, srgb_to_linear, RampRows,
    RampSpec,
};
use sumi_bake::BakeError;

const EXAMPLE: &str = r##"
width = 256
[[rows]]
name = "skin"
feather = 0.02
stops = [ { pos = 0.0, color = "#c48a8a" }, { pos = 0.5, color = "#ffe5d8" } ]

[[rows]]
name = "hair"
stops = [
  { pos = 0.0, color = [0.1, 0.05, 0.2] },
  { pos = 0.3, color = "#8040C0" },
  { pos = 0.7, color = [1, 1, 1], feather = 0.1 },
]
"##;

fn row_texels(atlas: &sumi_bake::ramp::RampAtlas, row: usize) -> Vec<[u8; 4]> {
    (0..atlas.width)
        .map(|x| atlas.texel(row, x).expect("inside"))
        .collect()
}

#[test]
fn example_parses_with_defaults() {
    let spec = RampSpec::from_toml_str(EXAMPLE).expect("parse");
    assert_eq!(spec.width, 256);
    assert_eq!(spec.row_height, 4);
    assert_eq!(spec.rows.len(), 2);
    assert_eq!(spec.row_index("hair"), Some(1));
    let hair = &spec.rows[1];
    assert_eq!(
        hair.stops[1].color.0,
        [128.0 / 255.0, 64.0 / 255.0, 192.0 / 255.0]
    );
    assert_eq!(hair.stops[2].feather_in(hair), 0.1);
    assert_eq!(hair.stops[1].feather_in(hair), 0.0);
    assert_eq!(spec.rows[0].stops[1].feather_in(&spec.rows[0]), 0.02);

    let atlas = bake_ramps(&spec).expect("bake");
    assert_eq!(atlas.names, ["skin", "hair"]);
    assert_eq!((atlas.width, atlas.height()), (256, 8));
    assert_eq!(atlas.rgba8.len(), 256 * 8 * 4);
    assert_eq!(atlas.row_v(1), 0.75);
    // Every line of a row's band is the same, alpha is opaque.
    let w = 256 * 4;
    for row in 0..2 {
        let band = &atlas.rgba8[row * 4 * w..(row + 1) * 4 * w];
        for line in band.chunks_exact(w) {
            assert_eq!(line, &band[..w]);
        }
        assert!(band.chunks_exact(4).all(|t| t[3] == 255));
    }
}

#[test]
fn hard_steps_give_one_colour_per_stop_at_the_stated_positions() {
    let spec = RampSpec::from_toml_str(
        r##"
        width = 100
        row_height = 1
        [[rows]]
        name = "steps"
        stops = [
          { pos = 0.0, color = "#202020" },
          { pos = 0.25, color = "#606060" },
          { pos = 0.5, color = "#a0a0a0" },
          { pos = 0.8, color = "#f0f0f0" },
        ]
        "##,
    )
    .expect("parse");
    let atlas = bake_ramps(&spec).expect("bake");
    let texels = row_texels(&atlas, 0);
    let distinct: BTreeSet<[u8; 4]> = texels.iter().copied().collect();
    assert_eq!(distinct.len(), 4);
    for (x, t) in texels.iter().enumerate() {
        let centre = (x as f32 + 0.5) / 100.0;
        let want = match centre {
            c if c >= 0.8 => 0xf0,
            c if c >= 0.5 => 0xa0,
            c if c >= 0.25 => 0x60,
            _ => 0x20,
        };
        // The hex colours survive decode + encode exactly.
        assert_eq!(*t, [want, want, want, 255], "texel {x}");
    }
    // At the stop itself the new colour already applies.
    let row = &spec.rows[0];
    assert_eq!(evaluate(row, 0.25), evaluate(row, 0.3));
    assert_ne!(evaluate(row, 0.2499), evaluate(row, 0.25));
}

#[test]
fn feather_is_a_monotone_transition_of_the_stated_width() {
    let spec = RampSpec::from_toml_str(
        r##"
        width = 1000
        [[rows]]
        name = "soft"
        feather = 0.2
        stops = [ { pos = 0.0, color = "#000000" }, { pos = 0.5, color = "#ffffff" } ]
        "##,
    )
    .expect("parse");
    let row = &spec.rows[0];
    // In linear light, exactly black before 0.4 and white after 0.6.
    for i in 0..=1000 {
        let x = i as f32 / 1000.0;
        let c = evaluate(row, x);
        if x <= 0.4 - 1e-4 {
            assert_eq!(c, [0.0; 3], "x {x}");
        } else if x >= 0.6 + 1e-4 {
            assert_eq!(c, [1.0; 3], "x {x}");
        } else if x > 0.4 + 1e-4 && x < 0.6 - 1e-4 {
            assert!(c[0] > 0.0 && c[0] < 1.0, "x {x}: {c:?}");
        }
    }
    // Monotone (non-decreasing) in the atlas and confined to the 200 texels of the band;
    // 8-bit quantisation rounds the last few texels (linear > ~0.996) to white.
    let atlas = bake_ramps(&spec).expect("bake");
    let values: Vec<u8> = row_texels(&atlas, 0).iter().map(|t| t[0]).collect();
    assert!(values.windows(2).all(|w| w[0] <= w[1]));
    let first = values.iter().position(|&v| v != 0).expect("some light");
    let last = values.iter().rposition(|&v| v != 255).expect("some dark");
    assert!(
        (400..=402).contains(&first) && (585..=599).contains(&last),
        "{first}..{last}"
    );
    let grey = values.iter().filter(|&&v| v != 0 && v != 255).count();
    assert_eq!(grey, last - first + 1);
}

#[test]
fn blending_happens_in_linear_light() {
    let spec = RampSpec::from_toml_str(
        r##"
        width = 2
        [[rows]]
        name = "bw"
        feather = 1.0
        stops = [ { pos = 0.0, color = "#000000" }, { pos = 0.5, color = "#ffffff" } ]
        "##,
    )
    .expect("parse");
    let mid = evaluate(&spec.rows[0], 0.5);
    assert_eq!(mid, [0.5; 3]);
    let encoded = linear_to_srgb(mid[0]);
    assert!((encoded - 0.7354).abs() < 1e-3, "{encoded}");
    assert!((srgb_to_linear(encoded) - 0.5).abs() < 1e-6);
    // One texel, centred on 0.5: sRGB 188, where blending the encoded values would give 128.
    let atlas = bake_ramps(&RampSpec {
        width: 1,
        ..spec.clone()
    })
    .expect("bake");
    assert_eq!(atlas.texel(0, 0), Some([188, 188, 188, 255]));
}

#[test]
fn overlapping_and_per_stop_feathers() {
    let spec = RampSpec::from_toml_str(
        r##"
        [[rows]]
        name = "mix"
        feather = 0.1
        stops = [
          { pos = 0.0, color = [0, 0, 0] },
          { pos = 0.3, color = [1, 0, 0], feather = 0.0 },
          { pos = 0.6, color = [0, 0, 1] },
        ]
        "##,
    )
    .expect("parse");
    let row = &spec.rows[0];
    // Stop 1 overrides the row feather with a hard step, stop 2 uses the row's.
    assert_eq!(evaluate(row, 0.2999), [0.0; 3]);
    assert_eq!(evaluate(row, 0.3), [1.0, 0.0, 0.0]);
    assert_eq!(evaluate(row, 0.55), [1.0, 0.0, 0.0]);
    let m = evaluate(row, 0.6);
    assert!((m[0] - 0.5).abs() < 1e-6 && m[1] == 0.0 && (m[2] - 0.5).abs() < 1e-6);
    assert_eq!(evaluate(row, 0.65), [0.0, 0.0, 1.0]);
}

#[test]
fn writes_the_atlas_and_its_sidecar_atomically() {
    let dir = common::temp_dir("ramp-files");
    let spec_path = dir.join("ramps.toml");
    std::fs::write(&spec_path, EXAMPLE).expect("write spec");
    let png = dir.join("ramps.png");
    let atlas = bake_ramp_file(&spec_path, &png).expect("bake");

    let image = image::open(&png).expect("read back").into_rgba8();
    assert_eq!(image.dimensions(), (256, 8));
    assert_eq!(image.as_raw(), &atlas.rgba8);

    assert_eq!(sidecar_path(&png), dir.join("ramps.rows.toml"));
    let rows = RampRows::from_file(sidecar_path(&png)).expect("sidecar");
    assert_eq!(rows.rows, ["skin", "hair"]);
    assert_eq!((rows.width, rows.row_height), (256, 4));
    assert_eq!(rows.row_index("hair"), Some(1));
    assert_eq!(rows.row_index("eyes"), None);
    let text = std::fs::read_to_string(sidecar_path(&png)).expect("read");
    assert!(text.contains(r#"rows = ["skin", "hair"]"#), "{text}");

    assert_eq!(
        common::file_names(&dir),
        ["ramps.png", "ramps.rows.toml", "ramps.toml"]
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Parses `text` from a file and returns the error message, which must name the file.
fn error_of(name: &str, text: &str) -> String {
    let dir = common::temp_dir(&format!("ramp-err-{name}"));
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).expect("write");
    let err = RampSpec::from_file(&path).expect_err("should fail");
    let message = err.to_string();
    assert!(message.contains(&format!("{name}.toml")), "{message}");
    let _ = std::fs::remove_dir_all(&dir);
    message
}

const ROW: &str = "[[rows]]\nname = \"a\"\n";

#[test]
fn errors_name_the_file_and_the_problem() {
    let unknown_top = error_of(
        "unknown-top",
        &format!("widht = 3\n{ROW}stops = [{{ pos = 0.0, color = \"#000000\" }}]"),
    );
    assert!(unknown_top.contains("widht"), "{unknown_top}");
    let unknown_row = error_of(
        "unknown-row",
        &format!("{ROW}feathr = 0.1\nstops = [{{ pos = 0.0, color = \"#000000\" }}]"),
    );
    assert!(unknown_row.contains("feathr"), "{unknown_row}");
    let unknown_stop = error_of(
        "unknown-stop",
        &format!("{ROW}stops = [{{ pos = 0.0, colour = \"#000000\" }}]"),
    );
    assert!(unknown_stop.contains("colour"), "{unknown_stop}");

    let order = error_of(
        "order",
        &format!("{ROW}stops = [{{ pos = 0.0, color = \"#000000\" }}, {{ pos = 0.6, color = \"#ffffff\" }}, {{ pos = 0.4, color = \"#ffffff\" }}]"),
    );
    assert!(
        order.contains("stop 2") && order.contains("increasing"),
        "{order}"
    );
    let equal = error_of(
        "equal",
        &format!("{ROW}stops = [{{ pos = 0.5, color = \"#000000\" }}, {{ pos = 0.5, color = \"#ffffff\" }}]"),
    );
    assert!(equal.contains("stop 1"), "{equal}");
    let outside = error_of(
        "outside",
        &format!("{ROW}stops = [{{ pos = 1.5, color = \"#000000\" }}]"),
    );
    assert!(outside.contains("outside 0..1"), "{outside}");

    let hex = error_of(
        "hex",
        &format!("{ROW}stops = [{{ pos = 0.0, color = \"#12345g\" }}]"),
    );
    assert!(hex.contains("#12345g"), "{hex}");
    let short = error_of(
        "short",
        &format!("{ROW}stops = [{{ pos = 0.0, color = \"fff\" }}]"),
    );
    assert!(short.contains("\"fff\""), "{short}");
    let channels = error_of(
        "channels",
        &format!("{ROW}stops = [{{ pos = 0.0, color = [0.5, 2.0, 0.0] }}]"),
    );
    assert!(channels.contains("bad colour"), "{channels}");
    let two = error_of(
        "two",
        &format!("{ROW}stops = [{{ pos = 0.0, color = [0.5, 0.5] }}]"),
    );
    assert!(two.contains("bad colour"), "{two}");

    let no_rows = error_of("no-rows", "width = 8\nrows = []\n");
    assert!(no_rows.contains("no rows"), "{no_rows}");
    let missing = error_of("missing", "width = 8\n");
    assert!(missing.contains("rows"), "{missing}");
    let no_stops = error_of("no-stops", &format!("{ROW}stops = []"));
    assert!(no_stops.contains("no stops"), "{no_stops}");
    let dup = error_of(
        "dup",
        &format!("{ROW}stops = [{{ pos = 0.0, color = \"#000000\" }}]\n{ROW}stops = [{{ pos = 0.0, color = \"#000000\" }}]"),
    );
    assert!(dup.contains("duplicate") && dup.contains("\"a\""), "{dup}");
    let feather = error_of(
        "feather",
        &format!("{ROW}feather = -0.1\nstops = [{{ pos = 0.0, color = \"#000000\" }}]"),
    );
    assert!(feather.contains("feather"), "{feather}");
    let width = error_of(
        "width",
        &format!("width = 0\n{ROW}stops = [{{ pos = 0.0, color = \"#000000\" }}]"),
    );
    assert!(width.contains("width 0"), "{width}");
    let syntax = error_of("syntax", "[[rows]\n");
    assert!(syntax.contains("line 1"), "{syntax}");

    let missing_file = RampSpec::from_file("/nonexistent/ramps.toml").expect_err("missing");
    assert!(missing_file.to_string().contains("/nonexistent/ramps.toml"));
    // Specs built in code are validated by the baker too.
    assert!(matches!(
        bake_ramps(&RampSpec::default()),
        Err(BakeError::RampInvalid { .. })
    ));
}
