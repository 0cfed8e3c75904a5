//! `drbench oracle`: how much drift a car could save by where it drives.
//! `vc` holds each of several fixed lateral offsets on seeds the benchmark
//! does not use (repeat drives, as the benchmark's), and each scene's offset
//! of least mean APE among those without a collision or a road departure
//! on any seed is written down, or with `--one-for-all` the single
//! offset best over all the scenes given (a rule that needs no perception,
//! chosen on training scenes). `run --reference NAME=FILE` then drives it on
//! the benchmark's own seeds.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::sync::Arc;

use agents::AgentKind;
use anyhow::{bail, Result};
use sim::Scene;

use crate::commands::run::{self, load_scenes, RunOptions};
use crate::episode::lateral::check_lateral_offset;
use crate::episode::reference::{ChoiceKind, OffsetDrift, OffsetReference, OneForAll, OracleFile, SceneOffsets};
use crate::episode::roster::AgentChoice;
use crate::io::output;
use crate::measure::groups::SummaryOptions;
use crate::measure::metrics::EpisodeMetrics;
use crate::measure::stats::mean_ci95;
use util::write_atomic;

/// The offsets tried by default (m): -5 to +5 every 1.25 m.
pub const DEFAULT_OFFSETS_M: [f64; 9] = [-5.0, -3.75, -2.5, -1.25, 0.0, 1.25, 2.5, 3.75, 5.0];

/// What `drbench oracle` drives, and where it writes (also its arguments).
#[derive(Clone, Debug, clap::Args)]
pub struct OracleOptions {
    /// Scene files.
    #[arg(required = true)]
    pub scenes: Vec<PathBuf>,
    /// Seeds of the choice: FIRST..FIRST+N (see --first-seed).
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u64).range(1..1000))]
    pub seeds: u64,
    /// The first seed: apart from the benchmark's 0..10.
    #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u64).range(..1 << 40))]
    pub first_seed: u64,
    /// Lateral offsets to hold (m, + left of the road's centre line,
    /// comma-separated); an offset off a scene's road is left out there.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true, default_values_t = DEFAULT_OFFSETS_M)]
    pub offsets: Vec<f64>,
    /// Choose one offset for every scene (the best mean of APE relative to
    /// `vc` in its lane over the scenes) instead of each scene's own.
    #[arg(long)]
    pub one_for_all: bool,
    /// The oracle file to write (JSON).
    #[arg(long)]
    pub out: PathBuf,
    /// Where the drives are kept, so that an interrupted choice resumes
    /// [default: OUT with `.runs` for its extension].
    #[arg(long)]
    pub runs: Option<PathBuf>,
    /// Worker threads [default: all cores].
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Drive with this sensor variant (`drbench study --sensor`'s names): does
    /// the choice hang on the sensor model?
    #[arg(long, default_value = "default")]
    pub sensor: String,
    /// The command as typed, for the file.
    #[arg(skip)]
    pub command: String,
}

/// A reference's name for `vc` holding `offset_m`, e.g. `vc@+1.25`.
fn offset_name(offset_m: f64) -> String {
    format!("vc@{offset_m:+.2}")
}

