//! Colour classes: each a box in YUV space (BT.601, as ssl-vision thresholds), compiled
//! into one lookup table indexed by the pixel's RGB (5 bits a channel: 32 KiB, which
//! stays in the processor's first-level cache), so that classifying a pixel is one
//! memory read.
//!
//! Most of a frame is field, lines and walls, which no class takes. Before the table, a
//! conservative test looks at sixteen pixels at once (SSSE3 where the processor has it,
//! found at run time): the RGB bounding box of each class's table entries. Sixteen pixels
//! outside every box are "none" without a table read; the others go through the table, so
//! the codes are exactly the table's.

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
        ColorTable { codes, boxes }
    }

    /// The class codes of a row of RGB pixels, into `codes` (one per pixel); true when
    /// any is not 0.
    pub fn classify_row(&self, rgb: &[u8], codes: &mut [u8]) -> bool {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("ssse3") && self.boxes.len() <= 4 {
            // SAFETY: the processor has SSSE3 (checked just above).
            return unsafe { x86::classify_row(self, rgb, codes) };
        }
        self.classify_row_scalar(rgb, codes)
    }

    fn classify_row_scalar(&self, rgb: &[u8], codes: &mut [u8]) -> bool {
        let mut any = 0u8;
        for (code, p) in codes.iter_mut().zip(rgb.chunks_exact(3)) {
            *code = self.code(p[0], p[1], p[2]);
            any |= *code;
        }
        any != 0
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
                if _mm_movemask_epi8(inside) == 0 {
                    chunk.fill(0);
                } else {
                    for (i, code) in chunk.iter_mut().enumerate() {
                        let p = &rgb[(u + i) * 3..(u + i) * 3 + 3];
                        *code = table.code(p[0], p[1], p[2]);
                        any |= *code;
                    }
                }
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
}
