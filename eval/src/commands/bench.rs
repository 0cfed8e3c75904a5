//! `drbench bench`: medians on this machine, on all cores and on one.

use std::path::Path;
use std::time::Instant;

use anyhow::Result;
use ranker::dataset::{Dataset, Manifest, Sample, FORMAT};
use ranker::inference::network::{COLUMNS, ROWS, R_MAX};
use ranker::training::LossKind;
use ranker::{train, DriftRanker, HeadKind, SelectionConfig, TrainConfig};
use serde::Serialize;
use serde_json::json;
use sim::{Control, Scene, World};

use crate::commands::cores;
use crate::measure::drift::round;

/// One row of `drbench bench`: what was timed, on how many threads, its
/// median (none for a trace), and what else that bench reports.
#[derive(Clone, Debug, Serialize)]
pub struct BenchRow {
    /// The bench's name, e.g. `lidar`.
    pub bench: String,
    /// The threads it ran on.
    pub threads: usize,
    /// The median wall time (ms).
    pub median_ms: Option<f64>,
    /// The bench's own figures and settings (a JSON object).
    #[serde(flatten)]
    pub details: serde_json::Map<String, serde_json::Value>,
}

impl BenchRow {
    fn new(bench: impl Into<String>, threads: usize, median_ms: Option<f64>) -> BenchRow {
        BenchRow { bench: bench.into(), threads, median_ms, details: serde_json::Map::new() }
    }

    /// The row with `details` (a JSON object) added.
    fn with(mut self, details: serde_json::Value) -> BenchRow {
        if let serde_json::Value::Object(map) = details {
            self.details.extend(map);
        }
        self
    }
}

/// Median of the wall times (ms) of `runs` calls after `warmup` calls.
pub fn median_ms(warmup: usize, runs: usize, f: impl FnMut()) -> f64 {
    median(wall_times_ms(warmup, runs, f))
}

/// The wall times (ms) of `runs` calls after `warmup` calls.
fn wall_times_ms(warmup: usize, runs: usize, mut f: impl FnMut()) -> Vec<f64> {
    for _ in 0..warmup {
        f();
    }
    (0..runs)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_secs_f64() * 1e3
        })
        .collect()
}

/// The median of `values` (the upper one of an even count); not empty.
fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

/// The VLP-16 sweep (ours) against the same rays through rapier's query
/// pipeline, on a scene of scenes/, with the ego driving at v_des.
pub fn lidar(scene_path: &Path, scans: usize) -> Result<Vec<BenchRow>> {
    let scene = Scene::load(scene_path)?;
    let mut world = World::new(&scene, 0);
    // Drive 20 m in, so the sensor sees the scene rather than its start
    // (within the scene's time limit).
    while world.ego_frenet().0 < scene.spec.ego.start_s + 20.0 {
        if world.time > scene.spec.ego.time_limit() {
            anyhow::bail!("{}: the ego did not drive 20 m within the time limit", scene_path.display());
        }
        let v = world.ego.state.speed;
        world.step(Control { accel: (scene.spec.ego.v_des - v).clamp(-2.0, 2.0), steer: 0.0 });
    }
    let p = world.ego_body();
    let dt = world.period();
    let v = world.ego.state.speed;
    let moved = sim::Pose3 { x: p.x + v * dt * p.yaw.cos(), y: p.y + v * dt * p.yaw.sin(), ..p };
    let path = [p, moved];
    let rays = world.lidar.config.rays() as f64;
    let mut rows = Vec::new();
    for threads in [cores(), 1] {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build()?;
        let ours = pool.install(|| {
            wall_times_ms(3, scans, || {
                std::hint::black_box(world.sweep(&path, world.time, 1));
            })
        });
        let rapier = pool.install(|| {
            wall_times_ms(3, scans, || {
                std::hint::black_box(world.rapier_sweep());
            })
        });
        for (name, times) in [("lidar", ours), ("lidar_rapier_query_pipeline", rapier)] {
            let fastest = times.iter().copied().fold(f64::INFINITY, f64::min);
            let ms = median(times);
            rows.push(BenchRow::new(name, threads, Some(round(ms, 3))).with(json!({
                // On a host shared with other tenants the fastest sweep is
                // the time least moved by them: the figure to compare two
                // builds by (the median is the one to quote).
                "fastest_ms": round(fastest, 3),
                "rays_per_s": (rays / (ms / 1e3)).round(),
                "scene": scene.name,
                "primitives": world.statics.len(),
            })));
        }
    }
    Ok(rows)
}

