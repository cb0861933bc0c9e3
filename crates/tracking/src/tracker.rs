//! One team's tracker (paper sections 3.2 and 3.3): robots keep their identities by
//! association from known start positions, the ball is kept by its friction EKF.
//!
//! With [`Association::Greedy`] this is the paper's scheme exactly: greedy matching to
//! the previous positions within the one-frame displacement bound, unmatched robots
//! assumed stationary. The paper warns that it loses robots when detections are missed
//! often; the default, [`Association::Gated`], goes further: each robot has a
//! constant-velocity Kalman filter ([`crate::robot_filter`]), detections are matched to
//! the last frame's stretch of its predicted path inside a gate that follows the filter's
//! uncertainty, a match far out in the gate is held back until the next frame confirms
//! it (a spurious detection standing in for a missed robot never kicks the velocity),
//! and a robot unseen for a few frames is found again only on a consistent course
//! ([`crate::confirmation`]).

use crate::association::{greedy_assign, optimal_assign};
use crate::ball_tracker::{BallTracker, BallTrackerConfig};
use crate::confirmation::Confirmation;
use crate::robot_filter::{MotionNoise, RobotFilter};
use crate::world_model::{heading_from_motion, BallEstimate, RobotEstimate, Situation, WorldModel};
use field::{
    geometry, normalize_angle, DetectionFrame, Field, Pose, Profile, RobotId, TeamColor, Vec2,
};
use serde::{Deserialize, Serialize};

/// How robot detections are matched to tracks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Association {
    /// The paper's scheme: greedy matching against the previous positions within the
    /// one-frame displacement bound; unmatched robots stay where they were.
    Greedy,
    /// Greedy matching against the predictions of each robot's motion filter, inside a
    /// gate that follows the filter's uncertainty (so that a robot at full speed past a
    /// missed frame is still found), and lost robots found again by confirmation.
    Gated,
    /// As [`Association::Gated`], with the assignment that minimises the total distance
    /// (the Hungarian method) instead of the greedy one.
    Optimal,
}

impl Association {
    pub const NAMES: [&'static str; 3] = ["greedy", "gated", "optimal"];

    pub fn name(self) -> &'static str {
        match self {
            Association::Greedy => "greedy",
            Association::Gated => "gated",
            Association::Optimal => "optimal",
        }
    }

    /// Whether robots are followed by their motion filters (all but the paper's).
    fn filtered(self) -> bool {
        self != Association::Greedy
    }
}

impl std::str::FromStr for Association {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        [
            Association::Greedy,
            Association::Gated,
            Association::Optimal,
        ]
        .into_iter()
        .find(|a| a.name() == s)
        .ok_or_else(|| format!("unknown association '{s}' (valid: greedy, gated, optimal)"))
    }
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
    /// A match farther than this many standard deviations is held back until the next
    /// frame's match, as far out, agrees with it.
    pub suspicious_sigmas: f64,
    /// Frames that arrived without a sighting of a robot after which it is lost and must
    /// be found again. A frame that never arrived (dropped by the camera or the network)
    /// is no evidence that a robot has gone: it only widens the gate.
    pub robot_lost_frames: u32,
    /// Longest time a robot may go unseen, frames arrived or not, before it is lost, s:
    /// after a blackout the robots have gone where no prediction follows them.
    pub robot_lost_s: f64,
    /// Consecutive frames on a consistent course that find a lost robot again, and how
    /// far from its course a sighting may lie, mm.
    pub robot_confirm_frames: u32,
    pub robot_confirm_tolerance: f64,
    /// How the ball is kept.
    pub ball: BallTrackerConfig,
    /// Weight of the newest finite difference in the velocity estimates of
    /// [`Association::Greedy`] robots (0..1).
    pub velocity_smoothing: f64,
    /// Believe the robot numbers a vision system reads (SSL vision): a detection that
    /// carries one is matched to that robot only, wherever it is. Off for the paper's
    /// vision, which reads none (and in our matches, which play without them).
    pub use_ids: bool,
}

