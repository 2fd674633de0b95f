//! The data window of an EXR: the rectangle of the frame that its samples cover. Readers
//! take every sample outside it as 0, so a window cropped to the pixels that are not all
//! zero (the character, on a transparent background) loses nothing and leaves the writer
//! a fraction of the frame to copy, compress and write.

use super::aov::Layer;
use half::f16;

/// Which part of the frame an EXR's samples cover.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum DataWindow {
    /// The smallest rectangle holding every pixel with a non-zero sample in any channel
    /// (the display window stays the whole frame; outside, readers see 0: transparent).
    #[default]
    Covered,
    /// The whole frame, zeros included.
    Full,
}

/// A rectangle of pixels of a frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rect {
    /// Left column.
    pub x: usize,
    /// Top row.
    pub y: usize,
    /// Width in pixels (at least 1).
    pub width: usize,
    /// Height in pixels (at least 1).
    pub height: usize,
}

/// Rows `y0..=y1`, columns `x0..=x1` holding something, grown row by row.
struct Bounds {
    x0: usize,
    x1: usize,
    y0: usize,
    y1: usize,
}

impl Bounds {
    fn empty() -> Bounds {
        Bounds {
            x0: usize::MAX,
            x1: 0,
            y0: usize::MAX,
            y1: 0,
        }
    }

    /// Grows to the non-zero samples of row `y`.
    fn add_row<T: Copy>(&mut self, y: usize, row: &[T], nonzero: impl Fn(T) -> bool) {
        let Some(first) = row.iter().position(|&v| nonzero(v)) else {
            return;
        };
        let last = row.iter().rposition(|&v| nonzero(v)).unwrap_or(first);
        self.x0 = self.x0.min(first);
        self.x1 = self.x1.max(last);
        self.y0 = self.y0.min(y);
        self.y1 = self.y1.max(y);
    }
}

/// Bytes of the pixel groups [`first_drawn`] and [`last_drawn`] test at once (eight
/// `R16G16B16A16_SFLOAT` pixels).
const GROUP_BYTES: usize = 64;

/// Whether any byte of `bytes` is not zero (a loop the compiler vectorises).
fn any_set(bytes: &[u8]) -> bool {
    bytes.iter().fold(0u8, |a, &b| a | b) != 0
}

/// The first pixel of an `R16G16B16A16_SFLOAT` row with a bit set.
fn first_drawn(row: &[u8]) -> Option<usize> {
    let (offset, group) = row
        .chunks(GROUP_BYTES)
        .enumerate()
        .find(|(_, g)| any_set(g))
        .map(|(i, g)| (i * GROUP_BYTES, g))?;
    let pixel = group.chunks_exact(8).position(any_set)?;
    Some(offset / 8 + pixel)
}

/// The last pixel of an `R16G16B16A16_SFLOAT` row with a bit set.
fn last_drawn(row: &[u8]) -> Option<usize> {
    let (end, group) = row
        .rchunks(GROUP_BYTES)
        .enumerate()
        .find(|(_, g)| any_set(g))
        .map(|(i, g)| (row.len() - i * GROUP_BYTES, g))?;
    let pixel = group.chunks_exact(8).rposition(any_set)?;
    Some((end - group.len()) / 8 + pixel)
}

impl Rect {
    /// The whole `width` x `height` frame.
    pub fn full(width: usize, height: usize) -> Rect {
        Rect {
            x: 0,
            y: 0,
            width,
            height,
        }
    }

    /// The rectangle `window` asks for: the whole frame, or the smallest one holding every
    /// pixel whose beauty (`R16G16B16A16_SFLOAT` bytes) or `layers` sample has a bit set (so
    /// `-0.0` stays inside and the file is bit-exact). A frame with nothing in it keeps its
    /// top-left pixel, as a data window cannot be empty.
    pub fn of(
        window: DataWindow,
        width: usize,
        height: usize,
        beauty_rgba16f: Option<&[u8]>,
        layers: &[Layer],
    ) -> Rect {
        if window == DataWindow::Full || width == 0 {
            return Rect::full(width, height);
        }
        Rect::covered(width, beauty_rgba16f, layers).unwrap_or(Rect {
            width: 1.min(width),
            height: 1.min(height),
            ..Rect::full(width, height)
        })
    }

