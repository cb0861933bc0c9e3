//! The match report: one JSON object (`--json`) or a short summary for a person.

use crate::game::Match;
use field::TeamColor;
use serde::Serialize;
use serde_json::Value;
use sim::{MatchEvent, MatchEventKind, TeamStats};
use std::fmt::Write;
use tracking::IdentityAudit;

#[derive(Debug, Clone, Serialize)]
pub struct Score {
    pub home: u32,
    pub away: u32,
}

#[derive(Debug, Clone, Serialize)]
pub struct Stats {
    pub home: TeamStats,
    pub away: TeamStats,
}

#[derive(Debug, Clone, Serialize)]
pub struct Tracking {
    pub association: String,
    pub home: IdentityAudit,
    pub away: IdentityAudit,
}

/// Everything `robosoccer match` reports. Home is blue, away is yellow.
#[derive(Debug, Clone, Serialize)]
pub struct MatchReport {
    pub home: String,
    pub away: String,
    pub seed: u64,
    pub field: String,
    pub perception: String,
    /// The loop's latency (`--latency`), when there was one.
    #[serde(skip_serializing_if = "String::is_empty")]
    pub latency: String,
    pub duration_s: f64,
    pub score: Score,
    /// Events in time order; in JSON a `team` is `"home"` or `"away"`.
    #[serde(serialize_with = "events_by_side")]
    pub events: Vec<MatchEvent>,
    pub stats: Stats,
    /// How each team's tracker kept the robots' identities (`detections` perception).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tracking: Option<Tracking>,
    /// The command server's counters, when the brains ran as separate processes.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub command_server: Option<command::ServerStatus>,
    /// What `--faults` injected into the home team's loop, and how its tracker came back.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub faults: Option<FaultsReport>,
    pub sim_time_s: f64,
    pub wall_time_s: f64,
}

/// The faults of a match (`--faults`): the spec, the counts, the recoveries.
#[derive(Debug, Clone, Serialize)]
pub struct FaultsReport {
    pub spec: String,
    pub injected: faults::FaultCounts,
    pub recoveries: Vec<crate::game::Recovery>,
}

/// Serialises events with each team colour written as its side.
fn events_by_side<S: serde::Serializer>(
    events: &[MatchEvent],
    serializer: S,
) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeSeq;
    let mut seq = serializer.serialize_seq(Some(events.len()))?;
    for event in events {
        let mut value = serde_json::to_value(event).map_err(serde::ser::Error::custom)?;
        if let Some(team) = value.get_mut("team") {
            let side = if team.as_str() == Some("blue") {
                "home"
            } else {
                "away"
            };
            *team = Value::from(side);
        }
        seq.serialize_element(&value)?;
    }
    seq.end()
}

/// "home" for blue, "away" for yellow.
pub fn side_name(color: TeamColor) -> &'static str {
    match color {
        TeamColor::Blue => "home",
        TeamColor::Yellow => "away",
    }
}

impl MatchReport {
    pub fn new(game: &Match, wall_time_s: f64) -> MatchReport {
        let referee = game.referee();
        let events = game.events().to_vec();
        MatchReport {
            home: game.config().home.clone(),
            away: game.config().away.clone(),
            seed: game.config().seed,
            field: game.config().field.name().to_string(),
            perception: game.config().perception.name().to_string(),
            latency: crate::tournament::latency_spec(game.config().latency),
            duration_s: game.duration(),
            score: Score {
                home: referee.score(TeamColor::Blue),
                away: referee.score(TeamColor::Yellow),
            },
            events,
            stats: Stats {
                home: *referee.stats(TeamColor::Blue),
                away: *referee.stats(TeamColor::Yellow),
            },
            tracking: (game.config().perception != crate::Perception::Truth).then(|| {
                let [home, away] = game.audits().clone();
                Tracking {
                    association: game.config().association.name().to_string(),
                    home,
                    away,
                }
            }),
            command_server: game.agents().map(|a| a.server.status()),
            faults: game.fault_counts().map(|injected| FaultsReport {
                spec: game.config().faults.to_spec(),
                injected,
                recoveries: game.recoveries().to_vec(),
            }),
            sim_time_s: game.time(),
            wall_time_s,
        }
    }

