//! Tournaments: many seeded matches of one team against each of several opponents,
//! played in parallel, summed up as the paper's Table 1 is (wins, goals for and
//! against) with what the paper could not measure on four games: the mean goal
//! difference and its 95 % confidence interval.
//!
//! Game `g` against every opponent is played with seed `seed + g`, so that opponents
//! (and ablations) meet the same situations. A shard `I/N` plays only the games with
//! `g % N == I`; [`merge`] adds shard reports up exactly (they carry the sums, not only
//! the means), so a sweep can be spread over machines by any batch scheduler.

use crate::game::{Match, MatchConfig, MatchError};
use crate::report::MatchReport;
use field::TeamColor;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use sim::MatchEventKind;
use std::fmt::Write;

/// Which games of a tournament this run plays: those with `game % count == index`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    pub index: u64,
    pub count: u64,
}

impl Shard {
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Parses `I/N` with `I < N`.
    pub fn parse(text: &str) -> Result<Shard, String> {
        let bad = || format!("shard must be I/N with 0 <= I < N, not '{text}'");
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let index: u64 = i.trim().parse().map_err(|_| bad())?;
        let count: u64 = n.trim().parse().map_err(|_| bad())?;
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }

    pub fn plays(&self, game: u64) -> bool {
        game % self.count == self.index
    }
}

/// A tournament: `base` says everything about each match but the away team and the
/// seed, which come from `opponents` and `base.seed + game`.
#[derive(Debug, Clone)]
pub struct Tournament {
    pub base: MatchConfig,
    pub opponents: Vec<String>,
    pub games: u64,
    pub shard: Shard,
}

/// One played game, reduced to what the standings need.
#[derive(Debug, Clone, PartialEq)]
pub struct GameResult {
    pub opponent: usize,
    pub seed: u64,
    pub goals_for: u32,
    pub goals_against: u32,
    pub passes_completed: u32,
    pub role_switches: u32,
    pub formation_switches: u32,
    /// The most passes in a row before one of the home team's goals.
    pub most_passes_before_goal: u32,
}

impl GameResult {
    pub fn of(opponent: usize, report: &MatchReport) -> GameResult {
        let home = TeamColor::Blue;
        let (mut role_switches, mut formation_switches, mut most) = (0, 0, 0);
        for event in &report.events {
            match &event.kind {
                MatchEventKind::RoleSwitch { team, .. } if *team == home => role_switches += 1,
                MatchEventKind::FormationSwitch { team, .. } if *team == home => {
                    formation_switches += 1
                }
                MatchEventKind::Goal {
                    team,
                    passes_before,
                    ..
                } if *team == home => most = most.max(*passes_before),
                _ => {}
            }
        }
        GameResult {
            opponent,
            seed: report.seed,
            goals_for: report.score.home,
            goals_against: report.score.away,
            passes_completed: report.stats.home.passes_completed,
            role_switches,
            formation_switches,
            most_passes_before_goal: most,
        }
    }
}

/// The home team's results against one opponent. The `*_sum` fields make shards
/// mergeable exactly.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Standing {
    pub away: String,
    pub games: u64,
    pub wins: u64,
    pub draws: u64,
    pub losses: u64,
    pub goals_for: u64,
    pub goals_against: u64,
    pub mean_goal_diff: f64,
    /// Unbounded (written as nulls) below two games.
    #[serde(with = "interval")]
    pub ci95: [f64; 2],
    pub passes_completed_per_game: f64,
    /// Sum over games of the squared goal difference.
    pub goal_diff_sq_sum: f64,
    pub passes_completed: u64,
    /// Games in which the home team switched roles, formations, completed a pass.
    pub games_with_role_switch: u64,
    pub games_with_formation_switch: u64,
    pub games_with_completed_pass: u64,
    /// Games with a home goal after three or more passes in a row (the paper's "4-way
    /// passing play").
    pub games_with_passing_goal: u64,
}

impl Standing {
    fn empty(away: &str) -> Standing {
        Standing {
            away: away.to_string(),
            games: 0,
            wins: 0,
            draws: 0,
            losses: 0,
            goals_for: 0,
            goals_against: 0,
            mean_goal_diff: 0.0,
            ci95: [0.0, 0.0],
            passes_completed_per_game: 0.0,
            goal_diff_sq_sum: 0.0,
            passes_completed: 0,
            games_with_role_switch: 0,
            games_with_formation_switch: 0,
            games_with_completed_pass: 0,
            games_with_passing_goal: 0,
        }
    }

