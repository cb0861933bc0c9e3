//! A scenario's sense-act loop with latency (`robosoccer scenario --latency`): the skill
//! decides on the state its camera showed `vision` ago, predicted on to when its command
//! will reach the wheels, and the command gets there `command` (and up to `jitter`)
//! later. Scenarios have no tracker: the prediction is a perfect tracker's, the exposed
//! state carried on at its own velocities (the ball slowing at its rolling deceleration),
//! and the skill's own robot through the commands already sent (dead reckoning).

use field::{normalize_angle, Profile, RobotCommand, RobotId, WorldState};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sim::latency::InOrderLink;
use sim::{Latency, Simulator};
use std::collections::VecDeque;
use tracking::dead_reckoning::{carry_on, sent_to, Motion, SentCommand};

pub(crate) struct Senses {
    latency: Latency,
    /// Whole frames of vision delay, and the rest the decision waits.
    frames: usize,
    wait: f64,
    rolling_deceleration: f64,
    /// The states exposed, newest last: the last `frames` + 1 of them.
    exposed: VecDeque<WorldState>,
    /// Commands on their way, in the order they fall due.
    on_the_way: VecDeque<(f64, RobotId, RobotCommand)>,
    radio: InOrderLink,
    rng: ChaCha8Rng,
    /// Every command sent, with when it acts: the skill's own robot is carried on
    /// through them.
    sent: Vec<(RobotId, SentCommand)>,
    model: field::RobotModel,
}

impl Senses {
    pub(crate) fn new(latency: Latency, profile: &Profile, seed: u64) -> Senses {
        let (frames, wait) = latency.split_vision(profile.frame_period());
        Senses {
            latency,
            frames: frames as usize,
            wait,
            rolling_deceleration: profile.ball.rolling_deceleration,
            exposed: VecDeque::new(),
            on_the_way: VecDeque::new(),
            radio: InOrderLink::default(),
            rng: ChaCha8Rng::seed_from_u64(seed ^ 0x5e45_e500),
            sent: Vec::new(),
            model: profile.robot,
        }
    }

    /// The world as the skill decides on it this frame. Before the first frames have
    /// arrived it is the oldest state there is: where the trial placed everything.
    pub(crate) fn see(&mut self, sim: &Simulator) -> WorldState {
        let now = sim.state();
        if self.latency.is_none() {
            return now;
        }
        let t = now.t;
        self.exposed.push_back(now);
        while self.exposed.len() > self.frames + 1 {
            self.exposed.pop_front();
        }
        let Some(seen) = self.exposed.front() else {
            return sim.state();
        };
        let acts_at = t + self.wait + self.latency.command + self.latency.jitter / 2.0;
        let mut ahead = carried_on(seen, acts_at - seen.t, self.rolling_deceleration);
        // The skill's own robot is carried on through the commands it sent: at its
        // last velocities it would miss every turn and stop it has already ordered.
        for (robot, was) in ahead.robots.iter_mut().zip(&seen.robots) {
            let sent = sent_to(&self.sent, robot.id);
            if sent.is_empty() {
                continue;
            }
            let motion = Motion {
                pose: was.pose,
                velocity: was.velocity,
                angular_velocity: was.angular_velocity,
            };
            let m = carry_on(motion, seen.t, acts_at, &sent, &self.model);
            robot.pose = m.pose;
            robot.velocity = m.velocity;
            robot.angular_velocity = m.angular_velocity;
        }
        ahead
    }

    /// Sends `command` to robot `id`.
    pub(crate) fn command(&mut self, sim: &mut Simulator, id: RobotId, command: RobotCommand) {
        if self.latency.is_none() {
            let _ = sim.command(id, command);
            return;
        }
        let delay = self.wait + self.latency.command;
        let draw = self.rng.random::<f64>();
        let due = self.radio.due(sim.time(), delay, self.latency.jitter, draw);
        self.on_the_way.push_back((due, id, command));
        // Only commands that can still act after the oldest frame kept are needed.
        let horizon = sim.time() - self.latency.vision - 0.2;
        self.sent.retain(|(_, s)| s.acts_at > horizon);
        self.sent.push((
            id,
            SentCommand {
                acts_at: due,
                command,
            },
        ));
    }

