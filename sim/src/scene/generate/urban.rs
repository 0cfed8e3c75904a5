//! Urban scenes (`drbench scenes generate --urban`): the benchmark's road
//! and drive with a sidewalk 5 m wide and a street's clutter on it, in
//! front of façades. Each keeps one near-roadside contrast of the paper's
//! kind, the scene's index choosing which (in turn): poles and bus stops on
//! one side and trees on the other, a wall on one side, a one-sided row of
//! poles, or pole rows alternating sides. Odd scenes have traffic.
//!
//! The bands across each side, from the centreline (the curb at 7 m):
//! parking bays with cars at 8.1 m (a bay beyond the curb, so that the
//! carriageway stays free), bollards at 7.4 m where there are none; the
//! furniture strip: poles at 9.4 m, lamps and signs at 9.3 m, bus stops
//! from 9.8 m, trees at 10.2 m, bins at 11.5 m; the sidewalk's back edge at
//! 12 m: walls, fences and hedges; façades from 12 m, set back up to 4 m,
//! with bushes in the deeper front yards. The contrast stands 1.6-2.4 m
//! farther from the curb than on the benchmark's scenes (0.8 m), behind the
//! parked cars.

use std::fmt::Write;

use super::{centreline, vehicles_yaml, Block, GeneratedScene, SceneParts, WIDTH_M};
use util::{round, KeyedRng};

/// The sidewalk, 5 m wide: the road's field.
const SIDEWALK: &str = ", sidewalk_width: 5";
const BAY_D: f64 = 8.1;
const BOLLARD_D: f64 = 7.4;
const POLE_D: f64 = 9.4;
const LAMP_D: f64 = 9.3;
const PLATFORM_D: f64 = 9.8;
const TREE_D: f64 = 10.2;
const BIN_D: f64 = 11.5;
const BACK_D: f64 = 12.0;
/// A parking place along the road: a car and the room to leave it (m).
const PLACE_M: f64 = 6.0;

/// The near-roadside contrast a scene keeps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Contrast {
    /// A dense pole row and bus stops on one side, a tree row on the other.
    PolesPlatformsVsTrees,
    /// A wall along one side's back edge, a pole row on the other.
    Wall,
    /// A dense pole row on one side, nothing in the other's strip.
    OneSidedRow,
    /// Pole rows and bus stops changing sides every quarter of the road.
    Alternating,
}

impl Contrast {
    const ALL: [Contrast; 4] =
        [Contrast::PolesPlatformsVsTrees, Contrast::Wall, Contrast::OneSidedRow, Contrast::Alternating];

    fn name(self) -> &'static str {
        match self {
            Contrast::PolesPlatformsVsTrees => "poles and bus stops against trees",
            Contrast::Wall => "a wall against a pole row",
            Contrast::OneSidedRow => "a one-sided pole row",
            Contrast::Alternating => "pole rows alternating sides",
        }
    }
}

/// `n` urban scenes of generator seed `seed`, named `urban<seed>_<index>`.
pub fn generate_urban(n: usize, seed: u64) -> Vec<GeneratedScene> {
    (0..n).map(|i| scene(seed, i)).collect()
}

fn scene(seed: u64, index: usize) -> GeneratedScene {
    let name = format!("urban{seed}_{index:03}");
    let mut rng = KeyedRng::new(&[0x0C17E, seed, index as u64]);
    let contrast = Contrast::ALL[index % Contrast::ALL.len()];
    let mut summary = vec![contrast.name().to_string()];
    let (pieces, road_m) = centreline(&mut rng, &mut summary);
    // The side the contrast's first part stands on.
    let first = if rng.uniform() < 0.5 { Side::LEFT } else { Side::RIGHT };
    let mut objects = String::new();
    for side in [Side::LEFT, Side::RIGHT] {
        let street = Street { side, road_m, contrast, first: side.name == first.name };
        street.write(&mut rng, &mut objects);
    }
    let traffic = if index % 2 == 1 {
        let vehicles = 1 + (rng.uniform() * 3.0) as usize;
        summary.push(format!("{vehicles} vehicle{}", if vehicles == 1 { "" } else { "s" }));
        vehicles_yaml(&mut rng, vehicles, road_m)
    } else {
        String::new()
    };
    let command = format!("drbench scenes generate --seed {seed} --urban");
    let parts = SceneParts { pieces, road_extra: SIDEWALK, objects, traffic };
    GeneratedScene { yaml: parts.yaml(&command, index, &summary, &mut rng), name }
}

#[derive(Clone, Copy)]
struct Side {
    name: &'static str,
    sign: f64,
}

impl Side {
    const LEFT: Side = Side { name: "left", sign: 1.0 };
    const RIGHT: Side = Side { name: "right", sign: -1.0 };
}

/// One side of an urban street.
struct Street {
    side: Side,
    road_m: f64,
    contrast: Contrast,
    /// Whether this side holds the contrast's first part (the pole row,
    /// the wall; the first quarter's poles when they alternate).
    first: bool,
}

