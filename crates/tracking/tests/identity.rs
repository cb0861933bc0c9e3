//! Scenario: robots circling through noisy, spurious-laden detections keep their ids.

use field::{
    BallState, FieldProfile, Pose, RobotFrame, RobotId, RobotState, TeamColor, Vec2, WorldState,
};
use rand::SeedableRng;
use sim::{perception, DetectionNoise};
use tracking::{Tracker, TrackerConfig};

/// Ten robots on circles of their own, at 600 mm/s, at time `t`; the ball lies still.
fn truth(t: f64) -> WorldState {
    let robots = (0..10)
        .map(|i| {
            let team = if i < 5 {
                TeamColor::Blue
            } else {
                TeamColor::Yellow
            };
            let centre = Vec2::new(
                -1000.0 + 450.0 * (i % 5) as f64,
                if i < 5 { -350.0 } else { 350.0 },
            );
            let radius = 180.0;
            let omega = 600.0 / radius * if i % 2 == 0 { 1.0 } else { -1.0 };
            let phase = omega * t + i as f64;
            let position = centre + Vec2::new(phase.cos(), phase.sin()) * radius;
            RobotState {
                id: RobotId::new(team, (i % 5) as u8),
                pose: Pose::new(
                    position.x,
                    position.y,
                    phase + omega.signum() * std::f64::consts::FRAC_PI_2,
                ),
                velocity: Vec2::new(-phase.sin(), phase.cos()) * radius * omega,
                angular_velocity: omega,
                frame: RobotFrame::Base,
            }
        })
        .collect();
    WorldState {
        t,
        ball: BallState {
            position: Vec2::new(0.0, 0.0),
            velocity: Vec2::zeros(),
        },
        robots,
    }
}

/// What a 60 s run shows.
struct Run {
    /// Share of robot-frames whose estimate is within 30 mm of the truth.
    robots_close: f64,
    /// Largest estimate error of any robot in the last frame, mm.
    final_error: f64,
    /// Share of frames with the ball estimate within 15 mm, and the worst error.
    ball_close: f64,
    ball_worst: f64,
    ball_always_known: bool,
    /// Median error of the opponents' headings from motion (up to driving backwards), rad.
    opponent_heading_median: f64,
}

fn run(seed: u64, config: TrackerConfig) -> Run {
    run_losing(seed, config, 0.0)
}

/// [`run`] with each camera frame lost with probability `loss` (the tracker not updated).
fn run_losing(seed: u64, config: TrackerConfig, loss: f64) -> Run {
    let profile = FieldProfile::Robocup97.profile();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let noise = DetectionNoise::default();
    let mut tracker = Tracker::new(TeamColor::Blue, &profile, config);
    let start = truth(0.0);
    let poses: Vec<(RobotId, Pose)> = start.robots.iter().map(|r| (r.id, r.pose)).collect();
    tracker.reset(0.0, &poses, Some(start.ball.position));
    let (mut close, mut total, mut final_error) = (0usize, 0usize, 0.0f64);
    let (mut ball_close, mut ball_worst, mut ball_always_known) = (0usize, 0.0f64, true);
    let mut heading_errors = Vec::new();
    let frames = 30 * 60;
    let mut loss_rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed + 1000);
    for frame in 1..=frames {
        let state = truth(frame as f64 / 30.0);
        let detections = perception::detect(&state, &profile.field, &noise, &mut rng);
        if loss > 0.0 && rand::RngExt::random_bool(&mut loss_rng, loss) {
            continue;
        }
        let model = tracker.update(&detections, 1.0);
        final_error = 0.0;
        for estimate in model.ours.iter().chain(&model.opponents) {
            let real = state.robot(estimate.id).expect("every id is on the field");
            let error = (estimate.position - real.pose.position).norm();
            close += usize::from(error < 30.0);
            total += 1;
            final_error = final_error.max(error);
        }
        // Our robots carry patches; the opponents' patches are not read: their heading
        // comes from their motion, along or against the way they drive.
        assert!(model.ours.iter().all(|r| r.heading.is_some()));
        for r in &model.opponents {
            let real = state.robot(r.id).expect("on the field");
            // (None at the start, before the filter has seen them move.)
            let Some(heading) = r.heading else { continue };
            let off = field::normalize_angle(heading - real.pose.heading).abs();
            let off = off.min(std::f64::consts::PI - off);
            if r.confidence >= 1.0 {
                heading_errors.push(off);
            }
        }
        match model.ball {
            Some(ball) => {
                ball_worst = ball_worst.max(ball.position.norm());
                ball_close += usize::from(ball.position.norm() < 15.0);
            }
            None => ball_always_known = false,
        }
    }
    heading_errors.sort_by(f64::total_cmp);
    Run {
        opponent_heading_median: heading_errors[heading_errors.len() / 2],
        robots_close: close as f64 / total as f64,
        final_error,
        ball_close: ball_close as f64 / frames as f64,
        ball_worst,
        ball_always_known,
    }
}

/// The camera loses 30 % of its frames (`--faults vision-dropout=0.3`).
#[test]
fn identities_survive_lost_frames() {
    let profile = FieldProfile::Robocup97.profile();
    for seed in 1..=4 {
        let r = run_losing(seed, TrackerConfig::for_profile(&profile), 0.3);
        eprintln!(
            "seed {seed} (30 % of frames lost): robots within 30 mm {:.4}, final error {:.1} mm; ball worst {:.1} mm",
            r.robots_close, r.final_error, r.ball_worst
        );
        // A frame that never arrived is no sighting missed: counted as one, every robot
        // was lost at once after three frames lost in a row (a share of 0.58 to 0.79 on
        // these seeds). Robots turning this tightly (600 mm/s on 180 mm circles) among
        // this test's spurious detections still slip out of the gate now and then.
        assert!(r.robots_close > 0.8, "seed {seed}: {}", r.robots_close);
        assert!(r.ball_always_known, "seed {seed}");
        assert!(r.ball_worst < 100.0, "seed {seed}: {}", r.ball_worst);
    }
}