/// The whole odometry (features, deskew, scan-to-scan, mapping) per sweep,
/// on one core, over sweeps recorded while `vc` drives a scene.
pub fn odometry(scene_path: &Path, sweeps: usize) -> Result<Vec<BenchRow>> {
    let mut scene = Scene::load(scene_path)?;
    scene.spec.ego.time_limit = Some(sweeps as f64 * scene.lidar.period);
    let mut scans = Vec::new();
    let mut vc = agents::AgentKind::Vc.build(None)?;
    let mut keep = crate::episode::OnScan(|s: &sim::Scan| scans.push(agents::lidar_input::sweep_of(s)));
    crate::episode::run_observed(&scene, vc.as_mut(), 0, &mut [&mut keep])?;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
    let diags = pool.install(|| {
        let mut loam = odometry::Loam::new(odometry::OdometryConfig::default());
        // Warm-up pass, then the timed one from a fresh map.
        for s in scans.iter().take(10) {
            loam.process(s);
        }
        let mut loam = odometry::Loam::new(odometry::OdometryConfig::default());
        scans.iter().map(|s| loam.process(s).diagnostics).collect::<Vec<_>>()
    });
    let median_of = |f: fn(&odometry::Diagnostics) -> f64| round(median(diags.iter().skip(1).map(f).collect()), 3);
    Ok(vec![BenchRow::new("odometry", 1, Some(median_of(|d| d.total_ms))).with(json!({
        "features_ms": median_of(|d| d.features_ms),
        "mapping_ms": median_of(|d| d.mapping_ms),
        "sweeps": diags.len(),
        "scene": scene.name,
    }))])
}

/// One full CEM-MPC cycle (all CEM and optimizer iterations) with
/// `samples` samples and 5 moving obstacles, on all cores and on one.
pub fn planner(samples: usize, cycles: usize, trace: Option<usize>) -> Result<Vec<BenchRow>> {
    use planner::{CemPlanner, PlannerConfig, Problem};
    let problem = Problem::five_cars();
    if let Some(iterations) = trace {
        // The medians over a first cycle's samples after each iteration.
        let planner = CemPlanner::new(PlannerConfig { samples, ..PlannerConfig::default() });
        return Ok(planner
            .trace(&problem, iterations)
            .iter()
            .map(|p| {
                BenchRow::new("planner-trace", 1, None).with(json!({
                    "iteration": p.iteration,
                    "cost": p.cost, "obstacle": p.obstacle, "road": p.road, "dynamics": p.dynamics,
                    "feasible_share": p.feasible,
                }))
            })
            .collect());
    }
    let mut rows = Vec::new();
    for threads in [cores(), 1] {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build()?;
        let config = PlannerConfig { samples, ..PlannerConfig::default() };
        let mut planner = CemPlanner::new(config);
        let mut last = None;
        let ms = pool.install(|| median_ms(3, cycles, || last = Some(planner.plan(&problem))));
        let plan = last.expect("ran");
        rows.push(BenchRow::new("planner", threads, Some(round(ms, 3))).with(json!({
            "samples": samples,
            // The products' FLOP over the whole cycle's time: a floor on
            // the products' own rate.
            "product_gflop_per_s": round(planner.product_flop_per_cycle() / (ms * 1e6), 1),
            "cem_iterations": config.cem_iterations,
            "inner_iterations": config.inner_iterations,
            "feasible": plan.feasible,
        })));
    }
    Ok(rows)
}

/// One scan through `ours`'s perception (range image, ranker and its
/// explanation, feature selection), on all cores and on one, for the given
/// model and a fresh network of the other head; and training throughput
/// (items per second of Adam steps on batches of about 32: pairs for the
/// ranking loss, triplets for the paper's).
pub fn ranker(scene_path: &Path, model: Option<&Path>, runs: usize) -> Result<Vec<BenchRow>> {
    let scene = Scene::load(scene_path)?;
    let scan = scan_at_speed(&scene);
    let given = DriftRanker::load_or_built_in(model)?;
    // The other head, fresh: the same arithmetic as a trained one.
    let other = match given.head_kind() {
        HeadKind::Dense => HeadKind::Sectors,
        HeadKind::Sectors | HeadKind::Offsets => HeadKind::Dense,
    };
    let fresh = DriftRanker::untrained(other);
    let mut rows = Vec::new();
    for (ranker, model_name) in [(&given, "given"), (&fresh, "fresh")] {
        for threads in [cores(), 1] {
            rows.push(perception_row(ranker, model_name, &scan, threads, runs)?);
        }
    }
    rows.extend(training_rows(&scan)?);
    for kind in [agents::AgentKind::ViewRanker, agents::AgentKind::OffsetRanker] {
        rows.push(agent_frame_row(kind, &given, &scene, 200)?);
    }
    Ok(rows)
}