    fn add(&mut self, g: &GameResult) {
        let diff = g.goals_for as f64 - g.goals_against as f64;
        self.games += 1;
        match g.goals_for.cmp(&g.goals_against) {
            std::cmp::Ordering::Greater => self.wins += 1,
            std::cmp::Ordering::Equal => self.draws += 1,
            std::cmp::Ordering::Less => self.losses += 1,
        }
        self.goals_for += g.goals_for as u64;
        self.goals_against += g.goals_against as u64;
        self.goal_diff_sq_sum += diff * diff;
        self.passes_completed += g.passes_completed as u64;
        self.games_with_role_switch += u64::from(g.role_switches > 0);
        self.games_with_formation_switch += u64::from(g.formation_switches > 0);
        self.games_with_completed_pass += u64::from(g.passes_completed > 0);
        self.games_with_passing_goal += u64::from(g.most_passes_before_goal >= 3);
    }

    fn merge(&mut self, other: &Standing) {
        self.games += other.games;
        self.wins += other.wins;
        self.draws += other.draws;
        self.losses += other.losses;
        self.goals_for += other.goals_for;
        self.goals_against += other.goals_against;
        self.goal_diff_sq_sum += other.goal_diff_sq_sum;
        self.passes_completed += other.passes_completed;
        self.games_with_role_switch += other.games_with_role_switch;
        self.games_with_formation_switch += other.games_with_formation_switch;
        self.games_with_completed_pass += other.games_with_completed_pass;
        self.games_with_passing_goal += other.games_with_passing_goal;
    }

    /// Recomputes the means and the interval from the sums.
    fn finish(&mut self) {
        let n = self.games as f64;
        if self.games == 0 {
            return;
        }
        let mean = (self.goals_for as f64 - self.goals_against as f64) / n;
        self.mean_goal_diff = mean;
        self.passes_completed_per_game = self.passes_completed as f64 / n;
        self.ci95 = if self.games < 2 {
            [f64::NEG_INFINITY, f64::INFINITY]
        } else {
            let variance = ((self.goal_diff_sq_sum - n * mean * mean) / (n - 1.0)).max(0.0);
            let half = student_t_975(self.games - 1) * (variance / n).sqrt();
            [mean - half, mean + half]
        };
    }
}

/// An interval in JSON: an unbounded end (one game has no interval) is `null`, which JSON
/// has instead of infinity; read back as unbounded.
mod interval {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(ci: &[f64; 2], s: S) -> Result<S::Ok, S::Error> {
        ci.map(|end| end.is_finite().then_some(end)).serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
        let [lo, hi] = <[Option<f64>; 2]>::deserialize(d)?;
        Ok([lo.unwrap_or(f64::NEG_INFINITY), hi.unwrap_or(f64::INFINITY)])
    }
}

/// The 97.5 % quantile of Student's t with `df` degrees of freedom (two-sided 95 %).
fn student_t_975(df: u64) -> f64 {
    const TABLE: [f64; 30] = [
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
        2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
        2.052, 2.048, 2.045, 2.042,
    ];
    match df {
        0 => f64::INFINITY,
        1..=30 => TABLE[df as usize - 1],
        31..=60 => 2.042 - (df - 30) as f64 * (2.042 - 2.000) / 30.0,
        61..=120 => 2.000 - (df - 60) as f64 * (2.000 - 1.980) / 60.0,
        _ => 1.960,
    }
}

/// What `robosoccer tournament` prints: the setup, and one standing per opponent.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TournamentReport {
    pub home: String,
    pub home_without: String,
    pub away_without: String,
    pub field: String,
    pub perception: String,
    pub duration_s: f64,
    pub seed: u64,
    /// Games per opponent in the whole tournament (all shards).
    pub games_per_opponent: u64,
    /// The shards this report holds, as `I/N`.
    pub shards: Vec<String>,
    /// The faults struck on the home team in every game (`--faults`), if any.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub faults: String,
    /// The latency of every game (`--latency`), if any.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub latency: String,
    pub results: Vec<Standing>,
}

