//! A full mip chain of an RGBA8 image made on the CPU: each level from the one above by the
//! filter a linear `vkCmdBlitImage` applies (a bilinear sample at each destination texel's
//! centre, edges clamped: a 2x2 box for even sizes), in linear light for sRGB images. Made on
//! the CPU because llvmpipe compiles a blit shader per format on first use (about 60-120 ms
//! each, most of a warm start); a buffer-to-image copy needs none.

/// The linear value of each 8-bit sRGB code.
fn srgb_decode_table() -> [f32; 256] {
    std::array::from_fn(|i| {
        let c = i as f32 / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    })
}

/// For each code k in 0..255, the linear value at which the sRGB encoding rounds up to k + 1
/// (encoded value k + 0.5), so that encoding is an exact round-to-nearest by search.
fn srgb_thresholds() -> [f32; 255] {
    std::array::from_fn(|k| {
        let e = (k as f32 + 0.5) / 255.0;
        if e <= 0.04045 {
            e / 12.92
        } else {
            ((e + 0.055) / 1.055).powf(2.4)
        }
    })
}

/// Bilinear taps of a `src`-wide axis at `dst` texel centres: (first texel, weight of the
/// second), edges clamped.
fn taps(src: u32, dst: u32) -> Vec<(u32, u32, f32)> {
    let scale = src as f32 / dst as f32;
    (0..dst)
        .map(|x| {
            let u = (x as f32 + 0.5) * scale - 0.5;
            let i = u.floor();
            let w = u - i;
            let clamp = |v: f32| v.clamp(0.0, (src - 1) as f32) as u32;
            (clamp(i), clamp(i + 1.0), w)
        })
        .collect()
}

/// One level down: `src` (`w` x `h`, RGBA8) to `max(1, w / 2)` x `max(1, h / 2)`.
fn down(src: &[u8], w: u32, h: u32, srgb: bool, tables: &Tables) -> (Vec<u8>, u32, u32) {
    let (dw, dh) = ((w / 2).max(1), (h / 2).max(1));
    let to_linear = |c: usize, v: u8| {
        if srgb && c < 3 {
            tables.decode[v as usize]
        } else {
            f32::from(v) / 255.0
        }
    };
    let (tx, ty) = (taps(w, dw), taps(h, dh));
    // Horizontal pass into linear floats, then vertical.
    let mut rows = vec![0f32; (dw * h * 4) as usize];
    for y in 0..h {
        for (x, &(a, b, t)) in tx.iter().enumerate() {
            for c in 0..4 {
                let at = |i: u32| to_linear(c, src[((y * w + i) * 4) as usize + c]);
                rows[((y * dw + x as u32) * 4) as usize + c] = at(a) * (1.0 - t) + at(b) * t;
            }
        }
    }
    let mut out = vec![0u8; (dw * dh * 4) as usize];
    for (y, &(a, b, t)) in ty.iter().enumerate() {
        for x in 0..dw {
            for c in 0..4 {
                let at = |r: u32| rows[((r * dw + x) * 4) as usize + c];
                let v = (at(a) * (1.0 - t) + at(b) * t).clamp(0.0, 1.0);
                out[((y as u32 * dw + x) * 4) as usize + c] = if srgb && c < 3 {
                    tables.thresholds.partition_point(|&th| th <= v) as u8
                } else {
                    (v * 255.0).round() as u8
                };
            }
        }
    }
    (out, dw, dh)
}

struct Tables {
    decode: [f32; 256],
    thresholds: [f32; 255],
}

/// Levels 1..`levels` of an RGBA8 image (`data`: level 0, `w` x `h`), each made from the one
/// above; returns every level's bytes, level 0 first.
pub fn mip_chain_rgba8(data: &[u8], w: u32, h: u32, levels: u32, srgb: bool) -> Vec<Vec<u8>> {
    let tables = Tables {
        decode: srgb_decode_table(),
        thresholds: srgb_thresholds(),
    };
    let mut out = vec![data.to_vec()];
    let (mut cw, mut ch) = (w, h);
    for _ in 1..levels.max(1) {
        let (next, nw, nh) = down(out.last().map_or(&[][..], |v| v), cw, ch, srgb, &tables);
        out.push(next);
        (cw, ch) = (nw, nh);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solid(w: u32, h: u32, f: impl Fn(u32, u32) -> [u8; 4]) -> Vec<u8> {
        let mut out = Vec::new();
        for y in 0..h {
            for x in 0..w {
                out.extend(f(x, y));
            }
        }
        out
    }

    #[test]
    fn even_sizes_average_two_by_two_blocks() {
        let src = solid(4, 2, |x, _| [(x * 60) as u8, 10, 200, (x * 50) as u8]);
        let chain = mip_chain_rgba8(&src, 4, 2, 3, false);
        assert_eq!(chain.len(), 3);
        assert_eq!(chain[1].len(), 2 * 4);
        assert_eq!(
            &chain[1][..4],
            &[30, 10, 200, 25],
            "(0 + 60) / 2, alpha (0 + 50) / 2"
        );
        assert_eq!(&chain[1][4..8], &[150, 10, 200, 125]);
        assert_eq!(chain[2].len(), 4, "1x1 at the end");
        assert_eq!(&chain[2][..], &[90, 10, 200, 75]);
    }

    #[test]
    fn srgb_images_are_filtered_in_linear_light() {
        let src = solid(2, 2, |x, y| {
            if (x + y) % 2 == 0 {
                [0, 0, 0, 0]
            } else {
                [255; 4]
            }
        });
        let chain = mip_chain_rgba8(&src, 2, 2, 2, true);
        // Linear 0.5 encodes to sRGB 187.5 / 255 -> 188; alpha stays linear: 127.5 -> 128.
        assert_eq!(&chain[1][..], &[188, 188, 188, 128]);
        let unorm = mip_chain_rgba8(&src, 2, 2, 2, false);
        assert_eq!(&unorm[1][..], &[128, 128, 128, 128]);
    }

    #[test]
    fn srgb_encoding_rounds_to_the_nearest_code() {
        let t = Tables {
            decode: srgb_decode_table(),
            thresholds: srgb_thresholds(),
        };
        for code in 0..=255u8 {
            let v = t.decode[code as usize];
            assert_eq!(t.thresholds.partition_point(|&th| th <= v) as u8, code);
        }
    }

    #[test]
    fn odd_sizes_sample_at_the_destination_centres() {
        // 3 -> 1: the centre texel exactly.
        let src = solid(3, 1, |x, _| [(x * 100) as u8, 0, 0, 255]);
        let chain = mip_chain_rgba8(&src, 3, 1, 2, false);
        assert_eq!(&chain[1][..], &[100, 0, 0, 255]);
        // 5 -> 2: texel-centre coordinates u = (x + 0.5) * 2.5 - 0.5 = 0.75 and 3.25.
        let src = solid(5, 1, |x, _| [(x * 40) as u8, 0, 0, 255]);
        let chain = mip_chain_rgba8(&src, 5, 1, 2, false);
        assert_eq!(chain[1][0], 30, "between 0 and 40 at 0.75");
        assert_eq!(chain[1][4], 130, "between 120 and 160 at 0.25");
    }
}
