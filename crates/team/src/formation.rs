//! Positions, formations and the locker-room agreement (paper section 4.2).
//!
//! A *position* is a flexible region with a home point, a class (goalkeeper, defender,
//! midfielder, forward) and the positions it considers as pass receivers. A *formation*
//! is a named set of positions; positions may be shared between formations. The
//! *locker-room agreement* is everything the robots agree on before the match, so that
//! independent brains act together without negotiating: the positions, the formations,
//! the conditions for switching formation and the evaluation constants. It is one TOML
//! file, shipped with the binary (`cmunited97.toml`) and replaceable.
//!
//! The paper's team had five robots. The agreement's top-level formations are for five;
//! its `[sizes.N]` sections give the same formations (by name) for teams of other sizes
//! (3 for VSS 3v3, 6 for SSL division B, 11 for division A), so that the switch rules
//! hold for every size and [`LockerRoom::for_team`] picks the set a match needs.

use crate::evaluation::EvaluationParams;
use crate::goalkeeper::GoalkeeperParams;
use crate::kicker::KickerConfig;
use field::Vec2;
use serde::{Deserialize, Serialize};
use skills::{AvoidanceParams, BallHandlingParams, ControlParams};
use std::collections::BTreeMap;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PositionClass {
    Goalkeeper,
    Defender,
    Midfielder,
    Forward,
}

/// One position, for a team attacking +x.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Position {
    pub class: PositionClass,
    pub home: [f64; 2],
    /// Where the player playing this position goes for the ball: [x_min, y_min, x_max, y_max].
    pub region: [f64; 4],
    /// Positions this one considers passing to.
    #[serde(default)]
    pub passes_to: Vec<String>,
}

impl Position {
    pub fn home(&self) -> Vec2 {
        Vec2::new(self.home[0], self.home[1])
    }

