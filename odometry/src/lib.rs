//! LOAM-style lidar odometry (Zhang & Singh 2014, after A-LOAM's features
//! and mapping) for organised sweeps such as a VLP-16's. It knows nothing of
//! the simulator: give it `Sweep`s, get poses.
//!
//! Per sweep (`Loam::process`): feature extraction (`features`), deskewing
//! with the constant-velocity motion (`se3`), and scan-to-map registration
//! against a local voxel map (`mapping`, `voxel_map`) from the
//! constant-velocity prediction, solved by Gauss-Newton with a Huber loss
//! and LOAM's degeneracy test (`registration`). A-LOAM's scan-to-scan stage
//! is left out: it exists to bridge A-LOAM's slow mapping; with mapping every
//! sweep, leaving it out lowered the APE on 8 of 10 benchmark scenes, raised
//! it by at most 0.005 m on the other 2 (2 seeds), and saved a fifth of the
//! time (docs/odometry-study.md).

#![warn(missing_docs)]

pub mod features;
pub mod fit;
pub mod mapping;
pub mod registration;
pub mod se3;
pub mod silhouette;
pub mod sweep;
#[cfg(test)]
mod test_rng;
pub mod voxel_map;

use std::time::Instant;

use nalgebra::Point3;

pub use features::{FeatureConfig, FeaturePoint, Features};
pub use registration::SolveStatus;
use registration::{solve, SolveReport, SolverConfig};
pub use se3::Pose;
pub use sweep::{Sweep, SweepPoint};
pub use voxel_map::MapUpdate;
use voxel_map::VoxelMap;

/// The odometry's settings: the same for every scene and agent (`Default`).
#[derive(Clone, Copy, Debug)]
pub struct OdometryConfig {
    /// Feature selection.
    pub features: FeatureConfig,
    /// Scan-to-map: associations x solver iterations (A-LOAM: 2 x 4 ... 10).
    /// One association from the constant-velocity prediction showed no
    /// consistent difference from two on 4 scenes (2 seeds), at half the
    /// search cost (docs/odometry-study.md).
    pub map_outer: usize,
    /// Solver iterations per association.
    pub map_inner: usize,
    /// Huber threshold (m), as A-LOAM's HuberLoss(0.1).
    pub huber: f64,
    /// Map resolutions (m): A-LOAM's 0.2 for edges and 0.4 for planes.
    pub edge_resolution: f64,
    /// Map resolution of planar points (m).
    pub plane_resolution: f64,
    /// Map points farther than this from the sensor are dropped (m).
    pub map_radius: f64,
    /// How a new point updates the map points near it.
    pub map_update: MapUpdate,
    /// Largest distance (m) of a map line's support from the line; A-LOAM
    /// has no such test (infinity).
    pub line_max_dev: f64,
    /// Degeneracy threshold on the eigenvalues of J^T J (LOAM: 100 in
    /// mapping); `None` solves in every direction. Off by default: LOAM's
    /// thresholds belong to its own residual weighting, and with ours they
    /// freeze well-observed directions at the prediction.
    pub map_degeneracy: Option<f64>,
    /// Weight of the prior toward the constant-velocity prediction; see
    /// `SolverConfig::prior_weight`.
    pub prior_weight: f64,
    /// A planar point farther than this (m) from its plane after the solve
    /// is not on that surface: it is dropped and the pose solved again
    /// (infinity: never). By default the plane fit's own flatness test
    /// (`mapping::PLANE_DEV`, 5 cm).
    pub plane_gate: f64,
}

impl Default for OdometryConfig {
    fn default() -> Self {
        Self {
            features: FeatureConfig::default(),
            map_outer: 1,
            map_inner: 10,
            huber: 0.1,
            edge_resolution: 0.2,
            plane_resolution: 0.4,
            map_radius: 80.0,
            map_update: MapUpdate::FirstCome,
            line_max_dev: f64::INFINITY,
            map_degeneracy: None,
            prior_weight: 10.0,
            plane_gate: mapping::PLANE_DEV,
        }
    }
}

