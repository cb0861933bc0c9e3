//! Camera images read from files (PNG, as `vision detect` reads them).

/// One input, as the fuzzer and the corpus test feed it: panics only where a decoder
/// breaks (a panic inside it, or a property asserted here).
pub fn run(data: &[u8]) {
    let mut reader = image::ImageReader::new(std::io::Cursor::new(data));
    reader.set_format(image::ImageFormat::Png);
    let mut limits = image::Limits::default();
    limits.max_alloc = Some(64 << 20);
    reader.limits(limits);
    if let Ok(image) = reader.decode() {
        let _ = image.to_rgb8();
    }
}
