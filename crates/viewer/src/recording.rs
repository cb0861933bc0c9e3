//! Recorded matches in the viewer (`robosoccer view FILE`): our match log (`match
//! --record`, one viewer message a line) or an SSL log file (`match --log`, ssl-vision, the
//! game controller) whose detections our tracker follows (Section 3.3 of the paper), served
//! with a timeline, seeking, stepping and any speed.

use crate::live::{predicted_path, robot_view, ViewError, RECENT_EVENTS};
use crate::{Control, EventView, Frame, Scene, Timeline, Viewer};
use field::{FieldProfile, RobotFrame, RobotId};
use std::io::BufRead;
use std::net::SocketAddr;
use std::path::Path;
use std::time::{Duration, Instant};

/// A recorded match, ready to replay.
#[derive(Debug, Clone)]
pub struct Recording {
    pub scene: Scene,
    /// In time order.
    pub frames: Vec<Frame>,
}

/// Reads our match log (`match --record`) or an SSL log file (`match --log`, ssl-vision,
/// the game controller), whichever `path` is.
pub fn load_recording(path: &Path) -> Result<Recording, ViewError> {
    let name = path.display().to_string();
    let file = std::fs::File::open(path).map_err(|e| ViewError::Read {
        path: name.clone(),
        reason: format!("cannot read: {e}"),
    })?;
    read_recording(std::io::BufReader::new(file), &name)
}

/// [`load_recording`] from any reader; `name` names it in errors.
pub fn read_recording(mut reader: impl BufRead, name: &str) -> Result<Recording, ViewError> {
    let name = name.to_string();
    let read_error = |reason: String| ViewError::Read {
        path: name.clone(),
        reason,
    };
    let head = reader
        .fill_buf()
        .map_err(|e| read_error(format!("cannot read: {e}")))?;
    let ssl = head.starts_with(b"SSL_LOG_FILE") || head.starts_with(&[0x1f, 0x8b]);
    let mut recording = if ssl {
        let log = ssl::log::from_reader(reader).map_err(|e| read_error(e.to_string()))?;
        ssl_recording(log, &name)?
    } else {
        our_recording(reader, &name)?
    };
    if recording.frames.is_empty() {
        return Err(ViewError::Empty(name));
    }
    recording.frames.sort_by(|a, b| a.t.total_cmp(&b.t));
    let mut events: Vec<EventView> = Vec::new();
    for frame in &recording.frames {
        for e in &frame.events {
            if !events.iter().any(|k| k.t == e.t && k.text == e.text) {
                events.push(e.clone());
            }
        }
    }
    events.sort_by(|a, b| a.t.total_cmp(&b.t));
    let (start, end) = (
        recording.frames[0].t,
        recording.frames[recording.frames.len() - 1].t,
    );
    recording.scene.source = "replay".into();
    recording.scene.driven = None;
    recording.scene.camera_extent = None;
    recording.scene.timeline = Some(Timeline { start, end, events });
    Ok(recording)
}

fn our_recording(mut file: impl BufRead, name: &str) -> Result<Recording, ViewError> {
    let mut scene = None;
    let mut frames = Vec::new();
    let mut line = String::new();
    for i in 0.. {
        let line_error = |reason: String| ViewError::Line {
            path: name.to_string(),
            line: i + 1,
            reason,
        };
        line.clear();
        if file
            .read_line(&mut line)
            .map_err(|e| line_error(e.to_string()))?
            == 0
        {
            break;
        }
        if line.trim().is_empty() {
            continue;
        }
        // A last line without its newline was cut short by a writer that was killed:
        // the recording ends at the last whole line.
        let whole = line.ends_with('\n');
        match serde_json::from_str::<crate::ServerMessage>(&line) {
            Ok(crate::ServerMessage::Scene(s)) => scene = Some(s),
            Ok(crate::ServerMessage::Frame(f)) if scene.is_some() => frames.push(f),
            Ok(crate::ServerMessage::Frame(_)) => {
                return Err(line_error("a frame before the scene".into()))
            }
            Err(_) if !whole => break,
            Err(e) => return Err(line_error(format!("not a robosoccer match log line ({e})"))),
        }
    }
    let scene = scene.ok_or_else(|| ViewError::Empty(name.to_string()))?;
    Ok(Recording { scene, frames })
}

