//! Faults in the loop: what a team on a real field meets (issue 20). A camera that drops
//! frames, a blackout (every detection gone), frames arriving late and unevenly, a robot
//! whose battery dies, a radio that loses bursts of packets, a brain that crashes.
//!
//! A [`FaultSpec`] is parsed from `--faults SPEC`, comma-separated:
//!
//! | fault | meaning |
//! |---|---|
//! | `vision-dropout=0.3` | each camera frame lost with probability 0.3 |
//! | `blackout=2s@60s` | every detection gone for 2 s from match time 60 s |
//! | `jitter=10ms` | each frame late by a uniform 0..10 ms (frames overtaken are lost) |
//! | `latency-spike=200ms@90s` | every frame 200 ms late for one second from 90 s (`200ms@90s+3s`: for 3 s) |
//! | `dead-robot=3@120s` | robot 3 stops answering from 120 s: no command reaches it again |
//! | `radio-burst=0.5s/10s` | every command lost for 0.5 s every 10 s |
//! | `brain-crash=2@30s` | robot 2's brain dies at 30 s and is restarted (its memory lost) |
//!
//! Faults strike the home team's senses and radio (its own camera feed and link); the
//! other team plays undisturbed, so what a fault costs shows in the score. Everything is
//! seeded: the same spec and seed inject the same faults.
//!
//! [`Injector`] applies a spec frame by frame and counts what it injected; [`DelayLine`]
//! holds frames back by a delay (shared with any other latency model). The frames are
//! detection frames (a camera, SSL vision) or any other [`Feed`] (FIRASim's state).

mod delay;
mod spec;

pub use delay::DelayLine;
pub use spec::{Fault, FaultSpec, SpecError};

use field::{DetectionFrame, RobotCommand, RobotId};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// How long a `latency-spike` lasts when its spec gives no `+LENGTH`.
pub const DEFAULT_SPIKE_LENGTH: f64 = 1.0;

/// What was injected, for the match report.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct FaultCounts {
    /// Camera frames lost (dropout, or overtaken by a later frame).
    pub frames_lost: u64,
    /// Frames whose detections were all removed (blackout).
    pub frames_blacked_out: u64,
    /// Frames delivered late (jitter, latency spike).
    pub frames_delayed: u64,
    /// Commands that never reached a robot (radio burst).
    pub commands_lost: u64,
    /// Commands sent to a dead robot.
    pub commands_to_dead: u64,
    /// Brains killed and restarted.
    pub brain_crashes: u64,
}

/// What a feed of frames carries, as the faults see it.
pub trait Feed {
    /// When the frame was captured, s of match time.
    fn t(&self) -> f64;
    /// Removes everything seen in the frame (a blackout); whether anything was.
    fn black_out(&mut self) -> bool;
}

impl Feed for DetectionFrame {
    fn t(&self) -> f64 {
        self.t
    }

    fn black_out(&mut self) -> bool {
        let seen = !self.balls.is_empty() || !self.robots.is_empty();
        self.balls.clear();
        self.robots.clear();
        seen
    }
}

/// Applies a [`FaultSpec`] to one team's loop, frame by frame.
#[derive(Debug, Clone)]
pub struct Injector<F = DetectionFrame> {
    spec: FaultSpec,
    rng: ChaCha8Rng,
    line: DelayLine<F>,
    /// Capture time of the newest frame handed on (later frames only go on).
    last_delivered: f64,
    crashed: Vec<bool>,
    counts: FaultCounts,
}

impl<F: Feed> Injector<F> {
    pub fn new(spec: FaultSpec, seed: u64) -> Injector<F> {
        let crashes = spec.faults.len();
        Injector {
            spec,
            // A stream of its own: the match's other random streams stay as they were.
            rng: ChaCha8Rng::seed_from_u64(seed ^ 0xfa17_5eed_0000_0020),
            line: DelayLine::new(),
            last_delivered: f64::NEG_INFINITY,
            crashed: vec![false; crashes],
            counts: FaultCounts::default(),
        }
    }

    pub fn spec(&self) -> &FaultSpec {
        &self.spec
    }

    pub fn counts(&self) -> FaultCounts {
        self.counts
    }