/// What happened in one sweep.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Diagnostics {
    /// Points in the sweep, after the dropped ones.
    pub points: usize,
    /// Input points dropped because a coordinate or the time was not finite.
    pub dropped_points: usize,
    /// How the registration ended; a failed one keeps the constant-velocity
    /// prediction.
    pub map_status: SolveStatus,
    /// Features found: sharp edges.
    pub sharp: usize,
    /// Features found: edges.
    pub less_sharp: usize,
    /// Features found: flattest planar points.
    pub flat: usize,
    /// Features found: planar points (downsampled).
    pub less_flat: usize,
    /// Edge points matched to a map line.
    pub map_edge_matches: usize,
    /// Planar points matched to a map plane.
    pub map_plane_matches: usize,
    /// Solver iterations run.
    pub map_iterations: usize,
    /// LOAM's degeneracy measure of the scan-to-map problem; NaN where it
    /// did not solve (the first sweep, a failure).
    pub min_eigenvalue: f64,
    /// Its eigenvector (rotation x y z, translation x y z).
    pub min_eigenvector: [f64; 6],
    /// Directions whose eigenvalue is below the degeneracy threshold.
    pub degenerate_directions: usize,
    /// Points in the local map after the update.
    pub map_points: usize,
    /// Wall time of the feature extraction (ms).
    pub features_ms: f64,
    /// Wall time of the scan-to-map registration and map update (ms).
    pub mapping_ms: f64,
    /// Wall time of the whole sweep (ms).
    pub total_ms: f64,
}

/// The result of one sweep.
#[derive(Clone, Debug)]
pub struct SweepEstimate {
    /// Sensor pose at the sweep's end in the odometry frame (the first
    /// sweep's end pose is the identity).
    pub pose: Pose,
    /// Motion since the previous sweep's end, in its frame.
    pub motion: Pose,
    /// The sweep's features, deskewed to its end, in the sensor frame.
    pub features: Features,
    /// What happened in the sweep.
    pub diagnostics: Diagnostics,
}

/// The odometry: feed it sweeps in order, get each sweep's end pose.
pub struct Loam {
    /// Its settings.
    pub config: OdometryConfig,
    pose: Pose,
    motion: Pose,
    edge_map: VoxelMap,
    plane_map: VoxelMap,
    sweeps: u64,
}

/// Moves points fired at sweep fraction `time` into the sweep-end frame,
/// given the sweep's motion (end of previous -> end of this one) at constant
/// velocity: p_end = motion^(time - 1) p.
fn deskew(sets: [&mut Vec<FeaturePoint>; 4], motion: &Pose) {
    let twist = se3::Twist::of(motion);
    // The points of a column share a firing time, so each column's pose is
    // computed once (its exponential was a twentieth of the odometry's work).
    let columns = sets.iter().flat_map(|s| s.iter()).map(|f| f.column as usize + 1).max().unwrap_or(0);
    let mut back: Vec<Option<(f64, Pose)>> = vec![None; columns];
    for f in sets.into_iter().flatten() {
        let slot = &mut back[f.column as usize];
        let pose = match slot {
            Some((time, pose)) if *time == f.time => *pose,
            _ => slot.insert((f.time, twist.scaled(1.0 - f.time).inverse())).1,
        };
        f.p = (pose * Point3::from(f.p)).coords;
    }
}

impl Loam {
    /// An odometry at the identity, with an empty map.
    pub fn new(config: OdometryConfig) -> Loam {
        Loam {
            config,
            pose: Pose::identity(),
            motion: Pose::identity(),
            edge_map: VoxelMap::new(config.edge_resolution, config.map_update),
            plane_map: VoxelMap::new(config.plane_resolution, config.map_update),
            sweeps: 0,
        }
    }