    /// True when `p` (attacking +x) lies in this position's region.
    pub fn contains(&self, p: Vec2) -> bool {
        let [x0, y0, x1, y1] = self.region;
        (x0..=x1).contains(&p.x) && (y0..=y1).contains(&p.y)
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Formation {
    /// In robot order: robot 0 plays the first (the goalkeeper), and so on.
    pub positions: Vec<String>,
    /// Where the robots stand for a kick-off, in robot order; the positions' home
    /// points (kept in the own half) when absent.
    #[serde(default)]
    pub kickoff: Option<Kickoff>,
}

/// Kick-off spots of one formation, mm, for a team attacking +x.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Kickoff {
    pub kicking: Vec<[f64; 2]>,
    pub receiving: Vec<[f64; 2]>,
}

/// The strategy parameters that are not positions or evaluation constants.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Tactics {
    /// A robot must be this much nearer the ball than the active one to take over, mm.
    pub mode_hysteresis: f64,
    /// Added to the distance to the ball of a robot on the wrong side of it, mm.
    pub wrong_side_penalty: f64,
    /// How much an inactive robot follows the ball from its home, along x and y (0..1).
    pub inactive_follow: [f64; 2],
    /// Within this distance of the ball the active robot stops avoiding obstacles, mm.
    pub near_ball: f64,
    /// Opponents are obstacles too, as in the paper (false: robots steer round their
    /// teammates only and drive through opponents).
    pub avoid_opponents: bool,
    /// A pass aims this far ahead of the receiver (towards the goal), mm.
    pub pass_lead: f64,
    /// A robot without a kicker knocks a pass so that the ball reaches the receiver at
    /// this speed, mm/s (0: at full speed, as the paper's robots knocked every ball).
    pub pass_arrival_speed: f64,
    /// A played pass is followed (the receiver meets it, the passer goes back) while the
    /// ball rolls within this angle of the receiver, rad (0: passes are not followed).
    pub pass_flight_cone: f64,
    /// Shots aim at least this far inside the posts, mm.
    pub shot_post_margin: f64,
    /// Shots weigh this many aims spread across the goal mouth and take the least
    /// obstructed (0 or 1: straight at the goal, level with the ball).
    pub shot_aims: usize,
    /// How long before a stuck-ball restart a robot goes to wait behind the restart
    /// spot, s (0: no set play).
    pub restart_lead: f64,
    /// An inactive defender stands this fraction of the way from the own goal to the
    /// ball (0: at its home, following the ball like the others).
    pub defender_guard: f64,
    /// How far a defender of a pair stands to its side of that line, mm.
    pub defender_spread: f64,
    /// Defenders stay at least this far in front of the own goal line, mm.
    pub defender_min_depth: f64,
    /// Within this distance of the own goal line the active robot clears the ball to the
    /// wing instead of passing or shooting, mm (0: never).
    pub clear_depth: f64,
    /// How far forward a clearance aims, mm.
    pub clear_length: f64,
    /// Within this distance of the own goal line defenders go for the ball too, mm
    /// (0: never).
    pub jam_depth: f64,
    /// The active robot changes the kick it is lining up only for one this much more
    /// valuable (0.2: 20 %).
    pub kick_hysteresis: f64,
    /// A receiver must be at least this much nearer the opponent goal than the ball, mm.
    pub min_pass_gain: f64,
    /// When an opponent dribbles the ball towards the own goal, the active robot knocks
    /// it this far sideways off the dribbler's line, mm (0: plays its kick regardless).
    pub tackle_sideways: f64,
    /// An opponent within this gap of the ball (edge to edge, mm) counts as dribbling it.
    pub tackle_reach: f64,
    /// In teams of at least this many robots (the SSL fields), the field robot nearest
    /// the ball after the active one goes for it too, as a supporter: on a large field
    /// one robot alone loses the ball to a crowd (0: never).
    pub support_team_size: usize,
    /// How many supporters: the inactive field robots nearest the ball, this many.
    pub support_count: usize,
    /// With an opponent this near the ball, the active robot (and a supporter) does not
    /// go round to line up its kick: if the ball lies upfield of it within
    /// `contest_within`, it drives straight through the ball (and a kicker fires its
    /// clearance), mm (0: never). Going round a ball inside a crowd never gets there.
    pub contest_radius: f64,
    /// How far off straight upfield the ball may lie for a contest, rad.
    pub contest_within: f64,
    /// A robot without a kicker that has touched a ball standing still this long spins
    /// in place to sweep it towards the opponents' goal (the VSS teams' spin kick), s
    /// (0: never).
    pub spin_after: f64,
    /// Instead of going for the ball, the supporter screens it: it stands this far from
    /// the ball on the line from the ball to the own goal, so that an opponent dribbling
    /// at the goal runs into it, mm (0: it goes for the ball).
    pub support_screen: f64,
    /// Instead of going for the ball, the supporters flank it: they stand this far to
    /// each side of the ball's line to the opponents' goal, level with it (the nearest
    /// supporter on the side it is on, the next on the other), clear of the crowd at the
    /// ball and ready for the ball that squirts out of it, mm (0: they go for the ball).
    /// With `one_touch` they face for a one-touch shot. `support_screen` goes first.
    pub support_flank: f64,
    /// The supporters flank only a ball beyond this line, mm along the field towards
    /// the opponents' goal (0: the halfway line); nearer the own goal they go for it.
    pub support_flank_from: f64,
    /// A robot of ours held with less confidence than this stops (the tracker's
    /// confidence falls by 0.8 a frame unseen: 0.1 is 11 frames). Lost in a blackout, a
    /// robot driving on a stale pose goes anywhere and is harder to find again.
    pub stop_below_confidence: f64,
    /// A robot that drives in any direction (the SSL robot's omni wheels; the profile's
    /// `omni`) drives straight at its targets while it turns to face the ball, or the
    /// way it will kick (false: it drives as the paper's differential drives do).
    pub omni_drive: bool,
    /// With `omni_drive`, the robots going for the ball face the way they will kick it
    /// (from the ball to the aim) all the way in; false: they face the ball, which is
    /// the aim's direction once they are behind it.
    pub omni_face_aim: bool,
    /// With `omni_drive` and a kicker, the field robots waiting upfield (inactive, or
    /// meeting a pass) face for a one-touch shot: towards the opponents' goal, but never
    /// more than this far off their bearing to the ball, so that a ball coming their way
    /// still meets the kicker, which then redirects it at the goal, rad (0: they face
    /// the ball).
    pub one_touch: f64,
}

