//! SSL log files (plain or gzip), their records and their index.
use std::io::Read;

/// One input, as the fuzzer and the corpus test feed it: panics only where a decoder
/// breaks (a panic inside it, or a property asserted here).
pub fn run(data: &[u8]) {
    let reader: Box<dyn Read + '_> = if data.starts_with(&[0x1f, 0x8b]) {
        Box::new(flate2::read::GzDecoder::new(data))
    } else {
        Box::new(data)
    };
    if let Ok(log) = ssl::log::LogReader::new(reader) {
        // A corrupt file ends the iteration with an error; bound the records read.
        for record in log.take(10_000) {
            if record.is_err() {
                break;
            }
        }
    }
    let _ = ssl::log::read_index(data);
}
