//! `drbench study`: where the odometry's error comes from. `vc`
//! drives a scene once per (sensor variant, seed); the recorded sweeps are
//! then replayed through odometry variants, and the signed end error is
//! reported in the frame of the true end pose (along the direction of
//! travel, to its left, up) with the rotation error (roll, pitch, yaw).
//!
//! The variants are experiments, not settings: the benchmark always runs
//! `OdometryConfig::default()` on the default sensor.

use std::path::PathBuf;

use anyhow::{bail, Result};
use nalgebra::Point3;
use odometry::{Loam, OdometryConfig, Sweep};
use rayon::prelude::*;
use serde::Serialize;
use sim::scene::WorldModel;
use sim::{Class, Scan, Scene};

use crate::episode::lateral::check_lateral_offset;
use crate::episode::{run_observed, OnScan};
use crate::measure::drift::{self, Pose};
use crate::measure::stats::mean_ci95;

/// A named change to a setting.
type Variant<T> = (&'static str, fn(&mut T));

/// The sensor variants: the default VLP-16 model or one cause removed.
const SENSOR_VARIANTS: [Variant<sim::LidarConfig>; 11] = [
    ("default", |_| {}),
    ("no-noise", |l| l.range_noise_sigma = 0.0),
    ("half-noise", |l| l.range_noise_sigma /= 2.0),
    ("double-noise", |l| l.range_noise_sigma *= 2.0),
    ("no-dropouts", |l| l.dropout_probability = 0.0),
    // CARLA's default ray-cast lidar drops 45% of its points at random
    // (`FLidarDescription::DropOffGenRate = 0.45f`, LidarDescription.h,
    // CARLA 0.9). Its intensity drop-off acts only where the intensity
    // exp(-0.004 r) falls below 0.8, beyond 56 m: left out.
    ("carla-dropoff", |l| l.dropout_probability = 0.45),
    ("rays", |l| l.beam_divergence = 0.0),
    ("detect-all", |l| l.detection_range = f64::INFINITY),
    ("ideal", |l| *l = l.ideal()),
    // A finer azimuth step: what scales with it is the sampling of the sweep.
    ("columns-x2", |l| l.columns *= 2),
    ("columns-x4", |l| l.columns *= 4),
];

/// The world variants: all of the physics, or a part of it switched off.
const WORLD_VARIANTS: [Variant<WorldModel>; 5] = [
    ("default", |_| {}),
    ("no-crown", |m| m.crown = false),
    ("no-roughness", |m| m.roughness = false),
    ("flat-road", |m| (m.crown, m.roughness) = (false, false)),
    ("no-ride", |m| m.ride = false),
];

/// How a drive is replayed: the odometry's settings and which sweeps it reads.
struct Replay {
    config: OdometryConfig,
    /// The sweeps deskewed with the true motion.
    true_deskew: bool,
    /// Every point taken as fired at the sweep's end.
    no_deskew: bool,
    /// Classes whose returns are taken out of the sweeps (what the
    /// odometry would see if they returned nothing).
    dropped: &'static [Class],
}

/// The odometry variants: the default, or one part changed or removed.
const ODOMETRY_VARIANTS: [Variant<Replay>; 17] = [
    ("default", |_| {}),
    ("no-foliage", |r| r.dropped = &[Class::Canopy, Class::Hedge]),
    ("no-traffic", |r| r.dropped = &[Class::Vehicle]),
    ("true-deskew", |r| r.true_deskew = true),
    ("no-deskew", |r| r.no_deskew = true),
    ("no-prior", |r| r.config.prior_weight = 0.0),
    ("more-iterations", |r| (r.config.map_outer, r.config.map_inner) = (4, 10)),
    ("two-associations", |r| (r.config.map_outer, r.config.map_inner) = (2, 5)),
    ("no-edges", |r| r.config.features.edge_threshold = f64::INFINITY),
    ("thin-lines", |r| r.config.line_max_dev = 0.05),
    ("no-plane-gate", |r| r.config.plane_gate = f64::INFINITY),
    ("loam-curvature", |r| r.config.features.max_gap = 0),
    ("map-newest", |r| r.config.map_update = odometry::MapUpdate::Average { memory: 0 }),
    ("map-mean", |r| r.config.map_update = odometry::MapUpdate::Average { memory: u32::MAX }),
    ("map-nearer", |r| r.config.map_update = odometry::MapUpdate::Nearer { factor: 0.5 }),
    ("loam-silhouettes", |r| r.config.features.silhouette_shift = 0.0),
    ("ray-silhouettes", |r| r.config.features.silhouette_shift = 0.5),
];

fn odometry_variant(name: &str) -> Result<fn(&mut Replay)> {
    lookup(&ODOMETRY_VARIANTS, "odometry", name)
}

/// The entry of `table` called `name`, or an error listing the names.
fn lookup<T: Copy>(table: &[(&str, T)], what: &str, name: &str) -> Result<T> {
    match table.iter().find(|(n, _)| *n == name) {
        Some((_, v)) => Ok(*v),
        None => {
            let names: Vec<&str> = table.iter().map(|(n, _)| *n).collect();
            bail!("unknown {what} variant {name:?} (one of {})", names.join(", "))
        }
    }
}

/// Applies the sensor variant `name` to `scene`'s lidar.
pub(crate) fn sensor_variant(scene: &mut Scene, name: &str) -> Result<()> {
    lookup(&SENSOR_VARIANTS, "sensor", name)?(&mut scene.lidar);
    Ok(())
}

fn world_variant(scene: &mut Scene, name: &str) -> Result<()> {
    let mut model = scene.model();
    lookup(&WORLD_VARIANTS, "world", name)?(&mut model);
    scene.set_model(model);
    Ok(())
}

/// One recorded drive: the sweeps as the odometry reads them, the same
/// deskewed with the true motion, and the true sensor pose at each sweep's end.
pub struct Drive {
    /// The sweeps as fired.
    pub sweeps: Vec<Sweep>,
    /// The sweeps deskewed with the true per-column poses.
    pub deskewed: Vec<Sweep>,
    /// Each sweep's classes, row-major as in its scan: for the replay
    /// without foliage (the odometry itself never sees them).
    pub classes: Vec<Vec<Class>>,
    /// True sensor poses at each sweep's end.
    pub truth: Vec<Pose>,
}

/// The scan's points in the world, through the true per-column poses, each
/// with sweep time 1 (moved into the sweep-end frame by `record`).
fn world_points(scan: &Scan) -> Sweep {
    Sweep::from_organised(scan.rings, scan.columns, |r, c| {
        let i = scan.index(r, c);
        scan.has_return(i).then(|| (scan.world_point(i), 1.0))
    })
}

/// `vc` drives `scene` with `seed`; its sweeps and truth are kept.
pub fn record(scene: &Scene, seed: u64) -> Result<Drive> {
    // Both forms of each scan as it comes: a whole drive of scans is
    // hundreds of MB (0.55 MB a sweep).
    let (mut sweeps, mut deskewed, mut classes) = (Vec::new(), Vec::new(), Vec::new());
    let mut vc = agents::AgentKind::Vc.build(None)?;
    let mut keep = OnScan(|s: &Scan| {
        sweeps.push(agents::lidar_input::sweep_of(s));
        deskewed.push(world_points(s));
        classes.push(s.class.clone());
    });
    let out = run_observed(scene, vc.as_mut(), seed, &mut [&mut keep])?;
    let truth: Vec<Pose> = out.groundtruth.iter().map(|p| p.pose).collect();
    for (sweep, end) in deskewed.iter_mut().zip(&truth) {
        let inv = end.inverse();
        sweep.rings.iter_mut().flatten().for_each(|p| p.p = (inv * Point3::from(p.p)).coords);
    }
    Ok(Drive { sweeps, deskewed, classes, truth })
}

/// `sweep` without its returns from the `dropped` classes (`classes` as in
/// its scan).
fn without(sweep: &Sweep, classes: &[Class], dropped: &[Class]) -> Sweep {
    let columns = classes.len() / sweep.rings.len().max(1);
    let drop = |r: usize, column: u32| dropped.contains(&classes[r * columns + column as usize]);
    let rings =
        sweep.rings.iter().enumerate().map(|(r, ring)| ring.iter().filter(|p| !drop(r, p.column)).copied().collect());
    Sweep { rings: rings.collect() }
}

/// The odometry's poses over a drive, anchored at the true start pose.
pub fn replay(drive: &Drive, variant: &str) -> Result<Vec<Pose>> {
    let mut r = Replay { config: OdometryConfig::default(), true_deskew: false, no_deskew: false, dropped: &[] };
    odometry_variant(variant)?(&mut r);
    let sweeps = if r.true_deskew { &drive.deskewed } else { &drive.sweeps };
    let mut loam = Loam::new(r.config);
    let start = drive.truth[0];
    Ok(sweeps
        .iter()
        .zip(&drive.classes)
        .map(|(s, classes)| {
            let pose = if r.no_deskew {
                let mut s = s.clone();
                s.rings.iter_mut().flatten().for_each(|p| p.time = 1.0);
                loam.process(&s).pose
            } else if !r.dropped.is_empty() {
                loam.process(&without(s, classes, r.dropped)).pose
            } else {
                loam.process(s).pose
            };
            start * pose
        })
        .collect())
}

/// The estimate's error at the end of a drive, in the true end pose's frame.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct EndError {
    /// Along the direction of travel, to its left, and up (m).
    pub along_m: f64,
    /// To the left of the direction of travel (m).
    pub lateral_m: f64,
    /// Up (m).
    pub height_m: f64,
    /// Rotation error (estimate relative to truth) as roll, pitch, yaw (mrad);
    /// a negative pitch is nose up (REP 103: pitch about +y).
    pub roll_mrad: f64,
    /// Pitch error (mrad).
    pub pitch_mrad: f64,
    /// Yaw error (mrad).
    pub yaw_mrad: f64,
    /// APE in the ground plane and in 3D, mean over frames (m).
    pub ape_xy_m: f64,
    /// APE in 3D, mean over frames (m).
    pub ape_m: f64,
    /// Distance driven (m).
    pub distance_m: f64,
}

