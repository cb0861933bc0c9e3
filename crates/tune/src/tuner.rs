//! A tune's games: each generation's candidates (and the base agreement, as the control)
//! played as seeded tournaments against every opponent; the state that records them; the
//! shards of a generation and their merge; the final evaluation on fresh seeds.
//!
//! Seeds: generation `k` plays seeds `seed + k * games ..`, every candidate the same ones
//! (common random numbers: candidates are compared on the same situations); the final
//! evaluation plays the seeds after the last generation's, never used while tuning.

use crate::search::{self, Next, SearchSettings, Told};
use crate::space::{SearchSpace, SpaceError};
use engine::tournament::{self, Shard, Standing, Tournament, TournamentReport};
use engine::MatchConfig;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use team::{LockerRoom, TeamOptions};

/// Everything that decides a tune's games and its search; a state or a part written
/// under another setup is refused.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Setup {
    pub space: SearchSpace,
    /// The agreement the search starts from, also the one `cmunited` opponents play.
    pub base: LockerRoom,
    pub opponents: Vec<String>,
    /// Games per candidate and opponent in each generation.
    pub games: u64,
    pub generations: usize,
    pub sigma: f64,
    pub population: Option<usize>,
    pub seed: u64,
    /// How every game is played (field, perception, latency, ...), as [`describe`] says.
    pub play: String,
}

impl Setup {
    pub fn settings(&self) -> Result<SearchSettings, TuneError> {
        Ok(SearchSettings {
            start: self.space.to_unit(&self.space.values_of(&self.base)?),
            sigma: self.sigma,
            population: self.population,
            seed: self.seed,
        })
    }

    /// The first seed of generation `k`.
    pub fn generation_seed(&self, k: usize) -> u64 {
        self.seed.wrapping_add(k as u64 * self.games)
    }

    /// The first seed of the final evaluation: after every seed the tune may use.
    pub fn final_seed(&self) -> u64 {
        self.generation_seed(self.generations)
    }
}

/// One scored generation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Generation {
    /// The points the search asked, in the unit cube.
    pub points: Vec<Vec<f64>>,
    /// The numbers each candidate played with (clamped to the bounds).
    pub values: Vec<Vec<f64>>,
    /// Mean goal difference over every opponent and game; the search's scores.
    pub scores: Vec<f64>,
    /// Why a candidate's agreement was refused (it then did not play and scored lowest).
    pub refused: Vec<Option<String>>,
    /// Each candidate's standing against each opponent.
    pub standings: Vec<Vec<Standing>>,
    /// The base agreement on the same seeds: the control.
    pub base_score: f64,
    pub base_standings: Vec<Standing>,
}

impl Generation {
    pub fn told(&self) -> Told {
        Told {
            points: self.points.clone(),
            scores: self.scores.clone(),
        }
    }
}

/// What `tune` keeps in its directory: the setup and every generation scored so far.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TuneState {
    pub setup: Setup,
    pub generations: Vec<Generation>,
    /// Why CMA-ES stopped before the last generation, if it did.
    #[serde(default)]
    pub ended: Vec<String>,
}

/// One shard of one generation: every candidate's (and the control's) tournament reports
/// for the games `g % N == I`. The last entry of `reports` is the control.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Part {
    pub setup: Setup,
    pub generation: usize,
    pub points: Vec<Vec<f64>>,
    pub refused: Vec<Option<String>>,
    /// `[entry][opponent]`; a refused candidate has none.
    pub reports: Vec<Vec<TournamentReport>>,
}

