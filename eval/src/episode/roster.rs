//! Which agents a run drives: the built-ins by name, external programs
//! given as `--agent-cmd NAME="COMMAND"` (docs/agent-protocol.md), oracle
//! references, and Rust agents of a library user's own (`CustomAgent`,
//! examples/my_agent.rs), resolved once before any episode so that a bad
//! name stops the run at once.

use std::path::Path;
use std::sync::Arc;
use std::time::Duration;

use agents::external::{ExternalAgent, ExternalSpec};
use agents::{Agent, AgentKind};
use anyhow::{bail, Result};
use ranker::DriftRanker;
use sim::Scene;

use crate::episode::reference::OffsetReference;

/// The FNV-1a hash of the offset ranker built into the binary.
fn built_in_offset_model_hash() -> &'static str {
    static HASH: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    HASH.get_or_init(|| format!("{:016x}", util::fnv1a(ranker::inference::offset_ranker::BUILT_IN_OFFSET_MODEL)))
}

/// The stderr of an external agent, in its episode's directory.
pub const AGENT_LOG: &str = "agent.log";

/// One agent of a run.
#[derive(Clone, Debug, PartialEq)]
pub enum AgentChoice {
    /// Compiled in.
    BuiltIn(AgentKind),
    /// Another program, over the process protocol.
    External(Arc<ExternalSpec>),
    /// `vc` holding the offsets an oracle file chose (`--reference`).
    Reference(Arc<OffsetReference>),
    /// A Rust agent of the library user's own, made by its constructor.
    Custom(Arc<CustomAgent>),
}

/// A Rust agent of your own in a run: its name in directories and
/// summaries, a version (its episodes are driven again when it changes), and
/// the constructor of a fresh agent for each episode, given the episode's
/// scene and seed.
pub struct CustomAgent {
    /// The name in directories and summaries; not a built-in agent's.
    pub name: String,
    /// Say what the agent is (e.g. "hold 1.25 m, v2"): a finished episode
    /// of another version is driven again.
    pub version: String,
    /// A fresh agent for an episode of (scene, seed).
    #[allow(clippy::type_complexity)]
    pub make: Box<dyn Fn(&Scene, u64) -> Box<dyn Agent> + Send + Sync>,
}

impl std::fmt::Debug for CustomAgent {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.debug_struct("CustomAgent").field("name", &self.name).field("version", &self.version).finish()
    }
}

/// Two custom agents are the same agent when their names are.
impl PartialEq for CustomAgent {
    fn eq(&self, other: &Self) -> bool {
        self.name == other.name
    }
}

impl AgentChoice {
    /// The name in directories and summaries.
    pub fn name(&self) -> &str {
        match self {
            AgentChoice::BuiltIn(kind) => kind.name(),
            AgentChoice::External(spec) => &spec.name,
            AgentChoice::Reference(r) => &r.name,
            AgentChoice::Custom(c) => &c.name,
        }
    }

    /// Whether it runs the drift ranker.
    pub fn uses_ranker(&self) -> bool {
        matches!(self, AgentChoice::BuiltIn(kind) if kind.uses_ranker())
    }

    /// An external agent's fingerprint (its command and the files it
    /// names), a reference's (its oracle file), a custom agent's version, or
    /// the offset ranker's built-in model's hash.
    pub fn fingerprint(&self) -> Option<&str> {
        match self {
            // The offset ranker's model is its own, built in: a build with
            // another drives its episodes again.
            AgentChoice::BuiltIn(AgentKind::OffsetRanker) => Some(built_in_offset_model_hash()),
            AgentChoice::BuiltIn(_) => None,
            AgentChoice::External(spec) => Some(&spec.fingerprint),
            AgentChoice::Reference(r) => Some(&r.fingerprint),
            AgentChoice::Custom(c) => Some(&c.version),
        }
    }

    /// A custom agent in a run: `make` builds a fresh one for each episode.
    /// Its name is a plain one (`agents::is_plain_name`), not a built-in's.
    pub fn custom(
        name: &str,
        version: &str,
        make: impl Fn(&Scene, u64) -> Box<dyn Agent> + Send + Sync + 'static,
    ) -> Result<AgentChoice> {
        if !agents::is_plain_name(name) || name.parse::<AgentKind>().is_ok() {
            bail!(
                "custom agent `{name}`: a name is 1 to 40 letters, digits, `_` or `-`, starting with a letter, and not a built-in agent's"
            );
        }
        Ok(AgentChoice::Custom(Arc::new(CustomAgent {
            name: name.into(),
            version: version.into(),
            make: Box::new(make),
        })))
    }

