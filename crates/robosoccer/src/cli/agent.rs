//! `robosoccer agent`: one robot's brain as its own process, playing through a command
//! server.

use super::args::{field_names, field_profile, team_color, team_colors, TeamArgs};
use super::fail;
use clap::Args;
use engine::agents::{self, AgentSpec};
use std::net::SocketAddr;
use std::process::ExitCode;

#[derive(Args)]
pub struct AgentArgs {
    /// The command server.
    #[arg(long, default_value = "127.0.0.1:10400")]
    server: SocketAddr,
    #[arg(long, value_parser = team_colors())]
    team: String,
    /// The robot's number in its team.
    #[arg(long)]
    robot: u8,
    #[command(flatten)]
    brain: TeamArgs,
    #[arg(long, default_value = "robocup97", value_parser = field_names())]
    field: String,
}

pub fn run(args: AgentArgs) -> ExitCode {
    let Ok(hex) = std::env::var(agents::KEY_VARIABLE) else {
        return fail(
            format!(
                "the team's key (hex) must be in the {} environment variable",
                agents::KEY_VARIABLE
            ),
            2,
        );
    };
    let key = match agents::parse_key(&hex) {
        Ok(key) => key,
        Err(e) => return fail(e, 2),
    };
    let field = match field_profile(&args.field) {
        Ok(f) => f,
        Err(e) => return fail(e, 2),
    };
    let options = match args.brain.options() {
        Ok(options) => options,
        Err(e) => return fail(e, 2),
    };
    let spec = AgentSpec {
        robot: field::RobotId::new(team_color(&args.team), args.robot),
        team_name: args.brain.team_name,
        field,
        options,
    };
    match agents::run_agent(args.server, &spec, key) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => fail(e, 2),
    }
}
