//! SSL log files (`*.log`, `*.log.gz`), as ssl-go-tools and the official competition
//! logs write them: a 16-byte header (`SSL_LOG_FILE`, version 1), then records of a
//! 16-byte header (timestamp ns, message type, payload size; all big-endian) and the
//! payload, one protobuf message as it arrived over UDP; optionally an index record
//! (type 6) and the `INDEXED` trailer.
//!
//! Reading never trusts a claimed size: sizes beyond [`MAX_RECORD`] or negative are
//! corrupt, payloads are read as far as the file goes, and a file cut short (a crash
//! mid-write) reads up to its last whole record.

use std::io::{self, Read, Write};

pub const MAGIC: &[u8; 12] = b"SSL_LOG_FILE";
pub const VERSION: i32 = 1;
/// The largest payload a record may claim (a UDP datagram is at most 64 KiB; generous).
pub const MAX_RECORD: i32 = 16 << 20;
const INDEX_MARKER: &[u8; 7] = b"INDEXED";

/// Message types of the records.
pub mod types {
    pub const BLANK: i32 = 0;
    pub const UNKNOWN: i32 = 1;
    pub const VISION_2010: i32 = 2;
    pub const REFBOX_2013: i32 = 3;
    pub const VISION_2014: i32 = 4;
    pub const VISION_TRACKER_2020: i32 = 5;
    pub const INDEX_2021: i32 = 6;
}

/// The name of a message type, as the SSL tools print it.
pub fn type_name(kind: i32) -> &'static str {
    match kind {
        types::BLANK => "MESSAGE_BLANK",
        types::UNKNOWN => "MESSAGE_UNKNOWN",
        types::VISION_2010 => "MESSAGE_SSL_VISION_2010",
        types::REFBOX_2013 => "MESSAGE_SSL_REFBOX_2013",
        types::VISION_2014 => "MESSAGE_SSL_VISION_2014",
        types::VISION_TRACKER_2020 => "MESSAGE_SSL_VISION_TRACKER_2020",
        types::INDEX_2021 => "MESSAGE_INDEX_2021",
        _ => "MESSAGE_OTHER",
    }
}

/// One record of a log.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Record {
    /// Where the record's header starts in the (uncompressed) file.
    pub offset: u64,
    pub timestamp_ns: i64,
    pub kind: i32,
    pub payload: Vec<u8>,
}

#[derive(Debug, thiserror::Error)]
pub enum LogError {
    #[error("not an SSL log file (no SSL_LOG_FILE header)")]
    NotALog,
    #[error("SSL log format version {0}, only version 1 is known")]
    Version(i32),
    #[error("record at byte {offset} claims {size} bytes")]
    BadSize { offset: u64, size: i32 },
    #[error(transparent)]
    Io(#[from] io::Error),
}

/// Reads records one after the other.
pub struct LogReader<R: Read> {
    reader: R,
    offset: u64,
    done: bool,
    /// True when the file ended inside a record (cut short).
    pub truncated: bool,
}

impl<R: Read> LogReader<R> {
    /// Reads and checks the header.
    pub fn new(mut reader: R) -> Result<LogReader<R>, LogError> {
        let mut header = [0u8; 16];
        let got = read_full(&mut reader, &mut header)?;
        let mut expected = MAGIC.to_vec();
        expected.extend_from_slice(&VERSION.to_be_bytes());
        if got > 0 && got < 16 && header[..got] == expected[..got] {
            // A writer killed inside its header: a log of no records, cut short.
            return Ok(LogReader {
                reader,
                offset: got as u64,
                done: true,
                truncated: true,
            });
        }
        if got < 16 || &header[..12] != MAGIC {
            return Err(LogError::NotALog);
        }
        let version = i32::from_be_bytes([header[12], header[13], header[14], header[15]]);
        if version != VERSION {
            return Err(LogError::Version(version));
        }
        Ok(LogReader {
            reader,
            offset: 16,
            done: false,
            truncated: false,
        })
    }

