//! The `drbench` command line.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use agents::drndef::TrainConfig;
use anyhow::Result;
use clap::{Parser, Subcommand};
use drbench::{bench, dataset, ranker, run};

/// The command as typed, for manifests and provenance files.
fn command_line() -> String {
    std::env::args().collect::<Vec<_>>().join(" ")
}

#[derive(Parser)]
#[command(name = "drbench", version, about = "Simulator and benchmark harness for drift-aware lidar navigation")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run every (scene, agent, seed) episode and write the summary.
    Run {
        #[arg(required = true)]
        scenes: Vec<PathBuf>,
        /// Comma-separated agents.
        #[arg(long, value_delimiter = ',', default_value = "vc,ladfn,ours")]
        agents: Vec<String>,
        /// Seeds per (scene, agent): 0..N.
        #[arg(long, default_value_t = run::DEFAULT_SEEDS)]
        seeds: u64,
        /// Output directory [default: results/runs/<UTC timestamp>].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Worker threads [default: all cores].
        #[arg(long)]
        jobs: Option<usize>,
        /// Write an episode.rrd per episode for the rerun viewer.
        #[arg(long)]
        rerun: bool,
        /// With --rerun, log the lidar points every N frames.
        #[arg(long, default_value_t = 5)]
        rerun_scan_every: u64,
        /// Also write each episode's sweeps in the KITTI odometry layout (kitti/).
        #[arg(long)]
        save_scans: bool,
        /// Run only the K-th of N parts of the episode list (1-based).
        #[arg(long, value_parser = run::parse_shard)]
        shard: Option<(usize, usize)>,
        /// The ranker model of `ours` [default: models/ranker.bpk].
        #[arg(long)]
        model: Option<PathBuf>,
    },
    /// Generate the ranker's dataset: drive each scene at several lateral
    /// offsets with `vc`, keep range images and the drift ahead.
    Dataset {
        #[arg(required = true)]
        scenes: Vec<PathBuf>,
        #[arg(long)]
        out: PathBuf,
        /// Lateral offsets (m, + left) the ego holds, comma-separated.
        #[arg(long, value_delimiter = ',', allow_hyphen_values = true, default_value = dataset::DEFAULT_OFFSETS)]
        offsets: Vec<f64>,
        /// Seeds per (scene, offset); an image's label is the mean drift over them.
        #[arg(long, default_value_t = dataset::SEEDS)]
        seeds: u64,
        /// Road length over which the drift label is measured (m).
        #[arg(long, default_value_t = dataset::HORIZON_M)]
        horizon: f64,
        /// Distance between the stations images are kept at (m).
        #[arg(long, default_value_t = dataset::STATION_SPACING_M)]
        spacing: f64,
        #[arg(long)]
        jobs: Option<usize>,
    },
    /// Train the drift ranker on a dataset; saves the best model and its provenance.
    Train {
        dataset: PathBuf,
        #[arg(long)]
        out: PathBuf,
        #[arg(long, default_value_t = TrainConfig::default().epochs)]
        epochs: usize,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// A dataset of scenes never trained on, to report the model's accuracy on.
        #[arg(long)]
        test: Option<PathBuf>,
    },
    /// Pictures of the ranker's GradCAM on a dataset: one PNG per scene.
    Explain {
        dataset: PathBuf,
        #[arg(long)]
        model: Option<PathBuf>,
        #[arg(long)]
        out: PathBuf,
    },
    /// Check scene files without running them.
    Validate {
        #[arg(required = true)]
        scenes: Vec<PathBuf>,
    },
    /// Rebuild (and merge) the summary from finished episodes.
    Report {
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Where to write the summary [default: the first DIR].
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Experiments on where the odometry's error comes from: `vc` drives
    /// each scene, the sweeps are replayed through odometry variants, and the
    /// signed end errors are printed (means over seeds).
    Study {
        #[arg(required = true)]
        scenes: Vec<PathBuf>,
        #[arg(long, default_value_t = 3)]
        seeds: u64,
        /// Sensor variants, comma-separated.
        #[arg(long, value_delimiter = ',', default_value = "default")]
        sensor: Vec<String>,
        /// Odometry variants, comma-separated.
        #[arg(long, value_delimiter = ',', default_value = "default")]
        odometry: Vec<String>,
        /// Cut each drive to this run length (m).
        #[arg(long)]
        run_length: Option<f64>,
        #[arg(long)]
        json: bool,
    },
    /// Benchmarks: medians on this machine.
    Bench {
        #[command(subcommand)]
        what: BenchCommand,
    },
}