/// The tuned agreement and the base one against every opponent, and head to head, on
/// seeds the tune never played.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FinalEvaluation {
    pub seed: u64,
    pub games: u64,
    pub values: Vec<f64>,
    /// The tuned agreement against each opponent.
    pub tuned: Vec<Standing>,
    /// The base agreement against each opponent but `cmunited` (itself).
    pub base: Vec<Standing>,
    /// The tuned agreement (home) against the base one.
    pub head_to_head: Standing,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TuneError {
    #[error(transparent)]
    Space(#[from] SpaceError),
    #[error(transparent)]
    Search(#[from] search::SearchError),
    #[error("{0}")]
    Match(String),
    #[error("{0}: written by another tune (search space, agreement, opponents, games, generations, sigma, population, seed or how games are played differ)")]
    OtherSetup(String),
    #[error("{0}")]
    Parts(String),
}

/// What the search does next.
#[derive(Debug, Clone, PartialEq)]
pub enum Step {
    /// Play generation `index` with these points.
    Play { index: usize, points: Vec<Vec<f64>> },
    /// Every generation has been played, or CMA-ES stopped (its reasons).
    Done { ended: Vec<String> },
}

/// How a match config plays, in words: what a setup records of it.
pub fn describe(config: &MatchConfig) -> String {
    format!(
        "field={} perception={} association={} latency={} faults={} duration={} home_without={} away_without={}",
        config.field.name(),
        config.perception.name(),
        config.association.name(),
        config.latency,
        config.faults.to_spec(),
        config
            .duration
            .map(|d| format!("{d}"))
            .unwrap_or_else(|| "full".into()),
        config.teams[0].without,
        config.teams[1].without,
    )
}

/// Plays a tune's games: `config` says how (home is `cmunited`, the agreements are set
/// per game).
pub struct Tuner {
    pub setup: Setup,
    config: MatchConfig,
}

impl Tuner {
    pub fn new(setup: Setup, config: MatchConfig) -> Tuner {
        Tuner { setup, config }
    }

    /// A new state, or the one in `saved` if it is of this setup.
    pub fn resume(&self, saved: Option<(String, TuneState)>) -> Result<TuneState, TuneError> {
        match saved {
            Some((_, state)) if state.setup == self.setup => Ok(state),
            Some((name, _)) => Err(TuneError::OtherSetup(name)),
            None => Ok(TuneState {
                setup: self.setup.clone(),
                generations: Vec::new(),
                ended: Vec::new(),
            }),
        }
    }

    /// What comes after the generations in `state`.
    pub fn step(&self, state: &TuneState) -> Result<Step, TuneError> {
        if !state.ended.is_empty() || state.generations.len() >= self.setup.generations {
            return Ok(Step::Done {
                ended: state.ended.clone(),
            });
        }
        let told: Vec<Told> = state.generations.iter().map(Generation::told).collect();
        Ok(match search::replay(&self.setup.settings()?, &told)?.next {
            Next::Ask(points) => Step::Play {
                index: state.generations.len(),
                points,
            },
            Next::Ended(ended) => Step::Done { ended },
        })
    }

    /// The recommended numbers after `state`: the search's mean, clamped.
    pub fn recommended(&self, state: &TuneState) -> Result<Vec<f64>, TuneError> {
        let told: Vec<Told> = state.generations.iter().map(Generation::told).collect();
        let replayed = search::replay(&self.setup.settings()?, &told)?;
        Ok(self.setup.space.from_unit(&replayed.mean))
    }

    /// The agreement for `values`.
    pub fn agreement(&self, values: &[f64]) -> Result<LockerRoom, SpaceError> {
        self.setup.space.agreement(&self.setup.base, values)
    }

    /// Games a shard of one generation plays (candidates and control, every opponent).
    pub fn games_in(&self, candidates: usize, shard: Shard) -> u64 {
        let per = (0..self.setup.games).filter(|g| shard.plays(*g)).count() as u64;
        per * (candidates as u64 + 1) * self.setup.opponents.len() as u64
    }

    /// Plays shard `shard` of generation `index`, calling `progress` after every game.
    pub fn play_generation(
        &self,
        index: usize,
        points: &[Vec<f64>],
        shard: Shard,
        progress: &(dyn Fn() + Sync),
    ) -> Result<Part, TuneError> {
        let mut entries: Vec<Result<LockerRoom, SpaceError>> = points
            .iter()
            .map(|p| self.agreement(&self.setup.space.from_unit(p)))
            .collect();
        entries.push(Ok(self.setup.base.clone()));
        let seed = self.setup.generation_seed(index);
        let jobs: Vec<(usize, usize)> = (0..entries.len())
            .filter(|e| entries[*e].is_ok())
            .flat_map(|e| (0..self.setup.opponents.len()).map(move |o| (e, o)))
            .collect();
        let played: Vec<((usize, usize), TournamentReport)> = jobs
            .par_iter()
            .map(|&(e, o)| {
                let agreement = entries[e].as_ref().ok().cloned();
                let report =
                    self.tournament(agreement, o, seed, self.setup.games, shard, progress)?;
                Ok(((e, o), report))
            })
            .collect::<Result<_, TuneError>>()?;
        let mut reports: Vec<Vec<TournamentReport>> = vec![Vec::new(); entries.len()];
        for ((e, _), report) in played {
            reports[e].push(report);
        }
        Ok(Part {
            setup: self.setup.clone(),
            generation: index,
            points: points.to_vec(),
            refused: entries[..points.len()]
                .iter()
                .map(|e| e.as_ref().err().map(|e| e.to_string()))
                .collect(),
            reports,
        })
    }

    /// Adds generation `parts[..].generation` to `state`: the shards' reports merged, the
    /// candidates scored. Every shard of the generation must be there, once.
    pub fn tell(&self, state: &mut TuneState, parts: &[(String, Part)]) -> Result<(), TuneError> {
        let index = state.generations.len();
        let Step::Play { points, .. } = self.step(state)? else {
            return Err(TuneError::Parts(
                "the tune is over: nothing to merge".into(),
            ));
        };
        let (first_name, first) = parts
            .first()
            .ok_or_else(|| TuneError::Parts(format!("no part of generation {index}")))?;
        for (name, part) in parts {
            if part.setup != self.setup {
                return Err(TuneError::OtherSetup(name.clone()));
            }
            if part.generation != index || part.points != points {
                return Err(TuneError::Parts(format!(
                    "{name}: generation {} of another history (generation {index} is next)",
                    part.generation
                )));
            }
            if part.reports.len() != first.reports.len()
                || part
                    .reports
                    .iter()
                    .zip(&first.reports)
                    .any(|(a, b)| a.len() != b.len())
            {
                return Err(TuneError::Parts(format!("{name}: not like {first_name}")));
            }
        }
        let mut standings: Vec<Vec<Standing>> = Vec::new();
        for e in 0..first.reports.len() {
            let mut row = Vec::new();
            for o in 0..first.reports[e].len() {
                let shards: Vec<(String, TournamentReport)> = parts
                    .iter()
                    .map(|(name, p)| (name.clone(), p.reports[e][o].clone()))
                    .collect();
                let merged =
                    tournament::merge(&shards).map_err(|e| TuneError::Parts(e.to_string()))?;
                let standing = merged.results.into_iter().next().ok_or_else(|| {
                    TuneError::Parts(format!("{first_name}: a report with no standing"))
                })?;
                if standing.games != self.setup.games {
                    return Err(TuneError::Parts(format!(
                        "generation {index}: {} of {} games in the parts given (a shard is missing)",
                        standing.games, self.setup.games
                    )));
                }
                row.push(standing);
            }
            standings.push(row);
        }
        let score = |row: &[Standing]| -> f64 {
            row.iter().map(|s| s.mean_goal_diff).sum::<f64>() / row.len().max(1) as f64
        };
        // One row per entry (a refused candidate's is empty); the control's is last.
        let base_standings = standings.pop().unwrap_or_default();
        let base_score = score(&base_standings);
        let rows = standings;
        let scores_played: Vec<f64> = rows
            .iter()
            .zip(&first.refused)
            .filter(|(_, r)| r.is_none())
            .map(|(row, _)| score(row))
            .collect();
        let lowest = scores_played.iter().copied().fold(base_score, f64::min);
        let scores = rows
            .iter()
            .zip(&first.refused)
            .map(|(row, r)| {
                if r.is_some() {
                    lowest - 1.0
                } else {
                    score(row)
                }
            })
            .collect();
        state.generations.push(Generation {
            values: points
                .iter()
                .map(|p| self.setup.space.from_unit(p))
                .collect(),
            points,
            scores,
            refused: first.refused.clone(),
            standings: rows,
            base_score,
            base_standings,
        });
        if let Step::Done { ended } = self.step(state)? {
            state.ended = ended;
        }
        Ok(())
    }

    /// Plays the final evaluation: `values` and the base agreement against every opponent,
    /// and `values` against the base head to head, `games` games each on fresh seeds.
    pub fn evaluate(
        &self,
        values: &[f64],
        games: u64,
        progress: &(dyn Fn() + Sync),
    ) -> Result<FinalEvaluation, TuneError> {
        let tuned = self.agreement(values)?;
        let seed = self.setup.final_seed();
        let opponents = &self.setup.opponents;
        let n = opponents.len();
        // (0: tuned, 1: base; opponent index, n: the base agreement head to head). A
        // `cmunited` opponent is the head to head already, and the base against itself
        // says nothing.
        let h2h = opponents.iter().position(|o| o == "cmunited").unwrap_or(n);
        let jobs = Self::final_jobs(opponents);
        let reports: Vec<((usize, usize), Standing)> =
            jobs.par_iter()
                .map(|&(a, o)| {
                    let home = if a == 0 { &tuned } else { &self.setup.base };
                    let report =
                        self.tournament(Some(home.clone()), o, seed, games, Shard::ALL, progress)?;
                    let standing = report.results.into_iter().next().ok_or_else(|| {
                        TuneError::Match("a tournament without a standing".into())
                    })?;
                    Ok(((a, o), standing))
                })
                .collect::<Result<_, TuneError>>()?;
        let pick = |a: usize, o: usize| {
            reports
                .iter()
                .find(|(k, _)| *k == (a, o))
                .map(|(_, s)| s.clone())
        };
        Ok(FinalEvaluation {
            seed,
            games,
            values: values.to_vec(),
            tuned: (0..n).filter_map(|o| pick(0, o)).collect(),
            base: (0..n).filter_map(|o| pick(1, o)).collect(),
            head_to_head: pick(0, h2h)
                .ok_or_else(|| TuneError::Match("no head to head was played".into()))?,
        })
    }

    /// The final evaluation's tournaments: (0 tuned or 1 base, opponent; the opponent
    /// count for the base agreement).
    fn final_jobs(opponents: &[String]) -> Vec<(usize, usize)> {
        let n = opponents.len();
        let mut jobs: Vec<(usize, usize)> = (0..n).map(|o| (0, o)).collect();
        jobs.extend(
            (0..n)
                .filter(|o| opponents[*o] != "cmunited")
                .map(|o| (1, o)),
        );
        if !opponents.iter().any(|o| o == "cmunited") {
            jobs.push((0, n));
        }
        jobs
    }

    /// Games the final evaluation plays.
    pub fn final_games(&self, games: u64) -> u64 {
        games * Self::final_jobs(&self.setup.opponents).len() as u64
    }

    /// A tournament of `home` (the cmunited agreement) against opponent `o` (`o` past the
    /// list: the base agreement), `games` from `seed`.
    fn tournament(
        &self,
        home: Option<LockerRoom>,
        o: usize,
        seed: u64,
        games: u64,
        shard: Shard,
        progress: &(dyn Fn() + Sync),
    ) -> Result<TournamentReport, TuneError> {
        let away = self
            .setup
            .opponents
            .get(o)
            .cloned()
            .unwrap_or_else(|| "cmunited".into());
        let [home_options, away_options] = &self.config.teams;
        let base = MatchConfig {
            home: "cmunited".into(),
            seed,
            teams: [
                TeamOptions {
                    without: home_options.without,
                    agreement: home,
                },
                TeamOptions {
                    without: away_options.without,
                    // Kept by cmunited opponents only (`team::team_by_name`).
                    agreement: Some(self.setup.base.clone()),
                },
            ],
            ..self.config.clone()
        };
        let t = Tournament {
            base,
            opponents: vec![away],
            games,
            shard,
        };
        tournament::play(&t, progress).map_err(|e| TuneError::Match(e.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A tune of 1 game of 5 s a candidate over a region's right edge, which the agreement
    /// refuses left of the region's left edge (-1250 mm).
    fn tuner() -> Tuner {
        let base = LockerRoom::cmunited97();
        let space = SearchSpace::parse(
            "[[param]]\nkey = \"positions.defender.region.2\"\nmin = -2000\nmax = 0",
            &base,
        )
        .unwrap();
        let config = MatchConfig {
            home: "cmunited".into(),
            duration: Some(5.0),
            ..MatchConfig::default()
        };
        let setup = Setup {
            space,
            base,
            opponents: vec!["chaser".into()],
            games: 1,
            generations: 3,
            sigma: 1.0,
            population: Some(8),
            seed: 3,
            play: describe(&config),
        };
        Tuner::new(setup, config)
    }

    #[test]
    fn refused_candidates_do_not_play_and_score_lowest() {
        let t = tuner();
        let mut state = t.resume(None).unwrap();
        let Step::Play { index, points } = t.step(&state).unwrap() else {
            panic!("nothing to play")
        };
        let part = t
            .play_generation(index, &points, Shard::ALL, &|| {})
            .unwrap();
        t.tell(&mut state, &[("part".into(), part)]).unwrap();
        let g = &state.generations[0];
        let refused: Vec<usize> = (0..8).filter(|i| g.refused[*i].is_some()).collect();
        assert!(!refused.is_empty() && refused.len() < 8, "{:?}", g.values);
        let lowest_played = (0..8)
            .filter(|i| g.refused[*i].is_none())
            .map(|i| g.scores[i])
            .fold(g.base_score, f64::min);
        for i in 0..8 {
            if g.refused[i].is_some() {
                assert!(g.values[i][0] < -1250.0, "{:?}", g.values[i]);
                assert!(g.standings[i].is_empty());
                assert_eq!(g.scores[i], lowest_played - 1.0);
            } else {
                assert_eq!(g.standings[i][0].games, 1);
            }
        }
        // The search goes on from there.
        assert!(matches!(
            t.step(&state).unwrap(),
            Step::Play { index: 1, .. }
        ));
    }

    #[test]
    fn parts_of_another_generation_or_setup_are_refused() {
        let t = tuner();
        let mut state = t.resume(None).unwrap();
        let Step::Play { index, points } = t.step(&state).unwrap() else {
            panic!("nothing to play")
        };
        let mut part = t
            .play_generation(index, &points, Shard::ALL, &|| {})
            .unwrap();
        part.generation = 1;
        let err = t
            .tell(&mut state, &[("p".into(), part.clone())])
            .unwrap_err();
        assert!(err.to_string().contains("another history"), "{err}");
        part.generation = 0;
        part.setup.games = 2;
        let err = t.tell(&mut state, &[("p".into(), part)]).unwrap_err();
        assert!(matches!(err, TuneError::OtherSetup(_)), "{err}");
        assert!(state.generations.is_empty());
    }
}
