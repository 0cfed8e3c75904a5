//! Moving traffic from the lidar alone: the pixels of objects that moved
//! since the last sweep, for `ours`'s traffic mask without the simulator's
//! semantic class (the ranker's second version).
//!
//! 1. Each pixel with a return goes to the world through its column's pose
//!    (the ground truth, as the agents' control uses).
//! 2. A pixel moved if no point of the sweeps half a second to 0.8 s back
//!    (`LOOKBACK_SWEEPS`, `WINDOW_SWEEPS`) lies within `MOVED_M` of it (a
//!    hash of `MOVED_M` cells). A static surface seen again from a few metres on is
//!    resampled within a ring's spacing; a vehicle has moved, though only
//!    its leading and trailing faces show it.
//! 3. The pixels above the ground (`ground.rs`) are cut into objects
//!    (Bogoslavskyi and Stachniss 2016: neighbours are one object when the
//!    angle between the farther beam and the line joining their points
//!    exceeds `JOIN_ANGLE_DEG`).
//! 4. An object is moving traffic if enough of its pixels moved
//!    (`MOVED_SHARE`, since a car's sides resample themselves as it drives
//!    along them) and it is no longer than a vehicle (`MAX_LENGTH_M`: a wall
//!    whose far end comes into view is not traffic).

use std::collections::{HashMap, VecDeque};

use sim::Scan;

use ranker::RangeImage;

/// A point is moved when the sweep `LOOKBACK_SWEEPS` back had none this
/// close (m).
pub const MOVED_M: f64 = 0.3;
/// How many sweeps back a point is looked for: 0.5 s at 10 Hz, so that a
/// vehicle faster than MOVED_M / 0.5 s = 0.6 m/s has moved farther than
/// MOVED_M (the benchmark's slowest traffic drives at 1.2 m/s).
pub const LOOKBACK_SWEEPS: usize = 5;
/// How many sweeps, from `LOOKBACK_SWEEPS` back on, a point is looked for
/// in: a porous canopy returns from random depths, and four sweeps sample
/// its volume more densely than one.
pub const WINDOW_SWEEPS: usize = 4;
/// Neighbouring pixels are one object when the angle at the nearer point
/// between the farther beam and the line joining the points exceeds this:
/// Bogoslavskyi and Stachniss's 10 deg.
pub const JOIN_ANGLE_DEG: f64 = 10.0;
/// Pixels above the local ground that count (m): above the road's band.
pub const MIN_HEIGHT_M: f32 = 0.2;
/// Share of an object's pixels that must have moved.
pub const MOVED_SHARE: f64 = 0.2;
/// Smallest object (pixels): fewer is noise or a sliver.
pub const MIN_PIXELS: usize = 10;
/// Longest object that can be a vehicle, across its horizontal extent (m):
/// a bus is 12 m.
pub const MAX_LENGTH_M: f64 = 13.0;

/// A sweep's world points, hashed by `MOVED_M` cells.
#[derive(Clone, Debug, Default)]
struct LastSweep {
    cells: HashMap<[i32; 3], Vec<[f64; 3]>>,
}

impl LastSweep {
    fn cell(p: [f64; 3]) -> [i32; 3] {
        p.map(|v| (v / MOVED_M).floor() as i32)
    }

    fn of(points: impl Iterator<Item = [f64; 3]>) -> Self {
        let mut cells: HashMap<[i32; 3], Vec<[f64; 3]>> = HashMap::new();
        for p in points {
            cells.entry(Self::cell(p)).or_default().push(p);
        }
        Self { cells }
    }

    /// Whether a point of the last sweep lies within `MOVED_M` of `p`.
    fn near(&self, p: [f64; 3]) -> bool {
        let c = Self::cell(p);
        (-1..=1).any(|dx| {
            (-1..=1).any(|dy| {
                (-1..=1).any(|dz| {
                    self.cells.get(&[c[0] + dx, c[1] + dy, c[2] + dz]).is_some_and(|q| {
                        q.iter().any(|q| {
                            (q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2) + (q[2] - p[2]).powi(2) <= MOVED_M * MOVED_M
                        })
                    })
                })
            })
        })
    }
}

/// The moving-traffic detector: what it keeps of the last sweeps.
#[derive(Clone, Debug, Default)]
pub struct MovingTraffic {
    /// The last LOOKBACK_SWEEPS + WINDOW_SWEEPS - 1 sweeps, oldest first.
    last: VecDeque<LastSweep>,
}

impl MovingTraffic {
    /// Forgets the last sweeps.
    pub fn reset(&mut self) {
        self.last.clear();
    }

