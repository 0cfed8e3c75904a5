//! LOAM feature extraction (Zhang & Singh 2014, A-LOAM's constants): per
//! ring, the curvature over 5 neighbours each side; 6 sectors per ring; per
//! sector the sharpest points as edges and the flattest as planar points,
//! with neighbour suppression; points at occlusion boundaries and on
//! surfaces nearly parallel to the beam are never picked.

use nalgebra::Vector3;

use crate::silhouette;
use crate::sweep::{Sweep, SweepPoint};

/// LOAM's feature selection (A-LOAM's values unless a field says otherwise).
#[derive(Clone, Copy, Debug)]
pub struct FeatureConfig {
    /// Sectors per ring, each picking its own features (A-LOAM: 6).
    pub sectors: usize,
    /// Curvature below which a point may be planar (A-LOAM: 0.1).
    pub flat_threshold: f64,
    /// Curvature above which a point may be an edge. A-LOAM uses 0.1 for
    /// both, but range noise adds about 110 sigma^2 chi2(1) to the
    /// curvature: at the VLP-16's sigma = 1.5 cm, 4% of the points of a
    /// smooth wall pass 0.1 and become "edges" that match noise. 0.3 is the
    /// 99.95% quantile of that noise; a 90-degree corner still passes it
    /// beyond about 7 m, poles and canopies everywhere.
    pub edge_threshold: f64,
    /// Sharpest points per sector kept as `sharp` (A-LOAM: 2).
    pub sharp_per_sector: usize,
    /// Points per sector kept as `less_sharp` (A-LOAM: 20).
    pub less_sharp_per_sector: usize,
    /// Flattest points per sector kept as `flat` (A-LOAM: 4).
    pub flat_per_sector: usize,
    /// Voxel size of the less-flat set (m).
    pub less_flat_voxel: f64,
    /// Returns on surfaces within this angle of level are never edges (deg).
    pub level_angle_deg: f64,
    /// Missing returns up to which a curvature window is taken as one
    /// surface sampled unevenly and corrected for it (random dropouts, a
    /// few in a row); wider gaps lie between objects and keep LOAM's
    /// curvature. 0: LOAM's curvature everywhere.
    pub max_gap: usize,
    /// Where an edge at a silhouette is put, in face steps beyond the last
    /// return on the object (0: at the return, as LOAM). The VLP-16 model
    /// puts its last return 0.30 column steps inside an edge on average
    /// (0.30-0.31 square to the view at 5-40 m, 0.24-0.29 with the face at
    /// 20 deg to the beam, 0.7 at that angle before a wall 20-40 m out; a
    /// ray sampler 0.5: the example `silhouette_offset`,
    /// docs/odometry-study.md experiment 8): half the 0.2 deg step less the
    /// quarter of the 3 mrad footprint by which its outer half-beam reaches
    /// past the centre, (0.5 - 0.75 / 3.49) = 0.29.
    pub silhouette_shift: f64,
}

impl Default for FeatureConfig {
    fn default() -> Self {
        Self {
            sectors: 6,
            flat_threshold: 0.1,
            edge_threshold: 0.3,
            sharp_per_sector: 2,
            less_sharp_per_sector: 20,
            flat_per_sector: 4,
            less_flat_voxel: 0.2,
            level_angle_deg: 10.0,
            max_gap: 4,
            silhouette_shift: 0.3,
        }
    }
}

/// A feature point: position, sweep-time fraction, ring, and column.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FeaturePoint {
    /// In the sensor frame at its firing time (m).
    pub p: Vector3<f64>,
    /// Fraction of the sweep elapsed when it fired, in [0, 1].
    pub time: f64,
    /// Ring (beam) it came from, top beam 0.
    pub ring: u16,
    /// Column in the organised sweep.
    pub column: u32,
    /// On a level surface (see `level_surfaces`).
    pub level: bool,
}

/// LOAM's four feature sets of one sweep, in the sensor frame (not yet
/// deskewed). `sharp` is a subset of `less_sharp`, `flat` of `less_flat`.
#[derive(Clone, Debug, Default)]
pub struct Features {
    /// The sharpest edge points (a subset of `less_sharp`).
    pub sharp: Vec<FeaturePoint>,
    /// Edge points: what the map's lines are built from.
    pub less_sharp: Vec<FeaturePoint>,
    /// The flattest planar points (a subset of `less_flat`).
    pub flat: Vec<FeaturePoint>,
    /// Planar points, voxel-downsampled: what the map's planes are built from.
    pub less_flat: Vec<FeaturePoint>,
}

const NEIGHBOURS: usize = 5;
/// Flat candidates sorted at a time: a sector takes 4 flat points of its
/// at most 300 (1800 columns / 6 sectors).
const FLAT_CHUNK: usize = 24;

