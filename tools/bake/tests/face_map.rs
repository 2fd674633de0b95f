//! The face-map baker on synthetic masks whose answer is known analytically.

mod common;

use std::f64::consts::PI;

use sumi_bake::face_map::{
    bake_face_map, bake_face_map_files, face_light, face_lit_amount, load_masks, FaceMap,
    FaceMapOptions, Mask,
};
use sumi_bake::BakeError;

/// Masks lit where `x < edges[i]` (texel-edge coordinates, integers: exact rasterisation).
fn half_planes(width: u32, height: u32, edges: &[u32]) -> Vec<Mask> {
    edges
        .iter()
        .enumerate()
        .map(|(i, &e)| Mask::from_fn(width, height, format!("mask{i}"), |x, _| x < e))
        .collect()
}

/// `v` of a linear ramp between the edges `first` and `last`, at texel-edge coordinate `x`.
fn ramp(x: f64, first: f64, last: f64) -> f64 {
    ((x - first) / (last - first)).clamp(0.0, 1.0)
}

fn assert_ramp_in_x(map: &FaceMap, first: f64, last: f64, tolerance: f64) {
    for y in 0..map.height {
        for x in 0..map.width {
            let v = f64::from(map.get(x, y).expect("inside"));
            let want = ramp(f64::from(x) + 0.5, first, last);
            assert!(
                (v - want).abs() <= tolerance,
                "texel {x},{y}: got {v}, want {want} (+-{tolerance})"
            );
        }
    }
}

#[test]
fn two_half_planes_give_an_exact_linear_ramp() {
    let masks = half_planes(64, 5, &[8, 56]);
    let map = bake_face_map(&masks, &FaceMapOptions::default()).expect("bake");
    assert_eq!((map.width, map.height), (64, 5));
    assert!(map.report.is_monotone());
    // Integer edges: the blend of the two fields is exact.
    assert_ramp_in_x(&map, 8.0, 56.0, 1e-5);
    assert_eq!(map.get(0, 0), Some(0.0));
    assert_eq!(map.get(63, 4), Some(1.0));
}

#[test]
fn eight_half_planes_give_a_linear_ramp() {
    let width = 64u32;
    let (first, last) = (8.0, 56.0);
    // Edges evenly spread in the sweep, rounded to whole texels.
    let edges: Vec<u32> = (0..8)
        .map(|i| (first + (last - first) * f64::from(i) / 7.0).round() as u32)
        .collect();
    let map =
        bake_face_map(&half_planes(width, 3, &edges), &FaceMapOptions::default()).expect("bake");
    // Rounding the edges moves each by up to half a texel: within 1/width.
    assert_ramp_in_x(&map, first, last, 1.0 / f64::from(width));
}

#[test]
fn exact_edges_at_every_mask_reproduce_the_sweep_fractions() {
    // 8 masks with edges every 6 texels: the map is exact at every texel.
    let edges: Vec<u32> = (0..8).map(|i| 10 + 6 * i).collect();
    let map = bake_face_map(&half_planes(60, 2, &edges), &FaceMapOptions::default()).expect("bake");
    assert_ramp_in_x(&map, 10.0, 52.0, 1e-5);
}

#[test]
fn uneven_sweep_positions() {
    // Edges at 8, 16, 56: with positions 0, 1/6, 1 the sweep is linear in x again.
    let opts = FaceMapOptions {
        sweep_positions: Some(vec![0.0, 1.0 / 6.0, 1.0]),
        ..FaceMapOptions::default()
    };
    let map = bake_face_map(&half_planes(64, 2, &[8, 16, 56]), &opts).expect("bake");
    assert_ramp_in_x(&map, 8.0, 56.0, 1e-5);

    for bad in [
        vec![0.0, 0.5],
        vec![0.1, 0.5, 1.0],
        vec![0.0, 0.7, 0.5],
        vec![0.0, f32::NAN, 1.0],
    ] {
        let opts = FaceMapOptions {
            sweep_positions: Some(bad.clone()),
            ..FaceMapOptions::default()
        };
        let err = bake_face_map(&half_planes(64, 2, &[8, 16, 56]), &opts);
        assert!(matches!(err, Err(BakeError::InvalidOptions(_))), "{bad:?}");
    }
}

#[test]
fn resampled_output_is_still_the_ramp() {
    let masks = half_planes(64, 4, &[8, 56]);
    for &(w, h) in &[(128u32, 8u32), (32, 2), (100, 7)] {
        let opts = FaceMapOptions {
            size: Some((w, h)),
            ..FaceMapOptions::default()
        };
        let map = bake_face_map(&masks, &opts).expect("bake");
        assert_eq!((map.width, map.height), (w, h));
        // In output texel-edge coordinates the edges scale with the size; the bilinear
        // field is exact away from the clamped border texels.
        let s = f64::from(w) / 64.0;
        assert_ramp_in_x(&map, 8.0 * s, 56.0 * s, 1.0 / f64::from(w));
    }
}

