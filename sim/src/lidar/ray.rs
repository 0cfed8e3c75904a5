//! One ray through a column's candidates: the nearest solid surface met
//! (searched nearest first, only as far as it can matter), the canopies in
//! front of it with their Beer-Lambert draws, and the ground.

use glam::Vec3;

use crate::beam;
use crate::ground::Ground;
use crate::shapes::{Class, Prepared, RayHit, SeenFrom, Shape};
use util::KeyedRng;

/// A primitive a column may see, from the column's origin.
pub(super) struct Candidate {
    shape: Shape,
    seen: SeenFrom,
    class: Class,
    /// No ray from the column's origin meets it nearer than this (m): its
    /// horizontal distance from there.
    near: f32,
    /// `near`'s bound for every column of the sweep, by which the column's
    /// candidates are ordered.
    bound: f32,
    /// The primitive's index: among surfaces met at the same range (the
    /// shared faces of a façade's boxes), the lowest index is the one seen.
    index: u32,
}

impl Candidate {
    /// Primitive `index`, seen from `origin`; `bound` as `Candidate::bound`.
    #[inline]
    pub(super) fn new(prepared: &Prepared, class: Class, origin: Vec3, bound: f32, index: u32) -> Self {
        let seen = prepared.seen_from(origin);
        Candidate { shape: prepared.shape, seen, class, near: seen.horizontal_distance(), bound, index }
    }
}

/// What a column's rays may meet: its candidates and the ground, seen from
/// where it fires.
pub(super) struct Surroundings<'a> {
    pub(super) ground: &'a Ground,
    pub(super) cands: &'a [Candidate],
    pub(super) origin: Vec3,
    /// Farthest a ray is followed (m).
    pub(super) t_max: f32,
}

/// A canopy or hedge on a ray: (enter, exit, extinction, class, primitive
/// index: the order among equal entries).
type Porous = (f32, f32, f32, Class, u32);

/// Where the other half of a beam met the ground: its range along `dir`
/// (m) and the ground's normal there.
#[derive(Clone, Copy)]
pub(super) struct GroundHint {
    t: f32,
    normal: Vec3,
    dir: Vec3,
}

impl GroundHint {
    /// Where a ray along `dir` ended, when it ended on the ground.
    pub(super) fn of(hit: &Hit, dir: Vec3) -> Option<Self> {
        (hit.class == Class::Ground).then_some(GroundHint { t: hit.t, normal: hit.normal, dir })
    }

    /// Where a ray along `dir` meets the ground's tangent plane there (m).
    #[inline]
    fn estimate(&self, dir: Vec3) -> f32 {
        self.t * self.normal.dot(self.dir) / self.normal.dot(dir)
    }
}

/// Where one ray ended.
pub(super) struct Hit {
    pub(super) t: f32,
    pub(super) class: Class,
    /// The surface's unit normal there; for foliage the ray's own direction
    /// (its orientation is in its reflectivity).
    pub(super) normal: Vec3,
}

/// What one ray met among a column's candidates: the nearest solid
/// surface in front of its search's end and the canopies in front of that.
#[derive(Clone, Copy)]
pub(super) struct Crossings {
    /// Range (m) and class of the nearest solid surface (`Class::None`: none).
    solid: (f32, Class),
    /// Its shape and primitive index.
    shape: Option<(Shape, u32)>,
    /// The nearest eight canopies on the ray, the first `n_porous` in use.
    porous: [Porous; 8],
    n_porous: usize,
}

impl Crossings {
    pub(super) const EMPTY: Self =
        Crossings { solid: (0.0, Class::None), shape: None, porous: [(0.0, 0.0, 0.0, Class::None, 0); 8], n_porous: 0 };

    /// Casts the ray along `dir` at `cand` and keeps what it meets: a solid
    /// surface nearer than the nearest so far, or at the same range with a
    /// lower index; a canopy in front of it.
    #[inline]
    fn test(&mut self, cand: &Candidate, dir: Vec3) {
        let first = matches!(self.shape, Some((_, k)) if cand.index < k);
        let limit = if first { self.solid.0.next_up() } else { self.solid.0 };
        match cand.seen.cast(dir, limit) {
            Some(RayHit::Solid(t)) => (self.solid, self.shape) = ((t, cand.class), Some((cand.shape, cand.index))),
            Some(RayHit::Porous { enter, exit, density }) => {
                let canopy = (enter, exit, density, cand.class, cand.index);
                // Keep the nearest canopies: when full, the farthest gives way.
                if self.n_porous < self.porous.len() {
                    self.porous[self.n_porous] = canopy;
                    self.n_porous += 1;
                } else if let Some(far) =
                    self.porous.iter_mut().max_by(|a, b| a.0.total_cmp(&b.0)).filter(|f| f.0 > enter)
                {
                    *far = canopy;
                }
            }
            None => {}
        }
    }
}

