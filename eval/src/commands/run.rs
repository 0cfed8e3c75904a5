//! `drbench run`: every (scene, agent, seed) episode, in parallel, resumable,
//! shardable, then the summary.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use anyhow::{bail, Context, Result};
use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use ranker::DriftRanker;
use rayon::prelude::*;
use sim::Scene;

use crate::episode::reference::OffsetReference;
use crate::episode::repeat;
use crate::episode::roster::{self, AgentChoice};
use crate::episode::{run_observed, EpisodeObserver, OnScan, Timeout};
use crate::io::kitti::{self, KittiWriter};
use crate::io::output::{self, EpisodeKey};
use crate::io::plots;
use crate::io::recording::Recorder;
use crate::measure::groups::SummaryOptions;
use crate::measure::metrics::{EpisodeMetrics, EpisodeTiming};
use crate::measure::summary::Summary;
use util::write_atomic;

/// Seeds per (scene, agent) of `drbench run` by default: enough for a 95%
/// interval per scene, and the 3 x 10 x 5 episodes fit in the benchmark's
/// 10-minute budget on 2 cores (522-527 s measured, docs/benchmarks.md).
pub const DEFAULT_SEEDS: u64 = 5;

/// What `drbench run` runs, and how (also its command-line arguments).
#[derive(Clone, Debug, clap::Args)]
pub struct RunOptions {
    /// Scene files.
    #[arg(required = true)]
    pub scenes: Vec<PathBuf>,
    /// Comma-separated agents [default: vc,ladfn,ours and every --agent-cmd].
    #[arg(long, value_delimiter = ',')]
    pub agents: Vec<String>,
    /// An external agent, a program driving over the process protocol
    /// (docs/agent-protocol.md), e.g. mine="python3 my_agent.py"; repeatable.
    #[arg(long = "agent-cmd", value_name = "NAME=COMMAND")]
    pub agent_cmd: Vec<String>,
    /// Seconds an external agent may take to answer an observation; a
    /// later answer ends its episode as failed.
    #[arg(long, default_value_t = 1.0, value_parser = parse_timeout)]
    pub agent_timeout: f64,
    /// Seeds per (scene, agent): FIRST..FIRST+N (see --first-seed).
    #[arg(long, default_value_t = DEFAULT_SEEDS, value_parser = clap::value_parser!(u64).range(1..))]
    pub seeds: u64,
    /// The first seed.
    #[arg(long, default_value_t = 0, value_parser = clap::value_parser!(u64).range(..1 << 40))]
    pub first_seed: u64,
    /// Every seed drives the scene's exact start, as seeds did before they
    /// were repeat drives (the seed then changes only the sensor's noise
    /// and the traffic's jitter).
    #[arg(long)]
    pub exact_phase: bool,
    /// A reference drive: `vc` holding the offsets an oracle file of
    /// `drbench oracle` chose, e.g. oracle-offset=results/oracle/benchmark.json;
    /// repeatable.
    #[arg(long = "reference", value_name = "NAME=FILE")]
    pub references: Vec<String>,
    /// How the summary compares the agents (baselines, the oracle).
    #[command(flatten)]
    pub summary: SummaryOptions,
    /// Output directory (`results/runs/<UTC timestamp>` by default).
    #[arg(
        long,
        default_value_os_t = default_out_dir(),
        hide_default_value = true,
        help = "Output directory [default: results/runs/<UTC timestamp>]"
    )]
    pub out: PathBuf,
    /// Worker threads [default: all cores].
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Write an episode.rrd per episode for the rerun viewer.
    #[arg(long)]
    pub rerun: bool,
    /// With --rerun, log the lidar points every N frames.
    #[arg(long, default_value_t = 5)]
    pub rerun_scan_every: u64,
    /// Run only the K-th of N parts of the episode list (1-based).
    #[arg(long, value_parser = util::parse_shard)]
    pub shard: Option<(usize, usize)>,
    /// Wall time (s) after which an episode is stopped and the run fails
    /// naming it; the longest committed episode took 38 s
    /// (results/ablation/pole_spacing_4m/ours-seed1/timing.json).
    #[arg(long, default_value_t = 3600.0, value_parser = parse_timeout)]
    pub episode_timeout: f64,
    /// Draw progress bars on the terminal.
    #[arg(skip = true)]
    pub show_progress: bool,
    /// Also write each episode's sweeps in the KITTI odometry layout
    /// (`<scene>/<agent>-seed<N>/kitti/`), and all of the run's gathered as
    /// one KITTI odometry dataset (kitti/sequences/NN/, kitti/poses/NN.txt).
    #[arg(long)]
    pub save_scans: bool,
    /// The ranker model of `ours` [default: the built-in models/ranker.bpk].
    #[arg(long)]
    pub model: Option<PathBuf>,
}