/// LOAM's curvature-based features of one sweep.
pub fn extract(sweep: &Sweep, cfg: &FeatureConfig) -> Features {
    let mut out = Features::default();
    let level = level_surfaces(sweep, cfg.level_angle_deg.to_radians());
    for (ring, pts) in sweep.rings.iter().enumerate() {
        extract_ring(ring as u16, pts, &level[ring], cfg, &mut out);
    }
    out
}

/// Marks returns on level surfaces (ground, sidewalks, floors), as
/// LeGO-LOAM does: two vertically adjacent returns of one column whose
/// connecting vector is within `max_angle` of horizontal. Range noise makes
/// some of their curvatures pass the edge threshold, and such "edges" lie on
/// rings centred on the sensor that travel with it: matched, they pin the
/// estimate to standing still. Level points may still be planar features.
pub fn level_surfaces(sweep: &Sweep, max_angle: f64) -> Vec<Vec<bool>> {
    let columns = sweep.rings.iter().flat_map(|r| r.iter().map(|p| p.column as usize + 1)).max().unwrap_or(0);
    let mut level: Vec<Vec<bool>> = sweep.rings.iter().map(|r| vec![false; r.len()]).collect();
    let mut below: Vec<u32> = vec![u32::MAX; columns];
    let tan = max_angle.tan();
    // From the bottom ring up: `below` holds each column's index in the ring under.
    for ring in (0..sweep.rings.len()).rev() {
        let pts = &sweep.rings[ring];
        if ring + 1 < sweep.rings.len() {
            for (i, p) in pts.iter().enumerate() {
                let j = below[p.column as usize];
                if j != u32::MAX {
                    let q = &sweep.rings[ring + 1][j as usize];
                    let d = p.p - q.p;
                    if d.z.abs() <= tan * d.xy().norm() {
                        level[ring][i] = true;
                        level[ring + 1][j as usize] = true;
                    }
                }
            }
        }
        below.fill(u32::MAX);
        for (i, p) in pts.iter().enumerate() {
            below[p.column as usize] = i as u32;
        }
    }
    level
}

/// One ring's features, LOAM's way: per sector, the sharpest edges and the
/// flattest planes, then every other point of low curvature as less-flat,
/// one per voxel.
fn extract_ring(ring: u16, pts: &[SweepPoint], level: &[bool], cfg: &FeatureConfig, out: &mut Features) {
    let n = pts.len();
    if n < 2 * NEIGHBOURS + 1 + cfg.sectors {
        return;
    }
    let ring = Ring { ring, pts, level, curvature: curvatures(pts, cfg) };
    // `picked` points are neither edges nor planes.
    let mut picked = unreliable(pts);
    let mut is_sharp = vec![false; n];
    let mut order: Vec<usize> = Vec::new();
    let (first, last) = (NEIGHBOURS, n - NEIGHBOURS); // last exclusive
    for sector in 0..cfg.sectors {
        let sp = first + (last - first) * sector / cfg.sectors;
        let ep = first + (last - first) * (sector + 1) / cfg.sectors;
        ring.pick_edges(sp..ep, cfg, &mut order, &mut picked, &mut is_sharp, out);
        ring.pick_flats(sp..ep, cfg, &mut order, &mut picked, out);
        // Everything that is not an edge is less-flat, the first per voxel.
        let mut voxels = FirstPerVoxel::new(cfg.less_flat_voxel, ep - sp);
        for i in sp..ep {
            if !is_sharp[i] && ring.curvature[i] < cfg.flat_threshold && voxels.first(&pts[i].p) {
                out.less_flat.push(ring.feature(i, pts[i].p));
            }
        }
    }
}

/// One ring's points in column order, whether each lies level (ground),
/// and their curvatures.
struct Ring<'a> {
    ring: u16,
    pts: &'a [SweepPoint],
    level: &'a [bool],
    curvature: Vec<f64>,
}

