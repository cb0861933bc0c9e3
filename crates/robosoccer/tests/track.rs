//! `robosoccer track` on a stream recorded by `robosoccer match --detections-out`.

use serde_json::Value;
use std::process::Command;

fn robosoccer(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_robosoccer"))
        .args(args)
        .output()
        .expect("the robosoccer binary runs")
}

#[test]
fn a_recorded_match_is_tracked_with_all_its_robots() {
    let dir = std::env::temp_dir().join(format!("robosoccer-track-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("detections.jsonl");
    let path = file.to_str().unwrap();
    let out = robosoccer(&[
        "match",
        "--duration",
        "20",
        "--seed",
        "3",
        "--detections-out",
        path,
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let recorded = std::fs::read_to_string(&file).unwrap();
    assert_eq!(recorded.lines().count(), 600, "one line per frame at 30 Hz");

    let out = robosoccer(&["track", path, "--json", "--predict", "0.5"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let frames: Vec<Value> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(frames.len(), 600);
    for frame in &frames[5..] {
        // Five robots a side, never a spurious one among them, and the ball kept.
        let robots = frame["robots"].as_array().unwrap();
        assert_eq!(robots.len(), 10, "{frame}");
        for team in ["blue", "yellow"] {
            let ids: Vec<u64> = robots
                .iter()
                .filter(|r| r["team"] == team)
                .map(|r| r["id"].as_u64().unwrap())
                .collect();
            assert_eq!(ids, vec![0, 1, 2, 3, 4]);
        }
        let t = frame["t"].as_f64().unwrap();
        if !frame["ball"].is_null() {
            assert!((frame["ball"]["predicted"]["t"].as_f64().unwrap() - t - 0.5).abs() < 1e-9);
        }
    }
    // The referee's placements (kick-offs, stuck balls) make the ball jump: it is lost
    // for about half a second each time and found again.
    let with_ball = frames.iter().filter(|f| !f["ball"].is_null()).count();
    assert!(with_ball > 540, "{with_ball}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_lines_are_reported_by_number_and_skipped() {
    let dir = std::env::temp_dir().join(format!("robosoccer-badtrack-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("bad.jsonl");
    std::fs::write(
        &file,
        "{\"t\": 0.0, \"balls\": [], \"robots\": [{\"team\": \"blue\", \"x\": 0, \"y\": 0}]}\n\
         {\"t\": 0.033, \"balls\": [], \"robots\": [{\"team\": \"green\", \"x\": 0, \"y\": 0}]}\n\
         {\"t\": 0.066, \"balls\": [{\"x\": NaN, \"y\": 0}], \"robots\": []}\n\
         {\"t\": -1.0, \"balls\": [], \"robots\": []}\n\
         {\"balls\": [], \"robots\": []}\n\
         {\"t\": 0.1, \"balls\": [], \"robots\": [{\"team\": \"blue\", \"x\": 5, \"y\": 0}]}\n",
    )
    .unwrap();
    let out = robosoccer(&["track", file.to_str().unwrap(), "--json", "--robots", "1"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    for line in 2..=5 {
        assert!(
            stderr.contains(&format!("bad.jsonl:{line}: skipped")),
            "{stderr}"
        );
    }
    assert!(stderr.contains("backwards"), "{stderr}");
    assert!(!stderr.contains("panicked"));
    assert_eq!(
        String::from_utf8_lossy(&out.stdout).lines().count(),
        2,
        "the good lines are tracked"
    );
    let missing = robosoccer(&["track", dir.join("absent.jsonl").to_str().unwrap()]);
    assert_eq!(missing.status.code(), Some(2));
    std::fs::remove_dir_all(&dir).ok();
}
