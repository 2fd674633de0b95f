//! OpenEXR's RLE compression of one block, byte for byte what the `exr` crate writes (its
//! `compression::rle`, a port of OpenEXR's `ImfRle.cpp`), in one pass of the reordering and
//! the predictor and a token scan that compares eight bytes at a time: the crate's version is
//! most of the writer's time in captures and batches.
//!
//! The format: the block's little-endian bytes are split into the even-indexed bytes then the
//! odd-indexed ones; each byte but the first becomes its difference to the one before plus
//! 128 (wrapping); the result is cut into tokens: a run of 3 to 128 equal bytes is its length
//! minus one and the byte, anything else a literal of 1 to 127 bytes, its negated length and
//! the bytes. A literal ends where three equal bytes start.

/// Longest repeat token.
const MAX_RUN: usize = 128;
/// Longest literal token.
const MAX_LITERAL: usize = 127;
/// Shortest run stored as a repeat token.
const MIN_RUN: usize = 3;

/// The RLE-compressed form of `data_le` (a block's uncompressed little-endian bytes).
pub(super) fn compress(data_le: &[u8]) -> Vec<u8> {
    let predicted = reorder_and_predict(data_le);
    pack(&predicted)
}

/// [`compress`] of the block a line of interleaved `R16G16B16A16_SFLOAT` pixels makes
/// (`order`: the pixel channel, 0..4 = R, G, B, A, of each file channel; the block holds each
/// file channel's samples in turn, little-endian), made straight from the pixels: the low
/// bytes of the block's samples are its even bytes and the high bytes its odd ones, so the
/// reordering and the predictor are one pass over the line, into `scratch`.
pub(super) fn compress_rgba16f_line(
    line: &[u8],
    order: &[usize],
    scratch: &mut Vec<u8>,
) -> Vec<u8> {
    let pixels = line.len() / 8;
    let samples = pixels * order.len();
    scratch.clear();
    scratch.resize(2 * samples, 0);
    let (low, high) = scratch.split_at_mut(samples);
    for ((&c, low), high) in order
        .iter()
        .zip(low.chunks_exact_mut(pixels.max(1)))
        .zip(high.chunks_exact_mut(pixels.max(1)))
    {
        for ((l, h), pixel) in low
            .iter_mut()
            .zip(high.iter_mut())
            .zip(line.chunks_exact(8))
        {
            *l = pixel[2 * c];
            *h = pixel[2 * c + 1];
        }
    }
    predict(scratch);
    pack(scratch)
}

/// The even bytes then the odd bytes of `data`, each byte after the first replaced by its
/// difference to the previous one plus 128. Sixteen bytes at a time: their eight even and
/// eight odd bytes gathered into a word each, and each word's bytes differenced against the
/// word shifted by one byte (carrying the last byte of the word before).
fn reorder_and_predict(data: &[u8]) -> Vec<u8> {
    let half = data.len().div_ceil(2);
    let mut out = vec![0u8; data.len()];
    let (first, second) = out.split_at_mut(half);
    let word = |b: &[u8]| u64::from_le_bytes(b.try_into().unwrap_or([0; 8]));
    let (mut even_before, mut odd_before) = (0u64, 0u64);
    let whole = data.len() / 16 * 8;
    let chunks = data.chunks_exact(16);
    let outs = first.chunks_exact_mut(8).zip(second.chunks_exact_mut(8));
    for (chunk, (even_out, odd_out)) in chunks.zip(outs) {
        let (x0, x1) = (word(&chunk[..8]), word(&chunk[8..]));
        let even = low_bytes(x0) | low_bytes(x1) << 32;
        let odd = low_bytes(x0 >> 8) | low_bytes(x1 >> 8) << 32;
        let even_diff = byte_differences(even, even << 8 | even_before >> 56);
        let odd_diff = byte_differences(odd, odd << 8 | odd_before >> 56);
        even_out.copy_from_slice(&even_diff.to_le_bytes());
        odd_out.copy_from_slice(&odd_diff.to_le_bytes());
        (even_before, odd_before) = (even, odd);
    }
    // The bytes after the last whole sixteen, one at a time.
    for i in whole..data.len() / 2 {
        first[i] = data[2 * i];
        second[i] = data[2 * i + 1];
    }
    if data.len() % 2 == 1 {
        first[half - 1] = data[data.len() - 1];
    }
    predict_from(&mut first[whole..], (even_before >> 56) as u8);
    let last_even = data.get(2 * half.saturating_sub(1)).copied().unwrap_or(0);
    let odd_start = if whole > 0 {
        (odd_before >> 56) as u8
    } else {
        last_even
    };
    predict_from(&mut second[whole..], odd_start);
    // The first byte stays as it is; the first odd byte follows the last even one.
    if let Some(&byte) = data.first() {
        first[0] = byte;
    }
    if let (true, Some(&byte)) = (whole > 0, data.get(1)) {
        second[0] = byte.wrapping_sub(last_even).wrapping_add(128);
    }
    out
}

