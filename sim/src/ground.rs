//! The ground the car drives on and the lidar sees: the road's vertical
//! profile (its grades, `profile.rs`), the carriageway's crown and a small
//! seeded roughness, as a height field z = h(x, y) over a grid around the
//! road (the sidewalks and curbs stay boxes on top of it).
//!
//! Physical basis (docs/world.md):
//! - crown: the carriageway falls from its centreline to both gutters at
//!   `CROSS_SLOPE` (2%, the middle of the 1.5-2.5% that road design guides
//!   give for paved urban roads, e.g. AASHTO's Green Book), rounded over
//!   `CROWN_ROUNDING` at the top so the ground has no ridge; the gutters are
//!   at z = 0, where the curbs stand.
//! - roughness: a sum of sinusoids whose amplitudes follow the ISO 8608
//!   displacement PSD of a class B road, G(n) = 64e-6 m^3 (n / 0.1)^-2, over
//!   wavelengths 1-50 m (about 6 mm rms): millimetres over metres, a
//!   centimetre over tens of metres. Keyed by the scene seed, so every
//!   episode of a scene drives the same road.

use glam::Vec3;
use util::KeyedRng;

use crate::road::Road;

/// Cross-slope of the carriageway from its centreline to the gutters.
pub const CROSS_SLOPE: f64 = 0.02;
/// Width over which the crown's top is rounded (m).
pub const CROWN_ROUNDING: f64 = 1.0;
/// ISO 8608 class B: displacement PSD at the reference spatial frequency
/// 0.1 cycles/m (m^3), falling as n^-2.
pub const ROUGHNESS_PSD: f64 = 64e-6;
/// Spatial frequencies of the roughness (cycles/m): wavelengths 50 m to 1 m.
pub const ROUGHNESS_BAND: (f64, f64) = (0.02, 1.0);
/// Grid spacing of the height field (m): a quarter of the shortest wavelength.
pub const CELL: f64 = 0.25;
/// Most nodes of a height field (256 MB); a road whose surroundings need
/// more gets a coarser grid (its shortest waves then smoothed out).
const MAX_NODES: f64 = 64e6;
/// How far beyond the sidewalks the height field reaches (m); farther the
/// ground continues level from the grid's edge.
const MARGIN: f64 = 40.0;
/// Longest step of the search along a ray (m).
const MARCH: f32 = 2.0;
/// Sinusoids per octave of the roughness band.
const PER_OCTAVE: usize = 4;

/// The ground's height field.
#[derive(Clone, Debug)]
pub struct Ground {
    origin: [f64; 2],
    /// 1 / grid spacing (1/m): the spacing is `CELL` unless the road is very large.
    inv_cell: f32,
    nx: usize,
    /// The grid's extent in cells, for the f32 lookups of `cast`.
    max_uv: [f32; 2],
    /// Heights at the grid's nodes (m), row-major in y.
    heights: Vec<f32>,
    /// Lowest and highest node.
    range: (f32, f32),
}

/// One sinusoid of the roughness: amplitude (m), wave vector (rad/m), phase.
struct Wave {
    amplitude: f64,
    k: [f64; 2],
    phase: f64,
}

/// The roughness's sinusoids for `seed`: log-spaced frequencies over the
/// band, random directions and phases, amplitudes sqrt(2 G(n) dn).
fn waves(seed: u64) -> Vec<Wave> {
    let (lo, hi) = ROUGHNESS_BAND;
    let n_waves = ((hi / lo).log2() * PER_OCTAVE as f64).ceil() as usize;
    let step = (hi / lo).ln() / n_waves as f64;
    let mut rng = KeyedRng::new(&[seed, 0x6e0d]);
    (0..n_waves)
        .map(|i| {
            let (a, b) = (lo * (step * i as f64).exp(), lo * (step * (i + 1) as f64).exp());
            let n = (a * b).sqrt();
            let psd = ROUGHNESS_PSD * (n / 0.1).powi(-2);
            let dir = rng.range(0.0, std::f64::consts::TAU);
            let k = std::f64::consts::TAU * n;
            Wave {
                amplitude: (2.0 * psd * (b - a)).sqrt(),
                k: [k * dir.cos(), k * dir.sin()],
                phase: rng.range(0.0, std::f64::consts::TAU),
            }
        })
        .collect()
}

