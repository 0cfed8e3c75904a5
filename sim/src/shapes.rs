//! The primitives the world is made of, each with a semantic class, and
//! their exact ray intersections. Every object in a scene is built from
//! upright boxes (yawed about z), cylinders (upright or leaning) and porous spheres
//! (canopies) standing on the ground.

use glam::Vec3;
use serde::Serialize;

/// Semantic class of a lidar return; `None` marks no return.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize)]
#[repr(u8)]
pub enum Class {
    /// No return.
    #[default]
    None = 0,
    /// The carriageway.
    Ground = 1,
    /// Curbs and sidewalks.
    Sidewalk = 2,
    /// Street-light and sign poles.
    Pole = 3,
    /// Tree trunks.
    Trunk = 4,
    /// Porous tree crowns.
    Canopy = 5,
    /// Walls, their pillars and recesses.
    Wall = 6,
    /// Buildings.
    Building = 7,
    /// Bus-stop platforms.
    Platform = 8,
    /// Sign boards.
    Sign = 9,
    /// Traffic vehicles.
    Vehicle = 10,
    /// Porous hedges and bushes.
    Hedge = 11,
    /// Cars parked beyond the curb: structure, not traffic.
    ParkedCar = 12,
    /// Fences and railings.
    Fence = 13,
    /// Litter bins and bollards.
    Furniture = 14,
}

impl Class {
    /// Every class, in the order of their numbers.
    pub const ALL: [Class; 15] = [
        Class::None,
        Class::Ground,
        Class::Sidewalk,
        Class::Pole,
        Class::Trunk,
        Class::Canopy,
        Class::Wall,
        Class::Building,
        Class::Platform,
        Class::Sign,
        Class::Vehicle,
        Class::Hedge,
        Class::ParkedCar,
        Class::Fence,
        Class::Furniture,
    ];
    /// The class's lower-case name, as in outputs and rerun.
    pub fn name(self) -> &'static str {
        match self {
            Class::None => "none",
            Class::Ground => "ground",
            Class::Sidewalk => "sidewalk",
            Class::Pole => "pole",
            Class::Trunk => "trunk",
            Class::Canopy => "canopy",
            Class::Wall => "wall",
            Class::Building => "building",
            Class::Platform => "platform",
            Class::Sign => "sign",
            Class::Vehicle => "vehicle",
            Class::Hedge => "hedge",
            Class::ParkedCar => "parked_car",
            Class::Fence => "fence",
            Class::Furniture => "furniture",
        }
    }
}

/// The geometry of a primitive, in world coordinates (m, rad).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// Upright box: centre, half extents in its own frame, yaw about z (rad).
    Cuboid {
        /// Centre (m).
        center: Vec3,
        /// Half extents along its own axes (m).
        half: Vec3,
        /// Rotation about z (rad).
        yaw: f32,
    },
    /// Cylinder standing on `base` (its bottom centre), upright or leaning:
    /// its horizontal cross-sections are circles whose centres move by
    /// `lean` per metre of height (a sheared cylinder; within 0.4% of a
    /// tilted one up to 5 degrees).
    Cylinder {
        /// Centre of the bottom face (m).
        base: Vec3,
        /// Radius (m).
        radius: f32,
        /// Height (m).
        height: f32,
        /// Horizontal offset of the axis per metre of height (x, y); zero
        /// when upright.
        lean: [f32; 2],
    },
    /// Porous sphere: a ray inside it returns after a Beer-Lambert distributed
    /// depth, P(hit within l) = 1 - exp(-density l), or passes through.
    Canopy {
        /// Centre (m).
        center: Vec3,
        /// Radius (m).
        radius: f32,
        /// Beer-Lambert extinction coefficient (1/m).
        density: f32,
    },
    /// A porous upright box (a hedge): Beer-Lambert like a canopy.
    Foliage {
        /// Centre (m).
        center: Vec3,
        /// Half extents along its own axes (m).
        half: Vec3,
        /// Rotation about z (rad).
        yaw: f32,
        /// Beer-Lambert extinction coefficient (1/m).
        density: f32,
    },
}

/// One piece of static geometry and what it is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Primitive {
    /// Its geometry.
    pub shape: Shape,
    /// Its semantic class.
    pub class: Class,
}

