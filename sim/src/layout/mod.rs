//! Scene spec -> the static primitives of the world: sidewalks and curbs
//! along the road, then every object (rows expanded with seeded jitter).

use std::f64::consts::TAU;

use glam::Vec3;

mod facade;
mod street;

use crate::road::Road;
use crate::scene::{At, HedgeSpec, ObjectSpec, PlatformSpec, Scene, SignSpec, TreeSpec, WallSpec};
use crate::shapes::{Class, Primitive, Shape};
use util::KeyedRng;

/// Longest box laid along a straight piece / an arc (m): arcs are followed
/// by short chords so curved walls and curbs stay within a few mm of the arc.
const STRAIGHT_CHUNK: f64 = 10.0;
const ARC_CHUNK: f64 = 1.5;
/// On a road with grades every box follows the profile in steps this long
/// (m): 3 cm steps on a 3% grade.
const GRADED_CHUNK: f64 = 1.0;

struct Builder<'a> {
    road: &'a Road,
    out: Vec<Primitive>,
}

impl Builder<'_> {
    /// Adds a primitive laid out on a level road, raised onto the road's
    /// vertical profile where it stands.
    fn push(&mut self, shape: Shape, class: Class) {
        let shape = if self.road.profile().is_level() {
            shape
        } else {
            let ([x, y], _, _) = shape.bounds();
            shape.raised(self.road.height(self.road.to_frenet(x as f64, y as f64).0) as f32)
        };
        self.out.push(Primitive { shape, class });
    }

    /// A box following the road from s0 to s1, spanning laterally from
    /// signed offset `d_near` away from the centreline by `depth`, and
    /// vertically z0..z1. Split into chords on arcs.
    fn road_box(&mut self, s0: f64, s1: f64, d_near: f64, depth: f64, z: [f64; 2], class: Class) {
        let side = if d_near >= 0.0 { 1.0 } else { -1.0 };
        let d_mid = d_near + side * depth / 2.0;
        let mut s = s0;
        while s < s1 - 1e-9 {
            let chunk = if self.on_arc(s) {
                ARC_CHUNK
            } else if !self.road.profile().is_level() {
                GRADED_CHUNK
            } else {
                STRAIGHT_CHUNK
            };
            let e = (s + chunk).min(s1);
            let (xa, ya) = self.road.to_xy(s, d_mid);
            let (xb, yb) = self.road.to_xy(e, d_mid);
            let chord = (xb - xa).hypot(yb - ya);
            // Chords on an arc overlap a little so their outer corners meet.
            let overlap =
                if self.on_arc(s) { 0.5 * depth * (e - s) * self.road.center(s).curvature.abs() + 0.01 } else { 0.0 };
            self.push(
                Shape::Cuboid {
                    center: Vec3::new(((xa + xb) / 2.0) as f32, ((ya + yb) / 2.0) as f32, ((z[0] + z[1]) / 2.0) as f32),
                    half: Vec3::new((chord / 2.0 + overlap) as f32, (depth / 2.0) as f32, ((z[1] - z[0]) / 2.0) as f32),
                    yaw: (yb - ya).atan2(xb - xa) as f32,
                },
                class,
            );
            s = e;
        }
    }

    fn on_arc(&self, s: f64) -> bool {
        self.road.center(s).curvature != 0.0
    }

    /// An upright cylinder, or one leaning by `lean` (m per m of height).
    #[allow(clippy::too_many_arguments)]
    fn cylinder(&mut self, s: f64, d: f64, z0: f64, radius: f64, height: f64, lean: [f64; 2], class: Class) {
        let (x, y) = self.road.to_xy(s, d);
        self.push(
            Shape::Cylinder {
                base: Vec3::new(x as f32, y as f32, z0 as f32),
                radius: radius as f32,
                height: height as f32,
                lean: lean.map(|l| l as f32),
            },
            class,
        );
    }

    /// One object at `at`; `rng` draws what varies from one object of a
    /// kind to the next (a tree's crown height and radii, which windows
    /// have balconies).
    fn object(&mut self, o: &ObjectSpec, at: At, rng: &mut KeyedRng) {
        // The side the object stands on: +1 left, -1 right.
        let side = if at.d >= 0.0 { 1.0 } else { -1.0 };
        if let Some(p) = &o.pole {
            self.cylinder(at.s, at.d, 0.0, p.radius, p.height, [0.0; 2], Class::Pole);
        } else if let Some(t) = &o.tree {
            self.tree(t, at, rng);
        } else if let Some(w) = &o.wall {
            self.wall(w, at, side);
        } else if let Some(b) = &o.building {
            self.building(b, at, side, rng);
        } else if let Some(p) = &o.platform {
            self.platform(p, at, side);
        } else if let Some(h) = &o.hedge {
            self.hedge(h, at);
        } else if let Some(sg) = &o.sign {
            self.sign(sg, at);
        } else if let Some(c) = &o.parked_car {
            // A place of a row holds a car or is a gap.
            if rng.uniform() < c.occupancy {
                self.parked_car(c, at);
            }
        } else if let Some(f) = &o.fence {
            self.fence(f, at);
        } else if let Some(l) = &o.lamp {
            self.lamp(l, at);
        } else if let Some(b) = &o.bin {
            self.cylinder(at.s, at.d, 0.0, b.radius, b.height, [0.0; 2], Class::Furniture);
        } else if let Some(b) = &o.bollard {
            self.cylinder(at.s, at.d, 0.0, b.radius, b.height, [0.0; 2], Class::Furniture);
        } else if let Some(b) = &o.bush {
            let (x, y) = self.road.to_xy(at.s, at.d);
            let center = Vec3::new(x as f32, y as f32, b.radius as f32);
            self.push(
                Shape::Canopy { center, radius: b.radius as f32, density: b.foliage_density as f32 },
                Class::Hedge,
            );
        }
    }

    /// A trunk of jittered height and radius, leaning, and its porous crown on top.
    fn tree(&mut self, t: &TreeSpec, at: At, rng: &mut KeyedRng) {
        let base = t.trunk_height + rng.range(-t.trunk_height_jitter, t.trunk_height_jitter);
        let mut radius = |mean: f64| mean * (1.0 + rng.range(-t.radius_jitter, t.radius_jitter));
        let (trunk, crown) = (radius(t.trunk_radius), radius(t.canopy_radius));
        // The trunk leans by up to `trunk_lean_deg` toward any side; the
        // crown sits on its top.
        let (tilt, toward) = (rng.range(0.0, t.trunk_lean_deg).to_radians().tan(), rng.range(0.0, TAU));
        let lean = [tilt * toward.cos(), tilt * toward.sin()];
        let height = base + crown;
        self.cylinder(at.s, at.d, 0.0, trunk, height, lean, Class::Trunk);
        let (x, y) = self.road.to_xy(at.s, at.d);
        self.push(
            Shape::Canopy {
                center: Vec3::new((x + lean[0] * height) as f32, (y + lean[1] * height) as f32, height as f32),
                radius: crown as f32,
                density: t.foliage_density as f32,
            },
            Class::Canopy,
        );
    }

    /// A wall's face with its recesses, and its pillars.
    fn wall(&mut self, w: &WallSpec, at: At, side: f64) {
        let (s0, s1) = (at.s, at.s + w.length);
        let z = [0.0, w.height];
        // Recesses: the face steps back by `depth` over `width`, at the
        // middle of every spacing; the rest is solid wall.
        let mut solid_from = s0;
        if let Some(r) = w.recesses {
            let mut c = s0 + r.spacing / 2.0;
            while c + r.width / 2.0 <= s1 {
                self.road_box(solid_from, c - r.width / 2.0, at.d, w.thickness, z, Class::Wall);
                self.road_box(c - r.width / 2.0, c + r.width / 2.0, at.d + side * r.depth, w.thickness, z, Class::Wall);
                solid_from = c + r.width / 2.0;
                c += r.spacing;
            }
        }
        self.road_box(solid_from, s1, at.d, w.thickness, z, Class::Wall);
        // Pillars stand out toward the road, between the recesses.
        if let Some(p) = w.pillars {
            let mut c = s0 + p.spacing;
            while c + p.width / 2.0 <= s1 {
                self.road_box(c - p.width / 2.0, c + p.width / 2.0, at.d - side * p.depth, p.depth, z, Class::Wall);
                c += p.spacing;
            }
        }
    }

    /// A bus stop: floor, back panel, roof and two posts.
    fn platform(&mut self, p: &PlatformSpec, at: At, side: f64) {
        let (s0, s1) = (at.s, at.s + p.length);
        let floor = 0.3;
        self.road_box(s0, s1, at.d, p.depth, [0.0, floor], Class::Platform);
        self.road_box(s0, s1, at.d + side * (p.depth - 0.1), 0.1, [floor, p.height - 0.1], Class::Platform);
        self.road_box(s0, s1, at.d, p.depth, [p.height - 0.1, p.height], Class::Platform);
        for s in [s0 + 0.2, s1 - 0.2] {
            self.cylinder(s, at.d + side * 0.2, floor, 0.06, p.height - 0.1 - floor, [0.0; 2], Class::Platform);
        }
    }

    /// A hedge: the wall's boxes, made porous.
    fn hedge(&mut self, h: &HedgeSpec, at: At) {
        let first = self.out.len();
        self.road_box(at.s, at.s + h.length, at.d, h.depth, [0.0, h.height], Class::Hedge);
        for p in &mut self.out[first..] {
            if let Shape::Cuboid { center, half, yaw } = p.shape {
                p.shape = Shape::Foliage { center, half, yaw, density: h.foliage_density as f32 };
            }
        }
    }

    /// A sign: a post and its panel, which faces the traffic.
    fn sign(&mut self, sg: &SignSpec, at: At) {
        self.cylinder(at.s, at.d, 0.0, 0.04, sg.height, [0.0; 2], Class::Sign);
        self.aligned_box(at.s, at.d, sg.height - 0.35, [0.03, sg.width / 2.0, 0.35], Class::Sign);
    }
}

