//! `robosoccer tune`: CMA-ES over the locker-room agreement (crate `tune`), with a
//! progress bar; `--shard I/N` plays one shard of the next generation, `--merge` adds a
//! generation's shards up.

use super::args::{load_agreement, parse_duration, parse_positive, parse_seed, MatchOptions};
use super::{fail, games_bar};
use clap::builder::PossibleValuesParser;
use clap::Args;
use engine::tournament::{Shard, Standing};
use engine::MatchConfig;
use indicatif::ProgressBar;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use tune::files;
use tune::{SearchSpace, Setup, Step, TuneState, Tuner};

#[derive(Args)]
pub struct TuneArgs {
    /// The search space: a TOML file of `[[param]]` tables (key, min, max), each naming a
    /// number of the agreement (docs/tune.md).
    #[arg(long, value_name = "FILE")]
    space: PathBuf,
    /// Where the tune keeps its state, parts, best agreement, curve and final report;
    /// running again in it resumes.
    #[arg(long, value_name = "DIR", default_value = "tune")]
    dir: PathBuf,
    /// Opponents each candidate plays, comma-separated (`cmunited`: the base agreement).
    #[arg(long, default_value = "chaser", value_delimiter = ',', value_parser = PossibleValuesParser::new(team::TEAM_NAMES))]
    against: Vec<String>,
    /// Games per candidate and opponent in each generation.
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u64).range(1..))]
    games: u64,
    /// Generations (CMA-ES may stop itself sooner).
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u64).range(1..))]
    generations: u64,
    /// Candidates a generation (default: CMA-ES's 4 + 3 ln n for n numbers).
    #[arg(long, value_parser = clap::value_parser!(u64).range(2..))]
    population: Option<u64>,
    /// The first step size, as a fraction of each number's range.
    #[arg(long, default_value_t = 0.3, value_parser = parse_positive)]
    sigma: f64,
    /// Seed of the search and of the first game; generation k plays seeds
    /// SEED + k * GAMES onwards, the final evaluation the seeds after the last generation's.
    #[arg(long, default_value_t = 1, value_parser = parse_seed)]
    seed: u64,
    /// Games of the final evaluation (tuned and base against each opponent, and head to
    /// head); 0 skips it.
    #[arg(long, default_value_t = 100)]
    final_games: u64,
    /// Match length in seconds (default: the profile's, 600).
    #[arg(long, value_name = "SECONDS", value_parser = parse_duration)]
    duration: Option<f64>,
    /// Threads (default: one per core).
    #[arg(long)]
    jobs: Option<usize>,
    /// Play only shard I/N of the next generation (games g % N == I) and write it as a
    /// part into DIR; then `--merge` adds the parts up.
    #[arg(long, value_name = "I/N", value_parser = Shard::parse, conflicts_with = "merge")]
    shard: Option<Shard>,
    /// Add up the parts of the next generation found in DIR, and tell the search.
    #[arg(long)]
    merge: bool,
    #[command(flatten)]
    options: MatchOptions,
}

pub fn run(args: TuneArgs) -> ExitCode {
    let tuner = match tuner(&args) {
        Ok(tuner) => tuner,
        Err(e) => return fail(e, 2),
    };
    if let Err(e) = std::fs::create_dir_all(&args.dir) {
        return fail(format!("cannot make {}: {e}", args.dir.display()), 2);
    }
    let state = match files::read_state(&args.dir)
        .map_err(|e| e.to_string())
        .and_then(|saved| tuner.resume(saved).map_err(|e| e.to_string()))
    {
        Ok(state) => state,
        Err(e) => return fail(e, 2),
    };
    let pool = match rayon::ThreadPoolBuilder::new()
        .num_threads(args.jobs.unwrap_or(0))
        .build()
    {
        Ok(pool) => pool,
        Err(e) => return fail(format!("cannot start threads: {e}"), 2),
    };
    let result = pool.install(|| {
        if let Some(shard) = args.shard {
            play_shard(&tuner, &state, shard, &args.dir)
        } else if args.merge {
            merge(&tuner, state, &args.dir)
        } else {
            tune_here(&tuner, state, &args.dir, args.final_games)
        }
    });
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => fail(e, 1),
    }
}

