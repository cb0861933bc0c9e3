//! The command server over UDP: it sends each agent its team's world model every camera
//! frame, admits the agents' commands (see [`crate::admission`]), stops a robot whose
//! brain has been silent too long, and passes the commands through the radio link.
//!
//! Lock-step: [`AgentServer::exchange`] waits, for a bounded wall time, until every
//! present agent has answered the frame, sending the world model again every few
//! milliseconds to those that have not (so a lost datagram costs milliseconds, not the
//! whole wait). An agent that does not answer within the wait counts as absent and is
//! not waited for until it speaks again, so a crashed brain does not stall the match.

use crate::admission::{Admission, Rejections};
use crate::envelope::{Envelope, EnvelopeKind};
use crate::protocol::{AgentCommand, TeamKey, COMMAND_LEN};
use crate::radio::{addressed_frame, receive, LinkConfig, RadioLink, WheelCommand};
use field::{RobotCommand, RobotId, RobotModel, TeamColor};
use serde::Serialize;
use std::collections::{HashMap, HashSet};
use std::io;
use std::net::{SocketAddr, UdpSocket};
use std::time::{Duration, Instant};

/// How the server runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServerConfig {
    pub listen: SocketAddr,
    /// A robot whose brain has sent no accepted command for this long (simulated
    /// seconds) is stopped.
    pub silence: f64,
    /// The longest wall time a frame waits for its commands.
    pub frame_wait: Duration,
    /// How often the world model is sent again to agents that have not answered.
    pub resend_every: Duration,
    /// Commands answering frames older than this are out of date.
    pub max_frame_lag: u64,
    /// Fraction of incoming datagrams dropped on purpose (fault tests), with its seed.
    pub drop_fraction: f64,
    pub drop_seed: u64,
}

impl Default for ServerConfig {
    fn default() -> Self {
        ServerConfig {
            listen: SocketAddr::from(([127, 0, 0, 1], 10400)),
            silence: 0.1,
            frame_wait: Duration::from_millis(2000),
            resend_every: Duration::from_millis(3),
            max_frame_lag: 3,
            drop_fraction: 0.0,
            drop_seed: 1,
        }
    }
}

/// What the server reports of itself.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct ServerStatus {
    pub accepted: u64,
    pub rejections: Rejections,
    /// Datagrams dropped on purpose (`drop_fraction`).
    pub lost: u64,
    pub radio_frames_sent: u64,
    pub radio_frames_dropped: u64,
    /// Robots stopped this frame because their brain was silent.
    pub silent: Vec<RobotId>,
    /// Robots whose brain has not answered recently.
    pub absent: Vec<RobotId>,
}

/// One frame's outcome: the commands the robots received over the radio, and the team
/// decisions the agents reported (their JSON payloads).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Exchange {
    pub commands: Vec<(RobotId, RobotCommand)>,
    pub events: Vec<(RobotId, Vec<u8>)>,
}

pub struct AgentServer {
    config: ServerConfig,
    socket: UdpSocket,
    admission: Admission,
    keys: HashMap<TeamColor, TeamKey>,
    robots: Vec<RobotId>,
    addresses: HashMap<RobotId, SocketAddr>,
    last_command: HashMap<RobotId, (f64, RobotCommand)>,
    absent: HashSet<RobotId>,
    radios: [RadioLink; 2],
    radio_seq: u8,
    lost: u64,
    drop_state: u64,
    silent: Vec<RobotId>,
    accepted_by: HashMap<RobotId, u64>,
    last_frame: HashMap<RobotId, u64>,
}

/// What the server tells an agent of its robot with every world model: how many of its
/// commands it accepted, the frame of the last one, and whether the robot is stopped
/// for silence.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, serde::Deserialize)]
pub struct RobotStatus {
    pub accepted: u64,
    pub last_frame: u64,
    pub stopped: bool,
}

impl AgentServer {
    pub fn bind(config: ServerConfig, model: RobotModel) -> io::Result<AgentServer> {
        let socket = UdpSocket::bind(config.listen)?;
        Ok(AgentServer {
            config,
            socket,
            admission: Admission::new(model, config.max_frame_lag),
            keys: HashMap::new(),
            robots: Vec::new(),
            addresses: HashMap::new(),
            last_command: HashMap::new(),
            absent: HashSet::new(),
            radios: [
                RadioLink::new(LinkConfig::default()),
                RadioLink::new(LinkConfig::default()),
            ],
            radio_seq: 0,
            lost: 0,
            drop_state: config.drop_seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1,
            silent: Vec::new(),
            accepted_by: HashMap::new(),
            last_frame: HashMap::new(),
        })
    }

    pub fn local_addr(&self) -> io::Result<SocketAddr> {
        self.socket.local_addr()
    }

