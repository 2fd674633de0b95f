//! Deterministic EXR headers: the exr crate writes custom attributes in its hash map's
//! order, which changes between processes, so files with custom attributes (Cryptomatte's)
//! would differ byte for byte between two runs of the same frame. This sorts the header's
//! attributes by name in place after writing. The header keeps its length, so the chunk
//! offset table that follows it stays valid.

use anyhow::{bail, Result};

/// Flag of the version field marking a multi-part file.
const MULTIPART: u32 = 0x1000;

/// Length of a NUL-terminated string at the start of `bytes` (without the NUL).
fn c_str(bytes: &[u8]) -> Result<usize> {
    bytes
        .iter()
        .position(|&b| b == 0)
        .ok_or_else(|| anyhow::anyhow!("EXR header: unterminated name"))
}

/// Sorts the attributes of the single-part EXR in `file` by name.
pub fn sort_header_attributes(file: &mut [u8]) -> Result<()> {
    if file.len() < 8 || file[..4] != [0x76, 0x2f, 0x31, 0x01] {
        bail!("not an OpenEXR file");
    }
    let version = u32::from_le_bytes([file[4], file[5], file[6], file[7]]);
    if version & MULTIPART != 0 {
        bail!("multi-part EXR headers are not reordered");
    }
    let start = 8;
    let mut at = start;
    let mut attributes: Vec<&[u8]> = Vec::new();
    loop {
        let name = c_str(&file[at..])?;
        if name == 0 {
            break;
        }
        let kind = c_str(&file[at + name + 1..])?;
        let size_at = at + name + 1 + kind + 1;
        let size = file
            .get(size_at..size_at + 4)
            .map(|b| i32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .ok_or_else(|| anyhow::anyhow!("EXR header: cut short"))?;
        let end = size_at
            + 4
            + usize::try_from(size).map_err(|_| anyhow::anyhow!("EXR header: negative size"))?;
        if end > file.len() {
            bail!("EXR header: attribute runs past the file");
        }
        attributes.push(&file[at..end]);
        at = end;
    }
    let mut sorted: Vec<&[u8]> = attributes.clone();
    sorted.sort_by(|a, b| a[..c_str(a).unwrap_or(0)].cmp(&b[..c_str(b).unwrap_or(0)]));
    let bytes: Vec<u8> = sorted.concat();
    file[start..at].copy_from_slice(&bytes);
    Ok(())
}
