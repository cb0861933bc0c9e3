//! Against grSim (the SSL simulator other teams use), where `GRSIM_BIN` names its binary:
//! the conventions our commands and our tracker assume, and a 30 s game of `play`.
//!
//! grSim multicasts its vision, so each test runs in a private network namespace of its
//! own (`unshare -n -r`, multicast routed over loopback): the outer test re-runs this test
//! binary inside the namespace for the inner test (ignored unless run that way), which
//! starts grSim headless (Division B, 6 a side, real time) with `HOME` in a scratch folder
//! holding its `.grsim.xml`. Without `GRSIM_BIN` (or where no namespace can be made) the
//! tests say they are skipped and why, and pass.

use field::{FieldProfile, TeamColor, Vec2};
use serde_json::Value;
use ssl::prost::Message;
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// Set inside the namespace: the inner tests run only there.
const INNER: &str = "ROBOSOCCER_GRSIM_INNER";

fn grsim_bin() -> Result<PathBuf, String> {
    let bin = std::env::var_os("GRSIM_BIN")
        .ok_or("GRSIM_BIN is not set (it names a grSim binary built as docs/ssl.md says)")?;
    let bin = PathBuf::from(bin);
    if !bin.is_file() {
        return Err(format!("GRSIM_BIN={} is no file", bin.display()));
    }
    Ok(bin)
}

/// Runs the inner test `name` in a network namespace; `None` with the reason when it is
/// skipped.
fn run_inside(name: &str) -> Option<String> {
    if let Err(why) = grsim_bin() {
        println!("skipped: {why}");
        return None;
    }
    match Command::new("unshare").args(["-n", "-r", "true"]).output() {
        Ok(out) if out.status.success() => {}
        Ok(out) => {
            println!(
                "skipped: cannot create a network namespace: {}",
                String::from_utf8_lossy(&out.stderr).trim()
            );
            return None;
        }
        Err(e) => {
            println!("skipped: no unshare: {e}");
            return None;
        }
    }
    let me = std::env::current_exe().unwrap();
    let out = Command::new("unshare")
        .args(["-n", "-r"])
        .arg(me)
        .args([
            name,
            "--exact",
            "--ignored",
            "--nocapture",
            "--test-threads=1",
        ])
        .env(INNER, "1")
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("1 passed"),
        "the inner test did not run: {stdout}"
    );
    Some(stdout)
}

/// grSim running headless in this (private) namespace; stopped when dropped.
struct Grsim {
    child: Child,
    home: PathBuf,
}

impl Grsim {
    fn start() -> Grsim {
        for args in [
            &["link", "set", "lo", "up"][..],
            &["link", "set", "lo", "multicast", "on"],
            &["route", "add", "224.0.0.0/4", "dev", "lo"],
        ] {
            let ok = Command::new("ip").args(args).status().unwrap().success();
            assert!(ok, "ip {args:?}");
        }
        let home = std::env::temp_dir().join(format!("robosoccer-grsim-{}", std::process::id()));
        std::fs::create_dir_all(&home).unwrap();
        std::fs::write(
            home.join(".grsim.xml"),
            r#"<?xml version="1.0"?>
<VarXML>
 <Var name="Geometry" type="list">
  <Var name="Game" type="list">
   <Var name="Division" type="stringenum">Division B</Var>
   <Var name="Robots Count" type="int">6</Var>
  </Var>
 </Var>
</VarXML>
"#,
        )
        .unwrap();
        let child = Command::new(grsim_bin().unwrap())
            .args(["-H", "-platform", "offscreen"])
            .env("HOME", &home)
            .env("QT_QPA_PLATFORM", "offscreen")
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        Grsim { child, home }
    }
}

impl Drop for Grsim {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
        let _ = std::fs::remove_dir_all(&self.home);
    }
}

/// Our picture of grSim's field: its vision merged across cameras and tracked as
/// `play` does, from blue's side.
struct Eyes {
    socket: std::net::UdpSocket,
    merger: ssl::merge::CameraMerger,
    tracker: Option<tracking::Tracker>,
    t0: Option<f64>,
    buf: Vec<u8>,
}

impl Eyes {
    fn open() -> Eyes {
        Eyes {
            socket: ssl::net::receiver("224.5.23.2:10020".parse().unwrap(), None).unwrap(),
            merger: ssl::merge::CameraMerger::new(0),
            tracker: None,
            t0: None,
            buf: vec![0; 65_536],
        }
    }

