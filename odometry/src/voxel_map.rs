//! The local map: points in the odometry frame, hashed into 1 m voxels that
//! hold a few points each at a minimum spacing (the map's downsampling), for
//! the 5-nearest-neighbour fits of scan-to-map matching.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

use nalgebra::Vector3;

/// Integer coordinates of a voxel.
pub type VoxelKey = (i32, i32, i32);

/// The voxel of `p` for voxels of `size` (m).
pub fn voxel_key(p: &Vector3<f64>, size: f64) -> VoxelKey {
    (floor_i32(p.x / size), floor_i32(p.y / size), floor_i32(p.z / size))
}

/// `v.floor() as i32`, for every input (NaN, infinities, saturation), without
/// the call to libm's `floor` that the x86-64 baseline makes of it (3.3% of
/// the odometry's instructions, callgrind).
#[inline]
fn floor_i32(v: f64) -> i32 {
    let t = v as i32;
    t.saturating_sub(((t as f64) > v) as i32)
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
    Average {
        /// Observations remembered besides the new one.
        memory: u32,
    },
    /// The nearest such point is replaced by the new one if the new one was
    /// seen from less than `factor` times its range: the map keeps the
    /// closest look, whose column step (and so silhouette offset) is smallest.
    Nearer {
        /// Range ratio below which a new observation replaces the old.
        factor: f64,
    },
}

/// A map point: the position, how many observations it averages and the
/// range it was seen from.
#[derive(Clone, Copy, Debug)]
struct MapPoint {
    p: Vector3<f64>,
    n: u32,
    /// Its range from the sensor when it was observed (m).
    range: f32,
}

/// A set of voxel keys with the fast hash.
pub type KeySet = std::collections::HashSet<VoxelKey, BuildHasherDefault<KeyHasher>>;