impl Default for TrackerConfig {
    fn default() -> Self {
        TrackerConfig {
            association: Association::Gated,
            max_displacement: 40.0,
            robot_acceleration_noise: 3000.0,
            robot_measurement_noise: 3.0,
            robot_top_speed: 900.0,
            gate_sigmas: 6.0,
            suspicious_sigmas: 3.0,
            robot_lost_frames: 3,
            robot_lost_s: 0.2,
            robot_confirm_frames: 3,
            robot_confirm_tolerance: 20.0,
            ball: BallTrackerConfig::default(),
            velocity_smoothing: 0.5,
            use_ids: false,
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
    /// a margin for noise; and the fastest ball its robots can send.
    pub fn for_profile(profile: &Profile) -> TrackerConfig {
        let defaults = TrackerConfig::default();
        TrackerConfig {
            max_displacement: profile.robot.top_speed / profile.camera_rate + 10.0,
            robot_top_speed: profile.robot.top_speed,
            ball: BallTrackerConfig {
                top_speed: profile.ball.top_speed,
                ..defaults.ball
            },
            ..defaults
        }
    }
}

#[derive(Debug, Clone)]
struct RobotTrack {
    id: RobotId,
    /// The last measured position ([`Association::Greedy`] keeps only this).
    position: Vec2,
    heading: Option<f64>,
    /// How fast the measured heading turns, rad/s, and when it was last measured:
    /// a prediction past the last frame ([`Tracker::predicted`]) turns it on.
    turn_rate: f64,
    heading_t: f64,
    velocity: Vec2,
    last_seen: f64,
    /// Frames that arrived since `last_seen` without a sighting of this robot.
    missed: u32,
    /// The motion filter of [`Association::Gated`].
    filter: RobotFilter,
    /// The search for this robot while it is lost.
    search: Confirmation,
    /// The last match, held back because it lay far out in the gate, and its time.
    held_back: Option<(Vec2, f64)>,
}

impl RobotTrack {
    /// Lost, to be found again rather than matched frame by frame: unseen in more than
    /// `robot_lost_frames` frames that arrived, or for longer than `robot_lost_s`.
    fn is_lost(&self, t: f64, config: &TrackerConfig) -> bool {
        self.missed >= config.robot_lost_frames || t - self.last_seen > config.robot_lost_s
    }
}

/// Longest span a heading's turn rate is measured over, and predicted over, s.
pub const MAX_TURN_SPAN: f64 = 0.2;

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
    /// Keep the patch headings of the opponents too.
    all_headings: bool,
    /// With [`TrackerConfig::use_ids`]: robot numbers read that no track has yet, each
    /// looked for on a consistent course before it becomes a robot of the model.
    newcomers: std::collections::BTreeMap<RobotId, Confirmation>,
}

#[derive(Debug, Clone, Default)]
struct Scratch {
    points: Vec<Vec2>,
    headings: Vec<Option<f64>>,
    tracks: Vec<usize>,
    anchors: Vec<Vec2>,
}

impl Tracker {
    /// An observer's tracker: every robot's patch heading is kept (for tools that watch
    /// a match from outside, like `robosoccer track`); its models are from blue's side.
    pub fn observer(profile: &Profile, config: TrackerConfig) -> Tracker {
        Tracker {
            all_headings: true,
            ..Tracker::new(TeamColor::Blue, profile, config)
        }
    }

