//! The pull of the scan-to-map matches at the truth (docs/odometry-study.md,
//! experiments 2 and 3): `vc` drives a scene; the map is built from the
//! sweeps deskewed and placed with the *true* poses; each sweep is then
//! matched to it at its true pose and solved from there. A correct set of
//! matches leaves the pose where it is; the mean step away from the truth
//! is their bias per sweep.
//!
//! cargo run --release --example true_map_pull -- SCENE [default|ideal] [both|edges|planes]

use std::path::Path;

use anyhow::{bail, Context, Result};
use nalgebra::Point3;
use odometry::features::{extract, first_per_voxel, FeaturePoint};
use odometry::mapping;
use odometry::registration::{solve, Correspondence, SolverConfig, Target};
use odometry::voxel_map::{MapUpdate, VoxelMap};
use odometry::Pose;
use sim::Scene;

fn residual(c: &Correspondence, pose: &Pose) -> f64 {
    let q = (pose * Point3::from(c.p)).coords;
    match c.target {
        Target::Plane { n, d } => (n.dot(&q) + d).abs(),
        Target::Line { a, u } => ((q - a) - u * u.dot(&(q - a))).norm(),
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
    let drive = drbench::study::record(&scene, 0)?;
    let config = odometry::OdometryConfig::default();
    let mut edge_map = VoxelMap::new(config.edge_resolution, MapUpdate::FirstCome);
    let mut plane_map = VoxelMap::new(config.plane_resolution, MapUpdate::FirstCome);
    let solver = SolverConfig { iterations: 10, huber: config.huber, degeneracy_threshold: None, prior_weight: 1e-3 };
    let (mut pull, mut sweeps) = ([0.0f64; 6], 0usize);
    let (mut edge_r, mut plane_r) = ((0.0, 0usize), (0.0, 0usize));
    for (k, sweep) in drive.deskewed.iter().enumerate() {
        let f = extract(sweep, &config.features);
        let (edges, planes) = (
            first_per_voxel(&f.less_sharp, config.edge_resolution),
            first_per_voxel(&f.less_flat, config.plane_resolution),
        );
        let truth = drive.truth[k];
        // After 2 s, so the map holds what the sensor saw behind it too.
        if k > 20 {
            let mut corr = Vec::new();
            if use_edges {
                mapping::edge_correspondences(&edges, &edge_map, &truth, config.line_max_dev, &mut corr);
            }
            let n_edges = corr.len();
            if use_planes {
                mapping::plane_correspondences(&planes, &plane_map, &truth, &mut corr);
            }
            for (i, c) in corr.iter().enumerate() {
                let acc = if i < n_edges { &mut edge_r } else { &mut plane_r };
                (acc.0, acc.1) = (acc.0 + residual(c, &truth), acc.1 + 1);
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
        edge_map.insert(to_map(&edges));
        plane_map.insert(to_map(&planes));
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
        "mean |residual| at the truth: edges {:.4} m ({} matches), planes {:.4} m ({} matches)",
        edge_r.0 / edge_r.1.max(1) as f64,
        edge_r.1,
        plane_r.0 / plane_r.1.max(1) as f64,
        plane_r.1
    );
    Ok(())
}
