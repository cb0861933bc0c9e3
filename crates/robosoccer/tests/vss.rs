//! VSS over loopback: `robosoccer sim --serve --protocol firasim` and two
//! `robosoccer play --simulator firasim` clients (blue cmunited, yellow chaser), unicast;
//! `play` against FIRASim itself is `crates/vss-bridge/tests/firasim.rs` (where
//! `FIRASIM_BIN` names a FIRASim binary).

use serde_json::Value;
use std::net::UdpSocket;
use std::process::{Child, Command, Stdio};

fn free_port() -> u16 {
    UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

/// A `robosoccer play --simulator firasim` client printing its report as JSON.
fn spawn_play(team: &str, name: &str, environment: &str, commands: &str) -> Child {
    Command::new(env!("CARGO_BIN_EXE_robosoccer"))
        .args([
            "play",
            "--simulator",
            "firasim",
            "--team",
            team,
            "--team-name",
            name,
            "--vision",
            environment,
            "--commands",
            commands,
            "--json",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap()
}

/// `robosoccer sim --serve --protocol firasim --field vss-3v3`, to be given the rest.
fn serve_firasim() -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_robosoccer"));
    command.args([
        "sim",
        "--serve",
        "--protocol",
        "firasim",
        "--field",
        "vss-3v3",
    ]);
    command
}

#[test]
fn two_firasim_clients_play_three_minutes_through_our_firasim() {
    for attempt in 1..=3 {
        match three_minutes_of_vss_play() {
            Ok(()) => return,
            Err(reason) if attempt < 3 => eprintln!("attempt {attempt}: {reason}"),
            Err(reason) => panic!("{reason}"),
        }
    }
}

fn three_minutes_of_vss_play() -> Result<(), String> {
    let [eb, ey, packets] = [0; 3].map(|_| format!("127.0.0.1:{}", free_port()));
    let mut blue = spawn_play("blue", "cmunited", &eb, &packets);
    let mut yellow = spawn_play("yellow", "chaser", &ey, &packets);
    std::thread::sleep(std::time::Duration::from_millis(300));
    let serve = serve_firasim()
        .args([
            "--lockstep",
            "--duration",
            "180",
            "--environment-to",
            &format!("{eb},{ey}"),
            "--packets",
            &packets,
            "--json",
        ])
        .output();
    let serve = match serve {
        Ok(out) if out.status.success() => out,
        failed => {
            for client in [&mut blue, &mut yellow] {
                let _ = client.kill();
                let _ = client.wait();
            }
            return Err(match failed {
                Ok(out) => format!("serve: {}", String::from_utf8_lossy(&out.stderr)),
                Err(e) => format!("serve: {e}"),
            });
        }
    };
    let served: Value = serde_json::from_slice(&serve.stdout).map_err(|e| e.to_string())?;
    let blue: Value = serde_json::from_slice(&blue.wait_with_output().unwrap().stdout)
        .map_err(|e| e.to_string())?;
    let yellow: Value = serde_json::from_slice(&yellow.wait_with_output().unwrap().stdout)
        .map_err(|e| e.to_string())?;
    // 180 s of 16 ms steps, every one heard by both clients, each answering with commands.
    assert_eq!(served["steps"], 11250, "{served}");
    for (i, client) in [&blue, &yellow].into_iter().enumerate() {
        assert!(
            client["environments"].as_u64().unwrap() >= 11200,
            "{client}"
        );
        assert_eq!(client["field"], "vss-3v3");
        assert!(
            served["commands"][i].as_u64().unwrap() > 3 * 11000,
            "{served}"
        );
        // Both teams move.
        assert!(served["distance_m"][i].as_f64().unwrap() > 60.0, "{served}");
    }
    // Each defends the half it stood in at the first frame: blue -x, yellow +x.
    assert_eq!(blue["defended"], -1.0);
    assert_eq!(yellow["defended"], 1.0);
    // Goals counted, and the clients read the same score from the environment.
    let goals = [
        served["goals"][0].as_u64().unwrap(),
        served["goals"][1].as_u64().unwrap(),
    ];
    assert!(goals[0] + goals[1] > 0, "{served}");
    assert_eq!(blue["goals"][0].as_u64().unwrap(), goals[0], "{blue}");
    assert_eq!(yellow["goals"][0].as_u64().unwrap(), goals[1], "{yellow}");
    assert_eq!(served["bad_datagrams"], 0);
    Ok(())
}

#[test]
fn faults_on_our_firasim_lose_and_empty_environments() {
    use vss::prost::Message;
    let environments = UdpSocket::bind("127.0.0.1:0").unwrap();
    environments
        .set_read_timeout(Some(std::time::Duration::from_secs(3)))
        .unwrap();
    let to = environments.local_addr().unwrap().to_string();
    let packets = format!("127.0.0.1:{}", free_port());
    let serve = serve_firasim()
        .args([
            "--duration",
            "5",
            "--speed",
            "5",
            "--faults",
            "vision-dropout=0.5,blackout=1s@2s,dead-robot=1@1s",
            "--environment-to",
            &to,
            "--packets",
            &packets,
            "--json",
        ])
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let (mut received, mut empty) = (0u64, 0u64);
    let mut buf = [0u8; 65_536];
    while let Ok((n, _)) = environments.recv_from(&mut buf) {
        let environment = vss::Environment::decode(&buf[..n]).unwrap();
        received += 1;
        let frame = environment.frame.unwrap_or_default();
        empty += u64::from(frame.ball.is_none() && frame.robots_blue.is_empty());
    }
    let out = serve.wait_with_output().unwrap();
    assert!(out.status.success());
    let served: Value = serde_json::from_slice(&out.stdout).unwrap();
    let steps = served["steps"].as_u64().unwrap();
    let lost = served["faults"]["frames_lost"].as_u64().unwrap();
    assert!((steps / 3..steps * 2 / 3).contains(&lost), "{served}");
    assert_eq!(served["environments"].as_u64().unwrap(), steps - lost);
    assert_eq!(received, steps - lost, "{served}");
    // One second of blackout in five, half of it lost: some 30 empty environments.
    assert!((10..=63).contains(&empty), "{empty} empty; {served}");
    assert!(served["faults"]["frames_blacked_out"].as_u64().unwrap() >= empty);
    // A brain crash is no fault of a served simulator.
    let refused = serve_firasim()
        .args(["--faults", "brain-crash=1@1s", "--duration", "1"])
        .output()
        .unwrap();
    assert!(!refused.status.success());
    assert!(String::from_utf8_lossy(&refused.stderr).contains("brain-crash"));
}
