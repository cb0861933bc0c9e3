//! `robosoccer tune` through the binary: a short tune writes its state, agreement, curve
//! and final report; run again it resumes instead of replaying; shards merged give the
//! very state the whole run gives; bad input is one line.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn robosoccer(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_robosoccer"))
        .args(args)
        .output()
        .expect("the robosoccer binary runs")
}

fn ok(args: &[&str]) -> String {
    let out = robosoccer(args);
    assert!(
        out.status.success(),
        "robosoccer {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("robosoccer-tune-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

const SPACE: &str = "\
[[param]]
key = \"tactics.mode_hysteresis\"
min = 0.0
max = 300.0

[[param]]
key = \"positions.defender.home.0\"
min = -1150.0
max = -400.0
";

/// A tune small enough for a test: 2 numbers, 3 candidates, 2 generations of 2 games
/// of 20 s.
fn tune_args<'a>(dir: &'a str, space: &'a str) -> Vec<&'a str> {
    vec![
        "tune",
        "--space",
        space,
        "--dir",
        dir,
        "--games",
        "2",
        "--generations",
        "2",
        "--population",
        "3",
        "--duration",
        "20",
        "--seed",
        "40",
    ]
}

fn state(dir: &Path) -> Value {
    let text = std::fs::read_to_string(dir.join("state.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

#[test]
fn a_short_tune_writes_its_files_and_resumes_instead_of_replaying() {
    let dir = scratch("whole");
    let space = dir.join("space.toml");
    std::fs::write(&space, SPACE).unwrap();
    let (d, s) = (dir.to_str().unwrap(), space.to_str().unwrap());
    let mut args = tune_args(d, s);
    args.extend(["--final-games", "2"]);
    let out = ok(&args);
    assert!(out.contains("generation 2/2"), "{out}");
    assert!(out.contains("tuned against base"), "{out}");
    let st = state(&dir);
    let gens = st["generations"].as_array().unwrap();
    assert_eq!(gens.len(), 2);
    for g in gens {
        assert_eq!(g["scores"].as_array().unwrap().len(), 3);
        // Each candidate played its 2 games against the one opponent, as did the control.
        assert_eq!(g["standings"][0][0]["games"], 2);
        assert_eq!(g["base_standings"][0]["games"], 2);
    }
    // The tuned agreement plays as any agreement file does.
    let best = dir.join("best.toml");
    let text = std::fs::read_to_string(&best).unwrap();
    assert!(text.contains("tactics.mode_hysteresis = "), "{text}");
    ok(&[
        "match",
        "--team-config",
        best.to_str().unwrap(),
        "--duration",
        "5",
    ]);
    let curve = image::open(dir.join("curve.png")).unwrap();
    assert_eq!((curve.width(), curve.height()), (900, 500));
    let evaluation: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("final.json")).unwrap()).unwrap();
    // Final seeds follow the tune's: 40 + 2 generations * 2 games.
    assert_eq!(evaluation["seed"], 44);
    assert_eq!(evaluation["head_to_head"]["games"], 2);
    // Again in the same directory: nothing is played again, the state is unchanged.
    let again = ok(&args);
    assert!(!again.contains("generation 1/2"), "{again}");
    assert_eq!(state(&dir), st);
    // Another setup in the same directory is refused, not mixed in.
    let mut other = tune_args(d, s);
    other[6] = "3";
    let out = robosoccer(&other);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("written by another tune"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn shards_merged_give_the_state_the_whole_run_gives() {
    let whole = scratch("one");
    let sharded = scratch("shards");
    let space = whole.join("space.toml");
    std::fs::write(&space, SPACE).unwrap();
    let s = space.to_str().unwrap();
    let mut args = tune_args(whole.to_str().unwrap(), s);
    args.extend(["--final-games", "0"]);
    ok(&args);
    let d = sharded.to_str().unwrap();
    for _ in 0..2 {
        for shard in ["1/2", "0/2"] {
            let mut a = tune_args(d, s);
            a.extend(["--shard", shard]);
            assert!(ok(&a).contains("wrote"));
        }
        // Both shards there: the merge tells the search, and the next round begins.
        let mut m = tune_args(d, s);
        m.push("--merge");
        ok(&m);
    }
    assert_eq!(state(&sharded), state(&whole));
    assert_eq!(
        std::fs::read_to_string(sharded.join("best.toml")).unwrap(),
        std::fs::read_to_string(whole.join("best.toml")).unwrap()
    );
    let _ = std::fs::remove_dir_all(&whole);
    let _ = std::fs::remove_dir_all(&sharded);
}

#[test]
fn a_missing_shard_is_refused_at_the_merge() {
    let dir = scratch("missing");
    let space = dir.join("space.toml");
    std::fs::write(&space, SPACE).unwrap();
    let (d, s) = (dir.to_str().unwrap(), space.to_str().unwrap());
    let mut a = tune_args(d, s);
    a.extend(["--shard", "0/2"]);
    ok(&a);
    let mut m = tune_args(d, s);
    m.push("--merge");
    let out = robosoccer(&m);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("a shard is missing"), "{err}");
    assert!(!dir.join("state.json").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_spaces_and_flags_are_one_line() {
    let dir = scratch("bad");
    let d = dir.to_str().unwrap();
    let space = dir.join("space.toml");
    let cases: [(&str, &str); 4] = [
        (
            "[[param]]\nkey = \"tactics.nope\"\nmin = 0\nmax = 1\n",
            "tactics.nope",
        ),
        (
            "[[param]]\nkey = \"tactics.near_ball\"\nmin = 0\nmax = 100\n",
            "outside",
        ),
        ("param = 3\n", "not a search space"),
        ("", "nothing to tune"),
    ];
    for (text, expected) in cases {
        std::fs::write(&space, text).unwrap();
        let out = robosoccer(&["tune", "--space", space.to_str().unwrap(), "--dir", d]);
        assert_eq!(out.status.code(), Some(2), "{text}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains(expected), "{text}: {err}");
    }
    let out = robosoccer(&["tune", "--space", "/nonexistent/space.toml", "--dir", d]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot read /nonexistent/space.toml"));
    std::fs::write(&space, SPACE).unwrap();
    std::fs::write(dir.join("state.json"), "{ torn").unwrap();
    let out = robosoccer(&["tune", "--space", space.to_str().unwrap(), "--dir", d]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("not a tune state"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