/// What a ray meets in one primitive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RayHit {
    /// A solid surface at this distance.
    Solid(f32),
    /// A porous volume between these distances.
    Porous {
        /// Distance along the ray where it enters the foliage (m).
        enter: f32,
        /// Distance along the ray where it leaves (m).
        exit: f32,
        /// Extinction coefficient (1/m).
        density: f32,
    },
}

impl Shape {
    /// Bounding circle in the xy plane (centre, radius) and z range.
    pub fn bounds(&self) -> ([f32; 2], f32, [f32; 2]) {
        match *self {
            Shape::Cuboid { center, half, .. } | Shape::Foliage { center, half, .. } => {
                ([center.x, center.y], half.x.hypot(half.y), [center.z - half.z, center.z + half.z])
            }
            Shape::Cylinder { base, radius, height, lean } => {
                let (dx, dy) = (lean[0] * height / 2.0, lean[1] * height / 2.0);
                ([base.x + dx, base.y + dy], radius + dx.hypot(dy), [base.z, base.z + height])
            }
            Shape::Canopy { center, radius, .. } => {
                ([center.x, center.y], radius, [center.z - radius, center.z + radius])
            }
        }
    }

    /// The first intersection of the ray `o + t dir` (`dir` unit) with t in
    /// (0, t_max), if any.
    #[inline]
    pub fn cast(&self, o: Vec3, dir: Vec3, t_max: f32) -> Option<RayHit> {
        self.seen_from(o).cast(dir, t_max)
    }

    /// The shape seen from `o`: what its ray test needs that does not depend
    /// on the ray's direction, computed once for every ray from there.
    #[inline]
    pub fn seen_from(&self, o: Vec3) -> SeenFrom {
        self.seen_turned(o, self.yaw().sin_cos())
    }

    /// A box's footprint corners (x, y), in order around it, given the sine
    /// and cosine of its yaw; `None` for round shapes, whose bounding circle
    /// is their footprint.
    fn footprint_turned(&self, (s, c): (f32, f32)) -> Option<[[f32; 2]; 4]> {
        match *self {
            Shape::Cuboid { center, half, .. } | Shape::Foliage { center, half, .. } => {
                let corner = |u: f32, v: f32| {
                    let (x, y) = (u * half.x, v * half.y);
                    [center.x + c * x - s * y, center.y + s * x + c * y]
                };
                Some([corner(1.0, 1.0), corner(-1.0, 1.0), corner(-1.0, -1.0), corner(1.0, -1.0)])
            }
            Shape::Cylinder { .. } | Shape::Canopy { .. } => None,
        }
    }

    /// Its yaw (rad; 0 for shapes without one).
    fn yaw(&self) -> f32 {
        match *self {
            Shape::Cuboid { yaw, .. } | Shape::Foliage { yaw, .. } => yaw,
            Shape::Cylinder { .. } | Shape::Canopy { .. } => 0.0,
        }
    }

    /// `seen_from`, given the sine and cosine of the shape's yaw.
    #[inline]
    fn seen_turned(&self, o: Vec3, sin_cos: (f32, f32)) -> SeenFrom {
        match *self {
            Shape::Cuboid { center, half, .. } => SeenFrom::boxed(center, half, sin_cos, o, None),
            Shape::Foliage { center, half, density, .. } => SeenFrom::boxed(center, half, sin_cos, o, Some(density)),
            Shape::Cylinder { base, radius, height, lean } => {
                // The origin relative to the axis where the axis is at the origin's height.
                let (px, py) = (o.x - base.x - lean[0] * (o.z - base.z), o.y - base.y - lean[1] * (o.z - base.z));
                SeenFrom::Cylinder {
                    px,
                    py,
                    lean,
                    cc: px * px + py * py - radius * radius,
                    radius_sq: radius * radius,
                    below: base.z - o.z,
                    above: base.z + height - o.z,
                }
            }
            Shape::Canopy { center, radius, density } => {
                let p = o - center;
                SeenFrom::Sphere { p, cc: p.length_squared() - radius * radius, density }
            }
        }
    }

