//! The world model: the one type every agent reads, from its own team's point of view.

use field::{Field, RobotId, TeamColor, Vec2, WorldState};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BallEstimate {
    pub position: Vec2,
    /// mm/s.
    pub velocity: Vec2,
}

impl BallEstimate {
    /// Where the ball will be `dt` seconds from now if it keeps its velocity.
    pub fn predict(&self, dt: f64) -> Vec2 {
        self.position + self.velocity * dt
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RobotEstimate {
    pub id: RobotId,
    pub position: Vec2,
    /// Known for robots with a patch (ours); `None` for opponents.
    pub heading: Option<f64>,
    /// mm/s.
    pub velocity: Vec2,
    /// 1 when seen in this frame, falling while the robot goes unseen.
    pub confidence: f64,
}

/// One team's estimate of the field at one instant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WorldModel {
    pub t: f64,
    pub field: Field,
    pub team: TeamColor,
    /// +1 when the team attacks the goal at +x, -1 otherwise.
    pub attack_sign: f64,
    pub ball: Option<BallEstimate>,
    /// Our robots, in number order.
    pub ours: Vec<RobotEstimate>,
    pub opponents: Vec<RobotEstimate>,
}

impl WorldModel {
    /// The model a team would build from perfect perception: the exact state, with the
    /// opponents' headings withheld as a vision system without their patches would.
    pub fn from_truth(
        state: &WorldState,
        field: &Field,
        team: TeamColor,
        attack_sign: f64,
    ) -> WorldModel {
        let estimate = |r: &field::RobotState| RobotEstimate {
            id: r.id,
            position: r.pose.position,
            heading: (r.id.team == team).then_some(r.pose.heading),
            velocity: r.velocity,
            confidence: 1.0,
        };
        WorldModel {
            t: state.t,
            field: *field,
            team,
            attack_sign,
            ball: Some(BallEstimate {
                position: state.ball.position,
                velocity: state.ball.velocity,
            }),
            ours: state
                .robots
                .iter()
                .filter(|r| r.id.team == team)
                .map(estimate)
                .collect(),
            opponents: state
                .robots
                .iter()
                .filter(|r| r.id.team != team)
                .map(estimate)
                .collect(),
        }
    }

    /// Our robot number `number`.
    pub fn robot(&self, number: u8) -> Option<&RobotEstimate> {
        self.ours.iter().find(|r| r.id.number == number)
    }

    /// Centre of the goal we attack.
    pub fn opponent_goal(&self) -> Vec2 {
        self.field.goal_center(self.attack_sign)
    }

    /// Centre of the goal we defend.
    pub fn own_goal(&self) -> Vec2 {
        self.field.goal_center(-self.attack_sign)
    }

    /// Every robot on the field but `except`.
    pub fn others(&self, except: RobotId) -> impl Iterator<Item = &RobotEstimate> {
        self.ours
            .iter()
            .chain(self.opponents.iter())
            .filter(move |r| r.id != except)
    }
}
