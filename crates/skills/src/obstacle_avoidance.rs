//! Obstacle avoidance through dynamic intermediate targets (paper section 4.1, Figure 5).
//!
//! The robot looks ahead along the line to its target (line a) for the first obstacle
//! within a distance of itself and of that line. If there is one, it aims at an
//! intermediate target to the side of the obstacle and slightly beyond it, going round
//! the short way unless that side is off the field. Called every frame, the line is
//! recomputed from wherever the robot is, so the robot keeps re-planning as obstacles
//! move; an intermediate target blocked in turn gets its own intermediate target.

use field::{Field, Vec2};
use serde::{Deserialize, Serialize};

/// Something to keep clear of: a robot, seen as a disc.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Obstacle {
    pub position: Vec2,
    pub radius: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AvoidanceParams {
    /// Obstacles farther ahead than this are not looked at yet, mm.
    pub look_ahead: f64,
    /// Room kept between the robot's and the obstacle's edges, mm.
    pub clearance: f64,
    /// How far beyond the obstacle (along the line) the intermediate target lies, mm.
    pub beyond: f64,
    /// Intermediate targets are kept this far inside the field lines, mm.
    pub field_margin: f64,
}

impl Default for AvoidanceParams {
    fn default() -> Self {
        AvoidanceParams {
            look_ahead: 700.0,
            clearance: 80.0,
            beyond: 60.0,
            field_margin: 80.0,
        }
    }
}

/// Where to aim now to reach `target` from `me` (a robot of `my_radius`) without running
/// into `obstacles`: `target` itself when the way is clear.
pub fn intermediate_target(
    me: Vec2,
    my_radius: f64,
    target: Vec2,
    obstacles: &[Obstacle],
    field: &Field,
    params: &AvoidanceParams,
) -> Vec2 {
    Avoider::default().intermediate_target(me, my_radius, target, obstacles, field, params)
}

/// Obstacle avoidance with a memory of the side chosen round the obstacle in the way, so
/// that a robot passing an obstacle head-on does not dither between its two sides as the
/// short way flips from frame to frame.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Avoider {
    /// The obstacle last stepped round (where it was), and on which side (+1 left).
    committed: Option<(Vec2, f64)>,
}

impl Avoider {
    pub fn intermediate_target(
        &mut self,
        me: Vec2,
        my_radius: f64,
        target: Vec2,
        obstacles: &[Obstacle],
        field: &Field,
        params: &AvoidanceParams,
    ) -> Vec2 {
        let Some(first) = first_in_the_way(me, my_radius, target, obstacles, params) else {
            self.committed = None;
            return target;
        };
        // The same obstacle as before (it may have moved a little): keep the side.
        let side = match self.committed {
            Some((was, side)) if (was - first.position).norm() < 100.0 => side,
            _ => short_side(me, target, first),
        };
        self.committed = Some((first.position, side));
        let aim = side_step_on(me, my_radius, target, first, side, field, params);
        intermediate_target_from(me, my_radius, aim, obstacles, &[first], field, params)
    }
}

fn short_side(me: Vec2, target: Vec2, o: Obstacle) -> f64 {
    let dir = (target - me).normalize();
    let left = Vec2::new(-dir.y, dir.x);
    // The short way round: to the side of the line the obstacle's centre is not on.
    if (o.position - me).dot(&left) > 0.0 {
        -1.0
    } else {
        1.0
    }
}

fn intermediate_target_from(
    me: Vec2,
    my_radius: f64,
    target: Vec2,
    obstacles: &[Obstacle],
    passed: &[Obstacle],
    field: &Field,
    params: &AvoidanceParams,
) -> Vec2 {
    let mut aim = target;
    let mut passed: Vec<Obstacle> = passed.to_vec();
    // An intermediate target may itself be blocked by another obstacle: look again
    // towards it, a few times (the way to a side step always grazes its own obstacle).
    for _ in 0..3 {
        let others: Vec<Obstacle> = obstacles
            .iter()
            .filter(|o| !passed.contains(o))
            .copied()
            .collect();
        match first_in_the_way(me, my_radius, aim, &others, params) {
            Some(o) => {
                aim = side_step(me, my_radius, aim, o, field, params);
                passed.push(o);
            }
            None => return aim,
        }
    }
    aim
}