/// The tuner the flags describe; the error is one line for the user.
fn tuner(args: &TuneArgs) -> Result<Tuner, String> {
    if args.options.away_team_config.is_some() {
        return Err("--away-team-config has no meaning in a tune: cmunited opponents play the base agreement (--team-config)".into());
    }
    let base = match &args.options.team_config {
        Some(path) => load_agreement(path)?,
        None => team::LockerRoom::cmunited97(),
    };
    let text = std::fs::read_to_string(&args.space)
        .map_err(|e| format!("cannot read {}: {e}", args.space.display()))?;
    let space =
        SearchSpace::parse(&text, &base).map_err(|e| format!("{}: {e}", args.space.display()))?;
    let config = args.options.apply(MatchConfig {
        home: "cmunited".into(),
        duration: args.duration,
        ..MatchConfig::default()
    })?;
    let setup = Setup {
        space,
        base,
        opponents: args.against.clone(),
        games: args.games,
        generations: args.generations as usize,
        sigma: args.sigma,
        population: args.population.map(|p| p as usize),
        seed: args.seed,
        play: tune::describe(&config),
    };
    // Refuse a bad first generation (a search that cannot start) before any game.
    let tuner = Tuner::new(setup, config);
    tuner
        .setup
        .settings()
        .and_then(|s| tune::search::replay(&s, &[]).map_err(Into::into))
        .map_err(|e| e.to_string())?;
    Ok(tuner)
}

/// Plays the whole tune here, generation after generation, then the final evaluation.
fn tune_here(
    tuner: &Tuner,
    mut state: TuneState,
    dir: &Path,
    final_games: u64,
) -> Result<(), String> {
    let setup = &tuner.setup;
    let mut bar: Option<ProgressBar> = None;
    loop {
        let step = tuner.step(&state).map_err(|e| e.to_string())?;
        let Step::Play { index, points } = step else {
            break;
        };
        let bar = bar.get_or_insert_with(|| {
            let left = (setup.generations - index) as u64;
            let finals = tuner.final_games(final_games);
            games_bar(left * tuner.games_in(points.len(), Shard::ALL) + finals)
        });
        let part = tuner
            .play_generation(index, &points, Shard::ALL, &|| bar.inc(1))
            .map_err(|e| e.to_string())?;
        tuner
            .tell(&mut state, &[("this run".into(), part)])
            .map_err(|e| e.to_string())?;
        files::save(dir, tuner, &state).map_err(|e| e.to_string())?;
        bar.suspend(|| println!("{}", generation_line(&state)));
    }
    if !state.ended.is_empty() {
        println!("CMA-ES stopped itself: {}", state.ended.join(", "));
    }
    if state.generations.is_empty() {
        return Err("no generation was played".into());
    }
    files::save(dir, tuner, &state).map_err(|e| e.to_string())?;
    println!(
        "wrote {} (the search's mean), {} and {}",
        dir.join(files::BEST).display(),
        dir.join(files::CURVE).display(),
        dir.join(files::STATE).display()
    );
    if final_games == 0 {
        return Ok(());
    }
    let values = tuner.recommended(&state).map_err(|e| e.to_string())?;
    // A resumed tune that has its final evaluation already says it again.
    if let Ok(done) = files::read_json::<tune::FinalEvaluation>(&dir.join(files::FINAL), "") {
        if done.values == values && done.games == final_games && done.seed == setup.final_seed() {
            println!("{}", final_table(&done));
            return Ok(());
        }
    }
    let bar = bar.unwrap_or_else(|| games_bar(tuner.final_games(final_games)));
    let evaluation = tuner
        .evaluate(&values, final_games, &|| bar.inc(1))
        .map_err(|e| e.to_string())?;
    bar.finish_and_clear();
    files::write_final(dir, &evaluation).map_err(|e| e.to_string())?;
    println!("{}", final_table(&evaluation));
    println!("wrote {}", dir.join(files::FINAL).display());
    Ok(())
}