#[derive(Subcommand)]
enum BenchCommand {
    /// Time per VLP-16 sweep, ours against rapier's query pipeline.
    Lidar {
        #[arg(long, default_value = "scenes/poles_platforms_dense_vs_trees.yaml")]
        scene: PathBuf,
        #[arg(long, default_value_t = 30)]
        scans: usize,
        #[arg(long)]
        json: bool,
    },
    /// Time per CEM-MPC cycle, on all cores and on one.
    Planner {
        #[arg(long, default_value_t = 1000)]
        samples: usize,
        #[arg(long, default_value_t = 20)]
        cycles: usize,
        #[arg(long)]
        json: bool,
    },
    /// Time per scan of ours's perception (range image, ranker, GradCAM) and training throughput.
    Ranker {
        #[arg(long, default_value = "scenes/poles_platforms_dense_vs_trees.yaml")]
        scene: PathBuf,
        #[arg(long)]
        model: Option<PathBuf>,
        #[arg(long, default_value_t = 30)]
        runs: usize,
        #[arg(long)]
        json: bool,
    },
    /// Every benchmark in one table, and the wall time of the default benchmark.
    All {
        /// Skip the default benchmark run (minutes).
        #[arg(long)]
        no_run: bool,
        /// Seeds of the default benchmark run.
        #[arg(long, default_value_t = run::DEFAULT_SEEDS)]
        seeds: u64,
        #[arg(long)]
        json: bool,
    },
    /// Time per sweep of the whole odometry, on one core.
    Odometry {
        #[arg(long, default_value = "scenes/poles_platforms_dense_vs_trees.yaml")]
        scene: PathBuf,
        #[arg(long, default_value_t = 200)]
        sweeps: usize,
        #[arg(long)]
        json: bool,
    },
}