/// Drives every offset (and `vc` in its lane) on every scene, then writes
/// and returns the oracle file.
pub fn choose(opts: &OracleOptions) -> Result<OracleFile> {
    let mut scenes = load_scenes(&opts.scenes)?;
    for scene in &mut scenes {
        crate::commands::study::sensor_variant(Arc::make_mut(scene), &opts.sensor)?;
    }
    let offsets = offsets_to_try(opts, &scenes)?;
    // Each offset on the scenes whose road it fits.
    let fits =
        |o: f64| -> Vec<Arc<Scene>> { scenes.iter().filter(|s| check_lateral_offset(s, o).is_ok()).cloned().collect() };
    let mut agents = vec![AgentChoice::BuiltIn(AgentKind::Vc)];
    for &o in &offsets {
        let on = fits(o);
        if !on.is_empty() {
            agents.push(AgentChoice::Reference(Arc::new(OffsetReference::fixed(offset_name(o), o, &on))));
        }
    }
    let runs = opts.runs.clone().unwrap_or_else(|| opts.out.with_extension("runs"));
    let run_opts = RunOptions {
        seeds: opts.seeds,
        first_seed: opts.first_seed,
        summary: SummaryOptions { baselines: vec!["vc".into()], ..SummaryOptions::default() },
        jobs: opts.jobs,
        ..RunOptions::new(opts.scenes.clone(), runs.clone())
    };
    run::run_agents(&run_opts, &scenes, &agents)?;
    let episodes = output::collect_metrics(&runs)?;
    let seeds: Vec<u64> = (opts.first_seed..opts.first_seed + opts.seeds).collect();
    let drift = |scene: &Scene, agent: &str, offset_m: f64| drift_of(&episodes, &seeds, &runs, scene, agent, offset_m);
    let mut per_scene = Vec::new();
    for scene in &scenes {
        let lane_d = scene.spec.ego.d.unwrap_or_else(|| scene.road.lane_center(scene.spec.ego.lane));
        let lane = drift(scene, AgentKind::Vc.name(), lane_d)?;
        let tried = offsets
            .iter()
            .filter(|&&o| check_lateral_offset(scene, o).is_ok())
            .map(|&o| drift(scene, &offset_name(o), o))
            .collect::<Result<Vec<_>>>()?;
        per_scene.push(SceneOffsets {
            scene: scene.name.clone(),
            scene_hash: format!("{:016x}", scene.content_hash),
            best_offset_m: best_offset(&tried, lane_d),
            lane,
            offsets: tried,
        });
    }
    let one_for_all = opts.one_for_all.then(|| one_for_all(&per_scene, &offsets));
    let file = OracleFile {
        kind: if opts.one_for_all { ChoiceKind::OneForAll } else { ChoiceKind::PerScene },
        command: opts.command.clone(),
        drbench_version: crate::VERSION.to_string(),
        sensor: opts.sensor.clone(),
        seeds,
        offsets_m: offsets,
        scenes: per_scene,
        one_for_all,
    };
    write_atomic(&opts.out, serde_json::to_string_pretty(&file)?.as_bytes())?;
    Ok(file)
}

/// `--offsets` sorted and deduplicated; with `--one-for-all` only those
/// that fit every scene's road. Refused: none finite, or a scene none fits.
fn offsets_to_try(opts: &OracleOptions, scenes: &[Arc<Scene>]) -> Result<Vec<f64>> {
    if opts.offsets.is_empty() || opts.offsets.iter().any(|o| !o.is_finite()) {
        bail!("--offsets: give finite offsets in metres, e.g. --offsets=-2.5,0,2.5");
    }
    let mut offsets = opts.offsets.clone();
    offsets.sort_by(f64::total_cmp);
    offsets.dedup();
    if opts.one_for_all {
        offsets.retain(|&o| scenes.iter().all(|s| check_lateral_offset(s, o).is_ok()));
        if offsets.is_empty() {
            bail!("--one-for-all: no offset of --offsets fits the road of every scene");
        }
    }
    if let Some(s) = scenes.iter().find(|s| offsets.iter().all(|&o| check_lateral_offset(s, o).is_err())) {
        bail!("--offsets: none fits the road of {} ({})", s.name, s.file.display());
    }
    Ok(offsets)
}

/// `agent`'s drift on `scene` over `seeds`, from the run's `episodes`
/// (all of them must have finished), with its collisions and departures.
fn drift_of(
    episodes: &[EpisodeMetrics],
    seeds: &[u64],
    runs: &std::path::Path,
    scene: &Scene,
    agent: &str,
    offset_m: f64,
) -> Result<OffsetDrift> {
    let of = || episodes.iter().filter(|m| m.scene == scene.name && m.agent == agent && seeds.contains(&m.seed));
    let ape: Vec<f64> = of().filter(|m| m.failure.is_none()).map(|m| m.ape_xy_m.mean).collect();
    if ape.len() != seeds.len() {
        bail!("{}: {} of {} seeds of {agent} finished in {}", scene.name, ape.len(), seeds.len(), runs.display());
    }
    let (mean, half) = mean_ci95(&ape);
    let (collisions, road_departures) = of().fold((0, 0), |(c, d), m| (c + m.collisions, d + m.road_departures));
    Ok(OffsetDrift {
        offset_m,
        ape_xy_m: util::round(mean, 5),
        ci95_m: half.is_finite().then(|| util::round(half, 5)),
        seeds: ape.len(),
        collisions,
        road_departures,
    })
}

/// The least drift among the offsets that neither collide nor leave the
/// road on any seed; `lane_d` if none is safe.
fn best_offset(tried: &[OffsetDrift], lane_d: f64) -> f64 {
    let best = tried.iter().filter(|d| d.safe()).min_by(|a, b| a.ape_xy_m.total_cmp(&b.ape_xy_m));
    best.map_or(lane_d, |b| b.offset_m)
}