    pub fn new(team: TeamColor, profile: &Profile, config: TrackerConfig) -> Tracker {
        Tracker {
            team,
            field: profile.field,
            config,
            frame_period: profile.frame_period(),
            robots: Vec::new(),
            ball: BallTracker::new(config.ball, profile),
            t: 0.0,
            scratch: Scratch::default(),
            all_headings: false,
            newcomers: std::collections::BTreeMap::new(),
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
                heading: (self.all_headings || id.team == self.team).then_some(pose.heading),
                turn_rate: 0.0,
                heading_t: t,
                velocity: Vec2::zeros(),
                last_seen: t,
                missed: 0,
                filter: RobotFilter::at(pose.position, t, &self.config.motion_noise()),
                search: Confirmation::default(),
                held_back: None,
            })
            .collect();
        self.ball.reset(t, ball);
        self.newcomers.clear();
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

    /// When the newest frame the tracker took was captured, s.
    pub fn time(&self) -> f64 {
        self.t
    }

    /// How fast robot `id`'s measured heading turns, rad/s (0 for a robot without a
    /// measured heading, or not tracked).
    pub fn turn_rate(&self, id: RobotId) -> f64 {
        self.robots
            .iter()
            .find(|r| r.id == id && r.heading.is_some())
            .map_or(0.0, |r| r.turn_rate)
    }

    /// The world model as of the newest frame taken, predicted nowhere.
    pub fn current(&self, attack_sign: f64) -> WorldModel {
        self.model(attack_sign)
    }

