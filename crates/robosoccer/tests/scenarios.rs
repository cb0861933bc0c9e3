//! Skill scenarios over many seeded random trials (paper section 4.1).

use sim::Latency;
use skills::ControlGains;
use tools::scenario;

#[test]
fn go_to_point_reaches_random_targets_and_drives_backwards_to_those_behind() {
    let r = scenario::goto(500, 1, &ControlGains::default(), Latency::NONE);
    eprintln!("{}", serde_json::to_string(&r).unwrap());
    assert!(r.success_rate >= 0.99, "{}", r.success_rate);
    let behind = r.figures["targets_behind"].as_u64().unwrap();
    let backwards = r.figures["reached_backwards"].as_u64().unwrap();
    assert!(behind >= 150);
    assert!(
        backwards as f64 >= 0.99 * behind as f64,
        "{backwards} of {behind}"
    );
}

#[test]
fn obstacle_avoidance_reaches_the_target_past_static_robots_without_touching_them() {
    let r = scenario::avoid(300, 1, false, &ControlGains::default(), Latency::NONE);
    eprintln!("{}", serde_json::to_string(&r).unwrap());
    assert!(r.success_rate >= 0.95, "{}", r.success_rate);
    // With wandering robots the contact rate is reported, and stays low.
    let moving = scenario::avoid(200, 2, true, &ControlGains::default(), Latency::NONE);
    eprintln!("{}", serde_json::to_string(&moving).unwrap());
    assert!(moving.figures["contact_rate"].as_f64().unwrap() < 0.3);
}

#[test]
fn a_robot_pinned_by_its_own_command_frees_itself_within_two_seconds() {
    let r = scenario::unstick(300, 1, &ControlGains::default(), Latency::NONE);
    eprintln!("{}", serde_json::to_string(&r).unwrap());
    assert!(r.success_rate >= 0.95, "{}", r.success_rate);
}

#[test]
fn ball_collection_drives_still_and_slowly_moving_balls_into_the_empty_goal() {
    let still = scenario::collect(300, 1, false, &ControlGains::default(), Latency::NONE);
    eprintln!("{}", serde_json::to_string(&still).unwrap());
    assert!(still.success_rate >= 0.95, "{}", still.success_rate);
    let moving = scenario::collect(300, 2, true, &ControlGains::default(), Latency::NONE);
    eprintln!("{}", serde_json::to_string(&moving).unwrap());
    assert!(moving.success_rate >= 0.85, "{}", moving.success_rate);
}

#[test]
fn a_ball_rolled_across_the_robots_line_is_intercepted_into_the_goal() {
    let r = scenario::intercept(300, 1, &ControlGains::default(), Latency::NONE);
    eprintln!("{}", serde_json::to_string(&r).unwrap());
    assert!(r.success_rate >= 0.8, "{}", r.success_rate);
}

#[test]
fn the_scenario_and_plot_commands_run() {
    let bin = env!("CARGO_BIN_EXE_robosoccer");
    let out = std::process::Command::new(bin)
        .args(["scenario", "goto", "--trials", "20", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report["scenario"], "goto");
    assert_eq!(report["trials"], 20);
    let png = std::env::temp_dir().join(format!("robosoccer-plot-{}.png", std::process::id()));
    let out = std::process::Command::new(bin)
        .args(["plot", "avoid", "--out", png.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let bytes = std::fs::read(&png).unwrap();
    assert!(bytes.starts_with(b"\x89PNG"));
    std::fs::remove_file(&png).ok();
}
