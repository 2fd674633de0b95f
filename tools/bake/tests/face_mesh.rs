//! The face-mesh baker on a spherical face, whose answer is known analytically.

mod common;

use common::mesh::{mirrored_x, texel_uv, Patch};
use sumi_bake::face_map::face_lit_amount;
use sumi_bake::face_mesh::{
    analytic_threshold, bake_face_from_mesh, FaceMeshBake, FaceMeshOptions, HeadProxy,
    HeadSpaceMesh,
};

const RADIUS: f64 = 0.1;
const SIZE: u32 = 128;
const STEPS: u32 = 17;
const STEP: f64 = 1.0 / (STEPS - 1) as f64;

/// The front cap of a sphere (out to 70° from `+z`), its uvs the orthographic front
/// projection `u = 0.5 + x / 2r`, `v = 0.5 - y / 2r`: symmetric about `u = 0.5`.
fn face_cap() -> HeadSpaceMesh {
    Patch {
        pole: [0.0, 0.0, 1.0],
        east: [1.0, 0.0, 0.0],
        north: [0.0, 1.0, 0.0],
        radius: RADIUS,
        max_polar_deg: 70.0,
        rings: 24,
        segments: 64,
    }
    .mesh(|p| [0.5 + p[0] / (2.0 * RADIUS), 0.5 - p[1] / (2.0 * RADIUS)])
}

fn options() -> FaceMeshOptions {
    FaceMeshOptions {
        size: SIZE,
        steps: STEPS,
        ..Default::default()
    }
}

fn bake(mesh: &HeadSpaceMesh) -> FaceMeshBake {
    let proxy = HeadProxy::from_face_bounds(mesh).expect("a proxy from the bounds");
    bake_face_from_mesh(mesh, &proxy, &options()).expect("bake")
}

/// The covered texels `(x, y)`.
fn covered(bake: &FaceMeshBake) -> Vec<(u32, u32)> {
    let c = &bake.coverage;
    (0..c.height())
        .flat_map(|y| (0..c.width()).map(move |x| (x, y)))
        .filter(|&(x, y)| c.is_lit(x, y))
        .collect()
}

/// The point of the sphere seen at texel `(x, y)`.
fn sphere_point(x: u32, y: u32) -> [f64; 3] {
    let (u, v) = texel_uv(x, y, SIZE);
    let (px, py) = ((2.0 * u - 1.0) * RADIUS, (1.0 - 2.0 * v) * RADIUS);
    [
        px,
        py,
        (RADIUS * RADIUS - px * px - py * py).max(0.0).sqrt(),
    ]
}

/// The exact shading normal at texel `(x, y)`: the sphere's normal bent towards the proxy's.
fn shading_normal(proxy: &HeadProxy, weight: f64, x: u32, y: u32) -> [f32; 3] {
    let p = sphere_point(x, y);
    let n = p.map(|c| c / RADIUS);
    let q = proxy.normal_at(p.map(|c| c as f32)).map(f64::from);
    let blend: Vec<f64> = (0..3).map(|i| n[i] + (q[i] - n[i]) * weight).collect();
    let len = blend.iter().map(|c| c * c).sum::<f64>().sqrt();
    [0, 1, 2].map(|i| (blend[i] / len) as f32)
}

fn lit_fraction(values: impl Iterator<Item = f32> + Clone, sweep: f32) -> f64 {
    let (lit, n) = values.fold((0.0, 0usize), |(lit, n), v| {
        (lit + f64::from(face_lit_amount(v, sweep, 0.0)), n + 1)
    });
    lit / n as f64
}

