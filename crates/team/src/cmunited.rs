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
//! Beyond the paper's words, a pass is played to arrive: a robot without a kicker knocks
//! it at the speed that lets the ball reach the receiver at `pass_arrival_speed`
//! ([`skills::knock_speed`]), and once the ball rolls towards the receiver the pass is
//! *in flight*: the receiver stays auxiliary and runs to meet the ball
//! ([`skills::meet`]) while the passer goes back to its position, until the ball has
//! reached the receiver, turned away or taken longer than it should.
//!
//! The formation follows the score and the time left by the agreement's switch rules.
//! [`Ablations`] switch single ideas off to measure what each is worth.

use crate::ablation::{Ablations, Idea};
use crate::evaluation::{best_kick, kick_options, obstruction_free_index, Kick};
use crate::formation::{LockerRoom, PositionClass, Tactics};
use crate::goalkeeper::goalkeeper_target;
use crate::modes::{Mode, Modes};
use crate::roles::Roles;
use crate::{Brain, KickOption, KickThought, Team, TeamEvent, Thought};
use field::{
    normalize_angle, BallSpec, Field, Pose, Profile, RobotCommand, RobotFrame, RobotModel, Vec2,
};
use skills::{
    go_to_point, go_to_pose, handle_ball, intermediate_target, knock_speed, omni_go_to,
    within_limits, BallAction, Bodies, ControlGains, Obstacle, Unsticker,
};
use tracking::{BallEstimate, Restart, RobotEstimate, WorldModel};

/// How far past the ball a robot aims when it drives straight through it (contesting a
/// crowded ball, the goalkeeper clearing), mm.
const THROUGH_BALL: f64 = 200.0;

/// How long a spin kick lasts, s (about a half turn of a VSS robot).
const SPIN_TIME: f64 = 0.15;

/// `command` slowed so that neither wheel turns faster than `speed` (mm/s); an omni
/// robot's command so that it moves no faster than that.
fn at_most(command: RobotCommand, speed: f64) -> RobotCommand {
    match command {
        RobotCommand::Local {
            forward,
            left,
            omega,
        } => {
            let k = (speed / forward.hypot(left).max(1.0)).min(1.0);
            RobotCommand::Local {
                forward: forward * k,
                left: left * k,
                omega,
            }
        }
        RobotCommand::Wheels { left, right } => {
            let k = (speed / left.abs().max(right.abs()).max(1.0)).min(1.0);
            RobotCommand::Wheels {
                left: left * k,
                right: right * k,
            }
        }
        other => other,
    }
}

/// The CMUnited-97 team: an agreement and the ideas switched off.
pub struct Cmunited {
    agreement: LockerRoom,
    without: Ablations,
}

impl Cmunited {
    pub fn new(agreement: LockerRoom, without: Ablations) -> Cmunited {
        Cmunited { agreement, without }
    }

    /// The agreement for the team size of `profile`: its formations for that many
    /// robots, or (with none) the five-a-side ones, extra robots guarding the goal.
    fn agreement_for(&self, profile: &Profile) -> LockerRoom {
        self.agreement
            .for_team(profile.robots_per_team)
            .unwrap_or_else(|| self.agreement.clone())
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
                    profile.frames.goalkeeper
                } else {
                    profile.frames.player
                }
            })
            .collect()
    }

    fn kickoff_positions(&self, profile: &Profile, kicking: bool) -> Vec<field::Pose> {
        self.formation_kickoff(profile, &self.agreement.default_formation, kicking)
            .unwrap_or_else(|| profile.default_kickoff_positions(profile.robots_per_team, kicking))
    }

    fn formation_kickoff(
        &self,
        profile: &Profile,
        formation: &str,
        kicking: bool,
    ) -> Option<Vec<Pose>> {
        let scale = field_scale(profile);
        let spots = self
            .agreement_for(profile)
            .kickoff_positions(formation, kicking);
        (spots.len() == profile.robots_per_team).then(|| {
            spots
                .into_iter()
                .map(|p| Pose {
                    position: p.component_mul(&scale),
                    heading: 0.0,
                })
                .collect()
        })
    }

    fn brain(&self, number: u8, profile: &Profile) -> Box<dyn Brain> {
        Box::new(CmunitedBrain::new(
            number as usize,
            self.agreement_for(profile),
            self.without,
            profile,
        ))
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
    /// The last command, for unsticking.
    last_command: RobotCommand,
    /// The time of the frame being decided, s.
    now: f64,
    events: Vec<TeamEvent>,
    rules: field::Rules,
    stuck: StuckWatch,
    /// The active robot and the kick it is lining up.
    committed: Option<(usize, Kick)>,
    /// The pass the team has played and is following, if any.
    flight: Option<Flight>,
    /// Since when the ball has stood still against this robot, and the spin kick under
    /// way (until when, and its command).
    jammed_since: Option<f64>,
    spinning: Option<(f64, RobotCommand)>,
    ball_spec: BallSpec,
    /// The last frame's reasoning (seen attacking +x), and the side really attacked.
    thought: Thought,
    attack_sign: f64,
    /// Where an omni robot faces while it drives this frame (rad): the ball, or for the
    /// active robot the way it will kick ([`Tactics::omni_drive`]).
    facing: Option<f64>,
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

/// A pass in flight towards robot `to`, followed until `until` (s).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Flight {
    to: usize,
    until: f64,
}

/// What the whole team decided this frame; every brain computes the same.
struct Plan {
    modes: Vec<Mode>,
    kick: Option<Kick>,
    /// The kick and the alternatives weighed, for the viewer.
    kick_thought: Option<KickThought>,
    /// The robot that waits for a stuck-ball restart, and where.
    restart: Option<(usize, Pose)>,
}

/// The referee's stuck-ball rule, watched from the world model: the ball has stayed
/// within the rule's distance of `anchor` since `since`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct StuckWatch {
    anchor: Vec2,
    since: f64,
}

impl CmunitedBrain {
    fn new(
        number: usize,
        agreement: LockerRoom,
        without: Ablations,
        profile: &Profile,
    ) -> CmunitedBrain {
        let roles =
            Roles::of_formation(&agreement, &agreement.default_formation).unwrap_or(Roles {
                formation: String::new(),
                positions: Vec::new(),
            });
        let gains = agreement.control.gains_for(&profile.robot);
        CmunitedBrain {
            number,
            // One brain reports the team's decisions; all of them make the same ones.
            reporter: number == 1,
            agreement,
            without,
            roles,
            modes: Modes::default(),
            unsticker: Unsticker::default(),
            gains,
            model: profile.robot,
            field: profile.field,
            bodies: Bodies {
                robot_half_length: profile.frames.player.length() / 2.0,
                robot_radius: profile.frames.player.bounding_radius(),
                ball_radius: profile.ball.radius(),
            },
            scale: field_scale(profile),
            last_command: RobotCommand::STOP,
            now: 0.0,
            events: Vec::new(),
            rules: profile.rules,
            stuck: StuckWatch {
                anchor: Vec2::zeros(),
                since: 0.0,
            },
            committed: None,
            flight: None,
            jammed_since: None,
            spinning: None,
            ball_spec: profile.ball,
            thought: Thought::default(),
            attack_sign: 1.0,
            facing: None,
        }
    }

    fn tactics(&self) -> &Tactics {
        &self.agreement.tactics
    }

    /// True when this robot drives as an omnidirectional one ([`Tactics::omni_drive`]).
    fn omni_drives(&self) -> bool {
        self.model.omni && self.tactics().omni_drive
    }

    fn home(&self, number: usize) -> Option<Vec2> {
        let Some(name) = self.roles.positions.get(number) else {
            // Robots beyond the agreement's formations (a team size it has none for)
            // guard the goal, spread across the own half.
            let extra = number - self.roles.positions.len();
            let y = if extra.is_multiple_of(2) { 0.3 } else { -0.3 } * self.field.half_width();
            return Some(Vec2::new(-0.55 * self.field.half_length(), y));
        };
        let p = self.agreement.positions.get(name)?;
        Some(p.home().component_mul(&self.scale))
    }

