//! The CMUnited-97 team (paper section 4.2), from its building blocks.
//!
//! Every robot's brain reads the same world model and the same locker-room agreement, so
//! all brains agree on the formation, the roles and the modes without talking, as the
//! paper's robot "minds" did. Robot 0 is the goalkeeper (long frame, its own behaviour);
//! the others play the formation's positions, switch positions when one chases the ball
//! into a teammate's region, and take a mode each:
//!
//! - *active* (closest to the ball): collects or intercepts it, then passes or shoots,
//!   whichever the obstruction-free index values most;
//! - *auxiliary* (the intended receiver): intercepts the moving ball towards the goal;
//! - *inactive*: goes to its position (shifted with the ball) and faces the ball.
//!
//! The formation follows the score and the time left by the agreement's switch rules.
//! [`Ablations`] switch single ideas off to measure what each is worth.

use crate::ablation::{Ablations, Idea};
use crate::evaluation::{choose_kick, Kick};
use crate::formation::{LockerRoom, PositionClass, Tactics};
use crate::goalkeeper::goalkeeper_target;
use crate::modes::{Mode, Modes};
use crate::roles::Roles;
use crate::{Brain, Team, TeamEvent};
use field::{normalize_angle, Field, Pose, Profile, RobotCommand, RobotFrame, RobotModel, Vec2};
use skills::{
    go_to_point, go_to_pose, handle_ball, intermediate_target, within_limits, BallAction, Bodies,
    ControlGains, Obstacle, Unsticker,
};
use tracking::{BallEstimate, RobotEstimate, WorldModel};

/// The CMUnited-97 team: an agreement and the ideas switched off.
pub struct Cmunited {
    agreement: LockerRoom,
    without: Ablations,
}

impl Cmunited {
    pub fn new(agreement: LockerRoom, without: Ablations) -> Cmunited {
        Cmunited { agreement, without }
    }
}

impl Default for Cmunited {
    fn default() -> Self {
        Cmunited::new(LockerRoom::cmunited97(), Ablations::NONE)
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

    fn kickoff_positions(&self, profile: &Profile, kicking: bool) -> Vec<field::Pose> {
        let scale = field_scale(profile);
        let formation = &self.agreement.default_formation;
        let spots = self.agreement.kickoff_positions(formation, kicking);
        if spots.len() != profile.robots_per_team {
            return profile.default_kickoff_positions(profile.robots_per_team, kicking);
        }
        spots
            .into_iter()
            .map(|p| Pose {
                position: p.component_mul(&scale),
                heading: 0.0,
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
            // One brain reports the team's decisions; all of them make the same ones.
            reporter: number == 1,
            agreement: self.agreement.clone(),
            without: self.without,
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
            scale: field_scale(profile),
            last_command_speed: 0.0,
            now: 0.0,
            events: Vec::new(),
        })
    }
}

/// The agreement's coordinates are for the robocup97 field; other fields scale them.
fn field_scale(profile: &Profile) -> Vec2 {
    Vec2::new(profile.field.length / 2740.0, profile.field.width / 1525.0)
}

struct CmunitedBrain {
    number: usize,
    reporter: bool,
    agreement: LockerRoom,
    without: Ablations,
    roles: Roles,
    modes: Modes,
    unsticker: Unsticker,
    gains: ControlGains,
    model: RobotModel,
    field: Field,
    bodies: Bodies,
    scale: Vec2,
    last_command_speed: f64,
    /// The time of the frame being decided, s.
    now: f64,
    events: Vec<TeamEvent>,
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

/// What the whole team decided this frame; every brain computes the same.
struct Plan {
    modes: Vec<Mode>,
    kick: Option<Kick>,
}

impl CmunitedBrain {
    fn tactics(&self) -> &Tactics {
        &self.agreement.tactics
    }

    fn home(&self, number: usize) -> Option<Vec2> {
        let name = self.roles.positions.get(number)?;
        let p = self.agreement.positions.get(name)?;
        Some(p.home().component_mul(&self.scale))
    }

    fn class(&self, number: usize) -> Option<PositionClass> {
        let name = self.roles.positions.get(number)?;
        Some(self.agreement.positions.get(name)?.class)
    }

    /// The ball as the skills see it: predicted from its velocity, or (without
    /// prediction) standing where it is now.
    fn ball_for_skills(&self, ball: &BallEstimate) -> BallEstimate {
        if self.without.uses(Idea::Prediction) {
            *ball
        } else {
            BallEstimate {
                velocity: Vec2::zeros(),
                ..*ball
            }
        }
    }

