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
            let mut pixels = Vec::with_capacity(width);
            for (y, row) in bytes.chunks_exact(width * 8).enumerate() {
                pixels.clear();
                pixels.extend(
                    row.chunks_exact(8).map(|p| {
                        u64::from_ne_bytes([p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7]])
                    }),
                );
                bounds.add_row(y, &pixels, |p| p != 0);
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
