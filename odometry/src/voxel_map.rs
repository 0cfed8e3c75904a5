//! The local map: points in the odometry frame, hashed into 1 m voxels that
//! hold a few points each at a minimum spacing (the map's downsampling), for
//! the 5-nearest-neighbour fits of scan-to-map matching.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

use nalgebra::Vector3;

pub type VoxelKey = (i32, i32, i32);

pub fn voxel_key(p: &Vector3<f64>, size: f64) -> VoxelKey {
    ((p.x / size).floor() as i32, (p.y / size).floor() as i32, (p.z / size).floor() as i32)
}

/// A fast, deterministic hash for voxel keys (the std SipHash is several
/// times slower and unneeded here).
#[derive(Default)]
pub struct KeyHasher(u64);

impl Hasher for KeyHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0 ^ b as u64).wrapping_mul(0x100_0000_01b3);
        }
    }
    fn write_i32(&mut self, v: i32) {
        self.0 = (self.0.rotate_left(21) ^ v as u32 as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    }
}

/// What a new point does to the map points within `resolution` of it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MapUpdate {
    /// Nothing: the first point of a spot stays forever.
    FirstCome,
    /// The nearest such point moves toward the new one, as a running mean
    /// over at most `memory` + 1 observations (0: the new point replaces it).
    Average { memory: u32 },
}

/// A map point: the position and how many observations it averages.
#[derive(Clone, Copy, Debug)]
struct MapPoint {
    p: Vector3<f64>,
    n: u32,
}

pub struct VoxelMap {
    /// Minimum spacing between points kept in the map (m).
    resolution: f64,
    update: MapUpdate,
    max_per_voxel: usize,
    voxels: HashMap<VoxelKey, Vec<MapPoint>, BuildHasherDefault<KeyHasher>>,
}

/// Side of the hashing voxels (m): the neighbour search radius is 1 m.
const CELL: f64 = 1.0;

impl VoxelMap {
    pub fn new(resolution: f64, update: MapUpdate) -> Self {
        let per_axis = (CELL / resolution).ceil() as usize;
        // A surface crosses a cell in about per_axis^2 spaced points.
        Self { resolution, update, max_per_voxel: (per_axis * per_axis).clamp(4, 40), voxels: HashMap::default() }
    }

    pub fn len(&self) -> usize {
        self.voxels.values().map(Vec::len).sum()
    }

    pub fn is_empty(&self) -> bool {
        self.voxels.is_empty()
    }

    /// Adds points that are at least `resolution` from those in their voxel;
    /// a point closer than that updates its nearest map point as `update` says.
    pub fn insert(&mut self, points: impl IntoIterator<Item = Vector3<f64>>) {
        let r2 = self.resolution * self.resolution;
        for p in points {
            let key = voxel_key(&p, CELL);
            let v = self.voxels.entry(key).or_default();
            let nearest = v
                .iter()
                .enumerate()
                .map(|(i, q)| (i, (q.p - p).norm_squared()))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .filter(|&(_, d2)| d2 < r2);
            match (nearest, self.update) {
                (None, _) if v.len() < self.max_per_voxel => v.push(MapPoint { p, n: 1 }),
                (Some((i, _)), MapUpdate::Average { memory }) => {
                    let m = &mut v[i];
                    let w = m.n.min(memory) as f64;
                    let moved = (m.p * w + p) / (w + 1.0);
                    // A point stays in the cell it is filed under.
                    if voxel_key(&moved, CELL) == key {
                        m.p = moved;
                        m.n = m.n.saturating_add(1);
                    }
                }
                _ => {}
            }
        }
    }

    /// Drops the voxels farther than `radius` from `center` (horizontally).
    pub fn crop(&mut self, center: &Vector3<f64>, radius: f64) {
        let r = (radius / CELL).ceil() as i64 + 1;
        let c = voxel_key(center, CELL);
        self.voxels.retain(|k, _| {
            let (dx, dy) = ((k.0 - c.0) as i64, (k.1 - c.1) as i64);
            dx * dx + dy * dy <= r * r
        });
    }

    /// The `k` nearest map points within 1 m, nearest first, as
    /// (point, squared distance).
    pub fn nearest(&self, q: &Vector3<f64>, k: usize, out: &mut Vec<(Vector3<f64>, f64)>) {
        out.clear();
        let c = voxel_key(q, CELL);
        // q's offset inside its cell, per axis, to bound the distance to each
        // neighbouring cell; the home cell first, so the bound tightens early.
        let frac = [q.x / CELL - c.0 as f64, q.y / CELL - c.1 as f64, q.z / CELL - c.2 as f64];
        let gap = |axis: usize, d: i32| -> f64 {
            match d {
                -1 => frac[axis] * CELL,
                1 => (1.0 - frac[axis]) * CELL,
                _ => 0.0,
            }
        };
        for (dx, dy, dz) in NEIGHBOURS {
            let lower = gap(0, dx).powi(2) + gap(1, dy).powi(2) + gap(2, dz).powi(2);
            let bound = if out.len() < k { CELL * CELL } else { out[k - 1].1 };
            if lower > bound {
                continue;
            }
            let Some(v) = self.voxels.get(&(c.0 + dx, c.1 + dy, c.2 + dz)) else { continue };
            for m in v {
                let d2 = (m.p - q).norm_squared();
                if d2 <= CELL * CELL && (out.len() < k || d2 < out[k - 1].1) {
                    let pos = out.partition_point(|e| e.1 <= d2);
                    out.insert(pos, (m.p, d2));
                    out.truncate(k);
                }
            }
        }
    }
}

/// The 27 cells around a point's own, its own first.
const NEIGHBOURS: [(i32, i32, i32); 27] = {
    let mut out = [(0, 0, 0); 27];
    let mut i = 1;
    let mut dx = -1;
    while dx <= 1 {
        let mut dy = -1;
        while dy <= 1 {
            let mut dz = -1;
            while dz <= 1 {
                if !(dx == 0 && dy == 0 && dz == 0) {
                    out[i] = (dx, dy, dz);
                    i += 1;
                }
                dz += 1;
            }
            dy += 1;
        }
        dx += 1;
    }
    out
};