    /// The shape moved up by `dz` (m).
    pub fn raised(self, dz: f32) -> Shape {
        let up = Vec3::new(0.0, 0.0, dz);
        match self {
            Shape::Cuboid { center, half, yaw } => Shape::Cuboid { center: center + up, half, yaw },
            Shape::Foliage { center, half, yaw, density } => Shape::Foliage { center: center + up, half, yaw, density },
            Shape::Cylinder { base, radius, height, lean } => Shape::Cylinder { base: base + up, radius, height, lean },
            Shape::Canopy { center, radius, density } => Shape::Canopy { center: center + up, radius, density },
        }
    }

    /// The outward unit normal of a solid shape's surface at `p`, a point on
    /// it (for the beam's angle of incidence). Porous shapes scatter from
    /// leaves of every orientation and have none: `Vec3::ZERO`.
    pub fn normal_at(&self, p: Vec3) -> Vec3 {
        match *self {
            Shape::Cuboid { center, half, yaw } => {
                let (s, c) = yaw.sin_cos();
                let q = p - center;
                let local = Vec3::new(c * q.x + s * q.y, -s * q.x + c * q.y, q.z);
                // The face the point is on is the one it is relatively nearest.
                let rel = (local / half).abs();
                let n = if rel.x >= rel.y && rel.x >= rel.z {
                    Vec3::new(local.x.signum(), 0.0, 0.0)
                } else if rel.y >= rel.z {
                    Vec3::new(0.0, local.y.signum(), 0.0)
                } else {
                    return Vec3::new(0.0, 0.0, local.z.signum());
                };
                Vec3::new(c * n.x - s * n.y, s * n.x + c * n.y, 0.0)
            }
            Shape::Cylinder { base, radius, height, lean } => {
                let (dx, dy) = (p.x - base.x - lean[0] * (p.z - base.z), p.y - base.y - lean[1] * (p.z - base.z));
                if p.z >= base.z + height - 1e-4 && dx * dx + dy * dy < radius * radius * 0.999 {
                    Vec3::Z
                } else {
                    Vec3::new(dx, dy, 0.0).normalize_or_zero()
                }
            }
            Shape::Canopy { .. } | Shape::Foliage { .. } => Vec3::ZERO,
        }
    }
}

/// A shape with what its view from any origin needs that does not depend
/// on the origin, computed once for the many origins of a sweep's columns:
/// its bounds and its yaw's sine and cosine.
#[derive(Clone, Copy, Debug)]
pub struct Prepared {
    /// The shape.
    pub shape: Shape,
    /// `Shape::bounds`.
    pub bounds: ([f32; 2], f32, [f32; 2]),
    /// A box's footprint corners (x, y), in order around it; `None` for
    /// round shapes.
    pub footprint: Option<[[f32; 2]; 4]>,
    sin_cos: (f32, f32),
}

impl Prepared {
    /// `shape`, prepared.
    pub fn new(shape: Shape) -> Self {
        let sin_cos = shape.yaw().sin_cos();
        Prepared { shape, bounds: shape.bounds(), footprint: shape.footprint_turned(sin_cos), sin_cos }
    }

    /// `Shape::seen_from`, the same to the bit.
    #[inline]
    pub fn seen_from(&self, o: Vec3) -> SeenFrom {
        self.shape.seen_turned(o, self.sin_cos)
    }
}

/// A cylinder's axis as a rigid pose, for colliders and the viewer: its
/// midpoint, and the rotation that turns +z onto the axis (a leaning
/// cylinder drawn tilted; its shear is within 0.4% of a tilt up to 5 deg).
pub fn cylinder_axis(base: Vec3, height: f32, lean: [f32; 2]) -> (Vec3, glam::Quat) {
    let mid = base + Vec3::new(lean[0], lean[1], 1.0) * (height / 2.0);
    (mid, glam::Quat::from_rotation_arc(Vec3::Z, Vec3::new(lean[0], lean[1], 1.0).normalize()))
}

