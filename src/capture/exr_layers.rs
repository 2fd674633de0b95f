//! Multi-layer OpenEXR output: the beauty and AOV layers, half or float, a chosen
//! compression, the camera matrices and the render settings in the header.

use super::aov::Layer;
use super::data_window::{DataWindow, Rect};
use super::exr_header_order::sort_header_attributes;
use super::write_atomically;
use anyhow::{Context, Result};
use exr::prelude::*;
use half::slice::HalfFloatSliceExt;
use std::path::Path;

/// How the EXR samples are stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ExrCompression {
    /// No compression (fastest to write).
    None,
    /// Run-length encoding (lossless; the default: the cheapest compression to write, a
    /// quarter of ZIP's time for files about 1.6 times ZIP's size).
    #[default]
    Rle,
    /// ZIP over 16 scan lines (the smallest files of these, lossless).
    Zip,
    /// PIZ wavelet (lossless, good on noisy images).
    Piz,
}

impl ExrCompression {
    fn exr(self) -> Compression {
        match self {
            ExrCompression::None => Compression::Uncompressed,
            ExrCompression::Rle => Compression::RLE,
            ExrCompression::Zip => Compression::ZIP16,
            ExrCompression::Piz => Compression::PIZ,
        }
    }
}

/// What goes into the header besides the pixels.
#[derive(Debug, Clone, PartialEq)]
pub struct ExrHeader {
    /// World to camera (glam column-major = Imath row-vector order, `worldToCamera`).
    pub world_to_camera: [f32; 16],
    /// World to clip (`worldToNDC`).
    pub world_to_ndc: [f32; 16],
    /// Render settings, one `key=value` per line (the `comments` attribute).
    pub settings: String,
    /// Further text attributes (name, value), such as Cryptomatte's manifests; the header's
    /// attributes are written sorted by name, so files are the same byte for byte between
    /// runs.
    pub attributes: Vec<(String, String)>,
}

/// Whether a layer's channels are stored as 32-bit floats whatever the format says: ids
/// (exact above 2048) and Cryptomatte's float-encoded hashes.
fn always_float(layer: &str) -> bool {
    layer.starts_with("Crypto") || matches!(layer, "object" | "bone")
}

/// How an EXR file stores its samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ExrFormat {
    /// 32-bit float channels instead of half (depth `Z` is always 32-bit float).
    pub float: bool,
    /// The compression.
    pub compression: ExrCompression,
    /// The part of the frame the samples cover.
    pub window: DataWindow,
}

/// Writes `layers` (all `width` x `height`) as one EXR image whose channels carry the
/// conventional layer prefixes (`R`, `G`, `B`, `A`, `Z`, `albedo.R`, `N.X`, ...), as
/// compositors expect, atomically, stored as `format` says.
///
/// Header: the standard `worldToCamera` and `worldToNDC` attributes (Imath row-vector
/// convention; NDC is sumi's Vulkan clip space: y down, depth 0..1), `software` and the
/// render settings as the standard `comments` text, and `header.attributes`; attributes are
/// sorted by name after writing (the crate keeps custom ones in a hash map, whose order
/// would make the bytes differ between runs). The display window is the whole frame; the data window is the whole frame or the
/// rectangle [`DataWindow::Covered`] finds.
pub fn write_exr_layers(
    path: &Path,
    width: u32,
    height: u32,
    layers: &[Layer],
    format: ExrFormat,
    header: &ExrHeader,
) -> Result<()> {
    write_exr_with_halves(path, width, height, None, layers, format, header)
}

/// Like [`write_exr_layers`], with the beauty's `R, G, B, A` given ahead of `layers` as the
/// GPU wrote them (`R16G16B16A16_SFLOAT` bytes, row-major): the half floats go to the file
/// unconverted, and only those inside the data window are touched.
pub fn write_exr_with_halves(
    path: &Path,
    width: u32,
    height: u32,
    rgba16f: Option<&[u8]>,
    layers: &[Layer],
    format: ExrFormat,
    header: &ExrHeader,
) -> Result<()> {
    let (full_width, full_height) = (width as usize, height as usize);
    let rect = Rect::of(format.window, full_width, full_height, rgba16f, layers);
    let channels = file_channels(rect, full_width, rgba16f, layers, format.float);
    let image = exr_image(rect, (full_width, full_height), channels, format, header);
    let mut bytes = std::io::Cursor::new(Vec::new());
    image
        .write()
        .non_parallel()
        .to_buffered(&mut bytes)
        .map_err(super::exr_error)
        .with_context(|| format!("{}: cannot write OpenEXR", path.display()))?;
    finish_exr(path, bytes.into_inner())
}