impl Street {
    /// The side's contrast, then block by block its kerb, furniture and frontage.
    fn write(&self, rng: &mut KeyedRng, out: &mut String) {
        let stops = self.contrast_objects(rng, out);
        let wall = self.contrast == Contrast::Wall && self.first;
        let lamps = !self.has_poles(0.0, self.road_m) && self.contrast != Contrast::OneSidedRow;
        let mut s0 = 0.0;
        while s0 < self.road_m - 10.0 {
            let s1 = (s0 + rng.range(25.0, 60.0)).min(self.road_m);
            let block = self.block(round(s0, 1), round(s1, 1));
            let stop_here = stops.iter().any(|&s| s < block.s1 && s + 6.0 > block.s0);
            self.kerb(&block, stop_here, rng, out);
            if lamps {
                let row = block.row(LAMP_D, round(rng.range(25.0, 35.0), 1), 2.0, 0.0);
                let _ = write!(out, "  - lamp: {{}}\n    {row}\n");
            }
            if !stop_here && rng.uniform() < 0.5 {
                let _ =
                    write!(out, "  - bin: {{}}\n    {}\n", block.at(rng.range(block.s0 + 2.0, block.s1 - 2.0), BIN_D));
            }
            if !self.has_poles(block.s0, block.s1) && !lamps && rng.uniform() < 0.3 {
                let _ = write!(
                    out,
                    "  - sign: {{}}\n    {}\n",
                    block.at(rng.range(block.s0 + 2.0, block.s1 - 2.0), LAMP_D)
                );
            }
            self.frontage(&block, if wall { BACK_D + 4.0 } else { BACK_D }, !wall, rng, out);
            s0 = s1;
        }
    }