    /// Registers `robots` of `team`, whose brains sign with `key`.
    pub fn register(&mut self, team: TeamColor, key: TeamKey, robots: &[u8]) {
        self.admission.register(team, key.clone(), robots);
        self.keys.insert(team, key);
        self.robots
            .extend(robots.iter().map(|&n| RobotId::new(team, n)));
    }

    pub fn status(&self) -> ServerStatus {
        let mut absent: Vec<RobotId> = self
            .robots
            .iter()
            .copied()
            .filter(|r| self.absent.contains(r) || !self.addresses.contains_key(r))
            .collect();
        absent.sort_by_key(|r| (r.team.index(), r.number));
        ServerStatus {
            accepted: self.admission.accepted(),
            rejections: *self.admission.rejections(),
            lost: self.lost,
            radio_frames_sent: self.radios.iter().map(RadioLink::sent).sum(),
            radio_frames_dropped: self.radios.iter().map(RadioLink::dropped).sum(),
            silent: self.silent.clone(),
            absent,
        }
    }

    /// Waits (up to `timeout` of wall time) until every registered robot's agent has
    /// said hello; returns the robots still missing.
    pub fn wait_for_agents(&mut self, timeout: Duration) -> io::Result<Vec<RobotId>> {
        let deadline = Instant::now() + timeout;
        let mut events = Vec::new();
        while self.robots.iter().any(|r| !self.addresses.contains_key(r)) {
            let left = deadline.saturating_duration_since(Instant::now());
            if left.is_zero() {
                break;
            }
            self.receive_one(
                left.min(Duration::from_millis(50)),
                0,
                0.0,
                &mut events,
                &mut HashSet::new(),
            )?;
        }
        Ok(self
            .robots
            .iter()
            .copied()
            .filter(|r| !self.addresses.contains_key(r))
            .collect())
    }

    /// Plays one frame: world models out (`world(team)` is the team's payload), commands
    /// and events in, silence and radio applied.
    pub fn exchange(
        &mut self,
        frame: u64,
        t: f64,
        period: f64,
        world: impl Fn(TeamColor) -> Vec<u8>,
    ) -> io::Result<Exchange> {
        let payloads: HashMap<TeamColor, Vec<u8>> =
            TeamColor::BOTH.into_iter().map(|c| (c, world(c))).collect();
        let mut answered: HashSet<RobotId> = HashSet::new();
        let mut events = Vec::new();
        let started = Instant::now();
        let mut last_send: Option<Instant> = None;
        // Absent agents get each frame's world model too, so that they can come back
        // (also when every agent is absent and nobody is waited for).
        let absent: Vec<RobotId> = self
            .absent
            .iter()
            .copied()
            .filter(|r| self.addresses.contains_key(r))
            .collect();
        for robot in absent {
            self.send_world(robot, frame, &payloads)?;
        }
        loop {
            let waiting: Vec<RobotId> = self
                .robots
                .iter()
                .copied()
                .filter(|r| !answered.contains(r) && !self.absent.contains(r))
                .filter(|r| self.addresses.contains_key(r))
                .collect();
            if waiting.is_empty() || started.elapsed() >= self.config.frame_wait {
                // Whoever has not answered by now is absent until it speaks again.
                self.absent.extend(waiting);
                break;
            }
            if last_send.is_none_or(|s| s.elapsed() >= self.config.resend_every) {
                for robot in &waiting {
                    self.send_world(*robot, frame, &payloads)?;
                }
                last_send = Some(Instant::now());
            }
            self.receive_one(
                self.config.resend_every,
                frame,
                t,
                &mut events,
                &mut answered,
            )?;
        }
        // Late answers of absent agents that came in meanwhile.
        loop {
            if !self.receive_one(Duration::ZERO, frame, t, &mut events, &mut answered)? {
                break;
            }
        }
        Ok(Exchange {
            commands: self.radio(t, period),
            events,
        })
    }

    /// Tells every agent the match is over (an empty world model).
    pub fn finish(&mut self) -> io::Result<()> {
        let robots: Vec<RobotId> = self.robots.clone();
        for robot in robots {
            self.send_world(robot, u64::MAX, &HashMap::new())?;
        }
        Ok(())
    }

