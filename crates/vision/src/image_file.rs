//! Camera images from files: the encoded formats a still of a field comes in (JPEG, PNG,
//! BMP, PPM/PGM) and the raw frames SSL cameras deliver (YUV 4:2:2 as UYVY or YUYV, RGB24,
//! BGR24, 8-bit Bayer), all turned into the RGB [`CameraFrame`] vision reads. Every way a
//! file can be wrong (unreadable, unknown extension, corrupt, truncated, wrong size) is one
//! [`ImageFileError`] naming the file and the problem; nothing here panics on bad input.

use field::CameraFrame;
use std::io::Cursor;
use std::path::Path;
use std::str::FromStr;

/// A file that cannot be turned into a frame: displayed as `path: problem`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{path}: {problem}")]
pub struct ImageFileError {
    pub path: String,
    pub problem: String,
}

impl ImageFileError {
    fn new(path: &str, problem: impl Into<String>) -> ImageFileError {
        ImageFileError {
            path: path.to_string(),
            problem: problem.into(),
        }
    }
}

/// The layout of a raw camera frame's pixels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PixelFormat {
    /// YUV 4:2:2, bytes U0 Y0 V0 Y1 for each pair of pixels (IEEE 1394 / DCAM cameras).
    Uyvy,
    /// YUV 4:2:2, bytes Y0 U0 Y1 V0 for each pair of pixels (most USB cameras).
    Yuyv,
    /// 3 bytes a pixel, R G B.
    Rgb24,
    /// 3 bytes a pixel, B G R.
    Bgr24,
    /// One byte a pixel behind a colour filter; the name gives the top-left 2x2 cell.
    Bayer(BayerPattern),
}

/// The colours of the top-left 2x2 cell of a Bayer sensor, row by row.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BayerPattern {
    Rggb,
    Bggr,
    Grbg,
    Gbrg,
}

impl PixelFormat {
    pub const NAMES: &'static str =
        "uyvy, yuyv, rgb24, bgr24, bayer-rggb, bayer-bggr, bayer-grbg, bayer-gbrg";

    /// The size in bytes of a `width` x `height` frame, or `None` if the width cannot be
    /// stored in this format (4:2:2 pairs pixels) or the size overflows.
    pub fn frame_bytes(self, width: u32, height: u32) -> Option<usize> {
        let pixels = (width as usize).checked_mul(height as usize)?;
        match self {
            PixelFormat::Uyvy | PixelFormat::Yuyv if !width.is_multiple_of(2) => None,
            PixelFormat::Uyvy | PixelFormat::Yuyv => pixels.checked_mul(2),
            PixelFormat::Rgb24 | PixelFormat::Bgr24 => pixels.checked_mul(3),
            PixelFormat::Bayer(_) => Some(pixels),
        }
    }
}

impl FromStr for PixelFormat {
    type Err = String;
    fn from_str(s: &str) -> Result<PixelFormat, String> {
        Ok(match s.to_ascii_lowercase().as_str() {
            "uyvy" | "yuv422" => PixelFormat::Uyvy,
            "yuyv" | "yuy2" => PixelFormat::Yuyv,
            "rgb24" | "rgb" => PixelFormat::Rgb24,
            "bgr24" | "bgr" => PixelFormat::Bgr24,
            "bayer-rggb" | "rggb" => PixelFormat::Bayer(BayerPattern::Rggb),
            "bayer-bggr" | "bggr" => PixelFormat::Bayer(BayerPattern::Bggr),
            "bayer-grbg" | "grbg" => PixelFormat::Bayer(BayerPattern::Grbg),
            "bayer-gbrg" | "gbrg" => PixelFormat::Bayer(BayerPattern::Gbrg),
            other => {
                return Err(format!(
                    "unknown pixel format {other:?} (known: {})",
                    PixelFormat::NAMES
                ))
            }
        })
    }
}

/// How to read a raw frame: its size and its pixel layout.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RawFormat {
    pub width: u32,
    pub height: u32,
    pub pixel_format: PixelFormat,
}

