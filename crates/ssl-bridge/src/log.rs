//! Our matches as SSL log files (`robosoccer match --log FILE`): every camera frame's
//! detections as an `SSL_WrapperPacket` (type 4; geometry first and then once a second),
//! and the referee's state as a `Referee` message ten times a second (type 3). Time is the
//! simulation's, counted from a fixed epoch, so the same seed writes the same file.

use engine::Match;
use field::{DetectionFrame, TeamColor};
use ssl::convert::{detection, geometry, EPOCH_S};
use ssl::log::{types, LogWriter};
use ssl::prost::Message;
use ssl::proto;
use std::io::Write;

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

impl<W: Write> engine::writers::FrameWriter for SslLog<W> {
    fn write_frame(&mut self, game: &Match) -> std::io::Result<()> {
        self.record(game)?;
        // Each frame's records handed to the file: a killed match leaves a log that
        // reads to its last frame.
        self.writer.flush()
    }

    fn finish(self: Box<Self>) -> std::io::Result<()> {
        SslLog::finish(*self)?.flush()
    }
}