#[test]
fn analytic_threshold_of_known_normals() {
    let s = std::f32::consts::FRAC_1_SQRT_2;
    for (n, want) in [
        ([1.0, 0.0, 0.0], 0.0),  // facing the light's side: lit from the start
        ([s, 0.0, s], 0.25),     // half-way between R and F
        ([0.0, 0.0, 1.0], 0.5),  // facing front: lit once the light passes the side
        ([-s, 0.0, s], 0.75),    // half-way between F and -R
        ([-1.0, 0.0, 0.0], 1.0), // facing away from the light's side: never lit
        ([-1.0, 0.0, -0.0], 1.0),
        ([0.0, 0.0, -1.0], 0.0), // facing back: lit at the start
        ([0.0, 1.0, 0.0], 1.0),  // straight up: never lit
        ([0.0, 0.0, 0.0], 1.0),
        ([f32::NAN, 0.0, 1.0], 1.0),
        ([0.0, 5.0, 2.0], 0.5), // y and the length do not matter
    ] {
        let got = analytic_threshold(n);
        assert!((got - want).abs() < 1e-6, "{n:?}: got {got}, want {want}");
    }
}

#[test]
fn lit_fraction_grows_from_nothing_to_everything_as_the_analytic_one() {
    let mesh = face_cap();
    let proxy = HeadProxy::from_face_bounds(&mesh).expect("proxy");
    let bake = bake(&mesh);
    let texels = covered(&bake);
    let baked = texels
        .iter()
        .map(|&(x, y)| bake.map.get(x, y).expect("inside"));
    let weight = f64::from(options().proxy_weight);
    let exact: Vec<f32> = texels
        .iter()
        .map(|&(x, y)| analytic_threshold(shading_normal(&proxy, weight, x, y)))
        .collect();

    let mut previous = -1.0;
    for k in 0..=64 {
        let sweep = k as f32 / 64.0;
        let got = lit_fraction(baked.clone(), sweep);
        let want = lit_fraction(exact.iter().copied(), sweep);
        assert!(got >= previous, "sweep {sweep}: {got} < {previous}");
        assert!(
            (got - want).abs() < 0.02,
            "sweep {sweep}: lit fraction {got}, analytic {want}"
        );
        previous = got;
    }
    assert!(lit_fraction(baked.clone(), 0.0) < 0.01);
    assert!(lit_fraction(baked.clone(), 0.05) < 0.01);
    assert!(lit_fraction(baked.clone(), 1.0) > 0.99);
    let half = lit_fraction(baked, 0.5);
    assert!((0.4..0.6).contains(&half), "at the side: {half}");
}

#[test]
fn the_baked_map_follows_the_analytic_threshold() {
    let mesh = face_cap();
    let proxy = HeadProxy::from_face_bounds(&mesh).expect("proxy");
    let bake = bake(&mesh);
    let weight = f64::from(options().proxy_weight);
    let (mut worst, mut sum, texels) = (0.0f64, 0.0, covered(&bake));
    for &(x, y) in &texels {
        let want = f64::from(analytic_threshold(shading_normal(&proxy, weight, x, y)));
        let got = f64::from(bake.map.get(x, y).expect("inside"));
        worst = worst.max((got - want).abs());
        sum += (got - want).abs();
    }
    let mean = sum / texels.len() as f64;
    assert!(worst <= STEP, "worst error {worst}, step {STEP}");
    assert!(mean <= 0.1 * STEP, "mean error {mean}, step {STEP}");

    // The light comes from +R = +x, which the uvs put at u > 0.5: lit earlier there.
    let row = SIZE / 2;
    let right = bake.map.get(SIZE * 7 / 8, row).expect("inside");
    let left = bake.map.get(SIZE / 8, row).expect("inside");
    assert!(right < 0.3 && left > 0.7, "right {right}, left {left}");
    assert!(bake.map.report.is_monotone(), "{:?}", bake.map.report);
}

#[test]
fn the_mirrored_mesh_bakes_the_mirrored_map() {
    let mesh = face_cap();
    let map = bake(&mesh).map;
    let mirrored = bake(&mirrored_x(&mesh));
    let (mut sum, mut worst, mut n) = (0.0f64, 0.0f64, 0usize);
    for (x, y) in covered(&mirrored) {
        if !mirrored.coverage.is_lit(SIZE - 1 - x, y) {
            continue;
        }
        let got = f64::from(mirrored.map.get(x, y).expect("inside"));
        let want = f64::from(map.get(SIZE - 1 - x, y).expect("inside"));
        sum += (got - want).abs();
        worst = worst.max((got - want).abs());
        n += 1;
    }
    let mean = sum / n as f64;
    assert!(n > 1000, "{n} texels compared");
    assert!(mean < 0.001, "mean difference {mean}");
    assert!(worst <= 0.25 * STEP, "worst difference {worst}");
}

