//! Our matches as SSL log files (`robosoccer match --log FILE`): every camera frame's
//! detections as an `SSL_WrapperPacket` (type 4; geometry first and then once a second),
//! and the referee's state as a `Referee` message ten times a second (type 3). Time is the
//! simulation's, counted from a fixed epoch, so the same seed writes the same file.

use crate::game::Match;
use field::{DetectionFrame, TeamColor};
use ssl::log::{types, LogWriter};
use ssl::prost::Message;
use ssl::proto;
use std::io::Write;

/// The Unix time that simulation time 0 is written as (the vectors' epoch).
pub const EPOCH_S: f64 = 1_700_000_000.0;

pub struct SslLog<W: Write> {
    writer: LogWriter<W>,
    frame_number: u32,
    command_counter: u32,
    last_goals: (u32, u32),
}

fn nanos(t: f64) -> i64 {
    ((EPOCH_S + t) * 1e9).round() as i64
}

fn micros(t: f64) -> u64 {
    ((EPOCH_S + t) * 1e6).round() as u64
}

/// The field as SSL geometry (mm).
pub fn geometry(profile: &field::Profile) -> proto::SslGeometryData {
    let f = profile.field;
    let line = |name: &str, x1: f64, y1: f64, x2: f64, y2: f64| proto::SslFieldLineSegment {
        name: name.to_string(),
        p1: proto::Vector2f {
            x: x1 as f32,
            y: y1 as f32,
        },
        p2: proto::Vector2f {
            x: x2 as f32,
            y: y2 as f32,
        },
        thickness: f.line_width as f32,
        r#type: None,
    };
    let (hl, hw) = (f.half_length(), f.half_width());
    proto::SslGeometryData {
        field: proto::SslGeometryFieldSize {
            field_length: f.length.round() as i32,
            field_width: f.width.round() as i32,
            goal_width: f.goal_width.round() as i32,
            goal_depth: f.goal_depth.round() as i32,
            boundary_width: 0,
            field_lines: vec![
                line("TopTouchLine", -hl, hw, hl, hw),
                line("BottomTouchLine", -hl, -hw, hl, -hw),
                line("LeftGoalLine", -hl, -hw, -hl, hw),
                line("RightGoalLine", hl, -hw, hl, hw),
                line("HalfwayLine", 0.0, -hw, 0.0, hw),
            ],
            field_arcs: vec![proto::SslFieldCircularArc {
                name: "CenterCircle".into(),
                center: proto::Vector2f { x: 0.0, y: 0.0 },
                radius: f.center_circle_radius as f32,
                a1: 0.0,
                a2: std::f32::consts::TAU,
                thickness: f.line_width as f32,
                r#type: None,
            }],
            penalty_area_depth: Some(f.goal_area_depth.round() as i32),
            penalty_area_width: Some(f.goal_area_width.round() as i32),
            center_circle_radius: Some(f.center_circle_radius.round() as i32),
            line_thickness: Some(f.line_width.round() as i32),
            ball_radius: Some(profile.ball.radius() as f32),
            ..Default::default()
        },
        calib: Vec::new(),
        models: None,
    }
}

/// The field profile whose size an SSL geometry gives, if any.
pub fn profile_of(geometry: &proto::SslGeometryData) -> Option<field::FieldProfile> {
    let length = geometry.field.field_length as f64;
    field::FieldProfile::ALL
        .into_iter()
        .find(|p| (p.profile().field.length - length).abs() < 1.0)
}

/// One frame of detections as an SSL detection frame of camera 0.
pub fn detection(frame: &DetectionFrame, frame_number: u32) -> proto::SslDetectionFrame {
    let robot = |r: &field::RobotDetection| proto::SslDetectionRobot {
        confidence: 1.0,
        robot_id: r.id.map(u32::from),
        x: r.x as f32,
        y: r.y as f32,
        orientation: r.orientation_rad.map(|o| o as f32),
        pixel_x: 0.0,
        pixel_y: 0.0,
        height: None,
    };
    proto::SslDetectionFrame {
        frame_number,
        t_capture: EPOCH_S + frame.t,
        t_sent: EPOCH_S + frame.t,
        t_capture_camera: None,
        camera_id: 0,
        balls: frame
            .balls
            .iter()
            .map(|b| proto::SslDetectionBall {
                confidence: 1.0,
                area: None,
                x: b.x as f32,
                y: b.y as f32,
                z: None,
                pixel_x: 0.0,
                pixel_y: 0.0,
            })
            .collect(),
        robots_yellow: frame
            .robots
            .iter()
            .filter(|r| r.team == TeamColor::Yellow)
            .map(robot)
            .collect(),
        robots_blue: frame
            .robots
            .iter()
            .filter(|r| r.team == TeamColor::Blue)
            .map(robot)
            .collect(),
    }
}