/// Geometry of the rotating-edge masks: a wide image, the pivot at the middle of its
/// bottom edge; mask `i` is lit where the polar angle (from +x, y up) of the texel centre
/// seen from the pivot is below `angle(i)`, so the lit wedge grows counter-clockwise.
struct Sweep {
    width: u32,
    height: u32,
    angles: Vec<f64>,
}

impl Sweep {
    fn new(n: usize) -> Self {
        let (a0, a1) = (30.0f64.to_radians(), 150.0f64.to_radians());
        Self {
            width: 256,
            height: 128,
            angles: (0..n)
                .map(|i| a0 + (a1 - a0) * i as f64 / (n - 1) as f64)
                .collect(),
        }
    }

    fn polar(&self, x: u32, y: u32) -> (f64, f64) {
        let dx = f64::from(x) + 0.5 - f64::from(self.width) / 2.0;
        let dy = f64::from(self.height) - (f64::from(y) + 0.5);
        (dx.hypot(dy), dy.atan2(dx))
    }

    fn masks(&self) -> Vec<Mask> {
        self.angles
            .iter()
            .map(|&a| {
                Mask::from_fn(self.width, self.height, format!("{a}"), |x, y| {
                    self.polar(x, y).1 < a
                })
            })
            .collect()
    }

    /// The continuous answer: `lerp(s_i, s_{i+1}, d_i / (d_i + d_{i+1}))` with the exact
    /// distances to the wedges (to the edge ray, or to the pivot past 90 degrees).
    fn expected(&self, r: f64, phi: f64) -> f64 {
        let n = self.angles.len();
        if phi <= self.angles[0] {
            return 0.0;
        }
        if phi >= self.angles[n - 1] {
            return 1.0;
        }
        let i = self
            .angles
            .iter()
            .rposition(|&a| a <= phi)
            .expect("phi >= angle 0");
        let dist = |delta: f64| if delta < PI / 2.0 { r * delta.sin() } else { r };
        let di = dist(phi - self.angles[i]);
        let dj = dist(self.angles[i + 1] - phi);
        (i as f64 + di / (di + dj)) / (n - 1) as f64
    }
}

fn check_rotating_edge(n: usize) {
    let sweep = Sweep::new(n);
    let map = bake_face_map(&sweep.masks(), &FaceMapOptions::default()).expect("bake");
    assert!(map.report.is_monotone());
    let span = 1.0 / (n - 1) as f64;
    let mut checked = 0;
    for y in 0..sweep.height {
        for x in 0..sweep.width {
            let (r, phi) = sweep.polar(x, y);
            // Away from the pivot (where a texel spans many angles) and inside the radius
            // whose nearest edge points all lie in the image.
            if !(20.0..=100.0).contains(&r) {
                continue;
            }
            let v = f64::from(map.get(x, y).expect("inside"));
            let want = sweep.expected(r, phi);
            // Rasterising an edge moves it by up to ~0.7 texel (0.5 seen along the
            // distance); the blend fraction moves by that over the distance between the two
            // edges. (Measured: at most ~half this bound.)
            let i = sweep
                .angles
                .iter()
                .rposition(|&a| a <= phi)
                .unwrap_or(0)
                .min(n - 2);
            let gap = r * (sweep.angles[i + 1] - sweep.angles[i]).min(PI / 2.0).sin();
            let tolerance = span * 1.0 / gap + 1e-4;
            assert!(
                (v - want).abs() <= tolerance,
                "N={n} texel {x},{y} (r {r:.1}, phi {:.2} deg): got {v}, want {want} +-{tolerance}",
                phi.to_degrees()
            );
            checked += 1;
        }
    }
    assert!(checked > 10_000, "only {checked} texels checked");

    // The iso-line at each mask's sweep position is that mask's edge ray.
    for (i, &a) in sweep.angles.iter().enumerate() {
        let s = i as f32 / (n - 1) as f32;
        for y in 0..sweep.height {
            for x in 0..sweep.width {
                let (r, phi) = sweep.polar(x, y);
                if !(20.0..=100.0).contains(&r) {
                    continue;
                }
                let margin = 1.0 / r;
                let v = map.get(x, y).expect("inside");
                if phi < a - margin {
                    assert!(
                        v < s || (i == 0 && v == 0.0),
                        "N={n} iso {i}: {x},{y} v {v}"
                    );
                } else if phi > a + margin {
                    assert!(
                        v > s || (i == n - 1 && v == 1.0),
                        "N={n} iso {i}: {x},{y} v {v}"
                    );
                }
            }
        }
    }
}