/// A latency as reports write it: empty for none.
pub(crate) fn latency_spec(latency: sim::Latency) -> String {
    if latency.is_none() {
        String::new()
    } else {
        latency.to_string()
    }
}

/// Plays the tournament, calling `progress` after every game (from any thread).
pub fn play(
    tournament: &Tournament,
    progress: impl Fn() + Sync,
) -> Result<TournamentReport, MatchError> {
    // Refuse a bad setup once, before spreading it over threads.
    for away in &tournament.opponents {
        Match::new(MatchConfig {
            away: away.clone(),
            duration: Some(tournament.base.duration.unwrap_or(1.0).min(1.0)),
            ..tournament.base.clone()
        })?;
    }
    let jobs: Vec<(usize, u64)> = (0..tournament.opponents.len())
        .flat_map(|o| {
            (0..tournament.games)
                .filter(|g| tournament.shard.plays(*g))
                .map(move |g| (o, g))
        })
        .collect();
    let results: Vec<Result<GameResult, MatchError>> = jobs
        .par_iter()
        .map(|&(o, g)| {
            let config = MatchConfig {
                away: tournament.opponents[o].clone(),
                seed: tournament.base.seed.wrapping_add(g),
                realtime: false,
                ..tournament.base.clone()
            };
            let report = Match::new(config)?.run(|_| {});
            progress();
            Ok(GameResult::of(o, &report))
        })
        .collect();
    let mut standings: Vec<Standing> = tournament
        .opponents
        .iter()
        .map(|a| Standing::empty(a))
        .collect();
    for result in results {
        let game = result?;
        standings[game.opponent].add(&game);
    }
    for s in &mut standings {
        s.finish();
    }
    let base = &tournament.base;
    let profile = base.field.profile();
    Ok(TournamentReport {
        home: base.home.clone(),
        home_without: base.teams[0].without.to_string(),
        away_without: base.teams[1].without.to_string(),
        field: base.field.name().to_string(),
        perception: base.perception.name().to_string(),
        duration_s: base.duration.unwrap_or(profile.rules.match_duration()),
        seed: base.seed,
        games_per_opponent: tournament.games,
        shards: vec![format!(
            "{}/{}",
            tournament.shard.index, tournament.shard.count
        )],
        faults: base.faults.to_spec(),
        latency: latency_spec(base.latency),
        results: standings,
    })
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MergeError {
    #[error("nothing to merge")]
    Empty,
    #[error("{0}: not the same tournament as the first file (home, ablations, field, perception, duration, seed, games, faults, latency and opponents must agree)")]
    Different(String),
    #[error("{0}: shard {1} is already in another file")]
    Duplicate(String, String),
}

/// Adds up shard reports of one tournament; `names` label the reports in errors.
pub fn merge(reports: &[(String, TournamentReport)]) -> Result<TournamentReport, MergeError> {
    let (_, first) = reports.first().ok_or(MergeError::Empty)?;
    let mut merged = first.clone();
    for (name, report) in &reports[1..] {
        let same = report.home == first.home
            && report.home_without == first.home_without
            && report.away_without == first.away_without
            && report.field == first.field
            && report.perception == first.perception
            && report.duration_s == first.duration_s
            && report.seed == first.seed
            && report.games_per_opponent == first.games_per_opponent
            && report.faults == first.faults
            && report.latency == first.latency
            && report.results.len() == first.results.len()
            && report
                .results
                .iter()
                .zip(&first.results)
                .all(|(a, b)| a.away == b.away);
        if !same {
            return Err(MergeError::Different(name.clone()));
        }
        for shard in &report.shards {
            if merged.shards.contains(shard) {
                return Err(MergeError::Duplicate(name.clone(), shard.clone()));
            }
            merged.shards.push(shard.clone());
        }
        for (m, r) in merged.results.iter_mut().zip(&report.results) {
            m.merge(r);
        }
    }
    for s in &mut merged.results {
        s.finish();
    }
    Ok(merged)
}

impl TournamentReport {
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }

    /// The standings as a table like the paper's Table 1, with the added columns.
    pub fn table(&self) -> String {
        let mut out = String::new();
        let without = |w: &str| {
            if w.is_empty() {
                String::new()
            } else {
                format!(" without {w}")
            }
        };
        let _ = writeln!(
            out,
            "{}{} against {} opponent(s){}: {} games each of {:.0} s ({}, {}, seeds {}..{})",
            self.home,
            without(&self.home_without),
            self.results.len(),
            without(&self.away_without),
            self.games_per_opponent,
            self.duration_s,
            self.field,
            self.perception,
            self.seed,
            self.seed + self.games_per_opponent.saturating_sub(1)
        );
        if !self.faults.is_empty() {
            let _ = writeln!(out, "faults on {}: {}", self.home, self.faults);
        }
        if !self.latency.is_empty() {
            let _ = writeln!(out, "latency: {}", self.latency);
        }
        let _ = writeln!(
            out,
            "{:<14} {:>5} {:>13} {:>9} {:>10} {:>17} {:>13}",
            "opponent",
            "games",
            "won-drawn-lost",
            "score",
            "goal diff",
            "95% interval",
            "passes/game"
        );
        let mut total = Standing::empty("TOTAL");
        for s in &self.results {
            total.merge(s);
            let _ = writeln!(out, "{}", row(s));
        }
        if self.results.len() > 1 {
            total.finish();
            let _ = writeln!(out, "{}", row(&total));
        }
        out.trim_end().to_string()
    }
}