#[test]
fn report_of_a_symmetric_layout() {
    let report = bake(&face_cap()).report;
    let disc = std::f64::consts::PI * (0.5 * 70f64.to_radians().sin() * f64::from(SIZE)).powi(2);
    let covered = report.covered_texels as f64;
    assert!((covered / disc - 1.0).abs() < 0.02, "{covered} of {disc}");
    assert!(report.asymmetry < 0.01, "{report:?}");
    assert_eq!(report.overlapping_texels, 0, "shared edges cover once");
    assert_eq!(report.degenerate_triangles, 0);
}

/// The triangles of `mesh` whose vertices all satisfy `keep`.
fn keep_triangles(mesh: &HeadSpaceMesh, keep: impl Fn([f32; 3]) -> bool) -> HeadSpaceMesh {
    let mut out = mesh.clone();
    out.indices = mesh
        .indices
        .chunks_exact(3)
        .filter(|t| t.iter().all(|&i| keep(mesh.positions[i as usize])))
        .flatten()
        .copied()
        .collect();
    out
}

#[test]
fn report_of_half_layouts_overlaps_and_degenerate_triangles() {
    let left = keep_triangles(&face_cap(), |p| p[0] <= 1e-6);
    let report = bake(&left).report;
    assert!(report.asymmetry > 0.95, "{report:?}");
    assert_eq!(report.overlapping_texels, 0);

    // The right half of the face on the same uvs as the left half (mirrored uvs), plus a
    // triangle with a repeated vertex.
    let right = mirrored_x(&left);
    let mut both = left.clone();
    let base = both.positions.len() as u32;
    both.positions.extend(&right.positions);
    both.normals.extend(&right.normals);
    both.uvs.extend(&right.uvs);
    both.indices.extend(right.indices.iter().map(|i| i + base));
    both.indices.extend([0, 0, 1]);
    let overlapped = bake(&both).report;
    assert_eq!(overlapped.covered_texels, report.covered_texels);
    assert_eq!(overlapped.overlapping_texels, report.covered_texels);
    assert_eq!(overlapped.degenerate_triangles, 1);
}

/// An axis-aligned uv rectangle `[u0, u1] x [v0, v1]` of two triangles, the vertices at
/// `u0` with the normal `left`, those at `u1` with `right`.
fn quad(
    mesh: &mut HeadSpaceMesh,
    (u0, u1): (f32, f32),
    (v0, v1): (f32, f32),
    (left, right): ([f32; 3], [f32; 3]),
) {
    let base = mesh.positions.len() as u32;
    for (uv, normal) in [
        ([u0, v0], left),
        ([u1, v0], right),
        ([u1, v1], right),
        ([u0, v1], left),
    ] {
        mesh.positions.push([uv[0], uv[1], 0.0]);
        mesh.normals.push(normal);
        mesh.uvs.push(uv);
    }
    mesh.indices
        .extend([0, 1, 2, 0, 2, 3].map(|i: u32| base + i));
}

/// The texel of `texels` nearest to `(x, y)` and any tied with it.
fn nearest(texels: &[(u32, u32)], x: u32, y: u32) -> Vec<(u32, u32)> {
    let d2 = |&(a, b): &(u32, u32)| {
        let (dx, dy) = (i64::from(a) - i64::from(x), i64::from(b) - i64::from(y));
        dx * dx + dy * dy
    };
    let best = texels.iter().map(d2).min().expect("a covered texel");
    texels.iter().copied().filter(|t| d2(t) == best).collect()
}