/// The error of `est` at the end of `truth`, in the true end pose's frame.
pub fn end_error(truth: &[Pose], est: &[Pose]) -> EndError {
    let (t, e) = (truth[truth.len() - 1], est[est.len() - 1]);
    let d = t.rotation.inverse() * (e.translation.vector - t.translation.vector);
    let (roll, pitch, yaw) = (t.rotation.inverse() * e.rotation).euler_angles();
    let xy: Vec<f64> =
        truth.iter().zip(est).map(|(a, b)| (a.translation.vector - b.translation.vector).xy().norm()).collect();
    let n = xy.len().max(1) as f64;
    EndError {
        along_m: d.x,
        lateral_m: d.y,
        height_m: d.z,
        roll_mrad: roll * 1e3,
        pitch_mrad: pitch * 1e3,
        yaw_mrad: yaw * 1e3,
        ape_xy_m: xy.iter().sum::<f64>() / n,
        ape_m: drift::ape_errors(truth, est).iter().sum::<f64>() / n,
        distance_m: drift::path_length(truth),
    }
}

/// One row of the study: a (scene, sensor, odometry) variant over seeds.
#[derive(Clone, Debug, Serialize)]
pub struct StudyRow {
    /// The scene.
    pub scene: String,
    /// The world variant.
    pub world: String,
    /// The sensor variant.
    pub sensor: String,
    /// The odometry variant.
    pub odometry: String,
    /// The lateral offset `vc` held (m, + left), if the study set one.
    pub offset_m: Option<f64>,
    /// Per seed, in seed order.
    pub errors: Vec<EndError>,
}