/// The offset whose APE relative to each scene's `vc` in its lane is least
/// on average over the scenes (every offset fits every scene here).
fn one_for_all(scenes: &[SceneOffsets], offsets: &[f64]) -> OneForAll {
    // An offset that collides or leaves the road on any scene is no rule.
    let safe = |o: f64| scenes.iter().all(|s| s.offsets.iter().any(|d| d.offset_m == o && d.safe()));
    let relative_ape: Vec<(f64, f64)> = offsets
        .iter()
        .filter(|&&o| safe(o))
        .map(|&o| {
            let ratios: Vec<f64> = scenes
                .iter()
                .filter_map(|s| s.offsets.iter().find(|d| d.offset_m == o).map(|d| d.ape_xy_m / s.lane.ape_xy_m))
                .collect();
            (o, util::round(ratios.iter().sum::<f64>() / ratios.len() as f64, 5))
        })
        .collect();
    // With no safe offset at all, the road's centre line (every scene's lane is its own).
    let best = relative_ape.iter().min_by(|a, b| a.1.total_cmp(&b.1)).map_or(0.0, |b| b.0);
    OneForAll { offset_m: best, relative_ape }
}

/// `mean ± half-width`, or the mean alone of one seed.
fn drift_cell(d: &OffsetDrift) -> String {
    match d.ci95_m {
        Some(h) => format!("{:.3} ± {h:.3}", d.ape_xy_m),
        None => format!("{:.3}", d.ape_xy_m),
    }
}

/// The oracle file as tables: per scene the APE at each offset, the best marked.
pub fn markdown(file: &OracleFile) -> String {
    let mut s = String::new();
    let _ = write!(s, "| scene | vc in its lane |");
    for o in &file.offsets_m {
        let _ = write!(s, " {o:+.2} m |");
    }
    let _ = writeln!(s, " best (m) |\n|---|---:|{}---:|", "---:|".repeat(file.offsets_m.len()));
    for sc in &file.scenes {
        let _ = write!(s, "| {} | {} |", sc.scene, drift_cell(&sc.lane));
        for o in &file.offsets_m {
            match sc.offsets.iter().find(|d| d.offset_m == *o) {
                Some(d) if d.offset_m == sc.best_offset_m => {
                    let _ = write!(s, " **{}** |", drift_cell(d));
                }
                Some(d) if !d.safe() => {
                    let _ = write!(s, " {} ({} collisions) |", drift_cell(d), d.collisions);
                }
                Some(d) => {
                    let _ = write!(s, " {} |", drift_cell(d));
                }
                None => s.push_str(" off road |"),
            }
        }
        let _ = writeln!(s, " {:+.2} |", sc.best_offset_m);
    }
    let seeds = format!("{}-{}", file.seeds.first().unwrap_or(&0), file.seeds.last().unwrap_or(&0));
    let _ = writeln!(
        s,
        "\nAPE xy (m), mean ± 95% half-width over seeds {seeds}; an offset with a collision or a road departure on any seed is never chosen."
    );
    if let Some(o) = &file.one_for_all {
        let _ = writeln!(s, "\n| offset (m) | APE relative to vc in its lane, mean over scenes |\n|---:|---:|");
        for (d, r) in &o.relative_ape {
            let mark = if *d == o.offset_m { " (chosen)" } else { "" };
            let _ = writeln!(s, "| {d:+.2} | {r:.3}{mark} |");
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(offset_m: f64, ape_xy_m: f64, collisions: u32) -> OffsetDrift {
        OffsetDrift { offset_m, ape_xy_m, ci95_m: Some(0.01), seeds: 5, collisions, road_departures: 0 }
    }

    /// An offset that collides on any seed is never chosen, however little it drifts.
    #[test]
    fn the_oracle_chooses_the_least_drift_among_safe_offsets() {
        let tried = [at(-2.5, 0.3, 0), at(0.0, 0.1, 2), at(2.5, 0.2, 0)];
        assert_eq!(best_offset(&tried, -1.75), 2.5);
        assert_eq!(best_offset(&[at(0.0, 0.1, 1)], -1.75), -1.75);
        let scene = |name: &str, offsets: Vec<OffsetDrift>| SceneOffsets {
            scene: name.into(),
            scene_hash: String::new(),
            lane: at(-1.75, 0.4, 0),
            offsets,
            best_offset_m: 0.0,
        };
        // 0 m drifts least on both scenes but collides on one: the rule takes 2.5.
        let scenes =
            [scene("a", vec![at(0.0, 0.1, 0), at(2.5, 0.3, 0)]), scene("b", vec![at(0.0, 0.1, 3), at(2.5, 0.2, 0)])];
        let rule = one_for_all(&scenes, &[0.0, 2.5]);
        assert_eq!(rule.offset_m, 2.5);
        assert_eq!(rule.relative_ape, vec![(2.5, util::round((0.3 / 0.4 + 0.2 / 0.4) / 2.0, 5))]);
    }
}
