//! Scanline coding of RGBE pixels: new-style run-length scanlines, old-style runs and
//! flat pixels (Radiance's `freadcolrs` / `oldreadcolrs`), and the encoder that writes
//! the very bytes Radiance's `fwritecolrs` writes.

/// Shortest scanline Radiance 6 run-length encodes (MINELEN; it was 8 before).
pub const MIN_ENCODED_LEN: usize = 17;
/// Longest scanline Radiance run-length encodes (MAXELEN).
pub const MAX_ENCODED_LEN: usize = 0x7fff;
const MIN_RUN: usize = 4;

/// Decode one scanline of `len` pixels from `data[*pos..]`, appending to `out`.
/// `*pos` advances past the bytes used. As Radiance 6's `freadcolrs`, every scanline
/// is first tested for the new-style marker (2, 2, length), whatever its length.
pub fn decode_scanline(
    data: &[u8],
    pos: &mut usize,
    len: usize,
    out: &mut Vec<[u8; 4]>,
) -> Result<(), &'static str> {
    let mut planes = Planes::default();
    decode_scanline_with(data, pos, len, out, &mut planes)
}

/// Scratch space for run-length decoding: one plane per component.
#[derive(Default)]
pub struct Planes {
    p: [Vec<u8>; 4],
}

/// [`decode_scanline`] with caller-held scratch planes (no allocation per scanline).
pub fn decode_scanline_with(
    data: &[u8],
    pos: &mut usize,
    len: usize,
    out: &mut Vec<[u8; 4]>,
    planes: &mut Planes,
) -> Result<(), &'static str> {
    if len == 0 {
        return Ok(());
    }
    let p = *pos;
    let Some(first) = data.get(p..p + 4) else {
        return Err("unexpected end of file");
    };
    let (r, g, b, lo) = (first[0], first[1], first[2], first[3]);
    if r != 2 || g != 2 || b & 0x80 != 0 {
        // An old-style scanline: this is its first (real) pixel.
        out.push([r, g, b, lo]);
        *pos = p + 4;
        return decode_old(data, pos, len - 1, out);
    }
    if ((b as usize) << 8 | lo as usize) != len {
        return Err("scanline length mismatch");
    }
    let mut p = p + 4;
    // Each component is its own run-length record: decode into planes, then interleave.
    for plane in planes.p.iter_mut() {
        plane.clear();
        plane.reserve(len);
        while plane.len() < len {
            let Some(&code) = data.get(p) else {
                return Err("unexpected end of file");
            };
            p += 1;
            if code > 128 {
                let n = (code & 127) as usize;
                let Some(&val) = data.get(p) else {
                    return Err("unexpected end of file");
                };
                p += 1;
                if plane.len() + n > len {
                    return Err("run overruns the scanline");
                }
                plane.resize(plane.len() + n, val);
            } else {
                let n = code as usize;
                if plane.len() + n > len {
                    return Err("run overruns the scanline");
                }
                let Some(src) = data.get(p..p + n) else {
                    return Err("unexpected end of file");
                };
                plane.extend_from_slice(src);
                p += n;
            }
        }
    }
    let [pr, pg, pb, pe] = &planes.p;
    out.extend(
        pr.iter()
            .zip(pg)
            .zip(pb)
            .zip(pe)
            .map(|(((&r, &g), &b), &e)| [r, g, b, e]),
    );
    *pos = p;
    Ok(())
}

/// Old-style scanline: flat 4-byte pixels where (1,1,1,n) repeats the previous pixel
/// n << shift times, shift growing by 8 for consecutive run pixels (oldreadcolrs).
fn decode_old(
    data: &[u8],
    pos: &mut usize,
    len: usize,
    out: &mut Vec<[u8; 4]>,
) -> Result<(), &'static str> {
    let mut remaining = len;
    let mut rshift = 0u32;
    let mut p = *pos;
    while remaining > 0 {
        let Some(px) = data.get(p..p + 4) else {
            return Err("unexpected end of file");
        };
        p += 4;
        let px = [px[0], px[1], px[2], px[3]];
        if px[0] == 1 && px[1] == 1 && px[2] == 1 {
            if rshift > 24 {
                return Err("run count overflows");
            }
            let Some(&prev) = out.last() else {
                return Err("run with no pixel before it");
            };
            let n = ((px[3] as usize) << rshift).min(remaining);
            out.extend(std::iter::repeat_n(prev, n));
            remaining -= n;
            rshift += 8;
        } else {
            out.push(px);
            remaining -= 1;
            rshift = 0;
        }
    }
    *pos = p;
    Ok(())
}