#[test]
fn rotating_edge_two_masks() {
    check_rotating_edge(2);
}

#[test]
fn rotating_edge_eight_masks() {
    check_rotating_edge(8);
}

#[test]
fn non_monotone_masks_are_reported_and_still_baked() {
    let mut masks = half_planes(32, 4, &[4, 12, 20, 28]);
    // Mask 1 lights two texels that mask 2 does not.
    let mut lit = masks[1].lit().to_vec();
    lit[2 * 32 + 25] = true;
    lit[3 * 32 + 25] = true;
    masks[1] = Mask::new(32, 4, lit, "mask1").expect("mask");
    // Mask 3 loses a texel that mask 2 has.
    let mut lit = masks[3].lit().to_vec();
    lit[5] = false;
    masks[3] = Mask::new(32, 4, lit, "mask3").expect("mask");

    let map = bake_face_map(&masks, &FaceMapOptions::default()).expect("bake");
    assert_eq!(map.report.non_monotone, vec![0, 2, 1]);
    assert_eq!(map.report.non_monotone_total(), 3);
    assert!(!map.report.is_monotone());
    assert!(map.values.iter().all(|v| (0.0..=1.0).contains(v)));
}

#[test]
fn all_unlit_and_all_lit_masks() {
    let masks = vec![
        Mask::from_fn(32, 4, "dark", |_, _| false),
        Mask::from_fn(32, 4, "half", |x, _| x < 16),
        Mask::from_fn(32, 4, "full", |_, _| true),
    ];
    let map = bake_face_map(&masks, &FaceMapOptions::default()).expect("bake");
    // The half mask's lit texels appear at once at its position (0.5), and the full mask
    // lights the rest at once from there too.
    assert!(
        map.values.iter().all(|&v| (v - 0.5).abs() < 1e-6),
        "{:?}",
        map.values
    );
    // Two dark masks: never lit.
    let dark = vec![masks[0].clone(), masks[0].clone()];
    let map = bake_face_map(&dark, &FaceMapOptions::default()).expect("bake");
    assert!(map.values.iter().all(|&v| v == 1.0));
}

#[test]
fn blur_keeps_the_mean() {
    let sweep = Sweep::new(5);
    let masks = sweep.masks();
    let sharp = bake_face_map(&masks, &FaceMapOptions::default()).expect("bake");
    let mean =
        |m: &FaceMap| m.values.iter().map(|&v| f64::from(v)).sum::<f64>() / m.values.len() as f64;
    for sigma in [0.7f32, 3.0, 20.0] {
        let opts = FaceMapOptions {
            blur_sigma: sigma,
            ..FaceMapOptions::default()
        };
        let blurred = bake_face_map(&masks, &opts).expect("bake");
        assert!(
            (mean(&sharp) - mean(&blurred)).abs() < 1e-5,
            "sigma {sigma}"
        );
        assert_ne!(sharp.values, blurred.values);
        // Smoother: the largest step between neighbours shrinks.
        let max_step = |m: &FaceMap| {
            m.values
                .chunks_exact(m.width as usize)
                .flat_map(|row| row.windows(2).map(|w| (w[1] - w[0]).abs()))
                .fold(0.0f32, f32::max)
        };
        assert!(max_step(&blurred) < max_step(&sharp), "sigma {sigma}");
    }
    let bad = FaceMapOptions {
        blur_sigma: -1.0,
        ..FaceMapOptions::default()
    };
    assert!(matches!(
        bake_face_map(&masks, &bad),
        Err(BakeError::InvalidOptions(_))
    ));
}

#[test]
fn too_few_masks_and_bad_sizes_are_errors() {
    let masks = half_planes(8, 8, &[2, 6]);
    assert!(matches!(
        bake_face_map(&masks[..1], &FaceMapOptions::default()),
        Err(BakeError::TooFewMasks { count: 1 })
    ));
    let mut mixed = masks.clone();
    mixed.push(Mask::from_fn(8, 9, "tall.png", |_, _| true));
    let err = bake_face_map(&mixed, &FaceMapOptions::default()).expect_err("size mismatch");
    let text = err.to_string();
    assert!(text.contains("tall.png") && text.contains("8x9"), "{text}");
    for size in [(0, 4), (4, 0), (20_000, 4)] {
        let opts = FaceMapOptions {
            size: Some(size),
            ..FaceMapOptions::default()
        };
        assert!(matches!(
            bake_face_map(&masks, &opts),
            Err(BakeError::InvalidOptions(_))
        ));
    }
    assert!(matches!(
        Mask::new(3, 3, vec![true; 8], "short"),
        Err(BakeError::PlaneLength {
            expected: 9,
            found: 8,
            ..
        })
    ));
}

