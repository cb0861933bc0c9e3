//! The native core of the `robosoccer` Python package (`robosoccer._robosoccer`): the
//! engine (one match, tournaments) and the learning environments of the `gym` crate with
//! numpy arrays in and out. The typed, documented Python skin lives in `python/robosoccer`;
//! this module only converts.

use engine::tournament::{self, Shard, Tournament, TournamentReport};
use engine::{MatchConfig, MatchReport, Perception};
use field::{FieldProfile, RobotId, TeamColor};
use gym::{
    ActionMode, Batch, Controlled, Env, EnvError, Keepaway, KeepawayConfig, KeeperPolicy, Score,
    ScoreConfig, Soccer, SoccerConfig,
};
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use std::time::Instant;

fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

fn env_error(e: EnvError) -> PyErr {
    match e {
        EnvError::EpisodeOver => PyRuntimeError::new_err(e.to_string()),
        other => value_error(other),
    }
}

fn parse_field(name: &str) -> PyResult<FieldProfile> {
    name.parse().map_err(value_error)
}

fn parse_perception(name: &str) -> PyResult<Perception> {
    match name {
        "truth" => Ok(Perception::Truth),
        "detections" => Ok(Perception::Detections),
        "camera" => Ok(Perception::Camera),
        _ => Err(value_error(format!(
            "unknown perception '{name}' (valid: truth, detections, camera)"
        ))),
    }
}

/// A flat vector as a numpy array of `shape`.
fn array<'py, T: numpy::Element>(
    py: Python<'py>,
    data: Vec<T>,
    shape: &[usize],
) -> PyResult<Bound<'py, PyAny>> {
    let flat = PyArray1::from_vec(py, data);
    Ok(flat.reshape(shape.to_vec())?.into_any())
}

/// The numbers of an array of any shape, as f64, copied.
fn numbers(a: &PyReadonlyArrayDyn<'_, f64>) -> PyResult<Vec<f64>> {
    if let Ok(s) = a.as_slice() {
        return Ok(s.to_vec());
    }
    Ok(a.as_array().iter().copied().collect())
}

fn team_color(name: &str) -> PyResult<TeamColor> {
    match name {
        "blue" | "home" => Ok(TeamColor::Blue),
        "yellow" | "away" => Ok(TeamColor::Yellow),
        _ => Err(value_error(format!(
            "team must be home (blue) or away (yellow), not '{name}'"
        ))),
    }
}

/// Ball (x, y, vx, vy) and robots (team 0 blue / 1 yellow, number, x, y, heading, vx, vy,
/// angular velocity), in mm, mm/s, rad and rad/s.
fn state_arrays<'py>(
    py: Python<'py>,
    state: &field::WorldState,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let b = &state.ball;
    let ball = vec![b.position.x, b.position.y, b.velocity.x, b.velocity.y];
    let mut robots = Vec::with_capacity(state.robots.len() * 8);
    for r in &state.robots {
        robots.extend([
            r.id.team.index() as f64,
            r.id.number as f64,
            r.pose.position.x,
            r.pose.position.y,
            r.pose.heading,
            r.velocity.x,
            r.velocity.y,
            r.angular_velocity,
        ]);
    }
    let n = state.robots.len();
    Ok((array(py, ball, &[4])?, array(py, robots, &[n, 8])?))
}

/// One match of the engine, frame by frame.
#[pyclass(unsendable, module = "robosoccer._robosoccer")]
struct Match {
    game: Option<engine::Match>,
    wall: f64,
}

impl Match {
    fn game(&self) -> PyResult<&engine::Match> {
        self.game
            .as_ref()
            .ok_or_else(|| PyRuntimeError::new_err("the match is gone"))
    }
}

#[pymethods]
impl Match {
    #[new]
    #[pyo3(signature = (home="chaser", away="chaser", seed=1, field="robocup97", perception="detections", latency="0", duration=None))]
    fn new(
        home: &str,
        away: &str,
        seed: u64,
        field: &str,
        perception: &str,
        latency: &str,
        duration: Option<f64>,
    ) -> PyResult<Match> {
        let latency = sim::Latency::parse(latency).map_err(value_error)?;
        let config = MatchConfig {
            latency,
            home: home.to_string(),
            away: away.to_string(),
            seed,
            duration,
            field: parse_field(field)?,
            perception: parse_perception(perception)?,
            ..MatchConfig::default()
        };
        let started = Instant::now();
        let game = engine::Match::new(config).map_err(value_error)?;
        Ok(Match {
            game: Some(game),
            wall: started.elapsed().as_secs_f64(),
        })
    }