impl RawFormat {
    /// From the command line's `--raw WIDTHxHEIGHT` and `--pixel-format NAME`.
    pub fn parse(size: &str, pixel_format: &str) -> Result<RawFormat, String> {
        let (width, height) = parse_size(size)?;
        let pixel_format: PixelFormat = pixel_format.parse()?;
        pixel_format.frame_bytes(width, height).ok_or_else(|| {
            format!("a {width}x{height} frame cannot be stored as {pixel_format:?} (4:2:2 needs an even width)")
        })?;
        Ok(RawFormat {
            width,
            height,
            pixel_format,
        })
    }
}

/// Parses `WIDTHxHEIGHT` (e.g. `780x580`).
pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let bad = || format!("{s:?} is not a size WIDTHxHEIGHT such as 780x580");
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let w: u32 = w.trim().parse().map_err(|_| bad())?;
    let h: u32 = h.trim().parse().map_err(|_| bad())?;
    if w == 0 || h == 0 {
        return Err(bad());
    }
    Ok((w, h))
}

/// The encoded formats read, by file extension.
pub const EXTENSIONS: &str = "jpg, jpeg, png, bmp, ppm, pgm, pnm";

fn format_of(path: &Path) -> Result<image::ImageFormat, String> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    match ext.as_str() {
        "jpg" | "jpeg" => Ok(image::ImageFormat::Jpeg),
        "png" => Ok(image::ImageFormat::Png),
        "bmp" => Ok(image::ImageFormat::Bmp),
        "ppm" | "pgm" | "pnm" | "pbm" => Ok(image::ImageFormat::Pnm),
        "" => Err(format!(
            "no file extension to tell the image format (read: {EXTENSIONS}; raw frames with --raw WIDTHxHEIGHT --pixel-format FORMAT)"
        )),
        other => Err(format!(
            "unknown image extension .{other} (read: {EXTENSIONS}; raw frames with --raw WIDTHxHEIGHT --pixel-format FORMAT)"
        )),
    }
}

/// Reads the image at `path`: a raw frame when `raw` is given, otherwise an encoded image
/// of the format its extension names.
pub fn read_frame(path: &Path, raw: Option<RawFormat>) -> Result<CameraFrame, ImageFileError> {
    let name = path.display().to_string();
    // The format first: an unknown extension is said before the file is even opened.
    let format = match raw {
        Some(_) => None,
        None => Some(format_of(path).map_err(|p| ImageFileError::new(&name, p))?),
    };
    let bytes =
        std::fs::read(path).map_err(|e| ImageFileError::new(&name, format!("cannot read: {e}")))?;
    match (raw, format) {
        (Some(raw), _) => decode_raw(&bytes, raw).map_err(|p| ImageFileError::new(&name, p)),
        (None, Some(format)) => {
            decode_encoded(&bytes, format).map_err(|p| ImageFileError::new(&name, p))
        }
        (None, None) => Err(ImageFileError::new(&name, "no format")),
    }
}

/// Decodes an encoded image (JPEG, PNG, BMP, PNM) in memory into an RGB frame.
pub fn decode_encoded(bytes: &[u8], format: image::ImageFormat) -> Result<CameraFrame, String> {
    let mut reader = image::ImageReader::with_format(Cursor::new(bytes), format);
    // A corrupt header may claim any size: refuse what no camera delivers.
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(16_384);
    limits.max_image_height = Some(16_384);
    reader.limits(limits);
    let image = reader
        .decode()
        .map_err(|e| format!("not a readable {format:?} image: {e}"))?;
    let rgb = image.to_rgb8();
    Ok(CameraFrame {
        t: 0.0,
        width: rgb.width(),
        height: rgb.height(),
        rgb: rgb.into_raw(),
    })
}

