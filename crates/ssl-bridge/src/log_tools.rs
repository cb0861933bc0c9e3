//! SSL log files read back (`robosoccer log`): what a log holds, every record of it, and its
//! vision and referee records published again on the network at the recorded pace.

use serde::Serialize;
use ssl::log::{self, types, LogError};
use std::collections::BTreeMap;
use std::net::SocketAddr;
use std::path::Path;
use std::time::{Duration, Instant};

#[derive(Debug, thiserror::Error)]
pub enum LogToolError {
    /// The file could not be opened as an SSL log.
    #[error("{file}: {source}")]
    Open { file: String, source: LogError },
    /// A record could not be read.
    #[error("{file}: {source}")]
    Read { file: String, source: LogError },
    #[error("cannot send: {0}")]
    Socket(std::io::Error),
    #[error("sending to {to}: {source}")]
    Send {
        to: SocketAddr,
        source: std::io::Error,
    },
    #[error("--speed must be 0 or more")]
    Speed,
}

/// What an SSL log holds: records per type, the time they span, the index.
#[derive(Debug, Clone, Serialize)]
pub struct LogInfo {
    pub file: String,
    pub records: u64,
    pub types: BTreeMap<String, u64>,
    pub first_timestamp_ns: Option<i64>,
    pub last_timestamp_ns: Option<i64>,
    pub span_s: f64,
    pub indexed_records: Option<usize>,
    /// The file ends inside a record: what came before it was read.
    pub truncated: bool,
    /// The reading error that ended the walk early, if any.
    pub error: Option<String>,
    /// Records by type number, in type order (for the text summary).
    #[serde(skip)]
    pub counts: BTreeMap<i32, u64>,
}

impl LogInfo {
    /// The summary a person reads.
    pub fn summary(&self) -> String {
        let mut text = format!(
            "{}: {} records over {:.3} s\n",
            self.file, self.records, self.span_s
        );
        for (k, n) in &self.counts {
            text += &format!("  {:<32} {n}\n", log::type_name(*k));
        }
        if let Some(n) = self.indexed_records {
            text += &format!("  indexed: {n} records\n");
        }
        if self.truncated {
            text += "  cut short after the last whole record\n";
        }
        text
    }
}

/// Walks every record of the log at `path`, calling `each` with it; `each` returns false to
/// stop early (a closed pipe). The summary counts what was walked.
pub fn walk(
    path: &Path,
    mut each: impl FnMut(&log::Record) -> bool,
) -> Result<LogInfo, LogToolError> {
    let file = path.display().to_string();
    let mut reader = log::open(path).map_err(|source| LogToolError::Open {
        file: file.clone(),
        source,
    })?;
    let mut counts: BTreeMap<i32, u64> = BTreeMap::new();
    let (mut first, mut last) = (None, None);
    let mut error = None;
    loop {
        let record = match reader.next_record() {
            Ok(Some(record)) => record,
            Ok(None) => break,
            Err(e) => {
                error = Some(e.to_string());
                break;
            }
        };
        *counts.entry(record.kind).or_insert(0) += 1;
        if record.kind != types::INDEX_2021 {
            first = first.or(Some(record.timestamp_ns));
            last = Some(record.timestamp_ns);
        }
        if !each(&record) {
            break;
        }
    }
    let indexed_records = std::fs::read(path)
        .ok()
        .and_then(|bytes| log::read_index(&bytes))
        .map(|offsets| offsets.len());
    let span_s = match (first, last) {
        (Some(a), Some(b)) => (b - a) as f64 / 1e9,
        _ => 0.0,
    };
    Ok(LogInfo {
        file,
        records: counts.values().sum(),
        types: counts
            .iter()
            .map(|(k, n)| (log::type_name(*k).to_string(), *n))
            .collect(),
        first_timestamp_ns: first,
        last_timestamp_ns: last,
        span_s,
        indexed_records,
        truncated: reader.truncated,
        error,
        counts,
    })
}

/// One record as a line: offset, timestamp, type and size, or (with `json`) those and
/// the decoded message as one JSON object.
pub fn record_line(record: &log::Record, json: bool) -> String {
    if json {
        let message = ssl::message_name(record.kind).and_then(|m| ssl::to_json(m, &record.payload));
        serde_json::json!({
            "offset": record.offset,
            "timestamp_ns": record.timestamp_ns,
            "type": record.kind,
            "type_name": log::type_name(record.kind),
            "size": record.payload.len(),
            "message": message,
        })
        .to_string()
    } else {
        format!(
            "{:>10} {:>20} {:<32} {:>6}",
            record.offset,
            record.timestamp_ns,
            log::type_name(record.kind),
            record.payload.len()
        )
    }
}

/// Publishes the log's vision (and tracker) records to `to` and its referee records to
/// `referee_to`, at the recorded pace times `speed` (0: as fast as possible). Returns how
/// many records were sent and the wall time it took.
pub fn publish(
    path: &Path,
    to: SocketAddr,
    referee_to: SocketAddr,
    speed: f64,
) -> Result<(u64, Duration), LogToolError> {
    if !(speed.is_finite() && speed >= 0.0) {
        return Err(LogToolError::Speed);
    }
    let file = path.display().to_string();
    let mut reader = log::open(path).map_err(|source| LogToolError::Open {
        file: file.clone(),
        source,
    })?;
    let read_error = |source| LogToolError::Read {
        file: file.clone(),
        source,
    };
    let vision = ssl::net::sender(to, None, 1).map_err(LogToolError::Socket)?;
    let referee = ssl::net::sender(referee_to, None, 1).map_err(LogToolError::Socket)?;
    let started = Instant::now();
    let mut first = None;
    let mut sent = 0u64;
    while let Some(record) = reader.next_record().map_err(read_error)? {
        let (socket, target) = match record.kind {
            types::VISION_2014 | types::VISION_TRACKER_2020 => (&vision, to),
            types::REFBOX_2013 => (&referee, referee_to),
            _ => continue,
        };
        let t0 = *first.get_or_insert(record.timestamp_ns);
        if speed > 0.0 {
            let due = ssl::log::seconds_between(t0, record.timestamp_ns) / speed;
            let ahead = due - started.elapsed().as_secs_f64();
            if ahead > 0.0 {
                std::thread::sleep(Duration::from_secs_f64(ahead));
            }
        }
        socket
            .send_to(&record.payload, target)
            .map_err(|source| LogToolError::Send { to: target, source })?;
        sent += 1;
    }
    Ok((sent, started.elapsed()))
}
