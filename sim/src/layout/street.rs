//! Street clutter: parked cars, fences and railings, street lamps, bins,
//! bollards and bushes. Sizes and their sources are in docs/world.md,
//! "Street structure".

use glam::Vec3;

use super::Builder;
use crate::scene::{At, FenceSpec, LampSpec, ParkedCarSpec};
use crate::shapes::{Class, Shape};

/// A parked car's ground clearance, the height of its beltline as a share
/// of its roof's, and its cabin's length as a share of its own (m, -, -).
const CLEARANCE: f64 = 0.15;
const BELTLINE: f64 = 0.62;
const CABIN: f64 = 0.55;
/// Its wheels: diameter, width, and how far the axles stand in from the
/// car's ends (m).
const WHEEL: f64 = 0.63;
const WHEEL_WIDTH: f64 = 0.2;
const AXLE_INSET: f64 = 0.85;
/// A fence's posts: their square section (m).
const POST: f64 = 0.06;
/// A lamp's arm (thickness, m) and head (across, along and high, m).
const ARM: f64 = 0.08;
const HEAD: [f64; 3] = [0.6, 0.3, 0.15];

impl Builder<'_> {
    /// One upright box centred at (s, d) and height `z_mid`, aligned with
    /// the road there: its half extents along, across and up.
    pub(super) fn aligned_box(&mut self, s: f64, d: f64, z_mid: f64, half: [f64; 3], class: Class) {
        let (x, y) = self.road.to_xy(s, d);
        self.push(
            Shape::Cuboid {
                center: Vec3::new(x as f32, y as f32, z_mid as f32),
                half: Vec3::new(half[0] as f32, half[1] as f32, half[2] as f32),
                yaw: self.road.center(s).heading as f32,
            },
            class,
        );
    }

    /// `aligned_box` spanning the heights `z`.
    fn standing_box(&mut self, s: f64, d: f64, half: [f64; 2], z: [f64; 2], class: Class) {
        self.aligned_box(s, d, (z[0] + z[1]) / 2.0, [half[0], half[1], (z[1] - z[0]) / 2.0], class);
    }

    /// A car centred at `at`, standing on the sidewalk: its body over four
    /// wheels, and the cabin above the beltline.
    pub(super) fn parked_car(&mut self, c: &ParkedCarSpec, at: At) {
        let z0 = self.road.curb_height;
        let (half_l, half_w) = (c.length / 2.0, c.width / 2.0);
        let belt = z0 + BELTLINE * c.height;
        self.standing_box(at.s, at.d, [half_l, half_w], [z0 + CLEARANCE, belt], Class::ParkedCar);
        // The cabin, its windows as solid as its roof (glass: see the façade).
        let cabin = [CABIN * half_l, half_w - 0.1];
        self.standing_box(at.s - 0.05 * c.length, at.d, cabin, [belt, z0 + c.height], Class::ParkedCar);
        for along in [-1.0, 1.0] {
            for across in [-1.0, 1.0] {
                let s = at.s + along * (half_l - AXLE_INSET);
                let d = at.d + across * (half_w - WHEEL_WIDTH / 2.0);
                self.standing_box(s, d, [WHEEL / 2.0, WHEEL_WIDTH / 2.0], [z0, z0 + WHEEL], Class::ParkedCar);
            }
        }
    }

    /// A fence from `at` along the road: a post every `post_spacing`, rails
    /// evenly from the lowest to the top, and pickets between the posts.
    pub(super) fn fence(&mut self, f: &FenceSpec, at: At) {
        let (s0, s1) = (at.s, at.s + f.length);
        let side = if at.d >= 0.0 { 1.0 } else { -1.0 };
        let line = at.d + side * POST / 2.0;
        let posts = (f.length / f.post_spacing).floor() as usize;
        for k in 0..=posts {
            self.standing_box(s0 + k as f64 * f.post_spacing, line, [POST / 2.0; 2], [0.0, f.height], Class::Fence);
        }
        const RAIL: f64 = FenceSpec::RAIL_M;
        let inset = (POST - RAIL) / 2.0;
        for k in 0..f.rails {
            let top = if f.rails == 1 {
                f.height
            } else {
                FenceSpec::LOWEST_RAIL_M
                    + RAIL
                    + (f.height - FenceSpec::LOWEST_RAIL_M - RAIL) * k as f64 / (f.rails - 1) as f64
            };
            self.road_box(s0, s1, at.d + side * inset, RAIL, [top - RAIL, top], Class::Fence);
        }
        if let Some(spacing) = f.picket_spacing {
            let mut s = s0 + spacing;
            while s < s1 - spacing / 2.0 {
                self.standing_box(s, line, [FenceSpec::PICKET_M / 2.0; 2], [0.0, f.height], Class::Fence);
                s += spacing;
            }
        }
    }

    /// A street lamp: its pole, the arm at its top reaching toward the
    /// road's centre, and the head under the arm's end.
    pub(super) fn lamp(&mut self, l: &LampSpec, at: At) {
        let toward = if at.d >= 0.0 { -1.0 } else { 1.0 };
        self.cylinder(at.s, at.d, 0.0, l.radius, l.height, [0.0; 2], Class::Pole);
        let arm_mid = at.d + toward * l.arm / 2.0;
        self.standing_box(at.s, arm_mid, [ARM / 2.0, l.arm / 2.0], [l.height - ARM, l.height], Class::Pole);
        let head = at.d + toward * (l.arm - HEAD[0] / 2.0);
        let z = [l.height - ARM - HEAD[2], l.height - ARM];
        self.standing_box(at.s, head, [HEAD[1] / 2.0, HEAD[0] / 2.0], z, Class::Pole);
    }
}
