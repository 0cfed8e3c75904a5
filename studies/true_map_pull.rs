//! The pull of the scan-to-map matches at the truth (docs/odometry-study.md,
//! experiments 2, 3 and 5): `vc` drives a scene; the map is built from the
//! sweeps deskewed and placed with the *true* poses; each sweep is then
//! matched to it at its true pose and solved from there. A correct set of
//! matches leaves the pose where it is; the mean step away from the truth
//! is their bias per sweep. The matches are then broken down by what the
//! point hit (the simulator's class, which the odometry never sees) and by
//! the target's orientation, with the mean residual vector (point minus
//! target) along the travel (x) and up (z), and by the point's bearing.
//!
//! cargo run --release --example true_map_pull -- SCENE [default|ideal] [both|edges|planes]

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{bail, Context, Result};
use nalgebra::{Point3, Vector3};
use odometry::features::{extract, first_per_voxel, FeaturePoint};
use odometry::mapping;
use odometry::registration::{solve, Correspondence, SolverConfig, Target};
use odometry::voxel_map::{MapUpdate, VoxelMap};
use sim::{Class, Scene};

/// Matches of one kind: count, sums of the residual's x and z, of its
/// length, and how many are more than 5 cm off.
#[derive(Default)]
struct Tally {
    n: usize,
    x: f64,
    z: f64,
    norm: f64,
    off: usize,
}

impl Tally {
    fn add(&mut self, r: Vector3<f64>) {
        (self.n, self.x, self.z, self.norm) = (self.n + 1, self.x + r.x, self.z + r.z, self.norm + r.norm());
        self.off += (r.norm() > 0.05) as usize;
    }
}

/// The residual vector from the target to the point at `pose`, and the
/// target's orientation.
fn residual(c: &Correspondence, pose: &odometry::Pose) -> (Vector3<f64>, &'static str) {
    let q = (pose * Point3::from(c.p)).coords;
    match c.target {
        Target::Plane { n, d } => {
            let kind = match n.z.abs() {
                z if z > 0.999 => "plane level",
                z if z > 0.95 => "plane tilted < 18 deg",
                _ => "plane steep",
            };
            (n * (n.dot(&q) + d), kind)
        }
        Target::Line { a, u } => {
            let kind = match u.z.abs() {
                z if z > 0.9 => "line vertical",
                z if z < 0.3 => "line level",
                _ => "line slanted",
            };
            ((q - a) - u * u.dot(&(q - a)), kind)
        }
    }
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let path = args.get(1).context("usage: true_map_pull SCENE [default|ideal] [both|edges|planes]")?;
    let mut scene = Scene::load(Path::new(path))?;
    match args.get(2).map_or("default", String::as_str) {
        "default" => {}
        "ideal" => scene.lidar = scene.lidar.ideal(),
        s => bail!("sensor {s:?}: default or ideal"),
    }
    let (use_edges, use_planes) = match args.get(3).map_or("both", String::as_str) {
        "both" => (true, true),
        "edges" => (true, false),
        "planes" => (false, true),
        s => bail!("matches {s:?}: both, edges or planes"),
    };
    scene.spec.ego.run_length = scene.spec.ego.run_length.min(60.0);
    let drive = drbench::commands::study::record(&scene, 0)?;
    let config = odometry::OdometryConfig::default();
    let mut edge_map = VoxelMap::new(config.edge_resolution, MapUpdate::FirstCome);
    let mut plane_map = VoxelMap::new(config.plane_resolution, MapUpdate::FirstCome);
    let solver = SolverConfig { iterations: 10, huber: config.huber, degeneracy_threshold: None, prior_weight: 1e-3 };
    let (mut pull, mut sweeps) = ([0.0f64; 6], 0usize);
    let mut by_kind: BTreeMap<(&str, String), Tally> = BTreeMap::new();
    let mut by_bearing: [Tally; 6] = Default::default();
    for (k, sweep) in drive.deskewed.iter().enumerate() {
        let f = extract(sweep, &config.features);
        let (edges, planes) = (
            first_per_voxel(&f.less_sharp, config.edge_resolution),
            first_per_voxel(&f.less_flat, config.plane_resolution),
        );
        let truth = drive.truth[k];
        let columns = drive.classes[k].len() / sweep.rings.len();
        let class = |f: &FeaturePoint| -> Class { drive.classes[k][f.ring as usize * columns + f.column as usize] };
        // After 2 s, so the map holds what the sensor saw behind it too.
        if k > 20 {
            // One point at a time, to know what each match's point hit.
            let (mut corr, mut classes) = (Vec::new(), Vec::new());
            for f in edges.iter().filter(|_| use_edges) {
                mapping::edge_correspondences(
                    std::slice::from_ref(f),
                    &edge_map,
                    &truth,
                    config.line_max_dev,
                    &mut corr,
                );
                classes.resize(corr.len(), class(f));
            }
            for f in planes.iter().filter(|_| use_planes) {
                mapping::plane_correspondences(std::slice::from_ref(f), &plane_map, &truth, &mut corr);
                classes.resize(corr.len(), class(f));
            }
            for (c, cl) in corr.iter().zip(&classes) {
                let (r, kind) = residual(c, &truth);
                by_kind.entry((kind, format!("{cl:?}"))).or_default().add(r);
                if matches!(c.target, Target::Line { .. }) {
                    let bearing = c.p.y.atan2(c.p.x).abs().to_degrees();
                    by_bearing[((bearing / 30.0) as usize).min(5)].add(r);
                }
            }
            let mut pose = truth;
            solve(&mut pose, &corr, &truth, &solver);
            let step = truth.inverse() * pose;
            let (roll, pitch, yaw) = step.rotation.euler_angles();
            let t = step.translation.vector;
            for (sum, v) in pull.iter_mut().zip([t.x, t.y, t.z, roll, pitch, yaw]) {
                *sum += v;
            }
            sweeps += 1;
        }
        let to_map = |v: &[FeaturePoint]| v.iter().map(|f| (truth * Point3::from(f.p)).coords).collect::<Vec<_>>();
        edge_map.insert(to_map(&edges), &truth.translation.vector);
        plane_map.insert(to_map(&planes), &truth.translation.vector);
    }
    let n = sweeps.max(1) as f64;
    println!(
        "{}: mean pull per sweep from the truth, in the sensor frame: x {:+.5} y {:+.5} z {:+.5} m, roll {:+.6} pitch {:+.6} yaw {:+.6} rad",
        scene.name,
        pull[0] / n,
        pull[1] / n,
        pull[2] / n,
        pull[3] / n,
        pull[4] / n,
        pull[5] / n
    );
    println!(
        "\n| target | point on | matches | mean residual x (m) | mean residual z (m) | mean distance (m) | > 5 cm |"
    );
    println!("|---|---|---|---|---|---|---|");
    for ((kind, class), t) in &by_kind {
        let m = t.n as f64;
        println!(
            "| {kind} | {class} | {} | {:+.4} | {:+.4} | {:.4} | {:.0}% |",
            t.n,
            t.x / m,
            t.z / m,
            t.norm / m,
            100.0 * t.off as f64 / m
        );
    }
    println!("\n| edge bearing (deg) | matches | mean residual x (m) | mean distance (m) |");
    println!("|---|---|---|---|");
    for (b, t) in by_bearing.iter().enumerate() {
        let m = t.n.max(1) as f64;
        println!("| {}-{} | {} | {:+.4} | {:.4} |", b * 30, b * 30 + 30, t.n, t.x / m, t.norm / m);
    }
    Ok(())
}