impl RunOptions {
    /// The options of `drbench run SCENES --out OUT`, every other flag at its default.
    pub fn new(scenes: Vec<PathBuf>, out: PathBuf) -> RunOptions {
        RunOptions {
            scenes,
            agents: Vec::new(),
            agent_cmd: Vec::new(),
            agent_timeout: 1.0,
            seeds: DEFAULT_SEEDS,
            first_seed: 0,
            exact_phase: false,
            references: Vec::new(),
            summary: SummaryOptions::default(),
            out,
            jobs: None,
            rerun: false,
            rerun_scan_every: 5,
            shard: None,
            episode_timeout: 3600.0,
            show_progress: true,
            save_scans: false,
            model: None,
        }
    }
}

/// What a `drbench run` did.
pub struct RunReport {
    /// The summary over every finished episode in the directory.
    pub summary: Summary,
    /// Episodes run now.
    pub ran: usize,
    /// Episodes already finished and skipped.
    pub skipped: usize,
    /// The run's wall time (s).
    pub wall_s: f64,
    /// Wall-clock costs of the episodes run now.
    pub timings: Vec<(EpisodeKey, EpisodeTiming)>,
}

/// Loads every scene, refusing all bad ones at once and duplicate names.
pub fn load_scenes(paths: &[PathBuf]) -> Result<Vec<Arc<Scene>>> {
    let mut scenes = Vec::new();
    let mut errors = Vec::new();
    for p in paths {
        match Scene::load(p) {
            Ok(s) => scenes.push(Arc::new(s)),
            Err(e) => errors.push(e.to_string()),
        }
    }
    if !errors.is_empty() {
        bail!("{}", errors.join("\n"));
    }
    let mut names: Vec<&str> = scenes.iter().map(|s| s.name.as_str()).collect();
    names.sort();
    if let Some(w) = names.windows(2).find(|w| w[0] == w[1]) {
        bail!("two scenes are named `{}`: episode directories would collide", w[0]);
    }
    Ok(scenes)
}

/// Parses a positive, finite number of seconds.
pub fn parse_timeout(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(t) if t.is_finite() && t > 0.0 => Ok(t),
        _ => Err(format!("`{s}`: expected a positive number of seconds")),
    }
}

/// One episode to run.
pub struct Episode {
    /// The scene.
    pub scene: Arc<Scene>,
    /// The agent.
    pub agent: AgentChoice,
    /// Where its outputs go.
    pub key: EpisodeKey,
}

/// The episode list in a fixed order (scene name, agent order given, seed),
/// then the shard's share of it: every N-th episode from the K-th.
pub fn episode_list(
    scenes: &[Arc<Scene>],
    agents: &[AgentChoice],
    seeds: std::ops::Range<u64>,
    shard: Option<(usize, usize)>,
) -> Vec<Episode> {
    let mut sorted: Vec<&Arc<Scene>> = scenes.iter().collect();
    sorted.sort_by(|a, b| a.name.cmp(&b.name));
    let mut list = Vec::new();
    for scene in sorted {
        for agent in agents {
            // A reference drives only the scenes it has an offset for.
            if let AgentChoice::Reference(r) = agent {
                if !r.targets.contains_key(&scene.name) {
                    continue;
                }
            }
            for seed in seeds.clone() {
                let key = EpisodeKey { scene: scene.name.clone(), agent: agent.name().to_string(), seed };
                list.push(Episode { scene: scene.clone(), agent: agent.clone(), key });
            }
        }
    }
    match shard {
        Some((k, n)) => list.into_iter().enumerate().filter(|(i, _)| i % n == k - 1).map(|(_, e)| e).collect(),
        None => list,
    }
}

