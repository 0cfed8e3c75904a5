//! Reference drives: `vc` holding a fixed lateral offset, per scene or one
//! for every scene, as `drbench oracle` chose it (its file); or the planner
//! toward each station's offset of least drift by a dataset's labels
//! (`stations`, the perception oracle). They are not agents that perceive
//! anything: they say how much drift a car could save by where it drives
//! (the headroom), against which every agent is read.

mod stations;

pub use stations::{station_oracle, StationTargets};

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use agents::{Action, Agent, AgentFault, Observation, Stanley};
use anyhow::{bail, Context, Result};
use serde::{Deserialize, Serialize};
use sim::Scene;

use crate::episode::lateral::check_lateral_offset;

/// What `drbench oracle` writes: the offsets it drove, the drift of each,
/// and the offset chosen (per scene, or one for all of them).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OracleFile {
    /// `per_scene`: each scene's own best offset; `one_for_all`: the single
    /// offset best over all the scenes (a rule that needs no perception).
    pub kind: ChoiceKind,
    /// The command that wrote it.
    pub command: String,
    /// The drbench build that drove the offsets.
    pub drbench_version: String,
    /// The sensor variant driven (`default`, or one of `drbench study --sensor`'s).
    pub sensor: String,
    /// The seeds the choice was made on (not the benchmark's).
    pub seeds: Vec<u64>,
    /// The offsets tried (m, + left of the road's centre line).
    pub offsets_m: Vec<f64>,
    /// Per scene, what each offset drifted.
    pub scenes: Vec<SceneOffsets>,
    /// With `one_for_all`: the offset chosen for every scene, and each
    /// offset's mean APE relative to `vc` in its lane over the scenes.
    pub one_for_all: Option<OneForAll>,
}

/// Which choice an oracle file holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ChoiceKind {
    /// Each scene's own best offset.
    PerScene,
    /// One offset for every scene.
    OneForAll,
}

/// One scene's drift at each offset, over the oracle's seeds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SceneOffsets {
    /// The scene's name.
    pub scene: String,
    /// Its file's hash (FNV-1a, as in `metrics.json`): a choice made on
    /// another version of the scene is refused.
    pub scene_hash: String,
    /// `vc` in its lane: APE xy mean over the seeds and the 95% half-width (m).
    pub lane: OffsetDrift,
    /// Each offset that fits the road, in order.
    pub offsets: Vec<OffsetDrift>,
    /// The safe offset of least mean APE (m); the lane's centre if no offset is safe.
    pub best_offset_m: f64,
}

/// APE xy over the oracle's seeds at one offset.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct OffsetDrift {
    /// The offset held (m); for the lane, the lane's centre.
    pub offset_m: f64,
    /// Mean over the seeds of the episodes' mean APE xy (m).
    pub ape_xy_m: f64,
    /// Half-width of its 95% interval (Student's t over the seeds; m);
    /// none with a single seed.
    pub ci95_m: Option<f64>,
    /// Seeds finished.
    pub seeds: usize,
    /// Collisions over those seeds' episodes.
    #[serde(default)]
    pub collisions: u32,
    /// Road departures over those seeds' episodes.
    #[serde(default)]
    pub road_departures: u32,
}

impl OffsetDrift {
    /// Neither a collision nor a road departure on any seed: an offset the
    /// oracle may choose (a reference that crashes is none).
    pub fn safe(&self) -> bool {
        self.collisions == 0 && self.road_departures == 0
    }
}

/// The single offset best over all scenes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OneForAll {
    /// The offset chosen (m).
    pub offset_m: f64,
    /// Per offset fitting every scene and safe on all of them: (offset, the
    /// mean over scenes of its APE divided by that scene's `vc` in its lane).
    pub relative_ape: Vec<(f64, f64)>,
}

impl OracleFile {
    /// Reads and checks an oracle file, and the FNV-1a of its bytes; errors
    /// name the file.
    pub fn load(path: &Path) -> Result<(OracleFile, u64)> {
        // Some kilobytes per scene: a file far larger is not one.
        const MAX_BYTES: u64 = 16 << 20;
        let size = std::fs::metadata(path).with_context(|| format!("{}: cannot read", path.display()))?.len();
        if size > MAX_BYTES {
            bail!("{}: {size} bytes, more than an oracle file's limit of {MAX_BYTES}", path.display());
        }
        let text = std::fs::read(path).with_context(|| format!("{}: cannot read", path.display()))?;
        let file: OracleFile = serde_json::from_slice(&text)
            .with_context(|| format!("{}: not an oracle file (written by `drbench oracle`)", path.display()))?;
        let finite = |v: f64| v.is_finite();
        for s in &file.scenes {
            if !finite(s.best_offset_m) {
                bail!("{}: scenes[{}].best_offset_m is not a finite number", path.display(), s.scene);
            }
        }
        match (&file.kind, &file.one_for_all) {
            (ChoiceKind::OneForAll, None) => {
                bail!("{}: kind one_for_all without its one_for_all field", path.display())
            }
            (ChoiceKind::OneForAll, Some(o)) if !finite(o.offset_m) => {
                bail!("{}: one_for_all.offset_m is not a finite number", path.display())
            }
            _ => {}
        }
        Ok((file, util::fnv1a(&text)))
    }