/// BT.601 YUV to RGB, the inverse of [`field::rgb_to_yuv`], in 16.16 fixed point.
#[inline]
fn yuv_to_rgb(y: u8, u: u8, v: u8) -> [u8; 3] {
    let (y, u, v) = ((y as i32) << 16, u as i32 - 128, v as i32 - 128);
    let c = |x: i32| ((x + (1 << 15)) >> 16).clamp(0, 255) as u8;
    [
        c(y + 91_881 * v),
        c(y - 22_554 * u - 46_802 * v),
        c(y + 116_130 * u),
    ]
}

/// Decodes a raw frame: `bytes` must hold exactly one frame of `format`.
pub fn decode_raw(bytes: &[u8], format: RawFormat) -> Result<CameraFrame, String> {
    let RawFormat {
        width,
        height,
        pixel_format,
    } = format;
    let want = pixel_format.frame_bytes(width, height).ok_or_else(|| {
        format!("a {width}x{height} frame cannot be stored as {pixel_format:?} (4:2:2 needs an even width)")
    })?;
    if bytes.len() != want {
        let what = if bytes.len() < want {
            "truncated"
        } else {
            "too long"
        };
        return Err(format!(
            "{what}: {} bytes, a {width}x{height} {pixel_format:?} frame is {want} bytes",
            bytes.len()
        ));
    }
    let (w, h) = (width as usize, height as usize);
    let mut rgb = vec![0u8; w * h * 3];
    match pixel_format {
        PixelFormat::Uyvy | PixelFormat::Yuyv => {
            // Byte offsets of U, Y0, V, Y1 within each 4-byte pair of pixels.
            let [iu, iy0, iv, iy1] = if pixel_format == PixelFormat::Uyvy {
                [0, 1, 2, 3]
            } else {
                [1, 0, 3, 2]
            };
            for (pair, out) in bytes.chunks_exact(4).zip(rgb.chunks_exact_mut(6)) {
                let (u, v) = (pair[iu], pair[iv]);
                out[..3].copy_from_slice(&yuv_to_rgb(pair[iy0], u, v));
                out[3..].copy_from_slice(&yuv_to_rgb(pair[iy1], u, v));
            }
        }
        PixelFormat::Rgb24 => rgb.copy_from_slice(bytes),
        PixelFormat::Bgr24 => {
            for (p, out) in bytes.chunks_exact(3).zip(rgb.chunks_exact_mut(3)) {
                out.copy_from_slice(&[p[2], p[1], p[0]]);
            }
        }
        PixelFormat::Bayer(pattern) => demosaic(bytes, w, h, pattern, &mut rgb),
    }
    Ok(CameraFrame {
        t: 0.0,
        width,
        height,
        rgb,
    })
}

/// Bilinear demosaicing: each pixel keeps its own colour and takes the other two as the
/// mean of the nearest pixels that carry them (edges clamp).
fn demosaic(raw: &[u8], w: usize, h: usize, pattern: BayerPattern, rgb: &mut [u8]) {
    // Colour (0 R, 1 G, 2 B) at even/odd row and column.
    let cell = match pattern {
        BayerPattern::Rggb => [[0, 1], [1, 2]],
        BayerPattern::Bggr => [[2, 1], [1, 0]],
        BayerPattern::Grbg => [[1, 0], [2, 1]],
        BayerPattern::Gbrg => [[1, 2], [0, 1]],
    };
    let colour = |u: usize, v: usize| cell[v % 2][u % 2];
    for v in 0..h {
        for u in 0..w {
            let mut sum = [0u32; 3];
            let mut n = [0u32; 3];
            for dv in -1i64..=1 {
                for du in -1i64..=1 {
                    let (uu, vv) = (u as i64 + du, v as i64 + dv);
                    if uu < 0 || vv < 0 || uu >= w as i64 || vv >= h as i64 {
                        continue;
                    }
                    let (uu, vv) = (uu as usize, vv as usize);
                    let c = colour(uu, vv);
                    // Greens: only the 4-neighbours (the diagonal ones are farther).
                    if c == 1 && du != 0 && dv != 0 {
                        continue;
                    }
                    sum[c] += raw[vv * w + uu] as u32;
                    n[c] += 1;
                }
            }
            let own = colour(u, v);
            let out = &mut rgb[(v * w + u) * 3..(v * w + u) * 3 + 3];
            for c in 0..3 {
                out[c] = if c == own {
                    raw[v * w + u]
                } else {
                    // The mean of the neighbours that carry this colour, rounded.
                    (sum[c] + n[c] / 2).checked_div(n[c]).map_or(0, |m| m as u8)
                };
            }
        }
    }
}

