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
/// difference to the previous one plus 128.
fn reorder_and_predict(data: &[u8]) -> Vec<u8> {
    let half = data.len().div_ceil(2);
    let mut out = vec![0u8; data.len()];
    let (first, second) = out.split_at_mut(half);
    for ((even, odd), pair) in first
        .iter_mut()
        .zip(second.iter_mut())
        .zip(data.chunks_exact(2))
    {
        *even = pair[0];
        *odd = pair[1];
    }
    if data.len() % 2 == 1 {
        first[half - 1] = data[data.len() - 1];
    }
    predict(&mut out);
    out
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

    #[test]
    fn reordering_splits_even_and_odd_bytes_then_predicts() {
        assert_eq!(reorder_and_predict(&[]), Vec::<u8>::new());
        assert_eq!(reorder_and_predict(&[5]), vec![5]);
        // even bytes 10, 30, 50 then odd 20, 40; differences + 128.
        let out = reorder_and_predict(&[10, 20, 30, 40, 50]);
        assert_eq!(out, vec![10, 148, 148, 98, 148]);
    }
}
