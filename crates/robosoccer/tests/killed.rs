//! A match killed (`kill -9`) while it writes its files (`--record`, `--detections-out`,
//! `--log`) leaves files our readers read, each up to its last whole record.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Duration;

fn frames_in_detections(path: &Path) -> (usize, usize) {
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let profile = field::FieldProfile::Robocup97.profile();
    let config = tracking::TrackerConfig::for_profile(&profile);
    let mut frames = 0;
    let skipped =
        tracking::recorded::track_lines(file, &profile, config, 0.0, 5, |_| frames += 1).unwrap();
    (frames, skipped.len())
}

#[test]
fn a_match_killed_mid_write_leaves_files_that_read_to_their_last_record() {
    let dir = std::env::temp_dir().join(format!("robosoccer-killed-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // Killed at moments spread over the first second and a half of writing.
    for (k, after_ms) in [150u64, 400, 700, 1100, 1500].into_iter().enumerate() {
        let record = dir.join(format!("{k}.jsonl"));
        let detections = dir.join(format!("{k}.detections"));
        let log = dir.join(format!("{k}.log"));
        let mut child = Command::new(env!("CARGO_BIN_EXE_robosoccer"))
            .args(["match", "--duration", "600", "--record"])
            .arg(&record)
            .arg("--detections-out")
            .arg(&detections)
            .arg("--log")
            .arg(&log)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_millis(after_ms));
        child.kill().unwrap(); // SIGKILL
        let status = child.wait().unwrap();
        assert!(!status.success(), "the match ended before it was killed");

        // The match recording: the scene and every whole frame.
        if let Ok(recording) = viewer::recording::load_recording(&record) {
            assert!(!recording.frames.is_empty());
        } else {
            // Killed before its first frame: the file holds the scene at most.
            let text = std::fs::read_to_string(&record).unwrap_or_default();
            assert!(text.lines().count() <= 1, "{k}: {text:.200}");
        }
        // The detections: whole lines, and at most the last one cut short.
        let (frames, skipped) = frames_in_detections(&detections);
        assert!(skipped <= 1, "{k}: {skipped} lines skipped");
        // The SSL log: every record whole, to the last.
        let mut reader = ssl::log::open(&log).unwrap();
        let mut records = 0;
        while let Some(_record) = reader.next_record().unwrap() {
            records += 1;
        }
        if k >= 2 {
            assert!(
                frames > 0 && records > 0,
                "{k}: {frames} frames, {records} records"
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_tournament_killed_before_its_end_leaves_no_report_and_a_finished_one_a_whole_one() {
    let dir = std::env::temp_dir().join(format!("robosoccer-killed-t-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("shard.json");
    let bin = env!("CARGO_BIN_EXE_robosoccer");
    let mut child = Command::new(bin)
        .args(["tournament", "--games", "400", "--duration", "60", "--out"])
        .arg(&out)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(500));
    child.kill().unwrap();
    let _ = child.wait();
    assert!(!out.exists(), "a killed tournament wrote a report");
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        0,
        "a temporary file was left"
    );
    let done = Command::new(bin)
        .args(["tournament", "--games", "2", "--duration", "5", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(done.status.success());
    let merged = Command::new(bin)
        .args(["tournament", "merge", "--json"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        merged.status.success(),
        "{}",
        String::from_utf8_lossy(&merged.stderr)
    );
    let _ = std::fs::remove_dir_all(&dir);
}