/// `kind` on one core: a frame's perception and plan (`act`), the median
/// over `frames` frames of a drive of `scene`, and the medians of its first
/// and second halves (flat with run length, or not).
fn agent_frame_row(kind: agents::AgentKind, ranker: &DriftRanker, scene: &Scene, frames: usize) -> Result<BenchRow> {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
    let mut agent = kind.build(Some(ranker))?;
    let mut world = World::new(scene, 0);
    let mut scan = world.initial_scan();
    let mut times = Vec::with_capacity(frames);
    for _ in 0..frames {
        let traffic = world.traffic_states();
        let obs = agents::Observation::of_world(&world, &scan, &traffic);
        let t = Instant::now();
        let action = pool.install(|| agent.act(&obs)).map_err(|e| anyhow::anyhow!("{kind}: {e}"))?;
        times.push(t.elapsed().as_secs_f64() * 1e3);
        scan = world.step(action.control).0;
    }
    let half = frames / 2;
    let name = format!("{}_frame", kind.name().replace('-', "_"));
    let mut extra = json!({
        "frames": frames,
        "first_half_ms": round(median(times[..half].to_vec()), 3),
        "second_half_ms": round(median(times[half..].to_vec()), 3),
    });
    if kind == agents::AgentKind::ViewRanker {
        extra["views_per_frame"] = json!(agents::view_ranker::VIEWS_PER_FRAME);
    }
    Ok(BenchRow::new(&name, 1, Some(round(median(times.clone()), 3))).with(extra))
}

/// The sweep after 10 s of driving the scene's lane toward its speed.
fn scan_at_speed(scene: &Scene) -> sim::Scan {
    let mut world = World::new(scene, 0);
    let mut scan = world.initial_scan();
    for _ in 0..100 {
        let v = world.ego.state.speed;
        scan = world.step(Control { accel: (scene.spec.ego.v_des - v).clamp(-2.0, 2.0), steer: 0.0 }).0;
    }
    scan
}

/// `ours`'s perception of `scan` on `threads` threads: the whole and each stage's median.
fn perception_row(
    ranker: &DriftRanker,
    model_name: &str,
    scan: &sim::Scan,
    threads: usize,
    runs: usize,
) -> Result<BenchRow> {
    use agents::ours::{perceive, range_image_of, TrafficMask};
    const WARMUP: usize = 3;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build()?;
    let mut stages: Vec<[f64; 3]> = Vec::new();
    let selection = SelectionConfig::default();
    let total = pool.install(|| {
        median_ms(WARMUP, runs, || {
            stages
                .push(std::hint::black_box(perceive(ranker, &selection, &mut TrafficMask::Class, scan, None)).stage_ms);
        })
    });
    // Each stage's median over the timed runs (the warm-up's left out).
    let stage = |k: usize| round(median(stages[WARMUP..].iter().map(|s| s[k]).collect()), 3);
    let input = range_image_of(scan).0.normalized(R_MAX);
    let forward = pool.install(|| {
        median_ms(WARMUP, runs, || {
            std::hint::black_box(ranker.rank(&[&input]));
        })
    });
    Ok(BenchRow::new("ranker_perception", threads, Some(round(total, 3))).with(json!({
        "model": model_name,
        "head": format!("{:?}", ranker.head_kind()).to_lowercase(),
        "forward_only_ms": round(forward, 3),
        "range_image_ms": stage(0),
        "ranker_explained_ms": stage(1),
        "selection_ms": stage(2),
    })))
}

/// A dataset of copies of `scan`: 8 stations x 5 images, drifts ordered so
/// that every station gives its 10 triplets.
fn copies_of(scan: &sim::Scan) -> Dataset {
    let image = agents::ours::range_image_of(scan);
    let input = image.0.normalized(R_MAX);
    let mut data = Dataset::new(Manifest {
        format: FORMAT.into(),
        rows: ROWS,
        columns: COLUMNS,
        r_max_m: R_MAX,
        horizon_m: crate::commands::dataset::HORIZON_M,
        station_spacing_m: crate::commands::dataset::STATION_SPACING_M,
        offsets_m: vec![0.0; 5],
        command: "bench".into(),
        shard: None,
        near_traffic_dropped: None,
        samples: Vec::new(),
    });
    for station in 0..8u32 {
        for k in 0..5 {
            let sample = Sample {
                scene: "bench".into(),
                offset_m: k as f64,
                seed: 0,
                station,
                s_m: 0.0,
                drift_m: k as f64 * 0.01,
                drift_rate: None,
                error_xy_m: None,
                edges: None,
            };
            data.push(sample, &input, &image.1);
        }
    }
    data
}