/// Height of the crown above the gutters at lateral offset `d` (m): zero
/// off the carriageway.
pub fn crown(d: f64, half_width: f64) -> f64 {
    let a = CROWN_ROUNDING.min(half_width);
    let d = d.abs();
    if d >= half_width {
        return 0.0;
    }
    // |d| with its kink at 0 rounded over a (a Huber function).
    let rounded = |x: f64| if x < a { x * x / (2.0 * a) } else { x - a / 2.0 };
    CROSS_SLOPE * (rounded(half_width) - rounded(d))
}

impl Ground {
    /// The ground of `road` for scene seed `seed`.
    pub fn new(road: &Road, seed: u64) -> Ground {
        Self::with(road, seed, true, true)
    }

    /// The same, with or without the crown and the roughness (the odometry
    /// study's experiments).
    pub fn with(road: &Road, seed: u64, crown: bool, roughness: bool) -> Ground {
        let reach = road.width / 2.0 + road.sidewalk_width + MARGIN;
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for (_, c) in road.sample(0.0, road.length(), 1.0) {
            lo = [lo[0].min(c.x - reach), lo[1].min(c.y - reach)];
            hi = [hi[0].max(c.x + reach), hi[1].max(c.y + reach)];
        }
        let cell = CELL.max(((hi[0] - lo[0]) * (hi[1] - lo[1]) / MAX_NODES).sqrt());
        // At least 2 x 2 nodes, one cell: a span that is not finite casts to 0.
        let nx = ((hi[0] - lo[0]) / cell).ceil().max(1.0) as usize + 1;
        let ny = ((hi[1] - lo[1]) / cell).ceil().max(1.0) as usize + 1;
        let waves = if roughness { waves(seed) } else { Vec::new() };
        // Each sinusoid is separable on the grid, cos(a_i + b_j) = cos a_i
        // cos b_j - sin a_i sin b_j: its phases along x and y are computed
        // once per column and row (per wave, in the waves' order), not once
        // per node.
        let phases = |n: usize, axis: usize| -> Vec<Vec<(f64, f64)>> {
            let at = |w: &Wave, i: usize| {
                let a = w.k[axis] * (lo[axis] + i as f64 * cell);
                // The wave's own phase goes with x.
                if axis == 0 { a + w.phase } else { a }.sin_cos()
            };
            (0..n).map(|i| waves.iter().map(|w| at(w, i)).collect()).collect()
        };
        let (columns, rows) = (phases(nx, 0), phases(ny, 1));
        let half = road.width / 2.0;
        let mut heights = Vec::with_capacity(nx * ny);
        for (j, row) in rows.iter().enumerate() {
            for (i, column) in columns.iter().enumerate() {
                let (x, y) = (lo[0] + i as f64 * cell, lo[1] + j as f64 * cell);
                let (s, d) = road.to_frenet(x, y);
                let rough: f64 = waves
                    .iter()
                    .zip(column.iter().zip(row))
                    .map(|(w, ((sa, ca), (sb, cb)))| w.amplitude * (ca * cb - sa * sb))
                    .sum();
                let camber = if crown { self::crown(d, half) } else { 0.0 };
                heights.push((road.height(s) + camber + rough) as f32);
            }
        }
        let range = heights.iter().fold((f32::INFINITY, f32::NEG_INFINITY), |(a, b), &h| (a.min(h), b.max(h)));
        let max_uv = [(nx - 1) as f32, (ny - 1) as f32];
        Ground {
            origin: lo,
            inv_cell: (1.0 / cell) as f32,
            nx,
            max_uv,
            heights,
            range: (range.0.min(0.0), range.1.max(0.0)),
        }
    }

    /// The flat plane z = 0 (for tests and studies of the ideal world).
    pub fn flat() -> Ground {
        Ground {
            origin: [0.0; 2],
            inv_cell: (1.0 / CELL) as f32,
            nx: 0,
            max_uv: [0.0; 2],
            heights: Vec::new(),
            range: (0.0, 0.0),
        }
    }

    /// Height of the ground at (x, y) (m): bilinear between the grid's nodes;
    /// beyond the grid, its edge's height.
    pub fn height(&self, x: f64, y: f64) -> f64 {
        self.height_at((x - self.origin[0]) as f32, (y - self.origin[1]) as f32) as f64
    }