#[test]
fn identities_survive_misses_and_spurious_detections() {
    let profile = FieldProfile::Robocup97.profile();
    for seed in 1..=4 {
        let r = run(seed, TrackerConfig::for_profile(&profile));
        eprintln!(
            "seed {seed}: robots within 30 mm {:.4}, final error {:.1} mm; ball within 15 mm {:.4}, worst {:.1} mm; opponent heading from motion, median error {:.3} rad",
            r.robots_close, r.final_error, r.ball_close, r.ball_worst, r.opponent_heading_median
        );
        // Momentary excursions happen (a spurious detection wins a frame in which the
        // real robot was missed); a swap or a lost robot would stay hundreds of mm off.
        assert!(r.robots_close > 0.99, "seed {seed}: {}", r.robots_close);
        assert!(r.final_error < 30.0, "seed {seed}: {}", r.final_error);
        // A spurious ball never carries the track away, and a still ball is never lost.
        assert!(r.ball_always_known, "seed {seed}");
        assert!(r.ball_close > 0.98, "seed {seed}: {}", r.ball_close);
        assert!(r.ball_worst < 100.0, "seed {seed}: {}", r.ball_worst);
        assert!(
            r.opponent_heading_median < 0.15,
            "seed {seed}: {}",
            r.opponent_heading_median
        );
    }
}

/// SSL vision reads each robot's number: with `use_ids`, a robot that was swapped with
/// another (a teleport, a referee's placement) is found where its number says, while the
/// paper's anonymous association keeps the identities of where the robots were.
#[test]
fn robot_numbers_read_by_the_vision_are_believed_when_asked_for() {
    let profile = FieldProfile::Robocup97.profile();
    let a = Vec2::new(-500.0, 0.0);
    let b = Vec2::new(-480.0, 150.0);
    let start = [
        (RobotId::new(TeamColor::Blue, 0), Pose::new(a.x, a.y, 0.0)),
        (RobotId::new(TeamColor::Blue, 1), Pose::new(b.x, b.y, 0.0)),
    ];
    // The two robots have changed places.
    let swapped = |t: f64| field::DetectionFrame {
        t,
        balls: Vec::new(),
        robots: [(b, 0u8), (a, 1u8)]
            .into_iter()
            .map(|(p, id)| field::RobotDetection {
                team: TeamColor::Blue,
                x: p.x,
                y: p.y,
                orientation_rad: Some(0.0),
                id: Some(id),
            })
            .collect(),
    };
    let run = |use_ids: bool| {
        let config = TrackerConfig {
            use_ids,
            ..TrackerConfig::for_profile(&profile)
        };
        let mut tracker = Tracker::new(TeamColor::Blue, &profile, config);
        tracker.reset(0.0, &start, None);
        let mut model = None;
        for k in 1..=3 {
            model = Some(tracker.update(&swapped(k as f64 / 30.0), 1.0));
        }
        let model = model.unwrap_or_else(|| panic!("no frames"));
        model
            .robot(0)
            .map(|r| r.position)
            .unwrap_or(Vec2::new(f64::NAN, f64::NAN))
    };
    assert!(
        (run(true) - b).norm() < 1.0,
        "with ids robot 0 is at {:?}",
        run(true)
    );
    assert!((run(false) - a).norm() < 1.0, "without, {:?}", run(false));
}

/// With `use_ids`, a robot whose number was not among the start positions (it came into
/// view later, or the first frames missed it) becomes a robot of the model once its number
/// has been read on a consistent course; a number read once, somewhere new each time
/// (a spurious pattern), does not.
#[test]
fn a_numbered_robot_not_in_the_start_positions_is_tracked_once_confirmed() {
    let profile = FieldProfile::SslB.profile();
    let config = TrackerConfig {
        use_ids: true,
        ..TrackerConfig::for_profile(&profile)
    };
    let mut tracker = Tracker::new(TeamColor::Blue, &profile, config);
    tracker.reset(0.0, &[], None);
    let detection = |team, id, x: f64| field::RobotDetection {
        team,
        x,
        y: 200.0,
        orientation_rad: Some(0.5),
        id: Some(id),
    };
    let mut model = None;
    for k in 1..=6 {
        let t = k as f64 / 60.0;
        let frame = field::DetectionFrame {
            t,
            balls: Vec::new(),
            robots: vec![
                // Our robot 4 driving along +x at 1 m/s; an opponent standing still.
                detection(TeamColor::Blue, 4, -1000.0 + 1000.0 * t),
                detection(TeamColor::Yellow, 2, 1500.0),
                // A spurious number 9, somewhere new every frame.
                detection(TeamColor::Blue, 9, -3000.0 + 800.0 * k as f64),
            ],
        };
        model = Some(tracker.update(&frame, 1.0));
    }
    let model = model.unwrap_or_else(|| panic!("no frames"));
    let four = model
        .robot(4)
        .unwrap_or_else(|| panic!("robot 4 not tracked"));
    assert!(
        (four.position.x - (-900.0)).abs() < 5.0,
        "{:?}",
        four.position
    );
    assert_eq!(four.heading, Some(0.5));
    assert_eq!(model.ours.len(), 1, "{:?}", model.ours);
    assert_eq!(model.opponents.len(), 1);
    assert_eq!(model.opponents[0].id, RobotId::new(TeamColor::Yellow, 2));
}
