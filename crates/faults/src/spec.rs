//! `--faults SPEC`: comma-separated faults, e.g.
//! `vision-dropout=0.3,blackout=2s@60s,radio-burst=0.5s/10s`. Times take `s` or `ms`
//! (a bare number is seconds).

use serde::{Deserialize, Serialize};
use std::fmt;

/// One fault; times are match seconds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "fault", rename_all = "kebab-case")]
pub enum Fault {
    VisionDropout { probability: f64 },
    Blackout { at: f64, length: f64 },
    Jitter { max: f64 },
    LatencySpike { delay: f64, at: f64, length: f64 },
    DeadRobot { robot: u8, at: f64 },
    RadioBurst { length: f64, period: f64 },
    BrainCrash { robot: u8, at: f64 },
}

impl Fault {
    /// Whether the fault strikes the camera feed (rather than the radio or a brain).
    pub fn strikes_vision(&self) -> bool {
        matches!(
            self,
            Fault::VisionDropout { .. }
                | Fault::Blackout { .. }
                | Fault::Jitter { .. }
                | Fault::LatencySpike { .. }
        )
    }

    /// When the fault ends (`None`: it never does, or it recurs).
    pub fn ends(&self) -> Option<f64> {
        match *self {
            Fault::Blackout { at, length } | Fault::LatencySpike { at, length, .. } => {
                Some(at + length)
            }
            Fault::BrainCrash { at, .. } => Some(at),
            _ => None,
        }
    }
}

impl fmt::Display for Fault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Fault::VisionDropout { probability } => write!(f, "vision-dropout={probability}"),
            Fault::Blackout { at, length } => write!(f, "blackout={length}s@{at}s"),
            Fault::Jitter { max } => write!(f, "jitter={}ms", max * 1000.0),
            Fault::LatencySpike { delay, at, length } => {
                write!(f, "latency-spike={}ms@{at}s+{length}s", delay * 1000.0)
            }
            Fault::DeadRobot { robot, at } => write!(f, "dead-robot={robot}@{at}s"),
            Fault::RadioBurst { length, period } => write!(f, "radio-burst={length}s/{period}s"),
            Fault::BrainCrash { robot, at } => write!(f, "brain-crash={robot}@{at}s"),
        }
    }
}

/// Every fault of a match.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct FaultSpec {
    pub faults: Vec<Fault>,
}

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SpecError {
    #[error("fault '{0}' is not NAME=VALUE (vision-dropout, blackout, jitter, latency-spike, dead-robot, radio-burst, brain-crash)")]
    Form(String),
    #[error("unknown fault '{0}' (vision-dropout, blackout, jitter, latency-spike, dead-robot, radio-burst, brain-crash)")]
    Unknown(String),
    #[error("fault '{fault}': {reason}")]
    Value { fault: String, reason: String },
}