fn run_one(
    Episode { scene, agent, key }: &Episode,
    opts: &RunOptions,
    ranker: Option<&DriftRanker>,
    frames: &ProgressBar,
) -> Result<EpisodeTiming> {
    let dir = output::episode_dir(&opts.out, key);
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let (moved, phase_m) = repeat::seed_drive(scene, key.seed, opts.exact_phase);
    let scene = &Arc::new(moved);
    let mut driver = agent.build(ranker, scene, key.seed, &dir)?;
    let mut recorder =
        if opts.rerun { Some(Recorder::create(&dir.join(output::RERUN), opts.rerun_scan_every)?) } else { None };
    let mut kitti = opts.save_scans.then(|| KittiWriter::new(&dir.join(output::KITTI)));
    let mut progress = OnScan(|_| frames.inc(1));
    let mut timeout = Timeout::new(opts.episode_timeout);
    let mut observers: Vec<&mut dyn EpisodeObserver> = vec![&mut progress, &mut timeout];
    if let Some(r) = recorder.as_mut() {
        observers.push(r);
    }
    if let Some(k) = kitti.as_mut() {
        observers.push(k);
    }
    let mut out = run_observed(scene, driver.as_mut(), key.seed, &mut observers)?;
    drop(driver); // an external agent's process is reaped here
    out.metrics.start_phase_m = phase_m;
    if agent.uses_ranker() {
        out.metrics.model_hash = ranker.map(|r| r.file_hash.clone());
    }
    // The agent of the metrics is the run's name for it (a custom agent's
    // own `name()` may be another), and its fingerprint is what a resumed run
    // checks a finished episode against.
    out.metrics.agent = key.agent.clone();
    out.metrics.agent_hash = agent.fingerprint().map(str::to_string);
    if let AgentChoice::External(spec) = agent {
        out.metrics.agent_command = Some(spec.command.clone());
    }
    if let Some(k) = kitti {
        k.finish(&out.groundtruth)?;
    }
    if let Some(r) = recorder {
        r.finish()?;
    }
    write_atomic(&dir.join(output::GROUNDTRUTH), output::tum(&out.groundtruth).as_bytes())?;
    write_atomic(&dir.join(output::ODOMETRY), output::tum(&out.odometry).as_bytes())?;
    write_atomic(&dir.join(output::DIAGNOSTICS), output::diagnostics_csv(&out.diagnostics).as_bytes())?;
    write_atomic(&dir.join(output::TELEMETRY), output::telemetry_csv(&out.telemetry, &out.groundtruth).as_bytes())?;
    write_atomic(&dir.join(output::TIMING), serde_json::to_string_pretty(&out.timing)?.as_bytes())?;
    // Last: its presence marks the episode complete.
    write_atomic(&dir.join(output::METRICS), serde_json::to_string_pretty(&out.metrics)?.as_bytes())?;
    Ok(out.timing)
}

/// Runs every episode not yet finished, then writes the summary, figures and `run.json`.
pub fn run(opts: &RunOptions) -> Result<RunReport> {
    let scenes = load_scenes(&opts.scenes)?;
    let references = opts.references.iter().map(|r| OffsetReference::parse(r, &scenes)).collect::<Result<Vec<_>>>()?;
    let agents = roster::resolve(&opts.agents, &opts.agent_cmd, opts.agent_timeout, &references)?;
    run_agents(opts, &scenes, &agents)
}