    /// The world model predicted to time `t` from what the tracker knows, without taking
    /// a frame (a camera frame lost or still on its way: the team decides on where its
    /// tracks' motion has taken them since, not on the last frame over again). Headings
    /// turn on at their measured rate, for at most `MAX_TURN_SPAN` (0.2 s).
    pub fn predicted(&self, t: f64, attack_sign: f64) -> WorldModel {
        let mut ahead = self.clone();
        let nothing = DetectionFrame {
            t,
            ..Default::default()
        };
        let mut model = ahead.update(&nothing, attack_sign);
        for estimate in model.ours.iter_mut().chain(model.opponents.iter_mut()) {
            let Some(track) = self.robots.iter().find(|r| r.id == estimate.id) else {
                continue;
            };
            if let (Some(h), Some(measured)) = (estimate.heading.as_mut(), track.heading) {
                let ahead_s = (t - track.heading_t).clamp(0.0, MAX_TURN_SPAN);
                *h = normalize_angle(measured + track.turn_rate * ahead_s);
            }
        }
        model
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
        let mut ids: Vec<Option<u8>> = Vec::new();
        for d in frame.robots.iter().filter(|d| d.team == team) {
            points.push(Vec2::new(d.x, d.y));
            headings.push(d.orientation_rad);
            if self.config.use_ids {
                ids.push(d.id);
            }
        }
        let config = self.config;
        let period = self.frame_period;
        tracks.clear();
        tracks.extend((0..self.robots.len()).filter(|&i| self.robots[i].id.team == team));
        let unseen_frames = |r: &RobotTrack| ((t - r.last_seen) / period).round().max(1.0);
        anchors.clear();
        anchors.extend(tracks.iter().map(|&i| {
            let r = &self.robots[i];
            if config.association.filtered() {
                r.filter.predict(t)
            } else {
                r.position
            }
        }));
        let noise = config.motion_noise();
        let bound_of = |k: usize| match config.association {
            Association::Greedy => config.max_displacement,
            // The gate follows the filter's uncertainty, which grows while a robot is
            // unseen; never beyond what the robot could have covered since. A lost robot
            // is not matched frame by frame: it has to be found again (below).
            Association::Gated | Association::Optimal => {
                let r = &self.robots[tracks[k]];
                if r.is_lost(t, &config) {
                    0.0
                } else {
                    let sigma = r.filter.innovation_sigma(t, &noise);
                    (config.gate_sigmas * sigma).min(config.max_displacement * unseen_frames(r))
                }
            }
        };
        let bounds: Vec<f64> = (0..tracks.len()).map(bound_of).collect();
        let bound = |k: usize| bounds[k];
        // Filtered robots are measured against the last frame's stretch of their
        // predicted path: a robot may have stopped dead against another (a collision)
        // during the frame, or kept going. (Not the whole way back to where it was last
        // seen: in a train of robots, the next one stands there now.)
        let steps: Vec<Vec2> = tracks
            .iter()
            .map(|&i| self.robots[i].filter.velocity() * period)
            .collect();
        // Cheap rejection first (most detections are specks far from every robot):
        // farther than the gate from the whole stretch.
        let reach_squared: Vec<f64> = (0..tracks.len())
            .map(|k| {
                let reach = bounds[k] + steps[k].norm();
                reach * reach
            })
            .collect();
        let cost = |k: usize, j: usize| {
            let to_anchor = points[j] - anchors[k];
            if let Some(id) = ids.get(j).copied().flatten() {
                // A number read off the robot: only that robot, and wherever it went.
                let robot = self.robots[tracks[k]].id.number;
                return (id == robot).then(|| to_anchor.norm());
            }
            if to_anchor.norm_squared() > reach_squared[k] {
                return None;
            }
            let d = if config.association.filtered() {
                geometry::distance_to_segment(points[j], anchors[k] - steps[k], anchors[k])
            } else {
                to_anchor.norm()
            };
            (d <= bounds[k]).then_some(d)
        };
        let matches = match config.association {
            Association::Optimal => optimal_assign(tracks.len(), points.len(), cost, bound),
            _ => greedy_assign(tracks.len(), points.len(), cost),
        };
        for (k, &i) in tracks.iter().enumerate() {
            let Some(j) = matches[k] else { continue };
            // A robot whose number was read farther away than it could have driven was
            // put there (a referee's placement): it starts again from rest, there.
            let placed = ids.get(j).copied().flatten().is_some()
                && (points[j] - anchors[k]).norm()
                    > config.max_displacement * unseen_frames(&self.robots[i]);
            let track = &mut self.robots[i];
            let dt = t - track.last_seen;
            if placed {
                track.filter = RobotFilter::moving(points[j], Vec2::zeros(), t, &noise);
                track.held_back = None;
                track.position = points[j];
                track.velocity = Vec2::zeros();
            }
            match config.association {
                _ if placed => {}
                Association::Greedy => {
                    if dt > 0.0 {
                        let measured = (points[j] - track.position) / dt;
                        track.velocity += (measured - track.velocity) * config.velocity_smoothing;
                    }
                    track.position = points[j];
                }
                Association::Gated | Association::Optimal => {
                    // A match far out in the gate may be a spurious detection standing in
                    // for a missed robot: it is held back, and believed only if the next
                    // frame's match, also far out, agrees with it (a collision, a sudden
                    // start); then the robot's motion starts again from the two.
                    let sigma = track.filter.innovation_sigma(t, &noise);
                    let far = (points[j] - anchors[k]).norm() > config.suspicious_sigmas * sigma;
                    match (far, track.held_back) {
                        (false, _) => {
                            track.filter.update(t, points[j], &noise);
                            track.held_back = None;
                        }
                        (true, Some((q, tq)))
                            if t > tq
                                && (points[j] - q).norm()
                                    <= config.max_displacement
                                        * ((t - tq) / period).round().max(1.0) =>
                        {
                            let velocity = (points[j] - q) / (t - tq);
                            track.filter = RobotFilter::moving(points[j], velocity, t, &noise);
                            track.held_back = None;
                        }
                        (true, _) => {
                            track.held_back = Some((points[j], t));
                            continue;
                        }
                    }
                    track.position = points[j];
                    track.velocity = track.filter.velocity();
                }
            }
            if self.all_headings || track.id.team == self.team {
                if let Some(h) = headings[j] {
                    let dt = t - track.heading_t;
                    track.turn_rate = match track.heading {
                        Some(before) if dt > 0.0 && dt <= MAX_TURN_SPAN => {
                            // Half the newest turn, half the rate before: a patch heading
                            // is noisy.
                            0.5 * track.turn_rate + 0.5 * normalize_angle(h - before) / dt
                        }
                        _ => 0.0,
                    };
                    track.heading = Some(h);
                    track.heading_t = t;
                }
            }
            track.last_seen = t;
            track.search.clear();
        }
        if config.association.filtered() {
            self.find_lost_robots(&tracks[..], &points[..], &ids, &matches, t);
        }
        for &i in tracks.iter() {
            let track = &mut self.robots[i];
            track.missed = if track.last_seen < t {
                track.missed.saturating_add(1)
            } else {
                0
            };
        }
        if config.use_ids {
            self.welcome_newcomers(team, &points[..], &headings[..], &ids, &matches, t);
        }
        self.scratch = scratch;
    }

