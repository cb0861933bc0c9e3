//! Where our robots stand for a VSSReferee restart (the answer to KICKOFF, PENALTY_KICK,
//! GOAL_KICK and FREE_BALL), as the VSS rules want them: the kicker behind the ball facing
//! the opponents' goal, the goalkeeper (robot 0, as in the paper's team) on its goal line,
//! everyone else in the places the rules leave free (own half at kick-offs, away from the
//! penalty, outside the ball's reach at a free ball).

use field::{Pose, Profile, Vec2};
use std::f64::consts::FRAC_PI_2;
use vss::{Color, Foul, Quadrant};

/// A restart the referee called.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Restart {
    pub foul: Foul,
    /// Whether it was awarded to our team (false for FREE_BALL, which is nobody's).
    pub ours: bool,
    pub quadrant: Quadrant,
}

impl Restart {
    /// The restart a referee command calls for `our` team, `None` for STOP, HALT, GAME_ON
    /// (and FREE_KICK, which VSSReferee does not call).
    pub fn of(command: &vss::VssRefCommand, our: Color) -> Option<Restart> {
        let foul = command.foul();
        matches!(
            foul,
            Foul::Kickoff | Foul::PenaltyKick | Foul::GoalKick | Foul::FreeBall
        )
        .then(|| Restart {
            foul,
            ours: command.teamcolor() == our,
            quadrant: command.foul_quadrant(),
        })
    }
}

/// The free-ball mark of a quadrant (1 is +x +y, then anticlockwise), mm. The VSS rules
/// put it 375 mm from the goal line and 250 mm from the side line on the 3 v 3 field,
/// 550 mm and 300 mm on the 5 v 5 one (the bigger field).
pub fn free_ball_mark(quadrant: Quadrant, profile: &Profile) -> Vec2 {
    let f = profile.field;
    let (from_goal_line, from_side_line) = if f.length < 2000.0 {
        (375.0, 250.0)
    } else {
        (550.0, 300.0)
    };
    let (x, y) = (
        f.half_length() - from_goal_line,
        f.half_width() - from_side_line,
    );
    match quadrant {
        Quadrant::Quadrant1 | Quadrant::NoQuadrant => Vec2::new(x, y),
        Quadrant::Quadrant2 => Vec2::new(-x, y),
        Quadrant::Quadrant3 => Vec2::new(-x, -y),
        Quadrant::Quadrant4 => Vec2::new(x, -y),
    }
}

/// Poses (mm, radians, field coordinates) for our `count` robots at `restart`, for a team
/// that attacks the end `attack_sign` (+1: the +x goal).
pub fn placement(restart: Restart, count: usize, attack_sign: f64, profile: &Profile) -> Vec<Pose> {
    let f = profile.field;
    let (hl, hw) = (f.half_length(), f.half_width());
    let body = profile.frames.player.length();
    let behind_ball = profile.ball.radius() + body / 2.0 + 15.0;
    // Worked out as if we attacked +x, mirrored at the end.
    let goalkeeper = Pose::new(-hl + body / 2.0 + 10.0, 0.0, FRAC_PI_2);
    let mut poses = vec![goalkeeper];
    // Who else stands where: the kicker (if any) first, then a line of the others.
    let (kicker, others_x): (Option<Pose>, f64) = match (restart.foul, restart.ours) {
        (Foul::Kickoff, true) => (
            Some(Pose::new(-behind_ball, 0.0, 0.0)),
            -f.center_circle_radius - body,
        ),
        (Foul::Kickoff, false) => (None, -f.center_circle_radius - body),
        (Foul::PenaltyKick, true) => {
            let mark = hl - vss::convert::PENALTY_POINT;
            (Some(Pose::new(mark - behind_ball, 0.0, 0.0)), -body)
        }
        // Theirs: our goalkeeper on the line, the others in the far half.
        (Foul::PenaltyKick, false) => (None, body),
        (Foul::GoalKick, true) => (None, -hl * 0.4),
        (Foul::GoalKick, false) => (None, -body),
        (Foul::FreeBall, _) => {
            let mark = free_ball_mark(restart.quadrant, profile);
            let mark = Vec2::new(mark.x * attack_sign, mark.y);
            // One robot 200 mm behind the ball on our side; the others out of its way.
            (
                Some(Pose::new(mark.x - 200.0, mark.y, 0.0)),
                (mark.x - 450.0).max(-hl * 0.5),
            )
        }
        _ => (None, -hl * 0.5),
    };
    if restart.foul == Foul::GoalKick && restart.ours {
        // Our goalkeeper takes it from inside the goal area, facing up the field.
        poses[0] = Pose::new(-hl + f.goal_area_depth / 2.0, 0.0, 0.0);
    }
    if let Some(k) = kicker {
        poses.push(k);
    }
    let rest = count.saturating_sub(poses.len());
    let usable = f.width - 2.0 * body;
    let ball = match restart.foul {
        Foul::FreeBall => {
            let mark = free_ball_mark(restart.quadrant, profile);
            Some(Vec2::new(mark.x * attack_sign, mark.y))
        }
        _ => None,
    };
    for i in 0..rest {
        let y = -usable / 2.0 + usable * (i as f64 + 0.5) / rest as f64;
        let mut at = Vec2::new(others_x, y.clamp(-hw + body, hw - body));
        // Out of the ball's way: across the field from it.
        if ball.is_some_and(|b| (at - b).norm() < 300.0) {
            at.y = -at.y;
        }
        poses.push(Pose::new(at.x, at.y, 0.0));
    }
    poses.truncate(count);
    poses.into_iter().map(|p| towards(p, attack_sign)).collect()
}

