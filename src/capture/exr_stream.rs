//! A frame's EXR written a block of rows at a time: each block's AOV and Cryptomatte samples
//! are made from the frame when the block is compressed, so no full-frame plane of any
//! channel exists at once. (A 1080p still with every AOV held about 370 MB of planes and
//! their half copies before; now a block's worth.) The file is byte for byte the one
//! [`super::write_exr_with_halves`] writes from whole planes.

use super::aov::{quiet_aov_layers, warn_missing, Aov, Layer};
use super::cryptomatte::{cryptomatte_layers, CryptoNames};
use super::data_window::{DataWindow, Rect};
use super::exr_layers::{exr_image, file_channels, finish_exr, ExrFormat, ExrHeader};
use crate::renderer::{Frame, GBufferData};
use anyhow::{Context, Result};
use exr::block::chunk::{Chunk, CompressedBlock, CompressedScanLineBlock};
use exr::block::writer::ChunksWriter;
use exr::prelude::*;
use std::ops::Range;
use std::path::Path;
use sumi_gbuffer::camera::DrawArea;

/// What a streamed file holds: the frame's beauty (its half floats as the GPU wrote them),
/// its AOVs and, with `crypto`, its Cryptomatte layers (the frame must have ids then).
pub struct StreamedExr<'a> {
    /// The frame, at the output size (no supersampling).
    pub frame: &'a Frame,
    /// The AOV layers to add.
    pub aovs: &'a [Aov],
    /// The names the Cryptomatte layers hash, when they are written.
    pub crypto: Option<&'a CryptoNames>,
}

impl StreamedExr<'_> {
    /// Whether the file holds the beauty alone (no AOV or Cryptomatte layer).
    fn beauty_only(&self) -> bool {
        self.aovs.is_empty() && self.crypto.is_none()
    }
}

/// Rows per band when finding the data window.
const SCAN_ROWS: usize = 16;

/// Rows `rows` of `frame` as a frame of their own (the same view, no display image).
fn band(frame: &Frame, rows: Range<usize>) -> Frame {
    let width = frame.width as usize;
    let span = |per_pixel: usize| rows.start * width * per_pixel..rows.end * width * per_pixel;
    let slice = |data: &[u8], per_pixel: usize| data.get(span(per_pixel)).unwrap_or(&[]).to_vec();
    let gbuffer = frame.gbuffer.as_ref().map(|g| GBufferData {
        targets: g.targets.iter().map(|t| slice(t, 4)).collect(),
        depth: g.depth.get(span(1)).unwrap_or(&[]).to_vec(),
        stencil: slice(&g.stencil, 1),
        emissive_factors: g.emissive_factors.clone(),
    });
    Frame {
        width: frame.width,
        height: rows.len() as u32,
        beauty_rgba16f: slice(&frame.beauty_rgba16f, 8),
        display: None,
        gbuffer,
        ids: frame
            .ids
            .as_ref()
            .map(|ids| ids.get(span(1)).unwrap_or(&[]).to_vec()),
        view: frame.view,
        lit: DrawArea::Whole,
        timings: Vec::new(),
    }
}

/// Rows `rows` of the file's content: the band's frame (for its beauty), its layers (AOVs,
/// then Cryptomatte) and the Cryptomatte header attributes (the same for every band).
fn band_layers(
    content: &StreamedExr<'_>,
    rows: Range<usize>,
) -> (Frame, Vec<Layer>, Vec<(String, String)>) {
    let part = band(content.frame, rows);
    let mut layers = quiet_aov_layers(&part, content.aovs);
    let mut attributes = Vec::new();
    if let (Some(names), Some(ids)) = (content.crypto, part.ids.as_ref()) {
        let width = part.width as usize;
        let (crypto, a) = cryptomatte_layers(ids, names, width, part.height as usize, 1);
        layers.extend(crypto);
        attributes = a;
    }
    (part, layers, attributes)
}

