//! Copying a frame's beauty readback only where it can differ from 0 (the frame's lit area,
//! `sumi_post::output::lit_area`) into a given-back buffer, zeroing only where that buffer's
//! earlier frame could hold something: a character filling a quarter of the frame costs a
//! quarter of the whole frame's copy.

use std::ops::Range;
use sumi_gbuffer::camera::DrawArea;

/// A given-back beauty buffer and where its frame could differ from 0.
pub(super) struct KeptBeauty {
    /// The bytes (`width` x `height` texels).
    pub bytes: Vec<u8>,
    /// The frame's size in pixels.
    pub size: (u32, u32),
    /// Outside this area every byte is 0.
    pub lit: DrawArea,
}

/// The byte range of row `y` that `area` covers (texels of `texel` bytes), if any.
fn row_span(area: Option<(u32, u32, u32, u32)>, y: u32, texel: usize) -> Option<Range<usize>> {
    let (x, y0, w, h) = area?;
    (y >= y0 && y < y0 + h).then(|| x as usize * texel..(x + w) as usize * texel)
}

/// Zeroes the bytes of `row` in `zero` that are not in `keep`.
fn zero_outside(row: &mut [u8], zero: Range<usize>, keep: Option<&Range<usize>>) {
    match keep {
        None => row[zero].fill(0),
        Some(keep) => {
            if zero.start < keep.start {
                row[zero.start..keep.start.min(zero.end)].fill(0);
            }
            if keep.end < zero.end {
                row[keep.end.max(zero.start)..zero.end].fill(0);
            }
        }
    }
}

/// Makes `dst` equal `src`, both rows of `size.0` texels of `texel` bytes, `size.1` rows,
/// where `src` is 0 outside `lit` and `dst` is 0 outside `dirty`: copies `lit` and zeroes
/// what of `dirty` lies outside it. Bytes of another length than `size` makes are copied whole.
pub(super) fn copy_lit(
    dst: &mut Vec<u8>,
    src: &[u8],
    size: (u32, u32),
    texel: usize,
    lit: DrawArea,
    dirty: DrawArea,
) {
    let (lit, dirty) = (lit.clamped(size), dirty.clamped(size));
    let row_bytes = size.0 as usize * texel;
    let sized = |bytes: usize| bytes == row_bytes * size.1 as usize;
    if lit == Some((0, 0, size.0, size.1)) || !sized(src.len()) || !sized(dst.len()) {
        dst.clear();
        dst.extend_from_slice(src);
        return;
    }
    let rows = dst
        .chunks_exact_mut(row_bytes)
        .zip(src.chunks_exact(row_bytes));
    for (y, (row, source)) in (0..size.1).zip(rows) {
        let copied = row_span(lit, y, texel);
        if let Some(zero) = row_span(dirty, y, texel) {
            zero_outside(row, zero, copied.as_ref());
        }
        if let Some(copied) = copied {
            row[copied.clone()].copy_from_slice(&source[copied]);
        }
    }
}

/// A beauty buffer of `len` bytes for a frame of `size` from `kept`, with where it may be
/// non-zero: a kept buffer of the same frame size as it is, else one that holds `len` bytes
/// zeroed, else a new zeroed one.
pub(super) fn take_beauty(
    kept: &mut Vec<KeptBeauty>,
    len: usize,
    size: (u32, u32),
) -> (Vec<u8>, DrawArea) {
    if let Some(i) = kept
        .iter()
        .position(|k| k.size == size && k.bytes.len() == len)
    {
        let k = kept.swap_remove(i);
        return (k.bytes, k.lit);
    }
    match kept.iter().position(|k| k.bytes.capacity() >= len) {
        Some(i) => {
            let mut bytes = kept.swap_remove(i).bytes;
            bytes.clear();
            bytes.resize(len, 0);
            (bytes, DrawArea::Nowhere)
        }
        None => (vec![0; len], DrawArea::Nowhere),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A `w` x `h` frame of 2-byte texels, non-zero (texel index + 1) only inside `area`.
    fn frame(w: u32, h: u32, area: DrawArea) -> Vec<u8> {
        let rect = area.clamped((w, h));
        let mut bytes = vec![0u8; (w * h * 2) as usize];
        for y in 0..h {
            for x in 0..w {
                let inside = rect.is_some_and(|(x0, y0, rw, rh)| {
                    x >= x0 && x < x0 + rw && y >= y0 && y < y0 + rh
                });
                if inside {
                    let i = ((y * w + x) * 2) as usize;
                    bytes[i] = (x + 1) as u8;
                    bytes[i + 1] = (y + 1) as u8;
                }
            }
        }
        bytes
    }

    #[test]
    fn the_copy_equals_the_source_for_every_overlap() {
        let (w, h) = (9, 7);
        let areas = [
            DrawArea::Whole,
            DrawArea::Nowhere,
            DrawArea::Within((2, 1, 4, 3)),
            DrawArea::Within((0, 0, 3, 7)),
            DrawArea::Within((5, 4, 10, 10)),
            DrawArea::Within((3, 2, 1, 1)),
            DrawArea::Within((1, 0, 7, 2)),
        ];
        for lit in areas {
            for dirty in areas {
                let src = frame(w, h, lit);
                let mut dst = frame(w, h, dirty);
                // What the buffer held before is another frame's pixels.
                dst.iter_mut().for_each(|b| *b = b.wrapping_mul(3));
                copy_lit(&mut dst, &src, (w, h), 2, lit, dirty);
                assert_eq!(dst, src, "lit {lit:?}, dirty {dirty:?}");
            }
        }
    }

    #[test]
    fn a_kept_buffer_of_another_size_comes_back_zeroed() {
        let mut kept = vec![KeptBeauty {
            bytes: vec![7; 32],
            size: (4, 4),
            lit: DrawArea::Whole,
        }];
        let (bytes, dirty) = take_beauty(&mut kept, 16, (2, 4));
        assert_eq!((bytes, dirty), (vec![0; 16], DrawArea::Nowhere));
        kept.push(KeptBeauty {
            bytes: vec![7; 32],
            size: (4, 4),
            lit: DrawArea::Within((1, 1, 1, 1)),
        });
        let (bytes, dirty) = take_beauty(&mut kept, 32, (4, 4));
        assert_eq!(
            (bytes, dirty),
            (vec![7; 32], DrawArea::Within((1, 1, 1, 1)))
        );
        assert!(kept.is_empty());
    }
}