impl Default for Tactics {
    /// The shipped agreement's values (several tuned by `robosoccer tune`; docs/tune.md).
    fn default() -> Self {
        Tactics {
            mode_hysteresis: 127.0,
            wrong_side_penalty: 536.0,
            inactive_follow: [0.288, 0.218],
            near_ball: 518.0,
            avoid_opponents: true,
            pass_lead: 150.0,
            pass_arrival_speed: 0.0,
            pass_flight_cone: 0.0,
            shot_post_margin: 80.0,
            shot_aims: 0,
            restart_lead: 4.0,
            defender_guard: 0.15,
            defender_spread: 120.0,
            defender_min_depth: 300.0,
            clear_depth: 0.0,
            clear_length: 700.0,
            jam_depth: 1090.0,
            kick_hysteresis: 0.3,
            min_pass_gain: 1020.0,
            tackle_sideways: 1000.0,
            tackle_reach: 40.0,
            support_team_size: 6,
            support_count: 1,
            contest_radius: 0.0,
            contest_within: 1.0,
            spin_after: 0.0,
            support_screen: 0.0,
            support_flank: 0.0,
            support_flank_from: 0.0,
            stop_below_confidence: 0.1,
            omni_drive: true,
            omni_face_aim: true,
            one_touch: 0.0,
        }
    }
}

/// A rule for switching formation: all its conditions must hold.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SwitchRule {
    #[serde(default)]
    pub when_goal_difference_at_most: Option<i32>,
    #[serde(default)]
    pub when_goal_difference_at_least: Option<i32>,
    #[serde(default)]
    pub when_time_left_at_most_s: Option<f64>,
    pub formation: String,
}

impl SwitchRule {
    fn holds(&self, goal_difference: i32, time_left: f64) -> bool {
        self.when_goal_difference_at_most
            .is_none_or(|m| goal_difference <= m)
            && self
                .when_goal_difference_at_least
                .is_none_or(|m| goal_difference >= m)
            && self.when_time_left_at_most_s.is_none_or(|m| time_left <= m)
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Evaluation {
    pub min_dist: f64,
    pub max_denominator: f64,
    pub pass_bias: f64,
}

impl Evaluation {
    pub fn params(&self) -> EvaluationParams {
        EvaluationParams {
            min_dist: self.min_dist,
            max_denominator: self.max_denominator,
        }
    }
}

/// Everything the team agreed on before the match.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LockerRoom {
    pub default_formation: String,
    pub evaluation: Evaluation,
    pub positions: BTreeMap<String, Position>,
    pub formations: BTreeMap<String, Formation>,
    #[serde(default)]
    pub switch: Vec<SwitchRule>,
    #[serde(default)]
    pub tactics: Tactics,
    #[serde(default)]
    pub goalkeeper: GoalkeeperParams,
    #[serde(default)]
    pub ball_handling: BallHandlingParams,
    #[serde(default)]
    pub avoidance: AvoidanceParams,
    /// The reactive controller's choices (its dead zone).
    #[serde(default)]
    pub control: ControlParams,
    /// When the active robot kicks, for robots with a kicker (the SSL fields).
    #[serde(default)]
    pub kicker: KickerConfig,
    /// Formations for teams of other sizes, keyed by the number of robots a side.
    #[serde(default)]
    pub sizes: BTreeMap<String, Squad>,
}

/// The formations of one team size: the same names as the top-level ones. A size may
/// also bring its own tactics, goalkeeper, ball handling, kicker and control (a large
/// field plays differently): each table given replaces the top-level one whole, its
/// absent keys taking the code's defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Squad {
    pub formations: BTreeMap<String, Formation>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tactics: Option<Tactics>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub goalkeeper: Option<GoalkeeperParams>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ball_handling: Option<BallHandlingParams>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kicker: Option<KickerConfig>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub control: Option<ControlParams>,
}