impl<W: Write> SslLog<W> {
    pub fn new(writer: W) -> std::io::Result<SslLog<W>> {
        Ok(SslLog {
            writer: LogWriter::new(writer)?,
            frame_number: 0,
            command_counter: 0,
            last_goals: (0, 0),
        })
    }

    /// Records the frame the match just played.
    pub fn record(&mut self, game: &Match) -> std::io::Result<()> {
        let t = game.time();
        // What the cameras saw: the perceived detections, or the truth when the match
        // plays on truth.
        let frame = match game.last_detections() {
            Some(frame) => frame.clone(),
            None => truth_frame(game),
        };
        let with_geometry = self.frame_number.is_multiple_of(30);
        let packet = proto::SslWrapperPacket {
            detection: Some(detection(&frame, self.frame_number)),
            geometry: with_geometry.then(|| geometry(game.profile())),
            source: Some(proto::SslSource::Other as i32),
        };
        self.writer
            .record(nanos(t), types::VISION_2014, &packet.encode_to_vec())?;
        if self.frame_number.is_multiple_of(3) {
            let referee = self.referee(game);
            self.writer
                .record(nanos(t), types::REFBOX_2013, &referee.encode_to_vec())?;
        }
        self.frame_number += 1;
        Ok(())
    }

    fn referee(&mut self, game: &Match) -> proto::Referee {
        let r = game.referee();
        let goals = (r.score(TeamColor::Blue), r.score(TeamColor::Yellow));
        if goals != self.last_goals {
            // A goal restarts play: a new command.
            self.command_counter += 1;
            self.last_goals = goals;
        }
        referee_message(
            r,
            game.time(),
            [
                game.team_name(TeamColor::Blue),
                game.team_name(TeamColor::Yellow),
            ],
            self.command_counter,
        )
    }

    pub fn finish(self) -> std::io::Result<W> {
        self.writer.finish()
    }
}

fn truth_frame(game: &Match) -> DetectionFrame {
    let state = game.simulator().state();
    DetectionFrame {
        t: state.t,
        balls: vec![field::BallDetection {
            x: state.ball.position.x,
            y: state.ball.position.y,
        }],
        robots: state
            .robots
            .iter()
            .map(|r| field::RobotDetection {
                team: r.id.team,
                x: r.pose.position.x,
                y: r.pose.position.y,
                orientation_rad: Some(r.pose.heading),
                id: Some(r.id.number),
            })
            .collect(),
    }
}

/// The embedded referee's state at `t` as an SSL Referee message (FORCE_START while
/// playing; `names` are blue's and yellow's).
pub fn referee_message(
    r: &sim::Referee,
    t: f64,
    names: [&str; 2],
    command_counter: u32,
) -> proto::Referee {
    let team = |color: TeamColor, name: &str| proto::referee::TeamInfo {
        name: name.to_string(),
        score: r.score(color),
        red_cards: 0,
        yellow_card_times: Vec::new(),
        yellow_cards: 0,
        timeouts: 0,
        timeout_time: 0,
        goalkeeper: 0,
        ..Default::default()
    };
    let half = r.half_duration();
    let second_half = t >= half;
    let stage = if t >= r.duration() {
        proto::referee::Stage::PostGame
    } else if second_half {
        proto::referee::Stage::NormalSecondHalf
    } else {
        proto::referee::Stage::NormalFirstHalf
    };
    let left = if second_half {
        r.duration() - t
    } else {
        half - t
    };
    proto::Referee {
        packet_timestamp: micros(t),
        stage: stage as i32,
        stage_time_left: Some((left.max(0.0) * 1e6) as i64),
        command: proto::referee::Command::ForceStart as i32,
        command_counter,
        command_timestamp: micros(t),
        yellow: team(TeamColor::Yellow, names[1]),
        blue: team(TeamColor::Blue, names[0]),
        blue_team_on_positive_half: Some(r.attack_sign(TeamColor::Blue) < 0.0),
        ..Default::default()
    }
}
