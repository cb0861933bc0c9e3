//! Robot brains as separate processes behind the command server, over loopback UDP: the
//! same game as in one process, brains that crash and come back, lost datagrams, and
//! intruders without the key.

use command::{AgentCommand, ServerConfig, TeamKey};
use engine::agents::Agents;
use engine::{Match, MatchConfig};
use field::{RobotCommand, RobotId, TeamColor};
use serde_json::Value;
use std::net::{SocketAddr, UdpSocket};
use std::process::Command;

fn robosoccer(args: &[&str]) -> Value {
    let out = Command::new(env!("CARGO_BIN_EXE_robosoccer"))
        .args(args)
        .output()
        .expect("the robosoccer binary runs");
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut v: Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    let o = v.as_object_mut().unwrap();
    o.remove("wall_time_s");
    v
}

fn process_config(seed: u64, duration: f64, server: ServerConfig) -> MatchConfig {
    MatchConfig {
        home: "cmunited".into(),
        away: "chaser".into(),
        seed,
        duration: Some(duration),
        agents: Agents::Process {
            program: env!("CARGO_BIN_EXE_robosoccer").into(),
            server: ServerConfig {
                listen: SocketAddr::from(([127, 0, 0, 1], 0)),
                ..server
            },
        },
        ..MatchConfig::default()
    }
}

#[test]
fn agent_processes_play_the_same_match_as_one_process() {
    let args = [
        "match",
        "--json",
        "--home",
        "cmunited",
        "--away",
        "chaser",
        "--duration",
        "60",
        "--seed",
        "4",
    ];
    let mut inprocess = robosoccer(&args);
    let mut with_process = args.to_vec();
    with_process.extend(["--agents", "process"]);
    let mut process = robosoccer(&with_process);
    let server = process
        .as_object_mut()
        .unwrap()
        .remove("command_server")
        .unwrap();
    // 1800 frames, ten robots: every command arrived and was acted on (a few more when
    // a busy machine made the server ask again and an agent answered twice).
    assert!(server["accepted"].as_u64().unwrap() >= 18000, "{server}");
    assert_eq!(server["radio_frames_sent"], 18000, "{server}");
    assert_eq!(server["radio_frames_dropped"], 0);
    inprocess.as_object_mut().unwrap().remove("command_server");
    assert_eq!(
        inprocess, process,
        "same seed, same match, whoever runs the brains"
    );
}

#[test]
fn a_killed_brain_stops_its_robot_and_a_restarted_one_takes_it_back() {
    let mut game = Match::new(process_config(3, 40.0, ServerConfig::default())).unwrap();
    let robot = RobotId::new(TeamColor::Blue, 2);
    while game.time() < 10.0 {
        game.step_frame();
    }
    let accepted_before = game.agents().unwrap().server.status().accepted;
    game.agents_mut().unwrap().kill(robot);
    let killed = game.time();
    let mut stopped = None;
    while game.time() < killed + 1.0 {
        // The commands of a frame are decided at its start.
        let decided_at = game.time();
        game.step_frame();
        let status = game.agents().unwrap().server.status();
        if status.silent.contains(&robot) {
            stopped = Some(decided_at);
            // Only the dead brain's robot is stopped.
            assert_eq!(status.silent, [robot], "{status:?}");
            break;
        }
    }
    let stopped = stopped.expect("the robot was stopped");
    // The last command came in the frame that began one period before the kill; the
    // stop comes no later than 100 ms of simulated time after it.
    let period = game.profile().frame_period();
    let silent_for = stopped - (killed - period);
    assert!(
        silent_for <= 0.1 + 1e-6 && silent_for > 0.05,
        "stopped {silent_for:.3} s after its last command"
    );
    // The other nine keep playing: their commands keep coming.
    let frames = 30;
    let accepted = game.agents().unwrap().server.status().accepted;
    for _ in 0..frames {
        game.step_frame();
    }
    let status = game.agents().unwrap().server.status();
    // (More than nine a frame when a busy machine made the server ask twice.)
    assert!(status.accepted - accepted >= 9 * frames, "{status:?}");
    assert_eq!(status.silent, [robot]);
    assert!(status.absent.contains(&robot));
    assert!(accepted > accepted_before);
    // Restarted, the brain joins mid-match and takes its robot back.
    game.agents_mut().unwrap().spawn(robot).unwrap();
    let restarted = game.time();
    let mut back = None;
    while game.time() < restarted + 5.0 {
        game.step_frame();
        let status = game.agents().unwrap().server.status();
        if !status.absent.contains(&robot) && !status.silent.contains(&robot) {
            back = Some(game.time());
            break;
        }
    }
    let back = back.expect("the restarted brain took the robot back");
    assert!(back - restarted < 2.0, "{:.2} s", back - restarted);
    let report = game.run(|_| {});
    assert!(report.sim_time_s >= 40.0 - 1e-6);
}

