//! What each subcommand prints: the library's result, as text or JSON.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{bail, Context, Result};
use drbench::cli::{BenchCommand, TrainArgs};
use drbench::commands::{bench, compare, dataset, model, model_text, oracle, run, study};
use drbench::measure::groups::SummaryOptions;
use ranker::dataset::Dataset;
use ranker::TrainConfig;
use sim::scene::generate::Frontage;

use crate::stdout_error;

/// The command as typed, for manifests and provenance files.
pub(crate) fn command_line() -> String {
    std::env::args().collect::<Vec<_>>().join(" ")
}

pub(crate) fn run_command(opts: run::RunOptions) -> Result<ExitCode> {
    let report = run::run(&opts)?;
    out!("{}\n{}", report.summary.markdown(), report.summary.comparison_markdown())?;
    let mean = drbench::measure::metrics::EpisodeTiming::mean(report.timings.iter().map(|(_, t)| t));
    out!(
        "{} episodes run, {} already finished; {:.1} s wall; per frame: simulator {:.1} ms, agent {:.2} ms (means)",
        report.ran,
        report.skipped,
        report.wall_s,
        mean.sim_ms_mean,
        mean.agent_ms_mean
    )?;
    out!("results in {}", opts.out.display())?;
    Ok(ExitCode::SUCCESS)
}

pub(crate) fn oracle_command(opts: oracle::OracleOptions) -> Result<ExitCode> {
    let opts = oracle::OracleOptions { command: command_line(), ..opts };
    let file = oracle::choose(&opts)?;
    write!(std::io::stdout().lock(), "{}", oracle::markdown(&file)).map_err(stdout_error)?;
    out!("written to {}", opts.out.display())?;
    Ok(ExitCode::SUCCESS)
}

pub(crate) fn dataset_command(opts: dataset::DatasetOptions) -> Result<ExitCode> {
    let opts = dataset::DatasetOptions { command: command_line(), ..opts };
    let dataset::Generated { data, reused } = dataset::generate(&opts)?;
    let stations = data.stations(&data.scenes(), &TrainConfig::default().stations())?;
    if reused > 0 {
        out!("{reused} drives finished by an earlier run reused")?;
    }
    out!(
        "{} images from {} scenes, {} triplets and {} pairs at {} stations ({} images left out near traffic); written to {}",
        data.len(),
        data.scenes().len(),
        stations.iter().map(|s| s.triplets.len()).sum::<usize>(),
        stations.iter().map(|s| s.pairs.len()).sum::<usize>(),
        stations.len(),
        data.manifest.near_traffic_dropped.unwrap_or(0),
        opts.out.display()
    )?;
    Ok(ExitCode::SUCCESS)
}

pub(crate) fn dataset_merge_command(datasets: &[PathBuf], out: &Path) -> Result<ExitCode> {
    // The inputs are read whole before the output is written, but an input
    // overwritten by its merge would lose how it was made.
    let same =
        |a: &Path, b: &Path| a == b || a.canonicalize().ok().zip(b.canonicalize().ok()).is_some_and(|(a, b)| a == b);
    if let Some(d) = datasets.iter().find(|d| same(d, out)) {
        bail!("--out {}: is one of the datasets to merge ({}); write the merge elsewhere", out.display(), d.display());
    }
    let parts = datasets
        .iter()
        .map(|d| Ok((d.clone(), Dataset::load(d)?)))
        .collect::<Result<Vec<_>, ranker::dataset::DatasetError>>()?;
    let data = Dataset::merge(parts, &command_line())?;
    data.save(out)?;
    out!(
        "{} images from {} scenes ({} images left out near traffic); written to {}",
        data.len(),
        data.scenes().len(),
        data.manifest.near_traffic_dropped.map_or("an unrecorded number of".into(), |n| n.to_string()),
        out.display()
    )?;
    Ok(ExitCode::SUCCESS)
}

