//! The SSL robot's kicker, driven by the paper's kick decision. The CMUnited-97 robots had
//! none: they knocked the ball by driving through it, aimed by the obstruction-free index
//! (paper section 4.1). SSL robots (and grSim's) carry one, so when the active robot
//! faces the point its decision aims at with the ball at its front, it asks the
//! simulator to kick: shots at full speed, passes at a speed the receiver can take.
//!
//! A differential-drive robot in a crowd seldom faces its chosen aim to a degree or two,
//! so it also takes the chances the kicker gives: a robot facing the opponents' goal
//! mouth shoots, and one with the ball in its own half facing upfield clears it, past
//! the robots massed at the ball and towards its own forwards. The robots that go for the
//! ball beside the active one (supporters, defenders joining it) take the same chances.

use crate::Thought;
use field::Vec2;
use serde::{Deserialize, Serialize};
use std::f64::consts::{PI, TAU};
use tracking::WorldModel;

/// When and how hard to kick (the agreement's `[kicker]` table).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct KickerConfig {
    /// A shot's ball speed, mm/s (the SSL rules allow 6500).
    pub shot_speed: f64,
    /// A pass's ball speed, mm/s.
    pub pass_speed: f64,
    /// The ball must be at most this far from the robot's centre, mm: the kicker is at the
    /// front (90 mm on an SSL robot) and the simulator kicks only a ball that touches it,
    /// so a generous reach costs nothing.
    pub reach: f64,
    /// The heading may differ from the direction of the aim by this much, rad ...
    pub aim_tolerance: f64,
    /// ... and by no more than misses the aim by this much where it gets there, mm
    /// (a far shot must be aimed finer: the goal's half width is 500 mm in Division B).
    pub aim_window: f64,
    /// A shot whatever the chosen aim: the heading's line crosses the opponents' goal
    /// line this far inside a post or more, mm.
    pub goal_margin: f64,
    /// A clearance from the own half: the heading within this angle of straight
    /// upfield, rad; `None` never clears.
    pub clear_within: Option<f64>,
    /// A clearance's ball speed, mm/s.
    pub clear_speed: f64,
    /// Anywhere on the field: the heading within this angle of the direction to the
    /// opponents' goal, and no opponent within `advance_clear` of the first stretch of the
    /// ball's path: knock the ball on towards the goal at `clear_speed`, rad; 0 never.
    pub advance_within: f64,
    /// How far along the heading the path must be free of opponents for an advance, mm ...
    pub advance_clear: f64,
    /// ... and how far to each side of it: an opponent's centre nearer than this is in the
    /// way, mm (an SSL robot's radius and the ball's, and a margin).
    pub advance_corridor: f64,
    /// The robots that go for the ball beside the active one (its supporters, and the
    /// defenders that join it near the own goal) take the same chances: shots at the
    /// goal mouth, clearances and advances (never a pass: the chosen kick is the active
    /// robot's). In a crowd the ball is as often at a supporter's kicker as at the
    /// active robot's.
    pub supporters_kick: bool,
    /// Every field robot shoots a ball at its kicker when it faces the goal mouth: the
    /// robots waiting upfield and the receivers of passes too (one-touch shots, with
    /// `[tactics] one_touch`). False: only the robots going for the ball.
    pub receivers_shoot: bool,
    /// In a crowd (an opponent's centre within `crowd_radius` of the ball), anywhere on
    /// the field: the heading within this angle of straight upfield, knock the ball on at
    /// `clear_speed` out of the crowd, rad (0: never). Six omnidirectional chasers close
    /// on the ball from every side: no path is ever free for an advance.
    pub crowd_within: f64,
    /// How near the ball an opponent makes a crowd, mm.
    pub crowd_radius: f64,
}

impl Default for KickerConfig {
    fn default() -> Self {
        KickerConfig {
            shot_speed: 5000.0,
            pass_speed: 3000.0,
            reach: 200.0,
            aim_tolerance: 0.2,
            aim_window: 150.0,
            goal_margin: 100.0,
            clear_within: Some(1.0),
            clear_speed: 4000.0,
            advance_within: 0.0,
            advance_clear: 600.0,
            advance_corridor: 150.0,
            supporters_kick: true,
            receivers_shoot: false,
            crowd_within: 0.0,
            crowd_radius: 400.0,
        }
    }
}