    /// The report as one line of JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }

    /// A few lines for a person: score, goals, key figures.
    pub fn summary(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "{} {} - {} {}    ({}, {}{}, seed {}, {:.0} s)",
            self.home,
            self.score.home,
            self.score.away,
            self.away,
            self.field,
            self.perception,
            if self.latency.is_empty() {
                String::new()
            } else {
                format!(", latency {}", self.latency)
            },
            self.seed,
            self.duration_s
        );
        let name = |color: TeamColor| match color {
            TeamColor::Blue => self.home.as_str(),
            TeamColor::Yellow => self.away.as_str(),
        };
        let (mut stuck, mut out_of_play) = (0, 0);
        let (mut role_switches, mut formation_switches) = ([0u32; 2], [0u32; 2]);
        for event in &self.events {
            match &event.kind {
                MatchEventKind::Goal {
                    team,
                    scorer,
                    own_goal,
                    passes_before,
                } => {
                    let mut who = match (scorer, own_goal) {
                        (Some(n), _) => format!("robot {n}"),
                        (None, true) => "own goal".to_string(),
                        (None, false) => "untouched".to_string(),
                    };
                    if *passes_before > 0 {
                        let _ = write!(who, " after {passes_before} passes in a row");
                    }
                    let _ = writeln!(
                        out,
                        "  goal  {:6.1} s  {} ({}), {}",
                        event.t,
                        name(*team),
                        side_name(*team),
                        who
                    );
                }
                MatchEventKind::StuckBall { .. } => stuck += 1,
                MatchEventKind::RoleSwitch { team, .. } => role_switches[team.index()] += 1,
                MatchEventKind::FormationSwitch { team, .. } => {
                    formation_switches[team.index()] += 1
                }
                MatchEventKind::BallOut { .. } => out_of_play += 1,
                _ => {}
            }
        }
        let (h, a) = (&self.stats.home, &self.stats.away);
        let possession = h.possession_s + a.possession_s;
        let pct = |p: f64| {
            if possession > 0.0 {
                100.0 * p / possession
            } else {
                0.0
            }
        };
        let mut row = |label: &str, home: String, away: String| {
            let _ = writeln!(out, "  {label:<18} {home:>9} {away:>9}");
        };
        row("", "home".into(), "away".into());
        row("touches", h.touches.to_string(), a.touches.to_string());
        row(
            "passes completed",
            h.passes_completed.to_string(),
            a.passes_completed.to_string(),
        );
        row(
            "role switches",
            role_switches[0].to_string(),
            role_switches[1].to_string(),
        );
        row(
            "formation switches",
            formation_switches[0].to_string(),
            formation_switches[1].to_string(),
        );
        row(
            "possession",
            format!("{:.0}%", pct(h.possession_s)),
            format!("{:.0}%", pct(a.possession_s)),
        );
        row(
            "distance (m)",
            format!("{:.0}", h.distance_m),
            format!("{:.0}", a.distance_m),
        );
        let _ = writeln!(
            out,
            "  restarts: {stuck} stuck ball, {out_of_play} out of play"
        );
        if let Some(server) = &self.command_server {
            let r = &server.rejections;
            let _ = writeln!(
                out,
                "  command server: {} commands accepted; dropped: {} forged, {} replayed, {} out of date, {} unregistered, {} malformed, {} not finite; {} lost; radio {} frames sent, {} dropped",
                server.accepted,
                r.forged,
                r.replayed,
                r.out_of_date,
                r.unregistered,
                r.malformed,
                r.not_finite,
                server.lost,
                server.radio_frames_sent,
                server.radio_frames_dropped
            );
        }
        let speed = if self.wall_time_s > 0.0 {
            self.sim_time_s / self.wall_time_s
        } else {
            0.0
        };
        let _ = write!(
            out,
            "  played {:.0} s in {:.2} s of wall time ({:.0}x real time)",
            self.sim_time_s, self.wall_time_s, speed
        );
        out
    }
}
