//! External agents: a program in any language drives the ego over the
//! process protocol of docs/agent-protocol.md (newline-delimited JSON on its
//! stdin and stdout). One process per episode, started at the first frame.
//! Its faults (a crash, a reply later than the timeout, a malformed reply, a
//! non-finite control) end its own episode with the reason, never the run.

pub mod pipe;
pub mod protocol;

use std::borrow::Cow;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

use serde::de::DeserializeOwned;
use serde::Serialize;
use sim::{Control, Scene};

use crate::{Action, Agent, AgentFault, AgentKind, Observation, Telemetry};
use pipe::{LineChild, ReadError};
use protocol::{
    AgentHello, ControlMessage, EndMessage, EpisodeMessage, HarnessHello, ObjectMessage, ObservationMessage,
    RoadMessage, ScanFormat, SensorMessage, PROTOCOL,
};

/// Time an agent has for its hello: an interpreter's start and imports on a busy machine.
pub const STARTUP_TIMEOUT: Duration = Duration::from_secs(10);
/// Time an agent has to exit after its input closes before it is killed.
pub const EXIT_GRACE: Duration = Duration::from_secs(1);
/// Telemetry scalars per reply, at most.
pub const MAX_TELEMETRY: usize = 64;

/// An external agent as given on the command line: `NAME=COMMAND`.
#[derive(Clone, Debug, PartialEq)]
pub struct ExternalSpec {
    /// Its name in `--agents`, directories and summaries.
    pub name: String,
    /// The command as given.
    pub command: String,
    /// The command's words, split as a POSIX shell would (no shell runs it).
    pub argv: Vec<String>,
    /// How long a reply to an observation may take.
    pub timeout: Duration,
    /// FNV-1a of the command and of every file it names (its script, say),
    /// taken when the spec is parsed: what tells a stale episode on resume.
    pub fingerprint: String,
}

impl ExternalSpec {
    /// Parses `NAME=COMMAND`. The name is a plain directory name, not a
    /// built-in's; the command is at least a program.
    pub fn parse(arg: &str, timeout: Duration) -> Result<ExternalSpec, String> {
        let (name, command) = arg
            .split_once('=')
            .ok_or_else(|| format!("`{arg}`: expected NAME=COMMAND, e.g. mine=\"python3 my_agent.py\""))?;
        let name = name.trim();
        if !crate::is_plain_name(name) {
            return Err(format!(
                "`{name}`: an agent's name is 1 to 40 letters, digits, `_` or `-`, starting with a letter"
            ));
        }
        if name.parse::<AgentKind>().is_ok() {
            return Err(format!("`{name}` is a built-in agent's name"));
        }
        let argv = shlex::split(command).ok_or_else(|| format!("`{command}`: unbalanced quotes"))?;
        if argv.is_empty() {
            return Err(format!("`{arg}`: the command is empty"));
        }
        let fingerprint = fingerprint(command, &argv);
        Ok(ExternalSpec { name: name.to_string(), command: command.to_string(), argv, timeout, fingerprint })
    }
}

/// FNV-1a of `command` and of every file among its words `argv`.
fn fingerprint(command: &str, argv: &[String]) -> String {
    let mut h = util::fnv1a(command.as_bytes());
    for word in argv {
        if let Ok(bytes) = std::fs::read(word) {
            h = util::fnv1a_continue(util::fnv1a_continue(h, word.as_bytes()), &bytes);
        }
    }
    format!("{h:016x}")
}

/// The running agent of one episode, after the hellos.
struct Session {
    child: LineChild,
    scan: ScanFormat,
}

/// A driving policy in another process.
pub struct ExternalAgent {
    spec: Arc<ExternalSpec>,
    scene: Arc<Scene>,
    seed: u64,
    /// Where the agent's stderr goes.
    log: PathBuf,
    session: Option<Session>,
    /// The process id of this episode's agent, once started.
    pid: Option<u32>,
    frame: u64,
}

impl ExternalAgent {
    /// The agent `spec` for the episode (`scene`, `seed`), its stderr going to `log`.
    pub fn new(spec: Arc<ExternalSpec>, scene: Arc<Scene>, seed: u64, log: PathBuf) -> ExternalAgent {
        ExternalAgent { spec, scene, seed, log, session: None, pid: None, frame: 0 }
    }

    /// The process id of this episode's agent once started (it may have
    /// ended since).
    pub fn process_id(&self) -> Option<u32> {
        self.pid
    }

    /// Starts the process, exchanges hellos and sends the episode.
    fn start(&mut self, obs: &Observation) -> Result<Session, String> {
        let log = std::fs::File::create(&self.log).map_err(|e| format!("cannot create {}: {e}", self.log.display()))?;
        let child =
            LineChild::spawn(&self.spec.argv, log).map_err(|e| format!("cannot start `{}`: {e}", self.spec.argv[0]))?;
        let scene = &*self.scene;
        let hello = HarnessHello {
            kind: "hello",
            protocol: PROTOCOL,
            agent: &self.spec.name,
            scene: &scene.name,
            seed: self.seed,
        };
        let mut session = Session { child, scan: ScanFormat::None };
        self.pid = Some(session.child.id());
        session.send(&hello, None)?;
        let reply: AgentHello = session.reply("hello", STARTUP_TIMEOUT)?;
        if reply.kind != "hello" {
            return Err(format!("its first line is a `{}`, not a hello", reply.kind));
        }
        if reply.protocol != PROTOCOL {
            return Err(format!("it speaks protocol {}; this drbench speaks {PROTOCOL}", reply.protocol));
        }
        session.scan = reply.scan;
        let ego = &scene.spec.ego;
        let episode = EpisodeMessage {
            kind: "episode",
            dt: obs.dt,
            v_des: obs.v_des,
            lane_d: obs.lane_d,
            run_length: ego.run_length,
            time_limit: ego.time_limit(),
            road: RoadMessage::of(scene),
            vehicle: obs.vehicle,
            sensor: SensorMessage::of(scene),
            objects: reply
                .objects
                .then(|| sim::layout::static_primitives(scene).iter().map(ObjectMessage::from).collect()),
        };
        session.send(&episode, None)?;
        Ok(session)
    }

