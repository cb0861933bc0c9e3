//! The search: CMA-ES (Hansen's covariance matrix adaptation evolution strategy, from the
//! `cmaes` crate) over the unit cube of the search space, asked and told through a
//! history of scored generations.
//!
//! The search keeps no state of its own: [`replay`] rebuilds it from its settings and the
//! generations scored so far (the crate's sampling is seeded, so the same settings and
//! history ask the same points, bit for bit), and asks the next generation. That is what
//! lets a tune stop and resume, and lets machines play the shards of one generation.

use cmaes::{CMAESOptions, DVector, Mode};
use serde::{Deserialize, Serialize};
use std::cell::RefCell;
use std::collections::VecDeque;
use std::rc::Rc;

/// Goals a game lost per squared unit a point lies outside the unit cube: points beyond
/// a bound are played clamped to it and told this much worse, so that the distribution
/// comes back inside (Hansen's repair-and-penalty boundary handling).
pub const BOUND_PENALTY: f64 = 10.0;

/// How the search starts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SearchSettings {
    /// The first mean, in the unit cube (the base agreement's numbers).
    pub start: Vec<f64>,
    /// The first step size, as a fraction of each parameter's range.
    pub sigma: f64,
    /// Candidates a generation (`None`: CMA-ES's 4 + 3 ln n).
    pub population: Option<usize>,
    pub seed: u64,
}

/// One generation as the search saw it: the points it asked (in the unit cube, before
/// clamping) and their scores (mean goal difference; higher is better).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Told {
    pub points: Vec<Vec<f64>>,
    pub scores: Vec<f64>,
}