/// Plays one shard of the next generation and writes it as a part.
fn play_shard(tuner: &Tuner, state: &TuneState, shard: Shard, dir: &Path) -> Result<(), String> {
    let Step::Play { index, points } = tuner.step(state).map_err(|e| e.to_string())? else {
        println!(
            "the tune in {} is over ({} generations): nothing to play",
            dir.display(),
            state.generations.len()
        );
        return Ok(());
    };
    let bar = games_bar(tuner.games_in(points.len(), shard));
    let part = tuner
        .play_generation(index, &points, shard, &|| bar.inc(1))
        .map_err(|e| e.to_string())?;
    bar.finish_and_clear();
    let path = dir.join(files::part_name(index, shard.index, shard.count));
    files::write_json(&path, &part).map_err(|e| e.to_string())?;
    println!(
        "wrote {}: generation {} of {}, shard {}/{}",
        path.display(),
        index + 1,
        tuner.setup.generations,
        shard.index,
        shard.count
    );
    Ok(())
}

/// Adds up the parts of the next generation and tells the search.
fn merge(tuner: &Tuner, mut state: TuneState, dir: &Path) -> Result<(), String> {
    let index = state.generations.len();
    let parts = files::read_parts(dir, index).map_err(|e| e.to_string())?;
    tuner.tell(&mut state, &parts).map_err(|e| e.to_string())?;
    files::save(dir, tuner, &state).map_err(|e| e.to_string())?;
    println!("{}", generation_line(&state));
    if !state.ended.is_empty() || state.generations.len() >= tuner.setup.generations {
        println!(
            "the tune is over; {} is the tuned agreement (evaluate it with `robosoccer tune` without --shard, or a tournament with --team-config)",
            dir.join(files::BEST).display()
        );
    }
    Ok(())
}

fn generation_line(state: &TuneState) -> String {
    let Some(g) = state.generations.last() else {
        return String::new();
    };
    let mean = g.scores.iter().sum::<f64>() / g.scores.len().max(1) as f64;
    let best = g.scores.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let refused = g.refused.iter().filter(|r| r.is_some()).count();
    format!(
        "generation {}/{}: candidates {:+.2} on average, best {:+.2}; base agreement {:+.2} (goals a game){}",
        state.generations.len(),
        state.setup.generations,
        mean,
        best,
        g.base_score,
        if refused > 0 {
            format!("; {refused} candidate(s) refused by the agreement's checks")
        } else {
            String::new()
        }
    )
}

fn final_table(e: &tune::FinalEvaluation) -> String {
    let mut out = format!(
        "final evaluation: {} games each, seeds {}..{} (never played while tuning)\n{:<28} {:>13} {:>9} {:>10} {:>17}\n",
        e.games,
        e.seed,
        e.seed + e.games.saturating_sub(1),
        "",
        "won-drawn-lost",
        "score",
        "goal diff",
        "95% interval"
    );
    let row = |name: String, s: &Standing| {
        format!(
            "{:<28} {:>13} {:>9} {:>+10.2} {:>17}\n",
            name,
            format!("{}-{}-{}", s.wins, s.draws, s.losses),
            format!("{}-{}", s.goals_for, s.goals_against),
            s.mean_goal_diff,
            format!("[{:+.2}, {:+.2}]", s.ci95[0], s.ci95[1]),
        )
    };
    for s in &e.tuned {
        if s.away != "cmunited" {
            out += &row(format!("tuned against {}", s.away), s);
        }
    }
    for s in &e.base {
        out += &row(format!("base against {}", s.away), s);
    }
    out += &row("tuned against base".into(), &e.head_to_head);
    out.trim_end().to_string()
}
