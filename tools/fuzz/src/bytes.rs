//! Byte helpers shared by the mutators and seed builders: GLB framing, CRC-32, base64.

/// The JSON chunk type of GLB.
pub const CHUNK_JSON: u32 = 0x4E4F_534A;
/// The BIN chunk type of GLB.
pub const CHUNK_BIN: u32 = 0x004E_4942;

/// Frames `json` and an optional `bin` as a GLB file, padding each chunk to 4 bytes.
pub fn frame_glb(json: &[u8], bin: Option<&[u8]>) -> Vec<u8> {
    let mut j = json.to_vec();
    while j.len() % 4 != 0 {
        j.push(b' ');
    }
    let mut chunks = vec![(CHUNK_JSON, j)];
    if let Some(bin) = bin {
        let mut b = bin.to_vec();
        while b.len() % 4 != 0 {
            b.push(0);
        }
        chunks.push((CHUNK_BIN, b));
    }
    let total: usize = 12 + chunks.iter().map(|(_, c)| 8 + c.len()).sum::<usize>();
    let mut out = Vec::with_capacity(total);
    out.extend(b"glTF");
    out.extend(2u32.to_le_bytes());
    out.extend((total as u32).to_le_bytes());
    for (kind, chunk) in chunks {
        out.extend((chunk.len() as u32).to_le_bytes());
        out.extend(kind.to_le_bytes());
        out.extend(chunk);
    }
    out
}

/// A lenient GLB split for seeds: the JSON chunk and the BIN chunk, or `None`.
pub fn split_glb(data: &[u8]) -> Option<(&[u8], Option<&[u8]>)> {
    if data.len() < 20 || &data[..4] != b"glTF" {
        return None;
    }
    let json_len = read_u32(data, 12)? as usize;
    let json = data.get(20..20usize.checked_add(json_len)?)?;
    let at = 20 + json_len;
    let bin = read_u32(data, at).and_then(|len| {
        (read_u32(data, at + 4) == Some(CHUNK_BIN))
            .then(|| data.get(at + 8..(at + 8).checked_add(len as usize)?))
            .flatten()
    });
    Some((json, bin))
}

/// The little-endian u32 at `at`, if the bytes are there.
pub fn read_u32(data: &[u8], at: usize) -> Option<u32> {
    let b = data.get(at..at.checked_add(4)?)?;
    Some(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
}

/// Writes the little-endian `value` at `at` when it fits.
pub fn write_u32(data: &mut [u8], at: usize, value: u32) {
    if let Some(b) = at.checked_add(4).and_then(|end| data.get_mut(at..end)) {
        b.copy_from_slice(&value.to_le_bytes());
    }
}

/// The big-endian u32 at `at`, if the bytes are there.
pub fn read_be32(data: &[u8], at: usize) -> Option<u32> {
    let b = data.get(at..at.checked_add(4)?)?;
    Some(u32::from_be_bytes([b[0], b[1], b[2], b[3]]))
}

/// Writes the big-endian `value` at `at` when it fits.
pub fn write_be32(data: &mut [u8], at: usize, value: u32) {
    if let Some(b) = at.checked_add(4).and_then(|end| data.get_mut(at..end)) {
        b.copy_from_slice(&value.to_be_bytes());
    }
}

/// CRC-32 (IEEE), as PNG chunks use.
pub fn crc32(data: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &byte in data {
        crc ^= u32::from(byte);
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

/// Standard base64 with padding.
pub fn base64_encode(data: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(data.len().div_ceil(3) * 4);
    for chunk in data.chunks(3) {
        let b = [
            chunk[0],
            chunk.get(1).copied().unwrap_or(0),
            chunk.get(2).copied().unwrap_or(0),
        ];
        let n = u32::from(b[0]) << 16 | u32::from(b[1]) << 8 | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(A[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// Decodes standard base64 (padding optional); `None` on a bad character.
pub fn base64_decode(s: &str) -> Option<Vec<u8>> {
    let mut out = Vec::with_capacity(s.len() / 4 * 3);
    let (mut acc, mut bits) = (0u32, 0u32);
    for b in s.trim_end_matches('=').bytes() {
        let v = match b {
            b'A'..=b'Z' => b - b'A',
            b'a'..=b'z' => b - b'a' + 26,
            b'0'..=b'9' => b - b'0' + 52,
            b'+' | b'-' => 62,
            b'/' | b'_' => 63,
            _ => return None,
        };
        acc = (acc << 6) | u32::from(v);
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
            acc &= (1 << bits) - 1;
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_and_glb_round_trip() {
        for data in [&b""[..], b"f", b"fo", b"foo", b"foobar!"] {
            assert_eq!(base64_decode(&base64_encode(data)).as_deref(), Some(data));
        }
        let glb = frame_glb(b"{}", Some(b"abc"));
        let (json, bin) = split_glb(&glb).expect("framed");
        assert_eq!(json, b"{}  ");
        assert_eq!(bin, Some(&b"abc\0"[..]));
        assert_eq!(crc32(b"IEND"), 0xAE42_6082);
    }
}
