//! Scenario: frames rendered by the simulator's camera (uneven light, sensor noise, soft
//! edges, ~100 spurious specks) go through vision; every ball and robot must be found,
//! where it is, and nothing else.

use field::{Calibration, FieldProfile, Vec2};
use rand::SeedableRng;
use sim::{CameraNoise, Renderer};
use vision::{Vision, VisionConfig};

struct Figures {
    position_errors: Vec<f64>,
    orientation_errors: Vec<f64>,
    missed: usize,
    false_detections: usize,
}

fn run(calibration: Calibration, frames: usize, seed: u64) -> Figures {
    let profile = FieldProfile::Robocup97.profile();
    let mut renderer = Renderer::new(&profile, calibration, CameraNoise::default(), seed);
    let mut vision = Vision::new(VisionConfig {
        camera: calibration,
        ..VisionConfig::default()
    });
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut figures = Figures {
        position_errors: Vec::new(),
        orientation_errors: Vec::new(),
        missed: 0,
        false_detections: 0,
    };
    for k in 0..frames {
        let state = sim::scenes::random_scene(&profile, &mut rng, k as f64 / 30.0);
        let (frame, _, _) = renderer.render(&state);
        let seen = vision
            .process(&frame)
            .expect("a frame of the configured size");
        // Every truth object found once, within 15 mm.
        let ball = state.ball.position;
        match seen
            .balls
            .iter()
            .map(|b| (Vec2::new(b.field_mm[0], b.field_mm[1]) - ball).norm())
            .fold(f64::INFINITY, f64::min)
        {
            e if e < 15.0 => figures.position_errors.push(e),
            _ => figures.missed += 1,
        }
        for robot in &state.robots {
            let best = seen
                .robots
                .iter()
                .filter(|r| r.team == robot.id.team)
                .map(|r| {
                    (
                        r,
                        (Vec2::new(r.field_mm[0], r.field_mm[1]) - robot.pose.position).norm(),
                    )
                })
                .min_by(|a, b| a.1.total_cmp(&b.1));
            match best {
                Some((r, e)) if e < 15.0 => {
                    figures.position_errors.push(e);
                    match r.orientation_rad {
                        Some(o) => figures
                            .orientation_errors
                            .push(field::normalize_angle(o - robot.pose.heading).abs()),
                        None => figures.missed += 1,
                    }
                }
                _ => figures.missed += 1,
            }
        }
        // Nothing else: every detection is a truth object.
        figures.false_detections += seen
            .balls
            .iter()
            .filter(|b| (Vec2::new(b.field_mm[0], b.field_mm[1]) - ball).norm() > 20.0)
            .count();
        figures.false_detections += seen
            .robots
            .iter()
            .filter(|r| {
                state.robots.iter().all(|t| {
                    t.id.team != r.team
                        || (Vec2::new(r.field_mm[0], r.field_mm[1]) - t.pose.position).norm() > 20.0
                })
            })
            .count();
    }
    figures
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn check(name: &str, f: Figures) {
    let (pm, px) = (
        median(f.position_errors.clone()),
        f.position_errors.iter().copied().fold(0.0, f64::max),
    );
    let om = median(f.orientation_errors.clone()).to_degrees();
    eprintln!(
        "{name}: position error median {pm:.2} mm, max {px:.2} mm; orientation median {om:.2} deg; missed {}, false {}",
        f.missed, f.false_detections
    );
    assert_eq!(f.missed, 0, "{name}: every ball and robot found");
    assert_eq!(f.false_detections, 0, "{name}: no false ball or robot");
    assert!(pm < 5.0 && px < 10.0, "{name}: {pm} {px}");
    assert!(om < 5.0, "{name}: {om}");
}

#[test]
fn two_hundred_default_frames_are_seen_whole_and_precisely() {
    check("default camera", run(Calibration::default(), 200, 1));
}

#[test]
fn another_calibration_given_in_the_config_is_as_precise() {
    // Rotated 3 degrees, a slight tilt, 3 % larger, a little barrel distortion.
    let calibration = Calibration {
        k1: -0.02,
        ..Calibration::default().perturbed(3f64.to_radians(), 1.03, 1.5e-5)
    };
    check("rotated, tilted, +3 %", run(calibration, 100, 2));
    let smaller = Calibration::default().perturbed(-2f64.to_radians(), 0.97, -1.5e-5);
    check("rotated, tilted, -3 %", run(smaller, 100, 3));
}
