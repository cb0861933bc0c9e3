//! What a team's own world model says about its play, frame by frame: how often each of
//! its robots was held, how far they went, and the goals it saw. The bridges to other
//! simulators (`play`) report these, since nobody there gives us the truth.

use crate::WorldModel;
use field::Vec2;
use serde::Serialize;

/// A robot held with at least this confidence was seen within the tracker's last few
/// frames (confidence falls by 0.8 a frame unseen: 3 frames).
const HELD_CONFIDENCE: f64 = 0.5;

/// A step longer than this between two frames is a teleport (a robot placed by a
/// referee or a replacement), not travel, mm.
const TELEPORT_MM: f64 = 300.0;

/// The figures, as the report of `play` gives them.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct PlayStats {
    /// Frames the brains played (tracked frames).
    pub frames_played: u64,
    /// For each of our robot numbers, the frames in which the world model held it.
    pub own_robot_frames: Vec<u64>,
    /// Path length of our robots as our tracker saw them, mm (all robots together).
    pub own_travel_mm: f64,
    /// The ball seen entering their goal and ours (past the goal line, between the posts).
    pub goals_seen: [u32; 2],
}

impl PlayStats {
    /// The smallest share of frames in which one of our robots was held (1 when no frame).
    pub fn worst_held_share(&self) -> f64 {
        if self.frames_played == 0 {
            return 1.0;
        }
        let worst = self.own_robot_frames.iter().copied().min().unwrap_or(0);
        worst as f64 / self.frames_played as f64
    }
}

/// Accumulates [`PlayStats`] from a team's world models.
#[derive(Debug, Default)]
pub struct PlayObserver {
    stats: PlayStats,
    last_positions: Vec<Option<Vec2>>,
    /// The ball is in a goal (counted once until it is back in the field).
    in_goal: bool,
}

impl PlayObserver {
    pub fn new() -> Self {
        Self::default()
    }

    /// Takes one frame's world model of a team of `robots` robots.
    pub fn observe(&mut self, model: &WorldModel, robots: usize) {
        let stats = &mut self.stats;
        stats.frames_played += 1;
        stats.own_robot_frames.resize(robots, 0);
        self.last_positions.resize(robots, None);
        for number in 0..robots {
            let Some(r) = model.robot(number as u8) else {
                self.last_positions[number] = None;
                continue;
            };
            if r.confidence >= HELD_CONFIDENCE {
                stats.own_robot_frames[number] += 1;
            }
            if let Some(last) = self.last_positions[number] {
                let step = (r.position - last).norm();
                if step < TELEPORT_MM {
                    stats.own_travel_mm += step;
                }
            }
            self.last_positions[number] = Some(r.position);
        }
        let Some(ball) = model.ball else {
            return;
        };
        let f = &model.field;
        let past_line = ball.position.x.abs() > f.length / 2.0;
        let in_goal = past_line && ball.position.y.abs() < f.goal_width / 2.0;
        if in_goal && !self.in_goal {
            let theirs = ball.position.x * model.attack_sign > 0.0;
            stats.goals_seen[usize::from(!theirs)] += 1;
        }
        if !past_line {
            self.in_goal = false;
        } else if in_goal {
            self.in_goal = true;
        }
    }

    pub fn stats(&self) -> &PlayStats {
        &self.stats
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use field::{BallState, FieldProfile, Pose, RobotFrame, RobotId, RobotState, TeamColor};

    fn model(robot_x: f64, ball_x: f64) -> WorldModel {
        let profile = FieldProfile::SslB.profile();
        let state = field::WorldState {
            t: 0.0,
            ball: BallState {
                position: Vec2::new(ball_x, 0.0),
                velocity: Vec2::zeros(),
            },
            robots: vec![RobotState {
                id: RobotId::new(TeamColor::Blue, 0),
                pose: Pose::new(robot_x, 0.0, 0.0),
                velocity: Vec2::zeros(),
                angular_velocity: 0.0,
                frame: RobotFrame::Base,
            }],
        };
        WorldModel::from_truth(&state, &profile, TeamColor::Blue, 1.0)
    }

    #[test]
    fn counts_frames_travel_without_teleports_and_each_goal_once() {
        let mut observer = PlayObserver::new();
        let length = FieldProfile::SslB.profile().field.length;
        for (robot_x, ball_x) in [
            (0.0, 0.0),
            (100.0, length / 2.0 + 50.0),
            (200.0, length / 2.0 + 60.0),
            (2000.0, 0.0),
            (2100.0, -length / 2.0 - 50.0),
        ] {
            observer.observe(&model(robot_x, ball_x), 2);
        }
        let stats = observer.stats();
        assert_eq!(stats.frames_played, 5);
        // Robot 1 was never there.
        assert_eq!(stats.own_robot_frames, vec![5, 0]);
        assert_eq!(stats.worst_held_share(), 0.0);
        // 100 + 100 + (1800: a teleport) + 100.
        assert!((stats.own_travel_mm - 300.0).abs() < 1e-9, "{stats:?}");
        // Blue attacks +x: one in theirs (seen in two frames), one in ours.
        assert_eq!(stats.goals_seen, [1, 1]);
    }
}
