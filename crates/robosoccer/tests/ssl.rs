//! The SSL loop over loopback: `robosoccer sim --serve` and two `robosoccer play`
//! processes (blue cmunited, yellow chaser), unicast.

use serde_json::Value;
use std::net::UdpSocket;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};

fn free_port() -> u16 {
    UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

/// A `robosoccer play` client printing its report as JSON, recording the game where
/// `record` says.
fn spawn_play(
    team: &str,
    name: &str,
    [vision, referee, commands]: [&str; 3],
    record: Option<&Path>,
) -> Child {
    let mut command = Command::new(env!("CARGO_BIN_EXE_robosoccer"));
    command.args([
        "play",
        "--team",
        team,
        "--team-name",
        name,
        "--vision",
        vision,
        "--referee",
        referee,
        "--commands",
        commands,
        "--json",
    ]);
    if let Some(path) = record {
        command.arg("--record").arg(path);
    }
    command
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap()
}

/// Plays `seconds` of `field` through `sim --serve` (six times real time) with a cmunited
/// and a chaser client (the cmunited one recording the game where `record` says),
/// retried on other ports when a port was taken; the server's and the clients' reports.
fn ssl_play(field: &str, seconds: u32, record: Option<&Path>) -> (Value, [Value; 2]) {
    // A free port found by binding and letting go can be taken by another test's
    // ephemeral socket before the simulator binds it: then the game is played again on
    // other ports.
    for attempt in 1..=3 {
        match ssl_play_once(field, seconds, record) {
            Ok(reports) => return reports,
            Err(reason) if attempt < 3 => eprintln!("attempt {attempt}: {reason}"),
            Err(reason) => panic!("{reason}"),
        }
    }
    unreachable!("the last attempt panics")
}

fn ssl_play_once(
    field: &str,
    seconds: u32,
    record: Option<&Path>,
) -> Result<(Value, [Value; 2]), String> {
    let bin = env!("CARGO_BIN_EXE_robosoccer");
    let [vb, vy, rb, ry, cb, cy] = [0; 6].map(|_| format!("127.0.0.1:{}", free_port()));
    // The clients listen first, then the simulator plays at six times real time.
    let mut blue = spawn_play("blue", "cmunited", [&vb, &rb, &cb], record);
    let mut yellow = spawn_play("yellow", "chaser", [&vy, &ry, &cy], None);
    std::thread::sleep(std::time::Duration::from_millis(300));
    let serve = Command::new(bin)
        .args([
            "sim",
            "--serve",
            "--field",
            field,
            "--duration",
            &seconds.to_string(),
            "--speed",
            "6",
            "--vision-to",
            &format!("{vb},{vy}"),
            "--referee-to",
            &format!("{rb},{ry}"),
            "--blue-control",
            &cb,
            "--yellow-control",
            &cy,
            "--simulator-control",
            &format!("127.0.0.1:{}", free_port()),
            "--grsim",
            &format!("127.0.0.1:{}", free_port()),
            "--json",
        ])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&serve.stderr);
    if !serve.status.success() && stderr.contains("Address already in use") {
        for client in [&mut blue, &mut yellow] {
            let _ = client.kill();
            let _ = client.wait();
        }
        return Err(stderr.to_string());
    }
    assert!(serve.status.success(), "{stderr}");
    let served: Value = serde_json::from_slice(&serve.stdout).unwrap();
    let report = |client: Child| {
        let out = client.wait_with_output().unwrap();
        assert!(out.status.success());
        serde_json::from_slice::<Value>(&out.stdout).unwrap()
    };
    Ok((served, [report(blue), report(yellow)]))
}