    /// A fresh agent for the episode (`scene`, `seed`) whose directory is `dir`.
    pub fn build(
        &self,
        ranker: Option<&DriftRanker>,
        scene: &Arc<Scene>,
        seed: u64,
        dir: &Path,
    ) -> Result<Box<dyn Agent>> {
        Ok(match self {
            AgentChoice::BuiltIn(kind) => kind.build(ranker)?,
            AgentChoice::External(spec) => {
                Box::new(ExternalAgent::new(spec.clone(), scene.clone(), seed, dir.join(AGENT_LOG)))
            }
            AgentChoice::Reference(r) => r.build(scene)?,
            AgentChoice::Custom(c) => (c.make)(scene, seed),
        })
    }
}

/// The agents named in `--agents` (all built-ins and every external agent
/// and reference if none are named), with the external ones of
/// `--agent-cmd` and the references of `--reference`.
pub fn resolve(
    names: &[String],
    commands: &[String],
    timeout_s: f64,
    references: &[OffsetReference],
) -> Result<Vec<AgentChoice>> {
    let mut external = Vec::new();
    for c in commands {
        let spec = ExternalSpec::parse(c, Duration::from_secs_f64(timeout_s))
            .map_err(|e| anyhow::anyhow!("--agent-cmd {e}"))?;
        if external.iter().any(|o: &ExternalSpec| o.name == spec.name) {
            bail!("--agent-cmd: two agents are named `{}`", spec.name);
        }
        external.push(spec);
    }
    let mut external: Vec<AgentChoice> = external.into_iter().map(|s| AgentChoice::External(Arc::new(s))).collect();
    for r in references {
        if r.name.parse::<AgentKind>().is_ok() || external.iter().any(|e| e.name() == r.name) {
            bail!("--reference {}: an agent of that name is already in the run", r.name);
        }
        external.push(AgentChoice::Reference(Arc::new(r.clone())));
    }
    if names.is_empty() {
        return Ok(AgentKind::ALL.into_iter().map(AgentChoice::BuiltIn).chain(external).collect());
    }
    let mut chosen: Vec<AgentChoice> = Vec::new();
    for name in names {
        let choice = match name.parse::<AgentKind>() {
            Ok(kind) => AgentChoice::BuiltIn(kind),
            Err(_) => match external.iter().find(|e| e.name() == name) {
                Some(e) => e.clone(),
                None => {
                    let known: Vec<&str> =
                        AgentKind::names().into_iter().chain(external.iter().map(|e| e.name())).collect();
                    bail!(
                        "--agents: unknown agent `{name}` (known: {}; add others with --agent-cmd NAME=COMMAND)",
                        known.join(", ")
                    );
                }
            },
        };
        if chosen.contains(&choice) {
            bail!("--agents: `{name}` is named twice");
        }
        chosen.push(choice);
    }
    Ok(chosen)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(list: &[AgentChoice]) -> Vec<&str> {
        list.iter().map(AgentChoice::name).collect()
    }

    #[test]
    fn external_agents_join_the_built_ins_by_default_and_are_named_like_them() {
        let cmd = vec!["mine=python3 examples/agents/keep_lane.py".to_string()];
        assert_eq!(names(&resolve(&[], &cmd, 1.0, &[]).unwrap()), ["vc", "ladfn", "ours", "mine"]);
        let picked = resolve(&["mine".into(), "vc".into()], &cmd, 1.0, &[]).unwrap();
        assert_eq!(names(&picked), ["mine", "vc"]);
        let AgentChoice::External(spec) = &picked[0] else { panic!("mine is external") };
        assert_eq!(spec.argv, ["python3", "examples/agents/keep_lane.py"]);
        assert_eq!(spec.timeout, Duration::from_secs(1));
        assert!(!picked[0].uses_ranker() && picked[0].fingerprint().is_some() && picked[1].fingerprint().is_none());
    }

    #[test]
    fn bad_agent_lists_are_refused_naming_the_flag() {
        let err = |names: &[&str], cmds: &[&str]| {
            let names: Vec<String> = names.iter().map(|s| s.to_string()).collect();
            let cmds: Vec<String> = cmds.iter().map(|s| s.to_string()).collect();
            resolve(&names, &cmds, 1.0, &[]).unwrap_err().to_string()
        };
        assert!(err(&["nope"], &["mine=true"])
            .contains("unknown agent `nope` (known: vc, ladfn, ours, ours-lidar, view-ranker, offset-ranker, mine"));
        assert!(err(&["vc", "vc"], &[]).contains("named twice"));
        assert!(err(&[], &["mine=true", "mine=false"]).contains("two agents are named `mine`"));
        assert!(err(&[], &["vc=true"]).contains("built-in agent's name"));
        assert!(err(&[], &["../x=true"]).contains("an agent's name is"));
        assert!(err(&[], &["python3 x.py"]).contains("expected NAME=COMMAND"));
        assert!(err(&[], &["mine="]).contains("the command is empty"));
        assert!(err(&[], &["mine=python3 'x.py"]).contains("unbalanced quotes"));
    }
}