/// A locker-room file that cannot be used: the key and the reason.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{key}: {reason}")]
pub struct AgreementError {
    pub key: String,
    pub reason: String,
}

/// The agreement shipped with robosoccer.
pub const CMUNITED97: &str = include_str!("../cmunited97.toml");

impl LockerRoom {
    /// The agreement shipped with robosoccer.
    pub fn cmunited97() -> LockerRoom {
        // The shipped file is checked by the tests; it cannot fail to parse.
        LockerRoom::parse(CMUNITED97, 5)
            .unwrap_or_else(|e| panic!("the shipped agreement is invalid: {e}"))
    }

    /// Parses and checks an agreement for teams of `robots` robots.
    pub fn parse(text: &str, robots: usize) -> Result<LockerRoom, AgreementError> {
        let agreement: LockerRoom = toml::from_str(text).map_err(|e| AgreementError {
            key: e
                .span()
                .map(|s| format!("at byte {}", s.start))
                .unwrap_or_else(|| "file".into()),
            reason: e.message().to_string(),
        })?;
        agreement.check(robots)?;
        Ok(agreement)
    }

    fn check(&self, robots: usize) -> Result<(), AgreementError> {
        let err = |key: String, reason: String| Err(AgreementError { key, reason });
        self.check_formations(&self.formations, robots, "formations")?;
        for (size, squad) in &self.sizes {
            let key = format!("sizes.{size}");
            let n: usize = match size.parse() {
                Ok(n) if n >= 1 && n != robots => n,
                _ => {
                    return err(
                        key,
                        format!("must be a team size other than {robots} (robots a side)"),
                    )
                }
            };
            // Every size has the formations the default and the switch rules name.
            self.check_formations(&squad.formations, n, &format!("{key}.formations"))?;
            if let Some(control) = &squad.control {
                check_control(control, &format!("{key}.control"))?;
            }
        }
        check_control(&self.control, "control")?;
        if !(self.evaluation.min_dist > 0.0 && self.evaluation.max_denominator > 0.0) {
            return err(
                "evaluation".into(),
                "min_dist and max_denominator must be positive".into(),
            );
        }
        Ok(())
    }

    /// Checks one set of formations for teams of `robots`; `section` names it in errors.
    fn check_formations(
        &self,
        formations: &BTreeMap<String, Formation>,
        robots: usize,
        section: &str,
    ) -> Result<(), AgreementError> {
        let err = |key: String, reason: String| Err(AgreementError { key, reason });
        if !formations.contains_key(&self.default_formation) {
            return err(
                "default_formation".into(),
                format!("no formation '{}'", self.default_formation),
            );
        }
        for (name, p) in &self.positions {
            let [x0, y0, x1, y1] = p.region;
            if x0 > x1 || y0 > y1 {
                return err(format!("positions.{name}.region"), "min above max".into());
            }
            for r in &p.passes_to {
                if !self.positions.contains_key(r) {
                    return err(
                        format!("positions.{name}.passes_to"),
                        format!("no position '{r}'"),
                    );
                }
            }
        }
        for (name, f) in formations {
            if f.positions.len() != robots {
                return err(
                    format!("{section}.{name}.positions"),
                    format!("{} positions for {robots} robots", f.positions.len()),
                );
            }
            for p in &f.positions {
                if !self.positions.contains_key(p) {
                    return err(
                        format!("{section}.{name}.positions"),
                        format!("no position '{p}'"),
                    );
                }
            }
            // The goalkeeper has its own frame and software: exactly one, robot 0.
            let keepers: Vec<usize> = f
                .positions
                .iter()
                .enumerate()
                .filter(|(_, p)| self.positions[*p].class == PositionClass::Goalkeeper)
                .map(|(i, _)| i)
                .collect();
            if keepers != [0] {
                return err(
                    format!("{section}.{name}.positions"),
                    "the goalkeeper must be the first, and the only one".into(),
                );
            }
        }
        for (name, f) in formations {
            if let Some(k) = &f.kickoff {
                for (side, spots) in [("kicking", &k.kicking), ("receiving", &k.receiving)] {
                    let key = format!("{section}.{name}.kickoff.{side}");
                    if spots.len() != robots {
                        return err(key, format!("{} spots for {robots} robots", spots.len()));
                    }
                    if spots
                        .iter()
                        .any(|p| !(p[0] <= 0.0 && p[0].is_finite() && p[1].is_finite()))
                    {
                        return err(key, "every spot must be in the own half (x <= 0)".into());
                    }
                }
            }
        }
        for (i, rule) in self.switch.iter().enumerate() {
            if !formations.contains_key(&rule.formation) {
                return err(
                    format!("switch[{i}].formation"),
                    format!("no formation '{}'", rule.formation),
                );
            }
        }
        Ok(())
    }

