//! Robot brains as separate processes (paper section 2): the match side, which runs the
//! command server and starts one `robosoccer agent` process per robot, and the agent
//! side, one robot's brain behind the agent protocol.

use command::{AgentLink, AgentServer, FromServer, ServerConfig, TeamKey};
use field::{FieldProfile, RobotId, TeamColor};
use std::collections::BTreeMap;
use std::net::SocketAddr;
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};
use team::{team_by_name, TeamEvent, TeamOptions};
use tracking::WorldModel;

/// The environment variable that carries a team's key (hex) to an agent, so that it does
/// not show in the process list.
pub const KEY_VARIABLE: &str = "ROBOSOCCER_KEY";

/// Where the brains run.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Agents {
    /// Every brain in the match's own process.
    #[default]
    InProcess,
    /// One `robosoccer agent` process per robot, started by the match on loopback.
    Process {
        /// The `robosoccer` binary to start the agents from.
        program: PathBuf,
        server: ServerConfig,
    },
    /// Agents started by someone else join the server at `server.listen` with these
    /// keys (hex) (`robosoccer server`).
    External {
        server: ServerConfig,
        keys: [String; 2],
        join_wait: Duration,
    },
}

#[derive(Debug, thiserror::Error)]
pub enum AgentError {
    #[error("command server: {0}")]
    Io(#[from] std::io::Error),
    #[error("cannot start agent {0}: {1}")]
    Spawn(String, std::io::Error),
    #[error("agents did not join within {0:?}: {1}")]
    Missing(Duration, String),
    #[error("{0}")]
    Team(#[from] team::UnknownTeam),
    #[error("key: {0}")]
    Key(String),
    #[error("writing the agreement for the agents: {0}")]
    Agreement(String),
}

/// What an agent process needs to know to play one robot.
#[derive(Debug, Clone, PartialEq)]
pub struct AgentSpec {
    pub robot: RobotId,
    pub team_name: String,
    pub field: FieldProfile,
    pub options: TeamOptions,
}

/// The command server and the agent processes of a match.
pub struct ProcessAgents {
    pub server: AgentServer,
    children: BTreeMap<(usize, u8), Child>,
    program: Option<PathBuf>,
    specs: BTreeMap<(usize, u8), AgentSpec>,
    keys: [String; 2],
    agreement_files: Vec<PathBuf>,
}

fn key_hex(seed: u64, team: usize) -> String {
    // Unpredictable to other processes: the OS's randomness when there is some.
    let mut bytes = [0u8; 32];
    let from_os = std::fs::File::open("/dev/urandom")
        .and_then(|mut f| std::io::Read::read_exact(&mut f, &mut bytes))
        .is_ok();
    if !from_os {
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos() as u64)
            .unwrap_or(seed);
        for (i, b) in bytes.iter_mut().enumerate() {
            *b = (nanos.rotate_left(i as u32 * 7) ^ seed ^ team as u64) as u8;
        }
    }
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// Parses a hex key.
pub fn parse_key(hex: &str) -> Result<TeamKey, AgentError> {
    let hex = hex.trim();
    if hex.is_empty() || !hex.len().is_multiple_of(2) {
        return Err(AgentError::Key(
            "expected an even number of hex digits".into(),
        ));
    }
    let bytes: Result<Vec<u8>, _> = (0..hex.len())
        .step_by(2)
        .map(|i| u8::from_str_radix(&hex[i..i + 2], 16))
        .collect();
    bytes
        .map(TeamKey::new)
        .map_err(|_| AgentError::Key("expected hex digits".into()))
}

impl ProcessAgents {
    /// Binds the server, starts (or waits for) one agent per robot, and returns when all
    /// have joined.
    pub fn start(
        agents: &Agents,
        specs: Vec<AgentSpec>,
        model: field::RobotModel,
        seed: u64,
    ) -> Result<ProcessAgents, AgentError> {
        let (server_config, program, keys, join_wait) = match agents {
            Agents::InProcess => unreachable!("in-process matches have no agent processes"),
            Agents::Process { program, server } => (
                *server,
                Some(program.clone()),
                [key_hex(seed, 0), key_hex(seed, 1)],
                Duration::from_secs(20),
            ),
            Agents::External {
                server,
                keys,
                join_wait,
            } => (*server, None, keys.clone(), *join_wait),
        };
        let mut server = AgentServer::bind(server_config, model)?;
        for team in TeamColor::BOTH {
            let robots: Vec<u8> = specs
                .iter()
                .filter(|s| s.robot.team == team)
                .map(|s| s.robot.number)
                .collect();
            server.register(team, parse_key(&keys[team.index()])?, &robots);
        }
        let mut agents = ProcessAgents {
            server,
            children: BTreeMap::new(),
            program,
            specs: specs
                .into_iter()
                .map(|s| ((s.robot.team.index(), s.robot.number), s))
                .collect(),
            keys,
            agreement_files: Vec::new(),
        };
        let robots: Vec<RobotId> = agents.specs.values().map(|s| s.robot).collect();
        if agents.program.is_some() {
            for robot in &robots {
                agents.spawn(*robot)?;
            }
        }
        let missing = agents.server.wait_for_agents(join_wait)?;
        if !missing.is_empty() {
            let names: Vec<String> = missing
                .iter()
                .map(|r| format!("{} {}", r.team.name(), r.number))
                .collect();
            return Err(AgentError::Missing(join_wait, names.join(", ")));
        }
        Ok(agents)
    }

    /// Starts (again) the agent process of `robot`.
    pub fn spawn(&mut self, robot: RobotId) -> Result<(), AgentError> {
        let Some(program) = self.program.clone() else {
            return Ok(());
        };
        let Some(spec) = self.specs.get(&(robot.team.index(), robot.number)).cloned() else {
            return Ok(());
        };
        let server = self.server.local_addr()?;
        let mut cmd = Command::new(&program);
        cmd.args([
            "agent",
            "--server",
            &server.to_string(),
            "--team",
            robot.team.name(),
            "--robot",
            &robot.number.to_string(),
            "--team-name",
            &spec.team_name,
            "--field",
            spec.field.name(),
        ]);
        if !spec.options.without.is_none() {
            cmd.args(["--without", &spec.options.without.to_string()]);
        }
        if let Some(agreement) = &spec.options.agreement {
            let text =
                toml::to_string(agreement).map_err(|e| AgentError::Agreement(e.to_string()))?;
            let path = std::env::temp_dir().join(format!(
                "robosoccer-agreement-{}-{}.toml",
                std::process::id(),
                robot.team.name()
            ));
            std::fs::write(&path, text).map_err(|e| AgentError::Agreement(e.to_string()))?;
            cmd.arg("--team-config").arg(&path);
            self.agreement_files.push(path);
        }
        cmd.env(KEY_VARIABLE, &self.keys[robot.team.index()])
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null());
        let child = cmd
            .spawn()
            .map_err(|e| AgentError::Spawn(program.display().to_string(), e))?;
        self.children
            .insert((robot.team.index(), robot.number), child);
        Ok(())
    }

    /// The key of `team`'s agents.
    pub fn key(&self, team: TeamColor) -> Result<TeamKey, AgentError> {
        parse_key(&self.keys[team.index()])
    }

    /// Kills the agent process of `robot` (fault tests).
    pub fn kill(&mut self, robot: RobotId) {
        if let Some(mut child) = self.children.remove(&(robot.team.index(), robot.number)) {
            let _ = child.kill();
            let _ = child.wait();
        }
    }

    /// The team decisions in the agents' reports, in robot order.
    pub fn decode_events(events: &[(RobotId, Vec<u8>)]) -> Vec<(RobotId, TeamEvent)> {
        let mut sorted: Vec<&(RobotId, Vec<u8>)> = events.iter().collect();
        sorted.sort_by_key(|(r, _)| (r.team.index(), r.number));
        sorted
            .into_iter()
            .flat_map(|(robot, payload)| {
                serde_json::from_slice::<Vec<TeamEvent>>(payload)
                    .unwrap_or_default()
                    .into_iter()
                    .map(move |e| (*robot, e))
            })
            .collect()
    }
}

impl Drop for ProcessAgents {
    fn drop(&mut self) {
        let _ = self.server.finish();
        for (_, mut child) in std::mem::take(&mut self.children) {
            // Agents leave on the server's "finished"; whoever does not is stopped.
            let deadline = Instant::now() + Duration::from_millis(500);
            while Instant::now() < deadline {
                if let Ok(Some(_)) = child.try_wait() {
                    break;
                }
                std::thread::sleep(Duration::from_millis(5));
            }
            if let Ok(None) = child.try_wait() {
                let _ = child.kill();
                let _ = child.wait();
            }
        }
        for path in &self.agreement_files {
            let _ = std::fs::remove_file(path);
        }
    }
}

/// A world model message: the robot's status and the team's world model.
#[derive(serde::Deserialize)]
struct FromTheServer {
    status: command::RobotStatus,
    world: WorldModel,
}

/// Plays one robot's brain against the server at `server` until the match ends.
pub fn run_agent(server: SocketAddr, spec: &AgentSpec, key: TeamKey) -> Result<(), AgentError> {
    let profile = spec.field.profile();
    let team = team_by_name(&spec.team_name, &spec.options)?;
    let mut brain = team.brain(spec.robot.number, &profile);
    // Above anything an earlier run of this agent sent: the clock in microseconds.
    let first_seq = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_micros() as u64)
        .unwrap_or(1);
    let mut link = AgentLink::connect(server, spec.robot, key, first_seq)?;
    let mut joined = false;
    let mut stopped = false;
    let mut heard = Instant::now();
    loop {
        if !joined {
            link.hello()?;
        }
        match link.receive(Duration::from_millis(100))? {
            FromServer::World { frame, payload } => {
                joined = true;
                heard = Instant::now();
                let Ok(message) = serde_json::from_slice::<FromTheServer>(&payload) else {
                    continue;
                };
                let world = message.world;
                if message.status.stopped != stopped {
                    stopped = message.status.stopped;
                    // For a person running agents by hand: the server's view of us.
                    eprintln!(
                        "{} {}: the server {} the robot (frame {}, {} commands accepted)",
                        spec.robot.team.name(),
                        spec.robot.number,
                        if stopped { "stopped" } else { "resumed" },
                        frame,
                        message.status.accepted
                    );
                }
                let command = brain.decide(&world);
                // Events first: the server ends the frame when the command arrives, and
                // datagrams from one socket arrive in order on loopback.
                let events = brain.take_events();
                if !events.is_empty() {
                    let payload = serde_json::to_vec(&events).unwrap_or_default();
                    link.events(frame, &payload)?;
                }
                link.command(frame, command)?;
            }
            FromServer::Again => heard = Instant::now(),
            FromServer::Finished => return Ok(()),
            FromServer::Nothing => {
                if joined && heard.elapsed() > Duration::from_secs(30) {
                    // The server is gone.
                    return Ok(());
                }
            }
        }
    }
}
