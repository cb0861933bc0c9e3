//! One team's tracker: keeps identities of the robots by association from known start
//! positions (paper section 3.2) and keeps the ball by gating detections on its predicted
//! position, confirming a new ball over a few consecutive frames so that spurious
//! detections never become the ball.

use crate::association::greedy_associate_within;
use crate::ball_tracker::{BallTracker, BallTrackerConfig};
use crate::confirmation::Confirmation;
use crate::robot_filter::{MotionNoise, RobotFilter};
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
    /// [`Association::Gated`]: the robot filter's unmodelled acceleration (the robot's
    /// own and pushes), mm/s^2, and its measurement noise, mm.
    pub robot_acceleration_noise: f64,
    pub robot_measurement_noise: f64,
    /// Top speed of a robot, mm/s: how fast a robot whose motion is unknown may move.
    pub robot_top_speed: f64,
    /// The gate's radius in standard deviations of the predicted measurement.
    pub gate_sigmas: f64,
    /// Frames unseen after which a robot is lost and must be found again.
    pub robot_lost_frames: u32,
    /// Consecutive frames on a consistent course that find a lost robot again, and how
    /// far from its course a sighting may lie, mm.
    pub robot_confirm_frames: u32,
    pub robot_confirm_tolerance: f64,
    /// How the ball is kept.
    pub ball: BallTrackerConfig,
    /// Weight of the newest finite difference in the velocity estimates of
    /// [`Association::Greedy`] robots (0..1).
    pub velocity_smoothing: f64,
}

impl Default for TrackerConfig {
    fn default() -> Self {
        TrackerConfig {
            association: Association::Gated,
            max_displacement: 40.0,
            robot_acceleration_noise: 3000.0,
            robot_measurement_noise: 3.0,
            robot_top_speed: 900.0,
            gate_sigmas: 5.0,
            robot_lost_frames: 3,
            robot_confirm_frames: 3,
            robot_confirm_tolerance: 20.0,
            ball: BallTrackerConfig::default(),
            velocity_smoothing: 0.5,
        }
    }
}

impl TrackerConfig {
    fn motion_noise(&self) -> MotionNoise {
        MotionNoise {
            acceleration: self.robot_acceleration_noise,
            measurement: self.robot_measurement_noise,
            unknown_speed: self.robot_top_speed,
        }
    }

    /// Defaults with the displacement bound of `profile`: top speed over frame rate, plus
    /// a margin for noise.
    pub fn for_profile(profile: &Profile) -> TrackerConfig {
        TrackerConfig {
            max_displacement: profile.robot.top_speed / profile.camera_rate + 10.0,
            robot_top_speed: profile.robot.top_speed,
            ..TrackerConfig::default()
        }
    }
}

#[derive(Debug, Clone)]
struct RobotTrack {
    id: RobotId,
    /// The last measured position ([`Association::Greedy`] keeps only this).
    position: Vec2,
    heading: Option<f64>,
    velocity: Vec2,
    last_seen: f64,
    /// The motion filter of [`Association::Gated`].
    filter: RobotFilter,
    /// The search for this robot while it is lost.
    search: Confirmation,
}

/// One team's tracker.
#[derive(Debug, Clone)]
pub struct Tracker {
    team: TeamColor,
    field: Field,
    config: TrackerConfig,
    frame_period: f64,
    robots: Vec<RobotTrack>,
    ball: BallTracker,
    t: f64,
    /// Per-frame buffers, kept to spare the allocator.
    scratch: Scratch,
}

#[derive(Debug, Clone, Default)]
struct Scratch {
    points: Vec<Vec2>,
    headings: Vec<Option<f64>>,
    tracks: Vec<usize>,
    anchors: Vec<Vec2>,
}

