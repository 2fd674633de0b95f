//! Mutations of image bytes (PNG: IHDR size, depth and colour type with or without a fixed
//! CRC, IDAT corruption, chunk lengths; JPEG: SOF size, marker lengths, scan data) and of
//! raw bytes in general.

use crate::bytes::{crc32, read_be32, write_be32};
use crate::rng::Rng;

const PNG_SIGNATURE: &[u8; 8] = b"\x89PNG\r\n\x1a\n";

/// Generic byte mutations: bit flips, boundary words, runs of 0xFF, truncation, junk.
pub fn mutate_bytes(rng: &mut Rng, data: &mut Vec<u8>) {
    if data.is_empty() {
        data.extend((0..rng.range(1, 64)).map(|_| rng.next_u64() as u8));
        return;
    }
    let n = data.len();
    match rng.below(8) {
        0 => {
            for _ in 0..rng.range(1, 16) {
                let i = rng.below(n);
                data[i] ^= 1 << rng.below(8);
            }
        }
        1 => {
            let at = rng.below(n) & !3;
            let word: u32 = *rng.pick(&[
                0,
                u32::MAX,
                0x7FFF_FFFF,
                0x8000_0000,
                0xFFFF,
                0x7FC0_0000,
                0x7F80_0000,
                0xFF80_0000,
                0x7F7F_FFFF,
            ]);
            crate::bytes::write_u32(data, at, word);
        }
        2 => {
            let at = rng.below(n);
            let len = rng.range(1, 256).min(n - at);
            data[at..at + len].fill(*rng.pick(&[0u8, 0xFF, 0x80]));
        }
        3 => data.truncate(rng.below(n)),
        4 => data.extend((0..rng.range(1, 512)).map(|_| rng.next_u64() as u8)),
        5 => {
            let at = rng.below(n);
            let len = rng.range(1, 64).min(n - at);
            let copy = data[at..at + len].to_vec();
            let to = rng.below(n);
            data.splice(to..to, copy);
        }
        6 => {
            let at = rng.below(n);
            data[at] = rng.next_u64() as u8;
        }
        _ => {
            let at = rng.below(n);
            let len = rng.range(1, 64).min(n - at);
            data.drain(at..at + len);
        }
    }
}

/// The PNG chunks of `data` as (offset of the length field, length, type).
fn png_chunks(data: &[u8]) -> Vec<(usize, usize, [u8; 4])> {
    let mut out = Vec::new();
    let mut at = 8;
    while let (Some(len), Some(kind)) = (read_be32(data, at), data.get(at + 4..at + 8)) {
        out.push((at, len as usize, [kind[0], kind[1], kind[2], kind[3]]));
        let Some(next) = at.checked_add(12).and_then(|a| a.checked_add(len as usize)) else {
            break;
        };
        at = next;
    }
    out
}

/// Recomputes the CRC of the chunk whose length field is at `at`.
fn fix_crc(data: &mut [u8], at: usize, len: usize) {
    if let Some(body) = data.get(at + 4..at + 8 + len) {
        let crc = crc32(body);
        write_be32(data, at + 8 + len, crc);
    }
}

fn mutate_png(rng: &mut Rng, data: &mut Vec<u8>) {
    let chunks = png_chunks(data);
    let sides = [
        0u32,
        1,
        8192,
        8193,
        16384,
        65535,
        0x7FFF_FFFF,
        0x8000_0000,
        u32::MAX,
    ];
    match rng.below(6) {
        0 | 1 => {
            // IHDR width / height (at 16 and 20), CRC fixed two times in three.
            let which = if rng.chance(1, 2) { 16 } else { 20 };
            write_be32(data, which, *rng.pick(&sides));
            if rng.chance(1, 3) {
                write_be32(data, 36 - which, *rng.pick(&sides));
            }
            if rng.chance(2, 3) {
                fix_crc(data, 8, 13);
            }
        }
        2 => {
            // Bit depth, colour type, compression, filter, interlace.
            let at = rng.range(24, 28);
            if let Some(b) = data.get_mut(at) {
                *b = *rng.pick(&[0u8, 1, 2, 3, 4, 6, 7, 8, 16, 255]);
            }
            fix_crc(data, 8, 13);
        }
        3 => {
            // IDAT bytes, CRC fixed so the decoder reaches the zlib stream.
            let idats: Vec<_> = chunks.iter().filter(|c| &c.2 == b"IDAT").collect();
            if let Some(&&(at, len, _)) = idats.get(rng.below(idats.len().max(1))) {
                for _ in 0..rng.range(1, 8) {
                    if len > 0 {
                        let i = at + 8 + rng.below(len);
                        if let Some(b) = data.get_mut(i) {
                            *b ^= rng.next_u64() as u8 | 1;
                        }
                    }
                }
                fix_crc(data, at, len);
            }
        }
        4 => {
            // A chunk length.
            if !chunks.is_empty() {
                let (at, _, _) = *rng.pick(&chunks);
                write_be32(data, at, *rng.pick(&[0, 1, 0x7FFF_FFFF, u32::MAX, 13]));
            }
        }
        _ => {
            // Drop a chunk (IEND, PLTE, IDAT...).
            if !chunks.is_empty() {
                let (at, len, _) = *rng.pick(&chunks);
                let end = (at + 12 + len).min(data.len());
                data.drain(at..end);
            }
        }
    }
}

fn mutate_jpeg(rng: &mut Rng, data: &mut Vec<u8>) {
    let sof = (0..data.len().saturating_sub(9))
        .find(|&i| data[i] == 0xFF && matches!(data[i + 1], 0xC0..=0xC2));
    match (rng.below(4), sof) {
        (0 | 1, Some(i)) => {
            // Height at i+5, width at i+7 (big-endian u16); components at i+9.
            let at = if rng.chance(1, 2) { i + 5 } else { i + 7 };
            let v: u16 = *rng.pick(&[0, 1, 8193, 0x7FFF, 0xFFFF]);
            data[at..at + 2].copy_from_slice(&v.to_be_bytes());
            if rng.chance(1, 3) && i + 9 < data.len() {
                data[i + 9] = *rng.pick(&[0u8, 2, 4, 255]);
            }
        }
        (2, _) => {
            // A marker's segment length.
            let markers: Vec<usize> = (2..data.len().saturating_sub(4))
                .filter(|&i| data[i] == 0xFF && (0xC0..=0xFE).contains(&data[i + 1]))
                .collect();
            if !markers.is_empty() {
                let i = *rng.pick(&markers);
                let v: u16 = *rng.pick(&[0, 1, 2, 0xFFFF]);
                data[i + 2..i + 4].copy_from_slice(&v.to_be_bytes());
            }
        }
        _ => mutate_bytes(rng, data),
    }
}

/// One image-aware mutation of `data` (PNG or JPEG by its magic; bytes otherwise).
pub fn mutate_image(rng: &mut Rng, data: &mut Vec<u8>) {
    if rng.chance(1, 8) {
        // Wrong magic: the other format's, or none.
        let magics: [&[u8]; 4] = [PNG_SIGNATURE, &[0xFF, 0xD8, 0xFF], b"GIF89a", b"\0\0\0\0"];
        let magic = *rng.pick(&magics);
        let n = magic.len().min(data.len());
        data[..n].copy_from_slice(&magic[..n]);
    } else if data.starts_with(PNG_SIGNATURE) {
        mutate_png(rng, data);
    } else if data.starts_with(&[0xFF, 0xD8]) {
        mutate_jpeg(rng, data);
    } else {
        mutate_bytes(rng, data);
    }
}
