//! A Velodyne VLP-16 by ray casting: 16 beams, 1800 columns, each column
//! fired at its own time in the sweep with the ego and the traffic where they
//! are then. Each beam is two half-beams whose echoes `beam.rs` turns into
//! what the sensor reports. Range noise, detection, dropouts and porous
//! canopies are drawn from generators keyed by (scene seed, episode seed,
//! frame, ray), so a scan does not depend on the number of threads.

use crate::ground::Ground;
use crate::road::Road;
use crate::scan::{Scan, SensorPose};
use crate::sensor::LidarConfig;
use crate::shapes::{Prepared, Primitive, Shape};
use crate::traffic::TrafficVehicle;
use crate::vehicle::Pose3;
use rayon::prelude::*;
use util::KeyedRng;

mod bins;
mod column;
mod ray;

use bins::ColumnBins;
use column::{ColumnBuffer, Ray};

/// What a sweep needs from the world.
pub struct SweepInput<'a> {
    /// The static primitives (the ground is implicit).
    pub statics: &'a [Primitive],
    /// The traffic, moved to each column's firing time.
    pub traffic: &'a [TrafficVehicle],
    /// The road (for the traffic's poses).
    pub road: &'a Road,
    /// The ground under everything.
    pub ground: &'a Ground,
    /// Ego rear-axle poses at equal time steps over the sweep, start and end
    /// included.
    pub ego_path: &'a [Pose3],
    /// Time at the sweep's start (s).
    pub t0: f64,
    /// The frame number, part of every ray's random key.
    pub frame: u64,
    /// (scene seed, episode seed): with frame and ray, the noise key.
    pub seeds: [u64; 2],
}

/// The VLP-16 ray caster: sweeps the world column by column.
#[derive(Clone, Debug)]
pub struct Lidar {
    /// The sensor's physical parameters.
    pub config: LidarConfig,
    /// Per ring: (cos elevation, sin elevation).
    elev: Vec<(f32, f32)>,
    /// Per ring: tan elevation.
    elev_tan: Vec<f32>,
    /// Per column: (cos azimuth, sin azimuth).
    azim: Vec<(f32, f32)>,
    /// Per column: (cos, sin) of the azimuths of the beam's two halves.
    halves: Vec<[(f32, f32); 2]>,
}

impl Lidar {
    /// A caster with these parameters.
    pub fn new(config: LidarConfig) -> Self {
        assert!(config.rings <= 16, "a sweep holds at most 16 rings per column");
        let elev = (0..config.rings)
            .map(|r| {
                let e = config.elevation(r) as f32;
                (e.cos(), e.sin())
            })
            .collect();
        let elev_tan = (0..config.rings).map(|r| config.elevation(r).tan() as f32).collect();
        let azim = (0..config.columns)
            .map(|c| {
                let a = config.azimuth(c) as f32;
                (a.cos(), a.sin())
            })
            .collect();
        // The centres of the footprint's two halves, a quarter of the
        // divergence either side of the beam's axis.
        let quarter = config.beam_divergence / 4.0;
        let halves = (0..config.columns)
            .map(|c| {
                let a = config.azimuth(c);
                [a + quarter, a - quarter].map(|a| (a.cos() as f32, a.sin() as f32))
            })
            .collect();
        Self { config, elev, elev_tan, azim, halves }
    }

    /// Sensor pose at sweep fraction `u` in [0, 1], `mount_height` above
    /// the body frame's origin along the body's z, and its rotation matrix.
    fn sensor_pose(&self, path: &[Pose3], u: f64) -> (SensorPose, [[f64; 3]; 3]) {
        let n = path.len() - 1;
        let x = (u * n as f64).clamp(0.0, n as f64);
        let i = (x.floor() as usize).min(n.saturating_sub(1));
        let body = if n == 0 { path[0] } else { path[i].lerp(&path[i + 1], x - i as f64) };
        let rot = body.rotation();
        let [x, y, z] = body.to_world_with(&rot, [0.0, 0.0, self.config.mount_height]);
        (Pose3 { x, y, z, ..body }, rot)
    }

    /// Casts one full sweep: the candidates of every column (`bins`), then
    /// each column's rays where the sensor is when it fires (`column`).
    pub fn sweep(&self, input: &SweepInput) -> Scan {
        let cfg = &self.config;
        let t_mid = input.t0 + cfg.period / 2.0;
        let movers: Vec<(Shape, f32)> = input
            .traffic
            .iter()
            .map(|v| (v.shape(input.road, t_mid), (v.max_speed() * cfg.period / 2.0 + 0.05) as f32))
            .collect();
        let statics: Vec<Prepared> = input.statics.iter().map(|p| Prepared::new(p.shape)).collect();
        let sweep = SweepShared {
            input,
            bins: self.bin(&statics, &movers, input.ego_path),
            statics,
            // One band per ring for the whole sweep, for the largest tilt on
            // the path: a column's own tilt, between its poses', is no larger
            // (the sum of two linear functions' magnitudes peaks at an end).
            rings: self.ring_slopes(largest_tilt(input.ego_path)),
            rng: KeyedRng::new(&[input.seeds[0], input.seeds[1], input.frame]),
        };
        let columns: Vec<(SensorPose, [Ray; 16])> = (0..cfg.columns)
            .into_par_iter()
            .map_init(ColumnBuffer::default, |local, c| self.column(&sweep, c, local))
            .collect();
        self.scan_of(input, &columns)
    }

    /// The sweep's columns as a scan, row-major (ring by ring): each column
    /// read once, its rays written to their rows (a pass per row over the
    /// columns was 0.2 ms a sweep).
    fn scan_of(&self, input: &SweepInput, columns: &[(SensorPose, [Ray; 16])]) -> Scan {
        let cfg = &self.config;
        let n = cfg.rays();
        let none = Ray::default();
        let mut scan = Scan {
            frame: input.frame,
            stamp: input.t0,
            rings: cfg.rings,
            columns: cfg.columns,
            period: cfg.period,
            fov_deg: [cfg.fov_up_deg, cfg.fov_down_deg],
            range: vec![none.range; n],
            points: vec![none.point; n],
            class: vec![none.class; n],
            column_time: (0..cfg.columns).map(|c| cfg.column_time(c) as f32).collect(),
            column_pose: columns.iter().map(|(pose, _)| *pose).collect(),
        };
        for (c, (_, rays)) in columns.iter().enumerate() {
            for (r, ray) in rays.iter().enumerate().take(cfg.rings) {
                let i = r * cfg.columns + c;
                (scan.range[i], scan.points[i], scan.class[i]) = (ray.range, ray.point, ray.class);
            }
        }
        scan
    }
}

/// What every column of one sweep shares.
struct SweepShared<'a> {
    input: &'a SweepInput<'a>,
    /// The primitives each column may see.
    bins: ColumnBins,
    /// The static primitives' shapes, prepared.
    statics: Vec<Prepared>,
    /// Per ring, the slopes its rays may take.
    rings: bins::RingSlopes,
    /// The sweep's noise key; each ray draws from its own.
    rng: KeyedRng,
}

/// The largest |roll| + |pitch| (rad) of the poses on `path`.
fn largest_tilt(path: &[Pose3]) -> f64 {
    path.iter().map(|p| p.roll.abs() + p.pitch.abs()).fold(0.0, f64::max)
}
