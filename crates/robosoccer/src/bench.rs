//! Whole-pipeline speed: simulated seconds per wall second for a whole match.

use crate::game::{Match, MatchConfig, MatchError, Perception};
use serde::Serialize;
use std::time::Instant;

#[derive(Debug, Clone, Serialize)]
pub struct BenchResult {
    pub perception: String,
    pub home: String,
    pub away: String,
    pub sim_time_s: f64,
    pub wall_time_s: f64,
    /// Simulated seconds per wall second.
    pub speed: f64,
    /// Wall seconds a 600 s match takes at this speed.
    pub wall_s_per_600s_match: f64,
}

/// Plays `base` once per perception mode and measures it.
pub fn run(base: &MatchConfig, modes: &[Perception]) -> Result<Vec<BenchResult>, MatchError> {
    let mut results = Vec::new();
    for &perception in modes {
        let config = MatchConfig {
            perception,
            realtime: false,
            ..base.clone()
        };
        let game = Match::new(config.clone())?;
        let started = Instant::now();
        let report = game.run(|_| {});
        let wall = started.elapsed().as_secs_f64();
        let speed = report.sim_time_s / wall.max(1e-9);
        results.push(BenchResult {
            perception: perception.name().to_string(),
            home: config.home,
            away: config.away,
            sim_time_s: report.sim_time_s,
            wall_time_s: wall,
            speed,
            wall_s_per_600s_match: 600.0 / speed,
        });
    }
    Ok(results)
}