    /// The next merged, tracked frame.
    fn next(&mut self) -> tracking::WorldModel {
        let deadline = Instant::now() + Duration::from_secs(10);
        loop {
            assert!(Instant::now() < deadline, "no vision from grSim");
            let Some((len, _)) =
                ssl::net::receive(&self.socket, &mut self.buf, Duration::from_millis(100)).unwrap()
            else {
                continue;
            };
            let packet = ssl::proto::SslWrapperPacket::decode(&self.buf[..len]).unwrap();
            let Some(d) = packet.detection.and_then(|d| self.merger.push(d)) else {
                continue;
            };
            let t = d.t_capture - *self.t0.get_or_insert(d.t_capture);
            let frame = ssl::convert::detection_frame_of(&d, t);
            let profile = FieldProfile::SslB.profile();
            let tracker = self.tracker.get_or_insert_with(|| {
                let mut tracker = tracking::Tracker::new(
                    TeamColor::Blue,
                    &profile,
                    tracking::TrackerConfig {
                        use_ids: true,
                        ..tracking::TrackerConfig::for_profile(&profile)
                    },
                );
                tracker.reset(t, &[], None);
                tracker
            });
            return tracker.update(&frame, 1.0);
        }
    }

    /// Frames for `seconds` of vision time, calling `each` on every one.
    fn watch(&mut self, seconds: f64, mut each: impl FnMut(&tracking::WorldModel)) {
        let start = self.next();
        each(&start);
        loop {
            let model = self.next();
            each(&model);
            if model.t - start.t >= seconds {
                return;
            }
        }
    }
}

/// One robot's local velocity (the simulation protocol's RobotControl), m/s and rad/s.
fn command(id: u32, forward: f32, angular: f32) -> Vec<u8> {
    use ssl::proto;
    proto::RobotControl {
        robot_commands: vec![proto::RobotCommand {
            id,
            move_command: Some(proto::RobotMoveCommand {
                command: Some(proto::robot_move_command::Command::LocalVelocity(
                    proto::MoveLocalVelocity {
                        forward,
                        left: 0.0,
                        angular,
                    },
                )),
            }),
            kick_speed: None,
            kick_angle: None,
            dribbler_speed: None,
        }],
    }
    .encode_to_vec()
}

#[test]
fn conventions_hold_in_grsim() {
    if let Some(out) = run_inside("inner_conventions") {
        println!("{out}");
    }
}