fn main() -> ExitCode {
    match real_main() {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn real_main() -> Result<ExitCode> {
    match Cli::parse().command {
        Command::Run { scenes, agents, seeds, out, jobs, rerun, rerun_scan_every, save_scans, shard, model } => {
            let out = out.unwrap_or_else(run::default_out_dir);
            let opts = run::RunOptions {
                scenes,
                agents,
                seeds,
                out: out.clone(),
                jobs,
                rerun,
                rerun_scan_every,
                shard,
                show_progress: true,
                save_scans,
                model,
            };
            let report = run::run(&opts)?;
            println!("{}\n{}", report.summary.markdown(), report.summary.comparison_markdown());
            let mean = drbench::episode::EpisodeTiming::mean(report.timings.iter().map(|(_, t)| t));
            println!(
                "{} episodes run, {} already finished; {:.1} s wall; per frame: simulator {:.1} ms, agent {:.2} ms (means)",
                report.ran, report.skipped, report.wall_s, mean.sim_ms_mean, mean.agent_ms_mean
            );
            println!("results in {}", out.display());
            Ok(ExitCode::SUCCESS)
        }
        Command::Dataset { scenes, out, offsets, seeds, horizon, spacing, jobs } => {
            let opts = dataset::DatasetOptions {
                scenes,
                out: out.clone(),
                offsets_m: offsets,
                seeds,
                horizon_m: horizon,
                station_spacing_m: spacing,
                jobs,
                show_progress: true,
                command: command_line(),
            };
            let data = dataset::generate(&opts)?;
            let stations = data.triplets(&data.scenes(), TrainConfig::default().min_gap_m);
            println!(
                "{} images from {} scenes, {} triplets at {} stations; written to {}",
                data.len(),
                data.scenes().len(),
                stations.iter().map(Vec::len).sum::<usize>(),
                stations.len(),
                out.display()
            );
            Ok(ExitCode::SUCCESS)
        }
        Command::Train { dataset, out, epochs, seed, test } => {
            let opts = ranker::TrainOptions {
                dataset,
                out: out.clone(),
                test,
                config: TrainConfig { epochs, seed, ..TrainConfig::default() },
                command: command_line(),
            };
            let p = ranker::run_training(&opts, &mut |e| {
                println!(
                    "epoch {:>3}: train loss {:.4}  validation loss {:.4}  triplet accuracy {:.3} ({} triplets)  {:.0} triplets/s  {:.1} s",
                    e.epoch, e.train_loss, e.validation.loss, e.validation.accuracy, e.validation.triplets, e.triplets_per_s, e.seconds
                );
            })?;
            println!(
                "best epoch {}; model {} (provenance {})",
                p.best_epoch,
                out.display(),
                ranker::provenance_path(&out).display()
            );
            for (what, r) in [("validation", Some(&p.validation)), ("test", p.test.as_ref())] {
                if let Some(r) = r {
                    println!("{what}: triplet accuracy {:.3} on {} triplets", r.overall.accuracy, r.overall.triplets);
                    for s in &r.scenes {
                        println!("  {:<36} {:.3} ({} triplets)", s.scene, s.accuracy, s.triplets);
                    }
                    let shares: Vec<String> = r
                        .classes
                        .iter()
                        .map(|c| {
                            format!("{} {:.0}% (of returns {:.0}%)", c.class, 100.0 * c.features, 100.0 * c.returns)
                        })
                        .collect();
                    println!("  GradCAM features by class: {}", shares.join(", "));
                }
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Explain { dataset, model, out } => {
            let model = model.unwrap_or_else(|| agents::DEFAULT_MODEL.into());
            let ranker = agents::drndef::DriftRanker::load(&model)?;
            let data = agents::drndef::Dataset::load(&dataset)?;
            for p in ranker::explain_pictures(&ranker, &data, &out)? {
                println!("{}", p.display());
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Validate { scenes } => {
            let mut bad = 0;
            for path in &scenes {
                match sim::Scene::load(path) {
                    Ok(s) => {
                        let n = sim::layout::static_primitives(&s).len();
                        println!(
                            "ok {}: road {:.0} m, run {:.0} m, {} primitives, {} traffic",
                            path.display(),
                            s.road.length(),
                            s.spec.ego.run_length,
                            n,
                            s.spec.traffic.len()
                        );
                    }
                    Err(e) => {
                        eprintln!("{e}");
                        bad += 1;
                    }
                }
            }
            Ok(if bad == 0 { ExitCode::SUCCESS } else { ExitCode::FAILURE })
        }
        Command::Report { dirs, out } => {
            let out = out.unwrap_or_else(|| dirs[0].clone());
            let summary = run::report(&dirs, &out)?;
            println!("{}\n{}", summary.markdown(), summary.comparison_markdown());
            Ok(ExitCode::SUCCESS)
        }
        Command::Study { scenes, seeds, sensor, odometry, run_length, json } => {
            let rows = drbench::study::study(&drbench::study::StudyOptions {
                scenes,
                seeds: seeds.max(1),
                sensor,
                odometry,
                run_length,
            })?;
            if json {
                println!("{}", serde_json::to_string_pretty(&rows)?);
            } else {
                print!("{}", drbench::study::markdown(&rows));
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Bench { what: BenchCommand::Lidar { scene, scans, json } } => {
            bench::print(&bench::lidar(&scene, scans.max(1))?, json);
            Ok(ExitCode::SUCCESS)
        }
        Command::Bench { what: BenchCommand::Planner { samples, cycles, json } } => {
            if samples < 2 {
                anyhow::bail!("--samples must be at least 2");
            }
            bench::print(&bench::planner(samples, cycles.max(1))?, json);
            Ok(ExitCode::SUCCESS)
        }
        Command::Bench { what: BenchCommand::Ranker { scene, model, runs, json } } => {
            bench::print(&bench::ranker(&scene, model.as_deref(), runs.max(1))?, json);
            Ok(ExitCode::SUCCESS)
        }
        Command::Bench { what: BenchCommand::All { no_run, seeds, json } } => {
            let scene = PathBuf::from("scenes/poles_platforms_dense_vs_trees.yaml");
            let mut rows = bench::lidar(&scene, 30)?;
            rows.extend(bench::odometry(&scene, 200)?);
            rows.extend(bench::odometry(Path::new("scenes/traffic_mixed_buildings.yaml"), 200)?);
            rows.extend(bench::planner(1000, 20)?);
            rows.extend(bench::ranker(&scene, None, 30)?);
            if !no_run {
                let mut scenes: Vec<PathBuf> = std::fs::read_dir("scenes")?
                    .flatten()
                    .map(|e| e.path())
                    .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
                    .collect();
                scenes.sort();
                rows.extend(bench::benchmark(scenes, seeds, &run::default_out_dir())?);
            }
            bench::print(&rows, json);
            Ok(ExitCode::SUCCESS)
        }
        Command::Bench { what: BenchCommand::Odometry { scene, sweeps, json } } => {
            bench::print(&bench::odometry(&scene, sweeps.max(3))?, json);
            Ok(ExitCode::SUCCESS)
        }
    }
}