    /// The smallest rectangle of a `width`-wide frame holding every pixel whose beauty
    /// (when given) or any channel of `layers` is not zero; `None` when there is none.
    pub(super) fn covered(
        width: usize,
        beauty_rgba16f: Option<&[u8]>,
        layers: &[Layer],
    ) -> Option<Rect> {
        let mut bounds = Bounds::empty();
        if let Some(bytes) = beauty_rgba16f {
            // A row is read in place, from the left and from the right only up to its first
            // drawn pixel.
            for (y, row) in bytes.chunks_exact(width * 8).enumerate() {
                let Some(first) = first_drawn(row) else {
                    continue;
                };
                let last = last_drawn(row).unwrap_or(first);
                bounds.x0 = bounds.x0.min(first);
                bounds.x1 = bounds.x1.max(last);
                bounds.y0 = bounds.y0.min(y);
                bounds.y1 = bounds.y1.max(y);
            }
        }
        for (_, values) in layers.iter().flat_map(|layer| &layer.channels) {
            for (y, row) in values.chunks_exact(width).enumerate() {
                bounds.add_row(y, row, |v: f32| v.to_bits() != 0);
            }
        }
        (bounds.y0 <= bounds.y1).then(|| Rect {
            x: bounds.x0,
            y: bounds.y0,
            width: bounds.x1 + 1 - bounds.x0,
            height: bounds.y1 + 1 - bounds.y0,
        })
    }

    /// [`Rect::covered`] of a `width`-wide frame's beauty alone (`R16G16B16A16_SFLOAT`
    /// bytes), looking only inside `area`, outside which every pixel is 0: the first and
    /// the last drawn rows from the top and the bottom, then on the rows between only the
    /// columns left and right of the columns found so far.
    pub(super) fn covered_beauty(bytes: &[u8], width: usize, area: Rect) -> Option<Rect> {
        let row = |y: usize| {
            let start = (y * width + area.x) * 8;
            &bytes[start..start + area.width * 8]
        };
        let drawn = |y: usize| Some((y, first_drawn(row(y))?, last_drawn(row(y))?));
        let rows = area.y..area.y + area.height;
        let (y0, first0, last0) = rows.clone().find_map(drawn)?;
        let (y1, first1, last1) = rows.rev().find_map(drawn).unwrap_or((y0, first0, last0));
        let (mut x0, mut x1) = (first0.min(first1), last0.max(last1));
        for y in y0 + 1..y1 {
            let r = row(y);
            if let Some(f) = first_drawn(&r[..x0 * 8]) {
                x0 = f;
            }
            if let Some(l) = last_drawn(&r[(x1 + 1) * 8..]) {
                x1 += 1 + l;
            }
        }
        Some(Rect {
            x: area.x + x0,
            y: y0,
            width: x1 + 1 - x0,
            height: y1 + 1 - y0,
        })
    }

    /// The smallest rectangle holding both `self` and `other`.
    pub(super) fn union(self, other: Rect) -> Rect {
        let (x0, y0) = (self.x.min(other.x), self.y.min(other.y));
        let x1 = (self.x + self.width).max(other.x + other.width);
        let y1 = (self.y + self.height).max(other.y + other.height);
        Rect {
            x: x0,
            y: y0,
            width: x1 - x0,
            height: y1 - y0,
        }
    }

    /// The samples of this rectangle of a `width`-wide plane, row by row.
    pub fn crop<T: Copy>(&self, plane: &[T], width: usize) -> Vec<T> {
        let mut out = Vec::with_capacity(self.width * self.height);
        for y in self.y..self.y + self.height {
            let start = y * width + self.x;
            out.extend_from_slice(&plane[start..start + self.width]);
        }
        out
    }

    /// The beauty's `R, G, B, A` half floats (interleaved `R16G16B16A16_SFLOAT` bytes of a
    /// `width`-wide frame, as the GPU wrote them) in this rectangle, one plane per channel:
    /// the bits are moved, never converted.
    pub fn beauty_planes(&self, rgba16f: &[u8], width: usize) -> [Vec<f16>; 4] {
        let mut planes = [(); 4].map(|_| vec![f16::ZERO; self.width * self.height]);
        if self.width == 0 {
            return planes;
        }
        let [r, g, b, a] = &mut planes;
        let rows = r
            .chunks_exact_mut(self.width)
            .zip(g.chunks_exact_mut(self.width))
            .zip(b.chunks_exact_mut(self.width))
            .zip(a.chunks_exact_mut(self.width));
        for (y, (((r, g), b), a)) in (self.y..).zip(rows) {
            let start = (y * width + self.x) * 8;
            let src = &rgba16f[start..start + self.width * 8];
            for (i, p) in src.chunks_exact(8).enumerate() {
                let half = |c: usize| f16::from_bits(u16::from_le_bytes([p[c], p[c + 1]]));
                r[i] = half(0);
                g[i] = half(2);
                b[i] = half(4);
                a[i] = half(6);
            }
        }
        planes
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Frames of scattered drawn pixels: scanning only the area that holds them finds the
    /// window the whole-frame scan finds.
    #[test]
    fn the_beauty_window_inside_an_area_is_the_whole_scan_s() {
        let mut state = 9u32;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 17;
            state ^= state << 5;
            state
        };
        for _ in 0..300 {
            let (w, h) = (1 + next() as usize % 40, 1 + next() as usize % 30);
            let area = Rect {
                x: next() as usize % w,
                y: next() as usize % h,
                width: 0,
                height: 0,
            };
            let area = Rect {
                width: 1 + next() as usize % (w - area.x),
                height: 1 + next() as usize % (h - area.y),
                ..area
            };
            let mut bytes = vec![0u8; w * h * 8];
            for _ in 0..next() % 6 {
                let (x, y) = (
                    area.x + next() as usize % area.width,
                    area.y + next() as usize % area.height,
                );
                bytes[(y * w + x) * 8 + next() as usize % 8] = 1 + next() as u8 % 255;
            }
            assert_eq!(
                Rect::covered_beauty(&bytes, w, area),
                Rect::covered(w, Some(&bytes), &[]),
                "{w}x{h}, area {area:?}"
            );
        }
    }