    /// The latest sweep's end pose in the odometry frame.
    pub fn pose(&self) -> &Pose {
        &self.pose
    }

    /// Estimates the pose at the end of `sweep`.
    pub fn process(&mut self, sweep: &Sweep) -> SweepEstimate {
        let t_start = Instant::now();
        let mut diag = Diagnostics { points: sweep.len(), min_eigenvalue: f64::NAN, ..Diagnostics::default() };
        // A real driver can hand over NaNs; nothing downstream may see one.
        let cleaned = finite_only(sweep);
        let sweep = cleaned.as_ref().unwrap_or(sweep);
        diag.dropped_points = diag.points - sweep.len();
        // LOAM's features, ring by ring: edges and planes.
        let mut feats = features::extract(sweep, &self.config.features);
        (diag.sharp, diag.less_sharp, diag.flat, diag.less_flat) =
            (feats.sharp.len(), feats.less_sharp.len(), feats.flat.len(), feats.less_flat.len());
        diag.features_ms = t_start.elapsed().as_secs_f64() * 1e3;
        // Deskew once, with the constant-velocity prediction (as KISS-ICP
        // does). Re-deskewing with each new estimate feeds a vertical-velocity
        // error back into the height: the ground fixes the height at
        // mid-sweep, not at the end, and the loop stops being damped.
        deskew([&mut feats.sharp, &mut feats.less_sharp, &mut feats.flat, &mut feats.less_flat], &self.motion);
        // The map's resolution: the first feature per voxel.
        let t = Instant::now();
        let edges = features::first_per_voxel(&feats.less_sharp, self.config.edge_resolution);
        let planes = features::first_per_voxel(&feats.less_flat, self.config.plane_resolution);
        // Scan-to-map, from the constant-velocity prediction.
        let pose = self.register_to_map(self.pose * self.motion, &edges, &planes, &mut diag);
        let motion = if self.sweeps == 0 { Pose::identity() } else { self.pose.inverse() * pose };
        // This sweep's features join the map, cropped around the car now and then.
        self.update_map(&pose, &edges, &planes);
        diag.map_points = self.edge_map.len() + self.plane_map.len();
        diag.mapping_ms = t.elapsed().as_secs_f64() * 1e3;
        // The next prediction: this sweep's refined motion.
        self.motion = motion;
        self.pose = pose;
        diag.total_ms = t_start.elapsed().as_secs_f64() * 1e3;
        SweepEstimate { pose, motion, features: feats, diagnostics: diag }
    }

    /// `edges` and `planes` registered against the map from `predicted`;
    /// the prediction itself while the map is nearly empty (the first sweep).
    fn register_to_map(
        &self,
        predicted: Pose,
        edges: &[FeaturePoint],
        planes: &[FeaturePoint],
        diag: &mut Diagnostics,
    ) -> Pose {
        let cfg = &self.config;
        if self.edge_map.len() + self.plane_map.len() <= 60 {
            return predicted;
        }
        let solver = SolverConfig {
            iterations: cfg.map_inner,
            huber: cfg.huber,
            degeneracy_threshold: cfg.map_degeneracy,
            prior_weight: cfg.prior_weight,
        };
        let (edge_map, plane_map) = (&self.edge_map, &self.plane_map);
        let reg = register(predicted, cfg.map_outer, &solver, cfg.plane_gate, |p, corr| {
            mapping::edge_correspondences(edges, edge_map, p, cfg.line_max_dev, corr);
            let n = corr.len();
            mapping::plane_correspondences(planes, plane_map, p, corr);
            n
        });
        (diag.map_edge_matches, diag.map_plane_matches, diag.map_iterations, diag.map_status) =
            (reg.edges, reg.planes, reg.iterations, reg.status);
        if !reg.status.is_failure() {
            diag.min_eigenvalue = reg.first.min_eigenvalue;
            diag.min_eigenvector = reg.first.min_eigenvector;
            diag.degenerate_directions = reg.first.degenerate_directions;
        }
        reg.pose
    }