impl StudyRow {
    fn mean(&self, f: impl Fn(&EndError) -> f64) -> (f64, f64) {
        let v: Vec<f64> = self.errors.iter().map(f).collect();
        let s = drift::ErrorStats::of(&v);
        (s.mean, s.std)
    }
}

/// What `drbench study` compares (also its command-line arguments).
#[derive(Clone, Debug, clap::Args)]
pub struct StudyOptions {
    /// Scene files.
    #[arg(required = true)]
    pub scenes: Vec<PathBuf>,
    /// Seeds per (scene, sensor variant).
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u64).range(1..))]
    pub seeds: u64,
    /// World variants, comma-separated: default, no-crown, no-roughness,
    /// flat-road, no-ride.
    #[arg(long, value_delimiter = ',', default_value = "default")]
    pub world: Vec<String>,
    /// Sensor variants, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "default")]
    pub sensor: Vec<String>,
    /// Odometry variants, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "default")]
    pub odometry: Vec<String>,
    /// Cut each drive to this run length (m).
    #[arg(long)]
    pub run_length: Option<f64>,
    /// Drive at each of these lateral offsets (m, + left, comma-separated)
    /// instead of the scene's lane: the paper's premise, drift against where
    /// the car drives.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub offsets: Option<Vec<f64>>,
}