/// The kick speed (mm/s) for robot `number` this frame, `None` for no kick.
pub fn kick_speed(
    model: &WorldModel,
    number: u8,
    thought: Option<&Thought>,
    config: &KickerConfig,
) -> Option<f64> {
    let thought = thought?;
    // The active robot, and a goalkeeper going out to clear (it has no chosen aim), and
    // with `supporters_kick` the robots going for the ball beside them.
    let mode = thought.mode.as_deref();
    let joins = config.supporters_kick && matches!(mode, Some("supporting" | "defending"));
    let receives = config.receivers_shoot && matches!(mode, Some("inactive" | "auxiliary"));
    if !(joins || receives || matches!(mode, Some("active" | "clearing"))) {
        return None;
    }
    let me = model.robot(number)?;
    let heading = me.heading?;
    let ball = model.ball?;
    let facing = Vec2::new(heading.cos(), heading.sin());
    let to_ball = ball.position - me.position;
    let ahead = to_ball.dot(&facing);
    if ahead <= 0.0 || to_ball.norm() > config.reach {
        return None;
    }
    if faces_goal_mouth(model, ball.position, heading, config.goal_margin) {
        return Some(config.shot_speed);
    }
    if receives {
        // A robot not going for the ball only ever shoots.
        return None;
    }
    if thought.mode.as_deref() == Some("clearing") {
        // The keeper clears any way but back past its own goal mouth: a keeper pushed
        // along its line in a crowd seldom faces upfield.
        return (!towards_own_goal(model, ball.position, heading)).then_some(config.clear_speed);
    }
    // The chosen kick is the active robot's alone.
    let chosen = thought.kick.as_ref().filter(|_| !joins).map(|k| k.chosen);
    if let Some(chosen) = chosen.filter(|c| (c.aim - ball.position).norm() >= 1.0) {
        let to_aim = chosen.aim - ball.position;
        let off = angle_between(to_aim.y.atan2(to_aim.x), heading);
        let tolerance = config
            .aim_tolerance
            .min((config.aim_window / to_aim.norm()).atan());
        if off.abs() <= tolerance {
            return Some(match chosen.pass_to {
                None => config.shot_speed,
                Some(_) => config.pass_speed,
            });
        }
    }
    let upfield = if model.attack_sign >= 0.0 { 0.0 } else { PI };
    let own_half = ball.position.x * model.attack_sign < 0.0;
    if let Some(within) = config.clear_within {
        if own_half && angle_between(upfield, heading).abs() <= within {
            return Some(config.clear_speed);
        }
    }
    let crowded = || {
        model
            .opponents
            .iter()
            .any(|o| (o.position - ball.position).norm() < config.crowd_radius)
    };
    if angle_between(upfield, heading).abs() < config.crowd_within && crowded() {
        return Some(config.clear_speed);
    }
    let to_goal = model.opponent_goal() - ball.position;
    let advance = angle_between(to_goal.y.atan2(to_goal.x), heading).abs() < config.advance_within
        && path_is_free(model, ball.position, facing, config);
    advance.then_some(config.clear_speed)
}

/// True when no opponent stands in the corridor of the ball's path from `from` along
/// `direction` (a unit vector) that an advance needs free.
fn path_is_free(model: &WorldModel, from: Vec2, direction: Vec2, config: &KickerConfig) -> bool {
    model.opponents.iter().all(|o| {
        let rel = o.position - from;
        let along = rel.dot(&direction);
        let across = (rel - direction * along).norm();
        along < 0.0 || along > config.advance_clear || across > config.advance_corridor
    })
}

/// True when a ball kicked from `ball` along `heading` goes back towards the own goal:
/// its line crosses the own goal line within a goal's width of the centre (twice the
/// mouth).
fn towards_own_goal(model: &WorldModel, ball: Vec2, heading: f64) -> bool {
    line_crossing(model, ball, heading, -model.attack_sign)
        .is_some_and(|y| y.abs() <= model.field.goal_width)
}