    /// Formation, roles, modes and the active robot's kick: the team's shared decisions.
    fn plan(&mut self, world: &WorldModel, ball: &BallEstimate) -> Plan {
        if self.without.uses(Idea::FormationSwitching) {
            let situation = world.situation;
            let wanted = self
                .agreement
                .formation_for(situation.goal_difference(), situation.time_left)
                .to_string();
            let from = self.roles.formation.clone();
            if self.roles.change_formation(&self.agreement, &wanted) && self.reporter {
                self.events
                    .push(TeamEvent::FormationSwitch { from, to: wanted });
            }
        }
        let scale = self.scale;
        let ball_at = ball.position.component_div(&scale);
        // Distances to the ball of every field robot, the goalkeeper excluded.
        let distances: Vec<Option<f64>> = (0..self.roles.positions.len())
            .map(|n| {
                if self.class(n) == Some(PositionClass::Goalkeeper) {
                    return None;
                }
                world.robot(n as u8).map(|r| self.effort_to_ball(r, ball))
            })
            .collect();
        let closest = self.modes.active().or_else(|| {
            distances
                .iter()
                .enumerate()
                .filter_map(|(i, d)| d.map(|d| (i, d)))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .map(|(i, _)| i)
        });
        let f = self.field;
        let goal = Vec2::new(f.half_length(), 0.0);
        let opponents: Vec<Vec2> = world.opponents.iter().map(|r| r.position).collect();
        let kick = closest.map(|a| {
            let receivers: Vec<(usize, Vec2)> = if self.without.uses(Idea::Passing) {
                self.roles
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
                    .unwrap_or_default()
            } else {
                Vec::new()
            };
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
        let modes = self
            .modes
            .update(&distances, receiver, self.tactics().mode_hysteresis);
        if self.without.uses(Idea::RoleSwitching) {
            if let Some(a) = self.modes.active() {
                if let Some(other) = self.roles.switch_on_chase(&self.agreement, a, ball_at) {
                    if self.reporter {
                        self.events.push(TeamEvent::RoleSwitch {
                            robots: [a as u8, other as u8],
                            positions: [
                                self.roles.positions[a].clone(),
                                self.roles.positions[other].clone(),
                            ],
                        });
                    }
                }
            }
        }
        Plan { modes, kick }
    }

    /// How far robot `r` is from the ball, counting the detour to get behind it.
    fn effort_to_ball(&self, r: &RobotEstimate, ball: &BallEstimate) -> f64 {
        let d = (r.position - ball.position).norm();
        // A robot on the wrong side of the ball has to go round it.
        if r.position.x < ball.position.x {
            d
        } else {
            d + self.tactics().wrong_side_penalty
        }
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
        let aim = if avoid && self.without.uses(Idea::Avoidance) {
            intermediate_target(
                pose.position,
                self.bodies.robot_radius,
                target,
                obstacles,
                &self.field,
                &self.agreement.avoidance,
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

    fn goalkeeper(&mut self, me: &RobotEstimate, pose: &Pose, ball: &BallEstimate) -> RobotCommand {
        let seen = self.ball_for_skills(ball);
        let target = goalkeeper_target(&seen, &self.field, -1.0, &self.agreement.goalkeeper);
        // Parallel to the goal line: the long frame across the goal.
        self.drive(
            me,
            pose,
            target,
            Some(std::f64::consts::FRAC_PI_2),
            &[],
            false,
        )
    }

    fn active(
        &mut self,
        world: &WorldModel,
        me: &RobotEstimate,
        pose: &Pose,
        ball: &BallEstimate,
        kick: Option<Kick>,
        obstacles: &[Obstacle],
    ) -> RobotCommand {
        let f = self.field;
        let goal = Vec2::new(f.half_length() + f.goal_depth / 2.0, 0.0);
        let target = match kick {
            Some(Kick::Pass { to, .. }) => world
                .robot(to as u8)
                .map(|r| r.position + Vec2::new(self.tactics().pass_lead, 0.0))
                .unwrap_or(goal),
            _ => Vec2::new(
                goal.x,
                ball.position.y.clamp(
                    -f.goal_width / 2.0 + self.tactics().shot_post_margin,
                    f.goal_width / 2.0 - self.tactics().shot_post_margin,
                ),
            ),
        };
        let seen = self.ball_for_skills(ball);
        let action = handle_ball(
            pose,
            &seen,
            target,
            &self.bodies,
            self.model.top_speed,
            &f,
            &self.agreement.ball_handling,
        );
        let near_ball = (ball.position - pose.position).norm() < self.tactics().near_ball;
        let command = self.drive(me, pose, action.point(), None, obstacles, !near_ball);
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

    fn auxiliary(
        &mut self,
        me: &RobotEstimate,
        pose: &Pose,
        ball: &BallEstimate,
        obstacles: &[Obstacle],
    ) -> RobotCommand {
        let f = self.field;
        let goal = Vec2::new(f.half_length() + f.goal_depth / 2.0, 0.0);
        let seen = self.ball_for_skills(ball);
        let action = skills::intercept(
            pose,
            &seen,
            goal,
            &self.bodies,
            self.model.top_speed,
            &self.agreement.ball_handling,
        );
        let point = match action {
            Some(a) => a.point(),
            None => self.home(self.number).unwrap_or(pose.position),
        };
        self.drive(me, pose, point, None, obstacles, true)
    }

    fn inactive(
        &mut self,
        me: &RobotEstimate,
        pose: &Pose,
        ball: &BallEstimate,
        obstacles: &[Obstacle],
    ) -> RobotCommand {
        let home = self.home(self.number).unwrap_or(pose.position);
        let [dx, dy] = self.tactics().inactive_follow;
        // Drift with the ball a little, and face it.
        let spot = home
            + Vec2::new(
                dx * (ball.position.x - home.x),
                dy * (ball.position.y - home.y),
            );
        let face = (ball.position - spot).y.atan2((ball.position - spot).x);
        self.drive(me, pose, spot, Some(face), obstacles, true)
    }
}

impl Brain for CmunitedBrain {
    fn decide(&mut self, world: &WorldModel) -> RobotCommand {
        let world = attacking_plus_x(world);
        self.now = world.t;
        // The team's decisions first: every brain keeps them, seen or not.
        let plan = world.ball.map(|ball| self.plan(&world, &ball));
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
        let (Some(ball), Some(plan)) = (world.ball, plan) else {
            // No ball: everyone to their place.
            let home = self.home(self.number).unwrap_or(pose.position);
            return self.drive(&me, &pose, home, None, &obstacles, true);
        };
        if self.class(self.number) == Some(PositionClass::Goalkeeper) {
            return self.goalkeeper(&me, &pose, &ball);
        }
        match plan
            .modes
            .get(self.number)
            .copied()
            .unwrap_or(Mode::Inactive)
        {
            Mode::Active => self.active(&world, &me, &pose, &ball, plan.kick, &obstacles),
            Mode::Auxiliary => self.auxiliary(&me, &pose, &ball, &obstacles),
            Mode::Inactive => self.inactive(&me, &pose, &ball, &obstacles),
        }
    }

    fn take_events(&mut self) -> Vec<TeamEvent> {
        std::mem::take(&mut self.events)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use field::FieldProfile;

    #[test]
    fn without_prediction_the_skills_see_a_ball_standing_still() {
        let profile = FieldProfile::Robocup97.profile();
        let team = Cmunited::new(
            LockerRoom::cmunited97(),
            Ablations::NONE.without(Idea::Prediction),
        );
        let _ = team.brain(1, &profile);
        let ball = BallEstimate {
            position: Vec2::new(100.0, 0.0),
            velocity: Vec2::new(500.0, 0.0),
            lambda: 0.99,
            time_step: 1.0 / 30.0,
            covariance: [[0.0; 5]; 5],
        };
        let brain = CmunitedBrain {
            without: Ablations::NONE.without(Idea::Prediction),
            ..test_brain(&profile)
        };
        assert_eq!(brain.ball_for_skills(&ball).velocity, Vec2::zeros());
        let brain = test_brain(&profile);
        assert_eq!(brain.ball_for_skills(&ball).velocity, ball.velocity);
    }

    fn test_brain(profile: &Profile) -> CmunitedBrain {
        let agreement = LockerRoom::cmunited97();
        CmunitedBrain {
            number: 1,
            reporter: true,
            roles: Roles::of_formation(&agreement, &agreement.default_formation).unwrap(),
            agreement,
            without: Ablations::NONE,
            modes: Modes::default(),
            unsticker: Unsticker::default(),
            gains: ControlGains::default(),
            model: profile.robot,
            field: profile.field,
            bodies: Bodies {
                robot_half_length: 50.0,
                robot_radius: 70.0,
                ball_radius: 21.0,
            },
            scale: field_scale(profile),
            last_command_speed: 0.0,
            now: 0.0,
            events: Vec::new(),
        }
    }
}
