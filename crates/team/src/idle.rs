//! The idle team: its robots stay where they are.

use crate::{Brain, Team};
use field::{Profile, RobotCommand};
use tracking::WorldModel;

pub struct Idle;

struct IdleBrain;

impl Brain for IdleBrain {
    fn decide(&mut self, _world: &WorldModel) -> RobotCommand {
        RobotCommand::STOP
    }
}

impl Team for Idle {
    fn name(&self) -> &'static str {
        "idle"
    }

    fn brain(&self, _number: u8, _profile: &Profile) -> Box<dyn Brain> {
        Box::new(IdleBrain)
    }
}