    fn class(&self, number: usize) -> Option<PositionClass> {
        let Some(name) = self.roles.positions.get(number) else {
            return Some(PositionClass::Defender);
        };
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
                .formation_for(
                    situation.goal_difference(),
                    situation.time_left.unwrap_or(f64::INFINITY),
                )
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
        let robots = world
            .ours
            .iter()
            .map(|r| r.id.number as usize + 1)
            .max()
            .unwrap_or(0)
            .max(self.roles.positions.len());
        let distances: Vec<Option<f64>> = (0..robots)
            .map(|n| {
                if self.class(n) == Some(PositionClass::Goalkeeper) {
                    return None;
                }
                world.robot(n as u8).map(|r| self.effort_to_ball(r, ball))
            })
            .collect();
        let flight = self.follow_pass(world, ball);
        if let Some(f) = flight {
            // The receiver is the robot on the ball now: its kick is the one to weigh.
            self.modes.hand_over(f.to);
        }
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
        let weighed = closest.map(|a| {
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
                            // Forward passes only: a ball played back is the opponents'.
                            .filter(|(_, at)| {
                                (ball.position - goal).norm() - (at - goal).norm()
                                    >= self.tactics().min_pass_gain
                            })
                            .collect()
                    })
                    .unwrap_or_default()
            } else {
                Vec::new()
            };
            let params = self.agreement.evaluation.params();
            let bias = self.agreement.evaluation.pass_bias;
            let weighed = kick_options(ball.position, goal, &receivers, &opponents, &params, bias);
            let best = best_kick(&weighed);
            let aim = |k: &Kick| match *k {
                Kick::Shot { value } => KickOption {
                    pass_to: None,
                    aim: self.shot_target(ball.position, &world.opponents),
                    value,
                },
                Kick::Pass { to, value } => KickOption {
                    pass_to: Some(to as u8),
                    aim: receivers
                        .iter()
                        .find(|(n, _)| *n == to)
                        .map_or(goal, |(_, at)| *at),
                    value,
                },
            };
            let options = weighed.iter().map(aim).collect();
            // The robot keeps its kick unless another is clearly better: a choice that
            // flips from frame to frame never gets kicked.
            let kept = self
                .committed
                .filter(|(robot, _)| *robot == a)
                .and_then(|(_, k)| {
                    k.revalued(ball.position, goal, &receivers, &opponents, &params, bias)
                })
                .filter(|k| best.value() <= k.value() * (1.0 + self.tactics().kick_hysteresis));
            let kick = kept.unwrap_or(best);
            let chosen = aim(&kick);
            (kick, KickThought { chosen, options })
        });
        let kick = weighed.as_ref().map(|(k, _)| *k);
        let kick_thought = weighed.map(|(_, t)| t);
        self.committed = closest.zip(kick);
        let receiver = match kick {
            Some(Kick::Pass { to, .. }) => Some(to),
            _ => None,
        };
        let modes = match flight {
            Some(f) => self.modes.receiving(distances.len(), f.to),
            None => self
                .modes
                .update(&distances, receiver, self.tactics().mode_hysteresis),
        };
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
        let restart = self.restart_taker(world, ball);
        Plan {
            modes,
            kick,
            kick_thought,
            restart,
        }
    }

    /// The pass in flight this frame: the one followed since it was played, while the
    /// ball still rolls towards its receiver and has not reached it; or one played just
    /// now, the committed pass of the last frame leaving its passer towards the
    /// receiver. `None` without passing or with `pass_flight_cone` 0.
    fn follow_pass(&mut self, world: &WorldModel, ball: &BallEstimate) -> Option<Flight> {
        let cone = self.tactics().pass_flight_cone;
        if cone <= 0.0 || !self.without.uses(Idea::Passing) {
            self.flight = None;
            return None;
        }
        let contact = self.bodies.robot_half_length + self.bodies.ball_radius;
        let still = self.agreement.ball_handling.still_speed;
        // The ball rolls towards robot `to` (within the cone), still short of it.
        let rolling_to = |to: usize| -> Option<f64> {
            let r = world.robot(to as u8)?;
            let gap = r.position - ball.position;
            let speed = ball.velocity.norm();
            let towards = speed > still
                && gap.norm() > contact + 20.0
                && ball.velocity.dot(&gap) >= speed * gap.norm() * cone.cos();
            towards.then(|| gap.norm() / speed)
        };
        if let Some(f) = self.flight {
            if world.t <= f.until && rolling_to(f.to).is_some() {
                return Some(f);
            }
            self.flight = None;
        }
        let (from, to) = match self.committed {
            Some((from, Kick::Pass { to, .. })) => (from, to),
            _ => return None,
        };
        let passer_at_ball = world
            .robot(from as u8)
            .is_some_and(|r| (r.position - ball.position).norm() < contact + 80.0);
        let eta = rolling_to(to).filter(|_| passer_at_ball)?;
        // A rolling ball slows: give it twice the time it would take at today's speed.
        let limit = self.agreement.ball_handling.max_intercept_time + 1.0;
        self.flight = Some(Flight {
            to,
            until: world.t + (2.0 * eta + 0.5).min(limit),
        });
        self.flight
    }

    /// A set play for the stuck-ball restart: the referee will place a ball that has not
    /// moved for the rule's time at the nearest free point on the centre line, so, a
    /// little before, the field robot nearest to that point waits just behind it.
    fn restart_taker(&mut self, world: &WorldModel, ball: &BallEstimate) -> Option<(usize, Pose)> {
        if (ball.position - self.stuck.anchor).norm() > self.rules.stuck_ball_distance {
            self.stuck = StuckWatch {
                anchor: ball.position,
                since: world.t,
            };
        }
        let lead = self.tactics().restart_lead;
        if lead <= 0.0 || world.t - self.stuck.since < self.rules.stuck_ball_time - lead {
            return None;
        }
        // Lined up behind the restart spot for a shot, so the first touch is the shot.
        let f = self.field;
        let r = self.bodies.ball_radius;
        let spot = Vec2::new(
            0.0,
            ball.position
                .y
                .clamp(-f.half_width() + r, f.half_width() - r),
        );
        let u = (self.shot_target(spot, &[]) - spot)
            .try_normalize(1e-9)
            .unwrap_or(Vec2::new(1.0, 0.0));
        let wait = spot - u * (self.bodies.robot_half_length + r + 15.0);
        let margin = 0.8 * self.bodies.robot_radius;
        let wait = Pose {
            position: Vec2::new(
                wait.x,
                wait.y
                    .clamp(-f.half_width() + margin, f.half_width() - margin),
            ),
            heading: u.y.atan2(u.x),
        };
        (0..self.roles.positions.len())
            .filter(|&n| self.class(n) != Some(PositionClass::Goalkeeper))
            .filter_map(|n| {
                world
                    .robot(n as u8)
                    .map(|r| (n, (r.position - wait.position).norm()))
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(n, _)| (n, wait))
    }

    /// This robot's kick-off spot in the formation played (kicking or receiving), on
    /// this field; for a robot the formation has no spot for, its home pulled back out
    /// of the centre circle into the own half.
    fn kickoff_spot(&self, kicking: bool) -> Option<Vec2> {
        let spots = self
            .agreement
            .kickoff_positions(&self.roles.formation, kicking);
        if let Some(p) = spots.get(self.number) {
            return Some(p.component_mul(&self.scale));
        }
        let home = self.home(self.number)?;
        let clear = self.field.center_circle_radius + self.bodies.robot_radius;
        Some(Vec2::new(home.x.min(-clear), home.y))
    }

    /// Where a shot from `ball` aims, at the goal's back: straight (level with the ball,
    /// inside the posts), or, with `shot_aims` points spread across the mouth, the one whose
    /// path the `opponents` obstruct least by the obstruction-free index (straight on a
    /// tie): a goalkeeper that stands level with the ball blocks the straight shot.
    fn shot_target(&self, ball: Vec2, opponents: &[RobotEstimate]) -> Vec2 {
        let f = self.field;
        let inside = f.goal_width / 2.0 - self.tactics().shot_post_margin;
        let x = f.half_length() + f.goal_depth / 2.0;
        let straight = Vec2::new(x, ball.y.clamp(-inside, inside));
        let aims = self.tactics().shot_aims;
        if aims < 2 || opponents.is_empty() {
            return straight;
        }
        let params = self.agreement.evaluation.params();
        let opponents: Vec<Vec2> = opponents.iter().map(|r| r.position).collect();
        let open = |aim: Vec2| obstruction_free_index(ball, aim, &opponents, &params);
        (0..aims)
            .map(|k| Vec2::new(x, -inside + 2.0 * inside * k as f64 / (aims - 1) as f64))
            .fold((open(straight), straight), |best, aim| {
                let value = open(aim);
                if value > best.0 * (1.0 + 1e-9) {
                    (value, aim)
                } else {
                    best
                }
            })
            .1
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
        self.thought.target = Some(target);
        self.thought.intermediate = ((aim - target).norm() >= 1.0).then_some(aim);
        let command = match heading {
            // An omni robot turns to its heading (or faces the ball) all the way.
            _ if self.omni_drives() => omni_go_to(
                pose,
                aim,
                heading.or(self.facing).unwrap_or(pose.heading),
                &self.gains,
            ),
            Some(h) if (aim - target).norm() < 1.0 => go_to_pose(pose, aim, h, 0.1, &self.gains),
            _ => go_to_point(pose, aim, &self.gains),
        }
        .map(|c| within_limits(c, &self.model))
        .unwrap_or(RobotCommand::STOP);
        // Unsticking underneath everything.
        let motion =
            skills::Motion::new(self.last_command, self.model.wheel_base, me.velocity, pose);
        let unstick = skills::UnstickParams::default();
        let command =
            match self
                .unsticker
                .update(self.now, motion, obstacles, &self.field, &unstick)
            {
                Some(escape) => {
                    self.thought.unsticking = true;
                    within_limits(escape.command(&unstick), &self.model)
                }
                None => command,
            };
        self.last_command = command;
        command
    }

    fn goalkeeper(&mut self, me: &RobotEstimate, pose: &Pose, ball: &BallEstimate) -> RobotCommand {
        let seen = self.ball_for_skills(ball);
        if self.model.kick_speed.is_some()
            && crate::goalkeeper::keeper_clears(
                &seen,
                &self.field,
                -1.0,
                &self.agreement.goalkeeper,
            )
        {
            // Through the ball, upfield of the keeper: its kicker fires the clearance.
            self.thought.mode = Some("clearing".into());
            let away = (seen.position - pose.position)
                .try_normalize(1e-9)
                .unwrap_or(Vec2::new(1.0, 0.0));
            return self.drive(
                me,
                pose,
                seen.position + away * THROUGH_BALL,
                None,
                &[],
                false,
            );
        }
        let target = goalkeeper_target(&seen, &self.field, -1.0, &self.agreement.goalkeeper);
        // Parallel to the goal line: the long frame across the goal; an omni keeper
        // moves along its line facing the ball, its kicker ready.
        let across = (!self.omni_drives()).then_some(std::f64::consts::FRAC_PI_2);
        self.drive(me, pose, target, across, &[], false)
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
        let clear_line = -f.half_length() + self.tactics().clear_depth;
        // An opponent dribbling the ball towards our goal (touching it, on its far side)
        // cannot be stopped head-on: knock the ball sideways off its line instead. A robot
        // with a kicker plays its kick (the kicker's shots and clearances): on the SSL
        // field the sideways knock lost more (30 games, docs/ssl.md).
        let contact = self.bodies.robot_half_length + self.bodies.ball_radius;
        let dribbled = self.tactics().tackle_sideways > 0.0
            && self.model.kick_speed.is_none()
            && world.opponents.iter().any(|o| {
                let rel = o.position - ball.position;
                rel.norm() < contact + self.tactics().tackle_reach && rel.x > 0.0
            });
        let target = match kick {
            _ if dribbled => {
                let side = if ball.position.y >= 0.0 { 1.0 } else { -1.0 };
                ball.position + Vec2::new(0.3, side).normalize() * self.tactics().tackle_sideways
            }
            // Deep in the own half, the ball goes out to the wing, away from the goal.
            _ if ball.position.x < clear_line => {
                let side = if ball.position.y >= 0.0 { 1.0 } else { -1.0 };
                Vec2::new(
                    ball.position.x + self.tactics().clear_length,
                    side * (f.half_width() - 100.0),
                )
            }
            Some(Kick::Pass { to, .. }) => world
                .robot(to as u8)
                .map(|r| r.position + Vec2::new(self.tactics().pass_lead, 0.0))
                .unwrap_or(goal),
            _ => self.shot_target(ball.position, &world.opponents),
        };
        // A pass knocked by a robot without a kicker goes at the speed that brings the
        // ball to the receiver at `pass_arrival_speed` (0: full speed, as the paper's).
        let arrival = self.tactics().pass_arrival_speed;
        let pass_knock = match kick {
            Some(Kick::Pass { to, .. })
                if arrival > 0.0 && self.model.kick_speed.is_none() && !dribbled =>
            {
                world.robot(to as u8).map(|r| {
                    let distance = (r.position - ball.position).norm();
                    knock_speed(distance, arrival, &self.ball_spec, self.model.mass)
                })
            }
            _ => None,
        };
        if let Some(spin) = self.spin(pose, ball) {
            self.thought.spinning = true;
            self.last_command = spin;
            return spin;
        }
        if let Some(through) = self.contest(world, pose, ball) {
            self.thought.contesting = true;
            return self.drive(me, pose, through, None, &[], false);
        }
        let seen = self.ball_for_skills(ball);
        // An omni robot faces the way it will kick the ball while it goes round it.
        let to_target = target - ball.position;
        if self.omni_drives() && self.tactics().omni_face_aim && to_target.norm() > 1.0 {
            self.facing = Some(to_target.y.atan2(to_target.x));
        }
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
        match (action, pass_knock) {
            (BallAction::GoToAt(_, speed), _) | (BallAction::Through(_), Some(speed)) => {
                at_most(command, speed)
            }
            _ => command,
        }
    }

    /// The spin kick of VSS teams (`spin_after`): a robot without a kicker that has
    /// touched a ball standing still for that long (jammed between robots or against a
    /// wall) spins in place for [`SPIN_TIME`] at its top turning speed, the way round
    /// that sweeps the ball towards the opponents' goal. `None`: no spin.
    fn spin(&mut self, pose: &Pose, ball: &BallEstimate) -> Option<RobotCommand> {
        let after = self.tactics().spin_after;
        if after <= 0.0 || self.model.kick_speed.is_some() {
            return None;
        }
        if let Some((until, spin)) = self.spinning {
            if self.now < until {
                return Some(spin);
            }
            self.spinning = None;
            self.jammed_since = None;
        }
        let rel = ball.position - pose.position;
        let touching = rel.norm() < self.bodies.robot_radius + self.bodies.ball_radius + 10.0;
        let still = ball.velocity.norm() < self.agreement.ball_handling.still_speed;
        if !(touching && still) {
            self.jammed_since = None;
            return None;
        }
        let since = *self.jammed_since.get_or_insert(self.now);
        if self.now - since < after {
            return None;
        }
        // A counter-clockwise turn pushes the ball along `rel` turned a quarter left.
        let towards = Vec2::new(self.field.half_length(), 0.0) - ball.position;
        let sense = if Vec2::new(-rel.y, rel.x).dot(&towards) >= 0.0 {
            1.0
        } else {
            -1.0
        };
        let spin = within_limits(
            RobotCommand::Velocity {
                v: 0.0,
                omega: sense * self.model.top_angular_speed(),
            },
            &self.model,
        );
        self.spinning = Some((self.now + SPIN_TIME, spin));
        Some(spin)
    }

    /// Where to drive straight through a ball that opponents crowd (`contest_radius`),
    /// when it lies upfield; `None` to play the ball-handling skills.
    fn contest(&self, world: &WorldModel, pose: &Pose, ball: &BallEstimate) -> Option<Vec2> {
        let radius = self.tactics().contest_radius;
        let to_ball = (ball.position - pose.position).try_normalize(1e-9)?;
        let contested = radius > 0.0
            && to_ball.y.atan2(to_ball.x).abs() <= self.tactics().contest_within
            && world
                .opponents
                .iter()
                .any(|o| (o.position - ball.position).norm() < radius);
        contested.then(|| ball.position + to_ball * THROUGH_BALL)
    }

    fn auxiliary(
        &mut self,
        world: &WorldModel,
        me: &RobotEstimate,
        pose: &Pose,
        ball: &BallEstimate,
        obstacles: &[Obstacle],
    ) -> RobotCommand {
        let f = self.field;
        let goal = Vec2::new(f.half_length() + f.goal_depth / 2.0, 0.0);
        let seen = self.ball_for_skills(ball);
        let params = &self.agreement.ball_handling;
        let action = skills::intercept(
            pose,
            &seen,
            goal,
            &self.bodies,
            self.model.top_speed,
            params,
        )
        .or_else(|| {
            // A pass in flight that does not cross the line to the goal: run to meet it.
            self.flight.is_some().then(|| {
                let rates = (
                    self.model.cruise_speed,
                    self.model.top_angular_speed() / 2.0,
                );
                let target = self.shot_target(seen.position, &[]);
                skills::meet(pose, &seen, target, &self.bodies, rates, params)
            })?
        });
        let point = match action {
            Some(a) => a.point(),
            None => self.home(self.number).unwrap_or(pose.position),
        };
        if let Some(face) = self.one_touch_heading(point, seen.position, &world.opponents) {
            self.facing = Some(face);
        }
        self.drive(me, pose, point, None, obstacles, true)
    }

    /// The supporters of the active robot (`support_team_size`): the `support_count`
    /// inactive field robots nearest the ball, the nearest first.
    fn supporters<'w>(
        &self,
        world: &'w WorldModel,
        ball: &BallEstimate,
        plan: &Plan,
    ) -> Vec<&'w RobotEstimate> {
        let size = self.tactics().support_team_size;
        if size == 0 || self.roles.positions.len() < size {
            return Vec::new();
        }
        let candidate = |n: usize| {
            self.class(n) != Some(PositionClass::Goalkeeper)
                && plan.modes.get(n).copied().unwrap_or(Mode::Inactive) == Mode::Inactive
        };
        let mut candidates: Vec<&RobotEstimate> = world
            .ours
            .iter()
            .filter(|r| candidate(r.id.number as usize))
            .collect();
        candidates.sort_by(|a, b| {
            let da = (a.position - ball.position).norm();
            let db = (b.position - ball.position).norm();
            da.total_cmp(&db)
        });
        candidates.truncate(self.tactics().support_count);
        candidates
    }

    /// A supporter flanking the ball (`support_flank`): that far to one side of the
    /// ball's line to the opponents' goal, level with the ball. The nearest supporter
    /// (`rank` 0, standing at `nearest`) keeps the side it is on; the others alternate
    /// from it.
    fn flank(
        &mut self,
        world: &WorldModel,
        me: &RobotEstimate,
        pose: &Pose,
        ball: &BallEstimate,
        (rank, nearest): (usize, Vec2),
        obstacles: &[Obstacle],
    ) -> RobotCommand {
        let f = self.field;
        let seen = self.ball_for_skills(ball);
        let ball_at = seen.position + seen.velocity * self.agreement.ball_handling.lead_time;
        let goal = Vec2::new(f.half_length(), 0.0);
        let along = (goal - ball_at)
            .try_normalize(1e-9)
            .unwrap_or(Vec2::new(1.0, 0.0));
        let across = Vec2::new(-along.y, along.x);
        let first = if (nearest - ball_at).dot(&across) >= 0.0 {
            1.0
        } else {
            -1.0
        };
        let side = if rank % 2 == 0 { first } else { -first };
        let spot = |side: f64| ball_at + across * side * self.tactics().support_flank;
        // A side beyond the touch line is taken on the other side.
        let inside = |p: Vec2| p.y.abs() <= f.half_width() - self.bodies.robot_radius;
        let spot = if inside(spot(side)) || !inside(spot(-side)) {
            spot(side)
        } else {
            spot(-side)
        };
        let spot = Vec2::new(
            spot.x.clamp(-f.half_length(), f.half_length()),
            spot.y.clamp(-f.half_width(), f.half_width()),
        );
        let face = self
            .one_touch_heading(spot, ball_at, &world.opponents)
            .unwrap_or_else(|| (ball_at - spot).y.atan2((ball_at - spot).x));
        self.drive(me, pose, spot, Some(face), obstacles, true)
    }

    /// Stands `distance` from the ball on its line to the own goal, facing the ball.
    fn screen(
        &mut self,
        me: &RobotEstimate,
        pose: &Pose,
        ball: &BallEstimate,
        distance: f64,
        obstacles: &[Obstacle],
    ) -> RobotCommand {
        let goal = Vec2::new(-self.field.half_length(), 0.0);
        let seen = self.ball_for_skills(ball);
        let ball_at = seen.position + seen.velocity * self.agreement.ball_handling.lead_time;
        let towards_goal = (goal - ball_at)
            .try_normalize(1e-9)
            .unwrap_or(Vec2::new(-1.0, 0.0));
        let reach = (goal - ball_at).norm();
        let spot = ball_at + towards_goal * distance.min(0.8 * reach);
        let face = (ball_at - spot).y.atan2((ball_at - spot).x);
        self.drive(me, pose, spot, Some(face), obstacles, true)
    }

    fn inactive(
        &mut self,
        world: &WorldModel,
        me: &RobotEstimate,
        pose: &Pose,
        ball: &BallEstimate,
        obstacles: &[Obstacle],
    ) -> RobotCommand {
        let home = self.home(self.number).unwrap_or(pose.position);
        let [dx, dy] = self.tactics().inactive_follow;
        let guard = self.tactics().defender_guard;
        let spot = if self.class(self.number) == Some(PositionClass::Defender) && guard > 0.0 {
            // A defender guards the line from the ball to the own goal, on its side of it.
            let goal = Vec2::new(-self.field.half_length(), 0.0);
            let on_line = goal + (ball.position - goal) * guard;
            let side = home.y.signum() * self.tactics().defender_spread;
            let across = (ball.position - goal)
                .try_normalize(1e-9)
                .map(|u| Vec2::new(-u.y, u.x))
                .unwrap_or(Vec2::new(0.0, 1.0));
            let min_x = -self.field.half_length() + self.tactics().defender_min_depth;
            let p = on_line + across * side;
            Vec2::new(p.x.max(min_x), p.y)
        } else {
            // Drift with the ball a little, and face it.
            home + Vec2::new(
                dx * (ball.position.x - home.x),
                dy * (ball.position.y - home.y),
            )
        };
        let face = if self.class(self.number) == Some(PositionClass::Defender) {
            None
        } else {
            self.one_touch_heading(spot, ball.position, &world.opponents)
        }
        .unwrap_or_else(|| (ball.position - spot).y.atan2((ball.position - spot).x));
        self.drive(me, pose, spot, Some(face), obstacles, true)
    }

    /// How a robot at `at` faces to redirect a ball coming from `ball` at the goal with
    /// one touch of its kicker (`one_touch`): towards its shot's aim, turned back
    /// towards the ball as far as needed to keep the ball within `one_touch` of its
    /// front. `None` when it is off, or the robot has no kicker or does not drive omni.
    fn one_touch_heading(&self, at: Vec2, ball: Vec2, opponents: &[RobotEstimate]) -> Option<f64> {
        let limit = self.tactics().one_touch;
        if limit <= 0.0 || !self.omni_drives() || self.model.kick_speed.is_none() {
            return None;
        }
        let to_ball = ball - at;
        let to_aim = self.shot_target(at, opponents) - at;
        let bearing = to_ball.y.atan2(to_ball.x);
        let off = normalize_angle(to_aim.y.atan2(to_aim.x) - bearing);
        Some(bearing + off.clamp(-limit, limit))
    }
}