/// Bytes 0, 2, 4 and 6 of `x` as the low four bytes of a word.
fn low_bytes(x: u64) -> u64 {
    let x = x & 0x00FF_00FF_00FF_00FF;
    let x = (x | x >> 8) & 0x0000_FFFF_0000_FFFF;
    (x | x >> 16) & 0xFFFF_FFFF
}

/// Each byte of `word` minus the same byte of `before`, plus 128 (all wrapping; no borrow
/// crosses a byte).
fn byte_differences(word: u64, before: u64) -> u64 {
    const HIGH: u64 = 0x8080_8080_8080_8080;
    ((word | HIGH) - (before & !HIGH)) ^ ((word ^ before) & HIGH)
}

/// Replaces each byte of `data` by its difference to the one before plus 128 (wrapping),
/// `before` coming before the first.
fn predict_from(data: &mut [u8], before: u8) {
    let mut previous = before;
    for byte in data.iter_mut() {
        let current = *byte;
        *byte = current.wrapping_sub(previous).wrapping_add(128);
        previous = current;
    }
}

/// Replaces each byte of `data` after the first by its difference to the one before plus
/// 128 (wrapping).
fn predict(data: &mut [u8]) {
    let mut previous = data.first().copied().unwrap_or(0);
    for byte in data.iter_mut().skip(1) {
        let current = *byte;
        *byte = current.wrapping_sub(previous).wrapping_add(128);
        previous = current;
    }
}

/// How many bytes from `start` equal `data[start]` (at least 1, at most [`MAX_RUN`]).
fn run_length(data: &[u8], start: usize) -> usize {
    let end = (start + MAX_RUN).min(data.len());
    let value = data[start];
    let pattern = u64::from_ne_bytes([value; 8]);
    let mut i = start + 1;
    while i + 8 <= end {
        let word = u64::from_le_bytes(data[i..i + 8].try_into().unwrap_or([0; 8]));
        let differ = word ^ pattern;
        if differ != 0 {
            return i + (differ.trailing_zeros() / 8) as usize - start;
        }
        i += 8;
    }
    while i < end && data[i] == value {
        i += 1;
    }
    i - start
}

/// The first position `e` in `from..limit` where three equal bytes start
/// (`data[e] == data[e + 1] == data[e + 2]`), or `limit` if none does.
fn next_triple(data: &[u8], from: usize, limit: usize) -> usize {
    let mut e = from;
    // Eight positions at a time while the three shifted words fit in the data.
    while e + 10 <= data.len() && e < limit {
        let word = |at: usize| u64::from_le_bytes(data[at..at + 8].try_into().unwrap_or([0; 8]));
        let (x, y, z) = (word(e), word(e + 1), word(e + 2));
        // A zero byte k of `t`: positions e + k, e + k + 1 and e + k + 2 are equal.
        let t = (x ^ y) | (y ^ z);
        let zero = t.wrapping_sub(0x0101_0101_0101_0101) & !t & 0x8080_8080_8080_8080;
        if zero != 0 {
            return (e + (zero.trailing_zeros() / 8) as usize).min(limit);
        }
        e += 8;
    }
    while e < limit {
        if e + 2 < data.len() && data[e] == data[e + 1] && data[e + 1] == data[e + 2] {
            return e;
        }
        e += 1;
    }
    limit
}

