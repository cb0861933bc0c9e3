//! The viewer's server over real loopback sockets: what clients get, and that no client
//! (gone mid-frame, twenty at once, talking garbage) harms the others.

use field::{FieldProfile, TeamColor};
use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::time::{Duration, Instant};
use tungstenite::{Message, WebSocket};
use viewer::{Control, Frame, RobotView, Scene, Viewer};

fn scene() -> Scene {
    let profile = FieldProfile::Robocup97.profile();
    Scene {
        title: "test".into(),
        field: profile.field,
        ball_radius: profile.ball.radius(),
        teams: ["cmunited".into(), "chaser".into()],
        duration: 10.0,
        source: "live".into(),
        timeline: None,
        driven: None,
        camera_extent: None,
    }
}

fn frame(t: f64) -> Frame {
    Frame {
        t,
        score: [1, 0],
        speed: 1.0,
        robots: (0..10)
            .map(|i| RobotView {
                team: if i < 5 {
                    TeamColor::Blue
                } else {
                    TeamColor::Yellow
                },
                id: (i % 5) as u8,
                x: 100.0 * i as f64,
                y: -50.0 * i as f64,
                heading: Some(0.5),
                length: 120.0,
                width: 120.0,
                thought: None,
                driven: false,
                wheels: None,
                sideways: None,
            })
            .collect(),
        ball: Some([10.0, 20.0]),
        ..Frame::default()
    }
}

fn start() -> Viewer {
    Viewer::start(SocketAddr::from(([127, 0, 0, 1], 0)), &scene()).unwrap_or_else(|e| panic!("{e}"))
}

fn client(addr: SocketAddr) -> WebSocket<TcpStream> {
    let stream = TcpStream::connect(addr).unwrap_or_else(|e| panic!("{e}"));
    stream
        .set_read_timeout(Some(Duration::from_secs(5)))
        .unwrap_or_else(|e| panic!("{e}"));
    let (socket, _) = tungstenite::client(format!("ws://{addr}/ws"), stream)
        .unwrap_or_else(|e| panic!("handshake: {e}"));
    socket
}

/// The next message's JSON.
fn next(socket: &mut WebSocket<TcpStream>) -> serde_json::Value {
    loop {
        match socket.read() {
            Ok(Message::Text(text)) => {
                return serde_json::from_str(text.as_str()).unwrap_or_else(|e| panic!("{e}"))
            }
            Ok(_) => continue,
            Err(e) => panic!("read: {e}"),
        }
    }
}

/// Reads until a frame at time `t` arrives.
fn wait_frame(socket: &mut WebSocket<TcpStream>, t: f64) {
    let deadline = Instant::now() + Duration::from_secs(5);
    while Instant::now() < deadline {
        let m = next(socket);
        if m["type"] == "frame" && m["t"].as_f64() == Some(t) {
            return;
        }
    }
    panic!("no frame at {t}");
}

fn wait_until(what: &str, mut ok: impl FnMut() -> bool) {
    let deadline = Instant::now() + Duration::from_secs(5);
    while !ok() {
        assert!(Instant::now() < deadline, "timed out waiting for {what}");
        std::thread::sleep(Duration::from_millis(10));
    }
}

#[test]
fn a_client_gets_the_scene_then_the_newest_frame_and_its_controls_reach_the_match() {
    let viewer = start();
    viewer.publish(&frame(1.0));
    let mut socket = client(viewer.addr());
    let scene = next(&mut socket);
    assert_eq!(scene["type"], "scene");
    assert_eq!(scene["teams"][0], "cmunited");
    let first = next(&mut socket);
    assert_eq!(first["type"], "frame");
    assert_eq!(first["t"], 1.0);
    assert_eq!(first["robots"].as_array().map(Vec::len), Some(10));
    viewer.publish(&frame(2.0));
    wait_frame(&mut socket, 2.0);
    for text in [
        r#"{"type":"pause"}"#,
        r#"{"type":"speed","speed":4}"#,
        r#"{"type":"drive","forward":1,"turn":-0.5}"#,
    ] {
        socket
            .send(Message::Text(text.into()))
            .unwrap_or_else(|e| panic!("{e}"));
    }
    let mut got = Vec::new();
    wait_until("three controls", || {
        got.extend(viewer.take_controls());
        got.len() >= 3
    });
    assert_eq!(
        got,
        [
            Control::Pause,
            Control::Speed { speed: 4.0 },
            Control::Drive {
                forward: 1.0,
                turn: -0.5
            }
        ]
    );
    // The page and its scripts come from the binary.
    let page = http_get(viewer.addr(), "/");
    assert!(page.starts_with("HTTP/1.1 200"), "{page}");
    assert!(page.contains("<canvas id=\"field\""));
    assert!(http_get(viewer.addr(), "/viewer.js").contains("robosoccerViewer"));
    assert!(http_get(viewer.addr(), "/frame.json").contains("\"t\":2.0"));
    assert!(http_get(viewer.addr(), "/camera.png").starts_with("HTTP/1.1 404"));
}