impl Brain for CmunitedBrain {
    fn decide(&mut self, world: &WorldModel) -> RobotCommand {
        self.attack_sign = world.attack_sign;
        let world = attacking_plus_x(world);
        self.now = world.t;
        // The team's decisions first: every brain keeps them, seen or not.
        let plan = world.ball.map(|ball| self.plan(&world, &ball));
        self.thought = Thought {
            position: self.roles.positions.get(self.number).cloned(),
            ..Thought::default()
        };
        let Some(me) = world.robot(self.number as u8).copied() else {
            return RobotCommand::STOP;
        };
        let Some(heading) = me.heading else {
            return RobotCommand::STOP;
        };
        if me.confidence < self.tactics().stop_below_confidence {
            // Unseen for a while (a blackout): stand still where it was last seen.
            self.thought.mode = Some("lost".into());
            return RobotCommand::STOP;
        }
        let pose = Pose {
            position: me.position,
            heading,
        };
        self.facing = world.ball.filter(|_| self.omni_drives()).map(|b| {
            let to_ball = b.position - pose.position;
            to_ball.y.atan2(to_ball.x)
        });
        let opponents: &[RobotEstimate] = if self.tactics().avoid_opponents {
            &world.opponents
        } else {
            &[]
        };
        let obstacles: Vec<Obstacle> = world
            .ours
            .iter()
            .chain(opponents)
            .filter(|r| r.id != me.id)
            .map(|r| Obstacle {
                position: r.position,
                radius: self.bodies.robot_radius,
            })
            .collect();
        if let Some(Restart::Kickoff { ours }) = world.restart {
            // A referee that leaves the placing to the teams called a kick-off: every
            // robot to its formation's spot in the own half, facing the opponents.
            self.thought.mode = Some("kickoff".into());
            let spot = self.kickoff_spot(ours).unwrap_or(pose.position);
            return self.drive(&me, &pose, spot, Some(0.0), &obstacles, true);
        }
        let (Some(ball), Some(plan)) = (world.ball, plan) else {
            // No ball: everyone to their place.
            self.thought.mode = Some("no ball".into());
            let home = self.home(self.number).unwrap_or(pose.position);
            return self.drive(&me, &pose, home, None, &obstacles, true);
        };
        if self.class(self.number) == Some(PositionClass::Goalkeeper) {
            self.thought.mode = Some("goalkeeper".into());
            return self.goalkeeper(&me, &pose, &ball);
        }
        if let Some((taker, wait)) = plan.restart {
            if taker == self.number {
                self.thought.mode = Some("restart".into());
                return self.drive(
                    &me,
                    &pose,
                    wait.position,
                    Some(wait.heading),
                    &obstacles,
                    true,
                );
            }
        }
        let mode = plan
            .modes
            .get(self.number)
            .copied()
            .unwrap_or(Mode::Inactive);
        self.thought.mode = Some(mode.name().into());
        // A supporter's rank among the supporters, and where the nearest of them stands.
        let support = (mode == Mode::Inactive)
            .then(|| {
                let supporters = self.supporters(&world, &ball, &plan);
                let rank = supporters
                    .iter()
                    .position(|r| r.id.number as usize == self.number)?;
                Some((rank, supporters.first()?.position))
            })
            .flatten();
        match (mode, support) {
            (Mode::Active, _) => {
                self.thought.kick = plan.kick_thought;
                self.active(&world, &me, &pose, &ball, plan.kick, &obstacles)
            }
            (Mode::Auxiliary, _) => self.auxiliary(&world, &me, &pose, &ball, &obstacles),
            // Near the own goal a defender joins the active robot against the ball, so
            // that a crowd of opponents is held up rather than pushed through.
            (Mode::Inactive, _)
                if self.class(self.number) == Some(PositionClass::Defender)
                    && ball.position.x < -self.field.half_length() + self.tactics().jam_depth =>
            {
                self.thought.mode = Some("defending".into());
                self.active(&world, &me, &pose, &ball, None, &obstacles)
            }
            (Mode::Inactive, Some(support)) => {
                self.thought.mode = Some("supporting".into());
                let screen = self.tactics().support_screen;
                if screen > 0.0 {
                    self.screen(&me, &pose, &ball, screen, &obstacles)
                } else if self.tactics().support_flank > 0.0
                    && ball.position.x > self.tactics().support_flank_from
                {
                    self.flank(&world, &me, &pose, &ball, support, &obstacles)
                } else {
                    self.active(&world, &me, &pose, &ball, None, &obstacles)
                }
            }
            (Mode::Inactive, None) => self.inactive(&world, &me, &pose, &ball, &obstacles),
        }
    }

