//! Files a match writes as it plays (`match --detections-out`, `--log`, `--record`): each
//! writer sees every frame; one that fails writes no more, and its error is told when the
//! match is over, naming the file.

use crate::game::Match;
use std::io::Write;
use std::path::PathBuf;

/// Something that writes a match frame by frame.
pub trait FrameWriter {
    /// Writes what `game` shows after its latest frame.
    fn write_frame(&mut self, game: &Match) -> std::io::Result<()>;
    /// Writes what is left and flushes.
    fn finish(self: Box<Self>) -> std::io::Result<()>;
}

/// A writer failed: the file and what went wrong.
#[derive(Debug, thiserror::Error)]
#[error("writing {}: {source}", path.display())]
pub struct WriteError {
    pub path: PathBuf,
    pub source: std::io::Error,
}

struct Entry {
    path: PathBuf,
    writer: Box<dyn FrameWriter>,
    failed: Option<std::io::Error>,
}

/// The writers of one match, in the order they were added.
#[derive(Default)]
pub struct Writers {
    entries: Vec<Entry>,
}

impl Writers {
    pub fn add(&mut self, path: PathBuf, writer: Box<dyn FrameWriter>) {
        self.entries.push(Entry {
            path,
            writer,
            failed: None,
        });
    }

    /// Every writer that has not failed writes the frame.
    pub fn write_frame(&mut self, game: &Match) {
        for entry in self.entries.iter_mut().filter(|e| e.failed.is_none()) {
            if let Err(e) = entry.writer.write_frame(game) {
                entry.failed = Some(e);
            }
        }
    }

    /// Finishes every writer; the first failure, if any, with its file.
    pub fn finish(self) -> Result<(), WriteError> {
        let mut first = None;
        for entry in self.entries {
            let failure = match entry.failed {
                Some(e) => Some(e),
                None => entry.writer.finish().err(),
            };
            if let (None, Some(source)) = (&first, failure) {
                first = Some(WriteError {
                    path: entry.path,
                    source,
                });
            }
        }
        first.map_or(Ok(()), Err)
    }
}

/// Every frame's detections, one JSON object a line (for `robosoccer track`).
pub struct DetectionsWriter<W: Write> {
    out: W,
}

impl<W: Write> DetectionsWriter<W> {
    pub fn new(out: W) -> DetectionsWriter<W> {
        DetectionsWriter { out }
    }
}

impl<W: Write> FrameWriter for DetectionsWriter<W> {
    fn write_frame(&mut self, game: &Match) -> std::io::Result<()> {
        match game.last_detections() {
            Some(frame) => {
                // One line in one write, handed to the file each frame: a killed match
                // leaves whole lines and at most a last one cut short, which `track`
                // skips.
                let mut line = serde_json::to_string(frame).map_err(std::io::Error::other)?;
                line.push('\n');
                self.out.write_all(line.as_bytes())?;
                self.out.flush()
            }
            None => Ok(()),
        }
    }

    fn finish(mut self: Box<Self>) -> std::io::Result<()> {
        self.out.flush()
    }
}

/// Writes `bytes` to `path` whole or not at all: into a temporary file beside it, synced,
/// then renamed over `path` (a rename is atomic), so that a process killed mid-write
/// leaves the old file or none, never a torn one.
pub fn write_atomically(path: &std::path::Path, bytes: &[u8]) -> std::io::Result<()> {
    let name = path
        .file_name()
        .ok_or_else(|| std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a file name"))?;
    let mut temporary = name.to_os_string();
    temporary.push(format!(".tmp-{}", std::process::id()));
    let temporary = path.with_file_name(temporary);
    let result = (|| {
        let mut file = std::fs::File::create(&temporary)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        std::fs::rename(&temporary, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&temporary);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_atomic_write_replaces_the_file_whole_and_leaves_no_temporary() {
        let dir = std::env::temp_dir().join(format!("robosoccer-atomic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("report.json");
        write_atomically(&path, b"{\"a\": 1}").unwrap();
        write_atomically(&path, b"{\"a\": 2}").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"{\"a\": 2}");
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
        // A directory that does not exist: an error, and nothing left behind.
        assert!(write_atomically(&dir.join("no/such/dir.json"), b"x").is_err());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
