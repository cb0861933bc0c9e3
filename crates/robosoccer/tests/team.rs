//! The CMUnited-97 team through the `robosoccer` binary: its events, its ablations, its
//! locker-room file, and tournaments with shards that merge into the whole.

use serde_json::Value;
use std::process::{Command, Output};

fn robosoccer(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_robosoccer"))
        .args(args)
        .output()
        .expect("the robosoccer binary runs")
}

fn json(args: &[&str]) -> Value {
    let out = robosoccer(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

fn refused(args: &[&str], expected: &[&str]) {
    let out = robosoccer(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    for word in expected {
        assert!(stderr.contains(word), "'{word}' missing from {stderr}");
    }
}

fn count(report: &Value, kind: &str, team: &str) -> usize {
    report["events"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["kind"] == kind && e["team"] == team)
        .count()
}

#[test]
fn against_chaser_the_team_switches_roles_and_formations_and_passes() {
    let report = json(&[
        "match", "--json", "--home", "cmunited", "--away", "chaser", "--seed", "3",
    ]);
    assert!(count(&report, "role_switch", "home") > 0, "no role switch");
    assert!(
        count(&report, "role_switch", "away") == 0,
        "chaser has no roles"
    );
    let passes = count(&report, "pass", "home");
    assert!(passes > 0, "no completed pass");
    assert_eq!(
        passes as u64,
        report["stats"]["home"]["passes_completed"]
            .as_u64()
            .unwrap()
    );
    // Formation switches follow the score: winning -> defensive, level again -> balanced.
    let switches: Vec<&Value> = report["events"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["kind"] == "formation_switch")
        .collect();
    let (home, away) = (
        report["score"]["home"].as_u64().unwrap(),
        report["score"]["away"].as_u64().unwrap(),
    );
    if home > away {
        assert!(!switches.is_empty(), "ahead {home}-{away} without a switch");
        assert_eq!(switches[0]["to"], "defensive");
    }
    for goal in report["events"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["kind"] == "goal")
    {
        assert!(goal["passes_before"].is_u64(), "{goal}");
    }
}

#[test]
fn an_ablation_switches_its_idea_off_and_only_that() {
    // Without role switching there is no role switch event; without formation
    // switching no formation switch; the other team is untouched.
    let report = json(&[
        "match",
        "--json",
        "--home",
        "cmunited",
        "--away",
        "chaser",
        "--seed",
        "3",
        "--home-without",
        "role-switching,formation-switching",
    ]);
    assert_eq!(count(&report, "role_switch", "home"), 0);
    assert_eq!(count(&report, "formation_switch", "home"), 0);
    // Without passing, the team still plays and scores against idle.
    let report = json(&[
        "match",
        "--json",
        "--home",
        "cmunited",
        "--away",
        "idle",
        "--seed",
        "2",
        "--home-without",
        "passing",
    ]);
    assert!(report["score"]["home"].as_u64().unwrap() > 0);
}

#[test]
fn bad_team_options_are_refused_with_one_line() {
    refused(
        &["match", "--home", "cmunited", "--home-without", "kicking"],
        &["kicking", "passing", "formation-switching"],
    );
    refused(
        &["match", "--home", "chaser", "--home-without", "passing"],
        &["chaser", "cmunited"],
    );
    let dir = std::env::temp_dir().join(format!("robosoccer-team-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.toml");
    let shipped = include_str!("../../team/cmunited97.toml");
    std::fs::write(&bad, shipped.replace("min_dist = 300.0", "min_dist = -1.0")).unwrap();
    let bad = bad.to_str().unwrap();
    refused(
        &["match", "--home", "cmunited", "--team-config", bad],
        &["bad.toml", "evaluation", "positive"],
    );
    refused(
        &[
            "match",
            "--home",
            "cmunited",
            "--team-config",
            "/nonexistent/x.toml",
        ],
        &["cannot read", "x.toml"],
    );
    refused(&["tournament", "--shard", "2/2"], &["2/2", "I/N"]);
    // A good copy of the agreement is accepted and plays the same match.
    let good = dir.join("good.toml");
    std::fs::write(&good, shipped).unwrap();
    let args = [
        "match",
        "--json",
        "--home",
        "cmunited",
        "--away",
        "idle",
        "--duration",
        "30",
    ];
    let mut with_file = args.to_vec();
    with_file.extend(["--team-config", good.to_str().unwrap()]);
    let (mut a, mut b) = (json(&args), json(&with_file));
    a.as_object_mut().unwrap().remove("wall_time_s");
    b.as_object_mut().unwrap().remove("wall_time_s");
    assert_eq!(a, b);
}

#[test]
fn the_away_team_can_play_its_own_agreement() {
    let dir = std::env::temp_dir().join(format!("robosoccer-away-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let shipped = include_str!("../../team/cmunited97.toml");
    let other = dir.join("defensive.toml");
    std::fs::write(
        &other,
        shipped.replace(
            "default_formation = \"balanced\"",
            "default_formation = \"defensive\"",
        ),
    )
    .unwrap();
    let other = other.to_str().unwrap();
    let args = [
        "match",
        "--json",
        "--home",
        "cmunited",
        "--away",
        "cmunited",
        "--seed",
        "4",
        "--duration",
        "60",
    ];
    let report = |extra: &[&str]| {
        let mut all = args.to_vec();
        all.extend_from_slice(extra);
        let mut r = json(&all);
        r.as_object_mut().unwrap().remove("wall_time_s");
        r
    };
    let shipped_both = report(&[]);
    // The away team alone plays the other agreement: not the match of the shipped one,
    // and not the match where both teams play it.
    let away_only = report(&["--away-team-config", other]);
    let both = report(&["--team-config", other]);
    assert_ne!(away_only, shipped_both);
    assert_ne!(away_only, both);
    refused(
        &["match", "--away-team-config", "/nonexistent/away.toml"],
        &["cannot read", "away.toml"],
    );
    // In a tournament too: the away agreement reaches the cmunited opponent (a chaser in
    // the list plays as it is), and --team-config reaches both sides.
    let tournament = |extra: &[&str]| {
        let mut all = vec![
            "tournament",
            "--json",
            "--away",
            "cmunited,chaser",
            "--games",
            "4",
            "--duration",
            "60",
            "--seed",
            "9",
        ];
        all.extend_from_slice(extra);
        json(&all)["results"].clone()
    };
    let plain = tournament(&[]);
    let away_only = tournament(&["--away-team-config", other]);
    assert_ne!(away_only[0], plain[0]);
    assert_eq!(away_only[1], plain[1], "chaser is not cmunited");
    assert_eq!(
        tournament(&["--team-config", other]),
        tournament(&["--team-config", other, "--away-team-config", other])
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_tournament_reports_standings_and_its_shards_merge_into_the_whole() {
    let base = [
        "tournament",
        "--json",
        "--home",
        "cmunited",
        "--away",
        "idle,chaser",
        "--games",
        "4",
        "--duration",
        "60",
        "--seed",
        "7",
    ];
    let whole = json(&base);
    assert_eq!(whole["home"], "cmunited");
    let results = whole["results"].as_array().unwrap();
    assert_eq!(results.len(), 2);
    for r in results {
        assert_eq!(r["games"], 4);
        let (w, d, l) = (
            r["wins"].as_u64().unwrap(),
            r["draws"].as_u64().unwrap(),
            r["losses"].as_u64().unwrap(),
        );
        assert_eq!(w + d + l, 4);
        let diff = r["goals_for"].as_f64().unwrap() - r["goals_against"].as_f64().unwrap();
        assert!((r["mean_goal_diff"].as_f64().unwrap() - diff / 4.0).abs() < 1e-9);
        let ci = r["ci95"].as_array().unwrap();
        assert!(ci[0].as_f64().unwrap() <= r["mean_goal_diff"].as_f64().unwrap());
        assert!(r["passes_completed_per_game"].is_f64());
    }
    assert_eq!(results[0]["away"], "idle");
    assert_eq!(results[0]["goals_against"], 0, "idle never scores");

    let dir = std::env::temp_dir().join(format!("robosoccer-shards-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut files = Vec::new();
    for shard in ["0/2", "1/2"] {
        let mut args = base.to_vec();
        args.extend(["--shard", shard]);
        let out = robosoccer(&args);
        assert!(out.status.success());
        let path = dir.join(shard.replace('/', "-") + ".json");
        std::fs::write(&path, &out.stdout).unwrap();
        files.push(path.to_str().unwrap().to_string());
    }
    let mut merge = vec!["tournament", "merge", "--json"];
    merge.extend(files.iter().map(String::as_str));
    let merged = json(&merge);
    assert_eq!(merged["results"], whole["results"]);
    // The same shard twice is refused.
    refused(&["tournament", "merge", &files[0], &files[0]], &["already"]);
    // The table names every opponent and a total.
    let mut table_args = vec!["tournament"];
    table_args.extend(base[2..].iter().copied());
    let out = robosoccer(&table_args);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("idle") && text.contains("chaser") && text.contains("TOTAL"),
        "{text}"
    );
}

#[test]
fn the_goal_side_chaser_plays_vss_and_the_team_beats_it_over_a_whole_match() {
    // One 600 s match on the 3 v 3 field (seed fixed before looking): the goal-side
    // chaser moves, touches the ball and scores, and the team wins.
    let report = json(&[
        "match", "--home", "cmunited", "--away", "goalside", "--field", "vss-3v3", "--seed", "21",
        "--json",
    ]);
    let away = &report["stats"]["away"];
    assert!(away["distance_m"].as_f64().unwrap() > 100.0, "{away}");
    assert!(away["touches"].as_u64().unwrap() > 20, "{away}");
    let score = (
        report["score"]["home"].as_u64().unwrap(),
        report["score"]["away"].as_u64().unwrap(),
    );
    assert!(score.0 > score.1, "{score:?}");
    // It takes no options.
    refused(
        &["match", "--away", "goalside", "--away-without", "passing"],
        &["goalside"],
    );
}
