//! glTF buffers: the GLB BIN chunk, `data:` URIs or files next to the model, each checked
//! against its declared `byteLength`.

use super::{label, Ctx};
use crate::scene::SceneError;
use gltf::json;
use std::borrow::Cow;

/// The bytes of every buffer of `root`, in order, each exactly `byteLength` long. All
/// buffers together may declare at most `max_file_bytes` (checked before any is read: many
/// buffer entries naming one file would otherwise read it again and again).
pub(crate) fn resolve<'a>(
    root: &json::Root,
    bin: Option<&'a [u8]>,
    ctx: &Ctx,
) -> Result<Vec<Cow<'a, [u8]>>, SceneError> {
    let total = root
        .buffers
        .iter()
        .try_fold(0u64, |sum, b| sum.checked_add(b.byte_length.0))
        .filter(|&sum| sum <= ctx.limits.max_file_bytes);
    if total.is_none() {
        return Err(ctx.too_large(format!(
            "the {} buffers declare more bytes together than the limit (max_file_bytes) of {}",
            root.buffers.len(),
            ctx.limits.max_file_bytes
        )));
    }
    let mut out = Vec::with_capacity(root.buffers.len());
    for (i, buffer) in root.buffers.iter().enumerate() {
        let what = label("buffer", i, buffer.name.as_deref());
        let declared = usize::try_from(buffer.byte_length.0)
            .ok()
            .filter(|&n| n as u64 <= ctx.limits.max_file_bytes)
            .ok_or_else(|| {
                ctx.too_large(format!(
                    "{what}: byteLength {} is over the limit (max_file_bytes) of {}",
                    buffer.byte_length.0, ctx.limits.max_file_bytes
                ))
            })?;
        let data: Cow<'a, [u8]> = match (&buffer.uri, i, bin) {
            (Some(uri), _, _) => Cow::Owned(ctx.origin.read_uri(uri, ctx.limits)?),
            (None, 0, Some(bin)) => Cow::Borrowed(bin),
            (None, 0, None) => {
                return Err(ctx.content(format!(
                    "{what} has no uri and the file has no GLB BIN chunk"
                )))
            }
            (None, _, _) => return Err(ctx.content(format!("{what} has no uri"))),
        };
        if data.len() < declared {
            return Err(ctx.content(format!(
                "{what}: the data is {} bytes, shorter than its byteLength {declared}",
                data.len()
            )));
        }
        out.push(match data {
            Cow::Borrowed(b) => Cow::Borrowed(&b[..declared]),
            Cow::Owned(mut v) => {
                v.truncate(declared);
                Cow::Owned(v)
            }
        });
    }
    Ok(out)
}

/// The bytes of buffer view `index`, checked against its buffer, and its byte stride.
pub(crate) fn view<'b>(
    root: &json::Root,
    buffers: &'b [Cow<'_, [u8]>],
    index: usize,
    ctx: &Ctx,
) -> Result<(&'b [u8], Option<usize>), SceneError> {
    let view = root
        .buffer_views
        .get(index)
        .ok_or_else(|| ctx.content(format!("buffer view {index} does not exist")))?;
    let what = label("buffer view", index, view.name.as_deref());
    let buffer = buffers.get(view.buffer.value()).ok_or_else(|| {
        ctx.content(format!(
            "{what} names buffer {}, which does not exist",
            view.buffer.value()
        ))
    })?;
    let offset = view.byte_offset.map_or(0, |o| o.0);
    let length = view.byte_length.0;
    let end = offset.checked_add(length);
    match end {
        Some(end) if end <= buffer.len() as u64 => {
            // Both fit in usize: they are at most the buffer's length.
            let bytes = &buffer[offset as usize..end as usize];
            Ok((bytes, view.byte_stride.map(|s| s.0)))
        }
        _ => Err(ctx.content(format!(
            "{what}: byteOffset {offset} + byteLength {length} is past the end of buffer {} \
             ({} bytes)",
            view.buffer.value(),
            buffer.len()
        ))),
    }
}
