//! The web viewer in a real browser: headless Chromium, driven through the Chrome
//! DevTools protocol over its websocket, loads the page of `robosoccer match --view` and
//! of `robosoccer view FILE`, and the test checks what the page shows against what the
//! server reports. Chromium comes from Debian's `chromium` package (`.ci/run` installs
//! it); where it is missing the browser tests say so and pass, except under CI.

use serde_json::{json, Value};
use std::io::{BufRead, BufReader, Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};
use tungstenite::{Message, WebSocket};

/// Kills the process when the test ends, however it ends.
struct Killed(Child);

impl Drop for Killed {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// A child killed with every process under it when dropped: `script` runs the match in
/// a session of its own, which killing `script` alone would leave running (and, its
/// terminal gone, spinning) after the test.
struct KilledTree(Child);

/// The processes whose parent is `pid`, from /proc.
fn children_of(pid: u32) -> Vec<u32> {
    let Ok(entries) = std::fs::read_dir("/proc") else {
        return Vec::new();
    };
    entries
        .filter_map(|e| e.ok()?.file_name().to_str()?.parse::<u32>().ok())
        .filter(|child| {
            std::fs::read_to_string(format!("/proc/{child}/stat"))
                .ok()
                .and_then(|stat| {
                    // "pid (name) state ppid ...": the name may hold spaces.
                    let rest = &stat[stat.rfind(')')? + 1..];
                    rest.split_whitespace().nth(1)?.parse::<u32>().ok()
                })
                == Some(pid)
        })
        .collect()
}

impl Drop for KilledTree {
    fn drop(&mut self) {
        let mut tree = vec![self.0.id()];
        let mut i = 0;
        while i < tree.len() {
            let more = children_of(tree[i]);
            tree.extend(more);
            i += 1;
        }
        let pids: Vec<String> = tree.iter().map(u32::to_string).collect();
        let _ = Command::new("sh")
            .args(["-c", &format!("kill -KILL {} 2>/dev/null", pids.join(" "))])
            .status();
        let _ = self.0.wait();
    }
}

/// The first line of `reader` that contains `marker`, within `timeout`; the rest of the
/// stream is drained in the background.
fn line_with(
    reader: impl Read + Send + 'static,
    marker: &'static str,
    timeout: Duration,
) -> String {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let mut sent = false;
        for line in BufReader::new(reader).lines().map_while(Result::ok) {
            if !sent && line.contains(marker) {
                let _ = tx.send(line);
                sent = true;
            }
        }
    });
    rx.recv_timeout(timeout)
        .unwrap_or_else(|_| panic!("no line with {marker:?} within {timeout:?}"))
}

/// `robosoccer ARGS`, which prints `viewer: http://ADDR/`; returns the process and ADDR.
fn serve(args: &[&str]) -> (Killed, SocketAddr) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_robosoccer"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let stdout = child.stdout.take().unwrap();
    let child = Killed(child);
    let line = line_with(stdout, "viewer: http://", Duration::from_secs(60));
    let addr = line
        .trim_start_matches("viewer: http://")
        .split('/')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    (child, addr)
}

fn chromium() -> Option<PathBuf> {
    if let Some(path) = std::env::var_os("ROBOSOCCER_CHROMIUM") {
        return Some(path.into());
    }
    let path = std::env::var_os("PATH")?;
    for dir in std::env::split_paths(&path) {
        for name in ["chromium", "chromium-browser", "google-chrome"] {
            let candidate = dir.join(name);
            if candidate.is_file() {
                return Some(candidate);
            }
        }
    }
    None
}

/// Chromium, headless, with its DevTools endpoint; `None` (test passes with a note)
/// where there is no Chromium, except under CI, which installs it.
fn browser() -> Option<(Killed, Cdp, tempdir::Dir)> {
    let Some(program) = chromium() else {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI must have Chromium (.ci/run installs Debian's chromium)"
        );
        eprintln!("no chromium on this machine: the browser test is skipped");
        return None;
    };
    let profile = tempdir::Dir::new("chromium-profile");
    let mut child = Command::new(program)
        .args([
            "--headless=new",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-dev-shm-usage",
            "--no-first-run",
            "--hide-scrollbars",
            "--window-size=1400,900",
            "--remote-debugging-address=127.0.0.1",
            "--remote-debugging-port=0",
        ])
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .arg("about:blank")
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let stderr = child.stderr.take().unwrap();
    let child = Killed(child);
    let line = line_with(stderr, "DevTools listening on ", Duration::from_secs(60));
    let url = line
        .split("DevTools listening on ")
        .nth(1)
        .unwrap()
        .trim()
        .to_string();
    Some((child, Cdp::connect(&url), profile))
}

