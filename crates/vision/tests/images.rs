//! Scenario: frames that come from files, as a real camera's would: a rendered scene saved
//! as JPEG (lossy, chroma-subsampled) and as a raw UYVY frame is read back and vision
//! still finds the ball and every robot where they are; and ssl-vision's real sample
//! frame with its hand calibration, where the `SSL_FIELD_JPEG` variable names it.

use field::{rgb_to_yuv, CameraFrame, FieldProfile, Vec2};
use rand::SeedableRng;
use sim::{CameraNoise, Renderer};
use std::path::{Path, PathBuf};
use vision::image_file::{read_frame, write_frame, PixelFormat, RawFormat};
use vision::{Sightings, Vision, VisionConfig};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("vision-images-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    dir
}

/// Every truth object found within 15 mm, and no more robots than there are.
fn assert_found(seen: &Sightings, state: &field::WorldState, what: &str) {
    let ball = state.ball.position;
    assert!(
        seen.balls
            .iter()
            .any(|b| (Vec2::new(b.field_mm[0], b.field_mm[1]) - ball).norm() < 15.0),
        "{what}: ball at {ball:?} not found in {:?}",
        seen.balls
    );
    for robot in &state.robots {
        assert!(
            seen.robots.iter().any(|r| r.team == robot.id.team
                && (Vec2::new(r.field_mm[0], r.field_mm[1]) - robot.pose.position).norm() < 15.0),
            "{what}: {:?} at {:?} not found",
            robot.id,
            robot.pose.position
        );
    }
    assert_eq!(seen.robots.len(), state.robots.len(), "{what}");
}

/// `frame` as a UYVY raw frame (each pair of pixels shares the mean of their chroma).
fn to_uyvy(frame: &CameraFrame) -> Vec<u8> {
    let clamp = |x: f64| x.round().clamp(0.0, 255.0) as u8;
    frame
        .rgb
        .chunks_exact(6)
        .flat_map(|pair| {
            let a = rgb_to_yuv([pair[0], pair[1], pair[2]]);
            let b = rgb_to_yuv([pair[3], pair[4], pair[5]]);
            [
                clamp((a[1] + b[1]) / 2.0),
                clamp(a[0]),
                clamp((a[2] + b[2]) / 2.0),
                clamp(b[0]),
            ]
        })
        .collect()
}

#[test]
fn rendered_scenes_saved_as_jpeg_and_as_raw_uyvy_are_still_found() {
    let profile = FieldProfile::Robocup97.profile();
    let config = VisionConfig::default();
    let mut renderer = Renderer::new(&profile, config.camera, CameraNoise::default(), 21);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(21);
    let mut vision = Vision::new(config);
    let dir = scratch("rendered");
    let raw = RawFormat {
        width: config.camera.width,
        height: config.camera.height,
        pixel_format: PixelFormat::Uyvy,
    };
    for k in 0..4 {
        let state = sim::scenes::random_scene(&profile, &mut rng, k as f64 / 30.0);
        let (frame, _, _) = renderer.render(&state);
        let jpeg = dir.join(format!("frame-{k}.jpg"));
        write_frame(&jpeg, &frame).expect("JPEG written");
        let back = read_frame(&jpeg, None).expect("JPEG read back");
        assert_eq!((back.width, back.height), (frame.width, frame.height));
        assert!(
            back.rgb != frame.rgb,
            "JPEG is lossy: the test must see real JPEG data"
        );
        let seen = vision.process(&back).expect("a frame of the camera's size");
        assert_found(&seen, &state, &format!("JPEG frame {k}"));
        let yuv = dir.join(format!("frame-{k}.yuv"));
        std::fs::write(&yuv, to_uyvy(&frame)).expect("raw frame written");
        let back = read_frame(&yuv, Some(raw)).expect("raw frame read back");
        let seen = vision.process(&back).expect("a frame of the camera's size");
        assert_found(&seen, &state, &format!("UYVY frame {k}"));
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// ssl-vision's sample frame `test-data/ssl-field-2008.jpg` (in that repository's history;
/// GPL-3.0, so not kept here) with the hand calibration in `tests/data`: the ball and the
/// five robots on the field (three yellow, two blue), where they are in the image.
#[test]
fn ssl_vision_s_sample_frame_with_its_hand_calibration() {
    let Some(path) = std::env::var_os("SSL_FIELD_JPEG") else {
        println!("skipped: SSL_FIELD_JPEG does not name ssl-vision's ssl-field-2008.jpg");
        return;
    };
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/ssl-field-2008.toml");
    let config = VisionConfig::load(&data).expect("the hand calibration loads");
    let frame = read_frame(Path::new(&path), None).expect("the sample JPEG reads");
    let seen = Vision::new(config)
        .process(&frame)
        .expect("a 780x580 frame");
    assert_eq!(seen.balls.len(), 1, "{seen:?}");
    let near = |px: [f64; 2], want: [f64; 2]| (px[0] - want[0]).hypot(px[1] - want[1]) < 3.0;
    assert!(near(seen.balls[0].px, [487.4, 456.0]), "{seen:?}");
    let mut yellow: Vec<[f64; 2]> = Vec::new();
    let mut blue: Vec<[f64; 2]> = Vec::new();
    for r in &seen.robots {
        match r.team {
            field::TeamColor::Yellow => yellow.push(r.px),
            field::TeamColor::Blue => blue.push(r.px),
        }
    }
    assert_eq!((yellow.len(), blue.len()), (3, 2), "{seen:?}");
    for want in [[258.0, 82.0], [342.9, 58.1], [557.2, 199.8]] {
        assert!(
            yellow.iter().any(|&p| near(p, want)),
            "yellow at {want:?}: {seen:?}"
        );
    }
    for want in [[434.3, 558.5], [477.1, 562.9]] {
        assert!(
            blue.iter().any(|&p| near(p, want)),
            "blue at {want:?}: {seen:?}"
        );
    }
    // Through the calibration: the ball lies in this half, about 0.4 m from the halfway
    // line and 0.6 m right of the middle (image right is -y).
    let [x, y] = seen.balls[0].field_mm;
    assert!(
        (200.0..700.0).contains(&x) && (-900.0..-350.0).contains(&y),
        "{x} {y}"
    );
}
