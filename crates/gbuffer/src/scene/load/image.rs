//! Image decoding to RGBA8, with the dimensions checked against the caps before decoding.

use super::{buffers, Ctx};
use crate::scene::{ImageData, Limits, SceneError};
use gltf::json;
use std::borrow::Cow;
use std::collections::HashMap;
use std::io::Cursor;
use std::path::Path;

/// Decodes `bytes` (PNG or JPEG) named `name`; `holder` is the file that holds or names it.
/// `decoded` is the RGBA8 bytes of the images decoded before it, checked with this one's
/// against `limits.max_image_bytes` before decoding.
pub(crate) fn decode(
    bytes: &[u8],
    name: &str,
    holder: &Path,
    limits: &Limits,
    decoded: u64,
) -> Result<ImageData, SceneError> {
    let image_error = |problem: String| SceneError::Image {
        path: holder.to_path_buf(),
        what: name.to_string(),
        problem,
    };
    let reader = || {
        ::image::ImageReader::new(Cursor::new(bytes))
            .with_guessed_format()
            .map_err(|e| image_error(e.to_string()))
    };
    let probe = reader()?;
    if probe.format().is_none() {
        return Err(image_error(
            "unknown format (PNG and JPEG are supported)".into(),
        ));
    }
    let (width, height) = probe
        .into_dimensions()
        .map_err(|e| image_error(e.to_string()))?;
    if width > limits.max_image_side || height > limits.max_image_side {
        return Err(SceneError::TooLarge {
            path: holder.to_path_buf(),
            problem: format!(
                "{name} is {width}x{height}, the limit (max_image_side) is {}",
                limits.max_image_side
            ),
        });
    }
    let total = (u64::from(width) * u64::from(height) * 4).saturating_add(decoded);
    if total > limits.max_image_bytes {
        return Err(SceneError::TooLarge {
            path: holder.to_path_buf(),
            problem: format!(
                "{name} ({width}x{height}) brings the decoded images to {total} bytes, the \
                 limit (max_image_bytes) is {}",
                limits.max_image_bytes
            ),
        });
    }
    if width == 0 || height == 0 {
        return Err(image_error(format!("empty image ({width}x{height})")));
    }
    let mut decoder = reader()?;
    let mut caps = ::image::Limits::default();
    caps.max_image_width = Some(limits.max_image_side);
    caps.max_image_height = Some(limits.max_image_side);
    decoder.limits(caps);
    let decoded = decoder.decode().map_err(|e| image_error(e.to_string()))?;
    let rgba = decoded.into_rgba8();
    Ok(ImageData {
        name: name.to_string(),
        width: rgba.width(),
        height: rgba.height(),
        rgba8: rgba.into_raw(),
    })
}

/// Where an image's bytes come from: images with the same source decode once.
#[derive(PartialEq, Eq, Hash)]
enum Source<'r> {
    Uri(&'r str),
    View(usize),
}

/// Decodes every image of the document, in order. An image whose source (URI or buffer
/// view) an earlier image has is a copy of it, not decoded again; copies count against
/// `max_image_bytes` too.
pub(crate) fn decode_gltf_images(
    root: &json::Root,
    buffers: &[Cow<'_, [u8]>],
    ctx: &Ctx,
) -> Result<Vec<ImageData>, SceneError> {
    let mut out: Vec<ImageData> = Vec::with_capacity(root.images.len());
    let mut decoded = 0u64;
    let mut first_of: HashMap<Source, usize> = HashMap::new();
    for (i, image) in root.images.iter().enumerate() {
        let shown = image.name.clone().or_else(|| {
            image
                .uri
                .as_deref()
                .filter(|u| !u.starts_with("data:"))
                .map(|u| u.rsplit('/').next().unwrap_or(u).to_string())
        });
        let name = super::label("image", i, shown.as_deref());
        let source = match (&image.uri, image.buffer_view) {
            (Some(uri), _) => Some(Source::Uri(uri.as_str())),
            (None, Some(view)) => Some(Source::View(view.value())),
            (None, None) => None,
        };
        if let Some(&first) = source.as_ref().and_then(|s| first_of.get(s)) {
            let copy = &out[first];
            let total = decoded.saturating_add(copy.rgba8.len() as u64);
            if total > ctx.limits.max_image_bytes {
                return Err(ctx.too_large(format!(
                    "{name} (a copy of image {first}) brings the decoded images to {total} \
                     bytes, the limit (max_image_bytes) is {}",
                    ctx.limits.max_image_bytes
                )));
            }
            let image = ImageData {
                name: name.clone(),
                ..copy.clone()
            };
            decoded = total;
            out.push(image);
            continue;
        }
        let bytes: Cow<[u8]> = match (&image.uri, image.buffer_view) {
            (Some(uri), _) => Cow::Owned(ctx.origin.read_uri(uri, ctx.limits)?),
            (None, Some(view)) => Cow::Borrowed(buffers::view(root, buffers, view.value(), ctx)?.0),
            (None, None) => {
                return Err(ctx.content(format!("{name} has neither a uri nor a bufferView")))
            }
        };
        let image = decode(&bytes, &name, ctx.path, ctx.limits, decoded)?;
        decoded += image.rgba8.len() as u64;
        if let Some(source) = source {
            first_of.insert(source, out.len());
        }
        out.push(image);
    }
    Ok(out)
}
