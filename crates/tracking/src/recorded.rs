//! Tracking a recorded stream of detection frames offline (`robosoccer track`, replays
//! of SSL logs, and the opening of `robosoccer play`).
//!
//! Input: one JSON detection frame per line (`field::DetectionFrame`). The first frames
//! give the start positions (the paper assumes them known): up to N robots per team, the
//! detections of the first frames that stay where they are through most of the first
//! `START_FRAMES` frames, so that spurious detections (which land somewhere new every
//! frame) are not taken for robots; ids go in order of appearance per team. Output: one
//! tracked frame per valid input line. Bad lines (malformed JSON, missing fields,
//! non-finite numbers, time going backwards) are reported with their line number and
//! skipped; the rest is tracked.

use crate::{Tracker, TrackerConfig, WorldModel};
use field::{DetectionFrame, Pose, Profile, RobotId, TeamColor, Vec2};
use serde::Serialize;
use std::io::BufRead;

/// Frames looked at to tell the robots standing at the start from spurious detections.
const START_FRAMES: usize = 5;

/// A line that could not be tracked.
#[derive(Debug, Clone, PartialEq)]
pub struct SkippedLine {
    /// 1-based.
    pub line: usize,
    pub reason: String,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Predicted {
    pub t: f64,
    pub x: f64,
    pub y: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrackedBall {
    pub x: f64,
    pub y: f64,
    pub vx: f64,
    pub vy: f64,
    pub lambda: f64,
    pub predicted: Predicted,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrackedRobot {
    pub team: TeamColor,
    pub id: u8,
    pub x: f64,
    pub y: f64,
    pub orientation_rad: Option<f64>,
    pub vx: f64,
    pub vy: f64,
}

/// One tracked frame, as `robosoccer track` prints it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrackedFrame {
    pub t: f64,
    pub ball: Option<TrackedBall>,
    pub robots: Vec<TrackedRobot>,
}

impl TrackedFrame {
    fn from_model(model: &WorldModel, predict: f64) -> TrackedFrame {
        let ball = model.ball.map(|b| {
            let p = b.predict(predict);
            TrackedBall {
                x: b.position.x,
                y: b.position.y,
                vx: b.velocity.x,
                vy: b.velocity.y,
                lambda: b.lambda,
                predicted: Predicted {
                    t: model.t + predict,
                    x: p.x,
                    y: p.y,
                },
            }
        });
        let mut robots: Vec<TrackedRobot> = model
            .ours
            .iter()
            .chain(&model.opponents)
            .map(|r| TrackedRobot {
                team: r.id.team,
                id: r.id.number,
                x: r.position.x,
                y: r.position.y,
                orientation_rad: r.heading,
                vx: r.velocity.x,
                vy: r.velocity.y,
            })
            .collect();
        robots.sort_by_key(|r| (r.team, r.id));
        TrackedFrame {
            t: model.t,
            ball,
            robots,
        }
    }

    /// One line for a person.
    pub fn summary(&self) -> String {
        let mut out = format!("t {:8.3}", self.t);
        match &self.ball {
            Some(b) => out.push_str(&format!(
                "  ball ({:7.1}, {:7.1}) v ({:6.0}, {:6.0}) -> ({:7.1}, {:7.1})",
                b.x, b.y, b.vx, b.vy, b.predicted.x, b.predicted.y
            )),
            None => out.push_str("  ball lost"),
        }
        for r in &self.robots {
            out.push_str(&format!("  {}-{} ({:.0}, {:.0})", r.team, r.id, r.x, r.y));
        }
        out
    }
}

/// Checks one input line and returns the frame, or why it cannot be used.
fn check_frame(frame: DetectionFrame, last_t: Option<f64>) -> Result<DetectionFrame, String> {
    if !frame.t.is_finite() {
        return Err("time is not a finite number".into());
    }
    if let Some(last) = last_t {
        if frame.t < last {
            return Err(format!("time goes backwards ({} after {})", frame.t, last));
        }
    }
    let finite = frame
        .balls
        .iter()
        .all(|b| b.x.is_finite() && b.y.is_finite())
        && frame.robots.iter().all(|r| {
            r.x.is_finite() && r.y.is_finite() && r.orientation_rad.is_none_or(f64::is_finite)
        });
    if !finite {
        return Err("a coordinate is not a finite number".into());
    }
    Ok(frame)
}

/// Tracks every frame of `input`, calling `emit` with each tracked frame; returns the
/// lines skipped.
pub fn track_lines(
    input: impl BufRead,
    profile: &Profile,
    config: TrackerConfig,
    predict: f64,
    robots_per_team: usize,
    emit: impl FnMut(&TrackedFrame),
) -> std::io::Result<Vec<SkippedLine>> {
    let frames = input
        .lines()
        .enumerate()
        .filter_map(|(index, line)| match line {
            Ok(line) if line.trim().is_empty() => None,
            Ok(line) => Some(Ok((
                index + 1,
                serde_json::from_str::<DetectionFrame>(&line)
                    .map_err(|e| format!("not a detection frame: {e}")),
            ))),
            Err(e) => Some(Err(e)),
        });
    track_frames(frames, profile, config, predict, robots_per_team, emit)
}

/// Tracks numbered frames (a parse failure is skipped with its reason), calling `emit`
/// with each tracked frame; returns what was skipped.
pub fn track_frames(
    frames: impl Iterator<Item = std::io::Result<(usize, Result<DetectionFrame, String>)>>,
    profile: &Profile,
    config: TrackerConfig,
    predict: f64,
    robots_per_team: usize,
    mut emit: impl FnMut(&TrackedFrame),
) -> std::io::Result<Vec<SkippedLine>> {
    let mut tracker = Tracker::observer(profile, config);
    let mut skipped = Vec::new();
    let mut last_t = None;
    let mut opening: Vec<DetectionFrame> = Vec::new();
    for item in frames {
        let (line, parsed) = item?;
        let frame = match parsed.and_then(|frame| check_frame(frame, last_t)) {
            Ok(frame) => frame,
            Err(reason) => {
                skipped.push(SkippedLine { line, reason });
                continue;
            }
        };
        last_t = Some(frame.t);
        if opening.len() < START_FRAMES {
            opening.push(frame);
            if opening.len() < START_FRAMES {
                continue;
            }
            let (start, ball) = start_positions(&opening, robots_per_team);
            tracker.reset(opening[0].t, &start, ball);
            for frame in opening.iter() {
                let model = tracker.update(frame, 1.0);
                emit(&TrackedFrame::from_model(&model, predict));
            }
            continue;
        }
        let model = tracker.update(&frame, 1.0);
        emit(&TrackedFrame::from_model(&model, predict));
    }
    if opening.len() < START_FRAMES && !opening.is_empty() {
        // A short stream: start from what there is.
        let (start, ball) = start_positions(&opening, robots_per_team);
        tracker.reset(opening[0].t, &start, ball);
        for frame in &opening {
            let model = tracker.update(frame, 1.0);
            emit(&TrackedFrame::from_model(&model, predict));
        }
    }
    Ok(skipped)
}

/// The robots and the ball of the first frames. Robots stand nearly still at the start,
/// spurious detections land somewhere new every frame: for each team, the `per_team`
/// detections of the first two frames found again closest, in the most frames, are the
/// robots; the ball likewise.
pub fn start_positions(
    frames: &[DetectionFrame],
    per_team: usize,
) -> (Vec<(RobotId, Pose)>, Option<Vec2>) {
    // How far a robot may have moved by frame k (from rest, noise included), mm.
    let reach = |k: usize| 15.0 + 10.0 * k as f64;
    // (frames seen, summed distance) of a detection at `p` seen in frame `k0`.
    let score = |p: Vec2, k0: usize, points: &dyn Fn(&DetectionFrame) -> Vec<Vec2>| {
        let mut seen = 0;
        let mut total = 0.0;
        for (k, f) in frames.iter().enumerate() {
            let nearest = points(f)
                .iter()
                .map(|q| (q - p).norm())
                .fold(f64::INFINITY, f64::min);
            if nearest <= reach(k.abs_diff(k0)) {
                seen += 1;
                total += nearest;
            }
        }
        (seen, total)
    };
    let pick = |points: &dyn Fn(&DetectionFrame) -> Vec<Vec2>, count: usize| -> Vec<(Vec2, f64)> {
        let mut candidates: Vec<(Vec2, usize)> =
            points(&frames[0]).into_iter().map(|p| (p, 0)).collect();
        if let Some(second) = frames.get(1) {
            for p in points(second) {
                if candidates.iter().all(|(q, _)| (p - q).norm() > 60.0) {
                    candidates.push((p, 1));
                }
            }
        }
        let mut scored: Vec<(Vec2, usize, f64)> = candidates
            .into_iter()
            .map(|(p, k0)| {
                let (seen, total) = score(p, k0, points);
                (p, seen, total)
            })
            .filter(|(_, seen, _)| *seen * 2 > frames.len())
            .collect();
        scored.sort_by(|a, b| b.1.cmp(&a.1).then(a.2.total_cmp(&b.2)));
        let mut chosen: Vec<(Vec2, f64)> = Vec::new();
        for (p, _, _) in scored {
            if chosen.len() < count && chosen.iter().all(|(q, _)| (p - q).norm() > 60.0) {
                chosen.push((p, 0.0));
            }
        }
        chosen
    };
    let mut start = Vec::new();
    for team in TeamColor::BOTH {
        let points = |f: &DetectionFrame| -> Vec<Vec2> {
            f.robots
                .iter()
                .filter(|d| d.team == team)
                .map(|d| Vec2::new(d.x, d.y))
                .collect()
        };
        let mut chosen = pick(&points, per_team);
        // Ids in order of appearance: by where they stood in the first frame's list.
        let order = |p: &Vec2| {
            frames[0]
                .robots
                .iter()
                .filter(|d| d.team == team)
                .position(|d| (Vec2::new(d.x, d.y) - p).norm() < 1e-9)
                .unwrap_or(usize::MAX)
        };
        chosen.sort_by_key(|(p, _)| order(p));
        // Where the vision reads the robots' numbers (SSL vision), they are the ids.
        let read = |p: &Vec2| {
            frames
                .iter()
                .flat_map(|f| &f.robots)
                .find(|d| d.team == team && (Vec2::new(d.x, d.y) - p).norm() < 30.0)
                .and_then(|d| d.id)
        };
        let mut read_ids: Vec<Option<u8>> = chosen.iter().map(|(p, _)| read(p)).collect();
        let distinct = read_ids
            .iter()
            .flatten()
            .collect::<std::collections::BTreeSet<_>>()
            .len();
        if distinct != read_ids.len() {
            read_ids = vec![None; chosen.len()];
        }
        for (number, ((p, _), id)) in chosen.into_iter().zip(read_ids).enumerate() {
            let number = id.map_or(number, usize::from);
            let heading = frames
                .iter()
                .flat_map(|f| &f.robots)
                .find(|d| d.team == team && (Vec2::new(d.x, d.y) - p).norm() < 30.0)
                .and_then(|d| d.orientation_rad)
                .unwrap_or(0.0);
            start.push((
                RobotId::new(team, number as u8),
                Pose::new(p.x, p.y, heading),
            ));
        }
    }
    let balls =
        |f: &DetectionFrame| -> Vec<Vec2> { f.balls.iter().map(|b| Vec2::new(b.x, b.y)).collect() };
    let ball = pick(&balls, 1).first().map(|(p, _)| *p);
    (start, ball)
}

#[cfg(test)]
mod tests {
    use super::*;
    use field::FieldProfile;

    #[test]
    fn spurious_detections_of_the_first_frame_are_not_taken_for_robots() {
        // Two robots standing still; a different speck each frame.
        let lines: String = (0..10)
            .map(|k| {
                format!(
                    "{{\"t\": {}, \"balls\": [], \"robots\": [{{\"team\": \"blue\", \"x\": {}, \"y\": 400}}, {{\"team\": \"blue\", \"x\": -300, \"y\": 0}}, {{\"team\": \"yellow\", \"x\": 300, \"y\": 0}}]}}\n",
                    k as f64 / 30.0,
                    -1000.0 + 250.0 * k as f64
                )
            })
            .collect();
        let profile = FieldProfile::Robocup97.profile();
        let mut last = None;
        let skipped = track_lines(
            lines.as_bytes(),
            &profile,
            TrackerConfig::for_profile(&profile),
            0.5,
            5,
            |f: &TrackedFrame| last = Some(f.clone()),
        )
        .unwrap();
        assert!(skipped.is_empty());
        let last = last.unwrap();
        let robots: Vec<(TeamColor, u8, i64)> = last
            .robots
            .iter()
            .map(|r| (r.team, r.id, r.x.round() as i64))
            .collect();
        assert_eq!(
            robots,
            vec![(TeamColor::Blue, 0, -300), (TeamColor::Yellow, 0, 300)]
        );
    }

    #[test]
    fn bad_lines_are_skipped_with_their_reason_and_the_rest_tracked() {
        let input = "\
{\"t\": 0.0, \"balls\": [{\"x\": 0, \"y\": 0}], \"robots\": [{\"team\": \"blue\", \"x\": -500, \"y\": 0, \"orientation_rad\": 0.0}]}
this is not json
{\"t\": 0.033, \"balls\": [], \"robots\": [{\"team\": \"blue\", \"y\": 0}]}
{\"t\": 0.066, \"balls\": [{\"x\": 1e400, \"y\": 0}], \"robots\": []}
{\"t\": -0.5, \"balls\": [], \"robots\": []}

{\"t\": 0.1, \"balls\": [{\"x\": 3, \"y\": 0}], \"robots\": [{\"team\": \"blue\", \"x\": -490, \"y\": 0, \"orientation_rad\": 0.1}]}
";
        let profile = FieldProfile::Robocup97.profile();
        let mut frames = Vec::new();
        let skipped = track_lines(
            input.as_bytes(),
            &profile,
            TrackerConfig::for_profile(&profile),
            0.5,
            1,
            |f: &TrackedFrame| frames.push(f.clone()),
        )
        .unwrap();
        let lines: Vec<usize> = skipped.iter().map(|s| s.line).collect();
        assert_eq!(lines, vec![2, 3, 4, 5]);
        assert!(
            skipped[1].reason.contains("missing field `x`"),
            "{}",
            skipped[1].reason
        );
        assert!(
            skipped[3].reason.contains("backwards"),
            "{}",
            skipped[3].reason
        );
        assert_eq!(
            frames.len(),
            2,
            "a short stream is tracked from what there is"
        );
        let last = &frames[1];
        assert_eq!(last.robots.len(), 1);
        assert_eq!(
            (last.robots[0].team, last.robots[0].id),
            (TeamColor::Blue, 0)
        );
        assert!((last.robots[0].x + 490.0).abs() < 10.0);
        let ball = last.ball.as_ref().expect("the ball from the first frame");
        assert!((ball.predicted.t - 0.6).abs() < 1e-9);
    }
}
