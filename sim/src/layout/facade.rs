//! A building: a plain block, or a block whose face is laid out in storeys
//! of windows set into it, with doors in the ground storey and balconies
//! in front of some windows above.

use super::Builder;
use crate::scene::{At, BuildingSpec, FacadeSpec};
use crate::shapes::Class;
use util::KeyedRng;

/// A balcony's slab (m): its thickness, and how far it runs past its
/// window on either side.
const SLAB_THICKNESS: f64 = 0.15;
const SLAB_OVERHANG: f64 = 0.3;
/// A balcony's balustrade, a solid parapet on the slab's front edge (m):
/// guards are at least 1.0-1.1 m high in building codes.
const PARAPET_HEIGHT: f64 = 1.0;
const PARAPET_THICKNESS: f64 = 0.1;

impl Builder<'_> {
    /// A building at `at` on `side` (+1 left, -1 right).
    pub(super) fn building(&mut self, b: &BuildingSpec, at: At, side: f64, rng: &mut KeyedRng) {
        let (s0, s1) = (at.s, at.s + b.length);
        let Some(f) = b.facade else {
            self.road_box(s0, s1, at.d, b.depth, [0.0, b.height], Class::Building);
            return;
        };
        // The block behind the face's layer: the windows' backs.
        let layer = f.window_depth;
        self.road_box(s0, s1, at.d + side * layer, b.depth - layer, [0.0, b.height], Class::Building);
        let centres = window_centres(s0, s1, &f);
        let doors = door_centres(&centres, f.door_every);
        let storeys = (b.height / f.storey_height).floor() as usize;
        for k in 0..storeys {
            let z0 = k as f64 * f.storey_height;
            let sill = z0 + (f.storey_height - f.window_height) / 2.0;
            let head = sill + f.window_height;
            // The ground storey's doors in place of some of its windows.
            let doors: &[f64] = if k == 0 { &doors } else { &[] };
            let opening = |c: f64| if doors.contains(&c) { f.door_width } else { f.window_width } / 2.0;
            // The layer below the windows, broken by the doors (the layer over
            // a door up to the windows' heads), and the layer above them.
            let mut from = s0;
            for &c in doors {
                self.road_box(from, c - f.door_width / 2.0, at.d, layer, [z0, sill], Class::Building);
                if f.door_height < head {
                    let (a, b) = (c - f.door_width / 2.0, c + f.door_width / 2.0);
                    self.road_box(a, b, at.d, layer, [f.door_height, head], Class::Building);
                }
                from = c + f.door_width / 2.0;
            }
            self.road_box(from, s1, at.d, layer, [z0, sill], Class::Building);
            self.road_box(s0, s1, at.d, layer, [head, z0 + f.storey_height], Class::Building);
            // The piers between the openings.
            let mut from = s0;
            for &c in &centres {
                self.road_box(from, c - opening(c), at.d, layer, [sill, head], Class::Building);
                from = c + opening(c);
            }
            self.road_box(from, s1, at.d, layer, [sill, head], Class::Building);
            if k > 0 {
                for &c in &centres {
                    if rng.uniform() < f.balconies {
                        self.balcony(c, z0, at.d, side, &f);
                    }
                }
            }
        }
        // What is left above the last whole storey: a plain parapet.
        let top = storeys as f64 * f.storey_height;
        if b.height > top {
            self.road_box(s0, s1, at.d, layer, [top, b.height], Class::Building);
        }
    }

    /// A balcony at the floor of a storey (`z0`), in front of the window
    /// centred at `s`: its slab, and a parapet along its front edge.
    fn balcony(&mut self, s: f64, z0: f64, face_d: f64, side: f64, f: &FacadeSpec) {
        let (a, b) = (s - f.window_width / 2.0 - SLAB_OVERHANG, s + f.window_width / 2.0 + SLAB_OVERHANG);
        let front = face_d - side * f.balcony_depth;
        self.road_box(a, b, front, f.balcony_depth, [z0, z0 + SLAB_THICKNESS], Class::Building);
        let rail = [z0 + SLAB_THICKNESS, z0 + SLAB_THICKNESS + PARAPET_HEIGHT];
        self.road_box(a, b, front, PARAPET_THICKNESS, rail, Class::Building);
    }
}

/// Which of the windows' `centres` are doors: the middle one and every
/// `every`-th either side of it (none for 0).
fn door_centres(centres: &[f64], every: u32) -> Vec<f64> {
    if every == 0 {
        return Vec::new();
    }
    let middle = centres.len() / 2;
    centres.iter().enumerate().filter(|(i, _)| i.abs_diff(middle) % every as usize == 0).map(|(_, &c)| c).collect()
}

/// The windows' centres along a face from `s0` to `s1`: one per spacing
/// that fits, centred on the face, so that the piers at its ends are at
/// least as wide as those between windows are half.
fn window_centres(s0: f64, s1: f64, f: &FacadeSpec) -> Vec<f64> {
    let n = ((s1 - s0) / f.window_spacing).floor() as usize;
    let first = (s0 + s1) / 2.0 - n.saturating_sub(1) as f64 * f.window_spacing / 2.0;
    (0..n).map(|k| first + k as f64 * f.window_spacing).collect()
}
