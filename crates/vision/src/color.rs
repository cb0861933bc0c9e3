//! Colour classes: each a box in YUV space (BT.601, as ssl-vision thresholds), compiled
//! into one lookup table indexed by the pixel's RGB (5 bits a channel: 32 KiB, which
//! stays in the processor's first-level cache), so that classifying a pixel is one
//! memory read.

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
        ColorTable { codes }
    }

    /// The class codes of a row of RGB pixels, into `codes` (one per pixel).
    pub fn classify_row(&self, rgb: &[u8], codes: &mut [u8]) {
        for (code, p) in codes.iter_mut().zip(rgb.chunks_exact(3)) {
            *code = self.code(p[0], p[1], p[2]);
        }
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
}
