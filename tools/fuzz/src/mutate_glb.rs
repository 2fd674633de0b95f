//! Mutations of the GLB framing (magic, version, total length, chunk lengths and types,
//! truncation, trailing junk, extra and swapped chunks), of `.gltf` text, and of BIN bytes
//! (anywhere, or inside an accessor's range: huge indices, NaN, infinities).

use crate::bytes::{read_u32, write_u32, CHUNK_BIN, CHUNK_JSON};
use crate::mutate_image::mutate_bytes;
use crate::rng::Rng;
use serde_json::Value;

fn boundary_u32(rng: &mut Rng, near: u32) -> u32 {
    *rng.pick(&[
        0,
        1,
        11,
        12,
        20,
        near.wrapping_sub(1),
        near.wrapping_add(1),
        near.wrapping_add(4),
        near / 2,
        0x7FFF_FFFF,
        0x8000_0000,
        u32::MAX,
        u32::MAX - 7,
    ])
}

/// One mutation of a GLB file's framing.
pub fn mutate_framing(rng: &mut Rng, data: &mut Vec<u8>) {
    let n = data.len();
    let json_len = read_u32(data, 12).unwrap_or(0) as usize;
    let bin_at = 20usize.saturating_add(json_len);
    match rng.below(11) {
        0 => {
            let i = rng.below(4.min(n.max(1)));
            if let Some(b) = data.get_mut(i) {
                *b ^= 0x20;
            }
        }
        1 => write_u32(data, 4, *rng.pick(&[0, 1, 3, u32::MAX])),
        2 => {
            let v = boundary_u32(rng, n as u32);
            write_u32(data, 8, v);
        }
        3 => {
            let v = boundary_u32(rng, json_len as u32);
            write_u32(data, 12, v);
        }
        4 => write_u32(data, 16, *rng.pick(&[CHUNK_BIN, 0, u32::MAX, 0x4E4F_534B])),
        5 => {
            let len = read_u32(data, bin_at).unwrap_or(0);
            let v = boundary_u32(rng, len);
            write_u32(data, bin_at, v);
        }
        6 => write_u32(
            data,
            bin_at + 4,
            *rng.pick(&[CHUNK_JSON, 0, u32::MAX, 0x004E_4943]),
        ),
        7 => data.truncate(rng.below(n + 1)),
        8 => {
            // Trailing junk or an extra chunk, with the total length kept or updated.
            if rng.chance(1, 2) {
                data.extend((0..rng.range(1, 64)).map(|_| rng.next_u64() as u8));
            } else {
                let len = boundary_u32(rng, 16);
                data.extend(len.to_le_bytes());
                data.extend(
                    rng.pick(&[CHUNK_BIN, CHUNK_JSON, 0x1234_5678])
                        .to_le_bytes(),
                );
                data.extend([0u8; 16]);
            }
            if rng.chance(1, 2) {
                let total = data.len() as u32;
                write_u32(data, 8, total);
            }
        }
        9 => {
            // Swap the JSON and BIN chunks.
            let bin_len = read_u32(data, bin_at).unwrap_or(0) as usize;
            let end = bin_at.saturating_add(8).saturating_add(bin_len);
            if end <= n && bin_at < n {
                let json = data[12..bin_at].to_vec();
                let bin = data[bin_at..end].to_vec();
                data.splice(12..end, bin.into_iter().chain(json));
            }
        }
        _ => {
            // Drop the BIN chunk, keeping the header length.
            data.truncate(bin_at.min(n));
        }
    }
}

/// One mutation of `.gltf` (or look) text bytes: truncation, a stray or invalid UTF-8 byte,
/// a BOM, a duplicated or deleted region.
pub fn mutate_text(rng: &mut Rng, data: &mut Vec<u8>) {
    let n = data.len();
    match rng.below(5) {
        0 => data.truncate(rng.below(n + 1)),
        1 => {
            let at = rng.below(n + 1);
            data.insert(at, *rng.pick(b"{}[],:\"\\\x00\xff\xc3\n0-e"));
        }
        2 => {
            data.splice(0..0, *b"\xEF\xBB\xBF");
        }
        3 if n > 0 => {
            let at = rng.below(n);
            let len = rng.range(1, 256).min(n - at);
            let copy = data[at..at + len].to_vec();
            data.splice(at..at, copy);
        }
        _ => mutate_bytes(rng, data),
    }
}

/// The byte ranges in buffer 0 (the BIN chunk or first `.bin`) that accessors read.
fn accessor_ranges(json: &Value) -> Vec<(usize, usize, u64)> {
    let mut out = Vec::new();
    for a in json["accessors"].as_array().into_iter().flatten() {
        let Some(view) = a["bufferView"].as_u64() else {
            continue;
        };
        let v = &json["bufferViews"][view as usize];
        if v["buffer"].as_u64() != Some(0) {
            continue;
        }
        let start = v["byteOffset"].as_u64().unwrap_or(0) + a["byteOffset"].as_u64().unwrap_or(0);
        let len = v["byteLength"].as_u64().unwrap_or(0);
        let kind = a["componentType"].as_u64().unwrap_or(5126);
        out.push((start as usize, len as usize, kind));
    }
    out
}

/// One mutation of BIN bytes, half the time inside a range an accessor reads.
pub fn mutate_bin(rng: &mut Rng, json: &Value, bin: &mut Vec<u8>) {
    let ranges = accessor_ranges(json);
    if ranges.is_empty() || rng.chance(1, 2) {
        return mutate_bytes(rng, bin);
    }
    let (start, len, kind) = *rng.pick(&ranges);
    let end = start.saturating_add(len).min(bin.len());
    if start >= end {
        return mutate_bytes(rng, bin);
    }
    let words: &[u32] = match kind {
        5126 => &[
            0x7FC0_0000,
            0x7F80_0000,
            0xFF80_0000,
            0x7F7F_FFFF,
            0x0000_0001,
        ],
        _ => &[u32::MAX, 0x7FFF_FFFF, 0xFFFF, 0x8000_0000],
    };
    for _ in 0..rng.range(1, 8) {
        let at = start + (rng.below(end - start) & !3);
        if kind == 5125 || kind == 5126 || rng.chance(1, 2) {
            write_u32(bin, at, *rng.pick(words));
        } else if let Some(b) = bin.get_mut(at) {
            *b = 0xFF;
        }
    }
}
