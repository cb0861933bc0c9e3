//! Scenario: a referee (ours, VSSReferee, an SSL ball placement) puts the ball somewhere
//! else without telling the tracker; it must follow the ball to its new place.

use field::{FieldProfile, Vec2};
use tracking::ball_tracker::BallTracker;
use tracking::BallTrackerConfig;

/// Frames until the tracker's ball is within 10 mm of a ball at rest moved from `from`
/// (where it lay at rest) to `to`; `None` if not within two seconds.
fn frames_to_follow(from: Vec2, to: Vec2) -> Option<usize> {
    let profile = FieldProfile::Vss3v3.profile();
    let dt = profile.frame_period();
    let mut tracker = BallTracker::new(BallTrackerConfig::default(), &profile);
    tracker.reset(0.0, Some(from));
    let mut t = 0.0;
    for _ in 0..120 {
        t += dt;
        tracker.update(t, &[from]);
    }
    for k in 1..=120 {
        t += dt;
        tracker.update(t, &[to]);
        if tracker
            .filter()
            .is_some_and(|f| (f.position() - to).norm() < 10.0)
        {
            return Some(k);
        }
    }
    None
}

#[test]
fn a_ball_put_elsewhere_at_rest_is_followed_there() {
    for (from, to) in [
        (Vec2::new(500.0, -600.0), Vec2::new(0.0, -600.0)),
        (Vec2::new(700.0, 600.0), Vec2::new(0.0, 0.0)),
        (Vec2::new(0.0, 0.0), Vec2::new(50.0, 300.0)),
    ] {
        let frames = frames_to_follow(from, to);
        println!("{from:?} -> {to:?}: {frames:?}");
        assert!(
            frames.is_some_and(|k| k <= 10),
            "{from:?} -> {to:?}: {frames:?}"
        );
    }
}