    /// Plays `frames` camera frames (fewer if the match ends); returns those played.
    #[pyo3(signature = (frames=1))]
    fn step(&mut self, py: Python<'_>, frames: u64) -> PyResult<u64> {
        let game = self
            .game
            .as_mut()
            .ok_or_else(|| PyRuntimeError::new_err("the match is gone"))?;
        let started = Instant::now();
        let mut played = 0;
        while played < frames && !game.is_finished() {
            game.step_frame();
            played += 1;
            if played % 256 == 0 {
                py.check_signals()?;
            }
        }
        self.wall += started.elapsed().as_secs_f64();
        Ok(played)
    }

    fn is_finished(&self) -> PyResult<bool> {
        Ok(self.game()?.is_finished())
    }

    fn time(&self) -> PyResult<f64> {
        Ok(self.game()?.time())
    }

    fn duration(&self) -> PyResult<f64> {
        Ok(self.game()?.duration())
    }

    fn frames_played(&self) -> PyResult<u64> {
        Ok(self.game()?.frames_played())
    }

    fn score(&self) -> PyResult<(u32, u32)> {
        let r = self.game()?.referee();
        Ok((r.score(TeamColor::Blue), r.score(TeamColor::Yellow)))
    }

    fn state<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        state_arrays(py, &self.game()?.simulator().state())
    }

    /// The world model `team` decided the last frame on: ball (x, y, vx, vy; NaN when not
    /// seen), our robots and the opponents (number, x, y, heading or NaN, vx, vy,
    /// confidence); `None` before the first frame.
    #[allow(clippy::type_complexity)]
    fn world_model<'py>(
        &self,
        py: Python<'py>,
        team: &str,
    ) -> PyResult<Option<(Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>)>> {
        let color = team_color(team)?;
        let Some(models) = self.game()?.world_models() else {
            return Ok(None);
        };
        let model = &models[color.index()];
        let ball = match &model.ball {
            Some(b) => vec![b.position.x, b.position.y, b.velocity.x, b.velocity.y],
            None => vec![f64::NAN; 4],
        };
        let robots = |list: &[tracking::RobotEstimate]| {
            let mut out = Vec::with_capacity(list.len() * 7);
            for r in list {
                out.extend([
                    r.id.number as f64,
                    r.position.x,
                    r.position.y,
                    r.heading.unwrap_or(f64::NAN),
                    r.velocity.x,
                    r.velocity.y,
                    r.confidence,
                ]);
            }
            out
        };
        let (ours, theirs) = (robots(&model.ours), robots(&model.opponents));
        Ok(Some((
            array(py, ball, &[4])?,
            array(py, ours, &[model.ours.len(), 7])?,
            array(py, theirs, &[model.opponents.len(), 7])?,
        )))
    }

    /// The report as `robosoccer match --json` prints it, as a JSON string.
    fn report_json(&self) -> PyResult<String> {
        Ok(MatchReport::new(self.game()?, self.wall).to_json())
    }
}

/// Plays a tournament (or one shard of it) and gives its report as JSON.
#[pyfunction]
#[pyo3(signature = (home="cmunited", away=vec!["chaser".to_string()], games=100, seed=1, duration=None, field="robocup97", perception="detections", shard="0/1", jobs=None))]
#[allow(clippy::too_many_arguments)]
fn tournament_json(
    py: Python<'_>,
    home: &str,
    away: Vec<String>,
    games: u64,
    seed: u64,
    duration: Option<f64>,
    field: &str,
    perception: &str,
    shard: &str,
    jobs: Option<usize>,
) -> PyResult<String> {
    for a in &away {
        team::team_by_name(a, &team::TeamOptions::default()).map_err(value_error)?;
    }
    let t = Tournament {
        base: MatchConfig {
            home: home.to_string(),
            seed,
            duration,
            field: parse_field(field)?,
            perception: parse_perception(perception)?,
            ..MatchConfig::default()
        },
        opponents: away,
        games,
        shard: Shard::parse(shard).map_err(value_error)?,
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.unwrap_or(0))
        .build()
        .map_err(value_error)?;
    let report = py
        .detach(|| pool.install(|| tournament::play(&t, || {})))
        .map_err(value_error)?;
    Ok(report.to_json())
}

