//! Run-time evaluation of collaborative opportunities (paper section 4.2): the
//! obstruction-free index of a line segment, and the value of a pass or a shot.
//!
//! The paper's algorithm, for a segment `l` whose origin is the end where the ball will
//! be kicked:
//!
//! 1. obstruction-free-index = 1.
//! 2. For each opponent O: compute the distance x from O to l and the distance y along l
//!    to l's origin; opponents farther than min-dist from l are not considered; y is never
//!    taken as larger than max-denominator; if x < min-dist and x < y,
//!    obstruction-free-index *= x / MIN(max-denominator, y).
//! 3. Return obstruction-free-index.
//!
//! A pass is worth the product of the indices of its two segments (ball to receiver,
//! receiver to goal), a shot the index of its one segment.

use field::Vec2;
use serde::{Deserialize, Serialize};

/// The constants of the evaluation (part of the locker-room agreement).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EvaluationParams {
    /// Opponents farther than this from a segment do not obstruct it, mm.
    pub min_dist: f64,
    /// Distances along the segment beyond this count as this, mm.
    pub max_denominator: f64,
}

impl Default for EvaluationParams {
    fn default() -> Self {
        EvaluationParams {
            min_dist: 300.0,
            max_denominator: 800.0,
        }
    }
}

/// The paper's obstruction-free index of the segment from `origin` (where the ball is
/// kicked) to `end`, given the `opponents`' positions.
pub fn obstruction_free_index(
    origin: Vec2,
    end: Vec2,
    opponents: &[Vec2],
    params: &EvaluationParams,
) -> f64 {
    let segment = end - origin;
    let length = segment.norm();
    let mut index = 1.0;
    for o in opponents {
        // x: distance from the opponent to the segment; y: distance along it from the origin.
        let (x, y) = if length < 1e-9 {
            ((o - origin).norm(), 0.0)
        } else {
            let dir = segment / length;
            let along = (o - origin).dot(&dir).clamp(0.0, length);
            ((o - (origin + dir * along)).norm(), along)
        };
        if x < params.min_dist && x < y {
            index *= x / params.max_denominator.min(y);
        }
    }
    index
}

/// The value of passing from `ball` to `receiver` who then shoots at `goal`.
pub fn pass_value(
    ball: Vec2,
    receiver: Vec2,
    goal: Vec2,
    opponents: &[Vec2],
    params: &EvaluationParams,
) -> f64 {
    obstruction_free_index(ball, receiver, opponents, params)
        * obstruction_free_index(receiver, goal, opponents, params)
}

/// The value of shooting from `ball` at `goal`.
pub fn shot_value(ball: Vec2, goal: Vec2, opponents: &[Vec2], params: &EvaluationParams) -> f64 {
    obstruction_free_index(ball, goal, opponents, params)
}

#[cfg(test)]
mod tests {
    use super::*;

    const P: EvaluationParams = EvaluationParams {
        min_dist: 300.0,
        max_denominator: 800.0,
    };

    fn ofi(opponents: &[Vec2]) -> f64 {
        obstruction_free_index(Vec2::new(0.0, 0.0), Vec2::new(2000.0, 0.0), opponents, &P)
    }

    #[test]
    fn a_free_segment_has_index_one() {
        assert_eq!(ofi(&[]), 1.0);
        // Farther than min-dist from the segment: not considered.
        assert_eq!(ofi(&[Vec2::new(500.0, 300.0)]), 1.0);
        assert_eq!(ofi(&[Vec2::new(500.0, -301.0)]), 1.0);
    }

    #[test]
    fn an_opponent_near_the_line_discounts_by_x_over_y() {
        // x = 100, y = 500: 100 / 500.
        assert!((ofi(&[Vec2::new(500.0, 100.0)]) - 0.2).abs() < 1e-12);
        // Two opponents multiply: (100 / 500) * (150 / 600).
        let two = ofi(&[Vec2::new(500.0, 100.0), Vec2::new(600.0, -150.0)]);
        assert!((two - 0.2 * 0.25).abs() < 1e-12);
    }

    #[test]
    fn distances_along_the_line_are_capped_at_max_denominator() {
        // y = 1500 counts as 800: 200 / 800, not 200 / 1500.
        assert!((ofi(&[Vec2::new(1500.0, 200.0)]) - 0.25).abs() < 1e-12);
        // Beyond the segment's end, y is the segment's length (capped too).
        assert!((ofi(&[Vec2::new(2100.0, 0.0)]) - 100.0 / 800.0).abs() < 1e-12);
    }

    #[test]
    fn an_opponent_nearer_the_line_than_along_it_only_counts_when_x_is_below_y() {
        // Close to the kicker: x = 120 > y = 80, so it does not count (it is beside the
        // kicker, not in the way of the ball).
        assert_eq!(ofi(&[Vec2::new(80.0, 120.0)]), 1.0);
        // x = 80 < y = 120: counts, 80 / 120.
        assert!((ofi(&[Vec2::new(120.0, 80.0)]) - 80.0 / 120.0).abs() < 1e-12);
        // Behind the kicker: y = 0, never counts.
        assert_eq!(ofi(&[Vec2::new(-50.0, 10.0)]), 1.0);
    }