    /// `height` at (x, y) relative to the grid's origin (m), in f32: the ray
    /// caster's inner loop.
    #[inline(always)]
    fn height_at(&self, x: f32, y: f32) -> f32 {
        if self.heights.is_empty() {
            return 0.0;
        }
        // Beyond the grid the ground continues level from its edge.
        // max then min, not clamp: a NaN coordinate is taken as the grid's
        // first row or column instead of giving a NaN height.
        let u = (x * self.inv_cell).max(0.0).min(self.max_uv[0] * (1.0 - f32::EPSILON));
        let v = (y * self.inv_cell).max(0.0).min(self.max_uv[1] * (1.0 - f32::EPSILON));
        let ([h00, h10, h01, h11], fu, fv) = self.cell(u, v);
        let bottom = h00 + (h10 - h00) * fu;
        let top = h01 + (h11 - h01) * fu;
        bottom + (top - bottom) * fv
    }

    /// The ground's upward unit normal at (x, y): the slope of the
    /// bilinear cell it lies in (up outside the grid).
    pub fn normal_at(&self, x: f32, y: f32) -> Vec3 {
        let (u, v) = ((x - self.origin[0] as f32) * self.inv_cell, (y - self.origin[1] as f32) * self.inv_cell);
        if !(u >= 0.0 && v >= 0.0 && u < self.max_uv[0] && v < self.max_uv[1]) {
            return Vec3::Z;
        }
        let ([h00, h10, h01, h11], fu, fv) = self.cell(u, v);
        let dx = ((h10 - h00) * (1.0 - fv) + (h11 - h01) * fv) * self.inv_cell;
        let dy = ((h01 - h00) * (1.0 - fu) + (h11 - h10) * fu) * self.inv_cell;
        Vec3::new(-dx, -dy, 1.0).normalize()
    }

    /// The bilinear cell at (u, v) (in cells from the grid's origin, inside
    /// the grid): its corners' heights (h00, h10, h01, h11) and the position
    /// within it.
    #[inline(always)]
    fn cell(&self, u: f32, v: f32) -> ([f32; 4], f32, f32) {
        // Through i32: f32 to usize is a long conversion on x86, and the
        // grid is far smaller than 2^31 cells a side.
        let (i, j) = (u as i32, v as i32);
        let k = j as usize * self.nx + i as usize;
        // One bounds check per row of the cell.
        let (near, far) = (&self.heights[k..k + 2], &self.heights[k + self.nx..k + self.nx + 2]);
        ([near[0], near[1], far[0], far[1]], u - i as f32, v - j as f32)
    }

    /// Height of the ray's point at `t` above the ground (m), the ray
    /// relative to the grid's origin.
    #[inline(always)]
    fn above(&self, o: Vec3, dir: Vec3, t: f32) -> f32 {
        let p = o + dir * t;
        p.z - self.height_at(p.x, p.y)
    }

    /// Where the ray `o + t dir` (`dir` unit) has passed below the ground's
    /// lowest node (m along it): it meets the ground no farther. `None` for
    /// rays at or above level.
    #[inline]
    pub fn passed_below(&self, o: Vec3, dir: Vec3) -> Option<f32> {
        (dir.z < 0.0).then(|| (self.range.0 - o.z) / dir.z)
    }

    /// The first intersection of the ray `o + t dir` (`dir` unit) with the
    /// ground for t in (0, t_max). The crossing lies where the ray passes
    /// between the heights of the highest and the lowest node; that span is
    /// searched in steps of at most `MARCH` (so a grazing ray finds the
    /// first crossing), and the step that crosses is refined by regula
    /// falsi to a tenth of a millimetre. The ground rises nowhere as steeply
    /// as a level ray, so rays at or above level never meet it.
    pub fn cast(&self, o: Vec3, dir: Vec3, t_max: f32) -> Option<f32> {
        let below = self.passed_below(o, dir)?;
        let t_top = ((self.range.1 - o.z) / dir.z).max(0.0);
        let t_end = below.min(t_max);
        if t_top >= t_end {
            // A flat ground's span is one height, crossed where the ray reaches it.
            return (self.range.0 == self.range.1 && t_top == t_end && t_top > 0.0).then_some(t_top);
        }
        // The ray relative to the grid's origin, so f32 keeps sub-mm precision.
        let o = o - Vec3::new(self.origin[0] as f32, self.origin[1] as f32, 0.0);
        let steps = ((t_end - t_top) / MARCH).ceil().max(1.0);
        let step = (t_end - t_top) / steps;
        let (mut a, mut fa) = (t_top, self.above(o, dir, t_top));
        if fa <= 0.0 {
            return (t_top > 0.0).then_some(t_top);
        }
        for k in 1..=steps as usize {
            let b = if k == steps as usize { t_end } else { t_top + step * k as f32 };
            let fb = self.above(o, dir, b);
            if fb <= 0.0 {
                return Some(self.refine(o, dir, (a, fa), (b, fb)));
            }
            (a, fa) = (b, fb);
        }
        None
    }