/// Adds up shard reports of one tournament (`robosoccer tournament merge`).
#[pyfunction]
fn merge_tournaments_json(reports: Vec<String>) -> PyResult<String> {
    let mut parsed: Vec<(String, TournamentReport)> = Vec::new();
    for (i, text) in reports.iter().enumerate() {
        let report: TournamentReport = serde_json::from_str(text)
            .map_err(|e| value_error(format!("report {i}: not a tournament report: {e}")))?;
        parsed.push((format!("report {i}"), report));
    }
    Ok(tournament::merge(&parsed).map_err(value_error)?.to_json())
}

fn observation<'py, E: Env>(py: Python<'py>, env: &E) -> PyResult<Bound<'py, PyAny>> {
    let mut obs = vec![0.0f32; env.observation_len()];
    env.observe(&mut obs);
    let n = obs.len();
    array(py, obs, &[n])
}

fn keepaway_config(
    keepers: usize,
    takers: usize,
    region: f64,
    field: &str,
    max_episode_time: f64,
) -> PyResult<KeepawayConfig> {
    let config = KeepawayConfig {
        keepers,
        takers,
        region,
        field: parse_field(field)?,
        max_episode_time,
        ..KeepawayConfig::default()
    };
    config.check().map_err(env_error)?;
    Ok(config)
}

/// The keepaway task's core (see `gym::keepaway`).
#[pyclass(unsendable, module = "robosoccer._robosoccer")]
struct KeepawayCore {
    env: Keepaway,
}

#[pymethods]
impl KeepawayCore {
    #[new]
    #[pyo3(signature = (keepers=3, takers=2, region=2500.0, field="ssl-b", max_episode_time=60.0, seed=0))]
    fn new(
        keepers: usize,
        takers: usize,
        region: f64,
        field: &str,
        max_episode_time: f64,
        seed: u64,
    ) -> PyResult<KeepawayCore> {
        let config = keepaway_config(keepers, takers, region, field, max_episode_time)?;
        Ok(KeepawayCore {
            env: Keepaway::new(config, seed).map_err(env_error)?,
        })
    }

    #[pyo3(signature = (seed=None))]
    fn reset<'py>(&mut self, py: Python<'py>, seed: Option<u64>) -> PyResult<Bound<'py, PyAny>> {
        self.env.reset(seed);
        observation(py, &self.env)
    }

    /// (observation, reward, terminated, truncated)
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        action: i64,
    ) -> PyResult<(Bound<'py, PyAny>, f64, bool, bool)> {
        let s = self.env.step(&[action as f64]).map_err(env_error)?;
        Ok((
            observation(py, &self.env)?,
            s.reward,
            s.terminated,
            s.truncated,
        ))
    }

    fn observe<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        observation(py, &self.env)
    }

    /// The action a fixed policy (random, always-hold, hand-coded) takes now.
    fn policy_action(&mut self, policy: &str) -> PyResult<usize> {
        let p = KeeperPolicy::parse(policy).map_err(env_error)?;
        Ok(self.env.policy_action(p))
    }

    fn hold_time(&self) -> f64 {
        self.env.hold_time()
    }

    fn frames(&self) -> u64 {
        self.env.frames()
    }

    fn observation_len(&self) -> usize {
        self.env.observation_len()
    }

    fn state<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        state_arrays(py, self.env.state())
    }
}

/// Hold times of a fixed keeper policy over `episodes` episodes (episode e seeded with
/// seed + e), played in parallel.
#[pyfunction]
#[pyo3(signature = (policy, episodes=100, seed=0, keepers=3, takers=2, region=2500.0, field="ssl-b", max_episode_time=60.0))]
#[allow(clippy::too_many_arguments)]
fn keepaway_baseline(
    py: Python<'_>,
    policy: &str,
    episodes: u64,
    seed: u64,
    keepers: usize,
    takers: usize,
    region: f64,
    field: &str,
    max_episode_time: f64,
) -> PyResult<Vec<f64>> {
    let p = KeeperPolicy::parse(policy).map_err(env_error)?;
    let config = keepaway_config(keepers, takers, region, field, max_episode_time)?;
    py.detach(|| gym::keepaway::evaluate(&config, p, episodes, seed))
        .map_err(env_error)
}

/// The scoring task's core (see `gym::score`).
#[pyclass(unsendable, module = "robosoccer._robosoccer")]
struct ScoreCore {
    env: Score,
}

#[pymethods]
impl ScoreCore {
    #[new]
    #[pyo3(signature = (field="robocup97", max_episode_time=15.0, seed=0))]
    fn new(field: &str, max_episode_time: f64, seed: u64) -> PyResult<ScoreCore> {
        let config = ScoreConfig {
            field: parse_field(field)?,
            max_episode_time,
        };
        Ok(ScoreCore {
            env: Score::new(config, seed).map_err(env_error)?,
        })
    }

