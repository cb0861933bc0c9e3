//! One team's tracker: keeps identities of the robots by association from known start
//! positions (paper section 3.2) and keeps the ball by gating detections on its predicted
//! position, confirming a new ball over a few consecutive frames so that spurious
//! detections never become the ball.

use crate::association::greedy_associate_within;
use crate::world_model::{BallEstimate, RobotEstimate, WorldModel};
use field::{DetectionFrame, Field, Pose, Profile, RobotId, TeamColor, Vec2};
use serde::{Deserialize, Serialize};

/// How robot detections are matched to tracks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Association {
    /// The paper's scheme: greedy matching against the previous positions within the
    /// one-frame displacement bound; unmatched robots stay where they were.
    Greedy,
    /// Greedy matching against motion-predicted positions, with the bound growing with
    /// the time a robot has gone unseen, so that a robot at full speed past a missed
    /// frame is still found.
    Gated,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrackerConfig {
    pub association: Association,
    /// How far a robot can move between two frames, plus measurement noise, mm: the
    /// paper's bound, used by [`Association::Greedy`].
    pub max_displacement: f64,
    /// How far a robot can stray in one frame from where its motion predicts it
    /// (acceleration, pushes, noise), mm: the bound of [`Association::Gated`], multiplied
    /// by the frames a robot has gone unseen.
    pub prediction_gate: f64,
    /// Radius around the ball's predicted position in which a detection is the ball, mm
    /// (a hit can change the ball's velocity by over a metre per second between frames).
    pub ball_gate: f64,
    /// How much the gate widens for each frame the ball has gone unseen, mm.
    pub ball_gate_growth: f64,
    /// A sighting farther than this from the prediction is an outlier: the track coasts
    /// on its prediction, and only a second outlier in the next frame (a bounce, a hit)
    /// re-initialises position and velocity from the two, mm.
    pub ball_outlier: f64,
    /// Largest gate, however long the ball has been unseen, mm.
    pub ball_gate_max: f64,
    /// Consecutive frames in which a new ball must be seen before it is believed.
    pub ball_confirm_frames: u32,
    /// Largest distance between two consecutive sightings of a new ball, mm.
    pub ball_confirm_distance: f64,
    /// Frames without a sighting after which the ball is lost.
    pub ball_lost_frames: u32,
    /// Weight of the newest finite difference in the velocity estimates (0..1).
    pub velocity_smoothing: f64,
}

impl Default for TrackerConfig {
    fn default() -> Self {
        TrackerConfig {
            association: Association::Gated,
            max_displacement: 40.0,
            prediction_gate: 25.0,
            ball_gate: 60.0,
            ball_gate_growth: 40.0,
            ball_outlier: 25.0,
            ball_gate_max: 200.0,
            ball_confirm_frames: 3,
            ball_confirm_distance: 90.0,
            ball_lost_frames: 15,
            velocity_smoothing: 0.5,
        }
    }
}

impl TrackerConfig {
    /// Defaults with the displacement bound of `profile`: top speed over frame rate, plus
    /// a margin for noise.
    pub fn for_profile(profile: &Profile) -> TrackerConfig {
        TrackerConfig {
            max_displacement: profile.robot.top_speed / profile.camera_rate + 10.0,
            ..TrackerConfig::default()
        }
    }
}

#[derive(Debug, Clone)]
struct RobotTrack {
    id: RobotId,
    position: Vec2,
    heading: Option<f64>,
    velocity: Vec2,
    last_seen: f64,
}

#[derive(Debug, Clone)]
struct BallTrack {
    position: Vec2,
    velocity: Vec2,
    last_seen: f64,
    missed: u32,
    /// The last frame's outlier sighting and its time.
    pending: Option<(Vec2, f64)>,
}

#[derive(Debug, Clone)]
struct BallCandidate {
    position: Vec2,
    velocity: Vec2,
    t: f64,
    count: u32,
}

/// One team's tracker.
#[derive(Debug, Clone)]
pub struct Tracker {
    team: TeamColor,
    field: Field,
    config: TrackerConfig,
    frame_period: f64,
    robots: Vec<RobotTrack>,
    ball: Option<BallTrack>,
    candidates: Vec<BallCandidate>,
    t: f64,
}

impl Tracker {
    pub fn new(team: TeamColor, profile: &Profile, config: TrackerConfig) -> Tracker {
        Tracker {
            team,
            field: profile.field,
            config,
            frame_period: profile.frame_period(),
            robots: Vec::new(),
            ball: None,
            candidates: Vec::new(),
            t: 0.0,
        }
    }

    /// Starts again from known positions (the paper assumes the start positions known:
    /// at kick-off they are those the referee placed the robots at).
    pub fn reset(&mut self, t: f64, robots: &[(RobotId, Pose)], ball: Option<Vec2>) {
        self.t = t;
        self.robots = robots
            .iter()
            .map(|(id, pose)| RobotTrack {
                id: *id,
                position: pose.position,
                heading: (id.team == self.team).then_some(pose.heading),
                velocity: Vec2::zeros(),
                last_seen: t,
            })
            .collect();
        self.ball = ball.map(|position| BallTrack {
            position,
            velocity: Vec2::zeros(),
            last_seen: t,
            missed: 0,
            pending: None,
        });
        self.candidates.clear();
    }

    /// Takes one frame of detections and returns the updated world model.
    pub fn update(&mut self, frame: &DetectionFrame, attack_sign: f64) -> WorldModel {
        let t = frame.t;
        for team in TeamColor::BOTH {
            self.update_robots(frame, team, t);
        }
        self.update_ball(frame, t);
        self.t = t;
        self.model(attack_sign)
    }

