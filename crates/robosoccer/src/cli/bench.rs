//! `robosoccer bench`: speed figures of the whole loop and of its parts.

use super::args::FixtureArgs;
use super::fail;
use clap::Args;
use engine::Perception;
use std::process::ExitCode;
use tools::bench;
use tracking::Association;

/// The speed figures are of chaser against chaser unless told otherwise: the cheapest
/// brains, so that the figures are of the loop itself.
#[derive(Args)]
#[command(
    mut_arg("home", |a| a.default_value("chaser")),
    mut_arg("away", |a| a.default_value("chaser"))
)]
pub struct BenchArgs {
    #[command(flatten)]
    fixture: FixtureArgs,
    /// Instead of speed: identity swaps per match for each association method at
    /// 5, 20 and 40 % missed detections.
    #[arg(long)]
    association: bool,
    /// Instead of matches: the cost of vision (and of rendering) per camera frame.
    #[arg(long, conflicts_with = "association")]
    vision: bool,
    /// Instead of matches: the cost of one robot's control decision (avoidance among 9
    /// others, control law, limits).
    #[arg(long, conflicts_with_all = ["association", "vision"])]
    skills: bool,
    /// Instead of matches: the cost of the whole home team's decision for one frame
    /// (five brains: roles, modes, pass and shot evaluation, skills).
    #[arg(long, conflicts_with_all = ["association", "vision", "skills"])]
    team: bool,
    /// Instead of matches: the command server's throughput on loopback and the radio
    /// link's command rate for five robots.
    #[arg(long, conflicts_with_all = ["association", "vision", "skills", "team"])]
    server: bool,
    /// Only the whole matches, in truth, detections and camera modes.
    #[arg(long, conflicts_with_all = ["association", "vision", "skills", "team", "server"])]
    matches: bool,
    /// Print JSON: one object per mode, or with no part named, one object with every
    /// figure.
    #[arg(long)]
    json: bool,
}

const MODES: [Perception; 3] = [
    Perception::Truth,
    Perception::Detections,
    Perception::Camera,
];

fn match_line(r: &bench::BenchResult) -> String {
    format!(
        "{:<10} {} vs {}: {:.0} s simulated in {:.3} s: {:.0} simulated s per wall s ({:.3} s per 600 s match)",
        r.perception, r.home, r.away, r.sim_time_s, r.wall_time_s, r.speed, r.wall_s_per_600s_match
    )
}

fn vision_line(r: &bench::VisionBench) -> String {
    format!(
        "vision: {:.3} ms per 640x480 frame ({:.0} frames/s, {:.1}x reading the frame once); reading the frame once: {:.3} ms; rendering: {:.3} ms ({:.1}x reading it once, {:.1}x vision; an empty field, noise and specks alone: {:.3} ms)",
        r.vision_ms,
        1000.0 / r.vision_ms,
        r.vision_ms / r.read_once_ms,
        r.read_once_ms,
        r.render_ms,
        r.render_ms / r.read_once_ms,
        r.render_ms / r.vision_ms,
        r.render_empty_ms
    )
}

fn skills_line(r: &bench::SkillBench) -> String {
    format!(
        "skills: {:.3} us per control decision (avoidance among 9 robots), over {} decisions",
        r.decision_us, r.decisions
    )
}

fn team_line(r: &bench::TeamBench) -> String {
    format!(
        "team {}: {:.2} us per frame for all five brains, over {} frames",
        r.team, r.frame_us, r.frames
    )
}

fn server_line(r: &bench::ServerBench) -> String {
    format!(
        "command server: {:.0} commands/s admitted on loopback ({} commands); radio at 40 kbit/s, 5 robots: {:.0} commands/s per robot addressed, {:.0} broadcast; 30 per robot {}",
        r.commands_per_s,
        r.commands,
        r.radio_rate_addressed,
        r.radio_rate_broadcast,
        if r.thirty_per_robot_fit { "fit" } else { "do not fit" }
    )
}