    /// Every single drawn pixel (one bit of one of its bytes) of rows of 1 to 21 pixels,
    /// and two at once, are found from both sides.
    #[test]
    fn the_first_and_last_drawn_pixels_of_a_row_are_found_across_groups() {
        for width in 1..=21usize {
            assert_eq!(first_drawn(&vec![0u8; width * 8]), None);
            assert_eq!(last_drawn(&vec![0u8; width * 8]), None);
            for a in 0..width {
                for b in a..width {
                    let mut row = vec![0u8; width * 8];
                    row[a * 8 + (a + b) % 8] = 1 << (b % 8);
                    row[b * 8 + 7 - a % 8] |= 0x80;
                    assert_eq!(first_drawn(&row), Some(a), "width {width}, pixels {a} {b}");
                    assert_eq!(last_drawn(&row), Some(b), "width {width}, pixels {a} {b}");
                }
            }
        }
    }

    fn frame(width: usize, height: usize, lit: &[(usize, usize)]) -> Vec<u8> {
        let mut bytes = vec![0u8; width * height * 8];
        for (n, &(x, y)) in lit.iter().enumerate() {
            let i = (y * width + x) * 8;
            for c in 0..4 {
                let v = f16::from_f32((n * 4 + c + 1) as f32)
                    .to_bits()
                    .to_le_bytes();
                bytes[i + c * 2..i + c * 2 + 2].copy_from_slice(&v);
            }
        }
        bytes
    }

    #[test]
    fn the_covered_rectangle_is_the_smallest_holding_every_set_bit() {
        let bytes = frame(8, 6, &[(2, 1), (5, 4)]);
        let rect = Rect::of(DataWindow::Covered, 8, 6, Some(&bytes), &[]);
        assert_eq!(
            rect,
            Rect {
                x: 2,
                y: 1,
                width: 4,
                height: 4
            }
        );
        assert_eq!(
            Rect::of(DataWindow::Full, 8, 6, Some(&bytes), &[]),
            Rect::full(8, 6)
        );
        let mut negative_zero = vec![0u8; 8 * 6 * 8];
        negative_zero[(3 * 8 + 7) * 8 + 7] = 0x80;
        let rect = Rect::of(DataWindow::Covered, 8, 6, Some(&negative_zero), &[]);
        assert_eq!((rect.x, rect.y, rect.width, rect.height), (7, 3, 1, 1));
        let depth = Layer {
            name: "",
            channels: vec![("Z", {
                let mut z = vec![0.0; 48];
                z[0] = f32::INFINITY;
                z
            })],
        };
        let rect = Rect::of(DataWindow::Covered, 8, 6, Some(&bytes), &[depth]);
        assert_eq!((rect.x, rect.y, rect.width, rect.height), (0, 0, 6, 5));
        let empty = Rect::of(DataWindow::Covered, 8, 6, Some(&[0; 384]), &[]);
        assert_eq!((empty.width, empty.height), (1, 1));
    }

    #[test]
    fn planes_of_a_rectangle_keep_the_gpu_bits_in_place() {
        let bytes = frame(8, 6, &[(2, 1), (5, 4)]);
        let rect = Rect::of(DataWindow::Covered, 8, 6, Some(&bytes), &[]);
        let [r, g, b, a] = rect.beauty_planes(&bytes, 8);
        assert_eq!(r.len(), 16);
        assert_eq!(
            [r[0], g[0], b[0], a[0]].map(f16::to_f32),
            [1.0, 2.0, 3.0, 4.0]
        );
        assert_eq!(
            [r[15], g[15], b[15], a[15]].map(f16::to_f32),
            [5.0, 6.0, 7.0, 8.0]
        );
        assert!(r[1..15].iter().all(|v| v.to_bits() == 0));
        let plane: Vec<u32> = (0..48).collect();
        assert_eq!(rect.crop(&plane, 8)[..5], [10, 11, 12, 13, 18]);
    }
}