/// The data window of `content` as [`Rect::of`] finds it from whole planes, found a band
/// at a time. The first and the last band go first: when together they span the frame (any
/// layer that is not zero on background makes them), the rest is not looked at.
fn covered_rect(content: &StreamedExr<'_>, width: usize, height: usize) -> Rect {
    let full = Rect::full(width, height);
    if content.beauty_only() {
        // The frame's own pixels, without band copies, only where it can be drawn.
        let area = content.frame.lit.clamped((width as u32, height as u32));
        let covered = area.and_then(|(x, y, w, h)| {
            let area = Rect {
                x: x as usize,
                y: y as usize,
                width: w as usize,
                height: h as usize,
            };
            Rect::covered_beauty(&content.frame.beauty_rgba16f, width, area)
        });
        return covered.unwrap_or_else(|| first_pixel(full));
    }
    let mut bands: Vec<Range<usize>> = (0..height)
        .step_by(SCAN_ROWS)
        .map(|y| y..(y + SCAN_ROWS).min(height))
        .collect();
    if let Some(last) = bands.pop() {
        bands.insert(usize::from(!bands.is_empty()), last);
    }
    let mut found: Option<Rect> = None;
    for rows in bands {
        let (part, layers, _) = band_layers(content, rows.clone());
        let Some(r) = Rect::covered(width, Some(&part.beauty_rgba16f), &layers) else {
            continue;
        };
        let r = Rect {
            y: r.y + rows.start,
            ..r
        };
        let joined = found.map_or(r, |f| f.union(r));
        found = Some(joined);
        if joined == full {
            break;
        }
    }
    found.unwrap_or_else(|| first_pixel(full))
}

/// The data window of a frame with nothing in it: its first pixel (none if it has none).
fn first_pixel(full: Rect) -> Rect {
    Rect {
        width: 1.min(full.width),
        height: 1.min(full.height),
        ..full
    }
}

/// The uncompressed bytes of a block: `rows` x `cols` of the frame, each line holding every
/// channel's samples in the file's channel order (`order`: the index of each file channel
/// among the band's channels), native-endian as the `exr` crate takes them.
fn block_bytes(
    content: &StreamedExr<'_>,
    rows: Range<usize>,
    cols: Range<usize>,
    order: &[usize],
) -> Vec<u8> {
    let width = content.frame.width as usize;
    if content.beauty_only() {
        return beauty_block_bytes(&content.frame.beauty_rgba16f, width, rows, cols, order);
    }
    let (part, layers, _) = band_layers(content, rows.clone());
    let rect = Rect {
        x: cols.start,
        y: 0,
        width: cols.len(),
        height: rows.len(),
    };
    let channels = file_channels(rect, width, Some(&part.beauty_rgba16f), &layers, false);
    let mut bytes = Vec::new();
    for line in 0..rows.len() {
        let samples = line * cols.len()..(line + 1) * cols.len();
        for &c in order {
            match &channels[c].sample_data {
                FlatSamples::F16(v) => {
                    bytes.extend(v[samples.clone()].iter().flat_map(|h| h.to_ne_bytes()));
                }
                FlatSamples::F32(v) => {
                    bytes.extend(v[samples.clone()].iter().flat_map(|f| f.to_ne_bytes()));
                }
                FlatSamples::U32(v) => {
                    bytes.extend(v[samples.clone()].iter().flat_map(|u| u.to_ne_bytes()));
                }
            }
        }
    }
    bytes
}

/// Rows made at once for blocks of fewer lines (RLE and uncompressed blocks are one line
/// each), so the layers of those rows are decoded once, not once per line.
const BAND_ROWS: usize = 16;

/// The block bytes of the rows last made together ([`block_bytes`] of `rows`).
#[derive(Default)]
struct Band {
    rows: Range<usize>,
    bytes: Vec<u8>,
}

impl Band {
    /// The bytes of `rows` (inside the band): whole lines, each holding every channel.
    fn lines(&self, rows: Range<usize>) -> &[u8] {
        let line = self.bytes.len() / self.rows.len().max(1);
        let start = (rows.start - self.rows.start) * line;
        &self.bytes[start..start + rows.len() * line]
    }
}

