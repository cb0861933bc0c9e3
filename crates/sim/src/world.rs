//! The simulated world: a rapier2d world in metres behind an interface in millimetres.

use crate::arena;
use crate::ball::BallMotion;
use crate::robot::Drive;
use field::{
    BallState, Pose, Profile, RobotCommand, RobotFrame, RobotId, RobotState, TeamColor, Vec2,
    WorldState,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use rapier2d::prelude::*;
use serde::{Deserialize, Serialize};

/// mm -> m.
const SCALE: f64 = 0.001;

/// Millimetres (or mm/s) to physics units.
fn phys(mm: f64) -> Real {
    (mm * SCALE) as Real
}

/// Physics units to millimetres (or mm/s).
fn mm(physics: Real) -> f64 {
    physics as f64 / SCALE
}

/// Tuning of the simulator (not facts of the world: those are in the profile).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimConfig {
    /// Physics steps per second; a whole multiple of the camera rate.
    pub physics_rate: f64,
    /// Contact solver iterations per physics step.
    pub solver_iterations: usize,
    /// Standard deviation of each wheel's fixed calibration error (a fraction): robots
    /// never drive exactly as commanded.
    pub wheel_gain_sigma: f64,
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            // 4 steps per camera frame: the ball moves at most ~15 mm per step, well
            // under its radius, and a 600 s match stays well under a second of wall time.
            physics_rate: 120.0,
            solver_iterations: 2,
            wheel_gain_sigma: 0.01,
        }
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    #[error("no robot {0} on the field")]
    UnknownRobot(RobotId),
    #[error("command for robot {0} is not finite")]
    NotFinite(RobotId),
}

/// A robot's contact with the ball beginning.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Touch {
    pub t: f64,
    pub robot: RobotId,
    /// Where the ball was, mm.
    pub ball: Vec2,
}

struct SimRobot {
    id: RobotId,
    frame: RobotFrame,
    body: RigidBodyHandle,
    collider: ColliderHandle,
    drive: Drive,
    touching: bool,
}

/// A physics pipeline whose solver has run joints once, for a world that has none.
///
/// Why: our worlds have no joints, so rapier's solver clears its four joint buffers every
/// step while they have never been allocated: `memset` on a dangling pointer with a
/// length of 0. glibc's AVX-512 `memset` answers a length under 64 with a masked store,
/// and a masked store to an unmapped page, even with every lane masked off, costs the
/// processor a fault-suppression assist: on the AMD EPYC machines here a fifth of the
/// time of a two-robot step. Allocated once, the buffers keep their capacity. The scene
/// that allocates all four runs in a world of its own (ours is left as it was, so matches
/// are the same): one colour of 65 joints to a fixed anchor takes rapier's SIMD path (64
/// or more), a second joint on one of those bodies its scalar path.
fn pipeline_with_joint_buffers() -> PhysicsPipeline {
    const SIMD_JOINTS: usize = 65;
    let mut scene = PhysicsWorld::new();
    scene.gravity = Vector::ZERO;
    // One pass is enough to allocate: the scene's motion does not matter.
    scene.integration_parameters.num_solver_iterations = 1;
    scene
        .integration_parameters
        .num_internal_stabilization_iterations = 0;
    let anchor = scene.insert_body(RigidBodyBuilder::fixed());
    let bodies: Vec<RigidBodyHandle> = (0..SIMD_JOINTS)
        .map(|i| {
            scene.insert_body(
                RigidBodyBuilder::dynamic()
                    .translation(Vector::new(i as Real, 0.0))
                    .additional_mass(1.0),
            )
        })
        .collect();
    let joint = || FixedJointBuilder::new().local_anchor1(Vector::new(0.0, 1.0));
    for &body in &bodies {
        scene.insert_impulse_joint(anchor, body, joint());
    }
    scene.insert_impulse_joint(bodies[0], bodies[1], joint());
    scene.step();
    scene.physics_pipeline
}

/// The physics of a match: robots, ball, walls and goals of one profile.
pub struct Simulator {
    profile: Profile,
    config: SimConfig,
    world: PhysicsWorld,
    ball_body: RigidBodyHandle,
    ball_collider: ColliderHandle,
    ball_motion: BallMotion,
    robots: Vec<SimRobot>,
    steps: u64,
    touches: Vec<Touch>,
}