    /// Adds the sweep's features, at `pose`, to the map; every tenth sweep
    /// crops the map to `map_radius` around the car.
    fn update_map(&mut self, pose: &Pose, edges: &[FeaturePoint], planes: &[FeaturePoint]) {
        let to_map = |v: &[FeaturePoint]| v.iter().map(|f| (pose * Point3::from(f.p)).coords).collect::<Vec<_>>();
        let origin = pose.translation.vector;
        self.edge_map.insert(to_map(edges), &origin);
        self.plane_map.insert(to_map(planes), &origin);
        self.sweeps += 1;
        if self.sweeps.is_multiple_of(10) {
            self.edge_map.crop(&origin, self.config.map_radius);
            self.plane_map.crop(&origin, self.config.map_radius);
        }
    }
}

/// `sweep` without its points that have a NaN or an infinity, if it has any.
fn finite_only(sweep: &Sweep) -> Option<Sweep> {
    let finite = |p: &SweepPoint| p.p.iter().all(|v| v.is_finite()) && p.time.is_finite();
    if sweep.rings.iter().flatten().all(finite) {
        return None;
    }
    Some(Sweep { rings: sweep.rings.iter().map(|r| r.iter().copied().filter(finite).collect()).collect() })
}

/// The registration's outcome.
struct Registration {
    pose: Pose,
    /// Matches of the last association, and solver iterations in all.
    edges: usize,
    planes: usize,
    iterations: usize,
    /// The first failure of any round, if one failed (the pose is then `start`).
    status: SolveStatus,
    /// The first solve's report: LOAM's degeneracy test is at the first iteration.
    first: SolveReport,
}

/// Associates and solves `outer` times from `start`, with a prior toward
/// `start`. `associate` fills the correspondences (edges first) at a pose
/// and returns how many are edges. After each solve, plane matches farther
/// than `plane_gate` from their plane are dropped and the pose solved again.
fn register(
    start: Pose,
    outer: usize,
    solver: &SolverConfig,
    plane_gate: f64,
    mut associate: impl FnMut(&Pose, &mut Vec<registration::Correspondence>) -> usize,
) -> Registration {
    let mut reg = Registration {
        pose: start,
        edges: 0,
        planes: 0,
        iterations: 0,
        status: SolveStatus::Solved,
        first: SolveReport::default(),
    };
    let mut corr = Vec::new();
    for round in 0..outer {
        corr.clear();
        reg.edges = associate(&reg.pose, &mut corr);
        reg.planes = corr.len() - reg.edges;
        let mut rep = solve(&mut reg.pose, &corr, &start, solver);
        reg.iterations += rep.iterations;
        if round == 0 {
            reg.first = rep;
        }
        // A point on a wall's foot matched to the ground's plane lies
        // centimetres above it and pulls the estimate down every sweep; the
        // map it then builds slopes (docs/odometry-study.md, experiment 5).
        if !rep.status.is_failure() && drop_off_surface(&mut corr, reg.edges, &reg.pose, plane_gate) {
            reg.planes = corr.len() - reg.edges;
            rep = solve(&mut reg.pose, &corr, &start, solver);
            reg.iterations += rep.iterations;
        }
        if rep.status.is_failure() {
            // Half-associated rounds are not trusted: back to the prediction.
            (reg.pose, reg.status) = (start, rep.status);
            break;
        }
    }
    reg
}

