//! Vision's configuration, in TOML. Every section may be given alone; the rest keep the
//! defaults, which match the default camera of `shared/spec/world.md`:
//!
//! ```toml
//! [camera]
//! width = 640
//! height = 480
//! homography = [0.21, 0, 320, 0, -0.21, 240, 0, 0, 1]  # row-major, field mm -> pixel
//! k1 = 0.0                                             # radial distortion (optional)
//!
//! [colors.ball]          # also blue, yellow, pink
//! yuv_min = [90, 30, 170]
//! yuv_max = [210, 95, 235]
//!
//! [sizes]                # region areas in pixels, [min, max]
//! ball_area_px = [25, 120]
//! team_area_px = [40, 160]
//! patch_area_px = [10, 70]
//! ```

use crate::color::{ColorClass, YuvBox};
use field::{Calibration, Markers, Profile};
use serde::{Deserialize, Serialize};
use std::path::Path;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigError {
    #[error("{path}: cannot read: {reason}")]
    Read { path: String, reason: String },
    #[error("{path}: {reason}")]
    Parse { path: String, reason: String },
    #[error("{path}: {key}: {reason}")]
    Invalid {
        path: String,
        key: String,
        reason: String,
    },
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Colors {
    pub ball: YuvBox,
    pub blue: YuvBox,
    pub yellow: YuvBox,
    pub pink: YuvBox,
}

impl Default for Colors {
    fn default() -> Self {
        let b = |yuv_min, yuv_max| YuvBox { yuv_min, yuv_max };
        Colors {
            ball: b([90, 30, 170], [210, 95, 235]),
            blue: b([35, 168, 60], [135, 245, 118]),
            yellow: b([130, 0, 125], [255, 85, 172]),
            pink: b([95, 128, 166], [215, 178, 220]),
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Sizes {
    pub ball_area_px: [u32; 2],
    pub team_area_px: [u32; 2],
    pub patch_area_px: [u32; 2],
}

impl Default for Sizes {
    fn default() -> Self {
        // The default camera: ball ~9 px across (~63 px), team circle ~10.5 px (~87 px),
        // patch ~6.3 px (~31 px); wide margins for lighting, blur and perspective.
        Sizes {
            ball_area_px: [25, 120],
            team_area_px: [40, 160],
            patch_area_px: [10, 70],
        }
    }
}

impl Sizes {
    /// The area ranges for markers and a ball of these sizes (mm) seen at `px_per_mm`:
    /// the default ranges, scaled by how much larger the blobs appear than on the
    /// default camera over the robocup97 markers.
    pub fn for_camera(markers: &Markers, ball_diameter: f64, px_per_mm: f64) -> Sizes {
        let reference = field::FieldProfile::Robocup97.profile();
        let reference_scale = Calibration::default().scale_at(field::Vec2::zeros());
        let scaled = |range: [u32; 2], diameter: f64, reference_diameter: f64| {
            let ratio = (diameter * px_per_mm / (reference_diameter * reference_scale)).powi(2);
            range.map(|a| (a as f64 * ratio).round().max(1.0) as u32)
        };
        let d = Sizes::default();
        let m = &reference.markers;
        Sizes {
            ball_area_px: scaled(d.ball_area_px, ball_diameter, reference.ball.diameter),
            team_area_px: scaled(
                d.team_area_px,
                markers.team_circle_diameter,
                m.team_circle_diameter,
            ),
            patch_area_px: scaled(d.patch_area_px, markers.patch_diameter, m.patch_diameter),
        }
    }
}

/// The `[camera]` section; keys left out keep the default camera's values.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CameraSection {
    pub width: u32,
    pub height: u32,
    pub homography: [f64; 9],
    pub k1: f64,
}

impl Default for CameraSection {
    fn default() -> Self {
        Calibration::default().into()
    }
}

impl From<CameraSection> for Calibration {
    fn from(c: CameraSection) -> Calibration {
        Calibration {
            width: c.width,
            height: c.height,
            homography: c.homography,
            k1: c.k1,
        }
    }
}

impl From<Calibration> for CameraSection {
    fn from(c: Calibration) -> CameraSection {
        CameraSection {
            width: c.width,
            height: c.height,
            homography: c.homography,
            k1: c.k1,
        }
    }
}

#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct ColorsPartial {
    ball: Option<YuvBox>,
    blue: Option<YuvBox>,
    yellow: Option<YuvBox>,
    pink: Option<YuvBox>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct FileConfig {
    camera: Option<CameraSection>,
    colors: ColorsPartial,
    sizes: Option<Sizes>,
}

/// Everything vision needs to know about the camera and the colours.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct VisionConfig {
    pub camera: Calibration,
    pub colors: Colors,
    pub sizes: Sizes,
    /// Where the patch sits on our robots: it tells the heading.
    #[serde(skip)]
    pub markers: Markers,
}

impl Default for VisionConfig {
    fn default() -> Self {
        VisionConfig {
            camera: Calibration::default(),
            colors: Colors::default(),
            sizes: Sizes::default(),
            markers: field::FieldProfile::Robocup97.profile().markers,
        }
    }
}

impl VisionConfig {
    /// The configuration for the camera of field profile `profile`: its calibration, its
    /// markers and blob sizes to match; `None` for a field no single camera covers.
    pub fn for_profile(profile: &Profile) -> Option<VisionConfig> {
        let camera = profile.camera?;
        Some(VisionConfig {
            camera,
            colors: Colors::default(),
            sizes: Sizes::for_camera(
                &profile.markers,
                profile.ball.diameter,
                camera.scale_at(field::Vec2::zeros()),
            ),
            markers: profile.markers,
        })
    }

    /// The colour boxes in table order (ball first: it wins where boxes overlap).
    pub fn color_boxes(&self) -> [(ColorClass, YuvBox); 4] {
        [
            (ColorClass::Ball, self.colors.ball),
            (ColorClass::Blue, self.colors.blue),
            (ColorClass::Yellow, self.colors.yellow),
            (ColorClass::Pink, self.colors.pink),
        ]
    }

    /// Reads `path`, on top of the defaults.
    pub fn load(path: &Path) -> Result<VisionConfig, ConfigError> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| ConfigError::Read {
            path: name.clone(),
            reason: e.to_string(),
        })?;
        VisionConfig::parse(&text, &name)
    }

    /// Parses TOML `text` (named `name` in errors), on top of the defaults.
    pub fn parse(text: &str, name: &str) -> Result<VisionConfig, ConfigError> {
        let file: FileConfig = toml::from_str(text).map_err(|e| ConfigError::Parse {
            path: name.to_string(),
            reason: e.message().to_string(),
        })?;
        let d = VisionConfig::default();
        let config = VisionConfig {
            camera: file.camera.map(Calibration::from).unwrap_or(d.camera),
            colors: Colors {
                ball: file.colors.ball.unwrap_or(d.colors.ball),
                blue: file.colors.blue.unwrap_or(d.colors.blue),
                yellow: file.colors.yellow.unwrap_or(d.colors.yellow),
                pink: file.colors.pink.unwrap_or(d.colors.pink),
            },
            sizes: file.sizes.unwrap_or(d.sizes),
            markers: d.markers,
        };
        config.validate(name)?;
        Ok(config)
    }

    fn validate(&self, name: &str) -> Result<(), ConfigError> {
        let invalid = |key: &str, reason: &str| ConfigError::Invalid {
            path: name.to_string(),
            key: key.to_string(),
            reason: reason.to_string(),
        };
        if !self.camera.is_valid() {
            return Err(invalid(
                "camera",
                "the homography cannot be inverted, or a size is zero",
            ));
        }
        for (class, bx) in self.color_boxes() {
            for (i, channel) in ["y", "u", "v"].iter().enumerate() {
                if bx.yuv_min[i] > bx.yuv_max[i] {
                    return Err(invalid(
                        &format!("colors.{}", class.name()),
                        &format!(
                            "yuv_min {channel} {} > yuv_max {channel} {}",
                            bx.yuv_min[i], bx.yuv_max[i]
                        ),
                    ));
                }
            }
        }
        for (key, [lo, hi]) in [
            ("sizes.ball_area_px", self.sizes.ball_area_px),
            ("sizes.team_area_px", self.sizes.team_area_px),
            ("sizes.patch_area_px", self.sizes.patch_area_px),
        ] {
            if lo > hi {
                return Err(invalid(key, &format!("min {lo} > max {hi}")));
            }
        }
        Ok(())
    }

    /// This configuration as TOML, as `load` reads it.
    pub fn to_toml(&self) -> String {
        #[derive(Serialize)]
        struct Out {
            camera: CameraSection,
            colors: Colors,
            sizes: Sizes,
        }
        toml::to_string(&Out {
            camera: self.camera.into(),
            colors: self.colors,
            sizes: self.sizes,
        })
        .unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_camera_profile_gets_its_calibration_and_sizes_that_fit_its_blobs() {
        use field::FieldProfile;
        let robocup97 = VisionConfig::for_profile(&FieldProfile::Robocup97.profile());
        assert_eq!(robocup97, Some(VisionConfig::default()));
        assert_eq!(
            VisionConfig::for_profile(&FieldProfile::SslB.profile()),
            None
        );
        for name in [FieldProfile::Vss3v3, FieldProfile::Vss5v5] {
            let p = name.profile();
            let c = VisionConfig::for_profile(&p).unwrap_or_default();
            assert_eq!(c.markers, p.markers);
            let s = c.camera.scale_at(field::Vec2::zeros());
            let disc = |d: f64| std::f64::consts::PI * (d * s / 2.0).powi(2);
            for (range, d) in [
                (c.sizes.ball_area_px, p.ball.diameter),
                (c.sizes.team_area_px, p.markers.team_circle_diameter),
                (c.sizes.patch_area_px, p.markers.patch_diameter),
            ] {
                let area = disc(d);
                assert!(
                    range[0] as f64 <= 0.6 * area && area * 1.5 <= range[1] as f64,
                    "{name}: {area} in {range:?}"
                );
            }
            // The whole field and its goals are in the image.
            let f = p.field;
            for corner in [[1.0, 1.0], [-1.0, -1.0]] {
                let at = field::Vec2::new(
                    corner[0] * (f.half_length() + f.goal_depth),
                    corner[1] * f.half_width(),
                );
                let px = c.camera.field_to_pixel(at).unwrap_or_default();
                assert!(
                    px.x > 0.0
                        && px.y > 0.0
                        && px.x < c.camera.width as f64
                        && px.y < c.camera.height as f64,
                    "{name}: {px:?}"
                );
            }
        }
    }

    #[test]
    fn a_section_alone_keeps_the_other_defaults_and_round_trips() {
        let c = VisionConfig::parse("[sizes]\nball_area_px = [20, 100]\nteam_area_px = [40, 160]\npatch_area_px = [10, 70]\n", "t").unwrap();
        assert_eq!(c.sizes.ball_area_px, [20, 100]);
        assert_eq!(c.colors, Colors::default());
        assert_eq!(c.camera, Calibration::default());
        let again = VisionConfig::parse(&c.to_toml(), "t").unwrap();
        assert_eq!(again, c);
    }

    #[test]
    fn a_key_alone_keeps_the_rest_of_its_section() {
        let c = VisionConfig::parse(
            "[camera]\nk1 = -0.02\n[sizes]\nball_area_px = [20, 100]\n",
            "t",
        )
        .unwrap();
        assert_eq!(c.camera.k1, -0.02);
        assert_eq!(c.camera.homography, Calibration::default().homography);
        assert_eq!(c.sizes.ball_area_px, [20, 100]);
        assert_eq!(c.sizes.team_area_px, Sizes::default().team_area_px);
    }

    #[test]
    fn unknown_keys_and_inverted_ranges_are_refused_with_the_key() {
        let e = VisionConfig::parse(
            "[camera]\nwidth = 640\nheight = 480\nhomography = [1,0,0,0,1,0,0,0,1]\nfocus = 3\n",
            "f.toml",
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("f.toml") && e.to_string().contains("focus"),
            "{e}"
        );
        let e = VisionConfig::parse(
            "[colors.ball]\nyuv_min = [200, 30, 170]\nyuv_max = [100, 95, 235]\n",
            "f.toml",
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("colors.ball") && e.to_string().contains("yuv_min y 200"),
            "{e}"
        );
        let e = VisionConfig::parse(
            "[camera]\nwidth = 640\nheight = 480\nhomography = [0,0,0,0,0,0,0,0,0]\n",
            "f.toml",
        )
        .unwrap_err();
        assert!(e.to_string().contains("camera"), "{e}");
    }
}