/// Training throughput, one epoch on copies of `scan`, for each loss and head, on all cores and on one.
fn training_rows(scan: &sim::Scan) -> Result<Vec<BenchRow>> {
    let data = copies_of(scan);
    let stations = data.stations(&["bench".to_string()], &TrainConfig::default().stations())?;
    let mut rows = Vec::new();
    for (loss, head) in [
        (LossKind::Ranking, HeadKind::Sectors),
        (LossKind::Paper, HeadKind::Sectors),
        (LossKind::Ranking, HeadKind::Dense),
    ] {
        let config = TrainConfig { epochs: 1, loss, head, ..TrainConfig::default() };
        let items: usize =
            stations.iter().map(|s| if loss == LossKind::Paper { s.triplets.len() } else { s.pairs.len() }).sum();
        for threads in [cores(), 1] {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build()?;
            let ms = pool.install(|| {
                median_ms(1, 3, || {
                    std::hint::black_box(train(&data, &stations, &[], &config, &mut |_| {}));
                })
            });
            rows.push(BenchRow::new("ranker_training", threads, Some(round(ms, 3))).with(json!({
                "loss": format!("{loss:?}").to_lowercase(),
                "head": format!("{head:?}").to_lowercase(),
                "items": items,
                "items_per_s": ((items as f64) / (ms / 1e3)).round(),
                "note": "one epoch incl. validation pass; items are pairs (ranking) or triplets (paper)",
            })));
        }
    }
    Ok(rows)
}

/// Every benchmark in one table (`drbench bench all`): the lidar, the
/// odometry on two scenes, the planner, the ranker, and unless `no_run` the
/// default benchmark run end to end with `seeds` seeds.
pub fn all(no_run: bool, seeds: u64) -> Result<Vec<BenchRow>> {
    let scene = Path::new("scenes/poles_platforms_dense_vs_trees.yaml");
    let mut rows = lidar(scene, 30)?;
    rows.extend(odometry(scene, 200)?);
    rows.extend(odometry(Path::new("scenes/traffic_mixed_buildings.yaml"), 200)?);
    rows.extend(planner(1000, 20, None)?);
    rows.extend(ranker(scene, None, 30)?);
    if !no_run {
        let mut scenes: Vec<std::path::PathBuf> = std::fs::read_dir("scenes")?
            .flatten()
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
            .collect();
        scenes.sort();
        rows.extend(benchmark(scenes, seeds, &crate::commands::run::default_out_dir())?);
    }
    Ok(rows)
}

/// The default benchmark (`drbench run scenes/*.yaml`, all agents, default
/// seeds) timed end to end into `out`, and where its time went: per agent,
/// the mean per-frame cost of the simulator, the odometry and the agent.
pub fn benchmark(scenes: Vec<std::path::PathBuf>, seeds: u64, out: &Path) -> Result<Vec<BenchRow>> {
    let opts =
        crate::commands::run::RunOptions { seeds, ..crate::commands::run::RunOptions::new(scenes, out.to_path_buf()) };
    let report = crate::commands::run::run(&opts)?;
    let run = BenchRow::new("default_benchmark", cores(), Some((report.wall_s * 1e3).round()));
    let mut rows = vec![run.with(json!({
        "wall_s": round(report.wall_s, 1),
        "episodes_run": report.ran,
        "episodes_skipped": report.skipped,
        "out": out.display().to_string(),
    }))];
    for agent in agents::AgentKind::ALL {
        let t: Vec<_> = report.timings.iter().filter(|(k, _)| k.agent == agent.name()).map(|(_, t)| t).collect();
        if t.is_empty() {
            continue;
        }
        let m = crate::measure::metrics::EpisodeTiming::mean(t);
        let ms = |v: f64| round(v, 3);
        rows.push(
            BenchRow::new(
                format!("benchmark_frame_{agent}"),
                1,
                Some(ms(m.sim_ms_mean + m.odometry_ms_mean + m.agent_ms_mean)),
            )
            .with(json!({
                "simulator_ms": ms(m.sim_ms_mean),
                "odometry_ms": ms(m.odometry_ms_mean),
                "agent_ms": ms(m.agent_ms_mean),
                "episode_wall_s": round(m.wall_s, 1),
                "note": "per frame, means over episodes (episodes run in parallel)",
            })),
        );
    }
    Ok(rows)
}

/// Rows as JSON lines or as a table, for printing.
pub fn table(rows: &[BenchRow], as_json: bool) -> String {
    if as_json {
        return rows.iter().map(|r| serde_json::to_string(r).unwrap_or_default()).collect::<Vec<_>>().join("\n");
    }
    let mut lines = vec![format!("{:<30} {:>7} {:>10}  details", "bench", "threads", "median_ms")];
    for r in rows {
        let details: Vec<String> = r.details.iter().map(|(k, v)| format!("{k}={v}")).collect();
        let ms = r.median_ms.map_or("-".into(), |ms| format!("{ms:.3}"));
        lines.push(format!("{:<30} {:>7} {:>10}  {}", r.bench, r.threads, ms, details.join(" ")));
    }
    lines.join("\n")
}
