//! The hair-band baker on a hemispherical hair cap, whose polar angles are known.

mod common;

use common::mesh::{texel_uv, Patch};
use sumi_bake::hair_band::{bake_hair_band, HairBand, HairBandOptions, HeadProxy, HeadSpaceMesh};

const RADIUS: f64 = 0.1;
const SIZE: u32 = 128;

/// The upper hemisphere of a sphere at the origin, its uvs the orthographic top view
/// `u = 0.5 + x / 2r`, `v = 0.5 + z / 2r` (a disc, the crown at its centre).
fn hair_cap() -> HeadSpaceMesh {
    Patch {
        pole: [0.0, 1.0, 0.0],
        east: [1.0, 0.0, 0.0],
        north: [0.0, 0.0, 1.0],
        radius: RADIUS,
        max_polar_deg: 90.0,
        rings: 32,
        segments: 64,
    }
    .mesh(|p| [0.5 + p[0] / (2.0 * RADIUS), 0.5 + p[2] / (2.0 * RADIUS)])
}

fn proxy() -> HeadProxy {
    HeadProxy {
        centre: [0.0; 3],
        radii: [RADIUS as f32; 3],
    }
}

fn options() -> HairBandOptions {
    HairBandOptions {
        size: SIZE,
        ..Default::default()
    }
}

/// The polar angle (degrees from up) of the sphere point seen at texel `(x, y)`; `None`
/// outside the disc.
fn polar_deg(x: u32, y: u32) -> Option<f64> {
    let (u, v) = texel_uv(x, y, SIZE);
    let rho = 2.0 * (u - 0.5).hypot(v - 0.5);
    (rho <= 1.0).then(|| rho.asin().to_degrees())
}

fn value(band: &HairBand, x: u32, y: u32) -> f32 {
    band.values[(y * band.width + x) as usize]
}

#[test]
fn the_band_lies_at_its_polar_angle() {
    let opts = options();
    let band = bake_hair_band(&hair_cap(), &proxy(), &opts).expect("bake");
    assert_eq!((band.width, band.height), (SIZE, SIZE));
    assert_eq!(band.values.len(), (SIZE * SIZE) as usize);
    let disc = std::f64::consts::PI * (0.5 * f64::from(SIZE)).powi(2);
    let covered = band.covered_texels as f64;
    assert!((covered / disc - 1.0).abs() < 0.03, "{covered} of {disc}");

    let (mut on_band, mut checked) = (0, 0);
    for y in 0..SIZE {
        for x in 0..SIZE {
            let Some(theta) = polar_deg(x, y) else {
                continue;
            };
            let got = value(&band, x, y);
            if theta < 75.0 {
                let want = opts.value_at(theta as f32);
                assert!(
                    (got - want).abs() < 0.05,
                    "texel {x},{y} at {theta:.2}°: got {got}, want {want}"
                );
                checked += 1;
            }
            if (theta - 38.0).abs() < 8.0 {
                assert!(got > 0.99, "on the band at {theta:.2}°: {got}");
                on_band += 1;
            }
            if theta < 20.0 || (theta > 55.0 && theta < 88.0) {
                assert_eq!(got, 0.0, "off the band at {theta:.2}°");
            }
        }
    }
    assert!(on_band > 1000 && checked > 8000, "{on_band} {checked}");
    // The crown and the equator along +x are dark.
    assert_eq!(value(&band, SIZE / 2, SIZE / 2), 0.0);
    assert_eq!(value(&band, SIZE - 2, SIZE / 2), 0.0);
}

#[test]
fn the_profile_is_a_feathered_band() {
    let opts = HairBandOptions::default();
    assert_eq!(opts.value_at(38.0), 1.0);
    assert_eq!(opts.value_at(29.0), 1.0);
    assert_eq!(opts.value_at(47.0), 1.0);
    assert!((opts.value_at(49.0) - 0.5).abs() < 1e-6);
    assert!((opts.value_at(27.0) - 0.5).abs() < 1e-6);
    assert_eq!(opts.value_at(51.0), 0.0);
    assert_eq!(opts.value_at(0.0), 0.0);
    assert_eq!(opts.value_at(90.0), 0.0);
    let hard = HairBandOptions {
        feather_deg: 0.0,
        ..opts
    };
    assert_eq!(hard.value_at(47.0), 1.0);
    assert_eq!(hard.value_at(47.01), 0.0);
}

