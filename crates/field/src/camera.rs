//! The overhead camera: its image size and its calibration, the mapping between field
//! millimetres and image pixels that the renderer draws through and vision measures
//! through; and the plain RGB frame that flows from the camera to vision.

use crate::geometry::Vec2;
use serde::{Deserialize, Serialize};

/// A camera calibration: a homography from the field plane (mm) to undistorted pixels,
/// then one term of radial lens distortion about the image centre.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Calibration {
    pub width: u32,
    pub height: u32,
    /// Row-major 3x3, field mm -> pixel.
    pub homography: [f64; 9],
    /// Radial distortion: a pixel at normalised radius r from the centre is seen at
    /// r (1 + k1 r^2), r normalised by half the image width.
    pub k1: f64,
}

impl Default for Calibration {
    /// The default camera of `shared/spec/world.md`: 640 x 480 looking straight down,
    /// 0.21 px/mm, the field centre at (320, 240).
    fn default() -> Self {
        Calibration {
            width: 640,
            height: 480,
            homography: [0.21, 0.0, 320.0, 0.0, -0.21, 240.0, 0.0, 0.0, 1.0],
            k1: 0.0,
        }
    }
}

fn apply(h: &[f64; 9], p: Vec2) -> Option<Vec2> {
    let w = h[6] * p.x + h[7] * p.y + h[8];
    if w.abs() < 1e-12 {
        return None;
    }
    Some(Vec2::new(
        (h[0] * p.x + h[1] * p.y + h[2]) / w,
        (h[3] * p.x + h[4] * p.y + h[5]) / w,
    ))
}

fn invert(h: &[f64; 9]) -> Option<[f64; 9]> {
    let m = nalgebra::Matrix3::from_row_slice(h);
    let inv = m.try_inverse()?;
    let mut out = [0.0; 9];
    for r in 0..3 {
        for c in 0..3 {
            out[r * 3 + c] = inv[(r, c)];
        }
    }
    Some(out)
}

impl Calibration {
    fn centre(&self) -> Vec2 {
        Vec2::new(self.width as f64 / 2.0, self.height as f64 / 2.0)
    }

    fn scale(&self) -> f64 {
        (self.width as f64 / 2.0).max(1.0)
    }

    fn distort(&self, p: Vec2) -> Vec2 {
        if self.k1 == 0.0 {
            return p;
        }
        let c = self.centre();
        let d = (p - c) / self.scale();
        c + (p - c) * (1.0 + self.k1 * d.norm_squared())
    }

    fn undistort(&self, p: Vec2) -> Vec2 {
        if self.k1 == 0.0 {
            return p;
        }
        // Fixed-point iteration: the distortion is small, this converges in a few steps.
        let c = self.centre();
        let mut u = p;
        for _ in 0..8 {
            let d = (u - c) / self.scale();
            u = c + (p - c) / (1.0 + self.k1 * d.norm_squared());
        }
        u
    }

    /// Where the field point `p` (mm) appears in the image (pixels).
    pub fn field_to_pixel(&self, p: Vec2) -> Option<Vec2> {
        apply(&self.homography, p).map(|u| self.distort(u))
    }

    /// The field point (mm) seen at pixel `p`.
    pub fn pixel_to_field(&self, p: Vec2) -> Option<Vec2> {
        let inv = invert(&self.homography)?;
        apply(&inv, self.undistort(p))
    }

    /// True when the homography can be inverted (a usable calibration).
    pub fn is_valid(&self) -> bool {
        self.width > 0
            && self.height > 0
            && self.homography.iter().all(|v| v.is_finite())
            && self.k1.is_finite()
            && invert(&self.homography).is_some()
    }

    /// Pixels per millimetre near field point `p` (the mean scale of the mapping there).
    pub fn scale_at(&self, p: Vec2) -> f64 {
        let (Some(a), Some(bx), Some(by)) = (
            self.field_to_pixel(p),
            self.field_to_pixel(p + Vec2::new(1.0, 0.0)),
            self.field_to_pixel(p + Vec2::new(0.0, 1.0)),
        ) else {
            return 0.0;
        };
        ((bx - a).norm() + (by - a).norm()) / 2.0
    }

