//! Faults in the loop (`--faults`): every fault alone and all together, in matches that
//! must complete, count what was injected and leave the home team's tracker to find the
//! world again.

use engine::{Match, MatchConfig, MatchReport, Perception};
use faults::FaultSpec;
use field::{FieldProfile, TeamColor};

/// Every fault of the issue, at times that fit a 30 s match.
const EVERY_FAULT: [&str; 7] = [
    "vision-dropout=0.3",
    "blackout=2s@8s",
    "jitter=10ms",
    "latency-spike=200ms@12s",
    "dead-robot=3@15s",
    "radio-burst=0.5s/10s",
    "brain-crash=2@6s",
];

fn play(spec: &str, seed: u64, perception: Perception) -> MatchReport {
    let config = MatchConfig {
        home: "cmunited".into(),
        away: "chaser".into(),
        seed,
        duration: Some(30.0),
        perception,
        faults: FaultSpec::parse(spec).unwrap(),
        ..MatchConfig::default()
    };
    Match::new(config).unwrap().run(|_| {})
}

#[test]
fn every_fault_alone_and_all_together_plays_to_the_end_and_is_counted() {
    let together = EVERY_FAULT.join(",");
    for spec in EVERY_FAULT.iter().copied().chain([together.as_str()]) {
        let report = play(spec, 3, Perception::Detections);
        assert!(
            report.sim_time_s >= 30.0,
            "{spec}: ended at {}",
            report.sim_time_s
        );
        let faults = report.faults.as_ref().expect("a faults section");
        assert_eq!(
            FaultSpec::parse(&faults.spec).unwrap(),
            FaultSpec::parse(spec).unwrap()
        );
        let n = faults.injected;
        let struck = |name: &str| spec.contains(name);
        // Each fault of the spec shows in its own count, and none other does.
        assert_eq!(
            struck("vision-dropout") || struck("jitter") || struck("latency"),
            n.frames_lost > 0 || n.frames_delayed > 0,
            "{spec}: {n:?}"
        );
        assert_eq!(
            struck("blackout"),
            n.frames_blacked_out > 0,
            "{spec}: {n:?}"
        );
        assert_eq!(struck("radio-burst"), n.commands_lost > 0, "{spec}: {n:?}");
        assert_eq!(
            struck("dead-robot"),
            n.commands_to_dead > 0,
            "{spec}: {n:?}"
        );
        assert_eq!(struck("brain-crash"), n.brain_crashes == 1, "{spec}: {n:?}");
        if struck("vision-dropout") {
            // About 30 % of 900 frames.
            assert!((180..360).contains(&n.frames_lost), "{spec}: {n:?}");
        }
        if struck("blackout") {
            assert_eq!(n.frames_blacked_out, 60, "{spec}: {n:?}");
        }
    }
}

#[test]
fn the_same_faults_and_seed_give_the_same_match() {
    let spec = EVERY_FAULT.join(",");
    let a = play(&spec, 5, Perception::Detections);
    let b = play(&spec, 5, Perception::Detections);
    let strip = |r: &MatchReport| {
        let mut v = serde_json::to_value(r).unwrap();
        v.as_object_mut().unwrap().remove("wall_time_s");
        v
    };
    assert_eq!(strip(&a), strip(&b));
}

#[test]
fn after_a_blackout_the_tracker_finds_the_ball_and_every_robot_again() {
    let report = play(
        "blackout=2s@8s,latency-spike=200ms@20s",
        1,
        Perception::Detections,
    );
    let recoveries = &report.faults.as_ref().unwrap().recoveries;
    assert_eq!(recoveries.len(), 2);
    for r in recoveries {
        let found = r.found_after_s.unwrap_or(f64::INFINITY);
        assert!(found <= 3.0, "{r:?}");
    }
}

#[test]
fn a_robot_whose_radio_is_dead_stops_and_lost_robots_stand_still() {
    let config = MatchConfig {
        home: "cmunited".into(),
        away: "idle".into(),
        seed: 2,
        duration: Some(12.0),
        faults: FaultSpec::parse("dead-robot=1@2s,blackout=3s@6s").unwrap(),
        ..MatchConfig::default()
    };
    let mut game = Match::new(config).unwrap();
    let period = game.profile().frame_period();
    // How far each robot of ours drove after it should have stopped (speed times time:
    // the referee's kick-off placements are no driving; a bump from a team-mate is).
    let mut dead = 0.0;
    let mut blind = [0.0; 5];
    while !game.is_finished() {
        game.step_frame();
        let state = game.simulator().state();
        let t = state.t;
        for r in state.robots.iter().filter(|r| r.id.team == TeamColor::Blue) {
            let n = r.id.number as usize;
            let step = r.velocity.norm() * period;
            // Its command times out 0.5 s after the last one reached it.
            if n == 1 && t > 3.0 {
                dead += step;
            }
            // Unseen for 11 frames, a robot stops; half a second on all stand.
            if n != 1 && (6.6..9.0).contains(&t) {
                blind[n] += step;
            }
        }
    }
    assert!(dead < 50.0, "the dead robot drove {dead} mm");
    for (n, far) in blind.iter().enumerate() {
        assert!(*far < 50.0, "robot {n} drove {far} mm blind");
    }
}

#[test]
fn bad_fault_specs_are_errors_for_the_user() {
    let config = |spec: &str, perception| MatchConfig {
        home: "cmunited".into(),
        perception,
        faults: FaultSpec::parse(spec).unwrap(),
        field: FieldProfile::Robocup97,
        ..MatchConfig::default()
    };
    let e = Match::new(config("dead-robot=9@1s", Perception::Detections))
        .err()
        .unwrap();
    assert!(e.to_string().contains("robot 9"), "{e}");
    let e = Match::new(config("vision-dropout=0.1", Perception::Truth))
        .err()
        .unwrap();
    assert!(e.to_string().contains("camera feed"), "{e}");
    // Radio and brain faults need no camera.
    assert!(Match::new(config(
        "radio-burst=1s/5s,brain-crash=0@1s",
        Perception::Truth
    ))
    .is_ok());
}