    /// The crossing in a bracket with `above` > 0 at a and <= 0 at b, by
    /// regula falsi (Illinois).
    #[inline(always)]
    fn refine(&self, o: Vec3, dir: Vec3, (mut a, mut fa): (f32, f32), (mut b, mut fb): (f32, f32)) -> f32 {
        let mut side = 0;
        for _ in 0..30 {
            let t = a - fa * (b - a) / (fb - fa);
            let ft = self.above(o, dir, t);
            if ft.abs() < 1e-4 || (b - a).abs() < 1e-4 {
                return t;
            }
            if ft > 0.0 {
                (a, fa) = (t, ft);
                if side == 1 {
                    fb /= 2.0;
                }
                side = 1;
            } else {
                (b, fb) = (t, ft);
                if side == -1 {
                    fa /= 2.0;
                }
                side = -1;
            }
        }
        0.5 * (a + b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::road::Piece;

    fn straight_road(width: f64) -> Road {
        Road::new(vec![Piece::Straight { length: 60.0 }], width, 2, 0.15, 3.0)
    }

    /// A 7 m road of straight pieces, (length m, grade) each.
    fn graded_road(pieces: &[(f64, f64)]) -> Road {
        let straights = pieces.iter().map(|&(length, _)| Piece::Straight { length }).collect();
        Road::new(straights, 7.0, 2, 0.15, 3.0).with_grades(&pieces.iter().map(|&(_, g)| g).collect::<Vec<_>>())
    }

    #[test]
    fn the_crown_falls_at_the_cross_slope_to_gutters_at_zero() {
        let half = 3.5;
        assert_eq!(crown(half, half), 0.0);
        assert_eq!(crown(-half - 1.0, half), 0.0);
        // Beyond the rounding the slope is the cross-slope, on both sides.
        let slope = (crown(2.0, half) - crown(3.0, half)) / 1.0;
        assert!((slope - CROSS_SLOPE).abs() < 1e-12, "{slope}");
        assert_eq!(crown(2.0, half), crown(-2.0, half));
        // The top: 2% of (3.5 - 0.5) m.
        assert!((crown(0.0, half) - 0.06).abs() < 1e-12);
    }

    #[test]
    fn a_ray_hits_the_crowned_road_where_the_analytic_surface_is() {
        let road = straight_road(7.0);
        let ground = Ground::new(&road, 3);
        // A ray from 1.75 m above the lane centre, down and sideways across the road.
        let o = Vec3::new(20.0, -1.75, 1.75 + ground.height(20.0, -1.75) as f32);
        for dir in [Vec3::new(0.3, 0.4, -0.5), Vec3::new(0.9, -0.2, -0.12), Vec3::new(-0.1, 0.98, -0.17)] {
            let dir = dir.normalize();
            let t = ground.cast(o, dir, 120.0).expect("a downward ray hits the ground");
            let p = o + dir * t;
            let (s, d) = road.to_frenet(p.x as f64, p.y as f64);
            assert!(s > 0.0 && s < 60.0);
            // On the analytic surface: crown plus the roughness, within the
            // bilinear grid's error (mm).
            let h = ground.height(p.x as f64, p.y as f64);
            assert!((p.z as f64 - h).abs() < 2e-4, "z {} vs height {h}", p.z);
            let rough = h - crown(d, 3.5);
            assert!(rough.abs() < 0.03, "roughness {rough} m at d {d}");
        }
        // Upward and level rays from above the ground never hit it.
        assert_eq!(ground.cast(o, Vec3::new(1.0, 0.0, 0.2).normalize(), 120.0), None);
        assert_eq!(ground.cast(o, Vec3::X, 120.0), None);
    }

    #[test]
    fn a_ray_hits_a_graded_road_on_its_profile() {
        // 40 m level, then 60 m rising 5%.
        let road = graded_road(&[(40.0, 0.0), (60.0, 0.05)]);
        let ground = Ground::new(&road, 3);
        // From the lane centre at s = 20, a beam at -5 deg straight ahead
        // meets the ground at about s = 40 on the level, and beyond it on the
        // rise (which comes up to meet it).
        let o = Vec3::new(20.0, -1.75, 1.75);
        let dir = Vec3::new(5f32.to_radians().cos(), 0.0, -5f32.to_radians().sin());
        let t = ground.cast(o, dir, 120.0).expect("a downward ray hits the ground");
        let p = o + dir * t;
        let (s, d) = road.to_frenet(p.x as f64, p.y as f64);
        let rough = p.z as f64 - road.height(s) - crown(d, 3.5);
        assert!(rough.abs() < 0.03, "{rough} m off the graded surface at s {s}");
        assert!(s > 30.0 && s < 40.0, "{s}");
        // Up the rise the ground is the grade's height, within the roughness.
        let up = ground.height(90.0, 3.0);
        assert!((up - road.height(90.0)).abs() < 0.03 && road.height(90.0) > 2.0, "{up}");
    }

    #[test]
    fn steep_and_grazing_rays_find_the_first_crossing() {
        // A crowned, rough road rising 8% after 40 m: rays from a sensor
        // over the lane, in every direction, at slopes down to half a
        // degree below level (the grazing ones searched over many steps);
        // then a crest (12% up over 15 m and down again) that low rays
        // along the road clip, entering and leaving it before they meet the
        // ground beyond: a search in long steps would miss the clip.
        let rise = graded_road(&[(40.0, 0.0), (60.0, 0.08)]);
        let crest = graded_road(&[(20.0, 0.0), (15.0, 0.12), (15.0, -0.12), (50.0, 0.0)]);
        let mut rng = KeyedRng::new(&[9]);
        for (road, spread) in [(rise, 3.2), (crest, 0.2)] {
            let ground = Ground::new(&road, 4);
            for _ in 0..400 {
                let (x, y) = (rng.range(5.0, 60.0), rng.range(-3.0, 3.0));
                let o = Vec3::new(x as f32, y as f32, (ground.height(x, y) + 1.8) as f32);
                let (az, down) = (rng.range(-spread, spread), rng.range(0.5f64.to_radians(), 0.4));
                let dir = Vec3::new((az.cos() * down.cos()) as f32, (az.sin() * down.cos()) as f32, -down.sin() as f32);
                // The first crossing by brute force: 1 cm steps, then bisection.
                let above = |t: f64| {
                    let p = o.as_dvec3() + dir.as_dvec3() * t;
                    p.z - ground.height(p.x, p.y)
                };
                let first = (1..20_000).map(|k| k as f64 * 0.01).find(|&t| above(t) <= 0.0);
                let hit = ground.cast(o, dir, 200.0);
                let (Some(b), Some(t)) = (first, hit) else {
                    assert_eq!(first.is_some(), hit.is_some(), "from {o} along {dir}: {first:?} vs {hit:?}");
                    continue;
                };
                let (mut a, mut b) = (b - 0.01, b);
                while b - a > 1e-6 {
                    let m = 0.5 * (a + b);
                    if above(m) > 0.0 {
                        a = m
                    } else {
                        b = m
                    }
                }
                // On the surface (f32 coordinates at 100 m: tenths of a mm), at
                // the first crossing (the range's error is the height's over the
                // ray's slope).
                assert!(above(t as f64).abs() < 3e-4, "from {o} along {dir}: {} m up", above(t as f64));
                assert!((t as f64 - b).abs() < 3e-4 / -dir.z as f64, "from {o} along {dir}: {t} vs {b}");
                // A solid surface in front of the crossing hides it.
                assert_eq!(ground.cast(o, dir, t * 0.9), None);
            }
        }
    }

    #[test]
    fn roughness_is_millimetres_keyed_by_the_seed() {
        let road = straight_road(7.0);
        let (a, b) = (Ground::new(&road, 1), Ground::new(&road, 2));
        let at = |g: &Ground, x: f64| g.height(x, 12.0); // on the verge: no crown
        let xs: Vec<f64> = (0..400).map(|i| i as f64 * 0.15).collect();
        let ha: Vec<f64> = xs.iter().map(|&x| at(&a, x)).collect();
        let rms = (ha.iter().map(|h| h * h).sum::<f64>() / ha.len() as f64).sqrt();
        assert!(rms > 0.001 && rms < 0.02, "rms {rms} m");
        assert_eq!(Ground::new(&road, 1).height(10.3, 2.1), a.height(10.3, 2.1));
        assert!(xs.iter().any(|&x| (at(&a, x) - at(&b, x)).abs() > 1e-3));
        // Far beyond the grid the ground continues level from its edge.
        assert_eq!(a.height(5000.0, 12.0), a.height(6000.0, 12.0));
    }
}