    fn take_events(&mut self) -> Vec<TeamEvent> {
        std::mem::take(&mut self.events)
    }

    fn thought(&self) -> Option<Thought> {
        Some(self.thought.clone().turned(self.attack_sign))
    }

    fn sent(&mut self, command: RobotCommand) {
        self.last_command = command;
    }

    fn kick(&mut self, world: &WorldModel) -> Option<f64> {
        self.model.kick_speed?;
        // The thought in field coordinates, as the world model's.
        let thought = Brain::thought(self);
        let number = u8::try_from(self.number).ok()?;
        crate::kicker::kick_speed(world, number, thought.as_ref(), &self.agreement.kicker)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use field::FieldProfile;

    #[test]
    fn without_prediction_the_skills_see_a_ball_standing_still() {
        let profile = FieldProfile::Robocup97.profile();
        let ball = BallEstimate::known(
            Vec2::new(100.0, 0.0),
            Vec2::new(500.0, 0.0),
            0.99,
            1.0 / 30.0,
        );
        let brain = CmunitedBrain {
            without: Ablations::NONE.without(Idea::Prediction),
            ..test_brain(&profile)
        };
        assert_eq!(brain.ball_for_skills(&ball).velocity, Vec2::zeros());
        let brain = test_brain(&profile);
        assert_eq!(brain.ball_for_skills(&ball).velocity, ball.velocity);
    }

    /// [`world`] at frame `k` of a game at 30 frames a second from t = 1 s.
    fn world_at_frame(ball: Vec2, ours: &[Vec2], k: usize) -> WorldModel {
        WorldModel {
            t: 1.0 + k as f64 / 30.0,
            ..world(ball, ours, tracking::Situation::default())
        }
    }

    fn world(ball: Vec2, ours: &[Vec2], situation: tracking::Situation) -> WorldModel {
        let profile = FieldProfile::Robocup97.profile();
        WorldModel {
            t: 1.0,
            field: profile.field,
            team: field::TeamColor::Blue,
            attack_sign: 1.0,
            ball: Some(BallEstimate::known(ball, Vec2::zeros(), 0.99, 1.0 / 30.0)),
            ours: ours
                .iter()
                .enumerate()
                .map(|(n, p)| RobotEstimate {
                    id: field::RobotId::new(field::TeamColor::Blue, n as u8),
                    position: *p,
                    heading: Some(0.0),
                    velocity: Vec2::zeros(),
                    confidence: 1.0,
                })
                .collect(),
            opponents: Vec::new(),
            situation,
            restart: None,
        }
    }

    /// Six a side with robot 4 just behind a ball at (1200, 0), robot 5 a little
    /// farther on the +y side, robot 3 next; the goalkeeper and defenders far back.
    const SIX_AT_THE_BALL: [Vec2; 6] = [
        Vec2::new(-4400.0, 0.0),
        Vec2::new(-3000.0, 500.0),
        Vec2::new(-3000.0, -500.0),
        Vec2::new(-2000.0, 0.0),
        Vec2::new(900.0, 0.0),
        Vec2::new(1000.0, 700.0),
    ];

    const LINEUP: [Vec2; 5] = [
        Vec2::new(-1300.0, 0.0),
        Vec2::new(-800.0, 0.0),
        Vec2::new(-150.0, 0.0),
        Vec2::new(600.0, 350.0),
        Vec2::new(600.0, -350.0),
    ];

    #[test]
    fn a_lead_switches_to_the_defensive_formation_and_reports_it() {
        let profile = FieldProfile::Robocup97.profile();
        let mut brain = test_brain(&profile);
        let level = tracking::Situation {
            our_goals: 0,
            their_goals: 0,
            time_left: Some(500.0),
        };
        brain.decide(&world(Vec2::new(-100.0, 0.0), &LINEUP, level));
        assert!(brain.take_events().is_empty());
        let ahead = tracking::Situation {
            our_goals: 1,
            ..level
        };
        brain.decide(&world(Vec2::new(-100.0, 0.0), &LINEUP, ahead));
        assert_eq!(
            brain.take_events(),
            [TeamEvent::FormationSwitch {
                from: "balanced".into(),
                to: "defensive".into()
            }]
        );
        // Without formation switching, the lead changes nothing.
        let mut fixed = CmunitedBrain {
            without: Ablations::NONE.without(Idea::FormationSwitching),
            ..test_brain(&profile)
        };
        fixed.decide(&world(Vec2::new(-100.0, 0.0), &LINEUP, ahead));
        assert!(fixed.take_events().is_empty());
        assert_eq!(fixed.roles.formation, "balanced");
    }

    #[test]
    fn the_midfielder_chasing_into_a_forwards_region_takes_its_position() {
        let profile = FieldProfile::Robocup97.profile();
        let mut brain = test_brain(&profile);
        // The midfielder (robot 2) is nearest a ball deep in the left forward's region.
        let mut lineup = LINEUP;
        lineup[2] = Vec2::new(850.0, 450.0);
        lineup[3] = Vec2::new(300.0, 700.0);
        // Nobody says how long is left: no "level late" switch.
        let level = tracking::Situation::default();
        brain.decide(&world(Vec2::new(900.0, 500.0), &lineup, level));
        assert_eq!(
            brain.take_events(),
            [TeamEvent::RoleSwitch {
                robots: [2, 3],
                positions: ["left-forward".into(), "midfielder".into()]
            }]
        );
        let mut fixed = CmunitedBrain {
            without: Ablations::NONE.without(Idea::RoleSwitching),
            ..test_brain(&profile)
        };
        fixed.decide(&world(Vec2::new(900.0, 500.0), &lineup, level));
        assert!(fixed.take_events().is_empty());
    }

    #[test]
    fn the_active_robot_says_which_kick_it_chose_among_which() {
        let profile = FieldProfile::Robocup97.profile();
        // Robot 1 (the defender) is nearest the ball and active.
        let mut lineup = LINEUP;
        lineup[1] = Vec2::new(-300.0, 0.0);
        let ball = Vec2::new(-250.0, 0.0);
        let mut brain = test_brain(&profile);
        brain.decide(&world(ball, &lineup, tracking::Situation::default()));
        let thought = brain.thought().unwrap_or_default();
        assert_eq!(thought.mode.as_deref(), Some("active"));
        assert_eq!(thought.position.as_deref(), Some("defender"));
        let kick = thought
            .kick
            .clone()
            .unwrap_or_else(|| panic!("no kick in {thought:?}"));
        assert_eq!(kick.options[0].pass_to, None, "the shot comes first");
        let best = kick.options.iter().map(|o| o.value).fold(0.0, f64::max);
        assert!(kick.chosen.value >= best / 1.5 && kick.chosen.value <= best);
        // The same robot on a team attacking -x: the same reasoning, half a turn round.
        let mut turned = world(-ball, &lineup.map(|p| -p), tracking::Situation::default());
        turned.attack_sign = -1.0;
        for r in &mut turned.ours {
            r.heading = Some(std::f64::consts::PI);
        }
        let mut other = test_brain(&profile);
        other.decide(&turned);
        let (a, b) = (
            brain.thought().unwrap_or_default(),
            other.thought().unwrap_or_default(),
        );
        let (ta, tb) = (a.target.unwrap_or_default(), b.target.unwrap_or_default());
        assert!((ta + tb).norm() < 1e-6, "{ta:?} vs {tb:?}");
    }

    #[test]
    fn kickoff_lineups_of_every_team_size_fit_their_fields() {
        let team = Cmunited::default();
        for name in FieldProfile::ALL {
            let p = name.profile();
            let f = p.field;
            let apart = 2.0 * p.frames.goalkeeper.bounding_radius();
            for formation in ["balanced", "defensive", "offensive"] {
                for kicking in [true, false] {
                    let what = format!("{name} {formation} kicking {kicking}");
                    let poses = team
                        .formation_kickoff(&p, formation, kicking)
                        .unwrap_or_else(|| panic!("{what}: no spots"));
                    assert_eq!(poses.len(), p.robots_per_team, "{what}");
                    let mut in_circle = 0;
                    for (i, a) in poses.iter().enumerate() {
                        let at = a.position;
                        assert!(at.x < 0.0, "{what}: robot {i} at {at:?}");
                        let inside = at.x.abs() + p.frames.goalkeeper.width() / 2.0
                            < f.half_length()
                            && at.y.abs() + p.frames.player.width() / 2.0 < f.half_width();
                        assert!(inside, "{what}: robot {i} at {at:?}");
                        for b in &poses[i + 1..] {
                            assert!((at - b.position).norm() > apart, "{what}: {at:?}");
                        }
                        if at.norm() < f.center_circle_radius {
                            in_circle += 1;
                            // Only the kicker, behind the ball and clear of it.
                            assert!(at.y.abs() < 1.0, "{what}: {at:?}");
                            let touch = p.frames.player.length() / 2.0 + p.ball.radius();
                            assert!(-at.x > touch, "{what}: {at:?}");
                        }
                    }
                    assert_eq!(in_circle, usize::from(kicking), "{what}");
                    // The goalkeeper stands in its goal area.
                    let keeper = poses[0].position;
                    assert!(
                        keeper.x < -f.half_length() + f.goal_area_depth.max(200.0),
                        "{what}"
                    );
                }
            }
        }
    }

    #[test]
    fn robots_steer_round_teammates_and_round_opponents_only_when_told_to() {
        let profile = FieldProfile::Robocup97.profile();
        let spot = LockerRoom::cmunited97().kickoff_positions("balanced", false)[3];
        // Robot 3 stands 500 mm behind its kick-off spot with a robot half way there.
        let start = spot - Vec2::new(500.0, 0.0);
        let mut ours = LINEUP.to_vec();
        ours[3] = start;
        let in_the_way = RobotEstimate {
            id: field::RobotId::new(field::TeamColor::Yellow, 0),
            position: spot - Vec2::new(250.0, 0.0),
            heading: None,
            velocity: Vec2::zeros(),
            confidence: 1.0,
        };
        let steers = |avoid_opponents: bool, teammate: bool| {
            let mut model = world(Vec2::zeros(), &ours, tracking::Situation::default());
            model.restart = Some(Restart::Kickoff { ours: false });
            if teammate {
                model.ours[4].position = in_the_way.position;
            } else {
                model.opponents.push(in_the_way);
            }
            let mut agreement = LockerRoom::cmunited97();
            agreement.tactics.avoid_opponents = avoid_opponents;
            let mut brain = CmunitedBrain::new(3, agreement, Ablations::NONE, &profile);
            brain.decide(&model);
            let thought = brain.thought().unwrap_or_default();
            assert_eq!(thought.target, Some(spot));
            thought.intermediate.is_some()
        };
        assert!(steers(true, false), "round an opponent, as in the paper");
        assert!(!steers(false, false), "through an opponent");
        assert!(
            steers(true, true) && steers(false, true),
            "round a teammate either way"
        );
    }

    #[test]
    fn a_kickoff_called_by_the_referee_sends_every_robot_to_its_spot() {
        let profile = FieldProfile::Robocup97.profile();
        let mut model = world(Vec2::zeros(), &LINEUP, tracking::Situation::default());
        model.restart = Some(Restart::Kickoff { ours: false });
        let spots = LockerRoom::cmunited97().kickoff_positions("balanced", false);
        assert_eq!(spots.len(), 5);
        for (n, spot) in spots.iter().enumerate() {
            let mut brain =
                CmunitedBrain::new(n, LockerRoom::cmunited97(), Ablations::NONE, &profile);
            brain.decide(&model);
            let thought = brain.thought().unwrap_or_default();
            assert_eq!(thought.mode.as_deref(), Some("kickoff"), "robot {n}");
            assert_eq!(thought.target, Some(*spot), "robot {n}");
        }
        // Without the call, the forwards play on from where they are.
        let mut brain = CmunitedBrain::new(3, LockerRoom::cmunited97(), Ablations::NONE, &profile);
        model.restart = None;
        brain.decide(&model);
        assert_ne!(
            brain.thought().unwrap_or_default().mode.as_deref(),
            Some("kickoff")
        );
    }

    #[test]
    fn in_six_a_side_the_nearest_inactive_field_robot_supports_the_active_one() {
        let profile = FieldProfile::SslB.profile();
        let Some(agreement) = LockerRoom::cmunited97().for_team(6) else {
            panic!("the shipped agreement has six-a-side formations");
        };
        // The ball ahead of robot 4; robot 5 a little farther; the rest far back.
        let spots = SIX_AT_THE_BALL;
        let mut model = world(
            Vec2::new(1200.0, 0.0),
            &spots,
            tracking::Situation::default(),
        );
        model.field = profile.field;
        let modes: Vec<Option<String>> = (0..6)
            .map(|n| {
                let mut brain = CmunitedBrain::new(n, agreement.clone(), Ablations::NONE, &profile);
                brain.decide(&model);
                brain.thought().unwrap_or_default().mode
            })
            .collect();
        assert_eq!(modes[4].as_deref(), Some("active"), "{modes:?}");
        let supporting = modes
            .iter()
            .filter(|m| m.as_deref() == Some("supporting"))
            .count();
        assert_eq!(supporting, agreement.tactics.support_count, "{modes:?}");
        assert_ne!(
            modes[0].as_deref(),
            Some("supporting"),
            "the goalkeeper stays"
        );
        // Two supporters: robot 5 and the next nearest, robot 3; each screening the ball
        // 400 mm on its goal side instead of going for it.
        let mut two = agreement.clone();
        two.tactics.support_count = 2;
        two.tactics.support_screen = 400.0;
        two.ball_handling.lead_time = 0.0;
        for n in [3, 5] {
            let mut brain = CmunitedBrain::new(n, two.clone(), Ablations::NONE, &profile);
            brain.decide(&model);
            let thought = brain.thought().unwrap_or_default();
            assert_eq!(thought.mode.as_deref(), Some("supporting"), "robot {n}");
            let spot = thought.target.unwrap_or_default();
            assert!(
                (spot - Vec2::new(800.0, 0.0)).norm() < 1e-6,
                "robot {n}: {spot:?}"
            );
        }
        // Five a side (the paper's team) has no supporter.
        let five = FieldProfile::Robocup97.profile();
        let model = world(
            Vec2::new(700.0, 0.0),
            &LINEUP,
            tracking::Situation::default(),
        );
        for n in 0..5 {
            let mut brain = CmunitedBrain::new(n, LockerRoom::cmunited97(), Ablations::NONE, &five);
            brain.decide(&model);
            assert_ne!(
                brain.thought().unwrap_or_default().mode.as_deref(),
                Some("supporting")
            );
        }
    }

    #[test]
    fn flanking_supporters_stand_either_side_of_an_upfield_ball_and_go_for_a_deep_one() {
        let profile = FieldProfile::SslB.profile();
        let Some(mut agreement) = LockerRoom::cmunited97().for_team(6) else {
            panic!("the shipped agreement has six-a-side formations");
        };
        agreement.tactics.support_count = 2;
        agreement.tactics.support_flank = 1000.0;
        agreement.ball_handling.lead_time = 0.0;
        // Robot 4 at the ball; robot 5 the nearest supporter, on the +y side; robot 3 next.
        let spots = SIX_AT_THE_BALL;
        let ball = Vec2::new(1200.0, 0.0);
        let mut model = world(ball, &spots, tracking::Situation::default());
        model.field = profile.field;
        let target = |n: usize, model: &WorldModel| {
            let mut brain = CmunitedBrain::new(n, agreement.clone(), Ablations::NONE, &profile);
            brain.decide(model);
            let thought = brain.thought().unwrap_or_default();
            (thought.mode, thought.target.unwrap_or_default())
        };
        // Level with the ball, 1 m to each side of its line to the goal's centre.
        let across = Vec2::new(profile.field.half_length(), 0.0) - ball;
        let across = Vec2::new(-across.y, across.x).normalize() * 1000.0;
        for (n, spot) in [(5, ball + across), (3, ball - across)] {
            let (mode, at) = target(n, &model);
            assert_eq!(mode.as_deref(), Some("supporting"), "robot {n}");
            assert!((at - spot).norm() < 1e-6, "robot {n}: {at:?}, not {spot:?}");
        }
        // The same play in the own half: they go for the ball with the active robot.
        let back = Vec2::new(-2700.0, 0.0);
        // The goalkeeper and the defenders stay back, inside the field.
        let deep: Vec<Vec2> = spots
            .iter()
            .enumerate()
            .map(|(n, p)| {
                if n < 4 {
                    Vec2::new(p.x.min(-3500.0), p.y)
                } else {
                    p + back
                }
            })
            .collect();
        let mut model = world(ball + back, &deep, tracking::Situation::default());
        model.field = profile.field;
        let (mode, at) = target(5, &model);
        assert_eq!(mode.as_deref(), Some("supporting"));
        assert!((at - (ball + back)).norm() < 400.0, "{at:?}");
    }

    #[test]
    fn with_an_opponent_at_the_ball_the_active_robot_drives_straight_through_it() {
        let profile = FieldProfile::Robocup97.profile();
        let mut agreement = LockerRoom::cmunited97();
        agreement.tactics.contest_radius = 300.0;
        // Robot 2 at (-150, 0), the ball 200 mm ahead and 100 mm to its left: upfield.
        let ball = Vec2::new(50.0, 100.0);
        let mut model = world(ball, &LINEUP, tracking::Situation::default());
        let decide = |model: &WorldModel, agreement: &LockerRoom| {
            let mut brain = CmunitedBrain::new(2, agreement.clone(), Ablations::NONE, &profile);
            brain.decide(model);
            brain.thought().unwrap_or_default()
        };
        // Nobody near the ball: the skills line the kick up.
        assert!(!decide(&model, &agreement).contesting);
        model.opponents.push(RobotEstimate {
            id: field::RobotId::new(field::TeamColor::Yellow, 1),
            position: ball + Vec2::new(150.0, 0.0),
            heading: Some(std::f64::consts::PI),
            velocity: Vec2::zeros(),
            confidence: 1.0,
        });
        let thought = decide(&model, &agreement);
        assert_eq!(thought.mode.as_deref(), Some("active"));
        assert!(thought.contesting);
        let me = LINEUP[2];
        let through = ball + (ball - me).normalize() * 200.0;
        let target = thought.target.unwrap_or_default();
        assert!((target - through).norm() < 1e-6, "{target:?}");
        // Off by default, and never for a ball behind it.
        assert!(!decide(&model, &LockerRoom::cmunited97()).contesting);
        let brain = CmunitedBrain::new(2, agreement, Ablations::NONE, &profile);
        let pose = Pose {
            position: me,
            heading: 0.0,
        };
        let Some(seen) = model.ball else {
            panic!("the test's world has a ball");
        };
        assert!(brain.contest(&model, &pose, &seen).is_some());
        let behind = BallEstimate {
            position: me + Vec2::new(-200.0, 50.0),
            ..seen
        };
        model.opponents[0].position = behind.position + Vec2::new(-150.0, 0.0);
        assert_eq!(brain.contest(&model, &pose, &behind), None);
    }

    #[test]
    fn omni_robots_turn_to_the_ball_while_they_drive_and_without_omni_drive_they_steer() {
        let profile = FieldProfile::SslB.profile();
        // Robot 2 faces +y; the ball lies 600 mm along +x from it: to its right.
        let mut model = world(
            LINEUP[2] + Vec2::new(600.0, 0.0),
            &LINEUP,
            tracking::Situation::default(),
        );
        model.field = profile.field;
        model.ours[2].heading = Some(std::f64::consts::FRAC_PI_2);
        let decide = |agreement: LockerRoom| {
            let mut brain = CmunitedBrain::new(2, agreement, Ablations::NONE, &profile);
            brain.decide(&model)
        };
        let command = decide(LockerRoom::cmunited97());
        let RobotCommand::Local { omega, .. } = command else {
            panic!("an omni robot drives in its own frame: {command:?}");
        };
        // Both the ball and the way upfield lie clockwise of its heading.
        assert!(omega < 0.0, "{command:?}");
        let mut steering = LockerRoom::cmunited97();
        steering.tactics.omni_drive = false;
        let command = decide(steering);
        assert!(
            matches!(command, RobotCommand::Wheels { .. }),
            "{command:?}"
        );
    }

    #[test]
    fn a_played_pass_is_met_by_its_receiver_while_the_passer_goes_back() {
        let profile = FieldProfile::Robocup97.profile();
        let mut agreement = LockerRoom::cmunited97();
        agreement.tactics.pass_flight_cone = 0.5;
        // Robot 2 (midfielder) has just knocked the ball towards robot 3 (left forward).
        let ball = LINEUP[2] + Vec2::new(90.0, 0.0);
        let mut rolling = world(ball, &LINEUP, tracking::Situation::default());
        let to_receiver = (LINEUP[3] - ball).normalize();
        if let Some(b) = rolling.ball.as_mut() {
            b.velocity = to_receiver * 700.0;
        }
        let mode_with = |agreement: &LockerRoom, number: usize, world: &WorldModel| {
            let mut brain =
                CmunitedBrain::new(number, agreement.clone(), Ablations::NONE, &profile);
            brain.committed = Some((2, Kick::Pass { to: 3, value: 0.5 }));
            brain.decide(world);
            brain.thought().unwrap_or_default().mode
        };
        let mode = |number, world: &WorldModel| mode_with(&agreement, number, world);
        assert_eq!(mode(3, &rolling).as_deref(), Some("auxiliary"));
        assert_eq!(mode(2, &rolling).as_deref(), Some("inactive"));
        assert_eq!(mode(4, &rolling).as_deref(), Some("inactive"));
        // A ball rolling elsewhere is no pass in flight: the passer plays on.
        let mut astray = rolling.clone();
        if let Some(b) = astray.ball.as_mut() {
            b.velocity = Vec2::new(0.0, -700.0);
        }
        assert_eq!(mode(2, &astray).as_deref(), Some("active"));
        // Without passing (or with the cone at 0) no pass is followed.
        let mut unfollowed = agreement.clone();
        unfollowed.tactics.pass_flight_cone = 0.0;
        assert_eq!(
            mode_with(&unfollowed, 2, &rolling).as_deref(),
            Some("active")
        );
    }

    #[test]
    fn a_shot_aims_past_a_goalkeeper_level_with_the_ball() {
        let profile = FieldProfile::Robocup97.profile();
        let mut agreement = LockerRoom::cmunited97();
        agreement.tactics.shot_aims = 9;
        let brain = CmunitedBrain::new(1, agreement.clone(), Ablations::NONE, &profile);
        let ball = Vec2::new(1000.0, 100.0);
        let straight = brain.shot_target(ball, &[]);
        assert_eq!(straight.y, 100.0);
        let opponent = |x, y| RobotEstimate {
            id: field::RobotId::new(field::TeamColor::Yellow, 0),
            position: Vec2::new(x, y),
            heading: Some(0.0),
            velocity: Vec2::zeros(),
            confidence: 1.0,
        };
        let keeper = opponent(1330.0, 100.0);
        let aim = brain.shot_target(ball, &[keeper]);
        assert!(aim.y < -100.0, "{aim:?}");
        assert_eq!(aim.x, straight.x);
        // Nobody near the shot's path: straight, as with one aim.
        assert_eq!(brain.shot_target(ball, &[opponent(-1000.0, 0.0)]), straight);
        agreement.tactics.shot_aims = 1;
        let one = CmunitedBrain::new(1, agreement, Ablations::NONE, &profile);
        assert_eq!(one.shot_target(ball, &[keeper]), straight);
    }

    #[test]
    fn a_robot_held_still_by_the_referee_does_not_count_itself_stuck() {
        let profile = FieldProfile::Robocup97.profile();
        // The left forward, far from the ball, wants to drive to its place; the
        // referee's hold keeps it still for a second.
        let ball = Vec2::new(-600.0, -500.0);
        let held = |told: bool| {
            let mut brain =
                CmunitedBrain::new(3, LockerRoom::cmunited97(), Ablations::NONE, &profile);
            let mut unstuck = false;
            for k in 0..45 {
                let mut lineup = LINEUP;
                lineup[3] = Vec2::new(-1100.0, 600.0);
                brain.decide(&world_at_frame(ball, &lineup, k));
                unstuck |= brain.thought().unwrap_or_default().unsticking;
                if told {
                    brain.sent(RobotCommand::STOP);
                }
            }
            unstuck
        };
        assert!(held(false), "a brain not told of the hold backs off");
        assert!(!held(true), "a brain told of the hold waits");
    }

    #[test]
    fn a_ball_jammed_against_the_active_robot_is_swept_goalwards_by_a_spin() {
        let profile = FieldProfile::Robocup97.profile();
        let mut agreement = LockerRoom::cmunited97();
        agreement.tactics.spin_after = 0.3;
        let mut lineup = LINEUP;
        lineup[2] = Vec2::new(0.0, 0.0);
        // The ball touches the midfielder's front, a little to its left.
        let ball = Vec2::new(80.0, 30.0);
        let mut brain = CmunitedBrain::new(2, agreement, Ablations::NONE, &profile);
        let mut spins = Vec::new();
        for k in 0..20 {
            let command = brain.decide(&world_at_frame(ball, &lineup, k));
            let thought = brain.thought().unwrap_or_default();
            assert_eq!(thought.mode.as_deref(), Some("active"));
            if thought.spinning {
                spins.push((k, command.wheel_speeds(profile.robot.wheel_base)));
            }
        }
        let (first, (left, right)) = spins.first().copied().unwrap_or_else(|| panic!("no spin"));
        assert!((9..=11).contains(&first), "spun at frame {first}");
        // Clockwise: the ball's side of the front sweeps right, towards the goal's centre.
        assert!(
            left > 0.0 && right < 0.0 && (left + right).abs() < 1e-9,
            "{left} {right}"
        );
        // Without the setting, no spin.
        let mut plain = CmunitedBrain::new(2, LockerRoom::cmunited97(), Ablations::NONE, &profile);
        for k in 0..20 {
            plain.decide(&world_at_frame(ball, &lineup, k));
            assert!(!plain.thought().unwrap_or_default().spinning);
        }
    }

    #[test]
    fn a_robot_waiting_for_a_one_touch_shot_faces_between_the_ball_and_the_goal() {
        let profile = FieldProfile::SslB.profile();
        let mut agreement = LockerRoom::cmunited97();
        agreement.tactics.one_touch = 0.8;
        let brain = CmunitedBrain::new(4, agreement.clone(), Ablations::NONE, &profile);
        let bearing = |from: Vec2, to: Vec2| (to - from).y.atan2((to - from).x);
        // Far off the line from the ball to the goal: turned 0.8 rad from the ball
        // towards the goal, so that the ball still meets its kicker.
        let (at, ball) = (Vec2::new(3000.0, 1500.0), Vec2::new(0.0, 0.0));
        let Some(face) = brain.one_touch_heading(at, ball, &[]) else {
            panic!("one_touch is on for an SSL robot");
        };
        let from_ball = normalize_angle(face - bearing(at, ball));
        let goal = Vec2::new(profile.field.half_length(), 0.0);
        assert!((from_ball.abs() - 0.8).abs() < 1e-9, "{from_ball}");
        assert!(
            normalize_angle(bearing(at, goal) - face).abs()
                < normalize_angle(bearing(at, goal) - bearing(at, ball)).abs()
        );
        // With the ball nearly the way to the goal: it faces its aim itself.
        let ahead = Vec2::new(3800.0, 1000.0);
        let face = brain.one_touch_heading(at, ahead, &[]).unwrap_or(f64::NAN);
        let aim = brain.shot_target(at, &[]);
        assert!((face - bearing(at, aim)).abs() < 1e-9, "{face}");
        // Off, or a robot without a kicker: it faces the ball as before.
        let off = CmunitedBrain::new(4, LockerRoom::cmunited97(), Ablations::NONE, &profile);
        assert_eq!(off.one_touch_heading(at, ball, &[]), None);
        let paper = FieldProfile::Robocup97.profile();
        let no_kicker = CmunitedBrain::new(4, agreement, Ablations::NONE, &paper);
        assert_eq!(no_kicker.one_touch_heading(at, ball, &[]), None);
    }

    fn test_brain(profile: &Profile) -> CmunitedBrain {
        CmunitedBrain::new(1, LockerRoom::cmunited97(), Ablations::NONE, profile)
    }
}