/// Where each object of the scene stands: rows expanded, jitter drawn from
/// the scene seed (the layout is the same in every episode).
pub fn placements(scene: &Scene) -> Vec<(usize, At)> {
    let mut out = Vec::new();
    for (i, o) in scene.spec.objects.iter().enumerate() {
        if let Some(at) = o.at {
            out.push((i, at));
        } else if let Some(row) = o.row {
            let mut rng = KeyedRng::new(&[scene.spec.seed, 0x000B_1EC7, i as u64]);
            let mut s = row.start;
            while s <= row.end + 1e-9 {
                let js = if row.jitter > 0.0 { rng.range(-row.jitter, row.jitter) } else { 0.0 };
                let jd =
                    if row.lateral_jitter > 0.0 { rng.range(-row.lateral_jitter, row.lateral_jitter) } else { 0.0 };
                out.push((i, At { s: s + js, d: row.side.sign() * (row.offset + jd) }));
                s += row.spacing;
            }
        }
    }
    out
}

/// All static primitives of a scene. The ground (`Ground`) is implicit.
pub fn static_primitives(scene: &Scene) -> Vec<Primitive> {
    let road = &scene.road;
    let mut b = Builder { road, out: Vec::new() };
    // Raised sidewalks on both sides; their road-facing side is the curb.
    if road.sidewalk_width > 0.0 && road.curb_height > 0.0 {
        // Run them a little past both ends so the road does not end in a void.
        let (s0, s1) = (-20.0, road.length() + 20.0);
        for side in [1.0, -1.0] {
            b.road_box(s0, s1, side * road.width / 2.0, road.sidewalk_width, [-0.1, road.curb_height], Class::Sidewalk);
        }
    }
    for (k, (i, at)) in placements(scene).into_iter().enumerate() {
        let mut rng = KeyedRng::new(&[scene.spec.seed, 0x7EE5, k as u64]);
        b.object(&scene.spec.objects[i], at, &mut rng);
    }
    b.out
}