/// Append one scanline to `out` exactly as Radiance's `fwritecolrs` writes it:
/// flat when shorter than 17 or longer than 32767 pixels, otherwise the new-style
/// run-length code with its particular choice of runs.
pub fn encode_scanline(line: &[[u8; 4]], out: &mut Vec<u8>) {
    let len = line.len();
    if !(MIN_ENCODED_LEN..=MAX_ENCODED_LEN).contains(&len) {
        out.extend_from_slice(line.as_flattened());
        return;
    }
    SCRATCH.with(|s| {
        let s = &mut *s.borrow_mut();
        let mut planes = std::mem::take(&mut s.planes);
        for (i, plane) in planes.iter_mut().enumerate() {
            plane.clear();
            plane.extend(line.iter().map(|px| px[i]));
        }
        let [r, g, b, e] = &planes;
        encode_planes(s, [r, g, b, e], out);
        s.planes = planes;
    });
}

thread_local! {
    /// One thread's run-finding buffers, reused scanline after scanline.
    static SCRATCH: std::cell::RefCell<RunScratch> =
        std::cell::RefCell::new(RunScratch::default());
}

/// The run-length code of a scanline of encodable length from its component planes.
fn encode_planes(s: &mut RunScratch, planes: [&[u8]; 4], out: &mut Vec<u8>) {
    let len = planes[0].len();
    // At most one count byte per 128 literal bytes, and runs are shorter than what
    // they stand for, but for the short runs of 2 (2 bytes each) after a literal.
    out.reserve(4 + 4 * (2 * len + 2));
    out.extend_from_slice(&[2, 2, (len >> 8) as u8, (len & 0xff) as u8]);
    for plane in planes {
        s.encode_plane(plane, out);
    }
}

/// [`encode_scanline`] of a scanline given as its four component planes (red, green,
/// blue, exponent bytes of each pixel, all of one length), as an encoder that makes the
/// components one by one has them: the same bytes, without interleaving them first.
pub fn encode_scanline_planes(planes: [&[u8]; 4], out: &mut Vec<u8>) {
    let len = planes[0].len();
    debug_assert!(planes.iter().all(|p| p.len() == len));
    if !(MIN_ENCODED_LEN..=MAX_ENCODED_LEN).contains(&len) {
        out.reserve(4 * len);
        let [r, g, b, e] = planes;
        for (((&r, &g), &b), &e) in r.iter().zip(g).zip(b).zip(e) {
            out.extend_from_slice(&[r, g, b, e]);
        }
        return;
    }
    SCRATCH.with(|s| encode_planes(&mut s.borrow_mut(), planes, out));
}

/// Scratch of the run-length encoder: the components as planes, and per plane which
/// bytes equal the next one and which start four equal bytes.
#[derive(Default)]
struct RunScratch {
    planes: [Vec<u8>; 4],
    /// eq[k] = 1 if plane[k] == plane[k + 1].
    eq: Vec<u8>,
    /// run4[k] = 1 if plane[k..k + 4] are equal.
    run4: Vec<u8>,
}