    /// The offset this file holds on `scene` (m), or why it has none.
    pub fn offset_for(&self, scene: &Scene) -> Result<f64, String> {
        if let (ChoiceKind::OneForAll, Some(o)) = (self.kind, &self.one_for_all) {
            return Ok(o.offset_m);
        }
        let s = self.scenes.iter().find(|s| s.scene == scene.name).ok_or_else(|| {
            format!("has no offset for scene `{}` (run `drbench oracle` on {})", scene.name, scene.file.display())
        })?;
        let hash = format!("{:016x}", scene.content_hash);
        if s.scene_hash != hash {
            return Err(format!(
                "chose its offset for `{}` on another version of {} (scene hash {}, the file's is {hash})",
                scene.name,
                scene.file.display(),
                s.scene_hash
            ));
        }
        Ok(s.best_offset_m)
    }
}

/// A reference of a run: `vc` holding the offsets an oracle file chose,
/// or the planner toward a dataset's stations' offsets.
#[derive(Clone, Debug, PartialEq)]
pub struct OffsetReference {
    /// Its name in directories and summaries.
    pub name: String,
    /// The oracle file, or the dataset's directory.
    pub file: PathBuf,
    /// Per scene name, where it drives.
    pub targets: BTreeMap<String, Target>,
    /// FNV-1a of the file's bytes (the dataset's manifest's): a changed
    /// choice is driven again.
    pub fingerprint: String,
}

/// Where a reference drives on one scene.
#[derive(Clone, Debug, PartialEq)]
pub enum Target {
    /// `vc` holding this offset (m).
    Hold(f64),
    /// The planner toward each station's offset.
    Stations(std::sync::Arc<StationTargets>),
}

impl OffsetReference {
    /// Parses `NAME=FILE` and takes each of `scenes`' offsets from FILE,
    /// refusing a scene it has no offset for or whose road the offset is off.
    /// A directory FILE is a dataset (`drbench dataset`): the perception
    /// oracle of its stations.
    pub fn parse(arg: &str, scenes: &[std::sync::Arc<Scene>]) -> Result<OffsetReference> {
        let (name, file) = arg
            .split_once('=')
            .with_context(|| format!("--reference `{arg}`: expected NAME=FILE, e.g. oracle-offset=oracle.json"))?;
        let name = name.trim();
        if !agents::is_plain_name(name) {
            bail!("--reference `{name}`: a name is 1 to 40 letters, digits, `_` or `-`, starting with a letter");
        }
        let file = PathBuf::from(file.trim());
        if file.is_dir() {
            return Self::of_dataset(name, file, scenes);
        }
        let (oracle, hash) = OracleFile::load(&file).with_context(|| format!("--reference {name}"))?;
        let mut targets = BTreeMap::new();
        for scene in scenes {
            let d =
                oracle.offset_for(scene).map_err(|e| anyhow::anyhow!("--reference {name}: {} {e}", file.display()))?;
            check_lateral_offset(scene, d).with_context(|| format!("--reference {name}: {}", file.display()))?;
            targets.insert(scene.name.clone(), Target::Hold(d));
        }
        Ok(OffsetReference { name: name.to_string(), file, targets, fingerprint: format!("{hash:016x}") })
    }

    /// The perception oracle of the dataset in `dir` on `scenes`.
    fn of_dataset(name: &str, dir: PathBuf, scenes: &[std::sync::Arc<Scene>]) -> Result<OffsetReference> {
        let (manifest, hash) =
            ranker::dataset::Manifest::load_hashed(&dir).with_context(|| format!("--reference {name}"))?;
        let targets = StationTargets::of_dataset(&manifest, scenes)
            .with_context(|| format!("--reference {name}: {}", dir.display()))?
            .into_iter()
            .map(|(scene, t)| (scene, Target::Stations(std::sync::Arc::new(t))))
            .collect();
        let fingerprint = format!("stations {hash:016x}");
        Ok(OffsetReference { name: name.to_string(), file: dir, targets, fingerprint })
    }

    /// One offset for every scene (the oracle's own drives).
    pub fn fixed(name: String, offset_m: f64, scenes: &[std::sync::Arc<Scene>]) -> OffsetReference {
        let targets = scenes.iter().map(|s| (s.name.clone(), Target::Hold(offset_m))).collect();
        OffsetReference { name, file: PathBuf::new(), targets, fingerprint: format!("{offset_m:+.4}") }
    }

    /// A fresh drive of `scene`.
    pub fn build(&self, scene: &Scene) -> Result<Box<dyn Agent>> {
        Ok(match self.targets.get(&scene.name) {
            Some(Target::Hold(d)) => Box::new(Named { name: self.name.clone(), agent: Stanley::holding(*d) }),
            Some(Target::Stations(t)) => Box::new(Named { name: self.name.clone(), agent: station_oracle(t.clone()) }),
            None => bail!("reference {} has no offset for scene {}", self.name, scene.name),
        })
    }
}

/// An agent under the reference's name: `vc` holding an offset, or the
/// perception oracle.
pub(crate) struct Named<A> {
    pub(crate) name: String,
    pub(crate) agent: A,
}

impl<A: Agent> Agent for Named<A> {
    fn name(&self) -> &str {
        &self.name
    }

    fn reset(&mut self) {
        self.agent.reset();
    }

    fn act(&mut self, obs: &Observation) -> Result<Action, AgentFault> {
        self.agent.act(obs)
    }
}
