//! The command server fed random datagrams over loopback while it serves a real agent:
//! shared by the small test (`tests/flood.rs`) and the soak (`examples/soak_server.rs`,
//! docs/robustness.md). Every datagram is one of: random bytes of a random length, a
//! command cut short, a command signed with the wrong key (an intruder), a command
//! replayed, or an event envelope with a random payload; the agent keeps sending its own
//! good commands throughout.

use command::protocol::COMMAND_LEN;
use command::{AgentCommand, AgentLink, AgentServer, FromServer, ServerConfig, TeamKey};
use field::{FieldProfile, RobotCommand, RobotId, TeamColor};
use std::net::UdpSocket;
use std::time::Duration;

/// What a flood did.
#[derive(Debug, Clone, Default)]
pub struct Figures {
    pub sent: u64,
    pub frames: u64,
    /// Commands of the real agent the server accepted.
    pub accepted: u64,
    /// Datagrams the server refused (malformed, forged, replayed, unregistered, late).
    pub rejected: u64,
    /// Resident memory (kB) sampled every `sample_every` datagrams.
    pub rss_kb: Vec<u64>,
    /// The server's own account at the end.
    pub status: String,
}

/// This process's resident memory, kB (Linux); 0 where it cannot be read.
pub fn rss_kb() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmRSS:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|v| v.parse().ok())
        })
        .unwrap_or(0)
}

/// xorshift64*: the flood's own seeded stream.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
}

/// Sends `count` hostile datagrams to a server on loopback while it plays frames and a
/// real agent (blue 0) answers them; samples memory every `sample_every` datagrams.
pub fn flood(count: u64, sample_every: u64, seed: u64) -> std::io::Result<Figures> {
    let model = FieldProfile::Robocup97.profile().robot;
    let config = ServerConfig {
        listen: "127.0.0.1:0".parse().map_err(std::io::Error::other)?,
        frame_wait: Duration::from_millis(20),
        resend_every: Duration::from_millis(2),
        ..ServerConfig::default()
    };
    let key = TeamKey::new(b"team key".to_vec());
    let intruder = TeamKey::new(b"not the key".to_vec());
    let mut server = AgentServer::bind(config, model)?;
    server.register(TeamColor::Blue, key.clone(), &[0, 1, 2, 3, 4]);
    let address = server.local_addr()?;
    let robot = RobotId::new(TeamColor::Blue, 0);
    let mut agent = AgentLink::connect(address, robot, key.clone(), 1)?;
    agent.hello()?;
    let hostile = UdpSocket::bind("127.0.0.1:0")?;
    hostile.connect(address)?;
    let mut rng = Rng(seed | 1);
    let mut figures = Figures::default();
    let mut buf = vec![0u8; 2048];
    let command = RobotCommand::Velocity {
        v: 100.0,
        omega: 0.0,
    };
    // The agent's first command, as an eavesdropper recorded it, for replays (the agent
    // starts above sequence number 1).
    let old = AgentCommand {
        robot,
        seq: 1,
        frame: 0,
        command,
    };
    let per_frame = 200;
    while figures.sent < count {
        // A burst of hostile datagrams, then a frame the agent answers.
        for _ in 0..per_frame.min(count - figures.sent) {
            let r = rng.next();
            let datagram: Vec<u8> = match r % 5 {
                0 => {
                    let n = (rng.next() % buf.len() as u64) as usize;
                    for b in &mut buf[..n] {
                        *b = rng.next() as u8;
                    }
                    buf[..n].to_vec()
                }
                1 => old.encode(&key)[..(rng.next() % COMMAND_LEN as u64) as usize].to_vec(),
                2 => {
                    let mut forged = old;
                    forged.seq += 1 + rng.next() % 1000;
                    forged.robot = RobotId::new(TeamColor::Blue, (rng.next() % 256) as u8);
                    forged.encode(&intruder).to_vec()
                }
                // Replayed, once the agent's own commands have gone past it.
                3 if figures.frames >= 3 => old.encode(&key).to_vec(),
                3 => Vec::new(),
                _ => {
                    let mut e = b"RSAE\x01\x00".to_vec();
                    for _ in 0..(rng.next() % 200) {
                        e.push(rng.next() as u8);
                    }
                    e
                }
            };
            // A full socket buffer drops datagrams, as the network would.
            let _ = hostile.send(&datagram);
            figures.sent += 1;
            if figures.sent % sample_every == 0 {
                figures.rss_kb.push(rss_kb());
            }
        }
        figures.frames += 1;
        let frame = figures.frames;
        let t = frame as f64 / 60.0;
        // The agent answers the world model of this frame (sent by the exchange): it is
        // on another socket, so it answers from a thread.
        let exchange = std::thread::scope(|s| {
            let handle = s.spawn(|| -> std::io::Result<()> {
                let deadline = std::time::Instant::now() + Duration::from_millis(100);
                while std::time::Instant::now() < deadline {
                    // Resent world models of earlier frames queue up: skipped.
                    match agent.receive(Duration::from_millis(5))? {
                        FromServer::World { frame: f, .. } if f == frame => {
                            return agent.command(f, command);
                        }
                        FromServer::Again => return Ok(()),
                        _ => {}
                    }
                }
                Ok(())
            });
            let exchange = server.exchange(frame, t, 1.0 / 60.0, |_| b"{}".to_vec());
            let agent_result = handle.join().unwrap_or(Ok(()));
            exchange.and_then(|e| agent_result.map(|_| e))
        })?;
        let _ = exchange;
    }
    let status = server.status();
    figures.accepted = status.accepted;
    figures.rejected = status.rejections.total();
    figures.status = format!("{status:?}");
    server.finish()?;
    Ok(figures)
}