#[test]
fn gutter_texels_copy_the_nearest_island_texel() {
    // Unit normals whose analytic threshold is `s`.
    let angle = |s: f32| {
        let a = std::f32::consts::PI * s;
        [a.cos(), 0.0, a.sin()]
    };
    let (a_left, a_right) = (angle(0.15), angle(0.45));
    let mut mesh = HeadSpaceMesh::default();
    quad(&mut mesh, (0.1, 0.3), (0.1, 0.9), (a_left, a_right));
    quad(&mut mesh, (0.6, 0.9), (0.1, 0.9), (angle(0.7), angle(0.7)));
    let proxy = HeadProxy {
        centre: [0.0; 3],
        radii: [1.0; 3],
    };
    let size = 64;
    let opts = FaceMeshOptions {
        size,
        steps: 9,
        proxy_weight: 0.0,
        blur_sigma: 0.0,
    };
    let bake = bake_face_from_mesh(&mesh, &proxy, &opts).expect("bake");
    let value = |x, y| bake.map.get(x, y).expect("inside");
    // Island A spans columns 6..=18, B 38..=57, both rows 6..=57.
    assert!(bake.coverage.is_lit(6, 6) && bake.coverage.is_lit(18, 57));
    assert!(!bake.coverage.is_lit(5, 30) && !bake.coverage.is_lit(19, 30));
    assert!(bake.coverage.is_lit(38, 30) && bake.coverage.is_lit(57, 30));
    assert!(!bake.coverage.is_lit(37, 30) && !bake.coverage.is_lit(58, 30));
    for y in 6..=57 {
        for x in 6..=18 {
            // A's threshold grows with u, from 0.15 to 0.45, following its normals.
            let t = ((f64::from(x) + 0.5) / f64::from(size) - 0.1) / 0.2;
            let n = [0, 1, 2].map(|i| {
                (f64::from(a_left[i]) + (f64::from(a_right[i]) - f64::from(a_left[i])) * t) as f32
            });
            let want = analytic_threshold(n);
            let got = value(x, y);
            assert!(
                (got - want).abs() <= 0.125,
                "A at {x},{y}: {got}, want {want}"
            );
        }
        assert!(value(18, y) - value(6, y) > 0.1);
        for x in 38..=57 {
            assert!((0.625..=0.75).contains(&value(x, y)), "B at {x},{y}");
        }
        // Next to A's edge, and half-way to B: A's edge value.
        assert_eq!(value(19, y), value(18, y));
        assert_eq!(value(27, y), value(18, y));
        assert_eq!(value(0, y), value(6, y));
        assert_eq!(value(29, y), value(38, y));
        assert_eq!(value(63, y), value(57, y));
    }
    assert_gutter_copies_the_nearest_texel(&bake);
}

#[test]
fn the_gutter_round_a_curved_island_copies_the_nearest_texel() {
    let mesh = face_cap();
    let proxy = HeadProxy::from_face_bounds(&mesh).expect("proxy");
    let opts = FaceMeshOptions {
        size: 48,
        steps: 9,
        ..Default::default()
    };
    let bake = bake_face_from_mesh(&mesh, &proxy, &opts).expect("bake");
    assert_gutter_copies_the_nearest_texel(&bake);
}

/// Every gutter texel holds the map value and the mask bits of one of its nearest covered
/// texels (brute force).
fn assert_gutter_copies_the_nearest_texel(bake: &FaceMeshBake) {
    let value = |x, y| bake.map.get(x, y).expect("inside");
    let islands = covered(bake);
    for y in 0..bake.map.height {
        for x in 0..bake.map.width {
            if bake.coverage.is_lit(x, y) {
                continue;
            }
            let sources = nearest(&islands, x, y);
            assert!(
                sources.iter().any(|&(sx, sy)| value(sx, sy) == value(x, y)
                    && bake
                        .masks
                        .iter()
                        .all(|m| m.is_lit(sx, sy) == m.is_lit(x, y))),
                "gutter texel {x},{y} copies none of its nearest texels {sources:?}"
            );
        }
    }
}