/// A shape relative to one ray origin (`Shape::seen_from`).
#[derive(Clone, Copy, Debug)]
pub enum SeenFrom {
    /// An upright box, solid or porous (`density`).
    Box {
        /// The origin in the box's frame, relative to its centre.
        o: Vec3,
        /// Half extents (m).
        half: Vec3,
        /// sin and cos of the box's yaw.
        sin_cos: (f32, f32),
        /// Extinction coefficient of a porous box (1/m).
        density: Option<f32>,
    },
    /// A cylinder, upright or leaning.
    Cylinder {
        /// The origin relative to the axis at the origin's height, x and y (m).
        px: f32,
        /// See `px`.
        py: f32,
        /// The axis' horizontal offset per metre of height.
        lean: [f32; 2],
        /// px^2 + py^2 - radius^2: positive outside.
        cc: f32,
        /// radius^2 (m^2).
        radius_sq: f32,
        /// Heights of the bottom and top faces above the origin (m).
        below: f32,
        /// See `below`.
        above: f32,
    },
    /// A porous sphere.
    Sphere {
        /// The origin relative to the centre.
        p: Vec3,
        /// |p|^2 - radius^2.
        cc: f32,
        /// Extinction coefficient (1/m).
        density: f32,
    },
}

impl SeenFrom {
    fn boxed(center: Vec3, half: Vec3, (s, c): (f32, f32), o: Vec3, density: Option<f32>) -> SeenFrom {
        let p = o - center;
        // Into the box frame: rotate by -yaw.
        SeenFrom::Box { o: Vec3::new(c * p.x + s * p.y, -s * p.x + c * p.y, p.z), half, sin_cos: (s, c), density }
    }

    /// A lower bound on the horizontal distance from the origin to the
    /// shape (m; 0 from within its footprint): a ray, whose horizontal
    /// travel is at most its range, meets it no nearer.
    #[inline]
    pub fn horizontal_distance(&self) -> f32 {
        match *self {
            SeenFrom::Box { o, half, .. } => {
                let (dx, dy) = ((o.x.abs() - half.x).max(0.0), (o.y.abs() - half.y).max(0.0));
                (dx * dx + dy * dy).sqrt()
            }
            SeenFrom::Cylinder { px, py, lean, radius_sq, below, above, .. } => {
                // A leaning axis moves away from where it is at the origin's height.
                let drift = lean[0].hypot(lean[1]) * below.abs().max(above.abs());
                ((px * px + py * py).sqrt() - radius_sq.sqrt() - drift).max(0.0)
            }
            SeenFrom::Sphere { p, cc, .. } => {
                let radius = (p.length_squared() - cc).max(0.0).sqrt();
                ((p.x * p.x + p.y * p.y).sqrt() - radius).max(0.0)
            }
        }
    }