    /// The camera frame captured at `frame.t` goes through the faults; the answer is the
    /// frame that reaches the tracker now (at `frame.t`), if any. `None`: nothing
    /// arrived this frame (lost, or still on its way); the tracker learns nothing new.
    pub fn perceive(&mut self, mut frame: F) -> Option<F> {
        let now = frame.t();
        let mut delay: f64 = 0.0;
        let mut lost = false;
        for fault in &self.spec.faults {
            match *fault {
                Fault::VisionDropout { probability } => {
                    lost |= self.rng.random::<f64>() < probability;
                }
                Fault::Blackout { at, length } if within(now, at, length) => {
                    self.counts.frames_blacked_out += u64::from(frame.black_out());
                }
                Fault::Jitter { max } => delay += max * self.rng.random::<f64>(),
                Fault::LatencySpike {
                    delay: d,
                    at,
                    length,
                } if within(now, at, length) => {
                    delay += d;
                }
                _ => {}
            }
        }
        if lost {
            self.counts.frames_lost += 1;
        } else {
            if delay > 0.0 {
                self.counts.frames_delayed += 1;
            }
            self.line.push(now + delay, frame);
        }
        // The newest frame that has arrived; older ones that arrived with it are stale.
        let mut newest = None;
        for arrived in self.line.arrived(now) {
            if arrived.t() <= self.last_delivered {
                self.counts.frames_lost += 1; // overtaken by a later frame
                continue;
            }
            if newest.is_some() {
                self.counts.frames_lost += 1; // superseded in the same frame
            }
            self.last_delivered = arrived.t();
            newest = Some(arrived);
        }
        newest
    }

    /// Keeps the commands that reach their robots at match time `t`; the rest are lost
    /// (radio burst) or go to a robot that no longer answers (dead robot). A robot that
    /// hears nothing holds its last command until the robot's command timeout stops it.
    pub fn deliver(&mut self, t: f64, commands: &mut Vec<(RobotId, RobotCommand)>) {
        commands.retain(|(id, _)| self.reaches(t, id.number));
    }

    /// Whether a command sent at match time `t` reaches robot `number` (counted when
    /// it does not).
    pub fn reaches(&mut self, t: f64, number: u8) -> bool {
        for fault in &self.spec.faults {
            match *fault {
                Fault::RadioBurst { length, period } if in_burst(t, length, period) => {
                    self.counts.commands_lost += 1;
                    return false;
                }
                Fault::DeadRobot { robot, at } if robot == number && t >= at => {
                    self.counts.commands_to_dead += 1;
                    return false;
                }
                _ => {}
            }
        }
        true
    }

    /// Whether robot `number` is dead at match time `t` (its battery gone: it stops, and
    /// a simulator that holds commands must stop it).
    pub fn is_dead(&self, t: f64, number: u8) -> bool {
        self.spec
            .faults
            .iter()
            .any(|f| matches!(*f, Fault::DeadRobot { robot, at } if robot == number && t >= at))
    }

    /// The referee placed robots and ball: frames still on their way show a world that
    /// is no more, and are dropped.
    pub fn restart(&mut self) {
        self.line = DelayLine::new();
    }

    /// The robots whose brains crash at match time `t` (each crash once).
    pub fn crashes_due(&mut self, t: f64) -> Vec<u8> {
        let mut due = Vec::new();
        for (i, fault) in self.spec.faults.iter().enumerate() {
            if let Fault::BrainCrash { robot, at } = *fault {
                if t >= at && !self.crashed[i] {
                    self.crashed[i] = true;
                    self.counts.brain_crashes += 1;
                    due.push(robot);
                }
            }
        }
        due
    }
}

fn within(t: f64, at: f64, length: f64) -> bool {
    t >= at && t < at + length
}

fn in_burst(t: f64, length: f64, period: f64) -> bool {
    period > 0.0 && t >= 0.0 && t.rem_euclid(period) < length
}

#[cfg(test)]
mod tests {
    use super::*;
    use field::{BallDetection, TeamColor};