#[test]
fn every_fault_together_with_brains_as_processes_plays_to_the_end() {
    // `--faults brain-crash` kills the agent process and spawns it again.
    let report = robosoccer(&[
        "match",
        "--json",
        "--duration",
        "20",
        "--agents",
        "process",
        "--faults",
        "vision-dropout=0.3,blackout=2s@5s,jitter=10ms,latency-spike=200ms@9s,dead-robot=3@12s,radio-burst=0.5s/5s,brain-crash=2@3s",
    ]);
    assert_eq!(
        report["sim_time_s"].as_f64().map(|t| t >= 20.0),
        Some(true),
        "{report}"
    );
    let injected = &report["faults"]["injected"];
    assert_eq!(injected["brain_crashes"], 1, "{report}");
    for count in [
        "frames_lost",
        "frames_blacked_out",
        "frames_delayed",
        "commands_lost",
        "commands_to_dead",
    ] {
        assert!(injected[count].as_u64().unwrap() > 0, "{count}: {report}");
    }
    // The restarted brain came back: no robot is absent at the end.
    let server = &report["command_server"];
    assert!(server["accepted"].as_u64().unwrap() > 5000, "{server}");
    assert_eq!(
        server["absent"].as_array().map(Vec::len),
        Some(0),
        "{server}"
    );
}

#[test]
fn a_fifth_of_the_datagrams_lost_and_the_match_still_completes() {
    let server = ServerConfig {
        drop_fraction: 0.2,
        drop_seed: 9,
        ..ServerConfig::default()
    };
    let game = Match::new(process_config(5, 30.0, server)).unwrap();
    let report = game.run(|_| {});
    assert!(report.sim_time_s >= 30.0 - 1e-6);
    let status = report.command_server.expect("the server's counters");
    // About a fifth of what came in was thrown away, and the rest still made commands.
    assert!(status.lost > 1000, "{status:?}");
    assert!(status.accepted > 5000, "{status:?}");
}

#[test]
fn intruders_without_the_key_and_replays_are_dropped_and_counted() {
    let plain = Match::new(process_config(6, 20.0, ServerConfig::default()))
        .unwrap()
        .run(|_| {});
    let mut game = Match::new(process_config(6, 20.0, ServerConfig::default())).unwrap();
    let server = game.agents().unwrap().server.local_addr().unwrap();
    let key = game.agents().unwrap().key(TeamColor::Blue).unwrap();
    let intruder = UdpSocket::bind("127.0.0.1:0").unwrap();
    let stranger = TeamKey::new(b"not the team's key".to_vec());
    let mut sent_forged = 0;
    let mut frame = 0u64;
    while !game.is_finished() {
        frame += 1;
        if frame.is_multiple_of(10) {
            // Well-formed commands for robot 1, signed without the key: full speed ahead.
            let forged = AgentCommand {
                robot: RobotId::new(TeamColor::Blue, 1),
                seq: u64::MAX - frame,
                frame,
                command: RobotCommand::Wheels {
                    left: 900.0,
                    right: 900.0,
                },
            };
            intruder.send_to(&forged.encode(&stranger), server).unwrap();
            sent_forged += 1;
            // A valid datagram from long ago, replayed: its sequence number is spent.
            let replayed = AgentCommand { seq: 1, ..forged };
            intruder.send_to(&replayed.encode(&key), server).unwrap();
            // Garbage and truncated datagrams.
            intruder.send_to(b"\x00\x01garbage", server).unwrap();
            intruder
                .send_to(&forged.encode(&key)[..40], server)
                .unwrap();
        }
        game.step_frame();
    }
    let report = game.run(|_| {});
    let status = report.command_server.clone().unwrap();
    assert!(status.rejections.forged >= sent_forged - 2, "{status:?}");
    assert!(status.rejections.replayed >= sent_forged - 2, "{status:?}");
    assert!(
        status.rejections.malformed >= 2 * (sent_forged - 2),
        "{status:?}"
    );
    // None of it was acted on: the match is the one played without the intruder.
    assert_eq!(report.score.home, plain.score.home);
    assert_eq!(report.score.away, plain.score.away);
    assert_eq!(report.events, plain.events);
}