/// Drops the plane matches after the first `edges` (the edges) whose
/// residual at `pose` exceeds `gate`; whether any were dropped.
fn drop_off_surface(corr: &mut Vec<registration::Correspondence>, edges: usize, pose: &Pose, gate: f64) -> bool {
    if gate == f64::INFINITY {
        return false;
    }
    let (before, mut index) = (corr.len(), 0);
    corr.retain(|c| {
        index += 1;
        index <= edges || c.residual(pose) <= gate
    });
    corr.len() < before
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A VLP-16-like sweep from the centre of a 20 m x 16 m room with a
    /// floor 1.75 m below the sensor, standing still.
    fn room_sweep() -> Sweep {
        Sweep::from_organised(16, 1800, |r, c| {
            let elev = (15.0 - 2.0 * r as f64).to_radians();
            let az = std::f64::consts::PI * (1.0 - (2 * c + 1) as f64 / 1800.0);
            let d = [elev.cos() * az.cos(), elev.cos() * az.sin(), elev.sin()];
            let t = [(10.0 / d[0].abs()), (8.0 / d[1].abs()), if d[2] < 0.0 { 1.75 / -d[2] } else { f64::INFINITY }]
                .into_iter()
                .fold(f64::INFINITY, f64::min);
            Some(([d[0] * t, d[1] * t, d[2] * t], c as f64 / 1800.0))
        })
    }

    /// The ground, two walls, and points of a wall's foot 9 cm up matched to
    /// the ground's plane: solved with them, the pose sinks; the gate drops
    /// them after the first solve and the second lands on the truth.
    #[test]
    fn planar_points_off_their_surface_are_dropped() {
        use nalgebra::Vector3;
        use registration::{Correspondence, Target};
        let plane = |p: Vector3<f64>, n: Vector3<f64>, d: f64| Correspondence { p, target: Target::Plane { n, d } };
        let mut corr = Vec::new();
        for i in 0..200 {
            let (a, b) = ((i % 20) as f64 - 10.0, (i / 20) as f64 - 5.0);
            corr.push(plane(Vector3::new(a, b, -1.75), Vector3::z(), 1.75));
            corr.push(plane(Vector3::new(5.0, a, b * 0.2), Vector3::x(), -5.0));
            corr.push(plane(Vector3::new(a, 4.0, b * 0.2), Vector3::y(), -4.0));
            if i % 5 == 0 {
                let side = if i % 10 == 0 { 3.9 } else { -3.9 };
                corr.push(plane(Vector3::new(a, side, -1.66), Vector3::z(), 1.75));
            }
        }
        let solver = SolverConfig { iterations: 10, huber: 0.1, degeneracy_threshold: None, prior_weight: 0.0 };
        let height = |gate: f64| {
            let reg = register(Pose::identity(), 1, &solver, gate, |_, out| {
                out.extend_from_slice(&corr);
                0
            });
            assert_eq!(reg.status, SolveStatus::Solved);
            reg.pose.translation.z
        };
        assert!(height(f64::INFINITY) < -0.005, "without the gate the pose sinks: {}", height(f64::INFINITY));
        assert!(height(0.05).abs() < 1e-6, "with it: {}", height(0.05));
    }

    #[test]
    fn non_finite_points_are_dropped_and_counted() {
        let mut loam = Loam::new(OdometryConfig::default());
        let clean = room_sweep();
        loam.process(&clean);
        let mut bad = clean.clone();
        bad.rings[3][10].p.x = f64::NAN;
        bad.rings[7][500].time = f64::INFINITY;
        let est = loam.process(&bad);
        assert_eq!(est.diagnostics.dropped_points, 2);
        assert!(est.pose.translation.vector.iter().all(|v| v.is_finite()));
        assert!(est.pose.translation.vector.norm() < 0.01, "standing still: {:?}", est.pose);
    }

    #[test]
    fn an_empty_sweep_keeps_the_prediction_and_says_so() {
        let mut loam = Loam::new(OdometryConfig::default());
        for _ in 0..3 {
            loam.process(&room_sweep());
        }
        let est = loam.process(&Sweep { rings: vec![Vec::new(); 16] });
        assert_eq!(est.diagnostics.map_status, SolveStatus::TooFewMatches);
        assert!(est.diagnostics.min_eigenvalue.is_nan(), "no degeneracy measure without a solve");
        assert!(est.pose.translation.vector.norm() < 0.01);
    }
}
