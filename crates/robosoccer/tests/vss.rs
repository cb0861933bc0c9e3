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
    let bin = env!("CARGO_BIN_EXE_robosoccer");
    let [eb, ey, packets] = [0; 3].map(|_| format!("127.0.0.1:{}", free_port()));
    let mut blue = spawn_play("blue", "cmunited", &eb, &packets);
    let mut yellow = spawn_play("yellow", "chaser", &ey, &packets);
    std::thread::sleep(std::time::Duration::from_millis(300));
    let serve = Command::new(bin)
        .args([
            "sim",
            "--serve",
            "--protocol",
            "firasim",
            "--field",
            "vss-3v3",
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