fn spawn_agents(server: &str, keys: [&str; 2], names: [&str; 2]) -> Vec<std::process::Child> {
    let mut children = Vec::new();
    for (i, team) in ["blue", "yellow"].into_iter().enumerate() {
        for robot in 0..5 {
            children.push(
                Command::new(env!("CARGO_BIN_EXE_robosoccer"))
                    .args([
                        "agent",
                        "--server",
                        server,
                        "--team",
                        team,
                        "--robot",
                        &robot.to_string(),
                        "--team-name",
                        names[i],
                    ])
                    .env(engine::agents::KEY_VARIABLE, keys[i])
                    .stderr(std::process::Stdio::null())
                    .spawn()
                    .unwrap(),
            );
        }
    }
    children
}

fn key_files(dir: &std::path::Path, keys: [&str; 2]) -> [String; 2] {
    std::fs::create_dir_all(dir).unwrap();
    ["blue", "yellow"].map(|team| {
        let path = dir.join(format!("{team}.key"));
        std::fs::write(&path, keys[if team == "blue" { 0 } else { 1 }]).unwrap();
        path.to_str().unwrap().to_string()
    })
}

#[test]
fn a_server_plays_with_agents_started_by_hand() {
    let port = UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let addr = format!("127.0.0.1:{port}");
    let keys = [
        "00112233445566778899aabbccddeeff",
        "ffeeddccbbaa99887766554433221100",
    ];
    let dir = std::env::temp_dir().join(format!("robosoccer-server-{}", std::process::id()));
    let [blue, yellow] = key_files(&dir, keys);
    let server = Command::new(env!("CARGO_BIN_EXE_robosoccer"))
        .args([
            "server",
            "--listen",
            &addr,
            "--blue-key-file",
            &blue,
            "--yellow-key-file",
            &yellow,
            "--home",
            "cmunited",
            "--away",
            "chaser",
            "--duration",
            "5",
            "--join-wait",
            "30",
            "--json",
        ])
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut agents = spawn_agents(&addr, keys, ["cmunited", "chaser"]);
    let out = server.wait_with_output().unwrap();
    assert!(out.status.success());
    let report: Value = serde_json::from_slice(&out.stdout).unwrap();
    // 150 frames of ten robots: a radio frame each, and a command behind each (a few
    // more when a busy machine made the server ask twice).
    let server = &report["command_server"];
    assert_eq!(server["radio_frames_sent"], 1500, "{server}");
    assert!(server["accepted"].as_u64().unwrap() >= 1500, "{server}");
    // Told the match is over, every agent leaves by itself.
    for agent in &mut agents {
        assert!(agent.wait().unwrap().success());
    }
}

#[test]
fn an_agent_without_the_key_never_joins_and_the_server_says_who_is_missing() {
    let port = UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let addr = format!("127.0.0.1:{port}");
    let dir = std::env::temp_dir().join(format!("robosoccer-nokey-{}", std::process::id()));
    let [blue, yellow] = key_files(&dir, ["0102", "0304"]);
    let server = Command::new(env!("CARGO_BIN_EXE_robosoccer"))
        .args([
            "server",
            "--listen",
            &addr,
            "--blue-key-file",
            &blue,
            "--yellow-key-file",
            &yellow,
            "--duration",
            "5",
            "--join-wait",
            "2",
        ])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Yellow's agents sign with a key of their own making.
    let mut agents = spawn_agents(&addr, ["0102", "0bad"], ["chaser", "chaser"]);
    let out = server.wait_with_output().unwrap();
    for agent in &mut agents {
        let _ = agent.kill();
        let _ = agent.wait();
    }
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("yellow 0") && !stderr.contains("blue"),
        "{stderr}"
    );
}

#[test]
fn an_agent_without_a_key_is_refused_with_one_line() {
    let out = Command::new(env!("CARGO_BIN_EXE_robosoccer"))
        .args(["agent", "--team", "blue", "--robot", "1"])
        .env_remove(engine::agents::KEY_VARIABLE)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr.contains(engine::agents::KEY_VARIABLE), "{stderr}");
    let out = Command::new(env!("CARGO_BIN_EXE_robosoccer"))
        .args(["match", "--agents", "process", "--drop-datagrams", "2"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}