/// Writes `frame` as an image of the format its extension names (PNG for an overlay).
pub fn write_frame(path: &Path, frame: &CameraFrame) -> Result<(), ImageFileError> {
    let name = path.display().to_string();
    let format = format_of(path).map_err(|p| ImageFileError::new(&name, p))?;
    image::save_buffer_with_format(
        path,
        &frame.rgb,
        frame.width,
        frame.height,
        image::ExtendedColorType::Rgb8,
        format,
    )
    .map_err(|e| ImageFileError::new(&name, format!("cannot write: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;
    use field::rgb_to_yuv;

    fn raw(w: u32, h: u32, pixel_format: PixelFormat) -> RawFormat {
        RawFormat {
            width: w,
            height: h,
            pixel_format,
        }
    }

    #[test]
    fn yuv_to_rgb_inverts_rgb_to_yuv_within_a_level() {
        for rgb in [
            [248u8, 118, 18],
            [30, 80, 230],
            [240, 220, 40],
            [0, 0, 0],
            [255, 255, 255],
        ] {
            let yuv = rgb_to_yuv(rgb).map(|c| c.round().clamp(0.0, 255.0) as u8);
            let back = yuv_to_rgb(yuv[0], yuv[1], yuv[2]);
            for k in 0..3 {
                assert!(
                    (back[k] as i32 - rgb[k] as i32).abs() <= 2,
                    "{rgb:?} -> {back:?}"
                );
            }
        }
    }

    #[test]
    fn uyvy_and_yuyv_give_the_same_pixels_in_their_byte_orders() {
        // Two pixels: a grey and an orange-ish one sharing the chroma of their pair.
        let uyvy = [90u8, 120, 200, 180];
        let yuyv = [120u8, 90, 180, 200];
        let a = decode_raw(&uyvy, raw(2, 1, PixelFormat::Uyvy)).unwrap();
        let b = decode_raw(&yuyv, raw(2, 1, PixelFormat::Yuyv)).unwrap();
        assert_eq!(a, b);
        assert_eq!(&a.rgb[..3], &yuv_to_rgb(120, 90, 200));
        assert_eq!(&a.rgb[3..], &yuv_to_rgb(180, 90, 200));
    }

    #[test]
    fn rgb_bgr_and_bayer_frames_decode_to_their_colours() {
        let rgb = decode_raw(&[1, 2, 3, 4, 5, 6], raw(2, 1, PixelFormat::Rgb24)).unwrap();
        assert_eq!(rgb.rgb, vec![1, 2, 3, 4, 5, 6]);
        let bgr = decode_raw(&[1, 2, 3, 4, 5, 6], raw(2, 1, PixelFormat::Bgr24)).unwrap();
        assert_eq!(bgr.rgb, vec![3, 2, 1, 6, 5, 4]);
        // A flat orange scene behind an RGGB filter comes back flat orange.
        let (w, h) = (6usize, 4usize);
        let orange = [248u8, 118, 18];
        let mosaic: Vec<u8> = (0..w * h)
            .map(|i| {
                let (u, v) = (i % w, i / w);
                orange[[[0, 1], [1, 2]][v % 2][u % 2]]
            })
            .collect();
        let f = decode_raw(
            &mosaic,
            raw(w as u32, h as u32, PixelFormat::Bayer(BayerPattern::Rggb)),
        )
        .unwrap();
        assert!(f.rgb.chunks_exact(3).all(|p| p == orange));
    }

    #[test]
    fn a_truncated_or_wrong_sized_raw_frame_says_what_was_expected() {
        let e = decode_raw(&[0; 100], raw(8, 8, PixelFormat::Uyvy)).unwrap_err();
        assert!(e.contains("truncated") && e.contains("128 bytes"), "{e}");
        let e = decode_raw(&[0; 150], raw(8, 8, PixelFormat::Rgb24)).unwrap_err();
        assert!(e.contains("truncated") && e.contains("192"), "{e}");
        let e =
            decode_raw(&[0; 65], raw(8, 8, PixelFormat::Bayer(BayerPattern::Bggr))).unwrap_err();
        assert!(e.contains("too long"), "{e}");
        let e = decode_raw(&[0; 14], raw(7, 1, PixelFormat::Yuyv)).unwrap_err();
        assert!(e.contains("even width"), "{e}");
    }

    #[test]
    fn sizes_and_pixel_formats_parse_or_say_what_is_wrong() {
        assert_eq!(parse_size("780x580"), Ok((780, 580)));
        assert!(parse_size("780").is_err());
        assert!(parse_size("0x5").is_err());
        assert_eq!("UYVY".parse(), Ok(PixelFormat::Uyvy));
        assert_eq!(
            "bayer-gbrg".parse(),
            Ok(PixelFormat::Bayer(BayerPattern::Gbrg))
        );
        let e = "nv12".parse::<PixelFormat>().unwrap_err();
        assert!(e.contains("nv12") && e.contains("uyvy"), "{e}");
        assert_eq!(
            RawFormat::parse("780x580", "uyvy"),
            Ok(raw(780, 580, PixelFormat::Uyvy))
        );
        assert!(RawFormat::parse("781x580", "yuyv").is_err());
    }

    #[test]
    fn every_encoded_format_round_trips_and_bad_files_are_one_line() {
        let dir = std::env::temp_dir().join(format!("vision-image-file-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut frame = CameraFrame::new(0.0, 16, 8);
        for (i, p) in frame.rgb.iter_mut().enumerate() {
            *p = (i * 7 % 251) as u8;
        }
        for ext in ["png", "bmp", "ppm"] {
            let path = dir.join(format!("f.{ext}"));
            write_frame(&path, &frame).unwrap();
            assert_eq!(read_frame(&path, None).unwrap(), frame, "{ext}");
        }
        // JPEG is lossy: same size, near colours.
        let path = dir.join("f.jpg");
        write_frame(&path, &frame).unwrap();
        let back = read_frame(&path, None).unwrap();
        assert_eq!((back.width, back.height), (16, 8));
        // Corrupt: a JPEG cut in half, a PNG of random bytes.
        let bytes = std::fs::read(&path).unwrap();
        std::fs::write(&path, &bytes[..bytes.len() / 2]).unwrap();
        let cut = dir.join("cut.jpg");
        std::fs::write(&cut, &bytes[..20]).unwrap();
        let e = read_frame(&cut, None).unwrap_err().to_string();
        assert!(
            e.starts_with(&cut.display().to_string()) && e.contains("Jpeg"),
            "{e}"
        );
        let junk = dir.join("junk.png");
        std::fs::write(&junk, b"not an image at all").unwrap();
        let e = read_frame(&junk, None).unwrap_err().to_string();
        assert!(
            e.contains("junk.png") && e.contains("Png") && !e.contains('\n'),
            "{e}"
        );
        let e = read_frame(&dir.join("f.tiff"), None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("unknown image extension .tiff"), "{e}");
        let e = read_frame(&dir.join("missing.png"), None)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("missing.png") && e.contains("cannot read"),
            "{e}"
        );
        let e = read_frame(&junk, Some(raw(4, 4, PixelFormat::Uyvy)))
            .unwrap_err()
            .to_string();
        assert!(e.contains("junk.png") && e.contains("truncated"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
