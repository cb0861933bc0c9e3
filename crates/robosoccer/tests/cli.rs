//! Whole matches through the `robosoccer` binary, as a user runs them.

use serde_json::Value;
use std::process::{Command, Output};

fn robosoccer(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_robosoccer"))
        .args(args)
        .output()
        .expect("the robosoccer binary runs")
}

fn json_match(args: &[&str]) -> Value {
    let mut all = vec!["match", "--json"];
    all.extend_from_slice(args);
    let out = robosoccer(&all);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

#[test]
fn chaser_beats_idle_and_the_same_seed_replays_the_same_match() {
    let a = json_match(&["--home", "chaser", "--away", "idle", "--seed", "5"]);
    let score = &a["score"];
    assert!(
        score["home"].as_u64() > score["away"].as_u64(),
        "chaser must be ahead: {score}"
    );
    assert_eq!(a["duration_s"], 600.0);
    assert!(a["sim_time_s"].as_f64().unwrap() >= 600.0 - 1e-6);
    let goals: Vec<&Value> = a["events"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["kind"] == "goal")
        .collect();
    assert_eq!(
        goals.len() as u64,
        score["home"].as_u64().unwrap() + score["away"].as_u64().unwrap()
    );
    for goal in &goals {
        assert!(goal["team"] == "home" || goal["team"] == "away");
        assert!(goal["scorer"].is_null() || goal["scorer"].is_u64());
    }
    assert!(a["events"]
        .as_array()
        .unwrap()
        .iter()
        .any(|e| e["kind"] == "half_time"));

    let mut b = json_match(&["--home", "chaser", "--away", "idle", "--seed", "5"]);
    let mut a = a;
    a.as_object_mut().unwrap().remove("wall_time_s");
    b.as_object_mut().unwrap().remove("wall_time_s");
    assert_eq!(a, b, "same seed, same match");

    let mut c = json_match(&["--home", "chaser", "--away", "idle", "--seed", "6"]);
    c.as_object_mut().unwrap().remove("wall_time_s");
    assert_ne!(a["events"], c["events"], "another seed, another match");
}

#[test]
fn every_field_profile_and_perception_mode_plays() {
    for field in ["robocup97", "ssl-b", "ssl-a"] {
        for perception in ["truth", "detections"] {
            let report = json_match(&[
                "--field",
                field,
                "--perception",
                perception,
                "--duration",
                "20",
            ]);
            assert_eq!(report["field"], field);
            assert_eq!(report["perception"], perception);
            assert!((report["sim_time_s"].as_f64().unwrap() - 20.0).abs() < 0.05);
            let kickoffs = report["events"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|e| e["kind"] == "kickoff")
                .count();
            assert!(kickoffs >= 2, "the first kick-off and the second half's");
        }
    }
}

#[test]
fn the_summary_names_the_score_and_the_speed() {
    let out = robosoccer(&[
        "match",
        "--home",
        "idle",
        "--away",
        "idle",
        "--duration",
        "5",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.starts_with("idle 0 - 0 idle"), "{text}");
    assert!(text.contains("real time"), "{text}");
}

/// A bad flag: exit code 2, one line on stderr that names the valid choices, no panic.
fn assert_refused(args: &[&str], expected: &[&str]) {
    let out = robosoccer(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
    assert_eq!(
        stderr.trim_end().lines().count(),
        1,
        "{args:?}: one line, got {stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    for word in expected {
        assert!(
            stderr.contains(word),
            "{args:?}: '{word}' missing from {stderr}"
        );
    }
    assert!(out.stdout.is_empty());
}

#[test]
fn bad_input_is_refused_with_one_clear_line() {
    assert_refused(
        &["match", "--home", "brazil"],
        &["brazil", "idle", "chaser"],
    );
    assert_refused(
        &["match", "--away", "brazil"],
        &["brazil", "idle", "chaser"],
    );
    assert_refused(
        &["match", "--field", "mars"],
        &["mars", "robocup97", "ssl-b", "ssl-a"],
    );
    assert_refused(
        &["match", "--perception", "telepathy"],
        &["telepathy", "truth", "detections"],
    );
    assert_refused(&["match", "--duration", "-5"], &["-5", "positive"]);
    assert_refused(&["match", "--duration", "soon"], &["soon", "positive"]);
    assert_refused(&["match", "--seed", "lucky"], &["lucky", "whole number"]);
    assert_refused(&["match", "--seed", "-1"], &["-1"]);
    assert_refused(&["match", "--frobnicate"], &["--frobnicate"]);
    assert_refused(&["kickabout"], &["kickabout"]);
}

#[test]
fn latency_is_named_in_the_report_and_a_bad_spec_is_refused() {
    let args = ["--seed", "2", "--duration", "20"];
    let late = json_match(&[&args[..], &["--latency", "paper"]].concat());
    assert_eq!(late["latency"], "vision=66.667ms,command=17ms,jitter=8ms");
    let instant = json_match(&args);
    assert!(instant.get("latency").is_none(), "no latency, no key");
    assert_ne!(late["events"], instant["events"]);
    assert_refused(&["match", "--latency", "soon"], &["soon", "--latency"]);
    assert_refused(
        &["match", "--latency", "radio=5"],
        &["radio", "vision, command, jitter"],
    );
    assert_refused(
        &["match", "--perception", "truth", "--latency", "35"],
        &["truth", "latency"],
    );
    assert_refused(
        &["play", "--team", "blue", "--latency", "later"],
        &["later", "--latency"],
    );
    assert_refused(
        &["play", "--team", "blue", "--vss-referee", "127.0.0.1:0"],
        &["--vss-referee", "--simulator firasim"],
    );
    assert_refused(
        &[
            "play",
            "--team",
            "blue",
            "--vision",
            "127.0.0.1:0",
            "--referee",
            "127.0.0.1:0",
            "--record",
            "/nonexistent-dir/game.jsonl",
        ],
        &["/nonexistent-dir/game.jsonl"],
    );
    assert_refused(
        &[
            "play",
            "--simulator",
            "firasim",
            "--team",
            "blue",
            "--vision",
            "127.0.0.1:0",
            "--vss-referee",
            "127.0.0.1:0",
            "--record",
            "/nonexistent-dir/game.jsonl",
        ],
        &["/nonexistent-dir/game.jsonl"],
    );
    let out = robosoccer(&[
        "scenario",
        "collect",
        "--trials",
        "4",
        "--latency",
        "paper",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    assert_eq!(report["trials"], 4);
}

#[test]
fn the_first_cmunited_team_beats_idle_without_conceding() {
    let report = json_match(&["--home", "cmunited", "--away", "idle", "--seed", "1"]);
    let (home, away) = (
        report["score"]["home"].as_u64().unwrap(),
        report["score"]["away"].as_u64().unwrap(),
    );
    assert!(home >= 3 && away == 0, "{home} - {away}");
}

#[test]
fn bench_json_reports_every_figure_in_one_object() {
    let out = robosoccer(&["bench", "--duration", "3", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let all: Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    let modes: Vec<&str> = all["matches"]
        .as_array()
        .expect("the matches")
        .iter()
        .map(|m| {
            assert!(m["speed"].as_f64().is_some_and(|s| s > 0.0), "{m}");
            m["perception"].as_str().unwrap_or_default()
        })
        .collect();
    assert_eq!(modes, ["truth", "detections", "camera"]);
    for (part, figure) in [
        ("vision", "vision_ms"),
        ("vision", "read_once_ms"),
        ("vision", "render_ms"),
        ("vision", "render_empty_ms"),
        ("skills", "decision_us"),
        ("team", "frame_us"),
        ("server", "commands_per_s"),
    ] {
        assert!(
            all[part][figure].as_f64().is_some_and(|v| v > 0.0),
            "{part}.{figure}: {}",
            all[part]
        );
    }
    assert_eq!(all["team"]["team"], "cmunited");
}
