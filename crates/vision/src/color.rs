//! Colour classes: each a box in YUV space (BT.601, as ssl-vision thresholds), compiled
//! into one lookup table indexed by the pixel's RGB (5 bits a channel: 32 KiB, which
//! stays in the processor's first-level cache), so that classifying a pixel is one
//! memory read.
//!
//! Most of a frame is field, lines and walls, which no class takes. Before the table, a
//! conservative test looks at many pixels at once, with the instructions found at run
//! time: the RGB bounding box of each class's table entries. With AVX2 (32 pixels a
//! step), the boxes rounded out to sixteen levels, one 16-entry shuffle table a channel
//! indexed by the value's high four bits; with SSSE3 (16 pixels), the exact boxes.
//! Pixels outside every box are "none" without a table read; the others go through the
//! table, so the codes are exactly the table's (the tests compare every path with it).

use field::rgb_to_yuv;
use serde::{Deserialize, Serialize};

/// The colours vision looks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ColorClass {
    Ball,
    Blue,
    Yellow,
    Pink,
}

impl ColorClass {
    pub const ALL: [ColorClass; 4] = [
        ColorClass::Ball,
        ColorClass::Blue,
        ColorClass::Yellow,
        ColorClass::Pink,
    ];

    /// The table's code for this class (0 is "none").
    pub fn code(self) -> u8 {
        self as u8 + 1
    }

    pub fn from_code(code: u8) -> Option<ColorClass> {
        ColorClass::ALL.get(code.checked_sub(1)? as usize).copied()
    }

    pub fn name(self) -> &'static str {
        match self {
            ColorClass::Ball => "ball",
            ColorClass::Blue => "blue",
            ColorClass::Yellow => "yellow",
            ColorClass::Pink => "pink",
        }
    }
}

/// An axis-aligned box in YUV, bounds included.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct YuvBox {
    pub yuv_min: [u8; 3],
    pub yuv_max: [u8; 3],
}

impl YuvBox {
    pub fn contains(&self, yuv: [f64; 3]) -> bool {
        (0..3).all(|i| yuv[i] >= self.yuv_min[i] as f64 && yuv[i] <= self.yuv_max[i] as f64)
    }
}

/// RGB (5 bits a channel) -> class code.
#[derive(Debug, Clone)]
pub struct ColorTable {
    codes: Box<[u8; TABLE]>,
    /// For each class that has table entries, the RGB box (bytes, bounds included) that
    /// holds every pixel the table gives that class: outside all of them, a pixel is none.
    boxes: Vec<([u8; 3], [u8; 3])>,
    /// Those boxes rounded out to sixteen levels, as one table a channel indexed by the
    /// value's high four bits: bit k set where box k reaches into those sixteen levels.
    /// A pixel whose three entries share no bit is outside every box.
    coarse: [[u8; 16]; 3],
}

const BITS: u32 = 5;
const LEVELS: usize = 1 << BITS;
const TABLE: usize = LEVELS * LEVELS * LEVELS;

impl ColorTable {
    /// The table for `boxes`; where boxes overlap, the first listed wins.
    pub fn new(boxes: &[(ColorClass, YuvBox)]) -> ColorTable {
        let mut codes = Box::new([0u8; TABLE]);
        let step = 256 / LEVELS;
        for r in 0..LEVELS {
            for g in 0..LEVELS {
                for b in 0..LEVELS {
                    // Classify the centre of the bin.
                    let rgb = [
                        (r * step + step / 2) as u8,
                        (g * step + step / 2) as u8,
                        (b * step + step / 2) as u8,
                    ];
                    let yuv = rgb_to_yuv(rgb);
                    if let Some((class, _)) = boxes.iter().find(|(_, bx)| bx.contains(yuv)) {
                        codes[(r * LEVELS + g) * LEVELS + b] = class.code();
                    }
                }
            }
        }
        let boxes = rgb_boxes(&codes);
        let mut coarse = [[0u8; 16]; 3];
        for (k, (lo, hi)) in boxes.iter().enumerate().take(8) {
            for (c, levels) in coarse.iter_mut().enumerate() {
                for bit in &mut levels[(lo[c] >> 4) as usize..=(hi[c] >> 4) as usize] {
                    *bit |= 1 << k;
                }
            }
        }
        ColorTable {
            codes,
            boxes,
            coarse,
        }
    }