/// Where one ray ends (`end_of_ray`), its candidates searched only as far
/// as they can change that: to where the ray has passed below the ground's
/// lowest node (the ground is met by then), or, where the other half's
/// ground crossing stands in for the ground (`hint`), to where that
/// estimate puts it, when it is nearer than that crossing plus
/// `beam::MERGE_SEPARATION` (`end_of_ray` takes it then, whatever solid
/// lies beyond).
/// `ring` lists the places of the candidates the ray's ring may meet,
/// nearest first.
#[inline(always)]
pub(super) fn ray_end(
    around: &Surroundings,
    ring: &[u32],
    dir: Vec3,
    hint: Option<GroundHint>,
    met: &mut Crossings,
    rng: &mut KeyedRng,
) -> Option<Hit> {
    let ground = around.ground;
    let below = ground.passed_below(around.origin, dir).unwrap_or(around.t_max);
    let search = match hint {
        None => below,
        Some(h) => {
            let reach = below.max(h.t + beam::MERGE_SEPARATION);
            if h.estimate(dir) < reach {
                reach
            } else {
                around.t_max
            }
        }
    };
    cross(around, ring, dir, search.min(around.t_max), met);
    end_of_ray(ground, met, around.origin, dir, hint, rng)
}

/// What a ray from the column's origin meets among the candidates at the
/// places `ring` lists, in front of `search` (m), into `out`
/// (reused from ray to ray, so that its canopies are not cleared each
/// time). Nearest first, to the first candidate beyond the nearest surface
/// met: a ray at horizontal distance h has come at least h along. Nothing
/// solid met: its range is `t_max`, as if searched to the end.
#[inline]
fn cross(around: &Surroundings, ring: &[u32], dir: Vec3, search: f32, out: &mut Crossings) {
    // Margin (m) for the rounding of a hit's range against a distance.
    const ROUNDING_M: f32 = 1e-3;
    (out.solid, out.shape, out.n_porous) = ((search, Class::None), None, 0);
    for &place in ring {
        let cand = &around.cands[place as usize];
        if cand.bound - ROUNDING_M >= out.solid.0 {
            break;
        }
        if cand.near - ROUNDING_M < out.solid.0 {
            out.test(cand, dir);
        }
    }
    if out.solid.1 == Class::None {
        out.solid.0 = around.t_max;
    }
}

/// Where one ray ends, given what it met among the candidates: the nearest
/// solid surface (the ground included), unless a canopy in front of it
/// stops the beam first. Canopies are tried nearest first, each with its
/// own draw. `ground_hint`: where the other half of the beam crossed the
/// ground.
#[inline(always)]
fn end_of_ray(
    ground: &Ground,
    met: &mut Crossings,
    o: Vec3,
    dir: Vec3,
    ground_hint: Option<GroundHint>,
    rng: &mut KeyedRng,
) -> Option<Hit> {
    let (mut best, mut best_shape) = (met.solid, met.shape.map(|(shape, _)| shape));
    // The ground last: only up to the nearest solid surface.
    let (on_ground, mut ground_normal) = match ground_hint {
        // Nothing in front of where the other half met the ground: the
        // footprint (centimetres) lies on one tangent plane there.
        Some(h) if best.0 > h.t + beam::MERGE_SEPARATION => (Some(h.estimate(dir)), Some(h.normal)),
        _ => (ground.cast(o, dir, best.0), None),
    };
    match on_ground.filter(|&t| t < best.0) {
        Some(t) => (best, best_shape) = ((t, Class::Ground), None),
        None => ground_normal = None,
    }
    let porous = &mut met.porous[..met.n_porous];
    porous.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.4.cmp(&b.4)));
    for &(enter, exit, density, class, _) in porous.iter() {
        if enter >= best.0 {
            break;
        }
        // Beer-Lambert: free path l with P(l < x) = 1 - exp(-density x).
        let l = -(1.0 - rng.uniform() as f32).ln() / density;
        if enter + l < exit.min(best.0) {
            return Some(Hit { t: enter + l, class, normal: -dir });
        }
    }
    let (t, class) = best;
    if class == Class::None {
        return None;
    }
    let p = o + dir * t;
    let normal = match (best_shape, ground_normal) {
        (Some(shape), _) => shape.normal_at(p),
        (None, Some(normal)) => normal,
        (None, None) => ground.normal_at(p.x, p.y),
    };
    Some(Hit { t, class, normal })
}