    /// This calibration turned by `angle` rad about the image centre, scaled by `scale`
    /// and tilted by `tilt` (a small perspective term along x): for testing vision under
    /// another camera.
    pub fn perturbed(&self, angle: f64, scale: f64, tilt: f64) -> Calibration {
        let c = self.centre();
        let (cos, sin) = (angle.cos(), angle.sin());
        // Pixel-space transform: translate to the centre, rotate and scale, back.
        let t = nalgebra::Matrix3::new(
            scale * cos,
            -scale * sin,
            c.x - scale * (cos * c.x - sin * c.y),
            scale * sin,
            scale * cos,
            c.y - scale * (sin * c.x + cos * c.y),
            0.0,
            0.0,
            1.0,
        );
        let h = nalgebra::Matrix3::from_row_slice(&self.homography);
        // Perspective in the field plane: w = 1 + tilt * x.
        let p = nalgebra::Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, tilt, 0.0, 1.0);
        let m = t * h * p;
        let mut homography = [0.0; 9];
        for r in 0..3 {
            for col in 0..3 {
                homography[r * 3 + col] = m[(r, col)] / m[(2, 2)];
            }
        }
        Calibration {
            homography,
            ..*self
        }
    }
}

/// One RGB camera frame, row by row from the top-left, 3 bytes a pixel.
#[derive(Debug, Clone, PartialEq)]
pub struct CameraFrame {
    pub t: f64,
    pub width: u32,
    pub height: u32,
    pub rgb: Vec<u8>,
}

impl CameraFrame {
    pub fn new(t: f64, width: u32, height: u32) -> CameraFrame {
        CameraFrame {
            t,
            width,
            height,
            rgb: vec![0; width as usize * height as usize * 3],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_camera_maps_the_centre_and_scale_of_the_spec() {
        let c = Calibration::default();
        assert_eq!(
            c.field_to_pixel(Vec2::zeros()),
            Some(Vec2::new(320.0, 240.0))
        );
        let p = c.field_to_pixel(Vec2::new(1000.0, 500.0)).unwrap();
        assert!((p - Vec2::new(530.0, 135.0)).norm() < 1e-9);
        assert!((c.scale_at(Vec2::zeros()) - 0.21).abs() < 1e-9);
    }

    #[test]
    fn pixel_to_field_inverts_field_to_pixel_with_distortion_and_tilt() {
        let c = Calibration {
            k1: -0.03,
            ..Calibration::default().perturbed(0.05, 1.03, 2e-5)
        };
        for p in [
            Vec2::new(0.0, 0.0),
            Vec2::new(1300.0, -700.0),
            Vec2::new(-1200.0, 650.0),
        ] {
            let px = c.field_to_pixel(p).unwrap();
            let back = c.pixel_to_field(px).unwrap();
            assert!((back - p).norm() < 1e-3, "{p:?} -> {px:?} -> {back:?}");
        }
    }
}

/// The colours of the world as the default camera sees them under even light (RGB):
/// what the renderer paints and what vision's default colour classes are built around.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Palette {
    pub field: [u8; 3],
    pub lines: [u8; 3],
    pub walls: [u8; 3],
    pub robot_top: [u8; 3],
    pub blue: [u8; 3],
    pub yellow: [u8; 3],
    pub pink: [u8; 3],
    pub ball: [u8; 3],
    /// Outside the field and walls (the floor around the table).
    pub surround: [u8; 3],
}

impl Default for Palette {
    fn default() -> Self {
        Palette {
            field: [38, 118, 52],
            lines: [232, 232, 226],
            walls: [222, 222, 216],
            robot_top: [28, 28, 32],
            blue: [32, 72, 214],
            yellow: [232, 212, 36],
            pink: [238, 96, 184],
            ball: [248, 118, 18],
            surround: [88, 84, 80],
        }
    }
}

/// BT.601 luma and chroma of an RGB colour, as ssl-vision and CMVision classify:
/// Y = 0.299 R + 0.587 G + 0.114 B, U = -0.169 R - 0.331 G + 0.5 B + 128,
/// V = 0.5 R - 0.419 G - 0.081 B + 128.
pub fn rgb_to_yuv(rgb: [u8; 3]) -> [f64; 3] {
    let (r, g, b) = (rgb[0] as f64, rgb[1] as f64, rgb[2] as f64);
    [
        0.299 * r + 0.587 * g + 0.114 * b,
        -0.169 * r - 0.331 * g + 0.5 * b + 128.0,
        0.5 * r - 0.419 * g - 0.081 * b + 128.0,
    ]
}