/// A kick-off line-up from the team's own kick-off spots (attacking +x: where the team
/// stands at kick-offs in our simulator, which covers the centre lane when receiving), if
/// they keep the rules: `count` spots, all on the field in our half, and none in the
/// centre circle but our kicker's at our own kick-off. `None` otherwise, and
/// [`placement`] serves.
pub fn kickoff_from_spots(
    spots: &[Pose],
    ours: bool,
    count: usize,
    attack_sign: f64,
    profile: &Profile,
) -> Option<Vec<Pose>> {
    let f = profile.field;
    let half_body = profile.frames.player.length() / 2.0;
    let in_circle = spots
        .iter()
        .filter(|p| p.position.norm() < f.center_circle_radius + half_body)
        .count();
    let keeps_rules = spots.len() == count
        && spots
            .iter()
            .all(|p| p.position.x < 0.0 && f.contains(p.position))
        && in_circle <= usize::from(ours);
    keeps_rules.then(|| spots.iter().map(|&p| towards(p, attack_sign)).collect())
}

/// A pose worked out attacking +x, for a team attacking the end `attack_sign`: mirrored
/// through the centre spot along x (the heading turns by pi) for -x.
fn towards(p: Pose, attack_sign: f64) -> Pose {
    if attack_sign >= 0.0 {
        p
    } else {
        let heading = std::f64::consts::PI - p.heading;
        Pose::new(-p.position.x, p.position.y, field::normalize_angle(heading))
    }
}