    fn block(&self, s0: f64, s1: f64) -> Block<'static> {
        Block { side: self.side.name, sign: self.side.sign, h: WIDTH_M / 2.0, s0, s1 }
    }

    /// Whether a pole row of the contrast stands on this side between s0 and s1.
    fn has_poles(&self, s0: f64, s1: f64) -> bool {
        match self.contrast {
            Contrast::PolesPlatformsVsTrees | Contrast::OneSidedRow => self.first,
            Contrast::Wall => !self.first,
            Contrast::Alternating => self.quarters().into_iter().any(|(a, b)| a < s1 && b > s0),
        }
    }

    /// The stretches of the alternating rows on this side.
    fn quarters(&self) -> Vec<(f64, f64)> {
        let q = self.road_m / 4.0;
        (0..4).filter(|k| (k % 2 == 0) == self.first).map(|k| (k as f64 * q, (k + 1) as f64 * q)).collect()
    }

    /// The contrast's rows on this side; returns where its bus stops start.
    fn contrast_objects(&self, rng: &mut KeyedRng, out: &mut String) -> Vec<f64> {
        let whole = self.block(0.0, round(self.road_m, 1));
        let mut stops = Vec::new();
        let poles = |from: &Block, spacing: f64, out: &mut String| {
            let _ = write!(out, "  - pole: {{}}\n    {}\n", from.row(POLE_D, spacing, 0.5, 0.0));
        };
        match (self.contrast, self.first) {
            (Contrast::PolesPlatformsVsTrees, true) => {
                poles(&whole, round(rng.range(4.0, 7.0), 1), out);
                for (a, b) in [(15.0, 60.0), (90.0, 140.0)] {
                    stops.push(round(rng.range(a, b), 1));
                }
            }
            (Contrast::PolesPlatformsVsTrees, false) => {
                let tree = format!(
                    "tree: {{ foliage_density: {}, trunk_height: {}, canopy_radius: {} }}",
                    round(rng.range(0.4, 1.5), 2),
                    round(rng.range(1.8, 3.0), 2),
                    round(rng.range(1.5, 2.6), 2)
                );
                let _ = write!(out, "  - {tree}\n    {}\n", whole.row(TREE_D, round(rng.range(5.0, 9.0), 1), 1.0, 0.3));
            }
            (Contrast::Wall, true) => {
                let relief = if rng.uniform() < 0.5 {
                    format!(", pillars: {{ spacing: {} }}", round(rng.range(3.0, 8.0), 1))
                } else {
                    format!(", recesses: {{ spacing: {}, width: 3.0, depth: 0.6 }}", round(rng.range(15.0, 40.0), 1))
                };
                let wall = format!(
                    "wall: {{ length: {}, height: {}{relief} }}",
                    round(self.road_m - 1.0, 1),
                    round(rng.range(2.5, 4.5), 1)
                );
                let _ = write!(out, "  - {wall}\n    {}\n", whole.at(0.5, BACK_D));
            }
            (Contrast::Wall, false) => poles(&whole, round(rng.range(6.0, 9.0), 1), out),
            (Contrast::OneSidedRow, true) => poles(&whole, round(rng.range(4.0, 6.0), 1), out),
            (Contrast::OneSidedRow, false) => {}
            (Contrast::Alternating, _) => {
                let spacing = round(rng.range(4.0, 7.0), 1);
                for (a, b) in self.quarters() {
                    poles(&self.block(round(a, 1), round(b, 1)), spacing, out);
                    stops.push(round(rng.range(a + 5.0, (b - 11.0).max(a + 5.0)), 1));
                }
            }
        }
        for &s in &stops {
            let _ = write!(out, "  - platform: {{}}\n    {}\n", whole.at(s, PLATFORM_D));
        }
        stops
    }

    /// Parking bays along the curb, partly filled, except before a bus
    /// stop; else now and then a row of bollards.
    fn kerb(&self, block: &Block, stop_here: bool, rng: &mut KeyedRng, out: &mut String) {
        if !stop_here && rng.uniform() < 0.75 {
            let occupancy = round(rng.range(0.5, 0.95), 2);
            let bays = Block { s0: block.s0 + 1.5, s1: block.s1 - 3.5, ..*block };
            if bays.s1 > bays.s0 + 2.0 {
                let _ = write!(
                    out,
                    "  - parked_car: {{ occupancy: {occupancy} }}\n    {}\n",
                    bays.row(BAY_D, PLACE_M, 0.3, 0.1)
                );
            }
        } else if rng.uniform() < 0.5 {
            let row = block.row(BOLLARD_D, round(rng.range(1.5, 4.0), 1), 0.0, 0.0);
            let _ = write!(out, "  - bollard: {{}}\n    {row}\n");
        }
    }

    /// Buildings with façades, faces `back` m out or set back up to 4 m,
    /// with gaps between them; `yards`: fences in the gaps and hedges or
    /// bushes before the faces set back.
    fn frontage(&self, block: &Block, back: f64, yards: bool, rng: &mut KeyedRng, out: &mut String) {
        let mut s = block.s0 + rng.range(0.0, 3.0);
        while s + 8.0 < block.s1 {
            let length = rng.range(10.0, 30.0).min(block.s1 - s - 0.5);
            let setback = if rng.uniform() < 0.5 { 0.0 } else { rng.range(1.0, 4.0) };
            let facade = format!(
                "facade: {{ storey_height: {}, window_spacing: {}, balconies: {} }}",
                round(rng.range(2.9, 3.4), 2),
                round(rng.range(2.2, 3.2), 2),
                round(rng.range(0.0, 0.5), 2)
            );
            let building = format!(
                "building: {{ length: {}, height: {}, {facade} }}",
                round(length, 1),
                round(rng.range(7.0, 20.0), 1)
            );
            let face = back + setback;
            let _ = write!(out, "  - {building}\n    {}\n", block.at(s, face));
            if yards && setback >= 3.0 {
                for k in 0..(1 + (rng.uniform() * 3.0) as usize) {
                    let at = block.at(s + (k as f64 + 0.5) * length / 3.0, back + 1.2);
                    let _ = write!(out, "  - bush: {{ radius: {} }}\n    {at}\n", round(rng.range(0.5, 0.9), 2));
                }
            } else if yards && setback > 0.0 {
                let hedge =
                    format!("hedge: {{ length: {}, height: {} }}", round(length, 1), round(rng.range(0.8, 1.4), 2));
                let _ = write!(out, "  - {hedge}\n    {}\n", block.at(s, back));
            }
            let gap = rng.range(2.0, 10.0);
            if yards && s + length + gap < block.s1 {
                let pickets = if rng.uniform() < 0.5 { ", picket_spacing: 0.12" } else { "" };
                let fence = format!(
                    "fence: {{ length: {}, height: {}{pickets} }}",
                    round(gap - 0.5, 1),
                    round(rng.range(1.0, 1.8), 2)
                );
                let _ = write!(out, "  - {fence}\n    {}\n", block.at(s + length + 0.25, back));
            }
            s += length + gap;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Scene;

    /// Forty urban scenes are valid, reproducible, hold every kind of
    /// clutter, each contrast in turn, and traffic in the odd ones.
    #[test]
    fn urban_scenes_are_valid_cluttered_and_reproducible() {
        let scenes = generate_urban(40, 3);
        assert_eq!(scenes, generate_urban(40, 3));
        for (i, g) in scenes.iter().enumerate() {
            let path = std::path::PathBuf::from(format!("{}.yaml", g.name));
            if let Err(e) = Scene::from_yaml(&g.yaml, &path) {
                panic!("{e}\n{}", g.yaml);
            }
            assert!(g.yaml.contains(Contrast::ALL[i % 4].name()), "{}", g.name);
            assert_eq!(g.yaml.contains("traffic:"), i % 2 == 1, "{}", g.name);
            for key in ["parked_car:", "facade:"] {
                assert!(g.yaml.contains(key), "{key} missing from {}", g.name);
            }
        }
        let keys =
            ["bin:", "fence:", "picket_spacing", "lamp:", "bollard:", "bush:", "hedge:", "platform:", "tree:", "wall:"];
        for key in keys.into_iter().chain(["arc:", "grade:", "sign:"]) {
            let n = scenes.iter().filter(|g| g.yaml.contains(key)).count();
            assert!(n >= 3, "{key} in {n} of 40 scenes");
        }
    }
}