    /// The number of robots a side the top-level formations are for.
    pub fn team_size(&self) -> usize {
        self.formations
            .get(&self.default_formation)
            .map_or(0, |f| f.positions.len())
    }

    /// The agreement for teams of `robots`: the top-level formations when they are for
    /// that many, else those of its `[sizes.N]` section; `None` when it has none.
    pub fn for_team(&self, robots: usize) -> Option<LockerRoom> {
        if robots == self.team_size() {
            return Some(self.clone());
        }
        let squad = self.sizes.get(&robots.to_string())?;
        Some(LockerRoom {
            formations: squad.formations.clone(),
            tactics: squad.tactics.unwrap_or(self.tactics),
            goalkeeper: squad.goalkeeper.unwrap_or(self.goalkeeper),
            ball_handling: squad.ball_handling.unwrap_or(self.ball_handling),
            kicker: squad.kicker.unwrap_or(self.kicker),
            control: squad.control.unwrap_or(self.control),
            ..self.clone()
        })
    }

    /// Kick-off spots of `formation` (mm, attacking +x, robot order).
    pub fn kickoff_positions(&self, formation: &str, kicking: bool) -> Vec<Vec2> {
        let Some(f) = self.formations.get(formation) else {
            return Vec::new();
        };
        match &f.kickoff {
            Some(k) => {
                let spots = if kicking { &k.kicking } else { &k.receiving };
                spots.iter().map(|p| Vec2::new(p[0], p[1])).collect()
            }
            None => f
                .positions
                .iter()
                .filter_map(|p| self.positions.get(p))
                .map(|p| Vec2::new(p.home[0].min(-250.0), p.home[1]))
                .collect(),
        }
    }

    /// The formation to play with `goal_difference` (ours minus theirs) and `time_left`.
    pub fn formation_for(&self, goal_difference: i32, time_left: f64) -> &str {
        self.switch
            .iter()
            .find(|r| r.holds(goal_difference, time_left))
            .map(|r| r.formation.as_str())
            .unwrap_or(&self.default_formation)
    }
}

