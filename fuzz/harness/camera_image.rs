//! Camera images as `vision detect` reads them: encoded files (JPEG, PNG, BMP, PNM) and
//! raw frames as cameras deliver them (YUV 4:2:2, RGB, BGR, Bayer). The first byte picks
//! the format; for raw frames the next two give the width and height.
use vision::image_file::{self, BayerPattern, PixelFormat, RawFormat};

/// One input, as the fuzzer and the corpus test feed it: panics only where a decoder
/// breaks (a panic inside it, or a property asserted here).
pub fn run(data: &[u8]) {
    let Some((&selector, rest)) = data.split_first() else {
        return;
    };
    let encoded = [
        image::ImageFormat::Png,
        image::ImageFormat::Jpeg,
        image::ImageFormat::Bmp,
        image::ImageFormat::Pnm,
    ];
    if let Some(&format) = encoded.get(usize::from(selector)) {
        if let Ok(frame) = image_file::decode_encoded(rest, format) {
            assert_eq!(
                frame.rgb.len(),
                frame.width as usize * frame.height as usize * 3
            );
        }
        return;
    }
    let [w, h, pixels @ ..] = rest else {
        return;
    };
    let pixel_format = match selector % 8 {
        0 => PixelFormat::Uyvy,
        1 => PixelFormat::Yuyv,
        2 => PixelFormat::Rgb24,
        3 => PixelFormat::Bgr24,
        4 => PixelFormat::Bayer(BayerPattern::Rggb),
        5 => PixelFormat::Bayer(BayerPattern::Bggr),
        6 => PixelFormat::Bayer(BayerPattern::Grbg),
        _ => PixelFormat::Bayer(BayerPattern::Gbrg),
    };
    let format = RawFormat {
        width: u32::from(*w),
        height: u32::from(*h),
        pixel_format,
    };
    match image_file::decode_raw(pixels, format) {
        Ok(frame) => {
            // Only a frame of exactly the stated size is read, into a frame of that size.
            assert_eq!(
                pixel_format.frame_bytes(format.width, format.height),
                Some(pixels.len())
            );
            assert_eq!((frame.width, frame.height), (format.width, format.height));
            assert_eq!(
                frame.rgb.len(),
                frame.width as usize * frame.height as usize * 3
            );
        }
        Err(reason) => assert!(!reason.is_empty()),
    }
    // The command line's size and pixel-format flags, from the same bytes as text.
    if let Ok(text) = std::str::from_utf8(pixels) {
        let (size, name) = text.split_once(' ').unwrap_or((text, "uyvy"));
        if let Ok(raw) = RawFormat::parse(size, name) {
            assert!(raw.width > 0 && raw.height > 0);
            assert!(raw
                .pixel_format
                .frame_bytes(raw.width, raw.height)
                .is_some());
        }
    }
}
