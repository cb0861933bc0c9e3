//! The viewer soak (docs/robustness.md): a viewer publishing 60 frames a second while
//! clients connect and drop for minutes: some read a few frames and vanish without a
//! close, some send controls and garbage, some stop mid-handshake, some connect and send
//! nothing. Memory is sampled every ten seconds; at the end the server's counters.
//!
//! `cargo run --release -p robosoccer-viewer --example soak_viewer -- [SECONDS]`
use field::{FieldProfile, TeamColor};
use std::io::Write;
use std::net::{SocketAddr, TcpStream};
use std::time::{Duration, Instant};
use tungstenite::Message;
use viewer::{Frame, RobotView, Scene, Viewer};

fn rss_kb() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmRSS:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|v| v.parse().ok())
        })
        .unwrap_or(0)
}

fn frame(t: f64) -> Frame {
    Frame {
        t,
        speed: 1.0,
        robots: (0..10)
            .map(|i| RobotView {
                team: if i < 5 {
                    TeamColor::Blue
                } else {
                    TeamColor::Yellow
                },
                id: (i % 5) as u8,
                x: 100.0 * i as f64 + t,
                y: -50.0 * i as f64,
                heading: Some(t),
                length: 120.0,
                width: 120.0,
                thought: None,
                driven: false,
                wheels: None,
                sideways: None,
            })
            .collect(),
        ball: Some([t, 20.0]),
        ..Frame::default()
    }
}

/// One client's visit, of kind `kind`; errors just end the visit.
fn visit(addr: SocketAddr, kind: u64) {
    let Ok(stream) = TcpStream::connect(addr) else {
        return;
    };
    let _ = stream.set_read_timeout(Some(Duration::from_secs(2)));
    match kind % 4 {
        0 | 1 => {
            let Ok((mut socket, _)) = tungstenite::client(format!("ws://{addr}/ws"), stream) else {
                return;
            };
            for i in 0..(3 + kind % 7) {
                if socket.read().is_err() {
                    return;
                }
                if kind % 4 == 1 {
                    let text = if i % 2 == 0 {
                        r#"{"type":"speed","speed":2}"#
                    } else {
                        "\u{0}garbage{"
                    };
                    if socket.send(Message::Text(text.into())).is_err() {
                        return;
                    }
                }
            }
            // Gone without a close frame.
        }
        2 => {
            // Half a handshake, then gone.
            let mut stream = stream;
            let _ = stream.write_all(b"GET /ws HTTP/1.1\r\nHost: x\r\nUpgrade: websocket\r\n");
        }
        _ => {
            // Connected, silent, gone.
            std::thread::sleep(Duration::from_millis(50));
        }
    }
}

fn main() -> std::process::ExitCode {
    let seconds: u64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(300);
    let profile = FieldProfile::Robocup97.profile();
    let scene = Scene {
        title: "soak".into(),
        field: profile.field,
        ball_radius: profile.ball.radius(),
        teams: ["cmunited".into(), "chaser".into()],
        duration: seconds as f64,
        source: "live".into(),
        timeline: None,
        driven: None,
        camera_extent: None,
    };
    let viewer = match Viewer::start(SocketAddr::from(([127, 0, 0, 1], 0)), &scene) {
        Ok(v) => v,
        Err(e) => {
            eprintln!("error: {e}");
            return std::process::ExitCode::from(2);
        }
    };
    let addr = viewer.addr();
    let start = Instant::now();
    let stop = start + Duration::from_secs(seconds);
    let mut visits = 0u64;
    let mut samples = Vec::new();
    let mut next_sample = start;
    let mut frames = 0u64;
    std::thread::scope(|s| {
        // Four clients at a time, each visit a new connection.
        let workers: Vec<_> = (0..4u64)
            .map(|w| {
                s.spawn(move || {
                    let mut n = 0u64;
                    while Instant::now() < stop {
                        visit(addr, w + 4 * n);
                        n += 1;
                    }
                    n
                })
            })
            .collect();
        while Instant::now() < stop {
            viewer.publish(&frame(frames as f64 / 60.0));
            frames += 1;
            if Instant::now() >= next_sample {
                samples.push(rss_kb());
                next_sample += Duration::from_secs(10);
            }
            std::thread::sleep(Duration::from_millis(16));
        }
        visits = workers.into_iter().map(|w| w.join().unwrap_or(0)).sum();
    });
    let stats = viewer.stats();
    println!(
        "{seconds} s: {frames} frames published, {visits} client visits, server: {} connections, {} clients left, {} frames sent, {} controls, {} bad messages",
        stats.connections, stats.clients, stats.frames_sent, stats.controls, stats.bad_messages
    );
    println!("rss kB every 10 s: {samples:?}");
    std::process::ExitCode::SUCCESS
}
