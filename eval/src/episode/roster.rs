//! Which agents a run drives: the built-ins by name and external programs
//! given as `--agent-cmd NAME="COMMAND"` (docs/agent-protocol.md), resolved
//! once before any episode so that a bad name stops the run at once.

use std::path::Path;
use std::sync::Arc;
use std::time::Duration;

use agents::external::{ExternalAgent, ExternalSpec};
use agents::{Agent, AgentKind};
use anyhow::{bail, Result};
use ranker::DriftRanker;
use sim::Scene;

use crate::episode::reference::OffsetReference;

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
}

impl AgentChoice {
    /// The name in directories and summaries.
    pub fn name(&self) -> &str {
        match self {
            AgentChoice::BuiltIn(kind) => kind.name(),
            AgentChoice::External(spec) => &spec.name,
            AgentChoice::Reference(r) => &r.name,
        }
    }

    /// Whether it runs the drift ranker.
    pub fn uses_ranker(&self) -> bool {
        matches!(self, AgentChoice::BuiltIn(kind) if kind.uses_ranker())
    }

    /// An external agent's fingerprint (its command and the files it
    /// names), or a reference's (its oracle file).
    pub fn fingerprint(&self) -> Option<&str> {
        match self {
            AgentChoice::BuiltIn(_) => None,
            AgentChoice::External(spec) => Some(&spec.fingerprint),
            AgentChoice::Reference(r) => Some(&r.fingerprint),
        }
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
        assert!(
            err(&["nope"], &["mine=true"]).contains("unknown agent `nope` (known: vc, ladfn, ours, ours-lidar, mine")
        );
        assert!(err(&["vc", "vc"], &[]).contains("named twice"));
        assert!(err(&[], &["mine=true", "mine=false"]).contains("two agents are named `mine`"));
        assert!(err(&[], &["vc=true"]).contains("built-in agent's name"));
        assert!(err(&[], &["../x=true"]).contains("an agent's name is"));
        assert!(err(&[], &["python3 x.py"]).contains("expected NAME=COMMAND"));
        assert!(err(&[], &["mine="]).contains("the command is empty"));
        assert!(err(&[], &["mine=python3 'x.py"]).contains("unbalanced quotes"));
    }
}