#[test]
fn two_ssl_clients_play_a_minute_through_our_ssl_simulator() {
    let (served, clients) = ssl_play("robocup97", 60, None);
    assert_eq!(served["frames"], 1800);
    assert_eq!(served["bad_datagrams"], 0);
    for i in 0..2 {
        // Both teams' commands arrived and moved their robots; the paper's robots have
        // no kicker.
        assert!(served["commands"][i].as_u64().unwrap() > 5000, "{served}");
        assert!(served["distance_m"][i].as_f64().unwrap() > 20.0, "{served}");
        assert_eq!(served["kicks"][i], 0, "{served}");
    }
    for report in clients {
        // 30 Hz of vision time; a loaded machine may lose a datagram or two on the way.
        assert!(
            report["vision_rate_hz"].as_f64().unwrap() >= 29.5,
            "{report}"
        );
        assert!(
            report["vision_packets"].as_u64().unwrap() > 1700,
            "{report}"
        );
        assert!(
            report["referee_packets"].as_u64().unwrap() > 500,
            "{report}"
        );
        assert_eq!(report["bad_packets"], 0);
        assert_eq!(report["field"], "robocup97");
    }
}

#[test]
fn ssl_clients_kick_in_our_ssl_simulator_on_the_ssl_field_and_a_game_is_recorded() {
    let dir = std::env::temp_dir().join(format!("ssl-record-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path: PathBuf = dir.join("game.jsonl");
    let (served, clients) = ssl_play("ssl-b", 30, Some(&path));
    for (i, report) in clients.iter().enumerate() {
        assert_eq!(report["field"], "ssl-b", "{report}");
        // Each team asked for kicks, and the simulator kicked the ball for some of them
        // (a kick asked for fires only with the ball at the kicker).
        assert!(report["kick_commands"].as_u64().unwrap() > 0, "{report}");
        assert!(served["kicks"][i].as_u64().unwrap() > 0, "{served}");
    }
    // The cmunited client's game reads back in the viewer, a frame for each written,
    // with its robots' modes and what the simulator's vision reported.
    let recorded = clients[0]["recorded_frames"].as_u64().unwrap();
    assert!(recorded > 400, "{}", clients[0]);
    let recording = viewer::load_recording(&path).unwrap();
    assert_eq!(recording.frames.len() as u64, recorded);
    assert_eq!(recording.scene.teams[0], "cmunited");
    assert!(recording.scene.title.contains("SSL simulator"));
    let last = recording.frames.last().unwrap();
    assert!(last.detections.is_some());
    let mode = |r: &viewer::RobotView| r.thought.as_ref().and_then(|t| t.mode.clone());
    assert!(
        last.robots.iter().any(|r| mode(r).is_some()),
        "{:?}",
        last.robots
    );
    // The SSL robots drive omnidirectionally: the log keeps the sideways part of what
    // was sent besides the wheel speeds.
    let sideways = recording
        .frames
        .iter()
        .flat_map(|f| f.robots.iter())
        .filter(|r| r.sideways.is_some_and(|s| s.abs() > 0.0))
        .count();
    assert!(sideways > 100, "{sideways} robot-frames drove sideways");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn garbage_on_the_control_ports_is_counted_and_answered_never_a_crash() {
    let bin = env!("CARGO_BIN_EXE_robosoccer");
    let (cb, cy) = (
        format!("127.0.0.1:{}", free_port()),
        format!("127.0.0.1:{}", free_port()),
    );
    let vision = format!("127.0.0.1:{}", free_port());
    let control = format!("127.0.0.1:{}", free_port());
    let grsim = format!("127.0.0.1:{}", free_port());
    let serve = Command::new(bin)
        .args([
            "sim",
            "--serve",
            "--duration",
            "3",
            "--vision-to",
            &vision,
            "--referee-to",
            &vision,
            "--blue-control",
            &cb,
            "--yellow-control",
            &cy,
            "--simulator-control",
            &control,
            "--grsim",
            &grsim,
            "--json",
        ])
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(500));
    let intruder = UdpSocket::bind("127.0.0.1:0").unwrap();
    // Truncated, garbage (invalid wire types) and oversized datagrams.
    let oversized = vec![0xffu8; 60_000];
    for datagram in [
        &b"\x0a\x05\x08"[..],
        &b"\xff\xff\xff\xff\xff"[..],
        &oversized[..],
    ] {
        intruder.send_to(datagram, &cb).unwrap();
        intruder.send_to(datagram, &cy).unwrap();
    }
    // A command for a robot that does not exist is answered with an error.
    let unknown = [0x0a, 0x02, 0x08, 0x63]; // robot_commands { id: 99 }
    intruder.send_to(&unknown, &cb).unwrap();
    intruder
        .set_read_timeout(Some(std::time::Duration::from_secs(2)))
        .unwrap();
    let mut buf = [0u8; 2048];
    let (n, _) = intruder
        .recv_from(&mut buf)
        .expect("a RobotControlResponse");
    assert!(n > 0 && String::from_utf8_lossy(&buf[..n]).contains("robot 99"));
    // The golden SimulatorCommand (teleport the ball and yellow robot 3) is answered, and
    // grSim's replacement packet (ball and yellow robot 3 again) is taken on its port.
    let vectors = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../ssl/tests/vectors");
    let command = std::fs::read(vectors.join("sim_simulator_command.bin")).unwrap();
    intruder.send_to(&command, &control).unwrap();
    let (n, _) = intruder.recv_from(&mut buf).expect("a SimulatorResponse");
    assert!(n < 200);
    let replacement = std::fs::read(vectors.join("grsim_replacement.bin")).unwrap();
    intruder.send_to(&replacement, &grsim).unwrap();
    intruder.send_to(b"\xff\xff", &control).unwrap();
    intruder.send_to(b"\xff\xff", &grsim).unwrap();
    let out = serve.wait_with_output().unwrap();
    assert!(out.status.success());
    let served: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(served["bad_datagrams"].as_u64().unwrap() >= 8, "{served}");
    assert_eq!(served["teleports"], 4, "{served}");
    assert_eq!(served["frames"], 90);
}

/// Multicast, as on a real field network: inside a network namespace of its own (so the
/// test cannot disturb or be disturbed by the machine's network), with multicast routed
/// over loopback. Skipped, saying why, where no namespace can be made.
#[test]
fn vision_and_referee_over_multicast_in_a_network_namespace() {
    let probe = Command::new("unshare")
        .args(["--net", "--map-root-user", "true"])
        .output();
    match probe {
        Ok(out) if out.status.success() => {}
        Ok(out) => {
            println!(
                "skipped: cannot create a network namespace: {}",
                String::from_utf8_lossy(&out.stderr).trim()
            );
            return;
        }
        Err(e) => {
            println!("skipped: no unshare: {e}");
            return;
        }
    }
    let bin = env!("CARGO_BIN_EXE_robosoccer");
    let dir = std::env::temp_dir().join(format!("robosoccer-mcast-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out_file = dir.join("play.json");
    let script = format!(
        "set -e; ip link set lo up; ip link set lo multicast on; \
         ip route add 224.0.0.0/4 dev lo; \
         {bin} play --team blue --vision 224.5.23.2:10020 --referee 224.5.23.1:10003 \
           --commands 127.0.0.1:10301 --json > {out} 2>/dev/null & \
         sleep 0.3; \
         {bin} sim --serve --duration 10 --speed 5 --json; \
         wait",
        out = out_file.display()
    );
    let out = Command::new("unshare")
        .args(["--net", "--map-root-user", "sh", "-c", &script])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let served: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(served["frames"], 300);
    assert!(served["commands"][0].as_u64().unwrap() > 1000, "{served}");
    let played: Value = serde_json::from_slice(&std::fs::read(&out_file).unwrap()).unwrap();
    assert!(played["vision_packets"].as_u64().unwrap() > 250, "{played}");
    assert!(played["referee_packets"].as_u64().unwrap() > 80, "{played}");
}

#[test]
fn lockstep_serving_with_camera_vision_loses_no_frame_at_full_speed() {
    let bin = env!("CARGO_BIN_EXE_robosoccer");
    let [vb, vy, rb, ry, cb, cy, sc, gs] = [0; 8].map(|_| format!("127.0.0.1:{}", free_port()));
    let clients = [
        spawn_play("blue", "cmunited", [&vb, &rb, &cb], None),
        spawn_play("yellow", "cmunited", [&vy, &ry, &cy], None),
    ];
    std::thread::sleep(std::time::Duration::from_millis(300));
    let serve = Command::new(bin)
        .args([
            "sim",
            "--serve",
            "--lockstep",
            "--vision",
            "camera",
            "--speed",
            "1000",
            "--duration",
            "10",
            "--vision-to",
            &format!("{vb},{vy}"),
            "--referee-to",
            &format!("{rb},{ry}"),
            "--blue-control",
            &cb,
            "--yellow-control",
            &cy,
            "--simulator-control",
            &sc,
            "--grsim",
            &gs,
            "--json",
        ])
        .output()
        .unwrap();
    assert!(serve.status.success());
    let served: Value = serde_json::from_slice(&serve.stdout).unwrap();
    // Every frame after the clients' five opening frames waited for both teams.
    for i in 0..2 {
        assert!(
            served["commands"][i].as_u64().unwrap() >= 5 * 290,
            "{served}"
        );
    }
    for client in clients {
        let report: Value =
            serde_json::from_slice(&client.wait_with_output().unwrap().stdout).unwrap();
        // Every frame but the first, which the client's camera merger holds while it
        // learns that one camera is all there is (and then drops as stale).
        assert_eq!(report["vision_packets"], 299, "{report}");
    }
}

#[test]
fn faults_on_a_served_simulator_lose_frames_and_blue_commands() {
    use ssl::prost::Message;
    let bin = env!("CARGO_BIN_EXE_robosoccer");
    let vision = UdpSocket::bind("127.0.0.1:0").unwrap();
    vision
        .set_read_timeout(Some(std::time::Duration::from_secs(3)))
        .unwrap();
    let vision_to = vision.local_addr().unwrap().to_string();
    let [cb, cy, control, grsim] = [0; 4].map(|_| format!("127.0.0.1:{}", free_port()));
    let serve = Command::new(bin)
        .args([
            "sim",
            "--serve",
            "--duration",
            "10",
            "--speed",
            "5",
            "--faults",
            "vision-dropout=0.5,blackout=1s@4s,radio-burst=1s/5s",
            "--vision-to",
            &vision_to,
            "--referee-to",
            &vision_to,
            "--blue-control",
            &cb,
            "--yellow-control",
            &cy,
            "--simulator-control",
            &control,
            "--grsim",
            &grsim,
            "--json",
        ])
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    // Count the vision packets (referee messages are on the same port: told apart by
    // size, detection packets being the larger).
    let mut packets = 0;
    let mut buf = [0u8; 65_536];
    while let Ok((n, _)) = vision.recv_from(&mut buf) {
        if ssl::proto::SslWrapperPacket::decode(&buf[..n]).is_ok_and(|p| p.detection.is_some()) {
            packets += 1;
        }
    }
    let out = serve.wait_with_output().unwrap();
    assert!(out.status.success());
    let served: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(served["frames"], 300);
    let faults = &served["faults"];
    let lost = faults["frames_lost"].as_u64().unwrap();
    assert!((100..200).contains(&lost), "{served}");
    assert!(
        faults["frames_blacked_out"].as_u64().unwrap() > 0,
        "{served}"
    );
    assert_eq!(served["vision_packets"].as_u64().unwrap(), 300 - lost);
    assert_eq!(packets, 300 - lost, "{served}");
    // A brain crash is no fault of a served simulator.
    let refused = Command::new(bin)
        .args([
            "sim",
            "--serve",
            "--faults",
            "brain-crash=1@1s",
            "--duration",
            "1",
        ])
        .output()
        .unwrap();
    assert!(!refused.status.success());
    assert!(String::from_utf8_lossy(&refused.stderr).contains("brain-crash"));
}