mod tempdir {
    use std::path::{Path, PathBuf};

    /// A directory under the target directory, removed at the end.
    pub struct Dir(PathBuf);

    impl Dir {
        pub fn new(name: &str) -> Dir {
            let path = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!(
                "{name}-{}-{:?}",
                std::process::id(),
                std::thread::current().id()
            ));
            let _ = std::fs::remove_dir_all(&path);
            std::fs::create_dir_all(&path).unwrap();
            Dir(path)
        }

        pub fn path(&self) -> &Path {
            &self.0
        }
    }

    impl Drop for Dir {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

/// A Chrome DevTools protocol client over the browser's websocket, attached to one page.
struct Cdp {
    socket: WebSocket<TcpStream>,
    next_id: u64,
    session: Option<String>,
}

impl Cdp {
    fn connect(url: &str) -> Cdp {
        let host = url.trim_start_matches("ws://").split('/').next().unwrap();
        let stream = TcpStream::connect(host).unwrap();
        stream
            .set_read_timeout(Some(Duration::from_secs(60)))
            .unwrap();
        let (socket, _) = tungstenite::client(url, stream).unwrap();
        Cdp {
            socket,
            next_id: 1,
            session: None,
        }
    }

    fn call(&mut self, method: &str, params: Value) -> Value {
        let id = self.next_id;
        self.next_id += 1;
        let mut message = json!({ "id": id, "method": method, "params": params });
        if let Some(session) = &self.session {
            message["sessionId"] = json!(session);
        }
        self.socket
            .send(Message::Text(message.to_string().into()))
            .unwrap();
        loop {
            let Message::Text(text) = self.socket.read().unwrap() else {
                continue;
            };
            let reply: Value = serde_json::from_str(text.as_str()).unwrap();
            if reply["id"] == json!(id) {
                assert!(reply.get("error").is_none(), "{method}: {reply}");
                return reply["result"].clone();
            }
        }
    }

    /// Opens `url` in a new page and talks to that page from now on.
    fn open(&mut self, url: &str) {
        let target = self.call("Target.createTarget", json!({ "url": url }));
        let attached = self.call(
            "Target.attachToTarget",
            json!({ "targetId": target["targetId"], "flatten": true }),
        );
        self.session = Some(attached["sessionId"].as_str().unwrap().to_string());
        self.call(
            "Emulation.setDeviceMetricsOverride",
            json!({ "width": 1400, "height": 900, "deviceScaleFactor": 1, "mobile": false }),
        );
    }

    /// The value of a JavaScript expression in the page.
    fn eval(&mut self, expression: &str) -> Value {
        let result = self.call(
            "Runtime.evaluate",
            json!({ "expression": expression, "returnByValue": true }),
        );
        assert!(
            result.get("exceptionDetails").is_none(),
            "{expression}: {result}"
        );
        result["result"]["value"].clone()
    }

    /// Waits for a JavaScript expression to be true.
    fn wait_for(&mut self, expression: &str, timeout: Duration) {
        let deadline = Instant::now() + timeout;
        while self.eval(expression) != json!(true) {
            assert!(
                Instant::now() < deadline,
                "timed out waiting for {expression}"
            );
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    /// A real mouse click in the middle of the element `selector`.
    fn click(&mut self, selector: &str) {
        let rect = self.eval(&format!(
            "(() => {{ const r = document.querySelector({selector:?}).getBoundingClientRect(); \
             return [r.x + r.width / 2, r.y + r.height / 2]; }})()"
        ));
        self.click_at(rect[0].as_f64().unwrap(), rect[1].as_f64().unwrap());
    }

    /// A real mouse click at page coordinates `(x, y)`.
    fn click_at(&mut self, x: f64, y: f64) {
        for kind in ["mousePressed", "mouseReleased"] {
            self.call(
                "Input.dispatchMouseEvent",
                json!({ "type": kind, "x": x, "y": y, "button": "left", "clickCount": 1 }),
            );
        }
    }

    fn screenshot(&mut self, path: &Path) -> Vec<u8> {
        use base64::Engine;
        let shot = self.call("Page.captureScreenshot", json!({ "format": "png" }));
        let png = base64::engine::general_purpose::STANDARD
            .decode(shot["data"].as_str().unwrap())
            .unwrap();
        std::fs::write(path, &png).unwrap();
        png
    }
}

/// Plays seed 3 of cmunited against idle for `duration` seconds, recorded to `path` (and
/// as an SSL log to `ssl_log`).
fn record(duration: &str, path: &Path, ssl_log: Option<&Path>) {
    let mut command = Command::new(env!("CARGO_BIN_EXE_robosoccer"));
    command
        .args([
            "match", "--home", "cmunited", "--away", "idle", "--seed", "3",
        ])
        .args(["--duration", duration, "--record"])
        .arg(path)
        .stdout(Stdio::null());
    if let Some(log) = ssl_log {
        command.arg("--log").arg(log);
    }
    assert!(command.status().unwrap().success());
}

/// A websocket client of the viewer at `addr`, and the scene it was sent first.
fn watch(addr: SocketAddr) -> (WebSocket<TcpStream>, Value) {
    let stream = TcpStream::connect(addr).unwrap();
    stream
        .set_read_timeout(Some(Duration::from_secs(10)))
        .unwrap();
    let (mut socket, _) = tungstenite::client(format!("ws://{addr}/ws"), stream).unwrap();
    let Message::Text(scene) = socket.read().unwrap() else {
        panic!("no scene")
    };
    let scene = serde_json::from_str(scene.as_str()).unwrap();
    (socket, scene)
}

/// GET `path` from the viewer: whether it answered 200, and the body.
fn http_get(addr: SocketAddr, path: &str) -> (bool, Vec<u8>) {
    let mut stream = TcpStream::connect(addr).unwrap();
    stream
        .set_read_timeout(Some(Duration::from_secs(10)))
        .unwrap();
    write!(
        stream,
        "GET {path} HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n\r\n"
    )
    .unwrap();
    let mut response = Vec::new();
    stream.read_to_end(&mut response).unwrap();
    let split = response
        .windows(4)
        .position(|w| w == b"\r\n\r\n")
        .map_or(response.len(), |i| i + 4);
    (
        response.starts_with(b"HTTP/1.1 200"),
        response[split..].to_vec(),
    )
}

/// The server's newest frame, over plain HTTP (waiting for the first one).
fn server_frame(addr: SocketAddr) -> Value {
    let deadline = Instant::now() + Duration::from_secs(10);
    loop {
        let (ok, body) = http_get(addr, "/frame.json");
        if ok {
            return serde_json::from_slice(&body).unwrap();
        }
        let body = String::from_utf8_lossy(&body);
        assert!(Instant::now() < deadline, "no frame: {body}");
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// The colour the page paints at canvas pixel `(x, y)`.
fn pixel(cdp: &mut Cdp, x: f64, y: f64) -> [i64; 3] {
    let v = cdp.eval(&format!(
        "Array.from(document.getElementById('field').getContext('2d')\
         .getImageData({}, {}, 1, 1).data)",
        x.round(),
        y.round()
    ));
    [0, 1, 2].map(|i| v[i].as_i64().unwrap())
}

fn near(a: [i64; 3], b: [i64; 3]) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 12)
}

const BLUE: [i64; 3] = [0x2f, 0x6d, 0xf6];
const YELLOW: [i64; 3] = [0xf2, 0xd2, 0x1b];
const BALL: [i64; 3] = [0xff, 0x8c, 0x00];

/// Field millimetres to canvas pixels, by the page's transform.
fn to_canvas(transform: &Value, x: f64, y: f64) -> (f64, f64) {
    let s = transform["scale"].as_f64().unwrap();
    (
        transform["cx"].as_f64().unwrap() + x * s,
        transform["cy"].as_f64().unwrap() - y * s,
    )
}

fn clock_seconds(text: &str) -> f64 {
    let (m, s) = text.split_once(':').unwrap();
    m.parse::<f64>().unwrap() * 60.0 + s.parse::<f64>().unwrap()
}

#[test]
fn the_live_page_follows_the_match_draws_the_robots_where_they_are_and_pauses() {
    let Some((_browser, mut cdp, _profile)) = browser() else {
        return;
    };
    let (_game, addr) = serve(&[
        "match",
        "--home",
        "cmunited",
        "--away",
        "idle",
        "--seed",
        "3",
        "--duration",
        "300",
        "--view",
        "127.0.0.1:0",
    ]);
    cdp.open(&format!("http://{addr}/"));
    cdp.wait_for(
        "!!window.robosoccerViewer && robosoccerViewer.framesReceived > 10",
        Duration::from_secs(30),
    );
    assert_eq!(
        cdp.eval("document.getElementById('status').textContent"),
        "connected"
    );
    assert_eq!(
        cdp.eval("document.getElementById('blue-name').textContent"),
        "cmunited"
    );

    // Faster, from the page's own control; the clock must run at about 8x.
    cdp.eval(
        "(() => { const s = document.getElementById('speed'); s.value = '8'; \
         s.dispatchEvent(new Event('change')); })()",
    );
    cdp.wait_for(
        "robosoccerViewer.frame.speed === 8",
        Duration::from_secs(10),
    );
    let clock = |cdp: &mut Cdp| {
        clock_seconds(
            cdp.eval("document.getElementById('clock').textContent")
                .as_str()
                .unwrap(),
        )
    };
    let before = clock(&mut cdp);
    std::thread::sleep(Duration::from_secs(2));
    let after = clock(&mut cdp);
    assert!(
        after - before > 8.0,
        "the page's clock went {before} -> {after} in 2 s at 8x"
    );
    // The page's clock is the server's, within the time a frame takes to arrive.
    let page_t = cdp.eval("robosoccerViewer.frame.t").as_f64().unwrap();
    let server_t = server_frame(addr)["t"].as_f64().unwrap();
    assert!(
        (server_t - page_t).abs() < 1.0,
        "page {page_t} s, server {server_t} s"
    );

    // A goal: the page's score changes and says what the server says.
    cdp.wait_for(
        "document.getElementById('score').textContent !== '0 : 0'",
        Duration::from_secs(60),
    );
    cdp.click("#pause");
    cdp.wait_for(
        "robosoccerViewer.frame.paused === true",
        Duration::from_secs(10),
    );
    let server = server_frame(addr);
    assert_eq!(server["paused"], json!(true));
    let score = format!("{} : {}", server["score"][0], server["score"][1]);
    assert_ne!(score, "0 : 0");
    assert_eq!(
        cdp.eval("document.getElementById('score').textContent"),
        score.as_str()
    );
    assert_eq!(
        cdp.eval("robosoccerViewer.frame.t").as_f64(),
        server["t"].as_f64()
    );

    // Paused: time stands still, in the page and in the match.
    let clock_paused = cdp.eval("document.getElementById('clock').textContent");
    std::thread::sleep(Duration::from_millis(1500));
    assert_eq!(
        cdp.eval("document.getElementById('clock').textContent"),
        clock_paused
    );
    assert_eq!(server_frame(addr)["t"], server["t"]);

    // Every robot is drawn where the server says it is, in its team's colour.
    cdp.eval("robosoccerViewer.layers.roles = false; 0");
    cdp.eval("window.dispatchEvent(new Event('resize')); 0");
    std::thread::sleep(Duration::from_millis(300));
    let transform = cdp.eval("robosoccerViewer.transform");
    let robots = server["robots"].as_array().unwrap();
    assert_eq!(robots.len(), 10);
    for robot in robots {
        let (x, y) = to_canvas(
            &transform,
            robot["x"].as_f64().unwrap(),
            robot["y"].as_f64().unwrap(),
        );
        let want = if robot["team"] == "blue" {
            BLUE
        } else {
            YELLOW
        };
        let seen = pixel(&mut cdp, x, y);
        assert!(
            near(seen, want),
            "robot {robot} at ({x:.0}, {y:.0}) is drawn {seen:?}"
        );
    }
    let ball = &server["ball"];
    let (x, y) = to_canvas(
        &transform,
        ball[0].as_f64().unwrap(),
        ball[1].as_f64().unwrap(),
    );
    assert!(
        near(pixel(&mut cdp, x, y), BALL),
        "ball at ({x:.0}, {y:.0})"
    );

    // A click on a blue robot spells out what it thinks.
    let keeper = robots
        .iter()
        .find(|r| r["team"] == "blue" && r["id"] == json!(0))
        .unwrap();
    let (x, y) = to_canvas(
        &transform,
        keeper["x"].as_f64().unwrap(),
        keeper["y"].as_f64().unwrap(),
    );
    let origin = cdp.eval(
        "(() => { const r = document.getElementById('field').getBoundingClientRect(); \
         return [r.left, r.top]; })()",
    );
    let ratio = transform["ratio"].as_f64().unwrap();
    cdp.click_at(
        origin[0].as_f64().unwrap() + x / ratio,
        origin[1].as_f64().unwrap() + y / ratio,
    );
    cdp.wait_for(
        "!document.getElementById('robot-box').hidden",
        Duration::from_secs(5),
    );
    assert_eq!(
        cdp.eval("document.getElementById('robot-title').textContent"),
        "blue 0"
    );
    let details = cdp.eval("document.getElementById('robot-details').textContent");
    assert!(
        details.as_str().unwrap().contains("goalkeeper"),
        "{details}"
    );

    // Step one frame: one frame period later, still paused.
    cdp.eval("robosoccerViewer.layers.roles = true; 0");
    cdp.click("#step");
    cdp.wait_for(
        &format!("robosoccerViewer.frame.t > {}", server["t"]),
        Duration::from_secs(10),
    );
    let stepped = server_frame(addr);
    let dt = stepped["t"].as_f64().unwrap() - server["t"].as_f64().unwrap();
    assert!(
        (dt - 1.0 / 30.0).abs() < 1e-6,
        "a step is one frame, not {dt} s"
    );
    assert_eq!(stepped["paused"], json!(true));

    assert_eq!(cdp.eval("robosoccerViewer.errors"), json!([]));
    let shot = Path::new(env!("CARGO_TARGET_TMPDIR")).join("viewer.png");
    let png = cdp.screenshot(&shot);
    let image = image::load_from_memory(&png).unwrap();
    assert_eq!((image.width(), image.height()), (1400, 900));
    eprintln!("screenshot: {}", shot.display());
}

#[test]
fn a_replay_seeks_to_a_goal_and_shows_the_ball_in_the_goal() {
    let Some((_browser, mut cdp, _profile)) = browser() else {
        return;
    };
    let dir = tempdir::Dir::new("replay");
    let log = dir.path().join("match.jsonl");
    record("60", &log, None);
    let (viewer, addr) = serve(&["view", log.to_str().unwrap(), "--addr", "127.0.0.1:0"]);
    cdp.open(&format!("http://{addr}/"));
    cdp.wait_for(
        "!!window.robosoccerViewer && robosoccerViewer.framesReceived > 0 \
         && !!document.querySelector('#jumps button[data-kind=goal]')",
        Duration::from_secs(30),
    );
    assert_eq!(
        cdp.eval("document.getElementById('timeline-box').hidden"),
        json!(false)
    );
    cdp.click("#pause");
    cdp.wait_for(
        "robosoccerViewer.frame.paused === true",
        Duration::from_secs(10),
    );
    let goal_t = cdp
        .eval("Number(document.querySelector('#jumps button[data-kind=goal]').dataset.t)")
        .as_f64()
        .unwrap();
    cdp.click("#jumps button[data-kind=goal]");
    cdp.wait_for(
        &format!(
            "Math.abs(robosoccerViewer.frame.t - {goal_t}) < 1e-6 && \
             robosoccerViewer.drawn && robosoccerViewer.drawn.t === robosoccerViewer.frame.t"
        ),
        Duration::from_secs(10),
    );
    let scene = cdp.eval("robosoccerViewer.scene.field");
    let (half_length, half_goal) = (
        scene["length"].as_f64().unwrap() / 2.0,
        scene["goal_width"].as_f64().unwrap() / 2.0,
    );
    let ball = cdp.eval("robosoccerViewer.drawn.ball");
    let (x, y) = (ball["x"].as_f64().unwrap(), ball["y"].as_f64().unwrap());
    assert!(
        x.abs() > half_length && y.abs() < half_goal,
        "at the goal ({goal_t} s) the ball is drawn at ({x:.0}, {y:.0})"
    );
    let seen = pixel(
        &mut cdp,
        ball["px"].as_f64().unwrap(),
        ball["py"].as_f64().unwrap(),
    );
    assert!(near(seen, BALL), "the ball's pixel is {seen:?}");
    let shot = Path::new(env!("CARGO_TARGET_TMPDIR")).join("viewer-goal.png");
    cdp.screenshot(&shot);
    eprintln!("screenshot: {}", shot.display());
    // The score in the page is the recording's at that moment.
    assert_ne!(
        cdp.eval("document.getElementById('score').textContent"),
        "0 : 0"
    );

    // The server goes away: the page says so, and finds it again when it is back.
    drop(viewer);
    cdp.wait_for(
        "document.getElementById('status').className.includes('lost') && \
         document.getElementById('status').textContent.includes('lost')",
        Duration::from_secs(10),
    );
    let received = cdp
        .eval("robosoccerViewer.framesReceived")
        .as_u64()
        .unwrap();
    let (_again, _) = serve(&["view", log.to_str().unwrap(), "--addr", &addr.to_string()]);
    cdp.wait_for(
        &format!(
            "document.getElementById('status').textContent === 'connected' && \
             robosoccerViewer.framesReceived > {received}"
        ),
        Duration::from_secs(20),
    );
}

/// Our match log and an SSL log of the same match both replay, without a browser.
#[test]
fn recordings_and_ssl_logs_replay_with_their_events() {
    let dir = tempdir::Dir::new("recordings");
    let ours = dir.path().join("match.jsonl");
    let ssl = dir.path().join("match.log");
    record("40", &ours, Some(&ssl));
    // One scene line and a line per frame (30 Hz).
    let text = std::fs::read_to_string(&ours).unwrap();
    assert_eq!(text.lines().count(), 1 + 40 * 30);
    // The same seed records the same match, byte for byte.
    let again = dir.path().join("again.jsonl");
    record("40", &again, None);
    assert!(std::fs::read(&again).unwrap() == text.as_bytes());
    for (file, source_goals) in [(&ours, true), (&ssl, false)] {
        let (_viewer, addr) = serve(&[
            "view",
            file.to_str().unwrap(),
            "--addr",
            "127.0.0.1:0",
            "--speed",
            "4",
        ]);
        let (mut socket, scene) = watch(addr);
        assert_eq!(scene["source"], "replay");
        assert_eq!(
            scene["teams"],
            json!(["cmunited", "idle"]),
            "{}",
            file.display()
        );
        let events = scene["timeline"]["events"].as_array().unwrap();
        let goals = events.iter().filter(|e| e["kind"] == "goal").count();
        assert!(goals >= 1, "{}: {events:?}", file.display());
        if source_goals {
            // Our log knows the team's decisions and the passes too.
            assert!(events.iter().any(|e| e["kind"] == "kickoff"));
        }
        let Message::Text(frame) = socket.read().unwrap() else {
            panic!("no frame")
        };
        let frame: Value = serde_json::from_str(frame.as_str()).unwrap();
        assert_eq!(frame["type"], "frame");
        assert_eq!(frame["speed"].as_f64(), Some(4.0));
        assert_eq!(
            frame["robots"].as_array().unwrap().len(),
            10,
            "{}",
            file.display()
        );
        // Seek near the end: the score there is the match's.
        let end = scene["timeline"]["end"].as_f64().unwrap();
        socket
            .send(Message::Text(
                json!({"type": "seek", "t": end}).to_string().into(),
            ))
            .unwrap();
        let deadline = Instant::now() + Duration::from_secs(10);
        loop {
            assert!(Instant::now() < deadline, "no frame at the end");
            let Ok(Message::Text(m)) = socket.read() else {
                continue;
            };
            let m: Value = serde_json::from_str(m.as_str()).unwrap();
            if m["t"].as_f64().is_some_and(|t| (t - end).abs() < 1e-6) {
                assert!(m["score"][0].as_u64().unwrap() as usize >= goals.min(1));
                break;
            }
        }
    }
    // A speed the page does not offer: refused.
    let out = Command::new(env!("CARGO_BIN_EXE_robosoccer"))
        .args(["view", ours.to_str().unwrap(), "--speed", "100"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    // Not a recording: one clear line, exit 2.
    let bad = dir.path().join("bad.jsonl");
    std::fs::write(&bad, "{\"type\":\"scene\"}\nhello\n").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_robosoccer"))
        .args(["view", bad.to_str().unwrap(), "--addr", "127.0.0.1:0"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.starts_with("error: ") && stderr.contains("line 1"),
        "{stderr}"
    );
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
}

fn robot(frame: &Value, team: &str, id: u64) -> (f64, f64, f64) {
    let r = frame["robots"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["team"] == team && r["id"] == json!(id))
        .unwrap();
    (
        r["x"].as_f64().unwrap(),
        r["y"].as_f64().unwrap(),
        r["heading"].as_f64().unwrap(),
    )
}

fn moved(a: (f64, f64, f64), b: (f64, f64, f64)) -> f64 {
    (b.0 - a.0).hypot(b.1 - a.1)
}

/// Waits until the match's clock has run `seconds` past `frame`'s.
fn frame_after(addr: SocketAddr, frame: &Value, seconds: f64) -> Value {
    let t0 = frame["t"].as_f64().unwrap();
    let deadline = Instant::now() + Duration::from_secs_f64(seconds * 3.0 + 10.0);
    loop {
        let f = server_frame(addr);
        if f["t"].as_f64().unwrap() >= t0 + seconds {
            return f;
        }
        assert!(Instant::now() < deadline, "the match stopped at {}", f["t"]);
        std::thread::sleep(Duration::from_millis(50));
    }
}

#[test]
fn the_joystick_in_the_page_drives_one_home_robot_and_the_rest_play_on() {
    let (_game, addr) = serve(&[
        "match",
        "--home",
        "cmunited",
        "--away",
        "idle",
        "--seed",
        "3",
        "--duration",
        "60",
        "--view",
        "127.0.0.1:0",
        "--drive",
        "3",
    ]);
    let (mut socket, scene) = watch(addr);
    assert_eq!(scene["driven"], json!({"team": "blue", "number": 3}));
    // Nobody at the keys: robot 3 stands while its teammates play.
    let start = server_frame(addr);
    let idle = frame_after(addr, &start, 1.5);
    assert!(moved(robot(&start, "blue", 3), robot(&idle, "blue", 3)) < 30.0);
    let others = (1..5)
        .filter(|&n| n != 3)
        .map(|n| moved(robot(&start, "blue", n), robot(&idle, "blue", n)))
        .fold(0.0, f64::max);
    assert!(
        others > 100.0,
        "the rest of the team stood still ({others:.0} mm)"
    );
    // Up arrow held for 1.5 s: it drives forward along its heading.
    let drive = |socket: &mut WebSocket<TcpStream>, forward: f64, turn: f64, seconds: f64| {
        let until = Instant::now() + Duration::from_secs_f64(seconds);
        while Instant::now() < until {
            let control = json!({"type": "drive", "forward": forward, "turn": turn});
            socket
                .send(Message::Text(control.to_string().into()))
                .unwrap();
            std::thread::sleep(Duration::from_millis(100));
        }
    };
    let before = robot(&server_frame(addr), "blue", 3);
    drive(&mut socket, 1.0, 0.0, 1.5);
    let after = robot(&server_frame(addr), "blue", 3);
    let along = (after.0 - before.0) * before.2.cos() + (after.1 - before.1) * before.2.sin();
    assert!(
        along > 300.0,
        "forward for 1.5 s drove {along:.0} mm along the heading"
    );
    // Left arrow: it turns counter-clockwise.
    drive(&mut socket, 0.0, 1.0, 0.5);
    let turned = robot(&server_frame(addr), "blue", 3);
    let dh = field::normalize_angle(turned.2 - after.2);
    assert!(dh > 0.5, "turning left for 0.5 s turned {dh:.2} rad");
}

/// The terminal's arrow keys (crossterm), through a pseudo-terminal made by `script`.
#[test]
fn the_joystick_in_the_terminal_drives_too() {
    if Command::new("script").arg("--version").output().is_err() {
        eprintln!("no `script` on this machine: the terminal joystick test is skipped");
        return;
    }
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let command = format!(
        "{} match --home cmunited --away idle --seed 3 --duration 60 --drive 3 \
         --view 127.0.0.1:{port}",
        env!("CARGO_BIN_EXE_robosoccer")
    );
    let mut child = Command::new("script")
        .args(["-qfec", &command, "/dev/null"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut keys = child.stdin.take().unwrap();
    let stdout = child.stdout.take().unwrap();
    let _child = KilledTree(child);
    line_with(stdout, "viewer: http://", Duration::from_secs(60));
    let addr = SocketAddr::from(([127, 0, 0, 1], port));
    // Let raw mode settle, then hold the up arrow (a terminal repeats a held key).
    std::thread::sleep(Duration::from_millis(500));
    let before = robot(&server_frame(addr), "blue", 3);
    let until = Instant::now() + Duration::from_millis(1500);
    while Instant::now() < until {
        keys.write_all(b"\x1b[A").unwrap();
        keys.flush().unwrap();
        std::thread::sleep(Duration::from_millis(60));
    }
    let after = robot(&server_frame(addr), "blue", 3);
    let along = (after.0 - before.0) * before.2.cos() + (after.1 - before.1) * before.2.sin();
    assert!(
        along > 300.0,
        "the up arrow drove {along:.0} mm along the heading"
    );
    // q leaves the match: the report follows and the viewer lingers.
    keys.write_all(b"q").unwrap();
    keys.flush().unwrap();
}

/// `camera` perception: the camera's top view is served for the page to draw under the
/// field, and the frames carry what vision saw.
#[test]
fn in_camera_mode_the_camera_frame_and_the_detections_are_served() {
    let (_game, addr) = serve(&[
        "match",
        "--home",
        "cmunited",
        "--away",
        "chaser",
        "--perception",
        "camera",
        "--duration",
        "30",
        "--view",
        "127.0.0.1:0",
    ]);
    let frame = frame_after(addr, &json!({"t": 0.0}), 0.5);
    let detections = &frame["detections"];
    assert!(
        detections["robots"].as_array().unwrap().len() >= 8,
        "vision saw {detections}"
    );
    assert!(frame["camera"].as_u64().is_some());
    let (ok, png) = http_get(addr, "/camera.png");
    assert!(ok);
    let image = image::load_from_memory(&png).unwrap();
    // The top view of the field, the goals and a margin, 640 pixels wide.
    assert_eq!(image.width(), 640);
    let extent = (2740.0 + 2.0 * 180.0 + 200.0) / (1525.0 + 200.0);
    let aspect = image.width() as f64 / image.height() as f64;
    assert!((aspect - extent).abs() < 0.01, "aspect {aspect}");
    // The middle of the field is mostly green grass in the camera's view.
    let rgb = image.to_rgb8();
    let (h, mut sum, mut n) = (rgb.height(), [0.0f64; 3], 0.0);
    for x in 100..540 {
        for y in h / 2 - 100..h / 2 + 100 {
            let p = rgb.get_pixel(x, y).0;
            for c in 0..3 {
                sum[c] += p[c] as f64;
            }
            n += 1.0;
        }
    }
    let mean = sum.map(|c| c / n);
    assert!(
        mean[1] > mean[0] + 30.0 && mean[1] > mean[2] + 30.0,
        "{mean:?}"
    );
}

/// Another program's SSL log (the golden sample of `shared/ssl-protocol`) replays too.
#[test]
fn the_golden_sample_log_replays() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../ssl/tests/vectors/sample.log");
    let recording = viewer::load_recording(&path).unwrap();
    assert!(!recording.frames.is_empty());
    assert_eq!(recording.scene.source, "replay");
    let timeline = recording.scene.timeline.unwrap();
    assert!(timeline.end >= timeline.start);
    // A file that is neither: one clear error.
    let err = viewer::load_recording(Path::new("/nonexistent/x.log")).unwrap_err();
    assert!(err.to_string().contains("cannot read"), "{err}");
}

fn free_udp() -> String {
    let socket = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
    format!("127.0.0.1:{}", socket.local_addr().unwrap().port())
}

/// `robosoccer play --view`: a team playing over SSL (here against our SSL simulator)
/// shows its own picture of the game, with its robots' reasoning.
#[test]
fn a_team_playing_over_ssl_shows_its_picture_of_the_game() {
    // The simulator's noisy detections, then its camera through our colour vision.
    for served_vision in ["detections", "camera"] {
        team_over_ssl(served_vision);
    }
}

fn team_over_ssl(served_vision: &str) {
    let [vision, referee, commands] = [0; 3].map(|_| free_udp());
    let (_team, addr) = serve(&[
        "play",
        "--team",
        "blue",
        "--team-name",
        "cmunited",
        "--vision",
        &vision,
        "--referee",
        &referee,
        "--commands",
        &commands,
        "--view",
        "127.0.0.1:0",
    ]);
    let bin = env!("CARGO_BIN_EXE_robosoccer");
    let mut sim = Command::new(bin)
        .args(["sim", "--serve", "--duration", "20", "--speed", "4"])
        .args(["--vision-to", &vision, "--referee-to", &referee])
        .args(["--blue-control", &commands])
        .args([
            "--yellow-control",
            &free_udp(),
            "--simulator-control",
            &free_udp(),
        ])
        .args(["--grsim", &free_udp(), "--vision", served_vision])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let frame = frame_after(addr, &json!({"t": 0.0}), 4.0);
    let _ = sim.kill();
    let _ = sim.wait();
    let robots = frame["robots"].as_array().unwrap();
    let blue: Vec<_> = robots.iter().filter(|r| r["team"] == "blue").collect();
    assert_eq!(blue.len(), 5, "{frame}");
    assert!(
        blue.iter().all(|r| r["thought"]["mode"].is_string()),
        "every robot of ours says its mode: {frame}"
    );
    assert_eq!(robots.len() - blue.len(), 5, "the opponents as tracked");
    // The robots it commands are the ones it sees (SSL vision's robot numbers): its
    // goalkeeper, robot 0, has gone to its goal line. The sim's kick-off spots are not
    // cmunited's, so robot 0 starts in the field.
    let keeper = blue.iter().find(|r| r["id"] == json!(0)).unwrap();
    assert_eq!(keeper["thought"]["position"], "goalkeeper");
    let x = keeper["x"].as_f64().unwrap();
    assert!(
        x < -1150.0,
        "the goalkeeper stands at x = {x:.0} mm: {keeper}"
    );
}
