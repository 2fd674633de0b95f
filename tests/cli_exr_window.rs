//! The EXR files of `sumi render` by default: RLE compressed, with the data window cropped
//! to the covered pixels. Read back with the exr crate, they hold the very bits of an
//! uncompressed whole-frame file of the same frame, each pixel in its place, and the frame
//! outside the window is transparent black.

mod common;

use common::cli::sumi;
use exr::prelude::{read_all_flat_layers_from_file, FlatImage, Vec2};
use std::path::PathBuf;

/// A face quad in the middle and a small prop off to one side, on a transparent background.
const QUADS: [(&str, [f32; 3], f32, f32); 2] = [
    ("Face", [0.0, 0.0, 0.0], 1.0, 1.0),
    ("Prop", [0.9, -0.4, 0.0], 0.2, 0.2),
];

const SIZE: (usize, usize) = (96, 64);

/// Renders the quads to `name` in a fresh folder with `extra` arguments; reads the file.
fn render(dir: &std::path::Path, name: &str, extra: &[&str]) -> FlatImage {
    let model = dir.join("quads.glb");
    let out = dir.join(name);
    let mut args = vec![
        "render",
        model.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--size",
        "96x64",
        "--fov",
        "60",
    ];
    args.extend_from_slice(extra);
    let run = sumi(&args);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    read_all_flat_layers_from_file(&out).unwrap()
}

/// Channel `name` of the first layer, as bits, indexed by the layer's own pixels.
fn bits(image: &FlatImage, name: &str) -> Vec<u32> {
    let layer = &image.layer_data[0];
    let channel = layer
        .channel_data
        .list
        .iter()
        .find(|c| c.name.to_string() == name)
        .unwrap_or_else(|| panic!("no channel {name}"));
    (0..layer.size.area())
        .map(|i| {
            channel
                .sample_data
                .value_by_flat_index(i)
                .to_f32()
                .to_bits()
        })
        .collect()
}

#[test]
fn the_default_exr_is_lossless_and_its_cropped_window_places_every_pixel() {
    let dir: PathBuf = std::env::temp_dir().join(format!("sumi-exr-window-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("quads.glb"), common::glb::quads_glb(&QUADS)).unwrap();
    let cropped = render(&dir, "default.exr", &[]);
    let full = render(
        &dir,
        "full.exr",
        &["--compression", "none", "--data-window", "full"],
    );
    assert_eq!(
        cropped.attributes.display_window.size,
        Vec2(SIZE.0, SIZE.1),
        "the display window is the frame"
    );
    assert_eq!(full.layer_data[0].size, Vec2(SIZE.0, SIZE.1));
    let layer = &cropped.layer_data[0];
    assert_eq!(
        format!("{:?}", layer.encoding.compression),
        "RLE",
        "RLE by default"
    );
    let (origin, size) = (layer.attributes.layer_position, layer.size);
    assert!(
        size.area() < SIZE.0 * SIZE.1 / 2 && size.area() > 0,
        "cropped to the quads: {size:?} at {origin:?}"
    );
    let (x0, y0) = (origin.x() as usize, origin.y() as usize);
    let mut covered = 0;
    for name in ["R", "G", "B", "A"] {
        let (inside, whole) = (bits(&cropped, name), bits(&full, name));
        for y in 0..SIZE.1 {
            for x in 0..SIZE.0 {
                let expected = whole[y * SIZE.0 + x];
                let within = (x0..x0 + size.x()).contains(&x) && (y0..y0 + size.y()).contains(&y);
                if within {
                    let got = inside[(y - y0) * size.x() + x - x0];
                    assert_eq!(got, expected, "{name} at {x},{y}: the same bits");
                    covered += usize::from(name == "A" && got != 0);
                } else {
                    assert_eq!(expected, 0, "{name} at {x},{y}: 0 outside the window");
                }
            }
        }
    }
    assert!(covered > 0, "the quads are in the window");
    let _ = std::fs::remove_dir_all(&dir);
}
