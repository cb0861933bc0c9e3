//! `robosoccer vision`: test frames rendered, objects detected in images, colours
//! calibrated.

use super::args::parse_seed;
use super::fail;
use clap::Subcommand;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use tools::images;
use vision::image_file::RawFormat;

#[derive(Subcommand)]
pub enum VisionCommand {
    /// Render random scenes as PNG frames, each with its truth (JSON), and the matching
    /// vision configuration (calibration.toml).
    Render {
        #[arg(long, default_value_t = 1, value_parser = parse_seed)]
        seed: u64,
        /// How many frames.
        #[arg(long, default_value_t = 10)]
        count: usize,
        /// Directory to write to (created if needed).
        #[arg(long)]
        out: PathBuf,
    },
    /// Suggest the colour boxes (TOML) from images and the truth files beside them
    /// (`frame-0001.png` with `frame-0001.json`, as `vision render` writes them).
    Calibrate {
        #[arg(required = true)]
        images: Vec<PathBuf>,
        /// Levels added round the range of the sampled pixels.
        #[arg(long, default_value_t = 12.0)]
        margin: f64,
    },
    /// Detect the robots and the ball in images.
    Detect {
        /// Images (JPEG, PNG, BMP, PPM; raw frames with --raw) of the configured camera's
        /// size.
        #[arg(required = true)]
        images: Vec<PathBuf>,
        /// The images are raw camera frames of this size, e.g. 780x580.
        #[arg(long, value_name = "WIDTHxHEIGHT")]
        raw: Option<String>,
        /// The raw frames' pixels: uyvy, yuyv, rgb24, bgr24, or bayer-rggb/bggr/grbg/gbrg.
        #[arg(long, value_name = "NAME", default_value = "uyvy", requires = "raw")]
        pixel_format: String,
        /// Vision configuration (TOML); any section alone, the rest defaults.
        #[arg(long)]
        config: Option<PathBuf>,
        /// Print one JSON object per image instead of a summary line.
        #[arg(long)]
        json: bool,
        /// Draw what was found over the image, into this PNG (OUT-N.png for several).
        #[arg(long, value_name = "OUT.png")]
        overlay: Option<PathBuf>,
    },
}

pub fn run(command: VisionCommand) -> ExitCode {
    match command {
        VisionCommand::Render { seed, count, out } => match images::render(seed, count, &out) {
            Ok(files) => {
                println!("wrote {} files to {}", files.len(), out.display());
                ExitCode::SUCCESS
            }
            Err(e) => fail(e, 1),
        },
        VisionCommand::Calibrate { images, margin } => {
            let pairs: Vec<(PathBuf, PathBuf)> = images
                .iter()
                .map(|i| (i.clone(), i.with_extension("json")))
                .collect();
            match images::calibrate(&pairs, margin) {
                Ok(config) => {
                    print!("{}", config.to_toml());
                    ExitCode::SUCCESS
                }
                Err(e) => fail(e, 1),
            }
        }
        VisionCommand::Detect {
            images,
            raw,
            pixel_format,
            config,
            json,
            overlay,
        } => {
            let raw = match raw
                .map(|size| RawFormat::parse(&size, &pixel_format))
                .transpose()
            {
                Ok(raw) => raw,
                Err(e) => return fail(format!("--raw: {e}"), 2),
            };
            detect(&images, raw, config.as_deref(), json, overlay.as_deref())
        }
    }
}

fn detect(
    images: &[PathBuf],
    raw: Option<RawFormat>,
    config: Option<&Path>,
    json: bool,
    overlay: Option<&Path>,
) -> ExitCode {
    let config = match config {
        Some(path) => match vision::VisionConfig::load(path) {
            Ok(c) => c,
            Err(e) => return fail(e, 2),
        },
        None => vision::VisionConfig::default(),
    };
    let mut vision = vision::Vision::new(config);
    let mut failed = 0;
    for (n, image) in images.iter().enumerate() {
        match images::detect(&mut vision, image, raw) {
            Ok((frame, detected)) => {
                if json {
                    println!("{}", serde_json::to_string(&detected).unwrap_or_default());
                } else {
                    println!(
                        "{}: {} ball(s), {} robot(s), {} region(s) rejected, {:.3} ms",
                        detected.image,
                        detected.sightings.balls.len(),
                        detected.sightings.robots.len(),
                        detected.sightings.rejected_regions,
                        detected.time_ms
                    );
                }
                if let Some(out) = overlay {
                    let path = if images.len() == 1 {
                        out.to_path_buf()
                    } else {
                        let stem = out
                            .file_stem()
                            .map(|s| s.to_string_lossy().into_owned())
                            .unwrap_or_default();
                        out.with_file_name(format!("{stem}-{n}.png"))
                    };
                    if let Err(e) =
                        images::write_frame(&path, &images::overlay(&frame, &detected.sightings))
                    {
                        eprintln!("error: {e}");
                        failed += 1;
                    }
                }
            }
            Err(e) => {
                eprintln!("error: {e}");
                failed += 1;
            }
        }
    }
    if failed > 0 {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}
