//! `play` against FIRASim itself, where `FIRASIM_BIN` names a FIRASim binary (or a script
//! that runs it headless): the test re-runs itself inside a private network namespace
//! (FIRASim multicasts on 224.0.0.1), starts FIRASim there, and plays blue cmunited
//! against yellow chaser for `VSS_GAME_SECONDS` (20) simulated seconds. Where
//! `VSS_REFEREE_CMD` names a command, it runs beside them as the referee (its output is
//! printed) and the clients answer it on VSSReferee's addresses. Skipped, saying why,
//! where FIRASIM_BIN is unset or no namespace can be made.

use field::{FieldProfile, TeamColor};
use std::net::SocketAddr;
use std::process::{Command, Stdio};
use std::time::Duration;
use vss_bridge::play;

const INSIDE: &str = "ROBOSOCCER_VSS_IN_NAMESPACE";

/// True inside the test's private network namespace (multicast routed over its
/// loopback). Outside, re-runs the test `name` in one and returns false (the outer run
/// passes when the inner one does), or says why none can be made.
fn in_namespace(name: &str) -> bool {
    if std::env::var(INSIDE).is_ok() {
        return true;
    }
    let probe = Command::new("unshare").args(["-n", "-r", "true"]).output();
    if !probe.is_ok_and(|o| o.status.success()) {
        println!("skipped: cannot create a network namespace (unshare -n -r)");
        return false;
    }
    let me = std::env::current_exe().unwrap();
    let script = format!(
        "set -e; ip link set lo up; ip link set lo multicast on; \
         ip route add 224.0.0.0/4 dev lo; exec {} --exact {name} --nocapture",
        me.display()
    );
    let status = Command::new("unshare")
        .args(["-n", "-r", "sh", "-c", &script])
        .env(INSIDE, "1")
        .status()
        .unwrap();
    assert!(
        status.success(),
        "{name} failed inside its network namespace"
    );
    false
}

#[test]
fn play_against_firasim_in_a_network_namespace() {
    let Ok(firasim) = std::env::var("FIRASIM_BIN") else {
        println!("skipped: FIRASIM_BIN is not set (a FIRASim binary to play against)");
        return;
    };
    if !in_namespace("play_against_firasim_in_a_network_namespace") {
        return;
    }
    let seconds: f64 = std::env::var("VSS_GAME_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(20.0);
    let mut sim = Command::new(&firasim)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let referee_cmd = std::env::var("VSS_REFEREE_CMD").ok();
    let defaults = |s: &str| s.parse::<SocketAddr>().unwrap();
    let client = |team, name: &str| play::PlayConfig {
        team,
        team_name: name.to_string(),
        options: team::TeamOptions::default(),
        environment: defaults(vss::net::defaults::ENVIRONMENT),
        commands: defaults(vss::net::defaults::COMMANDS),
        referee: referee_cmd.as_ref().map(|_| {
            (
                defaults(vss::net::defaults::REFEREE),
                defaults(vss::net::defaults::PLACEMENT),
            )
        }),
        defend: None,
        field: FieldProfile::Robocup97,
        duration: Some(seconds),
        timeout: Duration::from_secs(10),
        interface: None,
        latency: sim::Latency::NONE,
        record: None,
    };
    let blue = client(TeamColor::Blue, "cmunited");
    let yellow = client(TeamColor::Yellow, "chaser");
    let blue = std::thread::spawn(move || play::play(&blue));
    let yellow = std::thread::spawn(move || play::play(&yellow));
    let referee = referee_cmd.map(|cmd| {
        std::thread::sleep(Duration::from_millis(500));
        Command::new("sh")
            .args(["-c", &format!("{cmd} {seconds}")])
            .output()
            .unwrap()
    });
    let blue = blue.join().unwrap().unwrap();
    let yellow = yellow.join().unwrap().unwrap();
    let _ = sim.kill();
    let _ = sim.wait();
    println!("blue: {}", serde_json::to_string(&blue).unwrap());
    println!("yellow: {}", serde_json::to_string(&yellow).unwrap());
    if let Some(out) = referee {
        println!("referee: {}", String::from_utf8_lossy(&out.stdout).trim());
        assert!(blue.placements_sent > 0 && yellow.placements_sent > 0);
    }
    for c in [&blue, &yellow] {
        assert_eq!(c.field, "vss-3v3", "{c:?}");
        // FIRASim steps about 60 times a second: most of them heard and answered.
        assert!(c.environments as f64 > seconds * 40.0, "{c:?}");
        assert!(c.commands_sent > c.environments, "{c:?}");
        assert!(c.distance_m > 0.5, "both teams move: {c:?}");
    }
    // FIRASim starts blue at +x, yellow at -x: alone, each defends where it stood; under
    // the referee, blue defends -x.
    let blue_defends = if blue.placements_sent > 0 { -1.0 } else { 1.0 };
    assert_eq!(
        (blue.defended, yellow.defended),
        (blue_defends, -blue_defends)
    );
}

/// A FIRASim client that is not ours (`VSS_CLIENT_CMD`, e.g. one built on FIRASim's own
/// .proto files) against our server on FIRASim's addresses, at FIRASim's real-time rate,
/// inside a network namespace: the client must exit successfully; its output is printed.
/// Skipped where `VSS_CLIENT_CMD` is unset or no namespace can be made.
#[test]
fn a_foreign_firasim_client_plays_on_our_server() {
    let Ok(client) = std::env::var("VSS_CLIENT_CMD") else {
        println!("skipped: VSS_CLIENT_CMD is not set (a FIRASim client to serve)");
        return;
    };
    if !in_namespace("a_foreign_firasim_client_plays_on_our_server") {
        return;
    }
    let defaults = |s: &str| s.parse::<SocketAddr>().unwrap();
    let config = vss_bridge::serve::ServeConfig {
        field: FieldProfile::Vss3v3,
        seed: 1,
        environment_to: vec![defaults(vss::net::defaults::ENVIRONMENT)],
        commands: SocketAddr::from(([0, 0, 0, 0], vss::net::defaults::COMMANDS_PORT)),
        speed: 1.0,
        lockstep: false,
        duration: Some(30.0),
        interface: None,
        faults: Default::default(),
    };
    let server = std::thread::spawn(move || vss_bridge::serve::serve(&config));
    std::thread::sleep(Duration::from_millis(300));
    let out = Command::new("sh").args(["-c", &client]).output().unwrap();
    println!("client: {}", String::from_utf8_lossy(&out.stdout).trim());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let served = server.join().unwrap().unwrap();
    println!("served: {}", serde_json::to_string(&served).unwrap());
    assert!(
        served.commands[0] > 0 && served.replacements > 0,
        "{served:?}"
    );
    assert_eq!(served.bad_datagrams, 0);
}
