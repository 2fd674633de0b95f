//! GLB (binary glTF, also VRM) framing: a checked split into the JSON and BIN chunks.
//!
//! Done here rather than by the `gltf` crate, whose header parser subtracts the header size
//! from the declared length without a check.

use crate::scene::SceneError;
use std::path::Path;

const MAGIC: &[u8; 4] = b"glTF";
const CHUNK_JSON: u32 = 0x4E4F_534A;
const CHUNK_BIN: u32 = 0x004E_4942;

/// The chunks of a GLB file.
pub(crate) struct Glb<'a> {
    /// The JSON chunk.
    pub json: &'a [u8],
    /// The BIN chunk, if any.
    pub bin: Option<&'a [u8]>,
}

/// Whether `data` starts like a GLB file.
pub(crate) fn is_glb(data: &[u8]) -> bool {
    data.starts_with(MAGIC) || (!data.is_empty() && MAGIC.starts_with(data))
}

fn u32_at(data: &[u8], at: usize) -> Option<u32> {
    let bytes = data.get(at..at.checked_add(4)?)?;
    Some(u32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]))
}

/// Splits a GLB file into its chunks, checking every length.
pub(crate) fn split<'a>(data: &'a [u8], path: &Path) -> Result<Glb<'a>, SceneError> {
    let format = |problem: String| SceneError::Format {
        path: path.to_path_buf(),
        problem: format!("GLB: {problem}"),
    };
    let (Some(version), Some(length)) = (u32_at(data, 4), u32_at(data, 8)) else {
        return Err(format(format!(
            "truncated header ({} bytes, 12 needed)",
            data.len()
        )));
    };
    if version != 2 {
        return Err(format(format!("version {version}, only 2 is supported")));
    }
    let length = length as usize;
    if length < 12 {
        return Err(format(format!("header length {length} is below 12")));
    }
    if length > data.len() {
        return Err(format(format!(
            "truncated: the header says {length} bytes, the file has {}",
            data.len()
        )));
    }
    let data = &data[..length];
    let mut at = 12usize;
    let mut json = None;
    let mut bin = None;
    let mut index = 0usize;
    while at < data.len() {
        let (Some(chunk_length), Some(chunk_type)) = (u32_at(data, at), u32_at(data, at + 4))
        else {
            return Err(format(format!("truncated header of chunk {index}")));
        };
        let start = at + 8;
        let end = start
            .checked_add(chunk_length as usize)
            .filter(|&end| end <= data.len())
            .ok_or_else(|| {
                format(format!(
                    "truncated: chunk {index} declares {chunk_length} bytes, {} remain",
                    data.len().saturating_sub(start)
                ))
            })?;
        let chunk = &data[start..end];
        match (index, chunk_type) {
            (0, CHUNK_JSON) => json = Some(chunk),
            (0, other) => {
                return Err(format(format!(
                    "the first chunk must be JSON, found type {other:#010x}"
                )))
            }
            (1, CHUNK_BIN) => bin = Some(chunk),
            // Unknown chunks are skipped, as the glTF spec asks.
            _ => {}
        }
        // Chunks are 4-byte aligned; a file may omit the final padding.
        at = end.saturating_add(3) & !3;
        index += 1;
    }
    let json = json.ok_or_else(|| format("no JSON chunk".into()))?;
    Ok(Glb { json, bin })
}
