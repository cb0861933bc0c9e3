//! Checking a tracker against the truth: how often a robot's identity goes to another
//! robot (a swap) and how long robots are lost. For simulations, where the truth is known.

use crate::world_model::WorldModel;
use field::WorldState;
use serde::Serialize;

/// An estimate this far (mm) from its own robot is wrong: on another robot it is a swap,
/// on none it is lost.
const WRONG: f64 = 100.0;

/// Running counts for one team's world models. A swap is counted when an estimate
/// matched in this frame stands more than 100 mm from its own robot and within 50 mm
/// of another robot of the same team.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct IdentityAudit {
    /// Times an estimate moved onto another robot of the same team.
    pub swaps: u32,
    /// Robot-frames in which an estimate was more than 100 mm from its own robot.
    pub wrong_robot_frames: u64,
    pub robot_frames: u64,
    #[serde(skip)]
    swapped: Vec<(field::RobotId, bool)>,
}

impl IdentityAudit {
    /// Compares `model` with `truth` at the same instant.
    pub fn observe(&mut self, model: &WorldModel, truth: &WorldState) {
        for estimate in model.ours.iter().chain(&model.opponents) {
            let Some(own) = truth.robot(estimate.id) else {
                continue;
            };
            self.robot_frames += 1;
            let off = (estimate.position - own.pose.position).norm();
            // A swap is a match to another robot's detection (a lost robot coasting past
            // another is not one).
            let matched = estimate.confidence >= 1.0;
            let on_other = matched
                && off > WRONG
                && truth.robots.iter().any(|r| {
                    r.id != estimate.id
                        && r.id.team == estimate.id.team
                        && (estimate.position - r.pose.position).norm() < WRONG / 2.0
                });
            if off > WRONG {
                self.wrong_robot_frames += 1;
            }
            let entry = match self.swapped.iter_mut().find(|(id, _)| *id == estimate.id) {
                Some(entry) => entry,
                None => {
                    self.swapped.push((estimate.id, false));
                    self.swapped.last_mut().expect("just pushed")
                }
            };
            if on_other && !entry.1 {
                self.swaps += 1;
            }
            entry.1 = on_other || (entry.1 && off > WRONG);
        }
    }
}