    #[test]
    fn a_pass_is_worth_the_product_of_its_two_segments() {
        let ball = Vec2::new(0.0, 0.0);
        let receiver = Vec2::new(1000.0, 0.0);
        let goal = Vec2::new(1000.0, 1000.0);
        // One opponent on the pass, one on the receiver's shot.
        let opponents = [Vec2::new(500.0, 100.0), Vec2::new(1050.0, 500.0)];
        let expected = (100.0 / 500.0) * (50.0 / 500.0);
        assert!((pass_value(ball, receiver, goal, &opponents, &P) - expected).abs() < 1e-12);
        assert!((shot_value(ball, goal, &[], &P) - 1.0).abs() < 1e-12);
    }
}

/// What the active robot does with the ball.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kick {
    Shot { value: f64 },
    Pass { to: usize, value: f64 },
}

/// The paper's choice: the pass or shot of maximum value. `receivers` are the teammates
/// (robot number, position) playing positions the kicker considers passing to; each
/// pass's value is multiplied by `1 + pass_bias * d`, d being how much nearer the goal
/// (in metres) the receiver is than the ball.
pub fn choose_kick(
    ball: Vec2,
    goal: Vec2,
    receivers: &[(usize, Vec2)],
    opponents: &[Vec2],
    params: &EvaluationParams,
    pass_bias: f64,
) -> Kick {
    best_kick(&kick_options(
        ball, goal, receivers, opponents, params, pass_bias,
    ))
}

/// The kick of maximum value among `options`, the first of the best (the shot, when a
/// pass only ties it); a worthless shot when there are none.
pub fn best_kick(options: &[Kick]) -> Kick {
    let mut options = options.iter().copied();
    let first = options.next().unwrap_or(Kick::Shot { value: 0.0 });
    options.fold(
        first,
        |best, k| if k.value() > best.value() { k } else { best },
    )
}

/// Every kick [`choose_kick`] weighs, the shot first, each with its value: what the
/// viewer shows beside the chosen one.
pub fn kick_options(
    ball: Vec2,
    goal: Vec2,
    receivers: &[(usize, Vec2)],
    opponents: &[Vec2],
    params: &EvaluationParams,
    pass_bias: f64,
) -> Vec<Kick> {
    let shot = Kick::Shot {
        value: shot_value(ball, goal, opponents, params),
    };
    std::iter::once(shot)
        .chain(receivers.iter().map(|&(to, at)| Kick::Pass {
            to,
            value: biased_pass_value(ball, at, goal, opponents, params, pass_bias),
        }))
        .collect()
}

/// A pass's value with the proximity bias of [`choose_kick`].
fn biased_pass_value(
    ball: Vec2,
    receiver: Vec2,
    goal: Vec2,
    opponents: &[Vec2],
    params: &EvaluationParams,
    pass_bias: f64,
) -> f64 {
    let nearer = ((ball - goal).norm() - (receiver - goal).norm()) / 1000.0;
    pass_value(ball, receiver, goal, opponents, params) * (1.0 + pass_bias * nearer).max(0.0)
}

impl Kick {
    pub fn value(&self) -> f64 {
        match *self {
            Kick::Shot { value } | Kick::Pass { value, .. } => value,
        }
    }

    /// This kick valued again in the present situation; `None` when its receiver is no
    /// longer among `receivers`.
    pub fn revalued(
        &self,
        ball: Vec2,
        goal: Vec2,
        receivers: &[(usize, Vec2)],
        opponents: &[Vec2],
        params: &EvaluationParams,
        pass_bias: f64,
    ) -> Option<Kick> {
        match *self {
            Kick::Shot { .. } => Some(Kick::Shot {
                value: shot_value(ball, goal, opponents, params),
            }),
            Kick::Pass { to, .. } => {
                receivers
                    .iter()
                    .find(|(n, _)| *n == to)
                    .map(|&(_, at)| Kick::Pass {
                        to,
                        value: biased_pass_value(ball, at, goal, opponents, params, pass_bias),
                    })
            }
        }
    }
}

#[cfg(test)]
mod choice_tests {
    use super::*;

    const P: EvaluationParams = EvaluationParams {
        min_dist: 300.0,
        max_denominator: 800.0,
    };

    #[test]
    fn a_free_shot_beats_a_pass_and_a_blocked_one_does_not() {
        let ball = Vec2::new(0.0, 0.0);
        let goal = Vec2::new(1370.0, 0.0);
        let receiver = [(3usize, Vec2::new(700.0, 500.0))];
        // Nobody in the way: shoot (a pass can only tie at best, before the bias).
        assert!(matches!(
            choose_kick(ball, goal, &receiver, &[], &P, 0.0),
            Kick::Shot { .. }
        ));
        // A defender on the shot's line, none on the pass: pass to robot 3.
        let defender = [Vec2::new(900.0, 30.0)];
        match choose_kick(ball, goal, &receiver, &defender, &P, 0.0) {
            Kick::Pass { to, value } => {
                assert_eq!(to, 3);
                assert!(value > shot_value(ball, goal, &defender, &P));
            }
            other => panic!("{other:?}"),
        }
    }
}