/// `run` of agents already resolved on scenes already loaded.
pub fn run_agents(opts: &RunOptions, scenes: &[Arc<Scene>], agents: &[AgentChoice]) -> Result<RunReport> {
    let start = Instant::now();
    // Loaded once, before any episode, so a bad model file stops the run at once.
    let ranker = if agents.iter().any(|a| a.uses_ranker()) {
        Some(DriftRanker::load_or_built_in(opts.model.as_deref())?)
    } else {
        None
    };
    if opts.seeds == 0 {
        bail!("--seeds must be at least 1");
    }
    let seeds = opts.first_seed..opts.first_seed + opts.seeds;
    let list = episode_list(scenes, agents, seeds, opts.shard);
    let (todo, done): (Vec<_>, Vec<_>) = list.into_iter().partition(|e| {
        let model = ranker.as_ref().filter(|_| e.agent.uses_ranker()).map(|r| r.file_hash.as_str());
        let hash = format!("{:016x}", e.scene.content_hash);
        let dir = output::episode_dir(&opts.out, &e.key);
        let (_, phase) = repeat::seed_drive(&e.scene, e.key.seed, opts.exact_phase);
        output::finished_metrics(&dir, &hash, model, e.agent.fingerprint()).is_none_or(|m| m.start_phase_m != phase)
    });

    let multi = MultiProgress::new();
    if !opts.show_progress {
        multi.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    let episodes = multi.add(ProgressBar::new(todo.len() as u64));
    episodes
        .set_style(ProgressStyle::with_template("episodes {bar:30} {pos}/{len} {elapsed_precise} eta {eta}").unwrap());
    let total_frames: u64 = todo
        .iter()
        .map(|e| (e.scene.spec.ego.run_length / e.scene.spec.ego.v_des / e.scene.lidar.period * 1.1) as u64)
        .sum();
    let frames = multi.add(ProgressBar::new(total_frames));
    frames.set_style(ProgressStyle::with_template("frames   {bar:30} {pos}/~{len} {per_sec}").unwrap());

    let pool = rayon::ThreadPoolBuilder::new().num_threads(opts.jobs.unwrap_or(0)).build()?;
    // Every episode runs even when one fails (each finished one is kept),
    // and the first failure in episode order is reported, whichever thread
    // met it first. One episode a rayon job: rayon's default splitting
    // leaves each thread a run of episodes that no idle thread can steal
    // from, and the 5-seed benchmark spent 67 of its 623 s on one core.
    let outcomes: Vec<Result<(EpisodeKey, EpisodeTiming)>> = pool.install(|| {
        todo.par_iter()
            .with_max_len(1)
            .map(|e| {
                let t = run_one(e, opts, ranker.as_ref(), &frames)
                    .with_context(|| format!("episode {}", e.key.dir_name()))?;
                episodes.inc(1);
                Ok((e.key.clone(), t))
            })
            .collect()
    });
    let failed = outcomes.iter().filter(|o| o.is_err()).count();
    let mut timings = Vec::with_capacity(outcomes.len());
    for outcome in outcomes {
        match outcome {
            Ok(t) => timings.push(t),
            Err(e) if failed > 1 => return Err(e.context(format!("{failed} episodes failed; the first"))),
            Err(e) => return Err(e),
        }
    }
    episodes.finish_and_clear();
    frames.finish_and_clear();

    let metrics = output::collect_metrics(&opts.out)?;
    if opts.save_scans {
        let episodes: Vec<_> = metrics.iter().map(|m| (m.scene.clone(), m.agent.clone(), m.seed)).collect();
        kitti::gather_sequences(&opts.out, &episodes)?;
    }
    let summary = Summary::new(metrics, &opts.summary);
    summary.write(&opts.out)?;
    plots::write_all(&summary, std::slice::from_ref(&opts.out), &opts.out)?;
    let wall_s = start.elapsed().as_secs_f64();
    write_atomic(
        &opts.out.join("run.json"),
        serde_json::to_string_pretty(&provenance(wall_s, &timings, &opts.out))?.as_bytes(),
    )?;
    Ok(RunReport { summary, ran: timings.len(), skipped: done.len(), wall_s, timings })
}

/// `run.json`: how this invocation ran (not reproducible: kept out of the
/// summary): the command, the commit, the machine's cores, the wall time.
fn provenance(wall_s: f64, timings: &[(EpisodeKey, EpisodeTiming)], out: &Path) -> serde_json::Value {
    let git = |args: &[&str]| {
        std::process::Command::new("git")
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    let mean = EpisodeTiming::mean(timings.iter().map(|(_, t)| t));
    serde_json::json!({
        "command": std::env::args().collect::<Vec<_>>().join(" "),
        "commit": git(&["rev-parse", "HEAD"]),
        "uncommitted_changes": uncommitted_changes_outside(out, &git),
        "drbench_version": crate::VERSION,
        "cores": crate::commands::cores(),
        "episodes_run": timings.len(),
        "wall_s": (wall_s * 10.0).round() / 10.0,
        "per_frame_ms_means": {
            "simulator": mean.sim_ms_mean,
            "odometry": mean.odometry_ms_mean,
            "agent": mean.agent_ms_mean,
        },
    })
}

/// Whether the tree has uncommitted changes outside the run's own output
/// directory `out` (none if git cannot say): a run that rewrites a committed
/// results directory does not make its own tree unclean. git leaves `out`
/// out itself, by an excluding pathspec from the tree's top.
fn uncommitted_changes_outside(out: &Path, git: &dyn Fn(&[&str]) -> Option<String>) -> Option<bool> {
    let top = PathBuf::from(git(&["rev-parse", "--show-toplevel"])?);
    let own = out.canonicalize().ok().and_then(|o| o.strip_prefix(&top).ok().map(|p| p.display().to_string()));
    let exclude = own.as_deref().map(|own| format!(":(top,exclude){own}"));
    if own.as_deref() == Some("") {
        return Some(false); // the run's outputs are the whole tree
    }
    let mut args = vec!["status", "--porcelain", "--untracked-files=no", "--", ":/"];
    args.extend(exclude.as_deref());
    git(&args).map(|s| !s.is_empty())
}

/// `drbench report`: merges the finished episodes of several run (or shard)
/// directories into one summary in `out`.
pub fn report(dirs: &[PathBuf], out: &Path, options: &SummaryOptions) -> Result<Summary> {
    let mut all = Vec::new();
    for d in dirs {
        let found = output::collect_metrics(d)?;
        if found.is_empty() {
            bail!("{}: no finished episodes (DIR/<scene>/<agent>-seed<N>/{})", d.display(), output::METRICS);
        }
        for m in found {
            if !all.iter().any(|o: &EpisodeMetrics| o.scene == m.scene && o.agent == m.agent && o.seed == m.seed) {
                all.push(m);
            }
        }
    }
    let summary = Summary::new(all, options);
    summary.write(out)?;
    plots::write_all(&summary, dirs, out)?;
    Ok(summary)
}

/// `results/runs/<UTC timestamp>`.
pub fn default_out_dir() -> PathBuf {
    let secs =
        std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_secs()).unwrap_or(0) as i64;
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    // Civil date from days since 1970-01-01 (Howard Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    PathBuf::from(format!("results/runs/{y:04}{m:02}{d:02}T{:02}{:02}{:02}Z", rem / 3600, rem % 3600 / 60, rem % 60))
}