fn http_get(addr: SocketAddr, path: &str) -> String {
    let mut stream = TcpStream::connect(addr).unwrap_or_else(|e| panic!("{e}"));
    stream
        .set_read_timeout(Some(Duration::from_secs(5)))
        .unwrap_or_else(|e| panic!("{e}"));
    let request = format!("GET {path} HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n\r\n");
    stream
        .write_all(request.as_bytes())
        .unwrap_or_else(|e| panic!("{e}"));
    let mut out = String::new();
    let _ = stream.read_to_string(&mut out);
    out
}

#[test]
fn garbage_from_a_client_is_counted_and_ignored_and_the_connection_lives_on() {
    let viewer = start();
    viewer.publish(&frame(1.0));
    let mut socket = client(viewer.addr());
    next(&mut socket);
    next(&mut socket);
    let garbage = [
        Message::Text("not json".into()),
        Message::Text("{\"type\":\"speed\",\"speed\":1e308}".into()),
        Message::Text("{\"type\":\"seek\"}".into()),
        Message::Text("[1,2,3]".into()),
        Message::Binary(vec![0xff, 0x00, 0x13, 0x37].into()),
    ];
    for m in garbage {
        socket.send(m).unwrap_or_else(|e| panic!("{e}"));
    }
    wait_until("five bad messages", || viewer.stats().bad_messages == 5);
    assert!(viewer.take_controls().is_empty());
    // Still served: the next frame arrives on the same connection.
    viewer.publish(&frame(3.0));
    wait_frame(&mut socket, 3.0);
    // A message over the size limit ends only that connection.
    let _ = socket.send(Message::Text("x".repeat(100_000).into()));
    let mut other = client(viewer.addr());
    assert_eq!(next(&mut other)["type"], "scene");
}

#[test]
fn a_client_gone_mid_frame_or_mid_handshake_harms_nobody() {
    let viewer = start();
    let mut watcher = client(viewer.addr());
    next(&mut watcher);
    // A websocket frame header claiming 1000 bytes, then 10 of them, then gone.
    for _ in 0..5 {
        let mut raw = TcpStream::connect(viewer.addr()).unwrap_or_else(|e| panic!("{e}"));
        let handshake = format!(
            "GET /ws HTTP/1.1\r\nHost: {}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n\
             Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n",
            viewer.addr()
        );
        raw.write_all(handshake.as_bytes())
            .unwrap_or_else(|e| panic!("{e}"));
        let mut reply = [0u8; 512];
        let _ = raw.read(&mut reply);
        // Masked text frame, 16-bit length 1000.
        let mut partial = vec![0x81, 0xfe, 0x03, 0xe8, 1, 2, 3, 4];
        partial.extend_from_slice(b"{\"type\":\"p");
        raw.write_all(&partial).unwrap_or_else(|e| panic!("{e}"));
        drop(raw);
    }
    // Half a handshake, then gone.
    let mut half = TcpStream::connect(viewer.addr()).unwrap_or_else(|e| panic!("{e}"));
    half.write_all(b"GET /ws HTTP/1.1\r\nHost: x\r\nUpg")
        .unwrap_or_else(|e| panic!("{e}"));
    drop(half);
    // A client that goes while a large frame is on its way to it.
    let mut big = frame(4.0);
    big.robots = big.robots.into_iter().cycle().take(5000).collect();
    let leaving = client(viewer.addr());
    viewer.publish(&big);
    drop(leaving);
    for i in 0..20 {
        viewer.publish(&frame(5.0 + i as f64));
    }
    wait_frame(&mut watcher, 24.0);
    wait_until("the dead clients to be counted out", || {
        viewer.stats().clients == 1
    });
    assert!(viewer.stats().connections >= 7);
}

#[test]
fn twenty_clients_at_once_all_get_every_frame_they_wait_for() {
    let viewer = start();
    let addr = viewer.addr();
    let mut sockets: Vec<_> = (0..20).map(|_| client(addr)).collect();
    for s in &mut sockets {
        assert_eq!(next(s)["type"], "scene");
    }
    wait_until("twenty clients", || viewer.stats().clients == 20);
    let readers: Vec<_> = sockets
        .into_iter()
        .map(|mut s| {
            std::thread::spawn(move || {
                wait_frame(&mut s, 50.0);
                s
            })
        })
        .collect();
    for i in 1..=50 {
        viewer.publish(&frame(i as f64));
        std::thread::sleep(Duration::from_millis(2));
    }
    let done: Vec<_> = readers
        .into_iter()
        .map(|r| r.join().unwrap_or_else(|_| panic!("a client failed")))
        .collect();
    assert_eq!(done.len(), 20);
    assert!(viewer.stats().frames_sent >= 20, "{:?}", viewer.stats());
}