fn row(s: &Standing) -> String {
    format!(
        "{:<14} {:>5} {:>13} {:>9} {:>+10.2} {:>17} {:>13.1}",
        s.away,
        s.games,
        format!("{}-{}-{}", s.wins, s.draws, s.losses),
        format!("{}-{}", s.goals_for, s.goals_against),
        s.mean_goal_diff,
        format!("[{:+.2}, {:+.2}]", s.ci95[0], s.ci95[1]),
        s.passes_completed_per_game
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn game(goals_for: u32, goals_against: u32) -> GameResult {
        GameResult {
            opponent: 0,
            seed: 1,
            goals_for,
            goals_against,
            passes_completed: 2,
            role_switches: 1,
            formation_switches: 0,
            most_passes_before_goal: 0,
        }
    }

    #[test]
    fn standings_count_results_and_a_t_interval() {
        let mut s = Standing::empty("x");
        for (f, a) in [(3, 0), (1, 1), (0, 2), (4, 1)] {
            s.add(&game(f, a));
        }
        s.finish();
        assert_eq!((s.wins, s.draws, s.losses), (2, 1, 1));
        assert_eq!((s.goals_for, s.goals_against), (8, 4));
        // Differences 3, 0, -2, 3: mean 1, sample sd sqrt(6), t(3) = 3.182.
        assert!((s.mean_goal_diff - 1.0).abs() < 1e-12);
        let half = 3.182 * (6.0f64 / 4.0).sqrt();
        assert!((s.ci95[1] - (1.0 + half)).abs() < 1e-9, "{:?}", s.ci95);
        assert_eq!(s.passes_completed_per_game, 2.0);
    }

    #[test]
    fn merged_shards_equal_the_whole() {
        let games = [(3, 0), (1, 1), (0, 2), (4, 1), (2, 2)];
        let mut whole = Standing::empty("x");
        let (mut even, mut odd) = (Standing::empty("x"), Standing::empty("x"));
        for (i, (f, a)) in games.into_iter().enumerate() {
            whole.add(&game(f, a));
            if i % 2 == 0 { &mut even } else { &mut odd }.add(&game(f, a));
        }
        whole.finish();
        even.merge(&odd);
        even.finish();
        assert_eq!(whole, even);
    }

    #[test]
    fn a_one_game_standing_survives_json() {
        let mut s = Standing::empty("x");
        s.add(&game(2, 1));
        s.finish();
        assert_eq!(s.ci95, [f64::NEG_INFINITY, f64::INFINITY]);
        let text = serde_json::to_string(&s).unwrap();
        assert!(text.contains("\"ci95\":[null,null]"), "{text}");
        assert_eq!(serde_json::from_str::<Standing>(&text).unwrap(), s);
    }

    #[test]
    fn shards_parse_and_split_the_games() {
        let s = Shard::parse("1/3").unwrap();
        assert_eq!(
            (0..9).filter(|g| s.plays(*g)).collect::<Vec<_>>(),
            [1, 4, 7]
        );
        assert!(Shard::parse("3/3").is_err());
        assert!(Shard::parse("1").is_err());
        assert!(Shard::parse("a/2").is_err());
    }
}
