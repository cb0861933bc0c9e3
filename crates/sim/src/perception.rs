//! Simulated perception: what a noisy global-vision system would report of the true
//! state (the `detections` perception mode). It stands in for the camera and the vision
//! pipeline: Gaussian position noise, missed detections and the paper's "magnitude of
//! 100 spurious detections per frame" (section 3.1), as an unordered list with no
//! identities.

use field::{BallDetection, DetectionFrame, Field, RobotDetection, TeamColor, WorldState};
use rand::seq::SliceRandom;
use rand::{Rng, RngExt};
use rand_distr::{Distribution, Normal, Poisson};
use serde::{Deserialize, Serialize};

/// How noisy the simulated vision is.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DetectionNoise {
    /// Standard deviation of each coordinate, mm.
    pub position_sigma: f64,
    /// Standard deviation of a patch heading, rad.
    pub orientation_sigma: f64,
    /// Probability that an object is not detected in a frame.
    pub miss_rate: f64,
    /// Mean number of spurious detections per frame (Poisson), spread over the field and
    /// over the ball and both team colours.
    pub spurious_per_frame: f64,
}

impl Default for DetectionNoise {
    fn default() -> Self {
        DetectionNoise {
            position_sigma: 3.0,
            orientation_sigma: 0.05,
            miss_rate: 0.05,
            spurious_per_frame: 100.0,
        }
    }
}

/// Reports `state` as a noisy vision system would. Every robot carries a patch here (a
/// self-play match); a team's tracker ignores the opponents' headings.
pub fn detect<R: Rng>(
    state: &WorldState,
    field: &Field,
    noise: &DetectionNoise,
    rng: &mut R,
) -> DetectionFrame {
    let sigma = noise.position_sigma.max(0.0);
    let position = Normal::new(0.0, sigma).unwrap_or_else(|_| zero_normal());
    let heading =
        Normal::new(0.0, noise.orientation_sigma.max(0.0)).unwrap_or_else(|_| zero_normal());
    let miss = noise.miss_rate.clamp(0.0, 1.0);
    let mut frame = DetectionFrame {
        t: state.t,
        balls: Vec::with_capacity(1 + noise.spurious_per_frame as usize / 2),
        robots: Vec::with_capacity(state.robots.len() + noise.spurious_per_frame as usize),
    };
    if rng.random::<f64>() >= miss {
        frame.balls.push(BallDetection {
            x: state.ball.position.x + position.sample(rng),
            y: state.ball.position.y + position.sample(rng),
        });
    }
    for robot in &state.robots {
        if rng.random::<f64>() < miss {
            continue;
        }
        frame.robots.push(RobotDetection {
            team: robot.id.team,
            x: robot.pose.position.x + position.sample(rng),
            y: robot.pose.position.y + position.sample(rng),
            orientation_rad: Some(field::normalize_angle(
                robot.pose.heading + heading.sample(rng),
            )),
            // What an SSL vision system would read off the pattern; a match's trackers
            // do not get it (the paper's vision has no ids).
            id: Some(robot.id.number),
        });
    }
    let count = if noise.spurious_per_frame > 0.0 {
        Poisson::new(noise.spurious_per_frame)
            .map(|p| p.sample(rng) as usize)
            .unwrap_or(0)
    } else {
        0
    };
    let extent = field.enclosure_half_extents();
    // Two draws per spurious detection: one for the position, one for what it looks like.
    let unit = |bits: u32| bits as f64 / (1u64 << 31) as f64 - 1.0;
    for _ in 0..count {
        let place = rng.next_u64();
        let x = unit(place as u32) * extent.x;
        let y = unit((place >> 32) as u32) * extent.y;
        let look = rng.next_u64();
        let orientation_rad =
            ((look >> 31) & 1 == 1).then(|| unit((look >> 32) as u32) * std::f64::consts::PI);
        match look % 3 {
            0 => frame.balls.push(BallDetection { x, y }),
            kind => frame.robots.push(RobotDetection {
                team: if kind == 1 {
                    TeamColor::Blue
                } else {
                    TeamColor::Yellow
                },
                x,
                y,
                orientation_rad,
                id: None,
            }),
        }
    }
    // Unordered: a vision system has no idea which detection is which.
    frame.balls.shuffle(rng);
    frame.robots.shuffle(rng);
    frame
}

fn zero_normal() -> Normal<f64> {
    Normal::new(0.0, 0.0).expect("a zero standard deviation is valid")
}

#[cfg(test)]
mod tests {
    use super::*;
    use field::{BallState, FieldProfile, Vec2};
    use rand::SeedableRng;

    #[test]
    fn noise_statistics_match_the_configuration() {
        let profile = FieldProfile::Robocup97.profile();
        let state = WorldState {
            t: 0.0,
            ball: BallState {
                position: Vec2::new(100.0, 200.0),
                velocity: Vec2::zeros(),
            },
            robots: vec![],
        };
        let noise = DetectionNoise::default();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let (mut found, mut spurious, mut err2) = (0usize, 0usize, 0.0);
        let frames = 2000;
        for _ in 0..frames {
            let frame = detect(&state, &profile.field, &noise, &mut rng);
            spurious += frame.balls.len() + frame.robots.len();
            if let Some(b) = frame
                .balls
                .iter()
                .find(|b| (b.x - 100.0).hypot(b.y - 200.0) < 20.0)
            {
                found += 1;
                spurious -= 1;
                err2 += (b.x - 100.0).powi(2);
            }
        }
        let detect_rate = found as f64 / frames as f64;
        assert!((detect_rate - 0.95).abs() < 0.02, "{detect_rate}");
        let per_frame = spurious as f64 / frames as f64;
        assert!((per_frame - 100.0).abs() < 3.0, "{per_frame}");
        let sigma = (err2 / found as f64).sqrt();
        assert!((sigma - 3.0).abs() < 0.3, "{sigma}");
    }
}