    /// The class codes of a row of RGB pixels, into `codes` (one per pixel); true when
    /// any is not 0.
    pub fn classify_row(&self, rgb: &[u8], codes: &mut [u8]) -> bool {
        #[cfg(target_arch = "x86_64")]
        if self.boxes.len() <= 8 && std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the processor has AVX2 (checked just above).
            return unsafe { x86::classify_row_avx2(self, rgb, codes) };
        }
        #[cfg(target_arch = "x86_64")]
        if self.boxes.len() <= 4 && std::arch::is_x86_feature_detected!("ssse3") {
            // SAFETY: the processor has SSSE3 (checked just above).
            return unsafe { x86::classify_row(self, rgb, codes) };
        }
        self.classify_row_scalar(rgb, codes)
    }

    /// [`ColorTable::classify_row`] without SIMD, pixel by pixel through the table.
    pub fn classify_row_portable(&self, rgb: &[u8], codes: &mut [u8]) -> bool {
        self.classify_row_scalar(rgb, codes)
    }

    /// [`ColorTable::classify_row`] with SSSE3 (16 pixels a step) even where AVX2 is
    /// available, or None when the processor lacks it: for tests and benchmarks.
    pub fn classify_row_ssse3(&self, rgb: &[u8], codes: &mut [u8]) -> Option<bool> {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("ssse3") && self.boxes.len() <= 4 {
            // SAFETY: the processor has SSSE3 (checked just above).
            return Some(unsafe { x86::classify_row(self, rgb, codes) });
        }
        let _ = (rgb, codes);
        None
    }

    fn classify_row_scalar(&self, rgb: &[u8], codes: &mut [u8]) -> bool {
        let mut any = 0u8;
        for (code, p) in codes.iter_mut().zip(rgb.chunks_exact(3)) {
            *code = self.code(p[0], p[1], p[2]);
            any |= *code;
        }
        any != 0
    }

    /// Writes the table's code of each pixel `i` of `rgb` whose bit `i` is set in `inside`
    /// into `codes[i]` (the others stay as they are: outside every box, the table says
    /// none); returns their codes or-ed.
    #[inline]
    fn codes_of(&self, mut inside: u32, rgb: &[u8], codes: &mut [u8]) -> u8 {
        let mut any = 0;
        while inside != 0 {
            let i = inside.trailing_zeros() as usize;
            if let (Some(p), Some(code)) = (rgb.get(i * 3..i * 3 + 3), codes.get_mut(i)) {
                *code = self.code(p[0], p[1], p[2]);
                any |= *code;
            }
            inside &= inside - 1;
        }
        any
    }

    /// The class code of one pixel (0: none).
    #[inline]
    pub fn code(&self, r: u8, g: u8, b: u8) -> u8 {
        let shift = 8 - BITS;
        let i = ((((r >> shift) as usize) << BITS | (g >> shift) as usize) << BITS)
            | (b >> shift) as usize;
        self.codes[i]
    }
}

/// The RGB byte box of each class's table entries (a bin at index i covers bytes
/// i * 8 ..= i * 8 + 7).
fn rgb_boxes(codes: &[u8; TABLE]) -> Vec<([u8; 3], [u8; 3])> {
    let mut lo = [[u8::MAX; 3]; 256];
    let mut hi = [[0u8; 3]; 256];
    let mut seen = [false; 256];
    for (i, &code) in codes.iter().enumerate() {
        if code == 0 {
            continue;
        }
        let bins = [
            i >> (2 * BITS),
            (i >> BITS) & (LEVELS - 1),
            i & (LEVELS - 1),
        ];
        let c = code as usize;
        seen[c] = true;
        for k in 0..3 {
            let step = 1usize << (8 - BITS);
            lo[c][k] = lo[c][k].min((bins[k] * step) as u8);
            hi[c][k] = hi[c][k].max((bins[k] * step + step - 1) as u8);
        }
    }
    (0..256)
        .filter(|&c| seen[c])
        .map(|c| (lo[c], hi[c]))
        .collect()
}