    fn frame(t: f64) -> DetectionFrame {
        DetectionFrame {
            t,
            balls: vec![BallDetection { x: 0.0, y: 0.0 }],
            robots: Vec::new(),
        }
    }

    fn run(spec: &str, seed: u64) -> (Vec<Option<f64>>, FaultCounts) {
        let mut injector = Injector::new(FaultSpec::parse(spec).unwrap(), seed);
        let got = (0..600)
            .map(|i| injector.perceive(frame(i as f64 / 60.0)).map(|f| f.t))
            .collect();
        (got, injector.counts())
    }

    #[test]
    fn dropout_loses_about_its_share_of_frames_the_same_for_the_same_seed() {
        let (got, counts) = run("vision-dropout=0.3", 7);
        let lost = got.iter().filter(|f| f.is_none()).count();
        assert!((130..230).contains(&lost), "{lost}");
        assert_eq!(counts.frames_lost, lost as u64);
        assert_eq!(run("vision-dropout=0.3", 7).0, got);
        assert_ne!(run("vision-dropout=0.3", 8).0, got);
    }

    #[test]
    fn a_blackout_empties_the_frames_of_its_window_only() {
        let mut injector = Injector::new(FaultSpec::parse("blackout=2s@3s").unwrap(), 1);
        for i in 0..600 {
            let t = i as f64 / 60.0;
            let f = injector.perceive(frame(t)).unwrap();
            assert_eq!(f.balls.is_empty(), (3.0..5.0).contains(&t), "t {t}");
        }
        assert_eq!(injector.counts().frames_blacked_out, 120);
    }

    #[test]
    fn late_frames_arrive_in_order_and_a_spike_holds_them_back() {
        let (got, counts) = run("jitter=10ms", 3);
        let delivered: Vec<f64> = got.iter().flatten().copied().collect();
        assert!(delivered.windows(2).all(|w| w[0] < w[1]));
        assert!(counts.frames_delayed > 500);
        let (got, _) = run("latency-spike=200ms@5s", 3);
        // The spike starts: for 200 ms nothing new arrives, then frames 200 ms old.
        assert_eq!(got[300], None);
        assert_eq!(got[310], None);
        // (A frame due a hair after a tick, by rounding, arrives with the next one.)
        let mut arrived = 0;
        for (i, late) in got.iter().enumerate().take(360).skip(313) {
            if let Some(late) = late {
                assert!(
                    (i as f64 / 60.0 - 0.2 - late).abs() < 1.0 / 60.0 + 1e-9,
                    "{i} {late}"
                );
                arrived += 1;
            }
        }
        assert!(arrived > 40, "{arrived}");
        // The spike over, a fresh frame overtakes the late ones still on their way.
        assert_eq!(got[360], Some(6.0));
        assert_eq!(got[361], Some(361.0 / 60.0));
    }

    #[test]
    fn radio_bursts_and_dead_robots_keep_commands_from_their_robots() {
        let mut injector: Injector = Injector::new(
            FaultSpec::parse("radio-burst=0.5s/10s,dead-robot=3@20s").unwrap(),
            1,
        );
        let all = || {
            (0..5)
                .map(|n| (RobotId::new(TeamColor::Blue, n), RobotCommand::STOP))
                .collect::<Vec<_>>()
        };
        let mut c = all();
        injector.deliver(10.2, &mut c);
        assert!(c.is_empty());
        let mut c = all();
        injector.deliver(10.7, &mut c);
        assert_eq!(c.len(), 5);
        let mut c = all();
        injector.deliver(21.0, &mut c);
        assert!(c.iter().all(|(id, _)| id.number != 3) && c.len() == 4);
        assert_eq!(injector.counts().commands_lost, 5);
        assert_eq!(injector.counts().commands_to_dead, 1);
    }

    #[test]
    fn a_brain_crashes_once_when_its_time_comes() {
        let mut injector: Injector =
            Injector::new(FaultSpec::parse("brain-crash=2@30s").unwrap(), 1);
        assert!(injector.crashes_due(29.9).is_empty());
        assert_eq!(injector.crashes_due(30.0), vec![2]);
        assert!(injector.crashes_due(31.0).is_empty());
        assert_eq!(injector.counts().brain_crashes, 1);
    }
}