    /// The next record, `None` at the end (or after a record cut short).
    pub fn next_record(&mut self) -> Result<Option<Record>, LogError> {
        if self.done {
            return Ok(None);
        }
        let mut header = [0u8; 16];
        let got = read_full(&mut self.reader, &mut header)?;
        if got < 16 {
            self.done = true;
            self.truncated = got > 0;
            return Ok(None);
        }
        let timestamp_ns = i64::from_be_bytes(header[0..8].try_into().unwrap_or([0; 8]));
        let kind = i32::from_be_bytes([header[8], header[9], header[10], header[11]]);
        let size = i32::from_be_bytes([header[12], header[13], header[14], header[15]]);
        if !(0..=MAX_RECORD).contains(&size) {
            self.done = true;
            return Err(LogError::BadSize {
                offset: self.offset,
                size,
            });
        }
        // Read what is there, growing the buffer as the bytes come, never the claim.
        let mut payload = Vec::new();
        (&mut self.reader)
            .take(size as u64)
            .read_to_end(&mut payload)?;
        if payload.len() < size as usize {
            self.done = true;
            self.truncated = true;
            return Ok(None);
        }
        let record = Record {
            offset: self.offset,
            timestamp_ns,
            kind,
            payload,
        };
        self.offset += 16 + size as u64;
        Ok(Some(record))
    }
}

impl<R: Read> Iterator for LogReader<R> {
    type Item = Result<Record, LogError>;

    fn next(&mut self) -> Option<Self::Item> {
        self.next_record().transpose()
    }
}

fn read_full(reader: &mut impl Read, buf: &mut [u8]) -> io::Result<usize> {
    let mut got = 0;
    while got < buf.len() {
        match reader.read(&mut buf[got..]) {
            Ok(0) => break,
            Ok(n) => got += n,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(got)
}

/// Seconds from the log timestamp `from_ns` to `to_ns`: the difference of two hostile
/// timestamps does not fit an `i64`.
pub fn seconds_between(from_ns: i64, to_ns: i64) -> f64 {
    (i128::from(to_ns) - i128::from(from_ns)) as f64 / 1e9
}

/// Opens a log file, plain or gzip (told by its first two bytes, whatever its name).
pub fn open(path: &std::path::Path) -> Result<LogReader<Box<dyn Read>>, LogError> {
    from_reader(io::BufReader::new(std::fs::File::open(path)?))
}

/// A log read from `reader`, plain or gzip (told by its first two bytes).
pub fn from_reader<'a, R: io::BufRead + 'a>(
    mut reader: R,
) -> Result<LogReader<Box<dyn Read + 'a>>, LogError> {
    let gzip = reader.fill_buf()?.starts_with(&[0x1f, 0x8b]);
    let reader: Box<dyn Read + 'a> = if gzip {
        Box::new(flate2::read::GzDecoder::new(reader))
    } else {
        Box::new(reader)
    };
    LogReader::new(reader)
}

/// The record offsets of an indexed log held in `bytes`, `None` when the file has no
/// (valid) index.
pub fn read_index(bytes: &[u8]) -> Option<Vec<u64>> {
    let n = bytes.len();
    if n < 16 + 16 + 15 || &bytes[n - 7..] != INDEX_MARKER {
        return None;
    }
    let back = i64::from_be_bytes(bytes[n - 15..n - 7].try_into().ok()?);
    let back = usize::try_from(back).ok()?;
    if back < 16 + 15 || back > n - 16 {
        return None;
    }
    let start = n - back + 16;
    let end = n - 15;
    if start > end || !(end - start).is_multiple_of(8) {
        return None;
    }
    bytes[start..end]
        .chunks(8)
        .map(|c| u64::try_from(i64::from_be_bytes(c.try_into().ok()?)).ok())
        .collect()
}

/// Writes a log: the header first, then records.
pub struct LogWriter<W: Write> {
    writer: W,
    offsets: Vec<u64>,
    offset: u64,
}

impl<W: Write> LogWriter<W> {
    pub fn new(mut writer: W) -> io::Result<LogWriter<W>> {
        let mut header = MAGIC.to_vec();
        header.extend_from_slice(&VERSION.to_be_bytes());
        writer.write_all(&header)?;
        writer.flush()?;
        Ok(LogWriter {
            writer,
            offsets: Vec::new(),
            offset: 16,
        })
    }