    fn send_world(
        &self,
        robot: RobotId,
        frame: u64,
        payloads: &HashMap<TeamColor, Vec<u8>>,
    ) -> io::Result<()> {
        let (Some(addr), Some(key)) = (self.addresses.get(&robot), self.keys.get(&robot.team))
        else {
            return Ok(());
        };
        // The robot's status, acknowledging what the server took from its brain, wraps
        // the team's world model: {"status": {...}, "world": <world model>}.
        let payload = match payloads.get(&robot.team) {
            Some(world) => {
                let status = RobotStatus {
                    accepted: self.accepted_by.get(&robot).copied().unwrap_or(0),
                    last_frame: self.last_frame.get(&robot).copied().unwrap_or(0),
                    stopped: self.silent.contains(&robot),
                };
                let mut payload = format!(
                    r#"{{"status":{{"accepted":{},"last_frame":{},"stopped":{}}},"world":"#,
                    status.accepted, status.last_frame, status.stopped
                )
                .into_bytes();
                payload.extend_from_slice(world);
                payload.push(b'}');
                payload
            }
            None => Vec::new(),
        };
        let envelope = Envelope {
            kind: EnvelopeKind::WorldModel,
            robot,
            frame,
            payload,
        };
        match self.socket.send_to(&envelope.encode(key), addr) {
            Ok(_) => Ok(()),
            // A vanished agent (its port closed) is no reason to stop the match.
            Err(e) if e.kind() == io::ErrorKind::ConnectionRefused => Ok(()),
            Err(e) => Err(e),
        }
    }

    /// Receives at most one datagram within `wait`; false when none came.
    fn receive_one(
        &mut self,
        wait: Duration,
        frame: u64,
        t: f64,
        events: &mut Vec<(RobotId, Vec<u8>)>,
        answered: &mut HashSet<RobotId>,
    ) -> io::Result<bool> {
        let mut buf = [0u8; 65_536];
        let Some((n, from)) = receive_within(&self.socket, &mut buf, wait)? else {
            return Ok(false);
        };
        if self.drop_this() {
            self.lost += 1;
            return Ok(true);
        }
        let bytes = &buf[..n];
        if n == COMMAND_LEN {
            if let Some(command) = self.admission.admit(bytes, frame) {
                self.addresses.insert(command.robot, from);
                self.absent.remove(&command.robot);
                self.last_command
                    .insert(command.robot, (t, command.command));
                if command.frame == frame {
                    answered.insert(command.robot);
                }
            }
            return Ok(true);
        }
        // Events or hello: the team byte picks the key.
        let key = match bytes.get(5) {
            Some(0) => self.keys.get(&TeamColor::Blue),
            Some(1) => self.keys.get(&TeamColor::Yellow),
            _ => None,
        };
        match key.map(|k| Envelope::decode(bytes, EnvelopeKind::AgentEvents, k)) {
            Some(Ok(envelope)) if self.robots.contains(&envelope.robot) => {
                self.addresses.insert(envelope.robot, from);
                if envelope.frame == frame && frame > 0 && envelope.payload != b"[]" {
                    events.push((envelope.robot, envelope.payload));
                }
            }
            Some(Ok(_)) => self.admission.count_unregistered(),
            Some(Err(crate::envelope::EnvelopeError::Tag)) => self.admission.count_forged(),
            _ => self.admission.count_malformed(),
        }
        Ok(true)
    }

    fn drop_this(&mut self) -> bool {
        if self.config.drop_fraction <= 0.0 {
            return false;
        }
        // xorshift64: a seeded stream of its own, independent of the match's.
        let mut x = self.drop_state;
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        self.drop_state = x;
        ((x >> 11) as f64 / (1u64 << 53) as f64) < self.config.drop_fraction
    }

    /// The commands of this frame through the radio: silent robots stopped, every
    /// robot's frame queued, and what the link delivers within the frame received.
    fn radio(&mut self, t: f64, period: f64) -> Vec<(RobotId, RobotCommand)> {
        self.silent.clear();
        let mut out = Vec::new();
        for team in TeamColor::BOTH {
            let robots: Vec<RobotId> = self
                .robots
                .iter()
                .copied()
                .filter(|r| r.team == team)
                .collect();
            let mut wanted = HashMap::new();
            for robot in robots {
                // Stopped before the silence would pass the limit by the next frame.
                let command = match self.last_command.get(&robot) {
                    Some((since, c)) if t + period - since <= self.config.silence + 1e-9 => *c,
                    _ => {
                        self.silent.push(robot);
                        RobotCommand::STOP
                    }
                };
                wanted.insert(robot.number, command);
                let (left, right) = command.wheel_speeds(0.0);
                self.radio_seq = self.radio_seq.wrapping_add(1);
                let frame = addressed_frame(
                    self.radio_seq,
                    WheelCommand {
                        code: robot.number,
                        left: left.round().clamp(-32768.0, 32767.0) as i16,
                        right: right.round().clamp(-32768.0, 32767.0) as i16,
                    },
                );
                self.radios[team.index()].send(t, t + period, frame);
            }
            for delivery in self.radios[team.index()].advance(t + period) {
                if let Some(code) = delivery.frame.get(1).copied() {
                    if receive(&delivery.frame, code).is_some() {
                        // The simulated robot takes the command at full precision; the
                        // frame's bytes decide only whether and when it arrives.
                        if let Some(command) = wanted.get(&code) {
                            out.push((RobotId::new(team, code), *command));
                        }
                    }
                }
            }
        }
        out
    }
}