impl FaultSpec {
    pub fn parse(text: &str) -> Result<FaultSpec, SpecError> {
        let mut faults = Vec::new();
        for part in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
            let (name, value) = part
                .split_once('=')
                .ok_or_else(|| SpecError::Form(part.to_string()))?;
            let bad = |reason: &str| SpecError::Value {
                fault: part.to_string(),
                reason: reason.to_string(),
            };
            let fault = match name.trim() {
                "vision-dropout" => {
                    let probability: f64 = value
                        .trim()
                        .parse()
                        .map_err(|_| bad("a probability from 0 to 1"))?;
                    if !(0.0..=1.0).contains(&probability) {
                        return Err(bad("a probability from 0 to 1"));
                    }
                    Fault::VisionDropout { probability }
                }
                "blackout" => {
                    let (length, at) =
                        at_time(value).ok_or_else(|| bad("LENGTH@TIME, e.g. 2s@60s"))?;
                    Fault::Blackout {
                        at,
                        length: duration(length).ok_or_else(|| bad("LENGTH@TIME, e.g. 2s@60s"))?,
                    }
                }
                "jitter" => Fault::Jitter {
                    max: duration(value).ok_or_else(|| bad("a duration, e.g. 10ms"))?,
                },
                "latency-spike" => {
                    let form = "DELAY@TIME[+LENGTH], e.g. 200ms@90s";
                    let (delay, when) = value.split_once('@').ok_or_else(|| bad(form))?;
                    let (at, length) = match when.split_once('+') {
                        Some((at, length)) => (at, duration(length).ok_or_else(|| bad(form))?),
                        None => (when, crate::DEFAULT_SPIKE_LENGTH),
                    };
                    Fault::LatencySpike {
                        delay: duration(delay).ok_or_else(|| bad(form))?,
                        at: duration(at).ok_or_else(|| bad(form))?,
                        length,
                    }
                }
                "dead-robot" | "brain-crash" => {
                    let form = "ROBOT@TIME, e.g. 3@120s";
                    let (robot, at) = at_time(value).ok_or_else(|| bad(form))?;
                    let robot: u8 = robot.trim().parse().map_err(|_| bad(form))?;
                    if name.trim() == "dead-robot" {
                        Fault::DeadRobot { robot, at }
                    } else {
                        Fault::BrainCrash { robot, at }
                    }
                }
                "radio-burst" => {
                    let form = "LENGTH/PERIOD, e.g. 0.5s/10s";
                    let (length, period) = value.split_once('/').ok_or_else(|| bad(form))?;
                    let length = duration(length).ok_or_else(|| bad(form))?;
                    let period = duration(period).ok_or_else(|| bad(form))?;
                    if period <= 0.0 || length > period {
                        return Err(bad("the burst must be shorter than a positive period"));
                    }
                    Fault::RadioBurst { length, period }
                }
                other => return Err(SpecError::Unknown(other.to_string())),
            };
            faults.push(fault);
        }
        Ok(FaultSpec { faults })
    }

    pub fn is_empty(&self) -> bool {
        self.faults.is_empty()
    }

    /// The spec as `--faults` takes it.
    pub fn to_spec(&self) -> String {
        let parts: Vec<String> = self.faults.iter().map(|f| f.to_string()).collect();
        parts.join(",")
    }

    /// Whether any fault strikes the camera feed (these need one: not `truth` perception).
    pub fn strikes_vision(&self) -> bool {
        self.faults.iter().any(Fault::strikes_vision)
    }

    /// For a served simulator (`sim --serve`), whose clients' brains are not ours to
    /// crash: the spec, or why it cannot be served.
    pub fn for_served_simulator(&self) -> Result<&FaultSpec, &'static str> {
        if self
            .faults
            .iter()
            .any(|f| matches!(f, Fault::BrainCrash { .. }))
        {
            return Err("--faults: brain-crash strikes our own brains (match, tournament), not a served simulator's clients");
        }
        Ok(self)
    }

    /// The robot numbers the spec names (dead robots, crashed brains).
    pub fn robots(&self) -> impl Iterator<Item = u8> + '_ {
        self.faults.iter().filter_map(|f| match *f {
            Fault::DeadRobot { robot, .. } | Fault::BrainCrash { robot, .. } => Some(robot),
            _ => None,
        })
    }
}

/// `X@TIME`: X, and the time in seconds.
fn at_time(value: &str) -> Option<(&str, f64)> {
    let (x, at) = value.split_once('@')?;
    Some((x, duration(at)?))
}

/// `2s`, `10ms`, `0.5` (seconds): finite, not negative.
fn duration(text: &str) -> Option<f64> {
    let text = text.trim();
    let (number, scale) = if let Some(ms) = text.strip_suffix("ms") {
        (ms, 1e-3)
    } else if let Some(s) = text.strip_suffix('s') {
        (s, 1.0)
    } else {
        (text, 1.0)
    };
    let v: f64 = number.trim().parse().ok()?;
    (v.is_finite() && v >= 0.0).then_some(v * scale)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_fault_of_the_issue_parses_and_prints_back() {
        let text = "vision-dropout=0.3,blackout=2s@60s,jitter=10ms,dead-robot=3@120s,radio-burst=0.5s/10s,brain-crash=2@30s,latency-spike=200ms@90s";
        let spec = FaultSpec::parse(text).unwrap();
        assert_eq!(spec.faults.len(), 7);
        assert_eq!(
            spec.faults[1],
            Fault::Blackout {
                at: 60.0,
                length: 2.0
            }
        );
        assert_eq!(spec.faults[2], Fault::Jitter { max: 0.01 });
        assert_eq!(
            spec.faults[6],
            Fault::LatencySpike {
                delay: 0.2,
                at: 90.0,
                length: 1.0
            }
        );
        assert_eq!(FaultSpec::parse(&spec.to_spec()).unwrap(), spec);
        assert_eq!(spec.robots().collect::<Vec<_>>(), vec![3, 2]);
        assert!(FaultSpec::parse("").unwrap().is_empty());
    }

    #[test]
    fn bad_specs_are_typed_errors_naming_the_fault() {
        for bad in [
            "vision-dropout",
            "vision-dropout=1.5",
            "vision-dropout=nan",
            "blackout=2s",
            "blackout=-2s@3s",
            "jitter=fast",
            "dead-robot=300@1s",
            "radio-burst=2s/1s",
            "radio-burst=0.5s/0s",
            "latency-spike=200ms",
            "earthquake=1",
        ] {
            let e = FaultSpec::parse(bad).unwrap_err();
            let name = bad.split('=').next().unwrap_or(bad);
            assert!(e.to_string().contains(name), "{bad}: {e}");
        }
    }
}