/// The nearest obstacle that the straight way from `me` to `target` would run into.
fn first_in_the_way(
    me: Vec2,
    my_radius: f64,
    target: Vec2,
    obstacles: &[Obstacle],
    params: &AvoidanceParams,
) -> Option<Obstacle> {
    let line = target - me;
    let length = line.norm();
    if length < 1e-6 {
        return None;
    }
    let dir = line / length;
    obstacles
        .iter()
        .filter_map(|o| {
            let rel = o.position - me;
            let along = rel.dot(&dir);
            let across = (rel - dir * along).norm();
            let reach = o.radius + my_radius + params.clearance;
            // In front (or still beside the robot), before the target, close to the line.
            let ahead = along > -0.5 * reach && along < length.min(params.look_ahead) + o.radius;
            (ahead && across < reach).then_some((along, *o))
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, o)| o)
}

fn side_step(
    me: Vec2,
    my_radius: f64,
    target: Vec2,
    o: Obstacle,
    field: &Field,
    params: &AvoidanceParams,
) -> Vec2 {
    side_step_on(
        me,
        my_radius,
        target,
        o,
        short_side(me, target, o),
        field,
        params,
    )
}

/// To the `side` (+1 left of the line, -1 right) of obstacle `o` and slightly beyond it;
/// the other side if that one is off the field. The point lies on the tangent from the
/// robot to the obstacle's keep-clear circle, so the straight way to it stays clear too.
fn side_step_on(
    me: Vec2,
    my_radius: f64,
    target: Vec2,
    o: Obstacle,
    side: f64,
    field: &Field,
    params: &AvoidanceParams,
) -> Vec2 {
    let _ = target;
    let reach = o.radius + my_radius + params.clearance;
    let rel = o.position - me;
    let d = rel.norm();
    let candidate = |side: f64| {
        if d <= reach * 1.02 {
            // Already too close to pass by the tangent: sidle away, a little forward.
            let left = Vec2::new(-rel.y, rel.x) / d.max(1e-9);
            me + left * (side * 120.0) - rel / d.max(1e-9) * 40.0
        } else {
            let tangent = (reach / d).asin();
            let angle = rel.y.atan2(rel.x) + side * tangent;
            me + field::geometry::unit(angle) * ((d * d - reach * reach).sqrt() + params.beyond)
        }
    };
    let inside = |p: Vec2| {
        p.x.abs() <= field.half_length() - params.field_margin
            && p.y.abs() <= field.half_width() - params.field_margin
    };
    let first = candidate(side);
    if inside(first) {
        first
    } else {
        let other = candidate(-side);
        if inside(other) {
            other
        } else {
            first
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use field::FieldProfile;

    fn field() -> Field {
        FieldProfile::Robocup97.profile().field
    }

    #[test]
    fn a_clear_way_keeps_the_target() {
        let target = Vec2::new(500.0, 0.0);
        let far = Obstacle {
            position: Vec2::new(200.0, 400.0),
            radius: 85.0,
        };
        assert_eq!(
            intermediate_target(
                Vec2::zeros(),
                85.0,
                target,
                &[far],
                &field(),
                &AvoidanceParams::default()
            ),
            target
        );
    }

    #[test]
    fn an_obstacle_in_the_way_is_passed_the_short_way_round() {
        // The obstacle sits slightly left of the line: pass on the right.
        let o = Obstacle {
            position: Vec2::new(300.0, 20.0),
            radius: 85.0,
        };
        let aim = intermediate_target(
            Vec2::zeros(),
            85.0,
            Vec2::new(800.0, 0.0),
            &[o],
            &field(),
            &AvoidanceParams::default(),
        );
        assert!(aim.y < -100.0, "{aim:?}");
        // The straight way to it keeps clear of the obstacle.
        let reach = 85.0 + 85.0 + AvoidanceParams::default().clearance;
        let gap = field::geometry::distance_to_segment(o.position, Vec2::zeros(), aim);
        assert!(gap >= reach - 1e-6, "{gap}");
    }

    #[test]
    fn at_the_field_edge_it_goes_round_the_other_way() {
        let f = field();
        let y = -f.half_width() + 120.0;
        // The short way would be towards the wall.
        let o = Obstacle {
            position: Vec2::new(300.0, y + 20.0),
            radius: 85.0,
        };
        let aim = intermediate_target(
            Vec2::new(0.0, y),
            85.0,
            Vec2::new(800.0, y),
            &[o],
            &f,
            &AvoidanceParams::default(),
        );
        assert!(aim.y > y, "{aim:?}");
    }
}
