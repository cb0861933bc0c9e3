//! `robosoccer vision` as a user runs it: render frames, detect, bad input.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn robosoccer(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_robosoccer"))
        .args(args)
        .output()
        .expect("the robosoccer binary runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("robosoccer-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn rendered_frames_are_detected_as_their_truth_says() {
    let dir = scratch("render");
    let out = robosoccer(&[
        "vision",
        "render",
        "--seed",
        "4",
        "--count",
        "3",
        "--out",
        s(&dir),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let image = dir.join("frame-0001.png");
    let overlay = dir.join("overlay.png");
    let out = robosoccer(&[
        "vision",
        "detect",
        s(&image),
        "--config",
        s(&dir.join("calibration.toml")),
        "--json",
        "--overlay",
        s(&overlay),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let found: Value = serde_json::from_slice(&out.stdout).unwrap();
    let truth: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("frame-0001.json")).unwrap())
            .unwrap();
    assert_eq!(found["width"], 640);
    assert_eq!(found["robots"].as_array().unwrap().len(), 10);
    assert_eq!(found["balls"].as_array().unwrap().len(), 1);
    let near = |a: &Value, b: &Value| {
        let d = |i: usize| a[i].as_f64().unwrap() - b[i].as_f64().unwrap();
        d(0).hypot(d(1))
    };
    assert!(near(&found["balls"][0]["field_mm"], &truth["ball"]["field_mm"]) < 10.0);
    for robot in truth["robots"].as_array().unwrap() {
        let seen = found["robots"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|r| r["team"] == robot["team"])
            .map(|r| near(&r["field_mm"], &robot["field_mm"]))
            .fold(f64::INFINITY, f64::min);
        assert!(seen < 10.0, "{robot}");
    }
    assert!(
        found["rejected_regions"].as_u64().unwrap() > 20,
        "the specks are rejected"
    );
    assert!(overlay.exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_images_and_configs_name_the_file_and_the_rest_is_processed() {
    let dir = scratch("badvision");
    robosoccer(&["vision", "render", "--count", "1", "--out", s(&dir)]);
    let good = dir.join("frame-0000.png");
    let truncated = dir.join("truncated.png");
    let bytes = std::fs::read(&good).unwrap();
    std::fs::write(&truncated, &bytes[..bytes.len() / 3]).unwrap();
    let text = dir.join("notes.png");
    std::fs::write(&text, "not an image").unwrap();
    let small = dir.join("small.png");
    image::save_buffer(
        &small,
        &vec![0u8; 32 * 24 * 3],
        32,
        24,
        image::ExtendedColorType::Rgb8,
    )
    .unwrap();
    let missing = dir.join("missing.png");
    let out = robosoccer(&[
        "vision",
        "detect",
        s(&missing),
        s(&truncated),
        s(&text),
        s(&small),
        s(&good),
        "--json",
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    for bad in [&missing, &truncated, &text, &small] {
        assert!(
            stderr.contains(s(bad)),
            "{} missing from {stderr}",
            bad.display()
        );
    }
    assert!(stderr.contains("32x24"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        stdout.lines().count(),
        1,
        "the good image is still processed"
    );

    for (name, toml, expected) in [
        ("unknown.toml", "[camera]\nwidth = 640\nheight = 480\nhomography = [0.21, 0, 320, 0, -0.21, 240, 0, 0, 1]\nzoom = 2\n", "zoom"),
        ("inverted.toml", "[colors.pink]\nyuv_min = [200, 128, 166]\nyuv_max = [100, 178, 220]\n", "colors.pink"),
        ("sizes.toml", "[sizes]\nball_area_px = [90, 10]\nteam_area_px = [40, 160]\npatch_area_px = [10, 70]\n", "sizes.ball_area_px"),
    ] {
        let config = dir.join(name);
        std::fs::write(&config, toml).unwrap();
        let out = robosoccer(&["vision", "detect", s(&good), "--config", s(&config)]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains(name) && stderr.contains(expected), "{stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_match_plays_through_the_camera_and_vision() {
    let out = robosoccer(&[
        "match",
        "--perception",
        "camera",
        "--duration",
        "10",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report["perception"], "camera");
    let tracking = &report["tracking"]["home"];
    assert!(tracking["robot_frames"].as_u64().unwrap() > 2900);
    // Vision sees every robot every frame: the trackers lose none.
    assert!(
        tracking["wrong_robot_frames"].as_u64().unwrap() < 30,
        "{tracking}"
    );
    assert_eq!(tracking["swaps"], 0);
}