    /// Appends one record. Payloads above [`MAX_RECORD`] are refused.
    pub fn record(&mut self, timestamp_ns: i64, kind: i32, payload: &[u8]) -> io::Result<()> {
        let size = i32::try_from(payload.len())
            .ok()
            .filter(|s| *s <= MAX_RECORD)
            .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "record too large"))?;
        // One write of the whole record: a writer killed between records leaves a file
        // that ends on a record boundary (over an unbuffered file or a flushed one).
        let mut record = Vec::with_capacity(16 + payload.len());
        record.extend_from_slice(&timestamp_ns.to_be_bytes());
        record.extend_from_slice(&kind.to_be_bytes());
        record.extend_from_slice(&size.to_be_bytes());
        record.extend_from_slice(payload);
        self.writer.write_all(&record)?;
        self.offsets.push(self.offset);
        self.offset += 16 + payload.len() as u64;
        Ok(())
    }

    /// Appends the ssl-go-tools index of the records written, and the trailer.
    pub fn finish_indexed(mut self) -> io::Result<W> {
        let total = 16 + 8 * self.offsets.len() as i64 + 15;
        let mut payload = Vec::with_capacity(total as usize);
        for o in &self.offsets {
            payload.extend_from_slice(&(*o as i64).to_be_bytes());
        }
        payload.extend_from_slice(&total.to_be_bytes());
        payload.extend_from_slice(INDEX_MARKER);
        self.writer.write_all(&0i64.to_be_bytes())?;
        self.writer.write_all(&types::INDEX_2021.to_be_bytes())?;
        self.writer
            .write_all(&(payload.len() as i32).to_be_bytes())?;
        self.writer.write_all(&payload)?;
        self.writer.flush()?;
        Ok(self.writer)
    }

    /// Hands what was written to the file (call after each record for a log that a
    /// killed process leaves readable up to its last record).
    pub fn flush(&mut self) -> io::Result<()> {
        self.writer.flush()
    }

    pub fn finish(mut self) -> io::Result<W> {
        self.writer.flush()?;
        Ok(self.writer)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn two_records() -> Vec<u8> {
        let mut w = LogWriter::new(Vec::new()).unwrap();
        w.record(5, types::VISION_2014, b"abc").unwrap();
        w.record(7, types::REFBOX_2013, b"").unwrap();
        w.finish_indexed().unwrap()
    }

    #[test]
    fn written_logs_read_back_with_their_index() {
        let bytes = two_records();
        let records: Vec<Record> = LogReader::new(&bytes[..])
            .unwrap()
            .map(|r| r.unwrap())
            .collect();
        assert_eq!(records.len(), 3);
        assert_eq!(records[0].payload, b"abc");
        assert_eq!(
            (records[1].offset, records[1].kind),
            (35, types::REFBOX_2013)
        );
        assert_eq!(records[2].kind, types::INDEX_2021);
        assert_eq!(read_index(&bytes), Some(vec![16, 35]));
    }

    #[test]
    fn a_log_cut_short_reads_up_to_its_last_whole_record() {
        let bytes = two_records();
        for cut in 17..bytes.len() {
            let mut reader = LogReader::new(&bytes[..cut]).unwrap();
            let mut n = 0;
            while let Ok(Some(_)) = reader.next_record() {
                n += 1;
            }
            assert!(n <= 3);
            if cut < 35 {
                assert_eq!(n, 0, "cut at {cut}");
            }
        }
    }

    #[test]
    fn a_log_cut_inside_its_header_is_an_empty_log() {
        let bytes = two_records();
        for cut in 1..16 {
            let mut reader = LogReader::new(&bytes[..cut]).unwrap();
            assert!(reader.next_record().unwrap().is_none());
            assert!(reader.truncated);
        }
        assert!(matches!(
            LogReader::new(&b"SSL_"[..0]),
            Err(LogError::NotALog)
        ));
        assert!(matches!(
            LogReader::new(&b"SSX"[..]),
            Err(LogError::NotALog)
        ));
    }

    #[test]
    fn corrupt_headers_and_sizes_are_errors_not_allocations() {
        assert!(matches!(
            LogReader::new(&b"SSL_LOG_FILX\0\0\0\x01"[..]),
            Err(LogError::NotALog)
        ));
        assert!(matches!(
            LogReader::new(&b"SSL_LOG_FILE\0\0\0\x02"[..]),
            Err(LogError::Version(2))
        ));
        let mut bytes = two_records();
        // The first record claims 2 GiB.
        bytes[28..32].copy_from_slice(&i32::MAX.to_be_bytes());
        let mut reader = LogReader::new(&bytes[..]).unwrap();
        assert!(matches!(
            reader.next_record(),
            Err(LogError::BadSize { .. })
        ));
        bytes[28..32].copy_from_slice(&(-5i32).to_be_bytes());
        let mut reader = LogReader::new(&bytes[..]).unwrap();
        assert!(matches!(
            reader.next_record(),
            Err(LogError::BadSize { size: -5, .. })
        ));
    }

    proptest! {
        #[test]
        fn random_bytes_after_a_header_never_panic(tail in proptest::collection::vec(any::<u8>(), 0..400)) {
            let mut bytes = b"SSL_LOG_FILE\0\0\0\x01".to_vec();
            bytes.extend_from_slice(&tail);
            if let Ok(reader) = LogReader::new(&bytes[..]) {
                for r in reader.take(100) {
                    let _ = r;
                }
            }
            let _ = read_index(&bytes);
        }
    }
}