/// An SSL log as a recording: the detections tracked by our tracker (robots, ball and the
/// EKF's predicted path), the score and team names from the referee messages, a goal
/// event wherever a score goes up.
fn ssl_recording<R: std::io::Read>(
    log: ssl::log::LogReader<R>,
    name: &str,
) -> Result<Recording, ViewError> {
    use ssl::prost::Message;
    let read_error = |reason: String| ViewError::Read {
        path: name.to_string(),
        reason,
    };
    let mut geometry: Option<ssl::proto::SslGeometryData> = None;
    let mut teams = ["blue".to_string(), "yellow".to_string()];
    // (time, blue, yellow) whenever the score changes, and the first detection's time.
    let mut scores: Vec<(f64, [u32; 2])> = Vec::new();
    let mut camera_frames: Vec<(f64, ssl::proto::SslDetectionFrame)> = Vec::new();
    let mut t0: Option<i64> = None;
    let mut camera_ids = std::collections::BTreeSet::new();
    for record in log {
        let record = record.map_err(|e| read_error(e.to_string()))?;
        let origin = *t0.get_or_insert(record.timestamp_ns);
        let t = ssl::log::seconds_between(origin, record.timestamp_ns);
        match record.kind {
            ssl::log::types::VISION_2014 => {
                let Ok(packet) = ssl::proto::SslWrapperPacket::decode(&record.payload[..]) else {
                    continue;
                };
                if packet.geometry.is_some() {
                    geometry = packet.geometry;
                }
                if let Some(d) = packet.detection {
                    camera_ids.insert(d.camera_id);
                    camera_frames.push((t, d));
                }
            }
            ssl::log::types::REFBOX_2013 => {
                let Ok(referee) = ssl::proto::Referee::decode(&record.payload[..]) else {
                    continue;
                };
                teams = [referee.blue.name.clone(), referee.yellow.name.clone()];
                let score = [referee.blue.score, referee.yellow.score];
                if scores.last().map(|(_, s)| *s) != Some(score) {
                    scores.push((t, score));
                }
            }
            _ => {}
        }
    }
    let profile = geometry
        .as_ref()
        .and_then(ssl::convert::profile_of)
        .unwrap_or(FieldProfile::Robocup97)
        .profile();
    // The field drawn is the one the log describes, whatever profile tracks it.
    let field = geometry
        .as_ref()
        .map_or(profile.field, |g| ssl::convert::field_of(&g.field));
    let ball_radius = geometry
        .as_ref()
        .and_then(|g| g.field.ball_radius)
        .map(f64::from);
    // ssl-vision sends a frame per camera: the tracker gets one frame of the whole field
    // per cycle of the cameras.
    let mut merger = ssl::merge::CameraMerger::new(camera_ids.len());
    let detections: Vec<field::DetectionFrame> = camera_frames
        .into_iter()
        .filter_map(|(t, d)| merger.push(d).map(|m| (t, m)))
        .map(|(t, m)| ssl::convert::detection_frame_of(&m, t))
        .collect();
    let frames_in = detections
        .into_iter()
        .enumerate()
        .map(|(i, f)| Ok((i + 1, Ok(f))));
    let mut tracked = Vec::new();
    tracking::recorded::track_frames(
        frames_in,
        &profile,
        tracking::TrackerConfig {
            use_ids: true,
            ..tracking::TrackerConfig::for_profile(&profile)
        },
        0.0,
        profile.robots_per_team,
        |f| tracked.push(f.clone()),
    )
    .map_err(|e| read_error(e.to_string()))?;
    let mut goals: Vec<EventView> = Vec::new();
    for pair in scores.windows(2) {
        let ((_, before), (t, after)) = (pair[0], pair[1]);
        for (i, team) in ["blue", "yellow"].iter().enumerate() {
            if after[i] > before[i] {
                goals.push(EventView {
                    t,
                    kind: "goal".into(),
                    text: format!("goal for {team} ({} : {})", after[0], after[1]),
                });
            }
        }
    }
    let base = RobotFrame::Base;
    let frames = tracked
        .iter()
        .map(|f| {
            let score = scores
                .iter()
                .rev()
                .find(|(t, _)| *t <= f.t)
                .map_or([0, 0], |(_, s)| *s);
            let recent: Vec<EventView> = goals.iter().filter(|g| g.t <= f.t).cloned().collect();
            Frame {
                t: f.t,
                score,
                paused: false,
                speed: 1.0,
                robots: f
                    .robots
                    .iter()
                    .map(|r| {
                        let id = RobotId::new(r.team, r.id);
                        let at = field::Vec2::new(r.x, r.y);
                        robot_view(id, at, r.orientation_rad, base, None)
                    })
                    .collect(),
                ball: f.ball.as_ref().map(|b| [b.x, b.y]),
                predicted: f
                    .ball
                    .as_ref()
                    .map(|b| {
                        predicted_path(tracking::BallEstimate {
                            position: field::Vec2::new(b.x, b.y),
                            velocity: field::Vec2::new(b.vx, b.vy),
                            lambda: b.lambda,
                            time_step: profile.frame_period(),
                            covariance: [[0.0; 5]; 5],
                        })
                    })
                    .unwrap_or_default(),
                events: recent[recent.len().saturating_sub(RECENT_EVENTS)..].to_vec(),
                detections: None,
                camera: None,
            }
        })
        .collect();
    let duration = tracked.last().map_or(0.0, |f| f.t);
    Ok(Recording {
        scene: Scene {
            title: format!("{} vs {} (SSL log)", teams[0], teams[1]),
            field,
            ball_radius: ball_radius.unwrap_or(profile.ball.radius()),
            teams,
            duration,
            source: "replay".into(),
            timeline: None,
            driven: None,
            camera_extent: None,
        },
        frames,
    })
}