#[cfg(target_arch = "x86_64")]
mod x86 {
    use super::ColorTable;
    use std::arch::x86_64::*;

    /// Shuffle masks that gather channel `channel` of 16 interleaved RGB pixels from the
    /// `part`-th 16 bytes of the 48 (0x80: not in this part).
    const fn gather_mask(channel: usize, part: usize) -> [u8; 16] {
        let mut m = [0x80u8; 16];
        let mut i = 0;
        while i < 16 {
            let byte = 3 * i + channel;
            if byte / 16 == part {
                m[i] = (byte % 16) as u8;
            }
            i += 1;
        }
        m
    }

    const MASKS: [[[u8; 16]; 3]; 3] = {
        let mut m = [[[0u8; 16]; 3]; 3];
        let mut c = 0;
        while c < 3 {
            let mut p = 0;
            while p < 3 {
                m[c][p] = gather_mask(c, p);
                p += 1;
            }
            c += 1;
        }
        m
    };

    #[target_feature(enable = "ssse3")]
    unsafe fn load(bytes: &[u8; 16]) -> __m128i {
        // SAFETY: 16 readable bytes; unaligned load.
        unsafe { _mm_loadu_si128(bytes.as_ptr() as *const __m128i) }
    }

    /// 16 pixels' channel values, one vector a channel.
    #[target_feature(enable = "ssse3")]
    unsafe fn deinterleave(px: &[u8]) -> [__m128i; 3] {
        let part =
            |p: usize| -> &[u8; 16] { px[p * 16..p * 16 + 16].try_into().unwrap_or(&[0; 16]) };
        // SAFETY: plain SSSE3 arithmetic on loaded values.
        unsafe {
            let parts = [load(part(0)), load(part(1)), load(part(2))];
            let gather = |c: usize| {
                let m = |p: usize| load(&MASKS[c][p]);
                _mm_or_si128(
                    _mm_or_si128(
                        _mm_shuffle_epi8(parts[0], m(0)),
                        _mm_shuffle_epi8(parts[1], m(1)),
                    ),
                    _mm_shuffle_epi8(parts[2], m(2)),
                )
            };
            [gather(0), gather(1), gather(2)]
        }
    }