/// Every speed figure of one run, for `bench --json` with no part named.
#[derive(serde::Serialize)]
struct AllFigures {
    matches: Vec<bench::BenchResult>,
    vision: bench::VisionBench,
    skills: bench::SkillBench,
    team: bench::TeamBench,
    server: bench::ServerBench,
}

/// Every figure: the matches in each perception mode, vision and rendering against one
/// read of the frame, one control decision, the CMUnited team's frame, the command server.
fn all_figures(config: &engine::MatchConfig, json: bool) -> ExitCode {
    let matches = match bench::run(config, &MODES) {
        Ok(results) => results,
        Err(e) => return fail(e, 2),
    };
    if !json {
        matches.iter().for_each(|r| println!("{}", match_line(r)));
    }
    let vision = bench::vision(100, 10, config.seed);
    let skills = bench::skills(1_000_000, config.seed);
    if !json {
        println!("{}", vision_line(&vision));
        println!("{}", skills_line(&skills));
    }
    let team = match bench::team("cmunited", 100_000, config.seed) {
        Ok(r) => r,
        Err(e) => return fail(e, 2),
    };
    if !json {
        println!("{}", team_line(&team));
    }
    let server = match bench::server(200_000) {
        Ok(r) => r,
        Err(e) => return fail(e, 2),
    };
    if json {
        let all = AllFigures {
            matches,
            vision,
            skills,
            team,
            server,
        };
        println!("{}", serde_json::to_string(&all).unwrap_or_default());
    } else {
        println!("{}", server_line(&server));
    }
    ExitCode::SUCCESS
}

/// Prints `value` as JSON, or the text `line` makes of it.
fn show<T: serde::Serialize>(value: &T, json: bool, line: impl FnOnce(&T) -> String) {
    if json {
        println!("{}", serde_json::to_string(value).unwrap_or_default());
    } else {
        println!("{}", line(value));
    }
}

pub fn run(args: BenchArgs) -> ExitCode {
    let config = args.fixture.config();
    let json = args.json;
    if args.server {
        return match bench::server(200_000) {
            Ok(r) => {
                show(&r, json, server_line);
                ExitCode::SUCCESS
            }
            Err(e) => fail(e, 2),
        };
    }
    if args.team {
        return match bench::team(&config.home, 100_000, config.seed) {
            Ok(r) => {
                show(&r, json, team_line);
                ExitCode::SUCCESS
            }
            Err(e) => fail(e, 2),
        };
    }
    if args.skills {
        let r = bench::skills(1_000_000, config.seed);
        show(&r, json, skills_line);
        return ExitCode::SUCCESS;
    }
    if args.vision {
        let r = bench::vision(100, 10, config.seed);
        show(&r, json, vision_line);
        return ExitCode::SUCCESS;
    }
    if args.association {
        let methods = [
            Association::Greedy,
            Association::Gated,
            Association::Optimal,
        ];
        return match bench::association(&config, &methods, &[0.05, 0.2, 0.4]) {
            Ok(results) => {
                if !json {
                    println!(
                        "{:<8} {:>6} {:>6} {:>14}",
                        "method", "missed", "swaps", "robot-frames off"
                    );
                }
                for r in results {
                    show(&r, json, |r| {
                        format!(
                            "{:<8} {:>5.0}% {:>6} {:>13.2}%",
                            r.association,
                            100.0 * r.miss_rate,
                            r.swaps,
                            100.0 * r.wrong_robot_share
                        )
                    });
                }
                ExitCode::SUCCESS
            }
            Err(e) => fail(e, 2),
        };
    }
    if !args.matches {
        return all_figures(&config, json);
    }
    match bench::run(&config, &MODES) {
        Ok(results) => {
            for r in results {
                show(&r, json, match_line);
            }
            ExitCode::SUCCESS
        }
        Err(e) => fail(e, 2),
    }
}