    /// One camera frame of physics, each command handed to its robot at the physics step
    /// it arrives by.
    pub(crate) fn step_frame(&mut self, sim: &mut Simulator) {
        for _ in 0..sim.steps_per_frame() {
            // Times are sums of steps: what is due within a nanosecond has arrived.
            while let Some(&(due, id, command)) = self.on_the_way.front() {
                if due > sim.time() + 1e-9 {
                    break;
                }
                let _ = sim.command(id, command);
                self.on_the_way.pop_front();
            }
            sim.step();
        }
    }
}

/// `state` carried on by `dt` seconds: robots at their velocities and turn rates, the
/// ball at its velocity slowing at `deceleration` (mm/s^2) until it stops.
fn carried_on(state: &WorldState, dt: f64, deceleration: f64) -> WorldState {
    let mut ahead = state.clone();
    let dt = dt.max(0.0);
    ahead.t = state.t + dt;
    for robot in &mut ahead.robots {
        robot.pose.position += robot.velocity * dt;
        robot.pose.heading = normalize_angle(robot.pose.heading + robot.angular_velocity * dt);
    }
    let speed = state.ball.velocity.norm();
    if speed > 0.0 {
        let rolling = if deceleration > 0.0 {
            dt.min(speed / deceleration)
        } else {
            dt
        };
        let travelled = speed * rolling - 0.5 * deceleration.max(0.0) * rolling * rolling;
        let direction = state.ball.velocity / speed;
        ahead.ball.position += direction * travelled;
        ahead.ball.velocity = direction * (speed - deceleration.max(0.0) * rolling);
    }
    ahead
}

#[cfg(test)]
mod tests {
    use super::*;
    use field::{FieldProfile, Vec2};

    #[test]
    fn a_rolling_ball_is_carried_on_until_it_stops() {
        let mut state = WorldState {
            t: 1.0,
            ball: field::BallState {
                position: Vec2::zeros(),
                velocity: Vec2::new(300.0, 0.0),
            },
            robots: Vec::new(),
        };
        let ahead = carried_on(&state, 0.1, 1000.0);
        assert!((ahead.ball.position.x - (30.0 - 5.0)).abs() < 1e-9);
        assert!((ahead.ball.velocity.x - 200.0).abs() < 1e-9);
        assert!((ahead.t - 1.1).abs() < 1e-12);
        // 300 mm/s at 1000 mm/s^2 stops after 0.3 s and 45 mm, however long after.
        let stopped = carried_on(&state, 2.0, 1000.0);
        assert!((stopped.ball.position.x - 45.0).abs() < 1e-9);
        assert!(stopped.ball.velocity.norm() < 1e-9);
        state.ball.velocity = Vec2::zeros();
        assert_eq!(carried_on(&state, 0.5, 1000.0).ball.position, Vec2::zeros());
    }

    #[test]
    fn a_command_reaches_the_robot_after_the_command_delay() {
        let profile = FieldProfile::Robocup97.profile();
        let frames = [field::RobotFrame::Base];
        let moved_after = |latency: &str, steps: usize| {
            let mut sim =
                Simulator::new(&profile, [&frames[..], &[]], sim::SimConfig::default(), 1);
            let me = RobotId::new(field::TeamColor::Blue, 0);
            // Away from the ball at the centre spot, which would push it.
            let start = Vec2::new(-1000.0, 0.0);
            let _ = sim.place_robot(me, field::Pose::new(start.x, start.y, 0.0));
            let mut senses = Senses::new(Latency::parse(latency).unwrap(), &profile, 1);
            senses.command(
                &mut sim,
                me,
                RobotCommand::Velocity {
                    v: 500.0,
                    omega: 0.0,
                },
            );
            for _ in 0..steps {
                senses.step_frame(&mut sim);
            }
            (sim.state().robots[0].pose.position - start).norm()
        };
        assert!(moved_after("0", 1) > 1.0);
        assert!(
            moved_after("command=100ms", 3) < 0.5,
            "3 frames is 100 ms: not yet"
        );
        assert!(moved_after("command=100ms", 5) > 1.0);
    }
}