    /// The pixels of `image` (the range image of `scan`, whose columns are
    /// the scan's) on moving objects, row-major; `heights` are the pixels'
    /// heights above the local ground. Nothing is moving on a first sweep;
    /// until `LOOKBACK_SWEEPS` have been seen, the oldest is looked in.
    pub fn mask(&mut self, scan: &Scan, image: &RangeImage, heights: &[f32]) -> Vec<bool> {
        let (rows, columns) = (image.rows, image.columns);
        let directions = image.directions();
        // Each column's rotation once, not once a pixel.
        let rotations: Vec<[[f64; 3]; 3]> = scan.column_pose.iter().map(|p| p.rotation()).collect();
        let world: Vec<Option<[f64; 3]>> = (0..rows * columns)
            .map(|i| {
                let (r, c) = (image.range[i] as f64, i % columns);
                (r > 0.0).then(|| scan.column_pose[c].to_world_with(&rotations[c], directions.point_of_pixel(i, r)))
            })
            .collect();
        let mut moving = vec![false; rows * columns];
        if !self.last.is_empty() {
            // The sweeps at least LOOKBACK_SWEEPS back, or the oldest kept.
            let old = self.last.len().saturating_sub(LOOKBACK_SWEEPS - 1).max(1);
            let near = |p: [f64; 3]| self.last.iter().take(old).any(|s| s.near(p));
            let above = |i: usize| world[i].is_some() && heights[i] >= MIN_HEIGHT_M;
            // Small objects are never traffic: no neighbour search for them.
            for object in objects(image, &above).into_iter().filter(|o| o.len() >= MIN_PIXELS) {
                let moved = object.iter().filter(|&&i| !near(world[i].expect("a return"))).count();
                let long = horizontal_extent(object.iter().map(|&i| world[i].expect("a return"))) > MAX_LENGTH_M;
                if moved as f64 >= MOVED_SHARE * object.len() as f64 && !long {
                    object.iter().for_each(|&i| moving[i] = true);
                }
            }
        }
        if self.last.len() == LOOKBACK_SWEEPS + WINDOW_SWEEPS - 1 {
            self.last.pop_front();
        }
        self.last.push_back(LastSweep::of(world.into_iter().flatten()));
        moving
    }
}

/// The objects among the pixels `member` admits: connected components over
/// the 4-neighbourhood (the width wraps), joined by the angle criterion.
fn objects(image: &RangeImage, member: &dyn Fn(usize) -> bool) -> Vec<Vec<usize>> {
    let (rows, columns) = (image.rows, image.columns);
    let (row_step, column_step) = (image.row_step().to_radians(), (360.0 / columns as f64).to_radians());
    let min_beta = JOIN_ANGLE_DEG.to_radians();
    let joined = |a: usize, b: usize, alpha: f64| {
        let (ra, rb) = (image.range[a] as f64, image.range[b] as f64);
        let (d1, d2) = (ra.max(rb), ra.min(rb));
        (d2 * alpha.sin()).atan2(d1 - d2 * alpha.cos()) > min_beta
    };
    let mut seen = vec![false; rows * columns];
    let mut out = Vec::new();
    for start in 0..rows * columns {
        if seen[start] || !member(start) {
            continue;
        }
        seen[start] = true;
        let mut object = vec![start];
        let mut k = 0;
        while k < object.len() {
            let i = object[k];
            k += 1;
            let (r, c) = (i / columns, i % columns);
            // Right, left (the width wraps), up, down; None off the image.
            let neighbours = [
                Some((r * columns + (c + 1) % columns, column_step)),
                Some((r * columns + (c + columns - 1) % columns, column_step)),
                (r > 0).then(|| ((r - 1) * columns + c, row_step)),
                (r + 1 < rows).then(|| ((r + 1) * columns + c, row_step)),
            ];
            for (j, alpha) in neighbours.into_iter().flatten() {
                if !seen[j] && member(j) && joined(i, j, alpha) {
                    seen[j] = true;
                    object.push(j);
                }
            }
        }
        out.push(object);
    }
    out
}

/// The largest horizontal distance across `points` (m), by their bounding
/// box's diagonal.
fn horizontal_extent(points: impl Iterator<Item = [f64; 3]>) -> f64 {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in points {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (hi[0] - lo[0]).hypot(hi[1] - lo[1])
}

/// Per class (indexed by `Class as usize`), how many pixels with a return
/// were seen and how many of them the mask took, over a drive of `scene`
/// (seed `seed`) in its lane at its desired speed, `frames` sweeps at most:
/// how the mask agrees with the simulator's classes.
pub fn agreement_with_classes(scene: &sim::Scene, seed: u64, frames: usize) -> Vec<(usize, usize)> {
    use ranker::inference::ground::heights_above_ground;
    let mut world = sim::World::new(scene, seed);
    let mut detector = MovingTraffic::default();
    let mut tally = vec![(0usize, 0usize); sim::Class::ALL.len()];
    let mut scan = world.initial_scan();
    for _ in 0..frames {
        if world.ego_frenet().0 > scene.road.length() - 10.0 {
            break;
        }
        let (image, classes) = crate::ours::range_image_of(&scan);
        let mask = detector.mask(&scan, &image, &heights_above_ground(&image));
        for (i, &c) in classes.iter().enumerate().filter(|(_, c)| **c != sim::Class::None) {
            tally[c as usize].0 += 1;
            tally[c as usize].1 += mask[i] as usize;
        }
        let v = world.ego.state.speed;
        scan = world.step(sim::Control { accel: (scene.spec.ego.v_des - v).clamp(-2.0, 2.0), steer: 0.0 }).0;
    }
    tally
}