/// Serves `recording` until `stop` says so: plays it from `speed` on at the page's speed,
/// pauses at its end, seeks and steps as asked. `announce` hears the address.
pub fn replay(
    recording: &Recording,
    addr: SocketAddr,
    speed: f64,
    mut announce: impl FnMut(SocketAddr),
    stop: impl Fn() -> bool,
) -> Result<(), ViewError> {
    let viewer = Viewer::start(addr, &recording.scene)?;
    announce(viewer.addr());
    let frames = &recording.frames;
    let events: &[EventView] = recording
        .scene
        .timeline
        .as_ref()
        .map_or(&[], |t| &t.events[..]);
    let (start, end) = (frames[0].t, frames[frames.len() - 1].t);
    let mut cursor = start;
    let (mut paused, mut speed) = (false, speed);
    let mut last = Instant::now();
    let mut shown: Option<(usize, bool, f64)> = None;
    // The frame showing at `t`: the last one at or before it.
    let at = |t: f64| {
        frames
            .partition_point(|f| f.t <= t + 1e-9)
            .saturating_sub(1)
    };
    while !stop() {
        for control in viewer.take_controls() {
            match control {
                Control::Pause => paused = true,
                Control::Play => {
                    if cursor >= end {
                        cursor = start;
                    }
                    paused = false;
                }
                Control::Speed { speed: s } => speed = s,
                Control::Step => {
                    paused = true;
                    cursor = frames.get(at(cursor) + 1).map_or(end, |f| f.t);
                }
                Control::Seek { t } => cursor = t.clamp(start, end),
                Control::Drive { .. } => {}
            }
        }
        let now = Instant::now();
        if !paused {
            cursor += (now - last).as_secs_f64() * speed;
            if cursor >= end {
                cursor = end;
                paused = true;
            }
        }
        last = now;
        let index = at(cursor);
        if shown != Some((index, paused, speed)) {
            let t = frames[index].t;
            let upto = events.partition_point(|e| e.t <= t + 1e-9);
            let frame = Frame {
                paused,
                speed,
                events: events[upto.saturating_sub(RECENT_EVENTS)..upto].to_vec(),
                ..frames[index].clone()
            };
            viewer.publish(&frame);
            shown = Some((index, paused, speed));
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    Ok(())
}