#[test]
fn bad_input_is_an_error_naming_the_problem() {
    let mesh = face_cap();
    let proxy = HeadProxy::from_face_bounds(&mesh).expect("proxy");
    let opts = options();
    let check = |mesh: &HeadSpaceMesh, proxy: &HeadProxy, opts: &FaceMeshOptions, want: &[&str]| {
        let message = common::mesh::bake_error(bake_face_from_mesh(mesh, proxy, opts));
        for w in want {
            assert!(message.contains(w), "{message:?} does not say {w:?}");
        }
    };

    let mut bad = mesh.clone();
    bad.indices[7] = bad.positions.len() as u32;
    check(
        &bad,
        &proxy,
        &opts,
        &["face mesh", "indices[7]", "out of range"],
    );
    let mut bad = mesh.clone();
    bad.positions[3][1] = f32::NAN;
    check(&bad, &proxy, &opts, &["positions[3]", "not finite"]);
    let mut bad = mesh.clone();
    bad.normals[2][0] = f32::INFINITY;
    check(&bad, &proxy, &opts, &["normals[2]", "not finite"]);
    let mut bad = mesh.clone();
    bad.uvs[5][0] = 1e9;
    check(&bad, &proxy, &opts, &["uvs[5]"]);
    let mut bad = mesh.clone();
    bad.normals.pop();
    check(&bad, &proxy, &opts, &["normals", "one normal per position"]);
    let mut bad = mesh.clone();
    bad.indices.pop();
    check(&bad, &proxy, &opts, &["multiple of 3"]);

    let no_triangles = HeadSpaceMesh {
        indices: Vec::new(),
        ..mesh.clone()
    };
    check(&no_triangles, &proxy, &opts, &["covers no texel"]);
    let mut outside = mesh.clone();
    outside.uvs.iter_mut().for_each(|uv| uv[0] += 2.0);
    check(&outside, &proxy, &opts, &["covers no texel"]);

    let flat = HeadProxy {
        radii: [0.1, 0.0, 0.1],
        ..proxy
    };
    check(&mesh, &flat, &opts, &["head proxy", "radii"]);
    for (bad, want) in [
        (
            FaceMeshOptions {
                size: 0,
                ..opts.clone()
            },
            "size 0",
        ),
        (
            FaceMeshOptions {
                size: 5000,
                ..opts.clone()
            },
            "size 5000",
        ),
        (
            FaceMeshOptions {
                steps: 1,
                ..opts.clone()
            },
            "steps 1",
        ),
        (
            FaceMeshOptions {
                size: 4096,
                steps: 256,
                ..opts.clone()
            },
            "mask texels",
        ),
        (
            FaceMeshOptions {
                proxy_weight: 1.5,
                ..opts.clone()
            },
            "proxy_weight",
        ),
        (
            FaceMeshOptions {
                blur_sigma: f32::NAN,
                ..opts.clone()
            },
            "blur_sigma",
        ),
    ] {
        check(&mesh, &proxy, &bad, &[want]);
    }
}

#[test]
fn proxy_from_bounds() {
    let mesh = face_cap();
    let proxy = HeadProxy::from_face_bounds(&mesh).expect("proxy");
    let half = (RADIUS * 70f64.to_radians().sin()) as f32;
    let close = |a: f32, b: f32| (a - b).abs() < 1e-3 * RADIUS as f32;
    assert!(close(proxy.centre[0], 0.0) && close(proxy.centre[1], 0.0));
    assert!(close(proxy.centre[2], RADIUS as f32 - half), "{proxy:?}");
    assert!(proxy.radii.iter().all(|&r| close(r, half)), "{proxy:?}");
    assert_eq!(HeadProxy::from_face_bounds(&HeadSpaceMesh::default()), None);
    let mut flat = mesh.clone();
    flat.positions.iter_mut().for_each(|p| p[1] = 0.0);
    assert_eq!(HeadProxy::from_face_bounds(&flat), None);
}

#[test]
fn png_bytes_are_the_written_file() {
    let map = bake(&face_cap()).map;
    let bytes = map.to_png16_bytes().expect("encode");
    let dir = common::temp_dir("face-mesh-png");
    let path = dir.join("face.png");
    map.to_png16(&path).expect("write");
    assert_eq!(std::fs::read(&path).expect("read"), bytes);
    let decoded = image::load_from_memory(&bytes)
        .expect("decode")
        .into_luma16();
    assert_eq!(decoded, map.to_image16());
    let _ = std::fs::remove_dir_all(dir);
}