/// [`block_bytes`] of a file holding the beauty alone, straight from the GPU's interleaved
/// `R16G16B16A16_SFLOAT` bytes (`order`: the beauty channel, 0..4 = R, G, B, A, of each file
/// channel): the same bits, moved once.
fn beauty_block_bytes(
    rgba16f: &[u8],
    width: usize,
    rows: Range<usize>,
    cols: Range<usize>,
    order: &[usize],
) -> Vec<u8> {
    let mut bytes = vec![0u8; rows.len() * cols.len() * order.len() * 2];
    let mut out = bytes.chunks_exact_mut(cols.len() * 2);
    for y in rows {
        let line = &rgba16f[(y * width + cols.start) * 8..(y * width + cols.end) * 8];
        for (&c, samples) in order.iter().zip(out.by_ref()) {
            for (sample, pixel) in samples.chunks_exact_mut(2).zip(line.chunks_exact(8)) {
                let bits = u16::from_le_bytes([pixel[2 * c], pixel[2 * c + 1]]);
                sample.copy_from_slice(&bits.to_ne_bytes());
            }
        }
    }
    bytes
}

/// Writes `content` as one EXR image (the beauty's `R, G, B, A` half floats, the AOV and
/// Cryptomatte layers) to `path`, atomically, stored as `format` says (half floats but for
/// depth and ids: `format.float` is for [`super::write_exr_layers`]), making each block's
/// samples from the frame as it goes.
pub fn write_exr_streamed(
    path: &Path,
    content: &StreamedExr<'_>,
    format: ExrFormat,
    header: &ExrHeader,
) -> Result<()> {
    let (width, height) = (content.frame.width as usize, content.frame.height as usize);
    warn_missing(content.frame, content.aovs);
    // The first row gives the channel list (a band of no rows would lose the layers whose
    // targets it cannot tell were read back) and the Cryptomatte attributes.
    let (part, layers, crypto_attributes) = band_layers(content, 0..1.min(height));
    let mut header = header.clone();
    header.attributes.extend(crypto_attributes);
    let rect = match format.window {
        DataWindow::Full => Rect::full(width, height),
        DataWindow::Covered if width == 0 => Rect::full(width, height),
        DataWindow::Covered => covered_rect(content, width, height),
    };
    let empty = Rect { height: 0, ..rect };
    let channels = file_channels(empty, width, Some(&part.beauty_rgba16f), &layers, false);
    let names: Vec<Text> = channels.iter().map(|c| c.name.clone()).collect();
    let image = exr_image(rect, (width, height), channels, format, &header);
    let headers = image.write().non_parallel().infer_meta_data();
    let order: Vec<usize> = headers[0]
        .channels
        .list
        .iter()
        .filter_map(|c| names.iter().position(|n| *n == c.name))
        .collect();
    let mut file = std::io::Cursor::new(Vec::new());
    exr::block::write(&mut file, headers, true, |meta, chunks| {
        let mut band = Band::default();
        let beauty_only = content.beauty_only();
        let rle =
            format.compression == super::ExrCompression::Rle && cfg!(target_endian = "little");
        if rle && beauty_only {
            // Each one-line block compressed straight from the GPU's pixels.
            let mut scratch = Vec::new();
            for (index, block) in meta.enumerate_ordered_header_block_indices() {
                super::courtesy::block_made();
                let (x, y) = (
                    rect.x + block.pixel_position.x(),
                    rect.y + block.pixel_position.y(),
                );
                let (w, h) = (block.pixel_size.width(), block.pixel_size.height());
                let start = (y * width + x) * 8;
                let raw = || block_bytes(content, y..y + h, x..x + w, &order);
                // RLE blocks are one line; a taller one goes through its block bytes.
                let (compressed, bytes) = if h == 1 {
                    let line = &content.frame.beauty_rgba16f[start..start + w * 8];
                    let line = super::exr_rle::compress_rgba16f_line(line, &order, &mut scratch);
                    (line, None)
                } else {
                    let bytes = raw();
                    (super::exr_rle::compress(&bytes), Some(bytes))
                };
                let pixels = if compressed.len() < w * h * order.len() * 2 {
                    compressed
                } else {
                    bytes.unwrap_or_else(raw)
                };
                chunks.write_chunk(index, rle_chunk(block.layer, y, pixels)?)?;
            }
            return Ok(());
        }
        let blocks = meta.collect_ordered_block_data(|index| {
            super::courtesy::block_made();
            let (x, y) = (
                rect.x + index.pixel_position.x(),
                rect.y + index.pixel_position.y(),
            );
            let (w, h) = (index.pixel_size.width(), index.pixel_size.height());
            if h >= BAND_ROWS || beauty_only {
                return block_bytes(content, y..y + h, x..x + w, &order);
            }
            if !(band.rows.start <= y && y + h <= band.rows.end) {
                let end = (y + BAND_ROWS).min(rect.y + rect.height).max(y + h);
                band = Band {
                    bytes: block_bytes(content, y..end, x..x + w, &order),
                    rows: y..end,
                };
            }
            band.lines(y..y + h).to_vec()
        });
        if !rle {
            return chunks
                .on_progress(|_| ())
                .compress_all_blocks_sequential(&meta, blocks);
        }
        // RLE through `exr_rle` (the crate's bytes, faster); stored raw when that is not
        // smaller, as the crate does.
        for (index, block) in blocks {
            let compressed = super::exr_rle::compress(&block.data);
            let pixels = if compressed.len() < block.data.len() {
                compressed
            } else {
                block.data
            };
            let y = rect.y + block.index.pixel_position.y();
            chunks.write_chunk(index, rle_chunk(block.index.layer, y, pixels)?)?;
        }
        Ok(())
    })
    .map_err(super::exr_error)
    .with_context(|| format!("{}: cannot write OpenEXR", path.display()))?;
    finish_exr(path, file.into_inner())
}

