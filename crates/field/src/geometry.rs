//! Plane geometry in the field frame: millimetres, radians counter-clockwise from +x.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// A point or a vector in the field frame, in millimetres (or mm/s for velocities).
pub type Vec2 = nalgebra::Vector2<f64>;

/// Normalises an angle to (-pi, pi].
pub fn normalize_angle(angle: f64) -> f64 {
    let a = angle.rem_euclid(2.0 * PI);
    if a > PI {
        a - 2.0 * PI
    } else {
        a
    }
}

/// The unit vector at `angle` from +x.
pub fn unit(angle: f64) -> Vec2 {
    Vec2::new(angle.cos(), angle.sin())
}

/// A position with a heading.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    pub position: Vec2,
    /// Radians, counter-clockwise from +x.
    pub heading: f64,
}

impl Pose {
    pub fn new(x: f64, y: f64, heading: f64) -> Self {
        Pose {
            position: Vec2::new(x, y),
            heading: normalize_angle(heading),
        }
    }

    /// This pose seen from the other end of the field (rotated by half a turn about the
    /// centre): how a position given for the team attacking +x is placed for the team
    /// attacking -x.
    pub fn mirrored(&self) -> Pose {
        Pose {
            position: -self.position,
            heading: normalize_angle(self.heading + PI),
        }
    }
}

/// Closest point of segment `a`-`b` to `p`, and the fraction along the segment (0 at `a`).
pub fn closest_point_on_segment(p: Vec2, a: Vec2, b: Vec2) -> (Vec2, f64) {
    let ab = b - a;
    let len2 = ab.norm_squared();
    if len2 <= f64::EPSILON {
        return (a, 0.0);
    }
    let t = ((p - a).dot(&ab) / len2).clamp(0.0, 1.0);
    (a + ab * t, t)
}

/// Distance from `p` to the segment `a`-`b`.
pub fn distance_to_segment(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    (p - closest_point_on_segment(p, a, b).0).norm()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angles_normalise_into_half_open_interval() {
        assert!((normalize_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((normalize_angle(-PI) - PI).abs() < 1e-12);
        assert!((normalize_angle(-0.5) + 0.5).abs() < 1e-12);
        assert!((normalize_angle(2.0 * PI + 0.25) - 0.25).abs() < 1e-12);
    }

    #[test]
    fn mirrored_pose_faces_the_other_way() {
        let p = Pose::new(100.0, -50.0, 0.3).mirrored();
        assert_eq!(p.position, Vec2::new(-100.0, 50.0));
        assert!((p.heading - (0.3 - PI)).abs() < 1e-12);
    }

    #[test]
    fn segment_distance_clamps_to_the_ends() {
        let a = Vec2::new(0.0, 0.0);
        let b = Vec2::new(100.0, 0.0);
        assert!((distance_to_segment(Vec2::new(50.0, 30.0), a, b) - 30.0).abs() < 1e-12);
        assert!((distance_to_segment(Vec2::new(-30.0, 40.0), a, b) - 50.0).abs() < 1e-12);
    }
}
