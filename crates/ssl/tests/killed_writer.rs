//! A log writer killed mid-write (SIGKILL, at random moments) leaves a file that reads up
//! to its last whole record. The writer is this test binary run again as a child process
//! (`ROBOSOCCER_KILL_WRITER=path`), writing records through a buffered file and flushing
//! after each, as `match --log` does.
use ssl::log::{types, LogReader, LogWriter};
use std::io::BufWriter;
use std::process::{Command, Stdio};
use std::time::Duration;

const CHILD: &str = "ROBOSOCCER_KILL_WRITER";

/// The record `i`: its payload says its number and has a length that varies.
fn payload(i: u32) -> Vec<u8> {
    let mut p = i.to_le_bytes().to_vec();
    p.resize(4 + (i as usize * 37) % 900, (i % 251) as u8);
    p
}

/// The child: writes records until killed.
#[test]
fn writer_child() {
    let Ok(path) = std::env::var(CHILD) else {
        return; // Not the child: nothing to do.
    };
    let Ok(file) = std::fs::File::create(&path) else {
        return;
    };
    let Ok(mut log) = LogWriter::new(BufWriter::new(file)) else {
        return;
    };
    for i in 0.. {
        if log
            .record(i as i64, types::VISION_2014, &payload(i))
            .is_err()
            || log.flush().is_err()
        {
            return;
        }
    }
}

#[test]
fn a_killed_writer_leaves_a_log_readable_to_its_last_record() {
    if std::env::var(CHILD).is_ok() {
        return;
    }
    let Ok(exe) = std::env::current_exe() else {
        panic!("no test binary path");
    };
    let dir = std::env::temp_dir().join(format!("ssl-killed-writer-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // Kill moments spread over the first 200 ms (a fixed sequence: the test is repeatable
    // in what it asks, the kill lands wherever the writer happens to be).
    let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut records_seen = 0;
    for round in 0..8 {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        let path = dir.join(format!("round{round}.log"));
        let mut child = Command::new(&exe)
            .args(["--exact", "writer_child", "--nocapture", "--test-threads=1"])
            .env(CHILD, &path)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_millis(20 + x % 200));
        child.kill().unwrap(); // SIGKILL
        child.wait().unwrap();
        let Ok(bytes) = std::fs::read(&path) else {
            continue; // Killed before it created the file.
        };
        if bytes.is_empty() {
            continue; // Killed between creating the file and its first write.
        }
        let mut reader = LogReader::new(&bytes[..]).unwrap();
        let mut i = 0;
        while let Some(record) = reader.next_record().unwrap() {
            assert_eq!(record.payload, payload(i), "round {round} record {i}");
            i += 1;
        }
        records_seen += i;
    }
    std::fs::remove_dir_all(&dir).ok();
    assert!(
        records_seen > 0,
        "no writer got a record out before it was killed"
    );
}
