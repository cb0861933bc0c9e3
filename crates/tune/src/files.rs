//! A tune's directory: `state.json` (the setup and every generation scored), the parts of
//! a sharded generation, `best.toml` (the recommended agreement), `curve.png` and
//! `final.json`. Every file is written whole or not at all, so a killed tune resumes from
//! its last whole generation.

use crate::tuner::{FinalEvaluation, Part, TuneState, Tuner};
use engine::writers::write_atomically;
use serde::de::DeserializeOwned;
use std::path::{Path, PathBuf};

pub const STATE: &str = "state.json";
pub const BEST: &str = "best.toml";
pub const CURVE: &str = "curve.png";
pub const FINAL: &str = "final.json";

/// A file that cannot be read or written: its path and the problem, in one line.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{path}: {problem}")]
pub struct FileError {
    pub path: String,
    pub problem: String,
}

fn error(path: &Path, problem: impl ToString) -> FileError {
    FileError {
        path: path.display().to_string(),
        problem: problem.to_string(),
    }
}

/// The file name of shard `index` of `count` of generation `generation`.
pub fn part_name(generation: usize, index: u64, count: u64) -> String {
    format!("gen-{generation}-shard-{index}-of-{count}.json")
}

/// Reads a JSON file of ours; `what` names its kind in errors.
pub fn read_json<T: DeserializeOwned>(path: &Path, what: &str) -> Result<T, FileError> {
    let text = std::fs::read_to_string(path).map_err(|e| error(path, e))?;
    serde_json::from_str(&text).map_err(|e| error(path, format!("not {what}: {e}")))
}

/// The state in `dir`, if there is one.
pub fn read_state(dir: &Path) -> Result<Option<(String, TuneState)>, FileError> {
    let path = dir.join(STATE);
    if !path.exists() {
        return Ok(None);
    }
    let state = read_json(&path, "a tune state")?;
    Ok(Some((path.display().to_string(), state)))
}

/// The parts of generation `generation` found in `dir`, by name.
pub fn read_parts(dir: &Path, generation: usize) -> Result<Vec<(String, Part)>, FileError> {
    let prefix = format!("gen-{generation}-shard-");
    let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| error(dir, e))?
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with(&prefix) && n.ends_with(".json"))
        })
        .collect();
    paths.sort();
    paths
        .iter()
        .map(|p| Ok((p.display().to_string(), read_json(p, "a tune part")?)))
        .collect()
}

pub fn write_json(path: &Path, value: &impl serde::Serialize) -> Result<(), FileError> {
    let text = serde_json::to_string_pretty(value).map_err(|e| error(path, e))?;
    write_atomically(path, text.as_bytes()).map_err(|e| error(path, e))
}

/// Writes the state, the recommended agreement and the curve after a generation.
pub fn save(dir: &Path, tuner: &Tuner, state: &TuneState) -> Result<(), FileError> {
    write_json(&dir.join(STATE), state)?;
    let values = tuner
        .recommended(state)
        .map_err(|e| error(&dir.join(BEST), e))?;
    write_best(&dir.join(BEST), tuner, state, &values)?;
    let curve = dir.join(CURVE);
    crate::curve::draw(state, &curve).map_err(|e| error(&curve, e))
}

/// The agreement for `values`, with a header that says where it came from and what
/// changed.
pub fn write_best(
    path: &Path,
    tuner: &Tuner,
    state: &TuneState,
    values: &[f64],
) -> Result<(), FileError> {
    let agreement = tuner.agreement(values).map_err(|e| error(path, e))?;
    let body = toml::to_string(&agreement).map_err(|e| error(path, e))?;
    let setup = &tuner.setup;
    let base = setup
        .space
        .values_of(&setup.base)
        .map_err(|e| error(path, e))?;
    let mut header = format!(
        "# The locker-room agreement tuned by `robosoccer tune` (CMA-ES): the search's mean after\n\
         # {} generation(s) of {} game(s) a candidate against {}, seeds from {}.\n\
         # Play it with --team-config (every key written out, defaults included). Tuned:\n",
        state.generations.len(),
        setup.games,
        setup.opponents.join(", "),
        setup.seed,
    );
    let tuned = setup
        .space
        .values_of(&agreement)
        .map_err(|e| error(path, e))?;
    for ((p, v), b) in setup.space.param.iter().zip(&tuned).zip(&base) {
        header.push_str(&format!("#   {} = {v} (was {b})\n", p.key));
    }
    write_atomically(path, format!("{header}\n{body}").as_bytes()).map_err(|e| error(path, e))
}

pub fn write_final(dir: &Path, evaluation: &FinalEvaluation) -> Result<(), FileError> {
    write_json(&dir.join(FINAL), evaluation)
}
