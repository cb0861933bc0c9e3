//! `robosoccer log`: SSL log files as a user reads them.

use serde_json::Value;
use std::path::PathBuf;
use std::process::{Command, Output};

fn vectors(name: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../ssl/tests/vectors")
        .join(name)
        .to_str()
        .unwrap()
        .to_string()
}

fn robosoccer(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_robosoccer"))
        .args(args)
        .output()
        .expect("the robosoccer binary runs")
}

#[test]
fn log_info_and_dump_read_the_sample_logs() {
    let out = robosoccer(&["log", "info", "--json", &vectors("sample_indexed.log")]);
    assert!(out.status.success());
    let info: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(info["records"], 6);
    assert_eq!(info["types"]["MESSAGE_SSL_VISION_2014"], 3);
    assert_eq!(info["indexed_records"], 5);
    assert_eq!(info["truncated"], false);
    let out = robosoccer(&["log", "dump", "--json", &vectors("sample.log")]);
    assert!(out.status.success());
    let lines: Vec<Value> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 5);
    assert_eq!(lines[2]["type_name"], "MESSAGE_SSL_REFBOX_2013");
    assert_eq!(lines[2]["message"]["command"], "FORCE_START");
    assert_eq!(lines[1]["message"]["detection"]["frame_number"], 1001);
}

#[test]
fn corrupt_logs_are_reported_without_a_panic() {
    let dir = std::env::temp_dir().join(format!("robosoccer-logs-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let sample = std::fs::read(vectors("sample.log")).unwrap();
    // Cut short: the whole records before the cut are read.
    let cut = dir.join("cut.log");
    std::fs::write(&cut, &sample[..1000]).unwrap();
    let out = robosoccer(&["log", "info", "--json", cut.to_str().unwrap()]);
    assert!(out.status.success());
    let info: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        (info["records"].as_u64(), info["truncated"].as_bool()),
        (Some(2), Some(true))
    );
    // A record claiming a huge size: reported with its offset, exit 1.
    let mut huge = sample.clone();
    huge[670 + 12..670 + 16].copy_from_slice(&i32::MAX.to_be_bytes());
    let path = dir.join("huge.log");
    std::fs::write(&path, &huge).unwrap();
    let out = robosoccer(&["log", "dump", path.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("byte 670") && !stderr.contains("panicked"),
        "{stderr}"
    );
    assert_eq!(String::from_utf8_lossy(&out.stdout).lines().count(), 1);
    // Not a log at all.
    let out = robosoccer(&["log", "info", env!("CARGO_MANIFEST_DIR")]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(String::from_utf8_lossy(&out.stderr).lines().count(), 1);
}

#[test]
fn a_match_written_as_an_ssl_log_reads_back_and_tracks() {
    let dir = std::env::temp_dir().join(format!("robosoccer-matchlog-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("match.log");
    let path = path.to_str().unwrap();
    let args = [
        "match",
        "--home",
        "cmunited",
        "--away",
        "chaser",
        "--duration",
        "10",
        "--log",
        path,
    ];
    assert!(robosoccer(&args).status.success());
    let first = std::fs::read(path).unwrap();
    // The same seed writes the same file.
    assert!(robosoccer(&args).status.success());
    assert_eq!(std::fs::read(path).unwrap(), first);
    let out = robosoccer(&["log", "info", "--json", path]);
    let info: Value = serde_json::from_slice(&out.stdout).unwrap();
    // 300 camera frames, a referee message every third.
    assert_eq!(info["types"]["MESSAGE_SSL_VISION_2014"], 300);
    assert_eq!(info["types"]["MESSAGE_SSL_REFBOX_2013"], 100);
    let out = robosoccer(&["log", "dump", "--json", path]);
    let lines: Vec<Value> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(
        lines[0]["message"]["geometry"]["field"]["field_length"],
        2740
    );
    let referee = lines.iter().find(|l| l["type"] == 3).unwrap();
    assert_eq!(referee["message"]["blue"]["name"], "cmunited");
    // Tracked from the log: ten robots and the ball, every frame.
    let out = robosoccer(&["track", "--log", "--json", path]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let frames: Vec<Value> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(frames.len(), 300);
    let last = frames.last().unwrap();
    assert_eq!(last["robots"].as_array().unwrap().len(), 10);
    assert!(last["ball"].is_object());
}

#[test]
fn a_log_replays_at_its_pace_to_a_listener() {
    let dir = std::env::temp_dir().join(format!("robosoccer-replay-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("match.log");
    let path = path.to_str().unwrap();
    let made = robosoccer(&["match", "--duration", "4", "--log", path]);
    assert!(made.status.success());
    let vision = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
    let referee = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
    let (v, r) = (vision.local_addr().unwrap(), referee.local_addr().unwrap());
    let started = std::time::Instant::now();
    let replay = Command::new(env!("CARGO_BIN_EXE_robosoccer"))
        .args([
            "log",
            "replay",
            path,
            "--to",
            &v.to_string(),
            "--referee-to",
            &r.to_string(),
            "--speed",
            "4",
        ])
        .spawn()
        .unwrap();
    let count = |socket: std::net::UdpSocket| {
        socket
            .set_read_timeout(Some(std::time::Duration::from_millis(1500)))
            .unwrap();
        let mut buf = vec![0u8; 65_536];
        let mut n = 0;
        while socket.recv(&mut buf).is_ok() {
            n += 1;
        }
        n
    };
    let referee_thread = std::thread::spawn(move || count(referee));
    let vision_count = count(vision);
    let referee_count = referee_thread.join().unwrap();
    assert!(replay.wait_with_output().unwrap().status.success());
    // 4 s of match at four times its pace: about a second, every record delivered.
    assert_eq!((vision_count, referee_count), (120, 40));
    assert!(started.elapsed().as_secs_f64() >= 0.9);
}