    /// The first intersection of the ray along `dir` (unit) from the origin
    /// with t in (0, t_max), if any.
    #[inline]
    pub fn cast(&self, dir: Vec3, t_max: f32) -> Option<RayHit> {
        match *self {
            SeenFrom::Box { o, half, sin_cos: (s, c), density } => {
                // Slab test in the box frame; the ray misses when enter > exit.
                let ld = Vec3::new(c * dir.x + s * dir.y, -s * dir.x + c * dir.y, dir.z);
                let inv = ld.recip();
                let (t1, t2) = ((-half - o) * inv, (half - o) * inv);
                let (t_enter, t_exit) = (t1.min(t2).max_element(), t1.max(t2).min_element());
                match density {
                    None => (t_enter <= t_exit && t_enter > 0.0 && t_enter < t_max).then_some(RayHit::Solid(t_enter)),
                    Some(density) => {
                        let enter = t_enter.max(0.0);
                        (t_enter <= t_exit && t_exit > 0.0 && enter < t_max).then_some(RayHit::Porous {
                            enter,
                            exit: t_exit,
                            density,
                        })
                    }
                }
            }
            SeenFrom::Cylinder { px, py, lean, cc, radius_sq, below, above } => {
                // Relative to the axis, the ray moves horizontally by (dx, dy) per unit t.
                let (dx, dy) = (dir.x - lean[0] * dir.z, dir.y - lean[1] * dir.z);
                let mut best = f32::INFINITY;
                let a = dx * dx + dy * dy;
                if a > 1e-12 {
                    let b = px * dx + py * dy;
                    let disc = b * b - a * cc;
                    if disc >= 0.0 && cc > 0.0 {
                        let t = (-b - disc.sqrt()) / a;
                        let z = t * dir.z;
                        if t > 0.0 && z >= below && z <= above {
                            best = t;
                        }
                    }
                }
                // Top cap, for rays coming down on it.
                if dir.z < 0.0 && above < 0.0 {
                    let t = above / dir.z;
                    let (x, y) = (px + t * dx, py + t * dy);
                    if x * x + y * y <= radius_sq {
                        best = best.min(t);
                    }
                }
                (best < t_max).then_some(RayHit::Solid(best))
            }
            SeenFrom::Sphere { p, cc, density } => {
                let b = p.dot(dir);
                let disc = b * b - cc;
                if disc <= 0.0 {
                    return None;
                }
                let sq = disc.sqrt();
                let enter = (-b - sq).max(0.0);
                let exit = -b + sq;
                (exit > 0.0 && enter < t_max).then_some(RayHit::Porous { enter, exit, density })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn yawed_box_is_hit_on_its_face() {
        let b = Shape::Cuboid {
            center: Vec3::new(10.0, 0.0, 1.0),
            half: Vec3::new(1.0, 2.0, 1.0),
            yaw: std::f32::consts::FRAC_PI_2,
        };
        // Yawed 90 degrees: its 2 m half extent now lies along x.
        let hit = b.cast(Vec3::new(0.0, 0.0, 1.0), Vec3::X, 100.0);
        assert_eq!(hit, Some(RayHit::Solid(8.0)));
        assert_eq!(b.cast(Vec3::new(0.0, 1.5, 1.0), Vec3::X, 100.0), None);
        assert_eq!(b.cast(Vec3::new(0.0, 0.0, 1.0), -Vec3::X, 100.0), None);
    }

    #[test]
    fn cylinder_side_and_cap() {
        let c = Shape::Cylinder { base: Vec3::new(5.0, 0.0, 0.0), radius: 0.5, height: 2.0, lean: [0.0; 2] };
        match c.cast(Vec3::new(0.0, 0.0, 1.0), Vec3::X, 100.0) {
            Some(RayHit::Solid(t)) => assert!((t - 4.5).abs() < 1e-5),
            h => panic!("{h:?}"),
        }
        assert_eq!(c.cast(Vec3::new(0.0, 0.0, 2.5), Vec3::X, 100.0), None);
        match c.cast(Vec3::new(5.0, 0.0, 4.0), -Vec3::Z, 100.0) {
            Some(RayHit::Solid(t)) => assert!((t - 2.0).abs() < 1e-5),
            h => panic!("{h:?}"),
        }
    }

    #[test]
    fn a_leaning_cylinder_is_hit_where_its_axis_has_moved() {
        // Leaning 0.1 m per m toward +x: its axis is at x = 5.2 at z = 2.
        let c = Shape::Cylinder { base: Vec3::new(5.0, 0.0, 0.0), radius: 0.5, height: 4.0, lean: [0.1, 0.0] };
        for (z, face) in [(0.5f32, 4.55f32), (2.0, 4.7), (3.5, 4.85)] {
            match c.cast(Vec3::new(0.0, 0.0, z), Vec3::X, 100.0) {
                Some(RayHit::Solid(t)) => assert!((t - face).abs() < 1e-4, "z {z}: {t} vs {face}"),
                h => panic!("{h:?}"),
            }
            let n = c.normal_at(Vec3::new(face, 0.0, z));
            assert!((n - Vec3::new(-1.0, 0.0, 0.0)).length() < 1e-4, "{n}");
        }
        // The top cap, seen from above its moved centre.
        match c.cast(Vec3::new(5.4, 0.0, 6.0), -Vec3::Z, 100.0) {
            Some(RayHit::Solid(t)) => assert!((t - 2.0).abs() < 1e-5),
            h => panic!("{h:?}"),
        }
        // The bounding circle holds the top.
        let ([cx, _], r, _) = c.bounds();
        assert!(cx + r >= 5.9 - 1e-5 && cx - r <= 4.5 + 1e-5, "{cx} {r}");
    }

    #[test]
    fn canopy_chord() {
        let s = Shape::Canopy { center: Vec3::new(10.0, 0.0, 0.0), radius: 2.0, density: 1.0 };
        match s.cast(Vec3::ZERO, Vec3::X, 100.0) {
            Some(RayHit::Porous { enter, exit, .. }) => {
                assert!((enter - 8.0).abs() < 1e-5 && (exit - 12.0).abs() < 1e-5)
            }
            h => panic!("{h:?}"),
        }
    }
}
