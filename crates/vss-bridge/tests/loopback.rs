//! Our FIRASim and two FIRASim clients over loopback (unicast): `serve` in lock-step and
//! two `play` teams (blue cmunited, yellow chaser) for a simulated minute.

use field::{FieldProfile, TeamColor};
use std::net::{SocketAddr, UdpSocket};
use std::time::Duration;
use vss_bridge::{play, serve};

fn free_addr() -> SocketAddr {
    UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
}

fn client(
    team: TeamColor,
    name: &str,
    environment: SocketAddr,
    commands: SocketAddr,
) -> play::PlayConfig {
    play::PlayConfig {
        team,
        team_name: name.to_string(),
        options: team::TeamOptions::default(),
        environment,
        commands,
        referee: None,
        defend: None,
        field: FieldProfile::Robocup97,
        duration: None,
        timeout: Duration::from_secs(2),
        interface: None,
        latency: sim::Latency::NONE,
        record: None,
    }
}

#[test]
fn two_clients_play_a_minute_through_our_firasim_in_lockstep() {
    let field = FieldProfile::ALL
        .into_iter()
        .min_by(|a, b| {
            a.profile()
                .field
                .length
                .total_cmp(&b.profile().field.length)
        })
        .unwrap();
    let (eb, ey, packets) = (free_addr(), free_addr(), free_addr());
    let blue = client(TeamColor::Blue, "cmunited", eb, packets);
    let yellow = client(TeamColor::Yellow, "chaser", ey, packets);
    let blue = std::thread::spawn(move || play::play(&blue));
    let yellow = std::thread::spawn(move || play::play(&yellow));
    std::thread::sleep(Duration::from_millis(300));
    let served = serve::serve(&serve::ServeConfig {
        field,
        seed: 3,
        environment_to: vec![eb, ey],
        commands: packets,
        speed: 1.0,
        lockstep: true,
        duration: Some(60.0),
        interface: None,
        faults: Default::default(),
    })
    .unwrap();
    // For docs/vss.md (speed is not asserted): lock-step steps a second with two clients.
    println!(
        "lock-step with two play clients: {:.0} steps a second",
        served.steps_per_second
    );
    let blue = blue.join().unwrap().unwrap();
    let yellow = yellow.join().unwrap().unwrap();
    assert_eq!(served.steps, 3750, "{served:?}");
    let n = field.profile().robots_per_team as u64;
    for (i, c) in [&blue, &yellow].into_iter().enumerate() {
        assert!(c.environments >= 3700, "{c:?}");
        assert_eq!(c.field, field.name());
        assert!(served.commands[i] >= n * 3700, "{served:?}");
        assert!(served.distance_m[i] > 20.0, "{served:?}");
    }
    assert_eq!((blue.defended, yellow.defended), (-1.0, 1.0));
    assert!(served.goals[0] + served.goals[1] > 0, "{served:?}");
    assert_eq!(blue.goals, served.goals);
    assert_eq!(yellow.goals, [served.goals[1], served.goals[0]]);
    assert_eq!(served.bad_datagrams, 0);
}

#[test]
fn lockstep_with_nobody_heard_never_waits() {
    let served = serve::serve(&serve::ServeConfig {
        field: FieldProfile::Vss3v3,
        seed: 3,
        environment_to: vec![free_addr()],
        commands: free_addr(),
        speed: 1.0,
        lockstep: true,
        duration: Some(60.0),
        interface: None,
        faults: Default::default(),
    })
    .unwrap();
    // Nobody sent commands: each of the 3750 steps went ahead at once (at 200 ms a wait
    // the minute would take 750 s).
    assert_eq!(served.steps, 3750);
    assert_eq!(served.commands, [0, 0]);
    println!(
        "lock-step alone: {:.0} steps a second",
        served.steps_per_second
    );
}

#[test]
fn at_the_opponents_kick_off_the_team_covers_the_centre_lane_in_its_placement() {
    use vss::prost::Message;
    let (referee, placements) = (free_addr(), free_addr());
    let listener = UdpSocket::bind(placements).unwrap();
    listener
        .set_read_timeout(Some(Duration::from_secs(3)))
        .unwrap();
    let config = play::PlayConfig {
        referee: Some((referee, placements)),
        field: FieldProfile::Vss3v3,
        timeout: Duration::from_millis(800),
        ..client(TeamColor::Blue, "cmunited", free_addr(), free_addr())
    };
    let blue = std::thread::spawn(move || play::play(&config));
    std::thread::sleep(Duration::from_millis(200));
    let kickoff = vss::VssRefCommand {
        foul: vss::Foul::Kickoff as i32,
        teamcolor: vss::Color::Yellow as i32,
        ..Default::default()
    };
    UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .send_to(&kickoff.encode_to_vec(), referee)
        .unwrap();
    let mut buf = [0u8; 2048];
    let (len, _) = listener.recv_from(&mut buf).unwrap();
    let placement = vss::VssRefPlacement::decode(&buf[..len]).unwrap();
    let world = placement.world.unwrap();
    assert_eq!(world.team_color(), vss::Color::Blue);
    assert_eq!(world.robots.len(), 3);
    let f = FieldProfile::Vss3v3.profile().field;
    // Blue defends -x under VSSReferee: everyone in that half, out of the circle.
    for r in &world.robots {
        let at = field::Vec2::new(r.x * 1000.0, r.y * 1000.0);
        assert!(at.x < 0.0 && at.norm() > f.center_circle_radius, "{r:?}");
    }
    // A field robot stands in the lane from the centre spot to our goal.
    assert!(
        world.robots[1..]
            .iter()
            .any(|r| r.y.abs() < 0.05 && r.x < -0.2 && r.x > -0.5),
        "{world:?}"
    );
    let report = blue.join().unwrap().unwrap();
    assert_eq!(report.placements_sent, 1);
}