/// Runs every (scene, sensor variant) drive and replays it through every odometry variant.
pub fn study(opts: &StudyOptions) -> Result<Vec<StudyRow>> {
    for v in &opts.odometry {
        odometry_variant(v)?;
    }
    let mut rows = Vec::new();
    for path in &opts.scenes {
        let base = Scene::load(path)?;
        let offsets: Vec<Option<f64>> = match &opts.offsets {
            Some(o) => o.iter().map(|&d| Some(d)).collect(),
            None => vec![None],
        };
        for &offset in &offsets {
            if let Some(d) = offset {
                check_lateral_offset(&base, d)?;
            }
            for (wv, sv) in opts.world.iter().flat_map(|w| opts.sensor.iter().map(move |s| (w, s))) {
                let mut scene = base.clone();
                world_variant(&mut scene, wv)?;
                sensor_variant(&mut scene, sv)?;
                if let Some(l) = opts.run_length {
                    scene.spec.ego.run_length = scene.spec.ego.run_length.min(l);
                }
                if offset.is_some() {
                    scene.spec.ego.d = offset;
                }
                let drives: Vec<Drive> =
                    (0..opts.seeds).into_par_iter().map(|seed| record(&scene, seed)).collect::<Result<_>>()?;
                for ov in &opts.odometry {
                    let errors = drives
                        .par_iter()
                        .with_max_len(1)
                        .map(|d| replay(d, ov).map(|est| end_error(&d.truth, &est)))
                        .collect::<Result<Vec<_>>>()?;
                    let (world, sensor, odometry) = (wv.clone(), sv.clone(), ov.clone());
                    rows.push(StudyRow {
                        scene: scene.name.clone(),
                        world,
                        sensor,
                        odometry,
                        offset_m: offset,
                        errors,
                    });
                }
            }
        }
    }
    Ok(rows)
}

/// The rows as a Markdown table: means ± standard deviation over seeds;
/// the APE with the half-width of its 95% confidence interval.
pub fn markdown(rows: &[StudyRow]) -> String {
    let mut s = String::from(
        "| scene | offset (m) | world | sensor | odometry | seeds | along (m) | lateral (m) | height (m) | pitch (mrad) | yaw (mrad) | APE xy (m, 95% CI) | along %/dist |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let f = |(m, sd): (f64, f64)| format!("{m:+.3} ± {sd:.3}");
        let (along, _) = r.mean(|e| e.along_m);
        let (dist, _) = r.mean(|e| e.distance_m);
        let (ape, ci) = mean_ci95(&r.errors.iter().map(|e| e.ape_xy_m).collect::<Vec<_>>());
        s += &format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.3} ± {:.3} | {:+.2} |\n",
            r.scene,
            r.offset_m.map_or("lane".to_string(), |d| format!("{d:+.1}")),
            r.world,
            r.sensor,
            r.odometry,
            r.errors.len(),
            f(r.mean(|e| e.along_m)),
            f(r.mean(|e| e.lateral_m)),
            f(r.mean(|e| e.height_m)),
            f(r.mean(|e| e.pitch_mrad)),
            f(r.mean(|e| e.yaw_mrad)),
            ape,
            ci,
            100.0 * along / dist.max(1e-9),
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Isometry3, Vector3};

    /// An estimate 0.5 m behind, 0.2 m right and 0.1 m low of a truth
    /// heading 90 degrees left, pitched 2 mrad nose down.
    #[test]
    fn end_error_is_in_the_frame_of_the_true_end_pose() {
        let start = Isometry3::identity();
        let truth_end =
            Isometry3::new(Vector3::new(10.0, 20.0, 1.75), Vector3::new(0.0, 0.0, std::f64::consts::FRAC_PI_2));
        let offset = Isometry3::new(Vector3::new(-0.5, -0.2, -0.1), Vector3::new(0.0, 0.002, 0.0));
        let est_end = truth_end * offset;
        let e = end_error(&[start, truth_end], &[start, est_end]);
        assert!(
            (e.along_m + 0.5).abs() < 1e-9 && (e.lateral_m + 0.2).abs() < 1e-9 && (e.height_m + 0.1).abs() < 1e-9,
            "{e:?}"
        );
        assert!((e.pitch_mrad - 2.0).abs() < 1e-6 && e.roll_mrad.abs() < 1e-6 && e.yaw_mrad.abs() < 1e-6, "{e:?}");
        // The world-frame offset is (0.2, -0.5): the APE averages it with the exact start.
        assert!((e.ape_xy_m - 0.5 * (0.2f64.hypot(0.5))).abs() < 1e-9);
    }

    #[test]
    fn unknown_variants_are_refused_by_name() {
        let drive =
            Drive { sweeps: Vec::new(), deskewed: Vec::new(), classes: Vec::new(), truth: vec![Isometry3::identity()] };
        let err = replay(&drive, "no-such").unwrap_err().to_string();
        assert!(err.contains("no-such") && err.contains("true-deskew"), "{err}");
        let mut scene = Scene::from_yaml(
            "seed: 1\nroad: { pieces: [ { straight: 60 } ] }\nego: { run_length: 20 }\n",
            "x.yaml".as_ref(),
        )
        .unwrap();
        assert!(sensor_variant(&mut scene, "perfect").unwrap_err().to_string().contains("ideal"));
    }
}