/// Where the line from `ball` along `heading` crosses the goal line at the end `sign`
/// (+1 or -1 of x), `None` when it heads away from that end.
fn line_crossing(model: &WorldModel, ball: Vec2, heading: f64, sign: f64) -> Option<f64> {
    (heading.cos() * sign > 0.0).then(|| {
        let line_x = sign * model.field.half_length();
        ball.y + heading.tan() * (line_x - ball.x)
    })
}

/// `a - b`, normalised to (-pi, pi].
fn angle_between(a: f64, b: f64) -> f64 {
    (a - b + PI).rem_euclid(TAU) - PI
}

/// True when the line from `ball` along `heading` crosses the opponents' goal line
/// between its posts, `margin` inside them.
fn faces_goal_mouth(model: &WorldModel, ball: Vec2, heading: f64, margin: f64) -> bool {
    let goal = model.opponent_goal();
    // A ball already past the goal line, or one beside the post kicked along it, is no shot.
    (goal.x - ball.x).abs() > 0.0
        && line_crossing(model, ball, heading, model.attack_sign)
            .is_some_and(|y| (y - goal.y).abs() <= model.field.goal_width / 2.0 - margin)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{KickOption, KickThought};
    use field::{BallState, FieldProfile, Pose, RobotFrame, RobotId, RobotState, TeamColor};
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

    fn model(heading: f64, ball: Vec2) -> WorldModel {
        model_at(Vec2::new(1000.0, 0.0), heading, ball)
    }

    fn model_at(me: Vec2, heading: f64, ball: Vec2) -> WorldModel {
        let profile = FieldProfile::SslB.profile();
        let state = field::WorldState {
            t: 0.0,
            ball: BallState {
                position: ball,
                velocity: Vec2::zeros(),
            },
            robots: vec![RobotState {
                id: RobotId::new(TeamColor::Blue, 2),
                pose: Pose::new(me.x, me.y, heading),
                velocity: Vec2::zeros(),
                angular_velocity: 0.0,
                frame: RobotFrame::Base,
            }],
        };
        WorldModel::from_truth(&state, &profile, TeamColor::Blue, 1.0)
    }

    fn thought(mode: &str, pass_to: Option<u8>) -> Thought {
        let chosen = KickOption {
            pass_to,
            aim: Vec2::new(4500.0, 0.0),
            value: 1.0,
        };
        Thought {
            mode: Some(mode.into()),
            kick: Some(KickThought {
                chosen,
                options: vec![chosen],
            }),
            ..Thought::default()
        }
    }

    #[test]
    fn kicks_only_the_ball_at_its_front_towards_the_aim() {
        let config = KickerConfig::default();
        let front = Vec2::new(1100.0, 0.0);
        let shot = thought("active", None);
        assert_eq!(
            kick_speed(&model(0.0, front), 2, Some(&shot), &config),
            Some(config.shot_speed)
        );
        // A pass to a robot up and to the left, faced.
        let mut pass = thought("active", Some(4));
        if let Some(kick) = pass.kick.as_mut() {
            kick.chosen.aim = Vec2::new(3000.0, 2000.0);
        }
        let diagonal = FRAC_PI_4;
        let at_front = Vec2::new(1000.0 + 70.0, 70.0);
        assert_eq!(
            kick_speed(&model(diagonal, at_front), 2, Some(&pass), &config),
            Some(config.pass_speed)
        );
        // Facing away from the aim, the ball behind, too far, or not the active robot.
        assert_eq!(
            kick_speed(&model(1.0, front), 2, Some(&shot), &config),
            None
        );
        let behind = Vec2::new(900.0, 0.0);
        assert_eq!(
            kick_speed(&model(0.0, behind), 2, Some(&shot), &config),
            None
        );
        let far = Vec2::new(1500.0, 0.0);
        assert_eq!(kick_speed(&model(0.0, far), 2, Some(&shot), &config), None);
        let waiting = thought("auxiliary", None);
        assert_eq!(
            kick_speed(&model(0.0, front), 2, Some(&waiting), &config),
            None
        );
        assert_eq!(kick_speed(&model(0.0, front), 2, None, &config), None);
    }

    #[test]
    fn with_receivers_shoot_a_waiting_robot_shoots_and_never_clears() {
        let config = KickerConfig {
            receivers_shoot: true,
            ..KickerConfig::default()
        };
        let front = Vec2::new(1100.0, 0.0);
        for mode in ["inactive", "auxiliary"] {
            let waiting = Thought {
                mode: Some(mode.into()),
                ..Thought::default()
            };
            // Facing the goal mouth with the ball at its kicker: a one-touch shot.
            assert_eq!(
                kick_speed(&model(0.0, front), 2, Some(&waiting), &config),
                Some(config.shot_speed),
                "{mode}"
            );
            // In its own half facing upfield: no clearance, that is the active robot's.
            let me = Vec2::new(-3000.0, 2000.0);
            let world = model_at(me, 0.5, me + Vec2::new(88.0, 48.0));
            assert_eq!(
                kick_speed(&world, 2, Some(&waiting), &config),
                None,
                "{mode}"
            );
            // Off (the default): a waiting robot never kicks.
            assert_eq!(
                kick_speed(
                    &model(0.0, front),
                    2,
                    Some(&waiting),
                    &KickerConfig::default()
                ),
                None
            );
        }
    }

    #[test]
    fn a_supporter_takes_a_shot_or_a_clearance_but_never_the_active_robots_pass() {
        let config = KickerConfig::default();
        let supporting = Thought {
            mode: Some("supporting".into()),
            ..Thought::default()
        };
        // Facing the goal mouth with the ball at its front: it shoots.
        let front = Vec2::new(1100.0, 0.0);
        assert_eq!(
            kick_speed(&model(0.0, front), 2, Some(&supporting), &config),
            Some(config.shot_speed)
        );
        // In its own half facing upfield, a defender that joined clears.
        let me = Vec2::new(-3000.0, 2000.0);
        let defending = Thought {
            mode: Some("defending".into()),
            ..supporting.clone()
        };
        let world = model_at(me, 0.5, me + Vec2::new(88.0, 48.0));
        assert_eq!(
            kick_speed(&world, 2, Some(&defending), &config),
            Some(config.clear_speed)
        );
        // A pass chosen by the active robot is not the supporter's to play.
        let mut pass = thought("supporting", Some(4));
        if let Some(kick) = pass.kick.as_mut() {
            kick.chosen.aim = Vec2::new(3000.0, 2000.0);
        }
        let at_front = Vec2::new(1000.0 + 70.0, 70.0);
        let diagonal = kick_speed(&model(FRAC_PI_4, at_front), 2, Some(&pass), &config);
        assert_ne!(diagonal, Some(config.pass_speed));
        // Off: only the active robot kicks.
        let only_active = KickerConfig {
            supporters_kick: false,
            ..config
        };
        assert_eq!(
            kick_speed(&model(0.0, front), 2, Some(&supporting), &only_active),
            None
        );
    }

    #[test]
    fn facing_the_goal_mouth_it_shoots_whatever_it_aimed_at() {
        let config = KickerConfig::default();
        // A pass was chosen, to a robot far to the left; the robot faces the goal mouth
        // 3.5 m away, 300 mm from its centre.
        let mut pass = thought("active", Some(4));
        if let Some(kick) = pass.kick.as_mut() {
            kick.chosen.aim = Vec2::new(2000.0, 2500.0);
        }
        let heading = (300.0f64).atan2(3400.0);
        let world = model_at(Vec2::new(1000.0, 0.0), heading, Vec2::new(1100.0, 9.0));
        assert_eq!(
            kick_speed(&world, 2, Some(&pass), &config),
            Some(config.shot_speed)
        );
        // Past the post (the goal is 1000 mm wide): no shot, and no clearance out of the
        // opponents' half.
        let wide = (700.0f64).atan2(3400.0);
        let world = model_at(Vec2::new(1000.0, 0.0), wide, Vec2::new(1100.0, 20.0));
        assert_eq!(kick_speed(&world, 2, Some(&pass), &config), None);
    }

    #[test]
    fn in_its_own_half_facing_upfield_it_clears() {
        let config = KickerConfig::default();
        let mut pass = thought("active", Some(4));
        if let Some(kick) = pass.kick.as_mut() {
            kick.chosen.aim = Vec2::new(0.0, -2500.0);
        }
        let me = Vec2::new(-3000.0, 2000.0);
        let world = model_at(me, 0.5, me + Vec2::new(88.0, 48.0));
        assert_eq!(
            kick_speed(&world, 2, Some(&pass), &config),
            Some(config.clear_speed)
        );
        // Facing back towards its own goal it keeps the ball; without clearances, too.
        let world = model_at(me, 2.5, me + Vec2::new(-80.0, 60.0));
        assert_eq!(kick_speed(&world, 2, Some(&pass), &config), None);
        let never = KickerConfig {
            clear_within: None,
            ..config
        };
        let world = model_at(me, 0.5, me + Vec2::new(88.0, 48.0));
        assert_eq!(kick_speed(&world, 2, Some(&pass), &never), None);
    }

    #[test]
    fn anywhere_facing_near_the_goal_with_a_free_path_it_knocks_the_ball_on() {
        let config = KickerConfig {
            advance_within: 0.8,
            ..KickerConfig::default()
        };
        // In the opponents' half, wide of the goal: the heading 0.3 rad off the goal's
        // direction, no shot (it misses the mouth) and no chosen aim faced.
        let mut pass = thought("active", Some(4));
        if let Some(kick) = pass.kick.as_mut() {
            kick.chosen.aim = Vec2::new(1000.0, -2500.0);
        }
        let me = Vec2::new(1000.0, 2000.0);
        let to_goal = Vec2::new(4500.0, 0.0) - me;
        let heading = to_goal.y.atan2(to_goal.x) + 0.3;
        let facing = Vec2::new(heading.cos(), heading.sin());
        let mut world = model_at(me, heading, me + facing * 100.0);
        assert_eq!(
            kick_speed(&world, 2, Some(&pass), &config),
            Some(config.clear_speed)
        );
        // Off by default.
        assert_eq!(
            kick_speed(&world, 2, Some(&pass), &KickerConfig::default()),
            None
        );
        // An opponent 400 mm down the path is in the way.
        world.opponents.push(tracking::RobotEstimate {
            id: RobotId::new(TeamColor::Yellow, 1),
            position: me + facing * 500.0,
            heading: Some(0.0),
            velocity: Vec2::zeros(),
            confidence: 1.0,
        });
        assert_eq!(kick_speed(&world, 2, Some(&pass), &config), None);
    }

    #[test]
    fn a_goalkeeper_going_out_to_clear_kicks_without_a_chosen_aim() {
        let config = KickerConfig::default();
        let clearing = Thought {
            mode: Some("clearing".into()),
            ..Thought::default()
        };
        let me = Vec2::new(-4200.0, 300.0);
        let world = model_at(me, 0.3, me + Vec2::new(95.0, 30.0));
        assert_eq!(
            kick_speed(&world, 2, Some(&clearing), &config),
            Some(config.clear_speed)
        );
        // Pushed along its goal line, facing along it away from the mouth, it clears too.
        let world = model_at(me, FRAC_PI_2, me + Vec2::new(0.0, 95.0));
        assert_eq!(
            kick_speed(&world, 2, Some(&clearing), &config),
            Some(config.clear_speed)
        );
        // Facing its own goal it does not.
        let world = model_at(me, 2.8, me + Vec2::new(-95.0, 30.0));
        assert_eq!(kick_speed(&world, 2, Some(&clearing), &config), None);
        // A keeper standing in its goal never kicks.
        let keeping = Thought {
            mode: Some("goalkeeper".into()),
            ..Thought::default()
        };
        let world = model_at(me, 0.3, me + Vec2::new(95.0, 30.0));
        assert_eq!(kick_speed(&world, 2, Some(&keeping), &config), None);
    }
}