    /// One frame: the observation out, the control back.
    fn exchange(&mut self, obs: &Observation) -> Result<Action, String> {
        if self.session.is_none() {
            self.session = Some(self.start(obs)?);
        }
        let session = self.session.as_mut().expect("started above");
        let message = ObservationMessage::of(obs, self.frame, session.scan);
        let binary = (session.scan == ScanFormat::Binary).then(|| protocol::binary_scan(obs.scan));
        session.send(&message, binary)?;
        let reply: ControlMessage = session.reply("control", self.spec.timeout)?;
        action_of(reply)
    }

    /// The fault `what` at this frame; the process is ended.
    fn fault(&mut self, what: String) -> AgentFault {
        self.end();
        let log = self.log.file_name().map_or(Cow::Borrowed("its log"), |f| f.to_string_lossy());
        AgentFault(format!("agent `{}` at frame {}: {what} (its stderr is in {log})", self.spec.name, self.frame))
    }

    /// Says the episode is over and reaps the process.
    fn end(&mut self) {
        if let Some(mut s) = self.session.take() {
            let _ = s.send(&EndMessage { kind: "end" }, None);
            s.child.close(EXIT_GRACE.min(self.spec.timeout));
        }
    }
}

impl Session {
    /// Writes `message` as one line, then `binary` if any.
    fn send(&mut self, message: &impl Serialize, binary: Option<Vec<u8>>) -> Result<(), String> {
        let mut line = serde_json::to_vec(message).map_err(|e| format!("cannot encode a message: {e}"))?;
        line.push(b'\n');
        let sent = self.child.send(line) && binary.is_none_or(|b| self.child.send(b));
        if sent {
            Ok(())
        } else {
            Err(format!("its input is closed{}", self.exited()))
        }
    }

    /// The next line as a `T`, within `timeout`.
    fn reply<T: DeserializeOwned>(&mut self, what: &str, timeout: Duration) -> Result<T, String> {
        let line = self.child.read_line(timeout).map_err(|e| match e {
            ReadError::Timeout => format!("no {what} within {} s", timeout.as_secs_f64()),
            ReadError::Closed => format!("its output closed before a {what}{}", self.exited()),
            ReadError::TooLong => format!("a line longer than {} bytes", pipe::MAX_LINE),
            ReadError::Io(e) => format!("cannot read its output: {e}"),
        })?;
        serde_json::from_slice(&line).map_err(|e| {
            let text = String::from_utf8_lossy(&line);
            let excerpt: String = text.chars().take(120).collect();
            let more = if excerpt.len() < text.len() { "..." } else { "" };
            format!("not a {what}: {e}: `{excerpt}{more}`")
        })
    }

    /// ": it exited with <status>" if it did (or does within 0.2 s).
    fn exited(&mut self) -> String {
        self.child.exit_status(Duration::from_millis(200)).map_or(String::new(), |s| format!(": it exited ({s})"))
    }
}

/// The action a control message asks for, refusing non-finite values and bad telemetry.
fn action_of(reply: ControlMessage) -> Result<Action, String> {
    if reply.kind != "control" {
        return Err(format!("a `{}` instead of a control", reply.kind));
    }
    if !reply.accel.is_finite() || !reply.steer.is_finite() {
        return Err(format!("a non-finite control (accel {}, steer {})", reply.accel, reply.steer));
    }
    if reply.telemetry.len() > MAX_TELEMETRY {
        return Err(format!("{} telemetry scalars (at most {MAX_TELEMETRY})", reply.telemetry.len()));
    }
    let mut scalars = Vec::with_capacity(reply.telemetry.len());
    for (name, value) in reply.telemetry {
        let plain = name.chars().all(|c| c.is_ascii_alphanumeric() || "_-.".contains(c));
        if name.is_empty() || name.len() > 64 || !plain {
            return Err(format!("telemetry name `{name}`: 1 to 64 letters, digits, `_`, `-` or `.`"));
        }
        match value.as_f64() {
            Some(v) if v.is_finite() => scalars.push((Cow::Owned(name), v)),
            _ => return Err(format!("telemetry `{name}` is {value}, not a finite number")),
        }
    }
    Ok(Action {
        control: Control { accel: reply.accel, steer: reply.steer },
        telemetry: Telemetry { scalars, ..Telemetry::default() },
    })
}

impl Agent for ExternalAgent {
    fn name(&self) -> &str {
        &self.spec.name
    }

    fn reset(&mut self) {
        self.end();
        self.pid = None;
        self.frame = 0;
    }

    fn act(&mut self, obs: &Observation) -> Result<Action, AgentFault> {
        let action = self.exchange(obs).map_err(|what| self.fault(what));
        self.frame += 1;
        action
    }
}

impl Drop for ExternalAgent {
    fn drop(&mut self) {
        self.end();
    }
}