/// The token stream of `data` (already reordered and predicted).
fn pack(data: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(data.len() + data.len() / MAX_LITERAL + 1);
    let mut start = 0;
    while start < data.len() {
        let run = run_length(data, start);
        if run >= MIN_RUN {
            out.push((run - 1) as u8);
            out.push(data[start]);
            start += run;
            continue;
        }
        let limit = (start + MAX_LITERAL).min(data.len());
        let end = next_triple(data, start + run, limit);
        out.push((end - start).wrapping_neg() as u8);
        out.extend_from_slice(&data[start..end]);
        start = end;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The token stream as the `exr` crate's loop makes it (a transcription of its
    /// `pack_rle_tokens` control flow, the reference the fast scan must equal).
    fn reference_pack(data: &[u8]) -> Vec<u8> {
        let mut out = Vec::new();
        let (mut start, mut end) = (0usize, 1usize);
        while start < data.len() {
            while end < data.len() && data[start] == data[end] && end - start < MAX_RUN {
                end += 1;
            }
            if end - start >= MIN_RUN {
                out.push((end - start - 1) as u8);
                out.push(data[start]);
                start = end;
            } else {
                while end < data.len()
                    && !(end + 2 < data.len()
                        && data[end] == data[end + 1]
                        && data[end + 1] == data[end + 2])
                    && end - start < MAX_LITERAL
                {
                    end += 1;
                }
                out.push((start as i64 - end as i64) as u8);
                out.extend_from_slice(&data[start..end]);
                start = end;
                end += 1;
            }
        }
        out
    }

    fn noise(seed: u32) -> impl FnMut() -> u32 {
        let mut state = seed;
        move || {
            state ^= state << 13;
            state ^= state >> 17;
            state ^= state << 5;
            state
        }
    }

    /// Blocks of mixed runs and noise of every short length and some long ones: the fast
    /// scan gives the reference's tokens.
    #[test]
    fn tokens_equal_the_reference_loop() {
        let mut next = noise(7);
        for len in (0..300).chain([1000, 4093, 4096, 15_360]) {
            for flavour in 0..4u32 {
                let data: Vec<u8> = (0..len)
                    .map(|_| {
                        let r = next();
                        match flavour {
                            0 => r as u8,
                            1 => (r % 3) as u8,
                            2 => u8::from(r % 16 == 0),
                            _ => 128,
                        }
                    })
                    .collect();
                assert_eq!(
                    pack(&data),
                    reference_pack(&data),
                    "len {len} flavour {flavour}"
                );
            }
        }
    }

    /// A line straight from its pixels compresses to the bytes of its block compressed.
    #[test]
    fn an_rgba16f_line_compresses_as_its_block_does() {
        let mut next = noise(11);
        let mut scratch = Vec::new();
        for pixels in [0usize, 1, 2, 7, 64, 1920] {
            for order in [vec![3, 2, 1, 0], vec![0, 1, 2, 3], vec![2]] {
                let line: Vec<u8> = (0..pixels * 8)
                    .map(|i| if i % 16 < 6 { 0 } else { next() as u8 })
                    .collect();
                let mut block = Vec::new();
                for &c in &order {
                    for p in line.chunks_exact(8) {
                        block.extend_from_slice(&p[2 * c..2 * c + 2]);
                    }
                }
                assert_eq!(
                    compress_rgba16f_line(&line, &order, &mut scratch),
                    compress(&block),
                    "{pixels} pixels, order {order:?}"
                );
            }
        }
    }

    /// The word-wide differences equal eight byte-wide ones.
    #[test]
    fn byte_differences_are_bytewise() {
        let mut next = noise(5);
        let mut word = || u64::from(next()) << 32 | u64::from(next());
        for _ in 0..10_000 {
            let (a, b) = (word(), word());
            let bytes: Vec<u8> = (0..8)
                .map(|k| ((a >> (8 * k)) as u8).wrapping_sub((b >> (8 * k)) as u8) ^ 0x80)
                .collect();
            assert_eq!(byte_differences(a, b).to_le_bytes().to_vec(), bytes);
        }
        assert_eq!(byte_differences(0, u64::MAX), 0x8181_8181_8181_8181);
    }

    /// The sixteen-at-a-time reordering and predictor equal the byte-at-a-time definition
    /// at every length around the word boundaries.
    #[test]
    fn reordering_equals_its_definition() {
        let mut next = noise(3);
        for len in (0..200).chain([4095, 4096, 4097]) {
            let data: Vec<u8> = (0..len).map(|_| next() as u8).collect();
            let mut expected: Vec<u8> = data.iter().step_by(2).copied().collect();
            expected.extend(data.iter().skip(1).step_by(2));
            let mut previous = expected.first().copied().unwrap_or(0);
            for byte in expected.iter_mut().skip(1) {
                let current = *byte;
                *byte = current.wrapping_sub(previous).wrapping_add(128);
                previous = current;
            }
            assert_eq!(reorder_and_predict(&data), expected, "length {len}");
        }
    }

    #[test]
    fn reordering_splits_even_and_odd_bytes_then_predicts() {
        assert_eq!(reorder_and_predict(&[]), Vec::<u8>::new());
        assert_eq!(reorder_and_predict(&[5]), vec![5]);
        // even bytes 10, 30, 50 then odd 20, 40; differences + 128.
        let out = reorder_and_predict(&[10, 20, 30, 40, 50]);
        assert_eq!(out, vec![10, 148, 148, 98, 148]);
    }
}