impl Ring<'_> {
    /// Point `i` as a feature at `p` (its own position, or an edge's).
    fn feature(&self, i: usize, p: Vector3<f64>) -> FeaturePoint {
        let pt = &self.pts[i];
        FeaturePoint { p, time: pt.time, ring: self.ring, column: pt.column, level: self.level[i] }
    }

    /// Points `i` before `j` in curvature, ties by index.
    fn by_curvature(&self, i: &usize, j: &usize) -> std::cmp::Ordering {
        self.curvature[*i].total_cmp(&self.curvature[*j]).then(i.cmp(j))
    }

    /// The sector's edges, sharpest first: the sharpest few `sharp`, a few
    /// more `less_sharp`, each suppressing its neighbours.
    fn pick_edges(
        &self,
        sector: std::ops::Range<usize>,
        cfg: &FeatureConfig,
        order: &mut Vec<usize>,
        picked: &mut [bool],
        is_sharp: &mut [bool],
        out: &mut Features,
    ) {
        order.clear();
        order.extend(sector.filter(|&i| !self.level[i] && self.curvature[i] > cfg.edge_threshold));
        order.sort_unstable_by(|a, b| self.by_curvature(b, a));
        let mut sharp_count = 0;
        for &i in order.iter() {
            if picked[i] {
                continue;
            }
            sharp_count += 1;
            if sharp_count > cfg.less_sharp_per_sector {
                break;
            }
            let fp = self.feature(i, silhouette::edge_position(self.pts, i, cfg.silhouette_shift));
            if sharp_count <= cfg.sharp_per_sector {
                out.sharp.push(fp);
            }
            out.less_sharp.push(fp);
            is_sharp[i] = true;
            suppress(picked, self.pts, i);
        }
    }

    /// The sector's flattest few planes, each suppressing its neighbours;
    /// only the first few unpicked candidates are taken, so they are sorted
    /// a chunk at a time.
    fn pick_flats(
        &self,
        sector: std::ops::Range<usize>,
        cfg: &FeatureConfig,
        order: &mut Vec<usize>,
        picked: &mut [bool],
        out: &mut Features,
    ) {
        order.clear();
        order.extend(sector.filter(|&i| self.curvature[i] < cfg.flat_threshold));
        let by_curvature = |a: &usize, b: &usize| self.by_curvature(a, b);
        let (mut sorted, mut next, mut flat_count) = (0, 0, 0);
        while flat_count < cfg.flat_per_sector && next < order.len() {
            if next == sorted {
                let end = (sorted + FLAT_CHUNK).min(order.len());
                if end < order.len() {
                    order[sorted..].select_nth_unstable_by(end - sorted - 1, by_curvature);
                }
                order[sorted..end].sort_unstable_by(by_curvature);
                sorted = end;
            }
            let i = order[next];
            next += 1;
            if picked[i] {
                continue;
            }
            out.flat.push(self.feature(i, self.pts[i].p));
            flat_count += 1;
            suppress(picked, self.pts, i);
        }
    }
}

/// c_i = |sum of the 5 neighbours each side - 10 p_i|^2 per point; 0 at the ends.
fn curvatures(pts: &[SweepPoint], cfg: &FeatureConfig) -> Vec<f64> {
    let mut curvature = vec![0.0; pts.len()];
    let m = NEIGHBOURS;
    for (w, c) in pts.windows(2 * m + 1).zip(&mut curvature[m..]) {
        // As an array, so that the window's indices need no checks.
        let w: &[SweepPoint; 2 * NEIGHBOURS + 1] = w.try_into().expect("windows of 2m + 1");
        let mut s = (1..=m).fold(-2.0 * m as f64 * w[m].p, |s, k| s + w[m - k].p + w[m + k].p);
        // The sum vanishes on a straight, evenly sampled line. Where a
        // few returns are missing in the window, a straight line sums
        // to its step per column times the columns' offsets: that term
        // is removed, or a smooth face with dropouts reads as edges.
        // (A window of consecutive columns has no such term.)
        let column = |j: usize| w[j].column as f64;
        let span = column(2 * m) - column(0);
        if span > (2 * m) as f64 && span <= (2 * m + cfg.max_gap) as f64 {
            let offsets = (1..=m).fold(-2.0 * m as f64 * column(m), |s, k| s + column(m - k) + column(m + k));
            s -= (w[2 * m].p - w[0].p) * (offsets / span);
        }
        *c = s.norm_squared();
    }
    curvature
}

/// The points that make unreliable features: either side of an occlusion
/// boundary, the hidden side (LOAM's occluded points), and where the beam
/// runs nearly parallel to the surface.
fn unreliable(pts: &[SweepPoint]) -> Vec<bool> {
    let n = pts.len();
    let p = |i: usize| pts[i].p;
    let mut picked = vec![false; n];
    for i in NEIGHBOURS..n - NEIGHBOURS - 1 {
        let (a, b) = (p(i), p(i + 1));
        let gap2 = (b - a).norm_squared();
        // Occlusion boundary: the farther side is hidden behind the nearer.
        if gap2 > silhouette::OCCLUSION_GAP2 {
            if silhouette::hides(&b, &a) && b.norm() < a.norm() {
                picked[i - NEIGHBOURS..=i].fill(true);
            } else if silhouette::hides(&a, &b) {
                picked[i + 1..=i + 1 + NEIGHBOURS].fill(true);
            }
        }
        // Beam nearly parallel to the surface: both gaps large for the range.
        let prev2 = (a - p(i - 1)).norm_squared();
        if prev2 > 0.0002 * a.norm_squared() && gap2 > 0.0002 * a.norm_squared() {
            picked[i] = true;
        }
    }
    picked
}