/// Our placement as VSSReferee wants it (metres; orientation in degrees).
pub fn placement_message(poses: &[Pose], our: Color) -> vss::VssRefPlacement {
    vss::VssRefPlacement {
        world: Some(vss::proto::vss_ref::Frame {
            team_color: our as i32,
            robots: poses
                .iter()
                .enumerate()
                .map(|(n, p)| vss::RefRobot {
                    robot_id: n as u32,
                    x: p.position.x / 1000.0,
                    y: p.position.y / 1000.0,
                    orientation: p.heading.to_degrees(),
                })
                .collect(),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn restart(foul: Foul, ours: bool) -> Restart {
        Restart {
            foul,
            ours,
            quadrant: Quadrant::Quadrant3,
        }
    }

    fn profile() -> Profile {
        field::FieldProfile::Vss3v3.profile()
    }

    #[test]
    fn at_kickoffs_everyone_stays_in_its_half_and_only_the_kicker_in_the_circle() {
        let p = profile();
        for sign in [1.0, -1.0] {
            for ours in [true, false] {
                let poses = placement(restart(Foul::Kickoff, ours), 3, sign, &p);
                assert_eq!(poses.len(), 3);
                for (n, pose) in poses.iter().enumerate() {
                    assert!(pose.position.x * sign < 0.0, "{n} {pose:?} sign {sign}");
                    assert!(p.field.contains(pose.position));
                    let in_circle = pose.position.norm() < p.field.center_circle_radius;
                    assert_eq!(in_circle, ours && n == 1, "{n} {pose:?}");
                }
            }
        }
    }

    #[test]
    fn kick_offs_use_the_teams_own_spots_where_they_keep_the_rules() {
        let p = profile();
        let spots = [
            Pose::new(-700.0, 0.0, 0.0),
            Pose::new(-380.0, 0.0, 0.0),
            Pose::new(-250.0, 0.0, 0.0),
        ];
        // Receiving, mirrored for a team attacking -x: the centre lane covered twice.
        let poses = kickoff_from_spots(&spots, false, 3, -1.0, &p).unwrap();
        assert_eq!(poses[1].position, Vec2::new(380.0, 0.0));
        assert!(
            poses[2].heading.cos() < -0.99,
            "faces the ball at -x: {poses:?}"
        );
        // Our kicker alone may stand in the circle, and only at our kick-off.
        let mut kicking = spots;
        kicking[2] = Pose::new(-70.0, 0.0, 0.0);
        assert!(kickoff_from_spots(&kicking, true, 3, 1.0, &p).is_some());
        assert!(kickoff_from_spots(&kicking, false, 3, 1.0, &p).is_none());
        kicking[1] = Pose::new(-100.0, 50.0, 0.0);
        assert!(kickoff_from_spots(&kicking, true, 3, 1.0, &p).is_none());
        // Over the half-way line, off the field or the wrong count: not used.
        let over = [spots[0], spots[1], Pose::new(30.0, 300.0, 0.0)];
        assert!(kickoff_from_spots(&over, false, 3, 1.0, &p).is_none());
        let off = [spots[0], spots[1], Pose::new(-300.0, 900.0, 0.0)];
        assert!(kickoff_from_spots(&off, false, 3, 1.0, &p).is_none());
        assert!(kickoff_from_spots(&spots[..2], false, 3, 1.0, &p).is_none());
    }

    #[test]
    fn our_penalty_kicker_faces_their_goal_behind_the_mark() {
        let p = profile();
        let poses = placement(restart(Foul::PenaltyKick, true), 3, -1.0, &p);
        let mark = -(p.field.half_length() - vss::convert::PENALTY_POINT);
        let kicker = poses[1];
        assert!(
            kicker.position.x > mark && kicker.position.x - mark < 100.0,
            "{kicker:?}"
        );
        assert!(kicker.heading.cos() < -0.99, "faces -x: {kicker:?}");
        // Theirs: our goalkeeper on our line, the others in the far half.
        let poses = placement(restart(Foul::PenaltyKick, false), 3, 1.0, &p);
        assert!(poses[0].position.x < -p.field.half_length() + 60.0);
        assert!(poses[1..].iter().all(|q| q.position.x > 0.0));
    }

    #[test]
    fn at_a_free_ball_our_robot_stands_200_mm_behind_the_mark_on_our_side() {
        let p = profile();
        for sign in [1.0, -1.0] {
            let poses = placement(restart(Foul::FreeBall, false), 3, sign, &p);
            let mark = free_ball_mark(Quadrant::Quadrant3, &p);
            assert!(mark.x < 0.0 && mark.y < 0.0);
            let gap = mark - poses[1].position;
            assert!((gap.norm() - 200.0).abs() < 1e-6);
            assert!(gap.x * sign > 0.0, "on our side of the ball");
            for q in &poses[2..] {
                assert!((q.position - mark).norm() > 300.0);
            }
        }
    }

    #[test]
    fn the_message_is_in_metres_and_degrees() {
        let m = placement_message(&[Pose::new(-700.0, 100.0, FRAC_PI_2)], Color::Yellow);
        let world = m.world.unwrap();
        assert_eq!(world.team_color(), Color::Yellow);
        assert_eq!(world.robots[0].x, -0.7);
        assert!((world.robots[0].orientation - 90.0).abs() < 1e-9);
    }

    #[test]
    fn stop_and_game_on_are_no_restarts() {
        let mut c = vss::VssRefCommand {
            foul: Foul::GameOn as i32,
            ..Default::default()
        };
        assert!(Restart::of(&c, Color::Blue).is_none());
        c.foul = Foul::Kickoff as i32;
        c.teamcolor = Color::Yellow as i32;
        assert_eq!(Restart::of(&c, Color::Blue).map(|r| r.ours), Some(false));
        assert_eq!(Restart::of(&c, Color::Yellow).map(|r| r.ours), Some(true));
    }
}
