//! Images for the vision pipeline (`robosoccer vision`): rendering test frames to PNG with
//! their truth, detecting the objects in images (JPEG, PNG, BMP, PPM, raw camera frames;
//! `vision::image_file` reads them), and drawing what was found over an image.

use field::{CameraFrame, FieldProfile, RobotFrame};
use rand::SeedableRng;
use serde::Serialize;
use sim::{CameraNoise, Renderer};
use std::path::{Path, PathBuf};
use std::time::Instant;
use vision::image_file::{self, RawFormat};
use vision::{Sightings, Vision, VisionConfig};

#[derive(Debug, thiserror::Error)]
pub enum ImageError {
    #[error("{path}: {reason}")]
    Read { path: String, reason: String },
    #[error("{path}: cannot write: {reason}")]
    Write { path: String, reason: String },
    #[error("{path}: {reason}")]
    Frame { path: String, reason: String },
}

/// Reads an image file (JPEG, PNG, BMP, PPM) or, with `raw`, a raw camera frame as an RGB
/// frame.
pub fn read_frame(path: &Path, raw: Option<RawFormat>) -> Result<CameraFrame, ImageError> {
    image_file::read_frame(path, raw).map_err(|e| ImageError::Read {
        path: e.path,
        reason: e.problem,
    })
}

/// Writes an RGB frame as an image file, its format chosen by the extension.
pub fn write_frame(path: &Path, frame: &CameraFrame) -> Result<(), ImageError> {
    image_file::write_frame(path, frame).map_err(|e| ImageError::Write {
        path: e.path,
        reason: e.problem,
    })
}

#[derive(Debug, Clone, Serialize)]
pub struct TruthBall {
    pub px: [f64; 2],
    pub field_mm: [f64; 2],
}

#[derive(Debug, Clone, Serialize)]
pub struct TruthRobot {
    pub team: field::TeamColor,
    pub id: u8,
    pub px: [f64; 2],
    pub field_mm: [f64; 2],
    pub orientation_rad: f64,
    pub frame: RobotFrame,
}

/// What the renderer drew in one frame.
#[derive(Debug, Clone, Serialize)]
pub struct Truth {
    pub image: String,
    pub seed: u64,
    pub t: f64,
    pub ball: Option<TruthBall>,
    pub robots: Vec<TruthRobot>,
}

/// Renders `count` random scenes into `dir`: `frame-NNNN.png`, `frame-NNNN.json` (the
/// truth) and `calibration.toml` (the vision config that matches the camera). Returns
/// the files written.
pub fn render(seed: u64, count: usize, dir: &Path) -> Result<Vec<PathBuf>, ImageError> {
    std::fs::create_dir_all(dir).map_err(|e| ImageError::Write {
        path: dir.display().to_string(),
        reason: e.to_string(),
    })?;
    let profile = FieldProfile::Robocup97.profile();
    let config = VisionConfig::default();
    let mut renderer = Renderer::new(&profile, config.camera, CameraNoise::default(), seed);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ 0x5ce0e);
    let mut written = Vec::new();
    let calibration = dir.join("calibration.toml");
    std::fs::write(&calibration, config.to_toml()).map_err(|e| ImageError::Write {
        path: calibration.display().to_string(),
        reason: e.to_string(),
    })?;
    written.push(calibration);
    for k in 0..count {
        let state = sim::scenes::random_scene(&profile, &mut rng, k as f64 / profile.camera_rate);
        let (frame, ball, robots) = renderer.render(&state);
        let png = dir.join(format!("frame-{k:04}.png"));
        write_frame(&png, &frame)?;
        let truth = Truth {
            image: png
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default(),
            seed,
            t: state.t,
            ball: ball.map(|b| TruthBall {
                px: b.px,
                field_mm: b.field_mm,
            }),
            robots: robots
                .into_iter()
                .map(|(r, d)| TruthRobot {
                    team: r.id.team,
                    id: r.id.number,
                    px: d.px,
                    field_mm: d.field_mm,
                    orientation_rad: r.pose.heading,
                    frame: r.frame,
                })
                .collect(),
        };
        let json = dir.join(format!("frame-{k:04}.json"));
        std::fs::write(
            &json,
            serde_json::to_string_pretty(&truth).unwrap_or_default(),
        )
        .map_err(|e| ImageError::Write {
            path: json.display().to_string(),
            reason: e.to_string(),
        })?;
        written.push(png);
        written.push(json);
    }
    Ok(written)
}

/// One image's detections, as `robosoccer vision detect` prints them.
#[derive(Debug, Clone, Serialize)]
pub struct Detected {
    pub image: String,
    pub width: u32,
    pub height: u32,
    #[serde(flatten)]
    pub sightings: Sightings,
    pub time_ms: f64,
}

/// Detects the objects in the image at `path` (a raw camera frame with `raw`).
pub fn detect(
    vision: &mut Vision,
    path: &Path,
    raw: Option<RawFormat>,
) -> Result<(CameraFrame, Detected), ImageError> {
    let frame = read_frame(path, raw)?;
    let started = Instant::now();
    let sightings = vision.process(&frame).map_err(|e| ImageError::Frame {
        path: path.display().to_string(),
        reason: e.to_string(),
    })?;
    let time_ms = started.elapsed().as_secs_f64() * 1000.0;
    let detected = Detected {
        image: path.display().to_string(),
        width: frame.width,
        height: frame.height,
        sightings,
        time_ms,
    };
    Ok((frame, detected))
}