    /// With the robot numbers read (SSL vision), a number no track has is a robot that
    /// came into view (or was not there in the first frames): once it is seen on a
    /// consistent course for `robot_confirm_frames` frames (a spurious pattern is not),
    /// it is tracked from there.
    fn welcome_newcomers(
        &mut self,
        team: TeamColor,
        points: &[Vec2],
        headings: &[Option<f64>],
        ids: &[Option<u8>],
        matches: &[Option<usize>],
        t: f64,
    ) {
        let config = self.config;
        let noise = config.motion_noise();
        let period = self.frame_period;
        let mut sightings: std::collections::BTreeMap<RobotId, Vec<Vec2>> =
            std::collections::BTreeMap::new();
        for (j, id) in ids.iter().enumerate() {
            let Some(number) = *id else { continue };
            let id = RobotId::new(team, number);
            if matches.contains(&Some(j)) || self.robots.iter().any(|r| r.id == id) {
                continue;
            }
            sightings.entry(id).or_default().push(points[j]);
        }
        for id in sightings.keys() {
            self.newcomers.entry(*id).or_default();
        }
        let mut arrived = Vec::new();
        for (id, search) in self.newcomers.iter_mut().filter(|(id, _)| id.team == team) {
            let seen = sightings.get(id).map(Vec::as_slice).unwrap_or(&[]);
            let found = search.feed(
                seen.iter().copied(),
                t,
                config.robot_top_speed + config.robot_confirm_tolerance / period,
                config.robot_confirm_tolerance,
                config.robot_confirm_frames,
            );
            if let Some(found) = found.first() {
                arrived.push((*id, *found));
            }
        }
        for (id, found) in arrived {
            self.newcomers.remove(&id);
            let heading = (self.all_headings || id.team == self.team)
                .then(|| {
                    points
                        .iter()
                        .zip(ids)
                        .position(|(p, i)| *i == Some(id.number) && *p == found.position)
                        .and_then(|j| headings[j])
                })
                .flatten();
            self.robots.push(RobotTrack {
                id,
                position: found.position,
                heading,
                turn_rate: 0.0,
                heading_t: t,
                velocity: found.velocity,
                last_seen: t,
                missed: 0,
                filter: RobotFilter::moving(found.position, found.velocity, t, &noise),
                search: Confirmation::default(),
                held_back: None,
            });
        }
        self.newcomers
            .retain(|id, search| id.team != team || !search.is_empty());
    }