#[test]
fn files_round_trip_and_errors_name_the_file() {
    let dir = common::temp_dir("face-files");
    let mut paths = Vec::new();
    for (i, edge) in [8u32, 40].into_iter().enumerate() {
        let image =
            image::GrayImage::from_fn(48, 6, |x, _| image::Luma([if x < edge { 255 } else { 0 }]));
        let path = dir.join(format!("lit{i}.png"));
        image.save(&path).expect("save mask");
        paths.push(path);
    }
    let map = bake_face_map_files(&paths, &FaceMapOptions::default()).expect("bake");
    assert_ramp_in_x(&map, 8.0, 40.0, 1e-5);

    let out = dir.join("face_map.png");
    map.to_png16(&out).expect("write");
    let back = image::open(&out).expect("read back").into_luma16();
    assert_eq!(back.dimensions(), (48, 6));
    for (p, &v) in back.pixels().zip(&map.values) {
        assert!((f32::from(p.0[0]) / 65535.0 - v).abs() <= 0.5 / 65535.0 + 1e-7);
    }
    // The atomic write left no temporary file behind.
    assert_eq!(
        common::file_names(&dir),
        ["face_map.png", "lit0.png", "lit1.png"]
    );

    // A mask of another size is named.
    let odd = dir.join("odd.png");
    image::GrayImage::new(47, 6).save(&odd).expect("save");
    let err = bake_face_map_files(&[&paths[0], &odd], &FaceMapOptions::default())
        .expect_err("size mismatch");
    assert!(err.to_string().contains("odd.png"), "{err}");
    // So is one that cannot be read or decoded.
    let junk = dir.join("junk.png");
    std::fs::write(&junk, b"not a png").expect("write");
    let err = load_masks(&[&paths[0], &junk]).expect_err("bad file");
    assert!(err.to_string().contains("junk.png"), "{err}");
    let err = load_masks(&[dir.join("missing.png")]).expect_err("missing file");
    assert!(err.to_string().contains("missing.png"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn masks_load_with_alpha_and_sixteen_bits() {
    let dir = common::temp_dir("face-alpha");
    // White painted on a transparent layer: lit where opaque.
    let rgba = image::RgbaImage::from_fn(4, 1, |x, _| {
        image::Rgba([255, 255, 255, [0, 100, 200, 255][x as usize]])
    });
    let path = dir.join("alpha.png");
    rgba.save(&path).expect("save");
    let mask = sumi_bake::mask::Mask::load(&path).expect("load");
    assert_eq!(mask.lit(), [false, false, true, true]);
    // 16-bit gray thresholds at half of 65535.
    let gray16 =
        image::ImageBuffer::<image::Luma<u16>, _>::from_raw(3, 1, vec![32767u16, 32768, 65535])
            .expect("image");
    let path = dir.join("gray16.png");
    gray16.save(&path).expect("save");
    assert_eq!(Mask::load(&path).expect("load").lit(), [false, true, true]);
    // 8-bit gray through from_gray: 128 and up is lit.
    let gray = image::GrayImage::from_raw(3, 1, vec![127, 128, 255]).expect("image");
    assert_eq!(Mask::from_gray(&gray, "g").lit(), [false, true, true]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn shading_reference() {
    use glam::Vec3;
    let (front, right) = (Vec3::Z, Vec3::X);
    let at = |l: Vec3| face_light(front, right, l.normalize());
    assert!((at(Vec3::Z).sweep - 1.0).abs() < 1e-6 && !at(Vec3::Z).mirror_u);
    assert!((at(Vec3::X).sweep - 0.5).abs() < 1e-6 && !at(Vec3::X).mirror_u);
    assert!((at(-Vec3::X).sweep - 0.5).abs() < 1e-6 && at(-Vec3::X).mirror_u);
    assert!(at(-Vec3::Z).sweep.abs() < 1e-6);
    // 45 degrees from the front, and height does not matter.
    assert!((at(Vec3::new(1.0, 0.0, 1.0)).sweep - 0.75).abs() < 1e-6);
    assert!((at(Vec3::new(1.0, 3.0, 1.0)).sweep - 0.75).abs() < 1e-6);
    assert_eq!(at(Vec3::Y).sweep, 0.5);

    assert_eq!(face_lit_amount(0.3, 0.3, 0.0), 1.0);
    assert_eq!(face_lit_amount(0.3, 0.29, 0.0), 0.0);
    assert!((face_lit_amount(0.3, 0.3, 0.05) - 0.5).abs() < 1e-5);
    assert_eq!(face_lit_amount(0.3, 0.2, 0.05), 0.0);
    assert_eq!(face_lit_amount(0.3, 0.4, 0.05), 1.0);
}