    /// [`classify_row`] 32 pixels a step: each 256-bit register holds two groups of 16
    /// pixels, one a lane, so the SSSE3 shuffles deinterleave both at once. The test is
    /// the coarse boxes (three nibble-indexed shuffles and two ands), up to eight of them.
    #[target_feature(enable = "avx2")]
    pub(super) unsafe fn classify_row_avx2(
        table: &ColorTable,
        rgb: &[u8],
        codes: &mut [u8],
    ) -> bool {
        let n = codes.len().min(rgb.len() / 3);
        // SAFETY: plain AVX2 arithmetic; every load is from a checked slice of 16 bytes.
        unsafe {
            let load2 = |a: &[u8; 16], b: &[u8; 16]| {
                _mm256_inserti128_si256::<1>(_mm256_castsi128_si256(load(a)), load(b))
            };
            let mut masks = [[_mm256_setzero_si256(); 3]; 3];
            for (c, row) in masks.iter_mut().enumerate() {
                for (p, m) in row.iter_mut().enumerate() {
                    *m = load2(&MASKS[c][p], &MASKS[c][p]);
                }
            }
            let coarse = table.coarse.map(|levels| load2(&levels, &levels));
            let low_nibble = _mm256_set1_epi8(0x0f);
            let zero = _mm256_setzero_si256();
            let mut any = 0u8;
            let mut u = 0;
            while u + 32 <= n {
                let px = &rgb[u * 3..u * 3 + 96];
                let part = |p: usize| -> &[u8; 16] {
                    px[p * 16..p * 16 + 16].try_into().unwrap_or(&[0; 16])
                };
                let parts = [
                    load2(part(0), part(3)),
                    load2(part(1), part(4)),
                    load2(part(2), part(5)),
                ];
                // Channel c of the 32 pixels, looked up in its coarse table.
                let boxes_of = |c: usize| {
                    let channel = _mm256_or_si256(
                        _mm256_or_si256(
                            _mm256_shuffle_epi8(parts[0], masks[c][0]),
                            _mm256_shuffle_epi8(parts[1], masks[c][1]),
                        ),
                        _mm256_shuffle_epi8(parts[2], masks[c][2]),
                    );
                    let high = _mm256_and_si256(_mm256_srli_epi16::<4>(channel), low_nibble);
                    _mm256_shuffle_epi8(coarse[c], high)
                };
                let shared =
                    _mm256_and_si256(_mm256_and_si256(boxes_of(0), boxes_of(1)), boxes_of(2));
                let outside = _mm256_movemask_epi8(_mm256_cmpeq_epi8(shared, zero)) as u32;
                let chunk = &mut codes[u..u + 32];
                chunk.fill(0);
                if outside != u32::MAX {
                    any |= table.codes_of(!outside, px, chunk);
                }
                u += 32;
            }
            let tail = table.classify_row_scalar(&rgb[u * 3..n * 3], &mut codes[u..n]);
            any != 0 || tail
        }
    }