    #[pyo3(signature = (seed=None))]
    fn reset<'py>(&mut self, py: Python<'py>, seed: Option<u64>) -> PyResult<Bound<'py, PyAny>> {
        self.env.reset(seed);
        observation(py, &self.env)
    }

    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        left: f64,
        right: f64,
    ) -> PyResult<(Bound<'py, PyAny>, f64, bool, bool)> {
        let s = self.env.step(&[left, right]).map_err(env_error)?;
        Ok((
            observation(py, &self.env)?,
            s.reward,
            s.terminated,
            s.truncated,
        ))
    }

    fn frames(&self) -> u64 {
        self.env.frames()
    }

    fn state<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        state_arrays(py, self.env.state())
    }
}

/// A whole match for many agents (see `gym::soccer`).
#[pyclass(unsendable, module = "robosoccer._robosoccer")]
struct SoccerCore {
    env: Soccer,
}

#[pymethods]
impl SoccerCore {
    #[new]
    #[pyo3(signature = (home="chaser", away="chaser", controlled="home", mode="wheels", field="robocup97", duration=60.0, seed=0))]
    fn new(
        home: &str,
        away: &str,
        controlled: &str,
        mode: &str,
        field: &str,
        duration: f64,
        seed: u64,
    ) -> PyResult<SoccerCore> {
        let config = SoccerConfig {
            home: home.to_string(),
            away: away.to_string(),
            controlled: Controlled::parse(controlled).map_err(env_error)?,
            mode: ActionMode::parse(mode).map_err(env_error)?,
            field: parse_field(field)?,
            duration,
        };
        Ok(SoccerCore {
            env: Soccer::new(config, seed).map_err(env_error)?,
        })
    }

    /// Agent names, `blue_0` ... `yellow_4`, in the order of observation and action rows.
    fn agents(&self) -> Vec<String> {
        self.env
            .agents()
            .iter()
            .map(|id: &RobotId| format!("{}_{}", id.team, id.number))
            .collect()
    }

    fn observation_len(&self) -> usize {
        self.env.observation_len()
    }

    fn action_len(&self) -> usize {
        self.env.action_len()
    }

    #[pyo3(signature = (seed=None))]
    fn reset<'py>(&mut self, py: Python<'py>, seed: Option<u64>) -> PyResult<Bound<'py, PyAny>> {
        self.env.reset(seed);
        self.observe(py)
    }

    fn observe<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let (n, len) = (self.env.agents().len(), self.env.observation_len());
        let mut obs = vec![0.0f32; n * len];
        self.env.observe(&mut obs);
        array(py, obs, &[n, len])
    }

    /// (observations, rewards, time up); one action row per agent.
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArrayDyn<'py, f64>,
    ) -> PyResult<(Bound<'py, PyAny>, Vec<f64>, bool)> {
        let a = numbers(&actions)?;
        let (rewards, over) = self.env.step(&a).map_err(env_error)?;
        Ok((self.observe(py)?, rewards, over))
    }

    fn score(&self) -> (u32, u32) {
        let [b, y] = self.env.score();
        (b, y)
    }

    fn state<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        state_arrays(py, self.env.state())
    }
}

enum Batched {
    Keepaway(Batch<Keepaway>),
    Score(Batch<Score>),
}

/// N environments of one kind stepped together in Rust threads.
#[pyclass(unsendable, module = "robosoccer._robosoccer")]
struct VectorCore {
    batch: Batched,
    threads: rayon::ThreadPool,
}

macro_rules! with_batch {
    ($self:expr, $b:ident => $body:expr) => {
        match &mut $self.batch {
            Batched::Keepaway($b) => $body,
            Batched::Score($b) => $body,
        }
    };
}