impl Tracker {
    pub fn new(team: TeamColor, profile: &Profile, config: TrackerConfig) -> Tracker {
        Tracker {
            team,
            field: profile.field,
            config,
            frame_period: profile.frame_period(),
            robots: Vec::new(),
            ball: BallTracker::new(config.ball, profile.frame_period()),
            t: 0.0,
            scratch: Scratch::default(),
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
                filter: RobotFilter::at(pose.position, t, &self.config.motion_noise()),
                search: Confirmation::default(),
            })
            .collect();
        self.ball.reset(t, ball);
    }

    /// Takes one frame of detections and returns the updated world model.
    pub fn update(&mut self, frame: &DetectionFrame, attack_sign: f64) -> WorldModel {
        let t = frame.t;
        for team in TeamColor::BOTH {
            self.update_robots(frame, team, t);
        }
        let sightings: Vec<Vec2> = frame.balls.iter().map(|b| Vec2::new(b.x, b.y)).collect();
        self.ball.update(t, &sightings);
        self.t = t;
        self.model(attack_sign)
    }

    fn update_robots(&mut self, frame: &DetectionFrame, team: TeamColor, t: f64) {
        let mut scratch = std::mem::take(&mut self.scratch);
        let Scratch {
            points,
            headings,
            tracks,
            anchors,
        } = &mut scratch;
        points.clear();
        headings.clear();
        for d in frame.robots.iter().filter(|d| d.team == team) {
            points.push(Vec2::new(d.x, d.y));
            headings.push(d.orientation_rad);
        }
        let config = self.config;
        let period = self.frame_period;
        tracks.clear();
        tracks.extend((0..self.robots.len()).filter(|&i| self.robots[i].id.team == team));
        let unseen_frames = |r: &RobotTrack| ((t - r.last_seen) / period).round().max(1.0);
        anchors.clear();
        anchors.extend(tracks.iter().map(|&i| {
            let r = &self.robots[i];
            match config.association {
                Association::Greedy => r.position,
                Association::Gated => r.filter.predict(t),
            }
        }));
        let noise = config.motion_noise();
        let matches = greedy_associate_within(anchors, points, |k| match config.association {
            Association::Greedy => config.max_displacement,
            // The gate follows the filter's uncertainty, which grows while a robot is
            // unseen; never beyond what the robot could have covered since. A lost robot
            // is not matched frame by frame: it has to be found again (below).
            Association::Gated => {
                let r = &self.robots[tracks[k]];
                let unseen = unseen_frames(r);
                if unseen > config.robot_lost_frames as f64 {
                    0.0
                } else {
                    let sigma = r.filter.innovation_sigma(t, &noise);
                    (config.gate_sigmas * sigma).min(config.max_displacement * unseen)
                }
            }
        });
        for (k, &i) in tracks.iter().enumerate() {
            let Some(j) = matches[k] else { continue };
            let track = &mut self.robots[i];
            let dt = t - track.last_seen;
            match config.association {
                Association::Greedy => {
                    if dt > 0.0 {
                        let measured = (points[j] - track.position) / dt;
                        track.velocity += (measured - track.velocity) * config.velocity_smoothing;
                    }
                    track.position = points[j];
                }
                Association::Gated => {
                    track.filter.update(t, points[j], &noise);
                    track.position = points[j];
                    track.velocity = track.filter.velocity();
                }
            }
            if track.id.team == self.team {
                if let Some(h) = headings[j] {
                    track.heading = Some(h);
                }
            }
            track.last_seen = t;
            track.search.clear();
        }
        if config.association == Association::Gated {
            self.find_lost_robots(&tracks[..], &points[..], &matches, t);
        }
        self.scratch = scratch;
    }

    /// A robot unseen for more than `robot_lost_frames` is looked for among the
    /// detections no other robot took, within the distance it can have covered since it
    /// was last seen, and found again once a chain of them has kept a consistent course
    /// for `robot_confirm_frames` frames.
    fn find_lost_robots(
        &mut self,
        tracks: &[usize],
        points: &[Vec2],
        matches: &[Option<usize>],
        t: f64,
    ) {
        let config = self.config;
        let noise = config.motion_noise();
        let period = self.frame_period;
        let mut taken = vec![false; points.len()];
        for j in matches.iter().flatten() {
            taken[*j] = true;
        }
        for &i in tracks {
            let track = &mut self.robots[i];
            let unseen = ((t - track.last_seen) / period).round();
            if unseen <= config.robot_lost_frames as f64 {
                continue;
            }
            let reach = config.max_displacement * unseen;
            let last = track.position;
            let near = points
                .iter()
                .zip(&taken)
                .filter(|(p, taken)| !**taken && (**p - last).norm() <= reach)
                .map(|(p, _)| *p);
            if let Some(found) = track.search.feed(
                near,
                t,
                config.robot_top_speed + config.robot_confirm_tolerance / period,
                config.robot_confirm_tolerance,
                config.robot_confirm_frames,
            ) {
                track.filter = RobotFilter::moving(found.position, found.velocity, t, &noise);
                track.position = found.position;
                track.velocity = found.velocity;
                track.last_seen = t;
            }
        }
    }

    fn model(&self, attack_sign: f64) -> WorldModel {
        let period = self.frame_period;
        let association = self.config.association;
        let estimate = |r: &RobotTrack| RobotEstimate {
            id: r.id,
            // An unseen robot is where its motion has taken it (the paper's greedy scheme
            // assumes it stationary).
            position: match association {
                Association::Greedy => r.position,
                Association::Gated => r.filter.predict(self.t),
            },
            heading: r.heading,
            velocity: r.velocity,
            confidence: 0.8f64.powf(((self.t - r.last_seen) / period).round()),
        };
        WorldModel {
            t: self.t,
            field: self.field,
            team: self.team,
            attack_sign,
            ball: self.ball.filter().map(|b| BallEstimate {
                position: b.position(),
                velocity: b.velocity(),
                lambda: b.lambda(),
                time_step: b.time_step(),
                covariance: b.covariance().transpose().into(),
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
