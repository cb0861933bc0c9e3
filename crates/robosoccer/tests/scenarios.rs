//! Skill scenarios over many seeded random trials (paper section 4.1).

use robosoccer::scenario;
use skills::ControlGains;

#[test]
fn go_to_point_reaches_random_targets_and_drives_backwards_to_those_behind() {
    let r = scenario::goto(500, 1, &ControlGains::default());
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