/// One datagram within `wait` (at once when zero), or `None`: a timeout, and the errors
/// a peer's closed port leaves on a UDP socket, are no failure.
fn receive_within(
    socket: &UdpSocket,
    buf: &mut [u8],
    wait: Duration,
) -> io::Result<Option<(usize, SocketAddr)>> {
    if wait.is_zero() {
        socket.set_nonblocking(true)?;
    } else {
        socket.set_nonblocking(false)?;
        socket.set_read_timeout(Some(wait))?;
    }
    match socket.recv_from(buf) {
        Ok(got) => Ok(Some(got)),
        Err(e)
            if matches!(
                e.kind(),
                io::ErrorKind::WouldBlock
                    | io::ErrorKind::TimedOut
                    | io::ErrorKind::ConnectionRefused
                    | io::ErrorKind::ConnectionReset
            ) =>
        {
            Ok(None)
        }
        Err(e) => Err(e),
    }
}

/// An agent's side of the protocol: hello, world models in, commands and events out.
pub struct AgentLink {
    socket: UdpSocket,
    robot: RobotId,
    key: TeamKey,
    seq: u64,
    last: Option<(u64, RobotCommand)>,
}

/// What the server sent an agent.
#[derive(Debug, Clone, PartialEq)]
pub enum FromServer {
    /// The world model of `frame` (JSON).
    World { frame: u64, payload: Vec<u8> },
    /// The world model of the frame already answered: the answer was lost.
    Again,
    /// The match is over.
    Finished,
    /// Nothing came in the wait.
    Nothing,
}

impl AgentLink {
    /// Binds a socket towards `server`. `first_seq` must be above any sequence number an
    /// earlier run of this agent used (a restarted agent passes the clock's microseconds).
    pub fn connect(
        server: SocketAddr,
        robot: RobotId,
        key: TeamKey,
        first_seq: u64,
    ) -> io::Result<AgentLink> {
        let bind: SocketAddr = if server.ip().is_loopback() {
            SocketAddr::from(([127, 0, 0, 1], 0))
        } else {
            SocketAddr::from(([0, 0, 0, 0], 0))
        };
        let socket = UdpSocket::bind(bind)?;
        socket.connect(server)?;
        Ok(AgentLink {
            socket,
            robot,
            key,
            seq: first_seq,
            last: None,
        })
    }

    /// Says hello (an empty event report), so that the server learns the address.
    pub fn hello(&self) -> io::Result<()> {
        self.events(0, b"[]")
    }

    /// Waits up to `wait` for the server.
    pub fn receive(&mut self, wait: Duration) -> io::Result<FromServer> {
        let mut buf = [0u8; 65_536];
        let Some((n, _)) = receive_within(&self.socket, &mut buf, wait)? else {
            return Ok(FromServer::Nothing);
        };
        let Ok(envelope) = Envelope::decode(&buf[..n], EnvelopeKind::WorldModel, &self.key) else {
            // Not from our server: ignored.
            return Ok(FromServer::Nothing);
        };
        if envelope.frame == u64::MAX {
            return Ok(FromServer::Finished);
        }
        if let Some((frame, command)) = self.last {
            if frame == envelope.frame {
                self.send_command(frame, command)?;
                return Ok(FromServer::Again);
            }
        }
        Ok(FromServer::World {
            frame: envelope.frame,
            payload: envelope.payload,
        })
    }

    /// Sends the command for `frame`.
    pub fn command(&mut self, frame: u64, command: RobotCommand) -> io::Result<()> {
        self.last = Some((frame, command));
        self.send_command(frame, command)
    }

    fn send_command(&mut self, frame: u64, command: RobotCommand) -> io::Result<()> {
        self.seq += 1;
        let datagram = AgentCommand {
            robot: self.robot,
            seq: self.seq,
            frame,
            command,
        }
        .encode(&self.key);
        self.send(&datagram)
    }

    /// Reports team decisions (JSON) for `frame`.
    pub fn events(&self, frame: u64, payload: &[u8]) -> io::Result<()> {
        let envelope = Envelope {
            kind: EnvelopeKind::AgentEvents,
            robot: self.robot,
            frame,
            payload: payload.to_vec(),
        };
        self.send(&envelope.encode(&self.key))
    }

    fn send(&self, bytes: &[u8]) -> io::Result<()> {
        match self.socket.send(bytes) {
            Ok(_) => Ok(()),
            Err(e) if e.kind() == io::ErrorKind::ConnectionRefused => Ok(()),
            Err(e) => Err(e),
        }
    }
}