impl Simulator {
    /// A world for `profile` with the robots of both teams (`frames[team]` lists one
    /// frame per robot) standing on the centre line, out of the way, and the ball at the
    /// centre. Place them with [`Simulator::place_robot`] before play.
    pub fn new(
        profile: &Profile,
        frames: [&[RobotFrame]; 2],
        config: SimConfig,
        seed: u64,
    ) -> Simulator {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::ZERO;
        world.integration_parameters.dt = (1.0 / config.physics_rate) as Real;
        world.integration_parameters.num_solver_iterations = config.solver_iterations.max(1);
        world.physics_pipeline = pipeline_with_joint_buffers();
        arena::build(
            &mut world,
            &profile.field,
            SCALE,
            profile.ball.wall_restitution,
        );

        let ball = &profile.ball;
        let (ball_body, ball_collider) = world.insert(
            RigidBodyBuilder::dynamic().lock_rotations(),
            ColliderBuilder::ball((ball.radius() * SCALE) as Real)
                .mass(ball.mass as Real)
                .restitution(ball.wall_restitution as Real)
                .restitution_combine_rule(CoefficientCombineRule::Min)
                .friction(0.1),
        );

        let gain = Normal::new(1.0, config.wheel_gain_sigma.max(0.0))
            .unwrap_or_else(|_| Normal::new(1.0, 0.0).expect("zero sigma is valid"));
        let mut robots = Vec::new();
        for team in TeamColor::BOTH {
            for (number, frame) in frames[team.index()].iter().enumerate() {
                let shape = if frame.is_round() {
                    ColliderBuilder::ball((frame.bounding_radius() * SCALE) as Real)
                } else {
                    ColliderBuilder::cuboid(
                        (frame.length() / 2.0 * SCALE) as Real,
                        (frame.width() / 2.0 * SCALE) as Real,
                    )
                };
                let (body, collider) = world.insert(
                    RigidBodyBuilder::dynamic(),
                    shape
                        .mass(profile.robot.mass as Real)
                        .restitution(profile.ball.robot_restitution as Real)
                        .restitution_combine_rule(CoefficientCombineRule::Min)
                        .friction(0.3),
                );
                let gains = (gain.sample(&mut rng), gain.sample(&mut rng));
                robots.push(SimRobot {
                    id: RobotId::new(team, number as u8),
                    frame: *frame,
                    body,
                    collider,
                    drive: Drive::new(gains),
                    touching: false,
                });
            }
        }
        // Stand every robot somewhere distinct until it is placed.
        let count = robots.len().max(1) as f64;
        let mut sim = Simulator {
            profile: *profile,
            config,
            world,
            ball_body,
            ball_collider,
            ball_motion: BallMotion::new(),
            robots,
            steps: 0,
            touches: Vec::new(),
        };
        let ids: Vec<RobotId> = sim.robots.iter().map(|r| r.id).collect();
        for (i, id) in ids.into_iter().enumerate() {
            let x = profile.field.length * ((i as f64 + 0.5) / count - 0.5) * 0.9;
            let y = profile.field.half_width() * 0.8;
            sim.place_robot_unchecked(id, Pose::new(x, y, 0.0));
        }
        sim
    }

    pub fn profile(&self) -> &Profile {
        &self.profile
    }

    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// Simulation time, seconds.
    pub fn time(&self) -> f64 {
        self.steps as f64 / self.config.physics_rate
    }