#[test]
#[ignore = "runs inside the namespace conventions_hold_in_grsim makes"]
fn inner_conventions() {
    if std::env::var_os(INNER).is_none() {
        println!("skipped: only inside the namespace of conventions_hold_in_grsim");
        return;
    }
    let _grsim = Grsim::start();
    let mut eyes = Eyes::open();
    // Everyone seen and at rest.
    let mut model = eyes.next();
    eyes.watch(1.0, |m| model = m.clone());
    assert_eq!(model.ours.len(), 6, "blue robots: {:?}", model.ours);
    assert_eq!(
        model.opponents.len(),
        6,
        "yellow robots: {:?}",
        model.opponents
    );
    // Blue starts in the -x half (and, with no referee, defends the -x goal: `play`
    // attacks +x as blue, -x as yellow).
    assert!(
        model.ours.iter().all(|r| r.position.x < 0.0),
        "{:?}",
        model.ours
    );
    assert!(model.opponents.iter().all(|r| r.position.x > 0.0));
    let robot = model
        .ours
        .iter()
        .max_by(|a, b| a.position.x.total_cmp(&b.position.x))
        .unwrap();
    let id = robot.id.number;
    let (start, heading) = (robot.position, robot.heading.expect("a heading"));
    let out = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
    let control = "127.0.0.1:10301";
    // Forward at 1 m/s for 1 s, then stop: about 1 m along the heading.
    eyes.watch(1.0, |_| {
        out.send_to(&command(id as u32, 1.0, 0.0), control).unwrap();
    });
    eyes.watch(1.0, |_| {
        out.send_to(&command(id as u32, 0.0, 0.0), control).unwrap();
    });
    let model = eyes.next();
    let moved = model.robot(id).unwrap().position - start;
    let along = moved.dot(&Vec2::new(heading.cos(), heading.sin()));
    println!("forward 1 m/s for 1 s: {along:.0} mm along the heading, {moved:?}");
    assert!(
        (700.0..1300.0).contains(&along),
        "{along} mm along, {moved:?}"
    );
    assert!(moved.norm() - along.abs() < 150.0, "sideways: {moved:?}");
    // A positive angular command turns counter-clockwise.
    let before = model.robot(id).unwrap().heading.unwrap();
    eyes.watch(0.5, |_| {
        out.send_to(&command(id as u32, 0.0, 2.0), control).unwrap();
    });
    eyes.watch(0.5, |_| {
        out.send_to(&command(id as u32, 0.0, 0.0), control).unwrap();
    });
    let after = eyes.next().robot(id).unwrap().heading.unwrap();
    let turned = (after - before + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
        - std::f64::consts::PI;
    println!("angular +2 rad/s for 0.5 s: turned {turned:.2} rad");
    assert!(turned > 0.5, "turned {turned} rad");
}

/// A referee of the least kind, as the test's own thread: the goals grSim's vision shows
/// (the whole ball past a goal line between the posts, counted at once), and a ball that left the field, or has
/// not moved 50 mm for 5 s (the 1997 rules' stuck ball, sooner), put back on the centre
/// spot (grSim leaves it where it stopped). Stops when `stop` is set.
fn referee(stop: std::sync::Arc<std::sync::atomic::AtomicBool>) -> [u32; 2] {
    use ssl::proto;
    let socket = ssl::net::receiver("224.5.23.2:10020".parse().unwrap(), None).unwrap();
    let out = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
    let (half_length, half_width, half_goal) = (4500.0, 3000.0, 500.0);
    let mut goals = [0u32; 2];
    let mut buf = vec![0; 65_536];
    let mut out_since: Option<Instant> = None;
    let mut still: Option<(f32, f32, Instant)> = None;
    while !stop.load(std::sync::atomic::Ordering::Relaxed) {
        let Some((len, _)) =
            ssl::net::receive(&socket, &mut buf, Duration::from_millis(100)).unwrap()
        else {
            continue;
        };
        let packet = proto::SslWrapperPacket::decode(&buf[..len]).unwrap();
        let Some(ball) = packet.detection.and_then(|d| d.balls.first().copied()) else {
            continue;
        };
        let outside = ball.x.abs() > half_length + 30.0 || ball.y.abs() > half_width + 30.0;
        // The whole ball over a goal line between the posts: a goal at once (a hard
        // shot bounces off grSim's goal wall and out again within half a second).
        let in_goal = ball.x.abs() > half_length + 22.0 && ball.y.abs() < half_goal;
        let (x0, y0, since_still) = *still.get_or_insert((ball.x, ball.y, Instant::now()));
        if (ball.x - x0).hypot(ball.y - y0) > 50.0 {
            still = None;
        }
        let stuck = still.is_some() && since_still.elapsed() > Duration::from_secs(5);
        if !outside && !stuck && !in_goal {
            out_since = None;
            continue;
        }
        let since = *out_since.get_or_insert_with(Instant::now);
        // Give a ball out of play a moment to settle before placing it.
        if outside && !in_goal && since.elapsed() < Duration::from_millis(500) {
            continue;
        }
        still = None;
        if in_goal {
            // Blue defends -x: a ball in the +x goal is blue's goal.
            goals[usize::from(ball.x < 0.0)] += 1;
        }
        let command = proto::SimulatorCommand {
            control: Some(proto::SimulatorControl {
                teleport_ball: Some(proto::TeleportBall {
                    x: Some(0.0),
                    y: Some(0.0),
                    z: Some(0.0),
                    vx: Some(0.0),
                    vy: Some(0.0),
                    vz: Some(0.0),
                    ..Default::default()
                }),
                ..Default::default()
            }),
            ..Default::default()
        };
        out.send_to(&command.encode_to_vec(), "127.0.0.1:10300")
            .unwrap();
        out_since = None;
        std::thread::sleep(Duration::from_millis(200));
    }
    goals
}

#[test]
fn play_tracks_its_robots_moves_and_scores_in_grsim() {
    let Some(out) = run_inside("inner_play") else {
        return;
    };
    println!("{out}");
}

#[test]
#[ignore = "runs inside the namespace play_tracks_its_robots_moves_and_scores_in_grsim makes"]
fn inner_play() {
    if std::env::var_os(INNER).is_none() {
        println!("skipped: only inside the namespace of play_tracks_its_robots_...");
        return;
    }
    let _grsim = Grsim::start();
    std::thread::sleep(Duration::from_millis(500));
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let referee = {
        let stop = stop.clone();
        std::thread::spawn(move || referee(stop))
    };
    // grSim's own robots stand still (nobody commands them).
    let out = Command::new(env!("CARGO_BIN_EXE_robosoccer"))
        .args([
            "play",
            "--team",
            "blue",
            "--vision",
            "224.5.23.2:10020",
            "--simulator",
            "ssl-sim",
            "--commands",
            "127.0.0.1:10301",
            "--duration",
            "60",
            "--json",
        ])
        .output()
        .unwrap();
    stop.store(true, std::sync::atomic::Ordering::Relaxed);
    let goals = referee.join().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: Value = serde_json::from_slice(&out.stdout).unwrap();
    println!("{report}\ngoals by the test's referee (blue-yellow): {goals:?}");
    assert_eq!(report["field"], "ssl-b", "{report}");
    let frames = report["frames_played"].as_u64().unwrap();
    assert!(frames > 60 * 55, "{report}");
    let seen: Vec<u64> = report["own_robot_frames"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_u64().unwrap())
        .collect();
    assert_eq!(seen.len(), 6, "{report}");
    for (n, s) in seen.iter().enumerate() {
        assert!(
            *s as f64 >= 0.99 * frames as f64,
            "robot {n} in {s} of {frames} frames"
        );
    }
    assert!(
        report["own_travel_mm"].as_f64().unwrap() > 5000.0,
        "{report}"
    );
    assert!(goals[0] >= 1, "no goal in 60 s: {report}");
    assert_eq!(goals[1], 0, "an own goal: {report}");
}