/// The scan-line chunk of layer `layer` whose block starts at row `y` and holds `pixels`
/// (RLE-compressed, or raw where that is not smaller).
fn rle_chunk(layer: usize, y: usize, pixels: Vec<u8>) -> exr::error::Result<Chunk> {
    Ok(Chunk {
        layer_index: layer,
        compressed_block: CompressedBlock::ScanLine(CompressedScanLineBlock {
            y_coordinate: i32::try_from(y)
                .map_err(|_| exr::error::Error::Invalid("block position".into()))?,
            compressed_pixels_le: pixels,
        }),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::capture::cryptomatte::cryptomatte_layers;
    use crate::capture::{write_exr_with_halves, ExrCompression};
    use glam::Vec3;
    use sumi_gbuffer::camera::View;

    /// A small deterministic pseudo-random sequence (xorshift).
    fn noise(seed: u32) -> impl FnMut() -> u32 {
        let mut x = seed | 1;
        move || {
            x ^= x << 13;
            x ^= x >> 17;
            x ^= x << 5;
            x
        }
    }

    /// A `width` x `height` frame whose pixels in columns 3..width-5 and rows 4..height-2
    /// hold random beauty values, G-buffer texels, depths and ids; the rest is background.
    fn frame(width: u32, height: u32) -> Frame {
        let mut next = noise(7);
        let n = (width * height) as usize;
        let covered = |i: usize| {
            let (x, y) = (i % width as usize, i / width as usize);
            x >= 3 && x < width as usize - 5 && y >= 4 && y < height as usize - 2
        };
        let mut beauty = vec![0u8; n * 8];
        let mut depth = vec![1.0f32; n];
        let mut ids = vec![[0u32; 3]; n];
        let mut targets: Vec<Vec<u8>> = (0..6).map(|_| vec![0u8; n * 4]).collect();
        for i in (0..n).filter(|&i| covered(i)) {
            for c in 0..4 {
                let v = half::f16::from_f32((next() % 1000) as f32 / 500.0 + 0.01);
                beauty[i * 8 + c * 2..i * 8 + c * 2 + 2].copy_from_slice(&v.to_le_bytes());
            }
            depth[i] = (next() % 1000) as f32 / 1001.0;
            ids[i] = [next() % 3 + 1, next() % 5, next() % 4 + 1];
            for t in &mut targets {
                t[i * 4..i * 4 + 4].copy_from_slice(&next().to_le_bytes());
            }
        }
        Frame {
            width,
            height,
            beauty_rgba16f: beauty,
            display: None,
            gbuffer: Some(GBufferData {
                targets,
                depth,
                stencil: Vec::new(),
                emissive_factors: vec![Vec3::new(1.0, 0.5, 0.25); 4],
            }),
            ids: Some(ids),
            view: View::look_at(Vec3::new(0.0, 1.0, 3.0), Vec3::ZERO, 0.6, width, height),
            lit: DrawArea::Whole,
            timings: Vec::new(),
        }
    }

    fn names() -> CryptoNames {
        CryptoNames {
            materials: (0..4).map(|i| format!("material {i}")).collect(),
            objects: vec!["body".into(), "hair".into(), "body".into()],
        }
    }

    fn header() -> ExrHeader {
        ExrHeader {
            world_to_camera: [0.5; 16],
            world_to_ndc: [0.25; 16],
            settings: "renderer=test".into(),
            attributes: vec![("note".into(), "streamed".into())],
        }
    }

    /// The file the whole-plane writer makes of `frame`: every AOV and (when `aovs` has
    /// them) Cryptomatte layer decoded over the whole frame first.
    fn whole_planes(path: &Path, frame: &Frame, aovs: &[Aov], format: ExrFormat) {
        let mut header = header();
        let mut layers = crate::capture::aov_layers(frame, aovs);
        let (w, h) = (frame.width as usize, frame.height as usize);
        if aovs.contains(&Aov::Cryptomatte) {
            let (crypto, attributes) =
                cryptomatte_layers(frame.ids.as_deref().unwrap_or(&[]), &names(), w, h, 1);
            layers.extend(crypto);
            header.attributes.extend(attributes);
        }
        write_exr_with_halves(
            path,
            frame.width,
            frame.height,
            Some(&frame.beauty_rgba16f),
            &layers,
            format,
            &header,
        )
        .unwrap();
    }

    #[test]
    fn streamed_files_are_the_whole_plane_files_byte_for_byte() {
        let dir = std::env::temp_dir().join(format!("sumi-exr-stream-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        // 37 rows: ZIP's and PIZ's blocks of 16 and 32 lines end with a partial one.
        let frame = frame(29, 37);
        let names = names();
        // The last: the beauty alone, whose blocks are made straight from its bytes.
        let aov_sets: [&[Aov]; 3] = [&Aov::ALL, &[Aov::Normal, Aov::Albedo], &[]];
        for aovs in aov_sets {
            for compression in [
                ExrCompression::None,
                ExrCompression::Rle,
                ExrCompression::Zip,
                ExrCompression::Piz,
            ] {
                for window in [DataWindow::Covered, DataWindow::Full] {
                    let format = ExrFormat {
                        float: false,
                        compression,
                        window,
                    };
                    let (a, b) = (dir.join("whole.exr"), dir.join("streamed.exr"));
                    whole_planes(&a, &frame, aovs, format);
                    let content = StreamedExr {
                        frame: &frame,
                        aovs,
                        crypto: aovs.contains(&Aov::Cryptomatte).then_some(&names),
                    };
                    write_exr_streamed(&b, &content, format, &header()).unwrap();
                    let (a, b) = (std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
                    assert!(
                        a == b,
                        "{aovs:?} {compression:?} {window:?}: {} against {} bytes",
                        a.len(),
                        b.len()
                    );
                }
            }
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_covered_window_is_found_band_by_band() {
        let frame = frame(29, 37);
        let content = StreamedExr {
            frame: &frame,
            aovs: &[Aov::Normal],
            crypto: None,
        };
        // Columns 3..24 and rows 4..35 are covered; the normal is 0 on background.
        let rect = covered_rect(&content, 29, 37);
        assert_eq!((rect.x, rect.y, rect.width, rect.height), (3, 4, 21, 31));
        // The beauty alone is scanned in place, to the same window.
        let beauty = StreamedExr {
            aovs: &[],
            ..content
        };
        assert_eq!(covered_rect(&beauty, 29, 37), rect);
        let everything = StreamedExr {
            aovs: &[Aov::Material],
            ..content
        };
        assert_eq!(covered_rect(&everything, 29, 37), Rect::full(29, 37));
    }
}
