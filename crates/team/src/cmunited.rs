//! The CMUnited-97 team (paper section 4.2), from its building blocks: each robot's brain
//! reads the same world model and the same locker-room agreement, so that all brains
//! agree on roles and modes without talking. Robot 0 is the goalkeeper (long frame, its
//! own behaviour); the others play positions of the formation, switch positions when
//! chasing the ball into a teammate's region, and take the active, auxiliary or inactive
//! mode; the active robot passes or shoots by the obstruction-free index.

use crate::evaluation::{choose_kick, Kick};
use crate::formation::LockerRoom;
use crate::goalkeeper::{goalkeeper_target, GoalkeeperParams};
use crate::modes::{Mode, Modes};
use crate::roles::Roles;
use crate::{Brain, Team};
use field::{normalize_angle, Field, Pose, Profile, RobotCommand, RobotFrame, RobotModel, Vec2};
use skills::{
    go_to_point, go_to_pose, handle_ball, intermediate_target, within_limits, AvoidanceParams,
    BallAction, BallHandlingParams, Bodies, ControlGains, Obstacle, Unsticker,
};
use tracking::{BallEstimate, RobotEstimate, WorldModel};

pub struct Cmunited {
    agreement: LockerRoom,
}

impl Cmunited {
    pub fn new(agreement: LockerRoom) -> Cmunited {
        Cmunited { agreement }
    }
}

impl Default for Cmunited {
    fn default() -> Self {
        Cmunited::new(LockerRoom::cmunited97())
    }
}

impl Team for Cmunited {
    fn name(&self) -> &'static str {
        "cmunited"
    }

    fn frames(&self, profile: &Profile) -> Vec<RobotFrame> {
        (0..profile.robots_per_team)
            .map(|i| {
                if i == 0 {
                    RobotFrame::Elongated
                } else {
                    RobotFrame::Base
                }
            })
            .collect()
    }

    fn brain(&self, number: u8, profile: &Profile) -> Box<dyn Brain> {
        let roles = Roles::of_formation(&self.agreement, &self.agreement.default_formation)
            .unwrap_or(Roles {
                formation: String::new(),
                positions: Vec::new(),
            });
        Box::new(CmunitedBrain {
            number: number as usize,
            agreement: self.agreement.clone(),
            roles,
            modes: Modes::default(),
            unsticker: Unsticker::default(),
            gains: ControlGains::default(),
            model: profile.robot,
            field: profile.field,
            bodies: Bodies {
                robot_half_length: RobotFrame::Base.length() / 2.0,
                robot_radius: RobotFrame::Base.bounding_radius(),
                ball_radius: profile.ball.radius(),
            },
            scale: Vec2::new(profile.field.length / 2740.0, profile.field.width / 1525.0),
            last_command_speed: 0.0,
            now: 0.0,
        })
    }
}

struct CmunitedBrain {
    number: usize,
    agreement: LockerRoom,
    roles: Roles,
    modes: Modes,
    unsticker: Unsticker,
    gains: ControlGains,
    model: RobotModel,
    field: Field,
    bodies: Bodies,
    /// The agreement's positions are for the robocup97 field; other fields scale them.
    scale: Vec2,
    last_command_speed: f64,
    /// The time of the frame being decided, s.
    now: f64,
}

/// A world model seen from the side that attacks +x (positions turned by half a turn for
/// a team attacking -x; a robot's own commands do not change under that turn).
fn attacking_plus_x(world: &WorldModel) -> WorldModel {
    if world.attack_sign > 0.0 {
        return world.clone();
    }
    let turn = |r: &RobotEstimate| RobotEstimate {
        position: -r.position,
        velocity: -r.velocity,
        heading: r.heading.map(|h| normalize_angle(h + std::f64::consts::PI)),
        ..*r
    };
    WorldModel {
        attack_sign: 1.0,
        ball: world.ball.map(|b| BallEstimate {
            position: -b.position,
            velocity: -b.velocity,
            ..b
        }),
        ours: world.ours.iter().map(turn).collect(),
        opponents: world.opponents.iter().map(turn).collect(),
        ..world.clone()
    }
}

impl CmunitedBrain {
    fn home(&self, position: &str) -> Option<Vec2> {
        let p = self.agreement.positions.get(position)?;
        Some(Vec2::new(
            p.home[0] * self.scale.x,
            p.home[1] * self.scale.y,
        ))
    }

    fn drive(
        &mut self,
        me: &RobotEstimate,
        pose: &Pose,
        target: Vec2,
        heading: Option<f64>,
        obstacles: &[Obstacle],
        avoid: bool,
    ) -> RobotCommand {
        let aim = if avoid {
            intermediate_target(
                pose.position,
                self.bodies.robot_radius,
                target,
                obstacles,
                &self.field,
                &AvoidanceParams::default(),
            )
        } else {
            target
        };
        let command = match heading {
            Some(h) if (aim - target).norm() < 1.0 => go_to_pose(pose, aim, h, 0.1, &self.gains),
            _ => go_to_point(pose, aim, &self.gains),
        }
        .map(|c| within_limits(c, &self.model))
        .unwrap_or(RobotCommand::STOP);
        // Unsticking underneath everything.
        let motion = skills::Motion {
            commanded_speed: self.last_command_speed,
            speed: me.velocity.norm(),
            position: me.position,
        };
        let command = match self.unsticker.update(
            self.now,
            motion,
            obstacles,
            &self.field,
            &skills::UnstickParams::default(),
        ) {
            Some(escape) => go_to_point(pose, escape, &self.gains)
                .map(|c| within_limits(c, &self.model))
                .unwrap_or(RobotCommand::STOP),
            None => command,
        };
        let (l, r) = command.wheel_speeds(self.model.wheel_base);
        self.last_command_speed = (l + r) / 2.0;
        command
    }
}