/// The first index at or after `from` where `flags` (bytes 0 or 1) is 1 (`want`) or
/// 0 (!`want`), or flags.len(); 8 flags at a time.
#[inline]
fn find_flag(flags: &[u8], from: usize, want: bool) -> usize {
    let flip = if want { 0 } else { 0x0101_0101_0101_0101u64 };
    let mut k = from;
    // 16 flags a step: their OR tells whether any of them is wanted.
    while k + 16 <= flags.len() {
        let mut b = [0u8; 16];
        b.copy_from_slice(&flags[k..k + 16]);
        let lo = u64::from_le_bytes([b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7]]) ^ flip;
        let hi = u64::from_le_bytes([b[8], b[9], b[10], b[11], b[12], b[13], b[14], b[15]]) ^ flip;
        if lo | hi != 0 {
            return if lo != 0 {
                k + (lo.trailing_zeros() / 8) as usize
            } else {
                k + 8 + (hi.trailing_zeros() / 8) as usize
            };
        }
        k += 16;
    }
    while k + 8 <= flags.len() {
        let mut b = [0u8; 8];
        b.copy_from_slice(&flags[k..k + 8]);
        let w = u64::from_le_bytes(b) ^ flip;
        if w != 0 {
            return k + (w.trailing_zeros() / 8) as usize;
        }
        k += 8;
    }
    while k < flags.len() && (flags[k] == 1) != want {
        k += 1;
    }
    k
}

