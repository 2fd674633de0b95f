//! The exact Euclidean distance transform against brute force.

mod common;

use common::Rng;
use sumi_bake::edt::{distance_transform, signed_distance_field};
use sumi_bake::mask::Mask;

fn brute_force(mask: &Mask) -> Vec<f32> {
    let (w, h) = (mask.width(), mask.height());
    let lit: Vec<(i64, i64)> = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .filter(|&(x, y)| mask.is_lit(x, y))
        .map(|(x, y)| (i64::from(x), i64::from(y)))
        .collect();
    (0..h)
        .flat_map(|y| (0..w).map(move |x| (i64::from(x), i64::from(y))))
        .map(|(x, y)| {
            lit.iter()
                .map(|&(lx, ly)| (((lx - x).pow(2) + (ly - y).pow(2)) as f64).sqrt())
                .fold(f64::INFINITY, f64::min) as f32
        })
        .collect()
}

fn random_mask(rng: &mut Rng, w: u32, h: u32, density: f64) -> Mask {
    Mask::from_fn(w, h, "random", |_, _| rng.unit() < density)
}

fn assert_same(got: &[f32], want: &[f32], what: &str) {
    assert_eq!(got.len(), want.len());
    for (i, (&g, &w)) in got.iter().zip(want).enumerate() {
        if w.is_infinite() {
            assert_eq!(g, w, "{what}: texel {i}");
        } else {
            assert!(
                (g - w).abs() <= 1e-4,
                "{what}: texel {i}: got {g}, want {w}"
            );
        }
    }
}

#[test]
fn matches_brute_force_on_random_masks() {
    let mut rng = Rng::new(7);
    let sizes = [
        (1, 1),
        (1, 9),
        (13, 1),
        (2, 2),
        (17, 23),
        (40, 31),
        (64, 64),
    ];
    let densities = [0.0, 0.003, 0.02, 0.2, 0.5, 0.9, 1.0];
    for &(w, h) in &sizes {
        for &density in &densities {
            for _ in 0..3 {
                let mask = random_mask(&mut rng, w, h, density);
                let what = format!("{w}x{h} density {density}");
                assert_same(&distance_transform(&mask), &brute_force(&mask), &what);
            }
        }
    }
}

#[test]
fn matches_brute_force_with_a_single_far_texel() {
    // One lit texel in a corner: the worst case for envelope arithmetic.
    for &(w, h) in &[(97u32, 61u32), (200, 3)] {
        for &(cx, cy) in &[(0, 0), (w - 1, h - 1), (w / 2, 0)] {
            let mask = Mask::from_fn(w, h, "dot", |x, y| (x, y) == (cx, cy));
            assert_same(
                &distance_transform(&mask),
                &brute_force(&mask),
                &format!("{w}x{h} dot at {cx},{cy}"),
            );
        }
    }
}

#[test]
fn empty_mask_is_infinitely_far() {
    let mask = Mask::from_fn(5, 4, "empty", |_, _| false);
    assert!(distance_transform(&mask)
        .iter()
        .all(|d| *d == f32::INFINITY));
    let sdf = signed_distance_field(&mask);
    assert!(sdf.iter().all(|d| *d == f32::NEG_INFINITY));
}

#[test]
fn signed_field_matches_brute_force_and_convention() {
    let mut rng = Rng::new(11);
    for _ in 0..10 {
        let mask = random_mask(&mut rng, 23, 19, 0.4);
        let to_lit = brute_force(&mask);
        let to_unlit = brute_force(&mask.inverted());
        let sdf = signed_distance_field(&mask);
        for (i, &lit) in mask.lit().iter().enumerate() {
            let want = if lit {
                to_unlit[i] - 0.5
            } else {
                -(to_lit[i] - 0.5)
            };
            assert!((sdf[i] - want).abs() <= 1e-4, "texel {i}");
            assert_eq!(sdf[i] > 0.0, lit);
            assert!(sdf[i].abs() >= 0.5 - 1e-6);
        }
    }
}

#[test]
fn straight_edge_reads_the_distance_to_the_edge_line() {
    // Columns 0..10 lit: the edge is the line x = 10 (texel-edge coordinates).
    let mask = Mask::from_fn(32, 8, "edge", |x, _| x < 10);
    let sdf = signed_distance_field(&mask);
    for y in 0..8usize {
        for x in 0..32usize {
            let want = 10.0 - (x as f32 + 0.5);
            assert!((sdf[y * 32 + x] - want).abs() < 1e-5, "x {x}");
        }
    }
}