    fn update_robots(&mut self, frame: &DetectionFrame, team: TeamColor, t: f64) {
        let (points, headings): (Vec<Vec2>, Vec<Option<f64>>) = frame
            .robots
            .iter()
            .filter(|d| d.team == team)
            .map(|d| (Vec2::new(d.x, d.y), d.orientation_rad))
            .unzip();
        let config = self.config;
        let period = self.frame_period;
        let tracks: Vec<usize> = (0..self.robots.len())
            .filter(|&i| self.robots[i].id.team == team)
            .collect();
        let unseen_frames = |r: &RobotTrack| ((t - r.last_seen) / period).round().max(1.0);
        let anchors: Vec<Vec2> = tracks
            .iter()
            .map(|&i| {
                let r = &self.robots[i];
                match config.association {
                    Association::Greedy => r.position,
                    Association::Gated => r.position + r.velocity * (t - r.last_seen),
                }
            })
            .collect();
        let matches = greedy_associate_within(&anchors, &points, |k| match config.association {
            Association::Greedy => config.max_displacement,
            // A robot unseen for n frames may have gone n times as far.
            Association::Gated => {
                config.max_displacement * unseen_frames(&self.robots[tracks[k]]).min(10.0)
            }
        });
        for (k, &i) in tracks.iter().enumerate() {
            let Some(j) = matches[k] else { continue };
            let track = &mut self.robots[i];
            let dt = t - track.last_seen;
            if dt > 0.0 {
                let measured = (points[j] - track.position) / dt;
                if (points[j] - anchors[k]).norm() <= config.prediction_gate {
                    track.velocity += (measured - track.velocity) * config.velocity_smoothing;
                } else {
                    // Far from the prediction (after a gap, a push or a wrong match): the
                    // old velocity is not to be trusted, and one jump is no velocity.
                    track.velocity = Vec2::zeros();
                }
            }
            track.position = points[j];
            if track.id.team == self.team {
                if let Some(h) = headings[j] {
                    track.heading = Some(h);
                }
            }
            track.last_seen = t;
        }
    }

    fn update_ball(&mut self, frame: &DetectionFrame, t: f64) {
        let config = self.config;
        let sightings: Vec<Vec2> = frame.balls.iter().map(|b| Vec2::new(b.x, b.y)).collect();
        if let Some(ball) = &mut self.ball {
            let dt = t - ball.last_seen;
            let predicted = ball.position + ball.velocity * dt;
            let gate = (config.ball_gate + config.ball_gate_growth * ball.missed as f64)
                .min(config.ball_gate_max);
            let nearest = sightings
                .iter()
                .map(|p| (*p, (p - predicted).norm()))
                .filter(|(_, d)| *d <= gate)
                .min_by(|a, b| a.1.total_cmp(&b.1));
            match nearest {
                Some((p, innovation)) if innovation <= config.ball_outlier => {
                    if dt > 0.0 {
                        let measured = (p - ball.position) / dt;
                        ball.velocity += (measured - ball.velocity) * config.velocity_smoothing;
                    }
                    ball.position = p;
                    ball.last_seen = t;
                    ball.missed = 0;
                    ball.pending = None;
                }
                Some((p, _)) => match ball.pending {
                    // Two outliers in a row: the ball really changed course.
                    Some((q, tq)) if t > tq => {
                        ball.velocity = (p - q) / (t - tq);
                        ball.position = p;
                        ball.last_seen = t;
                        ball.missed = 0;
                        ball.pending = None;
                    }
                    _ => {
                        ball.pending = Some((p, t));
                        ball.missed += 1;
                    }
                },
                None => {
                    ball.pending = None;
                    ball.missed += 1;
                }
            }
            if ball.missed > config.ball_lost_frames {
                self.ball = None;
            }
            return;
        }
        // No ball: extend candidates seen in consecutive frames, start new ones.
        let mut next = Vec::new();
        for p in sightings {
            let extended = self
                .candidates
                .iter()
                .filter(|c| {
                    (p - (c.position + c.velocity * (t - c.t))).norm()
                        <= config.ball_confirm_distance
                })
                .min_by(|a, b| (p - a.position).norm().total_cmp(&(p - b.position).norm()));
            let candidate = match extended {
                Some(c) if t > c.t => BallCandidate {
                    position: p,
                    velocity: (p - c.position) / (t - c.t),
                    t,
                    count: c.count + 1,
                },
                _ => BallCandidate {
                    position: p,
                    velocity: Vec2::zeros(),
                    t,
                    count: 1,
                },
            };
            next.push(candidate);
        }
        if let Some(best) = next
            .iter()
            .filter(|c| c.count >= config.ball_confirm_frames)
            .max_by_key(|c| c.count)
        {
            self.ball = Some(BallTrack {
                position: best.position,
                velocity: best.velocity,
                last_seen: t,
                missed: 0,
                pending: None,
            });
            self.candidates.clear();
        } else {
            self.candidates = next;
        }
    }

    fn model(&self, attack_sign: f64) -> WorldModel {
        let period = self.frame_period;
        let estimate = |r: &RobotTrack| RobotEstimate {
            id: r.id,
            position: r.position,
            heading: r.heading,
            velocity: r.velocity,
            confidence: 0.8f64.powf(((self.t - r.last_seen) / period).round()),
        };
        WorldModel {
            t: self.t,
            field: self.field,
            team: self.team,
            attack_sign,
            ball: self.ball.as_ref().map(|b| BallEstimate {
                position: b.position + b.velocity * (self.t - b.last_seen),
                velocity: b.velocity,
            }),
            ours: self
                .robots
                .iter()
                .filter(|r| r.id.team == self.team)
                .map(estimate)
                .collect(),
            opponents: self
                .robots
                .iter()
                .filter(|r| r.id.team != self.team)
                .map(estimate)
                .collect(),
        }
    }
}
