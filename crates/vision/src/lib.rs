//! Global vision (paper section 3.1): from one overhead RGB frame to unordered
//! detections of robots and ball in field millimetres. It has no simulator dependency:
//! any frame, rendered or real, goes through the same steps.
//!
//! # Layout
//!
//! - [`color`]: colour classes as boxes in YUV (BT.601), compiled to a lookup table, as
//!   CMVision and ssl-vision do.
//! - [`segment`]: run-length encoding of the classified rows and connected regions merged
//!   from the runs, with area, centroid and bounding box.
//! - [`assemble`]: the paper's first filter (region size) and the assembly of balls,
//!   robots and our robots' headings from the pink patch next to a team circle.
//! - [`config`]: the TOML configuration (camera, colours, sizes) with defaults that match
//!   the default camera.
//! - [`calibrate`]: colour calibration: suggests YUV boxes from an image and marked points.
//! - [`image_file`]: frames from files: JPEG, PNG, BMP, PPM, and raw camera frames (UYVY,
//!   YUYV, RGB24, BGR24, Bayer).

pub mod assemble;
pub mod calibrate;
pub mod color;
pub mod config;
pub mod image_file;
pub mod segment;

pub use assemble::{BallSighting, RobotSighting, Sightings};
pub use color::{ColorClass, ColorTable, YuvBox};
pub use config::{ConfigError, VisionConfig};
pub use image_file::{ImageFileError, PixelFormat, RawFormat};

use field::CameraFrame;

/// The whole pipeline for one camera configuration: built once, run on every frame.
pub struct Vision {
    config: VisionConfig,
    table: ColorTable,
    segmenter: segment::Segmenter,
}

/// A frame vision cannot process.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum FrameError {
    #[error("image is {got_w}x{got_h}, the camera is configured for {want_w}x{want_h}")]
    WrongSize {
        got_w: u32,
        got_h: u32,
        want_w: u32,
        want_h: u32,
    },
    #[error("frame data is {got} bytes, {want} expected for RGB")]
    WrongLength { got: usize, want: usize },
}

impl Vision {
    pub fn new(config: VisionConfig) -> Vision {
        let table = ColorTable::new(&config.color_boxes());
        Vision {
            segmenter: segment::Segmenter::new(
                config.camera.width as usize,
                config.camera.height as usize,
            ),
            table,
            config,
        }
    }

    pub fn config(&self) -> &VisionConfig {
        &self.config
    }

    /// Detects the robots and the ball in `frame`.
    pub fn process(&mut self, frame: &CameraFrame) -> Result<Sightings, FrameError> {
        let cam = &self.config.camera;
        if frame.width != cam.width || frame.height != cam.height {
            return Err(FrameError::WrongSize {
                got_w: frame.width,
                got_h: frame.height,
                want_w: cam.width,
                want_h: cam.height,
            });
        }
        let want = cam.width as usize * cam.height as usize * 3;
        if frame.rgb.len() != want {
            return Err(FrameError::WrongLength {
                got: frame.rgb.len(),
                want,
            });
        }
        let regions = self.segmenter.regions(&frame.rgb, &self.table);
        Ok(assemble::assemble(regions, &self.config))
    }
}