    /// A robot unseen for more than `robot_lost_frames` is looked for among the
    /// detections no other robot took, within the distance it can have covered since it
    /// was last seen, and found again once a chain of them has kept a consistent course
    /// for `robot_confirm_frames` frames.
    fn find_lost_robots(
        &mut self,
        tracks: &[usize],
        points: &[Vec2],
        ids: &[Option<u8>],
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
        // Every lost robot's confirmed chains, then the closest pairs of robot and
        // chain first, one robot per chain: two robots lost in one cluster are told
        // apart by where each was last seen.
        let mut offers: Vec<(f64, usize, crate::confirmation::Candidate)> = Vec::new();
        for &i in tracks {
            let track = &mut self.robots[i];
            if !track.is_lost(t, &config) {
                continue;
            }
            let unseen = ((t - track.last_seen) / period).round();
            let reach = config.max_displacement * unseen;
            let last = track.position;
            let number = track.id.number;
            // A number read off a detection says whose it is: another robot's is no
            // sighting of this one.
            let near = points
                .iter()
                .zip(&taken)
                .enumerate()
                .filter(|(j, (p, taken))| {
                    !**taken
                        && (**p - last).norm() <= reach
                        && ids.get(*j).copied().flatten().is_none_or(|id| id == number)
                })
                .map(|(_, (p, _))| *p);
            for found in track.search.feed(
                near,
                t,
                config.robot_top_speed + config.robot_confirm_tolerance / period,
                config.robot_confirm_tolerance,
                config.robot_confirm_frames,
            ) {
                offers.push(((found.position - last).norm(), i, found));
            }
        }
        offers.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let mut claimed: Vec<Vec2> = Vec::new();
        let mut found_again: Vec<usize> = Vec::new();
        for (_, i, found) in offers {
            if found_again.contains(&i) || claimed.contains(&found.position) {
                continue;
            }
            claimed.push(found.position);
            found_again.push(i);
            let track = &mut self.robots[i];
            track.filter = RobotFilter::moving(found.position, found.velocity, t, &noise);
            track.position = found.position;
            track.velocity = found.velocity;
            track.last_seen = t;
        }
    }

    fn model(&self, attack_sign: f64) -> WorldModel {
        let period = self.frame_period;
        let association = self.config.association;
        let lost_frames = self.config.robot_lost_frames;
        let estimate = |r: &RobotTrack| RobotEstimate {
            id: r.id,
            // An unseen robot is where its motion has taken it, up to when it was lost
            // (the paper's greedy scheme assumes it stationary).
            position: if association.filtered() {
                let lost_after = r.filter.time() + lost_frames as f64 * period;
                r.filter.predict(self.t.min(lost_after))
            } else {
                r.position
            },
            heading: r.heading.or_else(|| heading_from_motion(r.velocity)),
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
            situation: Situation::default(),
            restart: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use field::{FieldProfile, RobotDetection};

    #[test]
    fn a_prediction_turns_a_turning_robot_on_and_leaves_the_tracker_as_it_was() {
        let profile = FieldProfile::Robocup97.profile();
        let mut tracker = Tracker::new(
            TeamColor::Blue,
            &profile,
            TrackerConfig::for_profile(&profile),
        );
        let id = RobotId::new(TeamColor::Blue, 0);
        tracker.reset(0.0, &[(id, Pose::new(0.0, 0.0, 0.0))], None);
        // Turning on the spot at 3 rad/s, seen every frame.
        let period = profile.frame_period();
        let frame = |k: u32| DetectionFrame {
            t: k as f64 * period,
            balls: Vec::new(),
            robots: vec![RobotDetection {
                team: TeamColor::Blue,
                x: 0.0,
                y: 0.0,
                orientation_rad: Some(3.0 * k as f64 * period),
                id: None,
            }],
        };
        for k in 1..=10 {
            tracker.update(&frame(k), 1.0);
        }
        let seen = tracker.update(&frame(11), 1.0);
        let later = 13.0 * period;
        let predicted = tracker.predicted(later, 1.0);
        let heading = predicted.ours[0].heading.unwrap_or(f64::NAN);
        // Two frames on at 3 rad/s: 0.2 rad further than last seen.
        assert!((heading - 3.0 * later).abs() < 0.02, "{heading}");
        assert!((predicted.t - later).abs() < 1e-12);
        // The tracker itself has not moved on: the next frame is taken as before.
        let again = tracker.update(&frame(11), 1.0);
        assert_eq!(again.ours[0].heading, seen.ours[0].heading);
    }
}