#[pymethods]
impl VectorCore {
    /// `kind` is "keepaway" or "score"; `options` the keyword arguments of its core.
    #[new]
    #[pyo3(signature = (kind, num_envs, seed=0, threads=None, field=None, max_episode_time=None, keepers=3, takers=2, region=2500.0))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        kind: &str,
        num_envs: usize,
        seed: u64,
        threads: Option<usize>,
        field: Option<&str>,
        max_episode_time: Option<f64>,
        keepers: usize,
        takers: usize,
        region: f64,
    ) -> PyResult<VectorCore> {
        let seeds = (0..num_envs as u64).map(|i| seed.wrapping_add(i));
        let batch = match kind {
            "keepaway" => {
                let config = keepaway_config(
                    keepers,
                    takers,
                    region,
                    field.unwrap_or("ssl-b"),
                    max_episode_time.unwrap_or(60.0),
                )?;
                let envs = seeds
                    .map(|s| Keepaway::new(config.clone(), s))
                    .collect::<Result<Vec<_>, _>>()
                    .map_err(env_error)?;
                Batched::Keepaway(Batch::new(envs).map_err(env_error)?)
            }
            "score" => {
                let config = ScoreConfig {
                    field: parse_field(field.unwrap_or("robocup97"))?,
                    max_episode_time: max_episode_time.unwrap_or(15.0),
                };
                let envs = seeds
                    .map(|s| Score::new(config.clone(), s))
                    .collect::<Result<Vec<_>, _>>()
                    .map_err(env_error)?;
                Batched::Score(Batch::new(envs).map_err(env_error)?)
            }
            _ => {
                return Err(value_error(format!(
                    "unknown environment kind '{kind}' (valid: keepaway, score)"
                )))
            }
        };
        let threads = rayon::ThreadPoolBuilder::new()
            .num_threads(threads.unwrap_or(0))
            .build()
            .map_err(value_error)?;
        Ok(VectorCore { batch, threads })
    }

    fn num_envs(&mut self) -> usize {
        with_batch!(self, b => b.len())
    }

    fn observation_len(&mut self) -> usize {
        with_batch!(self, b => b.observation_len())
    }

    fn action_len(&mut self) -> usize {
        with_batch!(self, b => b.action_len())
    }

    #[pyo3(signature = (seed=None))]
    fn reset<'py>(&mut self, py: Python<'py>, seed: Option<u64>) -> PyResult<Bound<'py, PyAny>> {
        let (n, len) = with_batch!(self, b => (b.len(), b.observation_len()));
        let mut obs = vec![0.0f32; n * len];
        let pool = &self.threads;
        let batch = &mut self.batch;
        py.detach(|| {
            pool.install(|| match batch {
                Batched::Keepaway(b) => b.reset(seed, &mut obs),
                Batched::Score(b) => b.reset(seed, &mut obs),
            })
        });
        array(py, obs, &[n, len])
    }

    /// (observations, rewards, terminated, truncated), one row or number per environment.
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArrayDyn<'py, f64>,
    ) -> PyResult<(
        Bound<'py, PyAny>,
        Bound<'py, PyAny>,
        Bound<'py, PyAny>,
        Bound<'py, PyAny>,
    )> {
        let (n, len) = with_batch!(self, b => (b.len(), b.observation_len()));
        if actions.len() == 0 && n > 0 {
            return Err(value_error("no actions given"));
        }
        let a = numbers(&actions)?;
        let mut obs = vec![0.0f32; n * len];
        let mut rewards = vec![0.0f64; n];
        let mut terminated = vec![false; n];
        let mut truncated = vec![false; n];
        let pool = &self.threads;
        let batch = &mut self.batch;
        py.detach(|| {
            let out = gym::batch::Outputs {
                observations: &mut obs,
                rewards: &mut rewards,
                terminated: &mut terminated,
                truncated: &mut truncated,
            };
            pool.install(|| match batch {
                Batched::Keepaway(b) => b.step(&a, out),
                Batched::Score(b) => b.step(&a, out),
            })
        })
        .map_err(env_error)?;
        Ok((
            array(py, obs, &[n, len])?,
            array(py, rewards, &[n])?,
            array(py, terminated, &[n])?,
            array(py, truncated, &[n])?,
        ))
    }

    /// Camera frames simulated by all the environments together.
    fn frames(&mut self) -> u64 {
        match &self.batch {
            Batched::Keepaway(b) => b.envs().iter().map(|e| e.frames()).sum(),
            Batched::Score(b) => b.envs().iter().map(|e| e.frames()).sum(),
        }
    }
}

#[pymodule]
fn _robosoccer(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Match>()?;
    m.add_class::<KeepawayCore>()?;
    m.add_class::<ScoreCore>()?;
    m.add_class::<SoccerCore>()?;
    m.add_class::<VectorCore>()?;
    m.add_function(wrap_pyfunction!(tournament_json, m)?)?;
    m.add_function(wrap_pyfunction!(merge_tournaments_json, m)?)?;
    m.add_function(wrap_pyfunction!(keepaway_baseline, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
