//! Segmentation, as CMVision does it: each row of classified pixels is run-length
//! encoded, runs of the same class that touch runs in the row above are merged with a
//! union-find, and each connected region gets its area, centroid and bounding box.

use crate::color::{ColorClass, ColorTable};

#[derive(Debug, Clone, Copy)]
struct Run {
    row: u32,
    start: u32,
    /// One past the last pixel.
    end: u32,
    code: u8,
    parent: u32,
}

/// A connected region of one colour.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Region {
    pub class: ColorClass,
    /// Pixels.
    pub area: u32,
    /// Centroid of the pixel centres, pixels.
    pub centroid: [f64; 2],
    /// min u, min v, max u, max v (inclusive).
    pub bbox: [u32; 4],
}

/// Reusable buffers for segmenting frames of one size.
pub struct Segmenter {
    width: usize,
    height: usize,
    runs: Vec<Run>,
    sums: Vec<(u64, u64, u64, [u32; 4])>,
    codes: Vec<u8>,
}

impl Segmenter {
    pub fn new(width: usize, height: usize) -> Segmenter {
        Segmenter {
            width,
            height,
            runs: Vec::new(),
            sums: Vec::new(),
            codes: Vec::with_capacity(width),
        }
    }

    fn find(runs: &mut [Run], mut i: u32) -> u32 {
        while runs[i as usize].parent != i {
            let p = runs[i as usize].parent;
            runs[i as usize].parent = runs[p as usize].parent;
            i = p;
        }
        i
    }

    /// The regions of an RGB frame of this segmenter's size.
    pub fn regions(&mut self, rgb: &[u8], table: &ColorTable) -> Vec<Region> {
        let (w, h) = (self.width, self.height);
        self.runs.clear();
        let mut row_start_prev = 0usize;
        for v in 0..h {
            let row_start = self.runs.len();
            let row = &rgb[v * w * 3..(v + 1) * w * 3];
            // Classify the row once, then run-length encode the codes.
            let mut codes = std::mem::take(&mut self.codes);
            codes.resize(w, 0);
            let any = table.classify_row(row, &mut codes);
            // A row of no colour at all (most rows) has no runs.
            let mut u = if any { 0 } else { w };
            while u < w {
                // Most of a row is no colour at all: skip it eight pixels at a time.
                while let Some(word) = codes.get(u..u + 8) {
                    let eight = u64::from_ne_bytes([
                        word[0], word[1], word[2], word[3], word[4], word[5], word[6], word[7],
                    ]);
                    if eight != 0 {
                        break;
                    }
                    u += 8;
                }
                if u >= w {
                    break;
                }
                let code = codes[u];
                if code == 0 {
                    u += 1;
                    continue;
                }
                let start = u;
                while u < w && codes[u] == code {
                    u += 1;
                }
                let index = self.runs.len() as u32;
                self.runs.push(Run {
                    row: v as u32,
                    start: start as u32,
                    end: u as u32,
                    code,
                    parent: index,
                });
            }
            self.codes = codes;
            // Merge with overlapping runs of the same colour in the row above.
            let (mut a, a_end) = (row_start_prev, row_start);
            for b in row_start..self.runs.len() {
                while a < a_end && self.runs[a].end <= self.runs[b].start {
                    a += 1;
                }
                let mut k = a;
                while k < a_end && self.runs[k].start < self.runs[b].end {
                    if self.runs[k].code == self.runs[b].code {
                        let ra = Self::find(&mut self.runs, k as u32);
                        let rb = Self::find(&mut self.runs, b as u32);
                        if ra != rb {
                            let (lo, hi) = (ra.min(rb), ra.max(rb));
                            self.runs[hi as usize].parent = lo;
                        }
                    }
                    k += 1;
                }
            }
            row_start_prev = row_start;
        }
        // Accumulate per root.
        let n = self.runs.len();
        self.sums.clear();
        self.sums.resize(n, (0, 0, 0, [u32::MAX, u32::MAX, 0, 0]));
        for i in 0..n {
            let root = Self::find(&mut self.runs, i as u32) as usize;
            let r = self.runs[i];
            let len = (r.end - r.start) as u64;
            // Sum of pixel-centre coordinates: u from start to end-1, plus a half each.
            let sum_u2 = (r.start as u64 + r.end as u64 - 1) * len + len; // twice the sum of (u + 0.5)
            let s = &mut self.sums[root];
            s.0 += len;
            s.1 += sum_u2;
            s.2 += (2 * r.row as u64 + 1) * len;
            s.3[0] = s.3[0].min(r.start);
            s.3[1] = s.3[1].min(r.row);
            s.3[2] = s.3[2].max(r.end - 1);
            s.3[3] = s.3[3].max(r.row);
        }
        let mut regions = Vec::new();
        for i in 0..n {
            if self.runs[i].parent != i as u32 {
                continue;
            }
            let (area, su2, sv2, bbox) = self.sums[i];
            let Some(class) = ColorClass::from_code(self.runs[i].code) else {
                continue;
            };
            regions.push(Region {
                class,
                area: area as u32,
                centroid: [
                    su2 as f64 / (2.0 * area as f64),
                    sv2 as f64 / (2.0 * area as f64),
                ],
                bbox,
            });
        }
        regions
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::color::YuvBox;

    #[test]
    fn a_disc_and_a_ring_make_two_regions_with_exact_statistics() {
        let (w, h) = (20usize, 12usize);
        let mut rgb = vec![0u8; w * h * 3];
        let orange = [248u8, 118, 18];
        let mut paint =
            |u: usize, v: usize| rgb[(v * w + u) * 3..(v * w + u) * 3 + 3].copy_from_slice(&orange);
        // A 3x3 square at (2..5, 2..5) and an L shape at the right.
        for v in 2..5 {
            for u in 2..5 {
                paint(u, v);
            }
        }
        for v in 3..10 {
            paint(15, v);
        }
        for u in 10..16 {
            paint(u, 9);
        }
        let table = ColorTable::new(&[(
            ColorClass::Ball,
            YuvBox {
                yuv_min: [90, 30, 170],
                yuv_max: [200, 95, 230],
            },
        )]);
        let mut s = Segmenter::new(w, h);
        let mut regions = s.regions(&rgb, &table);
        regions.sort_by_key(|r| r.bbox[0]);
        assert_eq!(regions.len(), 2);
        assert_eq!(regions[0].area, 9);
        assert_eq!(regions[0].centroid, [3.5, 3.5]);
        assert_eq!(regions[0].bbox, [2, 2, 4, 4]);
        assert_eq!(regions[1].area, 12);
        assert_eq!(regions[1].bbox, [10, 3, 15, 9]);
    }
}
