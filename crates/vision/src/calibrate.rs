//! Colour calibration: from an image and a few points known to show a colour (marked by
//! hand, or the renderer's truth), suggest the YUV box of that colour class: the range
//! of the pixels around those points, widened by a margin.

use crate::color::YuvBox;
use field::{rgb_to_yuv, CameraFrame};

/// The box spanning the pixels within `radius` px of each of `points` in `frame`,
/// widened by `margin` levels, or `None` if no pixel is that close.
pub fn suggest_box(
    frame: &CameraFrame,
    points: &[[f64; 2]],
    radius: f64,
    margin: f64,
) -> Option<YuvBox> {
    let (w, h) = (frame.width as i64, frame.height as i64);
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    let r = radius.ceil() as i64;
    for p in points {
        let (cu, cv) = (p[0].floor() as i64, p[1].floor() as i64);
        for v in (cv - r).max(0)..=(cv + r).min(h - 1) {
            for u in (cu - r).max(0)..=(cu + r).min(w - 1) {
                let (du, dv) = (u as f64 + 0.5 - p[0], v as f64 + 0.5 - p[1]);
                if du * du + dv * dv > radius * radius {
                    continue;
                }
                let i = ((v * w + u) * 3) as usize;
                let yuv = rgb_to_yuv([frame.rgb[i], frame.rgb[i + 1], frame.rgb[i + 2]]);
                for k in 0..3 {
                    lo[k] = lo[k].min(yuv[k]);
                    hi[k] = hi[k].max(yuv[k]);
                }
            }
        }
    }
    if !lo[0].is_finite() {
        return None;
    }
    let clamp = |x: f64| x.round().clamp(0.0, 255.0) as u8;
    Some(YuvBox {
        yuv_min: [
            clamp(lo[0] - margin),
            clamp(lo[1] - margin),
            clamp(lo[2] - margin),
        ],
        yuv_max: [
            clamp(hi[0] + margin),
            clamp(hi[1] + margin),
            clamp(hi[2] + margin),
        ],
    })
}
