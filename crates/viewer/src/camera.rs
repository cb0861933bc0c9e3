//! The overhead camera's frame as a top view of the field, so that the page can draw it
//! under the field with the vision detections on top (paper section 3.1: what the one
//! camera above the field sees).

use field::{Calibration, CameraFrame, Field, Vec2};
use image::{ImageBuffer, Rgb};

/// The part of the field plane a top view covers: the field, the goals and a margin,
/// `[x_min, y_min, x_max, y_max]` in mm.
pub fn top_view_extent(field: &Field) -> [f64; 4] {
    let x = field.half_length() + field.goal_depth + 100.0;
    let y = field.half_width() + 100.0;
    [-x, -y, x, y]
}

/// A top view `width` pixels wide of `extent`, each pixel the camera pixel that sees its
/// centre (nearest neighbour); grey where the camera does not see.
pub fn top_view(
    frame: &CameraFrame,
    calibration: &Calibration,
    extent: [f64; 4],
    width: u32,
) -> ImageBuffer<Rgb<u8>, Vec<u8>> {
    let [x0, y0, x1, y1] = extent;
    let mm_per_pixel = (x1 - x0) / width.max(1) as f64;
    let height = ((y1 - y0) / mm_per_pixel).round().max(1.0) as u32;
    ImageBuffer::from_fn(width, height, |i, j| {
        // Image rows run down the page: +y is up.
        let p = Vec2::new(
            x0 + (i as f64 + 0.5) * mm_per_pixel,
            y1 - (j as f64 + 0.5) * mm_per_pixel,
        );
        calibration
            .field_to_pixel(p)
            .and_then(|q| {
                let (u, v) = (q.x.floor(), q.y.floor());
                let inside =
                    u >= 0.0 && v >= 0.0 && u < frame.width as f64 && v < frame.height as f64;
                inside.then(|| {
                    let k = 3 * (v as usize * frame.width as usize + u as usize);
                    frame.rgb.get(k..k + 3).map(|c| Rgb([c[0], c[1], c[2]]))
                })?
            })
            .unwrap_or(Rgb([90, 90, 90]))
    })
}

/// The top view as PNG bytes.
pub fn top_view_png(
    frame: &CameraFrame,
    calibration: &Calibration,
    extent: [f64; 4],
    width: u32,
) -> Vec<u8> {
    let image = top_view(frame, calibration, extent, width);
    let mut out = std::io::Cursor::new(Vec::new());
    match image.write_to(&mut out, image::ImageFormat::Png) {
        Ok(()) => out.into_inner(),
        Err(_) => Vec::new(),
    }
}