    #[target_feature(enable = "ssse3")]
    pub(super) unsafe fn classify_row(table: &ColorTable, rgb: &[u8], codes: &mut [u8]) -> bool {
        let n = codes.len().min(rgb.len() / 3);
        // SAFETY: plain SSE2/SSSE3 arithmetic; every load is from a checked slice.
        unsafe {
            let splat = |v: u8| _mm_set1_epi8(v as i8);
            let mut boxes = [[[_mm_setzero_si128(); 3]; 2]; 4];
            for (b, (lo, hi)) in boxes.iter_mut().zip(&table.boxes) {
                for k in 0..3 {
                    b[0][k] = splat(lo[k]);
                    b[1][k] = splat(hi[k]);
                }
            }
            let classes = table.boxes.len();
            let zero = _mm_setzero_si128();
            let mut any = 0u8;
            let mut u = 0;
            while u + 16 <= n {
                let [r, g, b] = deinterleave(&rgb[u * 3..u * 3 + 48]);
                let mut inside = zero;
                for bx in &boxes[..classes] {
                    // Zero in every lane whose channel lies within [lo, hi].
                    let out = _mm_or_si128(
                        _mm_or_si128(
                            _mm_or_si128(_mm_subs_epu8(bx[0][0], r), _mm_subs_epu8(r, bx[1][0])),
                            _mm_or_si128(_mm_subs_epu8(bx[0][1], g), _mm_subs_epu8(g, bx[1][1])),
                        ),
                        _mm_or_si128(_mm_subs_epu8(bx[0][2], b), _mm_subs_epu8(b, bx[1][2])),
                    );
                    inside = _mm_or_si128(inside, _mm_cmpeq_epi8(out, zero));
                }
                let chunk = &mut codes[u..u + 16];
                chunk.fill(0);
                any |= table.codes_of(_mm_movemask_epi8(inside) as u32, &rgb[u * 3..], chunk);
                u += 16;
            }
            let tail = table.classify_row_scalar(&rgb[u * 3..n * 3], &mut codes[u..n]);
            any != 0 || tail
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::VisionConfig;
    use field::Palette;

    #[test]
    fn the_default_boxes_classify_the_palette_under_uneven_light() {
        let table = ColorTable::new(&VisionConfig::default().color_boxes());
        let p = Palette::default();
        for gain in [0.8, 1.0, 1.1] {
            let lit = |c: [u8; 3]| c.map(|v| (v as f64 * gain).min(255.0) as u8);
            let code = |c: [u8; 3]| {
                let c = lit(c);
                table.code(c[0], c[1], c[2])
            };
            assert_eq!(code(p.ball), ColorClass::Ball.code(), "{gain}");
            assert_eq!(code(p.blue), ColorClass::Blue.code(), "{gain}");
            assert_eq!(code(p.yellow), ColorClass::Yellow.code(), "{gain}");
            assert_eq!(code(p.pink), ColorClass::Pink.code(), "{gain}");
            for background in [p.field, p.lines, p.walls, p.robot_top, p.surround] {
                assert_eq!(code(background), 0, "{gain} {background:?}");
            }
        }
    }

    #[test]
    fn the_row_classifier_gives_the_table_s_code_for_every_pixel() {
        let table = ColorTable::new(&VisionConfig::default().color_boxes());
        // Every colour on a coarse grid, and then some, in rows of awkward lengths.
        let mut rgb = Vec::new();
        for r in (0..=255).step_by(5) {
            for g in (0..=255).step_by(7) {
                for b in (0..=255).step_by(3) {
                    rgb.extend_from_slice(&[r as u8, g as u8, b as u8]);
                }
            }
        }
        for len in [1usize, 15, 16, 17, 640, 1001] {
            for row in rgb.chunks_exact(len * 3) {
                let mut codes = vec![9u8; len];
                let any = table.classify_row(row, &mut codes);
                let want: Vec<u8> = row
                    .chunks_exact(3)
                    .map(|p| table.code(p[0], p[1], p[2]))
                    .collect();
                assert_eq!(codes, want);
                assert_eq!(any, want.iter().any(|&c| c != 0));
            }
        }
    }

    /// Every path against the table on random pixels and on pixels at and around every
    /// box's bounds (where the SIMD box tests could be off by one).
    #[test]
    fn every_path_agrees_with_the_table_on_random_and_edge_pixels() {
        let table = ColorTable::new(&VisionConfig::default().color_boxes());
        assert_eq!(table.boxes.len(), 4);
        // A small deterministic generator (xorshift): no dependency for a unit test.
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let mut rgb: Vec<u8> = (0..3 * 5000).map(|_| next() as u8).collect();
        for &(lo, hi) in &table.boxes {
            for _ in 0..3000 {
                for c in 0..3 {
                    let edges = [
                        lo[c].saturating_sub(1),
                        lo[c],
                        hi[c],
                        hi[c].saturating_add(1),
                    ];
                    let inner = lo[c] as u64 + next() % (hi[c] - lo[c] + 1) as u64;
                    let pick = next() as usize % 5;
                    rgb.push(edges.get(pick).copied().unwrap_or(inner as u8));
                }
            }
        }
        let mut coloured = 0;
        for len in [1usize, 16, 31, 32, 33, 95, 640, 1001] {
            for row in rgb.chunks_exact(len * 3) {
                let want: Vec<u8> = row
                    .chunks_exact(3)
                    .map(|p| table.code(p[0], p[1], p[2]))
                    .collect();
                let any = want.iter().any(|&c| c != 0);
                coloured += want.iter().filter(|&&c| c != 0).count();
                let mut codes = vec![9u8; len];
                assert_eq!(table.classify_row(row, &mut codes), any);
                assert_eq!(codes, want, "dispatched, {len}");
                let mut codes = vec![9u8; len];
                assert_eq!(table.classify_row_portable(row, &mut codes), any);
                assert_eq!(codes, want, "portable, {len}");
                let mut codes = vec![9u8; len];
                if let Some(found) = table.classify_row_ssse3(row, &mut codes) {
                    assert_eq!(found, any);
                    assert_eq!(codes, want, "ssse3, {len}");
                }
            }
        }
        assert!(coloured > 1000, "{coloured}");
    }
}