/// Draws what was found over `frame`: a ring round each ball, a box round each robot in
/// its team's colour, a line along each heading.
pub fn overlay(frame: &CameraFrame, found: &Sightings) -> CameraFrame {
    let mut out = frame.clone();
    let (w, h) = (frame.width as i64, frame.height as i64);
    let mut put = |u: i64, v: i64, c: [u8; 3]| {
        if u >= 0 && v >= 0 && u < w && v < h {
            let i = ((v * w + u) * 3) as usize;
            out.rgb[i..i + 3].copy_from_slice(&c);
        }
    };
    for b in &found.balls {
        let (cu, cv) = (b.px[0], b.px[1]);
        for k in 0..64 {
            let a = k as f64 / 64.0 * std::f64::consts::TAU;
            put(
                (cu + 9.0 * a.cos()) as i64,
                (cv + 9.0 * a.sin()) as i64,
                [255, 0, 255],
            );
        }
    }
    for r in &found.robots {
        let colour = match r.team {
            field::TeamColor::Blue => [0, 200, 255],
            field::TeamColor::Yellow => [255, 255, 0],
        };
        let (cu, cv) = (r.px[0] as i64, r.px[1] as i64);
        for d in -16..=16 {
            put(cu + d, cv - 16, colour);
            put(cu + d, cv + 16, colour);
            put(cu - 16, cv + d, colour);
            put(cu + 16, cv + d, colour);
        }
        if let Some(o) = r.orientation_rad {
            // Image v points down: the field's +y is up.
            for s in 0..24 {
                put(
                    cu + (s as f64 * o.cos()) as i64,
                    cv - (s as f64 * o.sin()) as i64,
                    [255, 255, 255],
                );
            }
        }
    }
    out
}

/// Suggests the colour boxes from rendered frames and their truth files: the pixels
/// around each ball, each team circle and each patch, widened by `margin` levels.
pub fn calibrate(pairs: &[(PathBuf, PathBuf)], margin: f64) -> Result<VisionConfig, ImageError> {
    #[derive(serde::Deserialize)]
    struct TruthIn {
        ball: Option<TruthBallIn>,
        robots: Vec<TruthRobotIn>,
    }
    #[derive(serde::Deserialize)]
    struct TruthBallIn {
        px: [f64; 2],
    }
    #[derive(serde::Deserialize)]
    struct TruthRobotIn {
        team: field::TeamColor,
        field_mm: [f64; 2],
        orientation_rad: f64,
    }
    let mut config = VisionConfig::default();
    let cal = config.camera;
    let markers = config.markers;
    let mut boxes: [Option<vision::YuvBox>; 4] = [None; 4];
    let widen = |old: Option<vision::YuvBox>, new: Option<vision::YuvBox>| match (old, new) {
        (Some(a), Some(b)) => Some(vision::YuvBox {
            yuv_min: [0, 1, 2].map(|i| a.yuv_min[i].min(b.yuv_min[i])),
            yuv_max: [0, 1, 2].map(|i| a.yuv_max[i].max(b.yuv_max[i])),
        }),
        (a, b) => a.or(b),
    };
    for (image, truth) in pairs {
        let frame = read_frame(image, None)?;
        let text = std::fs::read_to_string(truth).map_err(|e| ImageError::Read {
            path: truth.display().to_string(),
            reason: e.to_string(),
        })?;
        let truth_in: TruthIn = serde_json::from_str(&text).map_err(|e| ImageError::Read {
            path: truth.display().to_string(),
            reason: e.to_string(),
        })?;
        let px = |p: field::Vec2| cal.field_to_pixel(p).map(|q| [q.x, q.y]);
        // Sample the inner part of each marker: its edge blends with what is around it.
        let inner = |diameter_mm: f64| 0.3 * diameter_mm * cal.scale_at(field::Vec2::zeros());
        let ball_points: Vec<[f64; 2]> = truth_in.ball.iter().map(|b| b.px).collect();
        let team_points = |team: field::TeamColor| -> Vec<[f64; 2]> {
            truth_in
                .robots
                .iter()
                .filter(|r| r.team == team)
                .filter_map(|r| px(field::Vec2::new(r.field_mm[0], r.field_mm[1])))
                .collect()
        };
        let patch_points: Vec<[f64; 2]> = truth_in
            .robots
            .iter()
            .filter_map(|r| {
                let c = field::Vec2::new(r.field_mm[0], r.field_mm[1]);
                px(c + field::geometry::unit(r.orientation_rad) * markers.patch_offset)
            })
            .collect();
        let ball_d = FieldProfile::Robocup97.profile().ball.diameter;
        let found = [
            vision::calibrate::suggest_box(&frame, &ball_points, inner(ball_d), margin),
            vision::calibrate::suggest_box(
                &frame,
                &team_points(field::TeamColor::Blue),
                inner(markers.team_circle_diameter),
                margin,
            ),
            vision::calibrate::suggest_box(
                &frame,
                &team_points(field::TeamColor::Yellow),
                inner(markers.team_circle_diameter),
                margin,
            ),
            vision::calibrate::suggest_box(
                &frame,
                &patch_points,
                inner(markers.patch_diameter),
                margin,
            ),
        ];
        for (slot, new) in boxes.iter_mut().zip(found) {
            *slot = widen(*slot, new);
        }
    }
    let [ball, blue, yellow, pink] = boxes;
    let c = &mut config.colors;
    c.ball = ball.unwrap_or(c.ball);
    c.blue = blue.unwrap_or(c.blue);
    c.yellow = yellow.unwrap_or(c.yellow);
    c.pink = pink.unwrap_or(c.pink);
    Ok(config)
}