/// The file's channels: the beauty's `R, G, B, A` half floats (when given) and then every
/// channel of `layers`, named with their layer prefix, stored as half floats unless `float`
/// or [`stored_as_float`] says otherwise, with their samples cropped to `rect` of a frame
/// `full_width` wide.
pub(super) fn file_channels(
    rect: Rect,
    full_width: usize,
    rgba16f: Option<&[u8]>,
    layers: &[Layer],
    float: bool,
) -> SmallVec<[AnyChannel<FlatSamples>; 4]> {
    let halves = rgba16f.into_iter().flat_map(|bytes| {
        ["R", "G", "B", "A"]
            .into_iter()
            .zip(rect.beauty_planes(bytes, full_width))
            .map(|(name, plane)| AnyChannel::new(name, FlatSamples::F16(plane)))
    });
    halves
        .chain(layers.iter().flat_map(|layer| {
            layer.channels.iter().map(move |(name, values)| {
                let values = rect.crop(values, full_width);
                let samples = if stored_as_float(layer.name, name, float) {
                    FlatSamples::F32(values)
                } else {
                    let mut halves = vec![f16::ZERO; values.len()];
                    halves.convert_from_f32_slice(&values);
                    FlatSamples::F16(halves)
                };
                AnyChannel::new(channel_name(layer.name, name).as_str(), samples)
            })
        }))
        .collect()
}

/// The file name of channel `channel` of layer `layer` (`albedo.R`; the main layer's bare).
pub(super) fn channel_name(layer: &str, channel: &str) -> String {
    if layer.is_empty() {
        channel.to_string()
    } else {
        format!("{layer}.{channel}")
    }
}

/// Whether channel `channel` of layer `layer` is stored as 32-bit float: all of them in a
/// `float` file, else depth `Z` and the layers [`always_float`] names.
pub(super) fn stored_as_float(layer: &str, channel: &str, float: bool) -> bool {
    float || channel == "Z" && layer.is_empty() || always_float(layer)
}

/// The one-layer image of `channels` (covering `rect` of a `full` frame) with `header`'s
/// attributes, encoded as `format` says.
pub(super) fn exr_image(
    rect: Rect,
    full: (usize, usize),
    channels: SmallVec<[AnyChannel<FlatSamples>; 4]>,
    format: ExrFormat,
    header: &ExrHeader,
) -> Image<exr::image::Layer<AnyChannels<FlatSamples>>> {
    let encoding = Encoding {
        compression: format.compression.exr(),
        ..Encoding::SMALL_LOSSLESS
    };
    let attributes = LayerAttributes {
        layer_position: Vec2(rect.x as i32, rect.y as i32),
        world_to_camera: Some(header.world_to_camera),
        world_to_normalized_device: Some(header.world_to_ndc),
        comments: Some(Text::from(header.settings.as_str())),
        software_name: Some(Text::from(concat!("sumi ", env!("CARGO_PKG_VERSION")))),
        other: header
            .attributes
            .iter()
            .map(|(k, v)| {
                (
                    Text::from(k.as_str()),
                    AttributeValue::Text(Text::from(v.as_str())),
                )
            })
            .collect(),
        ..LayerAttributes::default()
    };
    let layer = exr::image::Layer::new(
        (rect.width, rect.height),
        attributes,
        encoding,
        AnyChannels::sort(channels),
    );
    Image::new(
        ImageAttributes::new(IntegerBounds::from_dimensions(full)),
        layer,
    )
}

/// Orders the header attributes of the encoded file `bytes` and writes it to `path`
/// atomically.
pub(super) fn finish_exr(path: &Path, mut bytes: Vec<u8>) -> Result<()> {
    sort_header_attributes(&mut bytes)
        .with_context(|| format!("{}: ordering the EXR header", path.display()))?;
    write_atomically(path, |out| {
        use std::io::Write;
        out.write_all(&bytes)
            .with_context(|| format!("{}: cannot write OpenEXR", path.display()))
    })
}