#[test]
fn the_gutter_copies_the_nearest_hair_texel() {
    // A band round the equator: the rim of the disc is bright, and so must be the corners
    // of the image, which no triangle covers.
    let opts = HairBandOptions {
        size: SIZE,
        band_centre_deg: 85.0,
        band_half_width_deg: 15.0,
        feather_deg: 2.0,
    };
    let band = bake_hair_band(&hair_cap(), &proxy(), &opts).expect("bake");
    let mut gutter = 0;
    for y in 0..SIZE {
        for x in 0..SIZE {
            if polar_deg(x, y).is_none() {
                assert_eq!(value(&band, x, y), 1.0, "gutter texel {x},{y}");
                gutter += 1;
            }
        }
    }
    assert!(gutter > 3000, "{gutter}");
    assert_eq!(value(&band, 0, 0), 1.0);
    assert_eq!(value(&band, SIZE / 2, SIZE / 2), 0.0);
}

#[test]
fn png_bytes_decode_to_the_image_and_are_the_written_file() {
    let band = bake_hair_band(&hair_cap(), &proxy(), &options()).expect("bake");
    let image = band.to_image8();
    assert_eq!(image.get_pixel(SIZE / 2, SIZE / 2).0, [0]);
    let bytes = band.to_png_bytes().expect("encode");
    let decoded = image::load_from_memory(&bytes).expect("decode");
    assert_eq!(decoded.color(), image::ColorType::L8);
    assert_eq!(decoded.into_luma8(), image);
    let dir = common::temp_dir("hair-band-png");
    let path = dir.join("band.png");
    band.to_png(&path).expect("write");
    assert_eq!(std::fs::read(&path).expect("read"), bytes);
    assert_eq!(common::file_names(&dir), ["band.png"]);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn bad_input_is_an_error_naming_the_problem() {
    let mesh = hair_cap();
    let opts = options();
    let check = |mesh: &HeadSpaceMesh, proxy: &HeadProxy, opts: &HairBandOptions, want: &[&str]| {
        let message = common::mesh::bake_error(bake_hair_band(mesh, proxy, opts));
        for w in want {
            assert!(message.contains(w), "{message:?} does not say {w:?}");
        }
    };

    let mut bad = mesh.clone();
    bad.uvs[4][1] = f32::NAN;
    check(&bad, &proxy(), &opts, &["hair mesh", "uvs[4]"]);
    let mut bad = mesh.clone();
    bad.indices.push(0);
    check(&bad, &proxy(), &opts, &["multiple of 3"]);
    let mut bad = mesh.clone();
    bad.indices[0] = u32::MAX;
    check(&bad, &proxy(), &opts, &["indices[0]", "out of range"]);
    let mut bad = mesh.clone();
    bad.uvs.pop();
    check(&bad, &proxy(), &opts, &["uvs", "one uv per position"]);
    check(
        &HeadSpaceMesh::default(),
        &proxy(),
        &opts,
        &["covers no texel"],
    );

    let bad_proxy = HeadProxy {
        centre: [f32::NAN, 0.0, 0.0],
        ..proxy()
    };
    check(&mesh, &bad_proxy, &opts, &["head proxy", "centre"]);
    for (bad, want) in [
        (
            HairBandOptions {
                size: 0,
                ..opts.clone()
            },
            "size 0",
        ),
        (
            HairBandOptions {
                band_centre_deg: 200.0,
                ..opts.clone()
            },
            "band_centre_deg",
        ),
        (
            HairBandOptions {
                band_half_width_deg: -1.0,
                ..opts.clone()
            },
            "band_half_width_deg",
        ),
        (
            HairBandOptions {
                feather_deg: f32::INFINITY,
                ..opts.clone()
            },
            "feather_deg",
        ),
    ] {
        check(&mesh, &proxy(), &bad, &[want]);
    }
}
