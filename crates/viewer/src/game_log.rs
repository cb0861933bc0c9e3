//! `play --record FILE`: a game played in someone else's simulator (FIRASim, grSim, the
//! ER-Force simulator, or ours serving their protocols) written as our match log, the
//! format of `match --record` that `robosoccer view FILE` replays. The scene, then a frame a line: the team's world model as it decided on it
//! (its robots, the opponents and the ball as its tracker sees them, the ball's predicted
//! path), each of our robots' thought (position, mode, target) and the wheel speeds sent to
//! it, the robots and the ball as the simulator reported them (the frame's detections, so
//! tracker and simulator can be compared), and as events the referee's commands and the
//! goals.
//!
//! Each line is written in one write and handed to the file at once: a client killed
//! mid-game leaves a log that reads to its last whole frame (the reader skips a torn last
//! line).

use crate::live::Recorder;
use crate::EventView;
use field::{DetectionFrame, Profile, RobotCommand, RobotFrame, TeamColor};
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

/// A game being written to our match log.
pub struct GameLog {
    path: PathBuf,
    team: TeamColor,
    team_name: String,
    /// The simulator played in, as the log's title names it.
    simulator: String,
    /// The file until the first frame, when the scene (with the field then known) goes in.
    file: Option<BufWriter<File>>,
    recorder: Option<Recorder<BufWriter<File>>>,
    /// Events since the last frame written.
    pending: Vec<EventView>,
    /// The goals of the last frame, blue's and yellow's.
    goals: [u32; 2],
    failed: Option<std::io::Error>,
    frames: u64,
}

/// What a log failed at: the file and the reason, in one line for the user.
#[derive(Debug)]
pub struct RecordError {
    pub path: PathBuf,
    pub source: std::io::Error,
}

impl std::fmt::Display for RecordError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "writing {}: {}", self.path.display(), self.source)
    }
}

impl std::error::Error for RecordError {}

/// One frame as the team saw it and answered it.
pub struct RecordedFrame<'a> {
    /// The world model the brains decided on.
    pub model: &'a tracking::WorldModel,
    /// Our robots' bodies, in number order.
    pub frames: &'a [RobotFrame],
    /// What each brain made of the frame, in number order.
    pub thoughts: &'a [Option<team::Thought>],
    /// The command sent to each robot, in number order.
    pub sent: &'a [RobotCommand],
    /// What the simulator reported.
    pub detections: &'a DetectionFrame,
    /// Blue's and yellow's goals.
    pub score: [u32; 2],
}

impl GameLog {
    /// Opens `path` for writing (before the game, so a bad path costs no game); the game
    /// is `team_name`'s as `team`, in `simulator` (a name for the title: "grSim").
    pub fn create(
        path: &Path,
        team: TeamColor,
        team_name: &str,
        simulator: &str,
    ) -> Result<GameLog, RecordError> {
        let file = File::create(path).map_err(|source| RecordError {
            path: path.to_path_buf(),
            source,
        })?;
        Ok(GameLog {
            path: path.to_path_buf(),
            team,
            team_name: team_name.to_string(),
            simulator: simulator.to_string(),
            file: Some(BufWriter::new(file)),
            recorder: None,
            pending: Vec::new(),
            goals: [0, 0],
            failed: None,
            frames: 0,
        })
    }

    /// An event at match time `t` (seconds of the log), shown with the next frame.
    pub fn event(&mut self, t: f64, kind: &str, text: String) {
        self.pending.push(EventView {
            t,
            kind: kind.to_string(),
            text,
        });
    }

    /// Writes one frame (and the scene before the first).
    pub fn frame(&mut self, profile: &Profile, frame: RecordedFrame<'_>) {
        if self.failed.is_some() {
            return;
        }
        let t = frame.model.t;
        for (team, i) in [(TeamColor::Blue, 0), (TeamColor::Yellow, 1)] {
            if frame.score[i] > self.goals[i] {
                self.event(t, "goal", format!("goal for {team}"));
            }
        }
        self.goals = frame.score;
        let mut view = crate::live::frame_of_model(frame.model, frame.frames, frame.thoughts);
        view.t = frame.detections.t;
        view.score = frame.score;
        for robot in view.robots.iter_mut().filter(|r| r.team == self.team) {
            if let Some(c) = frame.sent.get(robot.id as usize) {
                let (left, right) = c.wheel_speeds(profile.robot.wheel_base);
                robot.wheels = Some([left.round(), right.round()]);
                robot.sideways = Some(c.sideways().round()).filter(|s| *s != 0.0);
            }
        }
        view.events = std::mem::take(&mut self.pending);
        view.detections = Some(crate::live::detections_of(frame.detections));
        let result = self.write(profile, &view);
        match result {
            Ok(()) => self.frames += 1,
            Err(e) => self.failed = Some(e),
        }
    }

    fn write(&mut self, profile: &Profile, view: &crate::Frame) -> std::io::Result<()> {
        if let Some(file) = self.file.take() {
            let mut scene = crate::live::scene_of_team(profile, self.team, &self.team_name);
            scene.title = format!("{} as {} ({})", self.team_name, self.team, self.simulator);
            scene.source = self.simulator.to_lowercase();
            self.recorder = Some(Recorder::new(file, &scene)?.keeping_detections());
        }
        match &mut self.recorder {
            Some(recorder) => recorder.record(view),
            None => Ok(()),
        }
    }

    /// Frames written so far.
    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// Flushes the file; the first failure of the game, if any.
    pub fn finish(self) -> Result<u64, RecordError> {
        let path = self.path;
        let fail = |source| RecordError {
            path: path.clone(),
            source,
        };
        if let Some(source) = self.failed {
            return Err(fail(source));
        }
        if let Some(recorder) = self.recorder {
            recorder.finish().map_err(fail)?;
        }
        Ok(self.frames)
    }
}