pub(crate) fn train_command(args: TrainArgs) -> Result<ExitCode> {
    let opts = model::TrainOptions {
        config: TrainConfig {
            epochs: args.epochs,
            seed: args.seed,
            loss: args.loss,
            head: args.head,
            label: args.label,
            image_seeds: args.image_seeds,
            ..TrainConfig::default()
        },
        dataset: args.dataset,
        out: args.out,
        test: args.test,
        command: command_line(),
    };
    // An epoch's line that cannot be printed does not stop the training:
    // the model and its provenance are what it is for.
    let p = model::run_training(&opts, &mut |e| {
        let _ = out!(
            "epoch {:>3}: train loss {:.4}  validation loss {:.4}  triplet accuracy {:.3} ({} triplets)  pair accuracy {:.3} ({} pairs)  {:.0} items/s  {:.1} s",
            e.epoch, e.train_loss, e.validation.loss, e.validation.accuracy, e.validation.triplets, e.validation.pair_accuracy, e.validation.pairs, e.items_per_s, e.seconds
        );
    })?;
    out!(
        "best epoch {}; model {} (provenance {})",
        p.best_epoch,
        opts.out.display(),
        model::provenance_path(&opts.out).display()
    )?;
    for (what, r) in [("validation", p.validation.as_ref()), ("test", p.test.as_ref())] {
        if let Some(r) = r {
            print_report(what, r)?;
        }
    }
    if let Some(c) = &p.choices {
        let test = c.test.as_ref().map(|(e, r)| ("test", e, r));
        for (what, e, r) in [("validation", &c.validation, &c.validation_choices)].into_iter().chain(test) {
            out!("{}", model_text::choices(what, e, r).trim_end())?;
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// A model's report on a dataset, as `train` and `explain` print it.
pub(crate) fn print_report(what: &str, r: &model::RankerReport) -> Result<()> {
    out!("{}", model_text::report(what, r).trim_end())
}

pub(crate) fn explain_command(
    dataset: &Path,
    model: Option<PathBuf>,
    against: &[PathBuf],
    against_ranks: &[PathBuf],
    ranks_out: Option<&Path>,
    out: &Path,
) -> Result<ExitCode> {
    // An offset ranker's file: its choices, scene by scene and overall.
    if let Some(offsets) = model.as_deref().and_then(|p| ranker::OffsetRanker::load(p).ok()) {
        let data = ranker::Dataset::load(dataset)?;
        let config = TrainConfig::default();
        let scenes = data.scenes();
        let groups: Vec<&[String]> = scenes.iter().map(std::slice::from_ref).chain([scenes.as_slice()]).collect();
        for (group, (e, c)) in groups.iter().zip(model::judge_offsets(&offsets, &data, dataset, &groups, &config)?) {
            let what = if group.len() == 1 { group[0].clone() } else { "all scenes".into() };
            out!("{}", model_text::choices(&what, &e, &c).trim_end())?;
        }
        return Ok(ExitCode::SUCCESS);
    }
    let ranker = ranker::DriftRanker::load_or_built_in(model.as_deref())?;
    let models = against
        .iter()
        .map(|p| Ok((p.display().to_string(), ranker::DriftRanker::load(p)?)))
        .collect::<Result<Vec<_>>>()?;
    let data = ranker::Dataset::load(dataset)?;
    let mut rivals: Vec<(String, model::RivalRanks)> =
        models.iter().map(|(n, r)| (n.clone(), model::RivalRanks::Model(r))).collect();
    for p in against_ranks {
        rivals.push((p.display().to_string(), model::RivalRanks::Given(model::read_ranks(p, data.len())?)));
    }
    for p in model::explain_pictures(&ranker, &data, out)? {
        out!("{}", p.display())?;
    }
    if let Some(path) = ranks_out {
        model::write_ranks(&ranker, &data, path)?;
        out!("{}", path.display())?;
    }
    let report = model::judge(&ranker, &rivals, &data, dataset, &data.hash(), &[], &TrainConfig::default())?;
    print_report(&format!("{} ({:?} head)", dataset.display(), ranker.head_kind()), &report)?;
    Ok(ExitCode::SUCCESS)
}

pub(crate) fn dataset_stats_command(dataset: &Path, json: bool) -> Result<ExitCode> {
    let manifest = ranker::dataset::Manifest::load(dataset)?;
    let c = ranker::evaluation::ceiling::ceiling(&manifest.samples);
    if json {
        out!("{}", serde_json::to_string_pretty(&c)?)?;
        return Ok(ExitCode::SUCCESS);
    }
    let show = |v: Option<f64>| v.map_or("-".into(), |v| format!("{v:.3}"));
    let dropped = manifest
        .near_traffic_dropped
        .map_or("images left out near traffic not recorded".into(), |n| format!("{n} images left out near traffic"));
    out!(
        "{}: {} samples, {} scenes, {} seeds, {} stations, offsets {:?} m; {dropped}",
        dataset.display(),
        c.samples,
        c.scenes,
        c.seeds,
        c.stations,
        c.offsets
    )?;
    let both =
        |a: &ranker::evaluation::ceiling::Accuracy| format!("pairs {}, triplets {}", show(a.pairs), show(a.triplets));
    let labels = [
        ("drift over the stretch (m)", Some(&c.drift)),
        ("drift rate (m/m)", c.rate.as_ref()),
        ("spread of the error over the seeds (m)", c.spread.as_ref()),
    ];
    for (name, l) in labels {
        let Some(l) = l else {
            out!("\nlabel: {name}: not recorded in this dataset")?;
            continue;
        };
        let small = |v: Option<f64>| v.map_or("-".into(), |v| format!("{v:.3e}"));
        out!(
            "\nlabel: {name}; median standard error {}, median range across a station's offsets {}",
            small(l.standard_error),
            small(l.offset_range)
        )?;
        out!(
            "split-half agreement (a perfect predictor's ceiling; chance: pairs 0.5, triplets 0.167): {}",
            both(&l.split_half)
        )?;
        for (name, a) in [
            ("left drifts less", &l.baseline_left),
            ("right drifts less", &l.baseline_right),
            ("the centre drifts less", &l.baseline_centre),
            ("further out drifts less", &l.baseline_outer),
            ("more LOAM edges drift less", &l.baseline_edges),
        ] {
            out!("baseline \"{name}\": {}", both(a))?;
        }
    }
    Ok(ExitCode::SUCCESS)
}

pub(crate) fn generate_scenes_command(
    n: u64,
    seed: u64,
    frontages: &[Frontage],
    urban: bool,
    out: &Path,
) -> Result<ExitCode> {
    std::fs::create_dir_all(out).with_context(|| format!("{}: cannot create the directory", out.display()))?;
    let scenes = if urban {
        sim::scene::generate::generate_urban(n as usize, seed)
    } else {
        sim::scene::generate::generate(n as usize, seed, frontages)
    };
    for g in scenes {
        let path = out.join(format!("{}.yaml", g.name));
        // Checked before it is written: a generated scene is always valid.
        sim::Scene::from_yaml(&g.yaml, &path)?;
        util::write_atomic(&path, g.yaml.as_bytes())?;
    }
    out!("{n} scenes of seed {seed} written to {}", out.display())?;
    Ok(ExitCode::SUCCESS)
}

pub(crate) fn validate_command(scenes: &[PathBuf]) -> Result<ExitCode> {
    let mut bad = 0;
    // Every scene is checked even when its "ok" line cannot be printed
    // (`| head -1`): the exit status says whether all are valid.
    let mut printed = Ok(());
    for path in scenes {
        match sim::Scene::load(path) {
            Ok(s) if printed.is_ok() => {
                printed = out!(
                    "ok {}: road {:.0} m, run {:.0} m, {} primitives, {} traffic",
                    path.display(),
                    s.road.length(),
                    s.spec.ego.run_length,
                    sim::layout::static_primitives(&s).len(),
                    s.spec.traffic.len()
                )
            }
            Ok(_) => {}
            Err(e) => {
                eprintln!("{e}");
                bad += 1;
            }
        }
    }
    if bad > 0 {
        return Ok(ExitCode::FAILURE);
    }
    printed.map(|()| ExitCode::SUCCESS)
}

pub(crate) fn report_command(dirs: &[PathBuf], out: Option<PathBuf>, options: &SummaryOptions) -> Result<ExitCode> {
    let out = out.unwrap_or_else(|| dirs[0].clone());
    let summary = run::report(dirs, &out, options)?;
    out!("{}\n{}", summary.markdown(), summary.comparison_markdown())?;
    Ok(ExitCode::SUCCESS)
}

pub(crate) fn compare_command(before: &Path, after: &Path, json: bool) -> Result<ExitCode> {
    let rows = compare::compare_runs(before, after)?;
    if json {
        out!("{}", serde_json::to_string_pretty(&rows)?)?;
    } else {
        write!(std::io::stdout().lock(), "{}", compare::markdown(&rows, before, after)).map_err(stdout_error)?;
    }
    Ok(ExitCode::SUCCESS)
}

pub(crate) fn study_command(opts: &study::StudyOptions, json: bool) -> Result<ExitCode> {
    let rows = study::study(opts)?;
    if json {
        out!("{}", serde_json::to_string_pretty(&rows)?)?;
    } else {
        write!(std::io::stdout().lock(), "{}", study::markdown(&rows)).map_err(stdout_error)?;
    }
    Ok(ExitCode::SUCCESS)
}

pub(crate) fn bench_command(what: BenchCommand) -> Result<ExitCode> {
    let (rows, json) = match what {
        BenchCommand::Lidar { scene, scans, json } => (bench::lidar(&scene, scans as usize)?, json),
        BenchCommand::Planner { samples, cycles, trace, json } => {
            (bench::planner(samples as usize, cycles as usize, trace.map(|n| n as usize))?, json)
        }
        BenchCommand::Ranker { scene, model, runs, json } => {
            (bench::ranker(&scene, model.as_deref(), runs as usize)?, json)
        }
        BenchCommand::Odometry { scene, sweeps, json } => (bench::odometry(&scene, sweeps as usize)?, json),
        BenchCommand::All { no_run, seeds, json } => (bench::all(no_run, seeds)?, json),
    };
    out!("{}", bench::table(&rows, json))?;
    Ok(ExitCode::SUCCESS)
}