/// A point map in voxels of its resolution: at most a few points per voxel, found by their neighbourhood.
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
    /// An empty map keeping points `resolution` (m) apart, updated by `update`.
    pub fn new(resolution: f64, update: MapUpdate) -> Self {
        let per_axis = (CELL / resolution).ceil() as usize;
        // A surface crosses a cell in about per_axis^2 spaced points.
        Self { resolution, update, max_per_voxel: (per_axis * per_axis).clamp(4, 40), voxels: HashMap::default() }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.voxels.values().map(Vec::len).sum()
    }

    /// Whether the map has no points.
    pub fn is_empty(&self) -> bool {
        self.voxels.is_empty()
    }

    /// Adds points seen from `origin` (the sensor's position) that are at
    /// least `resolution` from those in their voxel; a point closer than
    /// that updates its nearest map point as `update` says.
    pub fn insert(&mut self, points: impl IntoIterator<Item = Vector3<f64>>, origin: &Vector3<f64>) {
        let r2 = self.resolution * self.resolution;
        for p in points {
            let range = (p - origin).norm() as f32;
            let key = voxel_key(&p, CELL);
            let v = self.voxels.entry(key).or_default();
            if self.update == MapUpdate::FirstCome && v.len() >= self.max_per_voxel {
                continue; // nothing a new point could change
            }
            let nearest = v
                .iter()
                .enumerate()
                .map(|(i, q)| (i, (q.p - p).norm_squared()))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .filter(|&(_, d2)| d2 < r2);
            match (nearest, self.update) {
                (None, _) if v.len() < self.max_per_voxel => v.push(MapPoint { p, n: 1, range }),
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
                (Some((i, _)), MapUpdate::Nearer { factor }) => {
                    let m = &mut v[i];
                    if (range as f64) < factor * m.range as f64 {
                        (m.p, m.range) = (p, range);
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
    /// (point, squared distance). For many queries, `Searcher` is faster.
    pub fn nearest(&self, q: &Vector3<f64>, k: usize, out: &mut Vec<(Vector3<f64>, f64)>) {
        Searcher::new(self).nearest(q, k, out);
    }
}

/// Nearest-neighbour queries that remember the cells they looked up while
/// consecutive queries fall in the same cell, as a sweep's points in ring
/// order mostly do: the hash lookups were most of a query's cost.
pub struct Searcher<'a> {
    map: &'a VoxelMap,
    home: Option<VoxelKey>,
    /// Per neighbouring cell: not looked up yet, or its points.
    cells: [Option<&'a [MapPoint]>; 27],
}

impl<'a> Searcher<'a> {
    /// A searcher over `map`, with its lookups cached.
    pub fn new(map: &'a VoxelMap) -> Self {
        Searcher { map, home: None, cells: [None; 27] }
    }

    /// The `k` nearest map points within 1 m, nearest first, as
    /// (point, squared distance).
    pub fn nearest(&mut self, q: &Vector3<f64>, k: usize, out: &mut Vec<(Vector3<f64>, f64)>) {
        out.clear();
        let c = voxel_key(q, CELL);
        if self.home != Some(c) {
            self.home = Some(c);
            self.cells = [None; 27];
        }
        // q's offset inside its cell, per axis, to bound the distance to each
        // neighbouring cell; the home cell first, so the bound tightens early.
        let frac = [q.x / CELL - c.0 as f64, q.y / CELL - c.1 as f64, q.z / CELL - c.2 as f64];
        // Per axis, the squared gap to the cell below, q's own and the one above.
        let gap2 = frac.map(|f| [(f * CELL).powi(2), 0.0, ((1.0 - f) * CELL).powi(2)]);
        for (i, (dx, dy, dz)) in NEIGHBOURS.into_iter().enumerate() {
            let lower = gap2[0][(dx + 1) as usize] + gap2[1][(dy + 1) as usize] + gap2[2][(dz + 1) as usize];
            let bound = if out.len() < k { CELL * CELL } else { out[k - 1].1 };
            if lower > bound {
                continue;
            }
            let map = self.map;
            let cell = *self.cells[i]
                .get_or_insert_with(|| map.voxels.get(&(c.0 + dx, c.1 + dy, c.2 + dz)).map_or(&[][..], Vec::as_slice));
            for m in cell {
                let d2 = (m.p - q).norm_squared();
                if d2 <= CELL * CELL && (out.len() < k || d2 < out[k - 1].1) {
                    // Into place after the points no farther, dropping the k+1-th.
                    if out.len() < k {
                        out.push((m.p, d2));
                    } else {
                        out[k - 1] = (m.p, d2);
                    }
                    let mut j = out.len() - 1;
                    while j > 0 && out[j - 1].1 > d2 {
                        out.swap(j - 1, j);
                        j -= 1;
                    }
                }
            }
        }
    }
}

/// The 27 cells around a point's own: its own first, then the 6 sharing a
/// face, the 12 sharing an edge and the 8 sharing a corner, so that the
/// bound on the k-th distance tightens before the far cells are reached.
const NEIGHBOURS: [(i32, i32, i32); 27] = {
    let mut out = [(0, 0, 0); 27];
    let mut i = 1;
    let mut offsets = 1;
    while offsets <= 3 {
        let mut dx = -1;
        while dx <= 1 {
            let mut dy = -1;
            while dy <= 1 {
                let mut dz = -1;
                while dz <= 1 {
                    if (dx != 0) as i32 + (dy != 0) as i32 + (dz != 0) as i32 == offsets {
                        out[i] = (dx, dy, dz);
                        i += 1;
                    }
                    dz += 1;
                }
                dy += 1;
            }
            dx += 1;
        }
        offsets += 1;
    }
    out
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floor_i32_is_floor_then_cast() {
        let mut uniform = crate::test_rng::uniform(7);
        let mut values = vec![0.0, -0.0, -0.5, 0.5, -1.0, 1.0, 2.9999999, -3.0000001, f64::NAN, f64::INFINITY];
        values.extend([
            f64::NEG_INFINITY,
            2.5e9,
            -2.5e9,
            i32::MAX as f64 + 0.5,
            i32::MIN as f64 - 0.5,
            1e-300,
            -1e-300,
        ]);
        values.extend((0..10_000).map(|_| (uniform() - 0.5) * 1e4));
        for v in values {
            assert_eq!(floor_i32(v), v.floor() as i32, "{v}");
        }
    }

    /// The k nearest within 1 m, against a brute-force search.
    #[test]
    fn nearest_matches_brute_force() {
        let mut rand = crate::test_rng::uniform(7);
        let points: Vec<Vector3<f64>> =
            (0..3000).map(|_| Vector3::new(rand() * 8.0, rand() * 8.0, rand() * 2.0)).collect();
        let mut map = VoxelMap::new(0.1, MapUpdate::FirstCome);
        map.insert(points.iter().copied(), &Vector3::zeros());
        let kept: Vec<Vector3<f64>> = map.voxels.values().flatten().map(|m| m.p).collect();
        let mut out = Vec::new();
        for _ in 0..500 {
            let q = Vector3::new(rand() * 8.0, rand() * 8.0, rand() * 2.0);
            for k in [1, 5, 8] {
                map.nearest(&q, k, &mut out);
                let mut d2: Vec<f64> = kept.iter().map(|p| (p - q).norm_squared()).filter(|&d| d <= 1.0).collect();
                d2.sort_by(f64::total_cmp);
                d2.truncate(k);
                let got: Vec<f64> = out.iter().map(|e| e.1).collect();
                assert_eq!(got, d2, "query {q:?}, k {k}");
            }
        }
    }

    #[test]
    fn updates_keep_replace_or_average() {
        let a = Vector3::new(0.5, 0.5, 0.5);
        let b = Vector3::new(0.6, 0.5, 0.5);
        let only = |update| {
            let mut map = VoxelMap::new(0.4, update);
            map.insert([a, b], &Vector3::zeros());
            let v: Vec<Vector3<f64>> = map.voxels.values().flatten().map(|m| m.p).collect();
            assert_eq!(v.len(), 1);
            v[0]
        };
        assert_eq!(only(MapUpdate::FirstCome), a);
        assert_eq!(only(MapUpdate::Average { memory: 0 }), b);
        assert!((only(MapUpdate::Average { memory: u32::MAX }) - (a + b) / 2.0).norm() < 1e-12);
    }
}