    /// The robots on the field, blue first.
    pub fn robot_ids(&self) -> impl Iterator<Item = RobotId> + '_ {
        self.robots.iter().map(|r| r.id)
    }

    /// Gives robot `id` a new command; it holds until the next one (or the timeout).
    pub fn command(&mut self, id: RobotId, command: RobotCommand) -> Result<(), SimError> {
        if !command.is_finite() {
            return Err(SimError::NotFinite(id));
        }
        let now = self.time();
        let robot = self.robot_mut(id)?;
        robot.drive.set_command(command, now);
        Ok(())
    }

    /// Puts robot `id` at `pose`, at rest, wheels stopped.
    pub fn place_robot(&mut self, id: RobotId, pose: Pose) -> Result<(), SimError> {
        self.robot_mut(id)?;
        self.place_robot_unchecked(id, pose);
        Ok(())
    }

    fn place_robot_unchecked(&mut self, id: RobotId, pose: Pose) {
        let Some(robot) = self.robots.iter_mut().find(|r| r.id == id) else {
            return;
        };
        robot.drive.reset();
        if let Some(body) = self.world.bodies.get_mut(robot.body) {
            body.set_position(
                Pose2::new(
                    Vector::new(phys(pose.position.x), phys(pose.position.y)),
                    pose.heading as Real,
                ),
                true,
            );
            body.set_linvel(Vector::ZERO, true);
            body.set_angvel(0.0, true);
        }
    }

    /// Puts the ball at `position` moving at `velocity` (mm, mm/s), rolling.
    pub fn place_ball(&mut self, position: Vec2, velocity: Vec2) {
        if let Some(body) = self.world.bodies.get_mut(self.ball_body) {
            body.set_translation(Vector::new(phys(position.x), phys(position.y)), true);
            body.set_linvel(Vector::new(phys(velocity.x), phys(velocity.y)), true);
        }
        self.ball_motion.place([velocity.x, velocity.y]);
    }

    /// Robot `id` kicks the ball at `speed` (mm/s, at most its kicker's fastest) along
    /// its heading, if it has a kicker and the ball is at its front, touching it or
    /// within 10 mm. True when the ball was kicked; a speed that is not above zero (or
    /// not a number) kicks nothing.
    pub fn kick(&mut self, id: RobotId, speed: f64) -> bool {
        let Some(fastest) = self.profile.robot.kick_speed else {
            return false;
        };
        if speed.is_nan() || speed <= 0.0 {
            return false;
        }
        let Some(robot) = self.robots.iter().find(|r| r.id == id) else {
            return false;
        };
        let (Some(body), Some(ball)) = (
            self.world.bodies.get(robot.body),
            self.world.bodies.get(self.ball_body),
        ) else {
            return false;
        };
        let heading = body.rotation().angle() as f64;
        let facing = Vec2::new(heading.cos(), heading.sin());
        let to_ball = Vec2::new(
            mm(ball.translation().x - body.translation().x),
            mm(ball.translation().y - body.translation().y),
        );
        let ahead = to_ball.dot(&facing);
        let lateral = facing.perp(&to_ball);
        // The kicker spans the middle of the front: a ball at the corner of a box frame, or
        // well round the side of a round one, is not in front of it.
        let reach = robot.frame.length() / 2.0 + self.profile.ball.radius() + 10.0;
        if ahead <= 0.0 || ahead > reach || lateral.abs() > 0.35 * robot.frame.width() {
            return false;
        }
        let velocity = facing * speed.clamp(0.0, fastest);
        if let Some(ball) = self.world.bodies.get_mut(self.ball_body) {
            // Set, not placed: the ball motion sees a hit and slides before it rolls.
            ball.set_linvel(Vector::new(phys(velocity.x), phys(velocity.y)), true);
        }
        true
    }

    fn robot_mut(&mut self, id: RobotId) -> Result<&mut SimRobot, SimError> {
        self.robots
            .iter_mut()
            .find(|r| r.id == id)
            .ok_or(SimError::UnknownRobot(id))
    }

    /// How many physics steps make one camera frame.
    pub fn steps_per_frame(&self) -> u64 {
        (self.config.physics_rate / self.profile.camera_rate)
            .round()
            .max(1.0) as u64
    }

    /// Advances by one camera frame.
    pub fn step_frame(&mut self) {
        for _ in 0..self.steps_per_frame() {
            self.step();
        }
    }

    /// Advances by one physics step.
    pub fn step(&mut self) {
        let dt = 1.0 / self.config.physics_rate;
        let now = self.time();
        let model = self.profile.robot;
        for robot in &mut self.robots {
            let Some(body) = self.world.bodies.get_mut(robot.body) else {
                continue;
            };
            let heading = body.rotation().angle() as f64;
            let (c, s) = (heading.cos(), heading.sin());
            let v = body.linvel();
            let (vx, vy) = (v.x as f64, v.y as f64);
            let forward = vx * c + vy * s;
            let lateral = -vx * s + vy * c;
            let mass = body.mass() as f64;
            let inertia = body.mass_properties().effective_angular_inertia() as f64;
            let impulse = robot.drive.step(
                &model,
                now,
                dt,
                (forward, lateral, body.angvel() as f64),
                mass,
                inertia,
            );
            let linear = Vector::new(
                (impulse.forward * c - impulse.lateral * s) as Real,
                (impulse.forward * s + impulse.lateral * c) as Real,
            );
            body.apply_impulse(linear, true);
            body.apply_torque_impulse(impulse.angular as Real, true);
        }
        self.world.step();
        self.steps += 1;

        if let Some(ball) = self.world.bodies.get_mut(self.ball_body) {
            let v = ball.linvel();
            let out = self
                .ball_motion
                .step(&self.profile.ball, [mm(v.x), mm(v.y)], dt);
            ball.set_linvel(Vector::new(phys(out[0]), phys(out[1])), true);
        }
        let ball_position = self.ball_position();
        let t = self.time();
        for robot in &mut self.robots {
            let touching = self
                .world
                .narrow_phase
                .contact_pair(self.ball_collider, robot.collider)
                .is_some_and(|pair| pair.has_any_active_contact());
            if touching && !robot.touching {
                self.touches.push(Touch {
                    t,
                    robot: robot.id,
                    ball: ball_position,
                });
            }
            robot.touching = touching;
        }
    }

    fn ball_position(&self) -> Vec2 {
        self.world
            .bodies
            .get(self.ball_body)
            .map(|b| Vec2::new(mm(b.translation().x), mm(b.translation().y)))
            .unwrap_or_else(Vec2::zeros)
    }

    /// The touches that began since the last call, oldest first.
    pub fn take_touches(&mut self) -> Vec<Touch> {
        std::mem::take(&mut self.touches)
    }

    /// How many other robots robot `id` is touching now: the gap between their frames
    /// (measured on the shapes themselves) under a millimetre.
    pub fn robot_contacts(&self, id: RobotId) -> usize {
        let shape_of = |r: &SimRobot| {
            let collider = self.world.colliders.get(r.collider)?;
            Some((*collider.position(), collider.shape()))
        };
        let Some((pose, shape)) = self.robots.iter().find(|r| r.id == id).and_then(shape_of) else {
            return 0;
        };
        self.robots
            .iter()
            .filter(|r| r.id != id)
            .filter_map(shape_of)
            .filter(|(other_pose, other)| {
                rapier2d::parry::query::distance(&pose, shape, other_pose, *other)
                    .is_ok_and(|d| d.distance < 0.001)
            })
            .count()
    }

    /// The robots in contact with the ball now.
    pub fn touching_ball(&self) -> impl Iterator<Item = RobotId> + '_ {
        self.robots.iter().filter(|r| r.touching).map(|r| r.id)
    }

    /// A snapshot of everything on the field.
    pub fn state(&self) -> WorldState {
        let ball = self
            .world
            .bodies
            .get(self.ball_body)
            .map(|b| BallState {
                position: Vec2::new(mm(b.translation().x), mm(b.translation().y)),
                velocity: Vec2::new(mm(b.linvel().x), mm(b.linvel().y)),
            })
            .unwrap_or(BallState {
                position: Vec2::zeros(),
                velocity: Vec2::zeros(),
            });
        let robots = self
            .robots
            .iter()
            .filter_map(|r| {
                let b = self.world.bodies.get(r.body)?;
                Some(RobotState {
                    id: r.id,
                    pose: Pose::new(
                        mm(b.translation().x),
                        mm(b.translation().y),
                        b.rotation().angle() as f64,
                    ),
                    velocity: Vec2::new(mm(b.linvel().x), mm(b.linvel().y)),
                    angular_velocity: b.angvel() as f64,
                    frame: r.frame,
                })
            })
            .collect();
        WorldState {
            t: self.time(),
            ball,
            robots,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use field::FieldProfile;

    /// A scrum: both teams driving at the ball and each other, for 1200 steps.
    fn scrum(fresh_pipeline: bool) -> Vec<WorldState> {
        let p = FieldProfile::Robocup97.profile();
        let frames = [p.frames.player; 3];
        let mut sim = Simulator::new(&p, [&frames[..], &frames[..]], SimConfig::default(), 3);
        if fresh_pipeline {
            sim.world.physics_pipeline = PhysicsPipeline::new();
        }
        let ids: Vec<RobotId> = sim.robot_ids().collect();
        for (i, &id) in ids.iter().enumerate() {
            let side = if id.team == TeamColor::Blue {
                -1.0
            } else {
                1.0
            };
            let pose = Pose::new(side * 300.0, (i % 3) as f64 * 150.0 - 150.0, 0.0);
            sim.place_robot(id, pose).unwrap();
            let command = RobotCommand::Wheels {
                left: -side * 600.0,
                right: -side * (500.0 + 50.0 * i as f64),
            };
            sim.command(id, command).unwrap();
        }
        sim.place_ball(Vec2::new(0.0, 20.0), Vec2::new(0.0, 300.0));
        (0..1200)
            .map(|_| {
                sim.step();
                sim.state()
            })
            .collect()
    }

    #[test]
    fn the_pipeline_with_allocated_joint_buffers_plays_as_a_fresh_one() {
        let (warmed, fresh) = (scrum(false), scrum(true));
        assert!(warmed == fresh);
        // The scrum had contacts to get right: the robots met.
        let last = &warmed[warmed.len() - 1];
        assert!(last.robots.iter().any(|r| r.pose.position.x.abs() < 150.0));
    }
}