impl RunScratch {
    /// One component's run-length record (fwritecolrs' loop for one component): runs
    /// of at least MIN_RUN equal bytes (at most 127), two or three equal bytes just
    /// before a run as a short run, the rest as literal blocks of up to 128.
    ///
    /// fwritecolrs steps from the current byte over maximal runs of equal bytes until
    /// one is at least MIN_RUN long; that is the first position from which four bytes
    /// are equal (a position inside an earlier maximal run would make that run long
    /// enough already), which `run4` finds directly.
    fn encode_plane(&mut self, plane: &[u8], out: &mut Vec<u8>) {
        let len = plane.len();
        // Zipped shifted slices rather than windows: the compiler makes vector code.
        self.eq.clear();
        let next = plane.get(1..).unwrap_or_default();
        self.eq
            .extend(plane.iter().zip(next).map(|(a, b)| (a == b) as u8));
        self.eq.push(0);
        self.run4.clear();
        let eq = &self.eq;
        let (e1, e2) = (
            eq.get(1..).unwrap_or_default(),
            eq.get(2..).unwrap_or_default(),
        );
        self.run4
            .extend(eq.iter().zip(e1).zip(e2).map(|((a, b), c)| a & b & c));
        self.run4.extend_from_slice(&[0, 0]);
        let (eq, run4) = (&self.eq, &self.run4);
        let mut j = 0usize;
        while j < len {
            let beg = find_flag(run4, j, true);
            // The run's length: the byte at beg and the equal ones after it.
            let cnt = if beg < len {
                (find_flag(eq, beg, false) - beg + 1).min(127)
            } else {
                0
            };
            // Two or three equal bytes just before the run are written as a short run.
            if beg - j > 1 && beg - j < MIN_RUN && eq[j..beg - 1].iter().all(|&e| e == 1) {
                out.push((128 + beg - j) as u8);
                out.push(plane[j]);
                j = beg;
            }
            while j < beg {
                let n = (beg - j).min(128);
                out.push(n as u8);
                out.extend_from_slice(&plane[j..j + n]);
                j += n;
            }
            if cnt >= MIN_RUN {
                out.push((128 + cnt) as u8);
                out.push(plane[beg]);
                j += cnt;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The encoder as first written, a line-by-line transcription of fwritecolrs'
    /// loop: the oracle of the faster encoder above.
    fn encode_scanline_transcribed(line: &[[u8; 4]], out: &mut Vec<u8>) {
        let len = line.len();
        if !(MIN_ENCODED_LEN..=MAX_ENCODED_LEN).contains(&len) {
            for px in line {
                out.extend_from_slice(px);
            }
            return;
        }
        out.extend_from_slice(&[2, 2, (len >> 8) as u8, (len & 0xff) as u8]);
        let mut cnt = 1usize;
        for i in 0..4 {
            let mut j = 0usize;
            while j < len {
                let mut beg = j;
                while beg < len {
                    cnt = 1;
                    while cnt < 127 && beg + cnt < len && line[beg + cnt][i] == line[beg][i] {
                        cnt += 1;
                    }
                    if cnt >= MIN_RUN {
                        break;
                    }
                    beg += cnt;
                }
                if beg - j > 1 && beg - j < MIN_RUN {
                    let mut c2 = j + 1;
                    loop {
                        let same = line[c2][i] == line[j][i];
                        c2 += 1;
                        if !same {
                            break;
                        }
                        if c2 == beg {
                            out.push((128 + beg - j) as u8);
                            out.push(line[j][i]);
                            j = beg;
                            break;
                        }
                    }
                }
                while j < beg {
                    let n = (beg - j).min(128);
                    out.push(n as u8);
                    for px in &line[j..j + n] {
                        out.push(px[i]);
                    }
                    j += n;
                }
                if cnt >= MIN_RUN {
                    out.push((128 + cnt) as u8);
                    out.push(line[beg][i]);
                } else {
                    cnt = 0;
                }
                j += cnt;
            }
        }
    }

    /// The encoder gives the transcription's bytes exactly: random scanlines of every
    /// length class (flat, encoded, near the limits) whose bytes come from a few
    /// values, so that runs of every length (1 to past 127) and short runs occur.
    #[test]
    fn encoder_matches_fwritecolrs_transcription() {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let lens = [
            1usize, 5, 16, 17, 18, 31, 127, 128, 129, 255, 256, 300, 1024, 4000,
        ];
        for round in 0..3000 {
            let len = lens[round % lens.len()];
            let alphabet = 1 + (next() % 5) as u8;
            let stick = next() % 100;
            let mut line = Vec::with_capacity(len);
            let mut px = [0u8; 4];
            for _ in 0..len {
                for c in px.iter_mut() {
                    if next() % 100 >= stick {
                        *c = (next() % alphabet as u64) as u8;
                    }
                }
                line.push(px);
            }
            let (mut a, mut b, mut c) = (Vec::new(), Vec::new(), Vec::new());
            encode_scanline(&line, &mut a);
            encode_scanline_transcribed(&line, &mut b);
            assert_eq!(a, b, "scanline of {len} pixels, round {round}");
            let planes: Vec<Vec<u8>> = (0..4)
                .map(|i| line.iter().map(|px| px[i]).collect())
                .collect();
            encode_scanline_planes([&planes[0], &planes[1], &planes[2], &planes[3]], &mut c);
            assert_eq!(c, b, "planes of a scanline of {len} pixels, round {round}");
        }
    }

    fn roundtrip(line: &[[u8; 4]]) {
        let mut enc = Vec::new();
        encode_scanline(line, &mut enc);
        let mut pos = 0;
        let mut out = Vec::new();
        decode_scanline(&enc, &mut pos, line.len(), &mut out).unwrap();
        assert_eq!(pos, enc.len());
        assert_eq!(out, line);
    }

    #[test]
    fn encoder_output_decodes_back() {
        let mut line: Vec<[u8; 4]> = (0..300u32)
            .map(|i| [(i / 7) as u8, (i % 3) as u8, 5, 130])
            .collect();
        roundtrip(&line);
        line.truncate(16);
        roundtrip(&line);
        roundtrip(&[[9, 9, 9, 9]; 40]);
    }

    #[test]
    fn constant_scanline_of_twenty_is_hand_coded() {
        // By hand: header 2 2 0 20, then per component one run: 128+20=148, value.
        let mut enc = Vec::new();
        encode_scanline(&[[1, 2, 3, 4]; 20], &mut enc);
        assert_eq!(enc, [2, 2, 0, 20, 148, 1, 148, 2, 148, 3, 148, 4]);
    }

    #[test]
    fn old_style_runs_repeat_the_previous_pixel() {
        // One pixel, then a run of 3 (1,1,1,3), then a run of 1<<8 -> clipped to the line.
        let data = [7, 8, 9, 130, 1, 1, 1, 3, 1, 1, 1, 1];
        let mut pos = 0;
        let mut out = Vec::new();
        decode_scanline(&data, &mut pos, 6, &mut out).unwrap();
        assert_eq!(out, vec![[7, 8, 9, 130]; 6]);
    }

    #[test]
    fn truncated_scanline_is_an_error() {
        let mut enc = Vec::new();
        encode_scanline(&[[1, 2, 3, 4]; 20], &mut enc);
        let mut out = Vec::new();
        let r = decode_scanline(&enc[..enc.len() - 1], &mut 0, 20, &mut out);
        assert_eq!(r, Err("unexpected end of file"));
    }
}