/// Checks a `[control]` table; `section` names it in errors.
fn check_control(control: &ControlParams, section: &str) -> Result<(), AgreementError> {
    if (0.0..=std::f64::consts::FRAC_PI_2).contains(&control.dead_zone) {
        return Ok(());
    }
    Err(AgreementError {
        key: format!("{section}.dead_zone"),
        reason: "must be between 0 and pi/2 (1.571) rad".into(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_agreement_parses_and_has_the_papers_two_formations() {
        let a = LockerRoom::cmunited97();
        let balanced: Vec<PositionClass> = a.formations["balanced"]
            .positions
            .iter()
            .map(|p| a.positions[p].class)
            .collect();
        use PositionClass::*;
        assert_eq!(
            balanced,
            [Goalkeeper, Defender, Midfielder, Forward, Forward]
        );
        let defensive: Vec<PositionClass> = a.formations["defensive"]
            .positions
            .iter()
            .map(|p| a.positions[p].class)
            .collect();
        assert_eq!(
            defensive,
            [Goalkeeper, Defender, Defender, Forward, Forward]
        );
        // Shared positions.
        assert!(a.formations["defensive"]
            .positions
            .contains(&"left-forward".to_string()));
        assert!(a.formations["balanced"]
            .positions
            .contains(&"left-forward".to_string()));
    }

    #[test]
    fn the_shipped_file_states_the_defaults_of_the_code() {
        let a = LockerRoom::cmunited97();
        assert_eq!(a.tactics, Tactics::default());
        // The team collects moving balls with a shorter look-ahead than the skill's.
        assert_eq!(
            a.ball_handling,
            BallHandlingParams {
                lead_time: 0.088,
                ..BallHandlingParams::default()
            }
        );
        assert_eq!(a.kickoff_positions("balanced", true).len(), 5);
        // The kicker stands just behind the ball at the centre.
        assert!(a
            .kickoff_positions("balanced", true)
            .iter()
            .any(|p| p.y == 0.0 && p.x > -120.0));
        let bad = CMUNITED97.replace(
            "[-96.0, 0.0], [-300.0, 450.0]",
            "[96.0, 0.0], [-300.0, 450.0]",
        );
        let e = LockerRoom::parse(&bad, 5).unwrap_err();
        assert_eq!(e.key, "formations.balanced.kickoff.kicking");
    }

    #[test]
    fn every_team_size_has_the_three_formations_with_a_goalkeeper_first() {
        let a = LockerRoom::cmunited97();
        assert_eq!(a.team_size(), 5);
        for robots in [3, 5, 6, 11] {
            let squad = a
                .for_team(robots)
                .unwrap_or_else(|| panic!("no formations for {robots}"));
            assert_eq!(squad.team_size(), robots);
            for name in ["balanced", "defensive", "offensive"] {
                let f = &squad.formations[name];
                assert_eq!(f.positions.len(), robots, "{robots} {name}");
                assert_eq!(
                    squad.positions[&f.positions[0]].class,
                    PositionClass::Goalkeeper
                );
                // Every position once: two robots never share a home.
                let mut unique = f.positions.clone();
                unique.sort();
                unique.dedup();
                assert_eq!(unique.len(), robots, "{robots} {name}: {:?}", f.positions);
                for kicking in [true, false] {
                    assert_eq!(squad.kickoff_positions(name, kicking).len(), robots);
                }
            }
            // The switch rules hold for every size.
            assert_eq!(squad.formation_for(-1, 500.0), "offensive");
        }
        // Five a side is the top level, unchanged.
        assert_eq!(a.for_team(5), Some(a.clone()));
        assert_eq!(a.for_team(4), None);
    }

    #[test]
    fn a_size_section_is_checked_like_the_top_level() {
        let short = CMUNITED97.replace(
            "positions = [\"goalkeeper\", \"sweeper\", \"center-forward\"]",
            "positions = [\"goalkeeper\", \"sweeper\"]",
        );
        let e = LockerRoom::parse(&short, 5).unwrap_err();
        assert_eq!(e.key, "sizes.3.formations.balanced.positions");
        assert!(e.reason.contains("2 positions for 3 robots"), "{e}");
        let missing = CMUNITED97.replace(
            "[sizes.3.formations.offensive]",
            "[sizes.3.formations.attacking]",
        );
        let e = LockerRoom::parse(&missing, 5).unwrap_err();
        assert!(e.reason.contains("no formation 'offensive'"), "{e}");
        let odd = CMUNITED97.replace("[sizes.3.", "[sizes.three.");
        let e = LockerRoom::parse(&odd, 5).unwrap_err();
        assert_eq!(e.key, "sizes.three");
    }

    #[test]
    fn a_size_may_bring_its_own_tactics_goalkeeper_ball_handling_kicker_and_control() {
        let mut a = LockerRoom::cmunited97();
        let Some(six) = a.sizes.get_mut("6") else {
            panic!("no six-a-side section");
        };
        six.tactics = Some(Tactics {
            support_count: 3,
            ..Tactics::default()
        });
        six.kicker = Some(KickerConfig {
            advance_within: 0.7,
            ..KickerConfig::default()
        });
        let Some(played) = a.for_team(6) else {
            panic!("no six-a-side agreement");
        };
        assert_eq!(played.tactics.support_count, 3);
        assert_eq!(played.kicker.advance_within, 0.7);
        // A size without tables keeps the top level's.
        let Some(eleven) = a.for_team(11) else {
            panic!("no eleven-a-side agreement");
        };
        assert_eq!(eleven.tactics, a.tactics);
        assert_eq!(eleven.kicker, a.kicker);
        assert_eq!(eleven.goalkeeper, a.goalkeeper);
        assert_eq!(eleven.control, a.control);
        // A size's control table replaces the top level's.
        assert_eq!(a.control, ControlParams::default());
        if let Some(three) = a.sizes.get_mut("3") {
            three.control = Some(ControlParams {
                dead_zone: 1.1,
                ..ControlParams::default()
            });
        }
        let Some(three) = a.for_team(3) else {
            panic!("no three-a-side agreement");
        };
        assert_eq!(three.control.dead_zone, 1.1);
        // The tables are checked like the top level's.
        let wide = CMUNITED97.replace("[sizes.3.control]", "[sizes.3.control]\ndead_zone = 2.0");
        let e = LockerRoom::parse(&wide, 5).unwrap_err();
        assert_eq!(e.key, "sizes.3.control.dead_zone");
        let bad = CMUNITED97.replace("[sizes.6.kicker]", "[sizes.6.kicker]\nkick_hard = 1.0");
        let e = LockerRoom::parse(&bad, 5).unwrap_err();
        assert!(e.reason.contains("kick_hard"), "{e}");
    }

    #[test]
    fn formations_switch_on_score_and_time() {
        let a = LockerRoom::cmunited97();
        assert_eq!(a.formation_for(0, 500.0), "balanced");
        assert_eq!(a.formation_for(2, 500.0), "defensive");
        assert_eq!(a.formation_for(-1, 500.0), "offensive");
        assert_eq!(a.formation_for(0, 60.0), "offensive");
        assert_eq!(a.formation_for(1, 60.0), "defensive");
    }

    #[test]
    fn invalid_agreements_name_the_key_and_the_reason() {
        let bad_name = CMUNITED97.replace(
            "default_formation = \"balanced\"",
            "default_formation = \"wm\"",
        );
        let e = LockerRoom::parse(&bad_name, 5).unwrap_err();
        assert_eq!(e.key, "default_formation");
        let two_keepers = CMUNITED97.replace(
            "positions = [\"goalkeeper\", \"defender\", \"midfielder\", \"left-forward\", \"right-forward\"]",
            "positions = [\"goalkeeper\", \"goalkeeper\", \"midfielder\", \"left-forward\", \"right-forward\"]",
        );
        let e = LockerRoom::parse(&two_keepers, 5).unwrap_err();
        assert_eq!(e.key, "formations.balanced.positions");
        let unknown = CMUNITED97.replace("[evaluation]\n", "[evaluation]\nshoot_always = true\n");
        let e = LockerRoom::parse(&unknown, 5).unwrap_err();
        assert!(e.reason.contains("shoot_always"), "{e}");
        let e = LockerRoom::parse(CMUNITED97, 6).unwrap_err();
        assert!(e.reason.contains("for 6 robots"), "{e}");
    }
}
