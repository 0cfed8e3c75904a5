//! Where the VLP-16 model puts a silhouette (docs/odometry-study.md,
//! experiment 8): a slab's vertical edge at a known azimuth, seen by one ring
//! from `R` m at 400 sub-column phases of the sensor's heading. For each
//! phase the last return on the slab is found; its angular distance inside
//! the edge, in column steps, is 0.5 on average for a ray sampler (the edge
//! is uniform in the gap to the next column) and less for a beam whose
//! footprint reaches past its centre. Against the sky and against a wall
//! 7.5 m behind the edge; the slab's face square to the view or at 20
//! degrees to the beam.
//!
//! cargo run --release --example silhouette_offset

use glam::Vec3;
use sim::ground::Ground;
use sim::lidar::SweepInput;
use sim::shapes::{Class, Primitive, Shape};
use sim::{Lidar, LidarConfig, Pose3};

const RING: usize = 8;
const PHASES: usize = 400;

/// A thin slab from its edge (at azimuth 0 and `range` m in the sensor's
/// frame) along `along` (unit, horizontal) for 5 m, 6 m high.
fn slab(range: f32, along: Vec3) -> Primitive {
    let edge = Vec3::new(range, 0.0, 0.0);
    let center = edge + along * 2.5 + Vec3::new(0.0, 0.0, 3.0);
    Primitive {
        shape: Shape::Cuboid { center, half: Vec3::new(2.5, 0.001, 3.0), yaw: along.y.atan2(along.x) },
        class: Class::Building,
    }
}

/// Mean and standard deviation over the phases of the last return's angle
/// inside the edge, in column steps (phases with no return on the slab are
/// left out).
fn offsets(cfg: LidarConfig, range: f32, grazing_deg: f32, wall_behind: bool) -> (f64, f64) {
    let lidar = Lidar::new(cfg);
    // The face runs from the edge away from the sensor's left, at `grazing_deg` to the beam.
    let g = grazing_deg.to_radians();
    let along = Vec3::new(g.cos(), -g.sin(), 0.0);
    let mut statics = vec![slab(range, along)];
    if wall_behind {
        // Its face 7.5 m beyond the edge, square to the view.
        statics.push(Primitive {
            shape: Shape::Cuboid {
                center: Vec3::new(range + 8.0, 0.0, 5.0),
                half: Vec3::new(0.5, 30.0, 5.0),
                yaw: 0.0,
            },
            class: Class::Wall,
        });
    }
    let road = sim::Road::new(vec![sim::road::Piece::Straight { length: 200.0 }], 14.0, 4, 0.15, 3.0);
    let ground = Ground::flat();
    let step = 2.0 * std::f64::consts::PI / cfg.columns as f64;
    let mut inside = Vec::new();
    for k in 0..PHASES {
        // Heading: the columns swept across the edge by a fraction of a step.
        let yaw = step * k as f64 / PHASES as f64;
        let pose = Pose3 { yaw, ..Pose3::default() };
        let scan = lidar.sweep(&SweepInput {
            statics: &statics,
            traffic: &[],
            road: &road,
            ground: &ground,
            ego_path: &[pose, pose],
            t0: 0.0,
            frame: k as u64,
            seeds: [k as u64, 7],
        });
        // The slab lies at negative azimuths (the sensor's right) of the edge.
        let last = (0..cfg.columns)
            .map(|c| (c, scan.index(RING, c)))
            .filter(|&(_, i)| scan.has_return(i) && scan.class[i] == Class::Building)
            .map(|(c, _)| cfg.azimuth(c) + yaw)
            .filter(|a| a.abs() < 0.5)
            .fold(f64::NEG_INFINITY, f64::max);
        if last.is_finite() {
            inside.push(-last / step);
        }
    }
    let n = inside.len() as f64;
    let mean = inside.iter().sum::<f64>() / n;
    let sd = (inside.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    (mean, sd)
}

fn main() {
    let sensors =
        [("default", LidarConfig::default()), ("rays", LidarConfig { beam_divergence: 0.0, ..LidarConfig::default() })];
    println!("| sensor | background | face to the beam (deg) | range (m) | last return inside the edge (column steps, mean ± sd) |");
    println!("|---|---|---|---:|---|");
    for (name, cfg) in sensors {
        for wall in [false, true] {
            for grazing in [90.0, 20.0] {
                for range in [5.0, 10.0, 20.0, 40.0] {
                    let (mean, sd) = offsets(cfg, range, grazing, wall);
                    let background = if wall { "wall 7.5 m behind" } else { "sky" };
                    println!("| {name} | {background} | {grazing} | {range} | {mean:.3} ± {sd:.3} |");
                }
            }
        }
    }
}