/// Marks the picked point and its neighbours, up to 5 each side, stopping
/// where the ring jumps (squared gap > 0.05).
fn suppress(picked: &mut [bool], pts: &[SweepPoint], i: usize) {
    picked[i] = true;
    for k in 1..=NEIGHBOURS {
        if i + k >= pts.len() || (pts[i + k].p - pts[i + k - 1].p).norm_squared() > 0.05 {
            break;
        }
        picked[i + k] = true;
    }
    for k in 1..=NEIGHBOURS {
        if i < k || (pts[i - k].p - pts[i - k + 1].p).norm_squared() > 0.05 {
            break;
        }
        picked[i - k] = true;
    }
}

/// The first point of each voxel (side `voxel`, m), in order: LOAM's
/// downsampling of feature sets, here without averaging.
pub fn first_per_voxel(points: &[FeaturePoint], voxel: f64) -> Vec<FeaturePoint> {
    let mut voxels = FirstPerVoxel::new(voxel, points.len());
    points.iter().filter(|f| voxels.first(&f.p)).copied().collect()
}

/// Which points are the first of their voxel, as they come.
struct FirstPerVoxel {
    voxel: f64,
    seen: crate::voxel_map::KeySet,
    /// The last point's voxel: neighbours along a ring mostly share one,
    /// which is then already seen and checked without hashing.
    last: Option<crate::voxel_map::VoxelKey>,
}

impl FirstPerVoxel {
    /// For voxels of side `voxel` (m), with room for a quarter of `points`
    /// voxels (a guess at how many neighbours share one: only the set's
    /// first allocation depends on it, never which points are kept).
    fn new(voxel: f64, points: usize) -> Self {
        Self {
            voxel,
            seen: crate::voxel_map::KeySet::with_capacity_and_hasher(points / 4, Default::default()),
            last: None,
        }
    }

    /// Whether `p` is the first point of its voxel.
    fn first(&mut self, p: &Vector3<f64>) -> bool {
        let key = crate::voxel_map::voxel_key(p, self.voxel);
        self.last != Some(key) && {
            self.last = Some(key);
            self.seen.insert(key)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::SweepPoint;

    /// One ring looking at a wall y = 5 with a corner: the wall turns to x = 2.
    #[test]
    fn a_corner_is_an_edge_and_a_wall_is_flat() {
        let mut pts = Vec::new();
        for c in 0..400 {
            let az = 0.3 + 1.5 * c as f64 / 400.0; // from 17 to 103 degrees
            let (s, co) = az.sin_cos();
            // Wall y = 5 for x > 2, wall x = 2 for y > 5 ... a convex corner at (2, 5).
            let t_wall = 5.0 / s;
            let t_side = 2.0 / co.max(1e-9);
            let t = if co * t_wall > 2.0 { t_wall } else { t_side };
            pts.push(SweepPoint { p: Vector3::new(co * t, s * t, 0.0), time: c as f64 / 400.0, column: c });
        }
        let sweep = Sweep { rings: vec![pts] };
        let f = extract(&sweep, &FeatureConfig::default());
        assert!(!f.sharp.is_empty());
        // The sharpest points are at the corner.
        let best = f.sharp.iter().map(|e| (e.p - Vector3::new(2.0, 5.0, 0.0)).norm()).fold(f64::INFINITY, f64::min);
        assert!(best < 0.2, "nearest edge {best} m from the corner");
        assert!(f.flat.len() >= 6);
        for q in &f.flat {
            assert!((q.p.y - 5.0).abs() < 1e-9 || (q.p.x - 2.0).abs() < 1e-9);
        }
    }

    /// One ring along a straight wall y = 8 seen at grazing angles, with
    /// single returns missing here and there: LOAM's curvature reads each
    /// gap as an edge, the gap-corrected one as the face it is.
    #[test]
    fn dropouts_on_a_flat_wall_are_not_edges() {
        let pts: Vec<SweepPoint> = (0..1200u32)
            .filter(|c| c % 37 != 0 && c % 53 != 0)
            .map(|c| {
                let az = 0.15 + 1.2 * c as f64 / 1200.0; // 9 to 77 degrees
                let t = 8.0 / az.sin();
                SweepPoint { p: Vector3::new(az.cos() * t, 8.0, 0.5), time: c as f64 / 1200.0, column: c }
            })
            .collect();
        let sweep = Sweep { rings: vec![pts] };
        let edges = |max_gap| extract(&sweep, &FeatureConfig { max_gap, ..FeatureConfig::default() }).less_sharp.len();
        assert!(edges(0) > 5, "LOAM's curvature: {} edges, or the test could not fail", edges(0));
        assert_eq!(edges(FeatureConfig::default().max_gap), 0);
    }
}