/// The search after the history: its mean (the recommended point) and step size, and what
/// it asks next.
#[derive(Debug, Clone, PartialEq)]
pub struct Replayed {
    pub mean: Vec<f64>,
    pub sigma: f64,
    pub next: Next,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Next {
    /// The points of the next generation.
    Ask(Vec<Vec<f64>>),
    /// CMA-ES stopped itself (its termination criteria), for these reasons.
    Ended(Vec<String>),
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SearchError {
    #[error("the search cannot start: {0}")]
    Settings(String),
    #[error("generation {0} of the history is not what this search asks (another seed, population or build wrote it)")]
    Diverged(usize),
    #[error("generation {0} of the history has {1} scores for {2} points")]
    Scores(usize, usize, usize),
    #[error("the search had ended before generation {0} of the history")]
    AfterEnd(usize),
}

/// What the objective function does: write down each point asked and answer with the
/// score told for it, if any (the points of the generation being asked get a dummy).
#[derive(Default)]
struct Oracle {
    asked: Vec<Vec<f64>>,
    answers: VecDeque<f64>,
}

/// Rebuilds the search from `settings` and `history`, and asks for the next generation.
pub fn replay(settings: &SearchSettings, history: &[Told]) -> Result<Replayed, SearchError> {
    let oracle = Rc::new(RefCell::new(Oracle::default()));
    let objective = {
        let oracle = Rc::clone(&oracle);
        move |x: &DVector<f64>| {
            let mut o = oracle.borrow_mut();
            o.asked.push(x.iter().copied().collect());
            o.answers.pop_front().unwrap_or(0.0)
        }
    };
    let mut options = CMAESOptions::new(settings.start.clone(), settings.sigma)
        .mode(Mode::Maximize)
        .seed(settings.seed);
    if let Some(population) = settings.population {
        options = options.population_size(population);
    }
    let mut cma = options
        .build(objective)
        .map_err(|e| SearchError::Settings(format!("{e:?}")))?;
    for (g, told) in history.iter().enumerate() {
        if told.scores.len() != told.points.len() {
            return Err(SearchError::Scores(g, told.scores.len(), told.points.len()));
        }
        {
            let mut o = oracle.borrow_mut();
            o.asked.clear();
            o.answers = told
                .points
                .iter()
                .zip(&told.scores)
                .map(|(p, s)| s - BOUND_PENALTY * outside_squared(p))
                .collect();
        }
        let ended = cma.next();
        if oracle.borrow().asked != told.points {
            return Err(SearchError::Diverged(g));
        }
        if let Some(end) = ended {
            if g + 1 < history.len() {
                return Err(SearchError::AfterEnd(g + 1));
            }
            return Ok(Replayed {
                mean: cma.mean().iter().copied().collect(),
                sigma: cma.sigma(),
                next: Next::Ended(end.reasons.iter().map(|r| format!("{r:?}")).collect()),
            });
        }
    }
    let mean = cma.mean().iter().copied().collect();
    let sigma = cma.sigma();
    oracle.borrow_mut().asked.clear();
    // Asking samples the next points from the state the history left; the dummy
    // answers then update a copy of the search nobody keeps.
    let _ = cma.next();
    let asked = std::mem::take(&mut oracle.borrow_mut().asked);
    Ok(Replayed {
        mean,
        sigma,
        next: Next::Ask(asked),
    })
}

/// The squared distance from `point` to the unit cube.
pub fn outside_squared(point: &[f64]) -> f64 {
    point
        .iter()
        .map(|u| {
            let d = u - u.clamp(0.0, 1.0);
            d * d
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings() -> SearchSettings {
        SearchSettings {
            start: vec![0.5; 3],
            sigma: 0.3,
            population: None,
            seed: 7,
        }
    }

    /// Tells `generations` generations of `f` and returns the history.
    fn run(f: impl Fn(&[f64]) -> f64, generations: usize) -> (Vec<Told>, Replayed) {
        let s = settings();
        let mut history = Vec::new();
        for _ in 0..generations {
            let Next::Ask(points) = replay(&s, &history).unwrap().next else {
                break;
            };
            let scores = points.iter().map(|p| f(p)).collect();
            history.push(Told { points, scores });
        }
        let last = replay(&s, &history).unwrap();
        (history, last)
    }

    #[test]
    fn the_same_history_asks_the_same_points() {
        let s = settings();
        let first = replay(&s, &[]).unwrap();
        assert_eq!(first, replay(&s, &[]).unwrap());
        let Next::Ask(points) = &first.next else {
            panic!("the search ended at once")
        };
        // CMA-ES's default population for 3 dimensions: 4 + floor(3 ln 3) = 7.
        assert_eq!(points.len(), 7);
        let other = replay(&SearchSettings { seed: 8, ..s }, &[]).unwrap();
        assert_ne!(first.next, other.next);
    }

    #[test]
    fn climbs_a_noiseless_hill_inside_the_cube() {
        let peak = [0.2, 0.8, 0.6];
        let f = |p: &[f64]| {
            -p.iter()
                .zip(&peak)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
        };
        let (_, last) = run(f, 60);
        for (m, p) in last.mean.iter().zip(&peak) {
            assert!((m - p).abs() < 0.02, "mean {:?}", last.mean);
        }
    }

    #[test]
    fn a_peak_beyond_a_bound_pulls_the_mean_to_the_bound_not_past_it() {
        // The score only sees clamped points, as the tune does.
        let f = |p: &[f64]| p.iter().map(|u| u.clamp(0.0, 1.0)).sum::<f64>();
        let (_, last) = run(f, 40);
        for m in &last.mean {
            assert!(*m > 0.9 && *m < 1.1, "mean {:?}", last.mean);
        }
    }

    #[test]
    fn a_history_from_another_search_is_refused() {
        let (history, _) = run(|p| p[0], 3);
        let other = SearchSettings {
            seed: 99,
            ..settings()
        };
        assert_eq!(replay(&other, &history), Err(SearchError::Diverged(0)));
        let mut short = history.clone();
        short[1].scores.pop();
        assert!(matches!(
            replay(&settings(), &short),
            Err(SearchError::Scores(1, 6, 7))
        ));
    }
}