#[test]
fn a_recorded_game_reads_back_in_the_viewer_even_cut_short() {
    let dir = std::env::temp_dir().join(format!("vss-record-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("game.jsonl");
    let (eb, ey, packets) = (free_addr(), free_addr(), free_addr());
    let blue = play::PlayConfig {
        field: FieldProfile::Vss3v3,
        record: Some(path.clone()),
        ..client(TeamColor::Blue, "cmunited", eb, packets)
    };
    let yellow = play::PlayConfig {
        field: FieldProfile::Vss3v3,
        ..client(TeamColor::Yellow, "chaser", ey, packets)
    };
    let blue = std::thread::spawn(move || play::play(&blue));
    let yellow = std::thread::spawn(move || play::play(&yellow));
    std::thread::sleep(Duration::from_millis(300));
    let served = serve::serve(&serve::ServeConfig {
        field: FieldProfile::Vss3v3,
        seed: 5,
        environment_to: vec![eb, ey],
        commands: packets,
        speed: 1.0,
        lockstep: true,
        duration: Some(10.0),
        interface: None,
        faults: Default::default(),
    })
    .unwrap();
    let blue = blue.join().unwrap().unwrap();
    yellow.join().unwrap().unwrap();
    assert_eq!(blue.record_error, None);
    assert!(blue.recorded_frames > 500, "{blue:?} {served:?}");

    let recording = viewer::load_recording(&path).unwrap();
    assert_eq!(recording.frames.len() as u64, blue.recorded_frames);
    assert_eq!(recording.scene.teams[0], "cmunited");
    assert_eq!(recording.scene.field, FieldProfile::Vss3v3.profile().field);
    let last = recording.frames.last().unwrap();
    assert!(last.t > 9.0 && last.t <= 10.1, "{}", last.t);
    let ours: Vec<_> = last
        .robots
        .iter()
        .filter(|r| r.team == TeamColor::Blue)
        .collect();
    assert_eq!(ours.len(), 3);
    for r in &ours {
        let thought = r.thought.as_ref().expect("our robots say what they think");
        assert!(
            thought.mode.is_some() && thought.position.is_some(),
            "{r:?}"
        );
        assert!(r.wheels.is_some(), "{r:?}");
    }
    assert!(last.robots.iter().any(|r| r.team == TeamColor::Yellow));
    // Someone drove: some frame sent a wheel speed beyond a crawl.
    assert!(recording.frames.iter().any(|f| f
        .robots
        .iter()
        .filter_map(|r| r.wheels)
        .any(|[l, r]| l.abs().max(r.abs()) > 200.0)));
    // The simulator's report is kept beside the tracker's picture, and they agree: each
    // of our tracked robots within 30 mm of a blue detection.
    let mut compared = 0;
    for f in &recording.frames[60..] {
        let seen = f
            .detections
            .as_ref()
            .expect("the simulator's report is kept");
        for r in f.robots.iter().filter(|r| r.team == TeamColor::Blue) {
            let nearest = seen
                .robots
                .iter()
                .filter(|(team, _)| *team == TeamColor::Blue)
                .map(|(_, p)| (p[0] - r.x).hypot(p[1] - r.y))
                .fold(f64::INFINITY, f64::min);
            assert!(nearest < 30.0, "t {}: {nearest} mm", f.t);
            compared += 1;
        }
    }
    assert!(compared > 1000);

    // A writer killed mid-line: the log reads to its last whole frame.
    let bytes = std::fs::read(&path).unwrap();
    let cut = bytes.len() - 40;
    let torn = dir.join("torn.jsonl");
    std::fs::write(&torn, &bytes[..cut]).unwrap();
    let read = viewer::load_recording(&torn).unwrap();
    assert_eq!(read.frames.len(), recording.frames.len() - 1);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_record_file_that_cannot_be_written_is_an_error_before_the_game() {
    let config = play::PlayConfig {
        record: Some("/nonexistent-dir/game.jsonl".into()),
        ..client(TeamColor::Blue, "cmunited", free_addr(), free_addr())
    };
    let e = play::play(&config).unwrap_err();
    assert!(e.to_string().contains("/nonexistent-dir/game.jsonl"), "{e}");
}