impl Brain for CmunitedBrain {
    fn decide(&mut self, world: &WorldModel) -> RobotCommand {
        let world = attacking_plus_x(world);
        self.now = world.t;
        let Some(me) = world.robot(self.number as u8).copied() else {
            return RobotCommand::STOP;
        };
        let Some(heading) = me.heading else {
            return RobotCommand::STOP;
        };
        let pose = Pose {
            position: me.position,
            heading,
        };
        let obstacles: Vec<Obstacle> = world
            .others(me.id)
            .map(|r| Obstacle {
                position: r.position,
                radius: RobotFrame::Base.bounding_radius(),
            })
            .collect();
        let f = self.field;
        let goal = Vec2::new(f.half_length() + f.goal_depth / 2.0, 0.0);
        let Some(ball) = world.ball else {
            // No ball: everyone to their place.
            let home = self
                .roles
                .positions
                .get(self.number)
                .and_then(|p| self.home(p))
                .unwrap_or(pose.position);
            return self.drive(&me, &pose, home, None, &obstacles, true);
        };
        if self.number == 0 {
            let target = goalkeeper_target(&ball, &f, -1.0, &GoalkeeperParams::default());
            // Parallel to the goal line: the long frame across the goal.
            return self.drive(
                &me,
                &pose,
                target,
                Some(std::f64::consts::FRAC_PI_2),
                &[],
                false,
            );
        }
        // Everyone computes the same modes from the same world model.
        let distances: Vec<Option<f64>> = (0..self.roles.positions.len())
            .map(|n| {
                if n == 0 {
                    return None;
                }
                world
                    .robot(n as u8)
                    .map(|r| (r.position - ball.position).norm())
            })
            .collect();
        let previous_active = self.modes.active();
        let active = previous_active.or_else(|| {
            distances
                .iter()
                .enumerate()
                .filter_map(|(i, d)| d.map(|d| (i, d)))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .map(|(i, _)| i)
        });
        // The active robot's choice, which tells who the receiver is.
        let opponents: Vec<Vec2> = world.opponents.iter().map(|r| r.position).collect();
        let kick = active.map(|a| {
            let receivers: Vec<(usize, Vec2)> = self
                .roles
                .positions
                .get(a)
                .and_then(|p| self.agreement.positions.get(p))
                .map(|p| {
                    p.passes_to
                        .iter()
                        .filter_map(|name| self.roles.positions.iter().position(|q| q == name))
                        .filter_map(|n| world.robot(n as u8).map(|r| (n, r.position)))
                        .collect()
                })
                .unwrap_or_default();
            choose_kick(
                ball.position,
                goal,
                &receivers,
                &opponents,
                &self.agreement.evaluation.params(),
                self.agreement.evaluation.pass_bias,
            )
        });
        let receiver = match kick {
            Some(Kick::Pass { to, .. }) => Some(to),
            _ => None,
        };
        let modes = self.modes.update(&distances, receiver, 60.0);
        if let Some(a) = self.modes.active() {
            if let Some(r) = world.robot(a as u8) {
                self.roles.switch_on_chase(&self.agreement, a, r.position);
            }
        }
        let params = BallHandlingParams::default();
        match modes.get(self.number).copied().unwrap_or(Mode::Inactive) {
            Mode::Active => {
                let target = match kick {
                    Some(Kick::Pass { to, .. }) => {
                        world.robot(to as u8).map(|r| r.position).unwrap_or(goal)
                    }
                    _ => Vec2::new(
                        goal.x,
                        ball.position
                            .y
                            .clamp(-f.goal_width / 2.0 + 80.0, f.goal_width / 2.0 - 80.0),
                    ),
                };
                let action = handle_ball(
                    &pose,
                    &ball,
                    target,
                    &self.bodies,
                    self.model.top_speed,
                    &f,
                    &params,
                );
                let near_ball = (ball.position - pose.position).norm() < 300.0;
                let point = action.point();
                let command = self.drive(&me, &pose, point, None, &obstacles, !near_ball);
                match (action, command) {
                    (BallAction::GoToAt(_, speed), RobotCommand::Wheels { left, right }) => {
                        let k = (speed / left.abs().max(right.abs()).max(1.0)).min(1.0);
                        RobotCommand::Wheels {
                            left: left * k,
                            right: right * k,
                        }
                    }
                    _ => command,
                }
            }
            Mode::Auxiliary => {
                let action = skills::intercept(
                    &pose,
                    &ball,
                    goal,
                    &self.bodies,
                    self.model.top_speed,
                    &params,
                );
                let home = self
                    .roles
                    .positions
                    .get(self.number)
                    .and_then(|p| self.home(p))
                    .unwrap_or(pose.position);
                let point = action.map(|a| a.point()).unwrap_or(home);
                self.drive(&me, &pose, point, None, &obstacles, true)
            }
            Mode::Inactive => {
                let home = self
                    .roles
                    .positions
                    .get(self.number)
                    .and_then(|p| self.home(p))
                    .unwrap_or(pose.position);
                // Drift with the ball a little, and face it.
                let spot = home
                    + Vec2::new(
                        0.25 * (ball.position.x - home.x),
                        0.3 * (ball.position.y - home.y),
                    );
                let face = (ball.position - spot).y.atan2((ball.position - spot).x);
                self.drive(&me, &pose, spot, Some(face), &obstacles, true)
            }
        }
    }
}
