//! Procedural scenes for the ranker's training set (`drbench scenes
//! generate`): a 4-lane road like the benchmark's, straight or with one
//! bend and grades, each side cut into blocks of 25-60 m that each get one
//! frontage (open, a porous tree row, a wall with pillars or recesses,
//! buildings with gaps, a hedge) and street furniture (a pole row, or a sign
//! or a bus platform), and sometimes traffic. Every draw is a pure function
//! of (seed, scene index, the frontages allowed), so the same command writes
//! the same bytes. The frontages can be restricted (`--frontages open,trees`:
//! a training set of open roadsides, as most of the benchmark's scenes are);
//! the allowed kinds keep their relative weights.
//!
//! Lateral bands per side keep objects of different rows apart (`h` the
//! carriageway's half width, the sidewalk 3 m): furniture at h + 0.8 m,
//! trees at h + 1.5-2.3 m, platforms from h + 1.0 m, hedges from h + 2.2 m,
//! walls and buildings behind the sidewalk; a block has one frontage, and a
//! sign or a platform only where it has no pole row and no trees.
//!
//! `urban` writes streets instead: the same road with a street's clutter
//! in front of façades (`--urban`).

use std::fmt::Write;

use util::{round, KeyedRng};

mod urban;
pub use urban::generate_urban;

/// The carriageway (m) and lanes, as the benchmark's scenes: the ranker's
/// offsets of +-5 m need a 14 m road.
const WIDTH_M: f64 = 14.0;
const LANES: u32 = 4;
/// The ego's lane and the distance it drives (m), as the benchmark's.
const EGO_LANE: u32 = 1;
const RUN_M: f64 = 150.0;
/// Road beyond the run: the ego starts at 5 m, and the odometry's label
/// needs its stretch ahead seen (m).
const ROAD_M: f64 = 180.0;

/// One generated scene: its file name (without `.yaml`) and its text.
#[derive(Clone, Debug, PartialEq)]
pub struct GeneratedScene {
    /// The scene's name, also its file stem.
    pub name: String,
    /// The scene file.
    pub yaml: String,
}

/// `n` scenes of generator seed `seed`, named `gen<seed>_<index>`, whose
/// blocks draw their frontages from `frontages`: their order and repeats do
/// not matter, and none means every kind.
pub fn generate(n: usize, seed: u64, frontages: &[Frontage]) -> Vec<GeneratedScene> {
    // One order for the draws and the files' command line, whatever was asked.
    let mut allowed: Vec<Frontage> = Frontage::ALL.into_iter().filter(|f| frontages.contains(f)).collect();
    if allowed.is_empty() {
        allowed = Frontage::ALL.to_vec();
    }
    (0..n).map(|i| scene(seed, i, &allowed)).collect()
}

/// What one side's block holds along the road.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Frontage {
    /// Nothing behind the sidewalk.
    Open,
    /// A porous tree row.
    Trees,
    /// A wall, plain or with pillars or recesses.
    Wall,
    /// Buildings with gaps between them.
    Buildings,
    /// A hedge.
    Hedge,
}

impl Frontage {
    /// Every kind, in the order of `--frontages`' help.
    pub const ALL: [Frontage; 5] =
        [Frontage::Open, Frontage::Trees, Frontage::Wall, Frontage::Buildings, Frontage::Hedge];

    /// The kind's name in `--frontages` and in a scene's summary line.
    pub fn name(self) -> &'static str {
        match self {
            Frontage::Open => "open",
            Frontage::Trees => "trees",
            Frontage::Wall => "wall",
            Frontage::Buildings => "buildings",
            Frontage::Hedge => "hedge",
        }
    }

    /// How often a block gets this kind when every kind is allowed.
    fn weight(self) -> f64 {
        match self {
            Frontage::Open => 0.2,
            Frontage::Trees => 0.25,
            Frontage::Wall => 0.2,
            Frontage::Buildings => 0.2,
            Frontage::Hedge => 0.15,
        }
    }

    /// One kind of `allowed`, with probabilities in proportion to their
    /// weights, from one uniform draw `u` in [0, 1).
    fn draw(allowed: &[Frontage], u: f64) -> Frontage {
        let mut left = u * allowed.iter().map(|f| f.weight()).sum::<f64>();
        for &kind in allowed {
            if left < kind.weight() {
                return kind;
            }
            left -= kind.weight();
        }
        allowed[allowed.len() - 1]
    }
}

impl std::str::FromStr for Frontage {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        Frontage::ALL.into_iter().find(|f| f.name() == s).ok_or_else(|| {
            let names: Vec<_> = Frontage::ALL.iter().map(|f| f.name()).collect();
            format!("'{s}' is not a frontage (one of {})", names.join(", "))
        })
    }
}

fn scene(seed: u64, index: usize, frontages: &[Frontage]) -> GeneratedScene {
    let name = format!("gen{seed}_{index:03}");
    let mut rng = KeyedRng::new(&[0x5CE4E, seed, index as u64]);
    // What the scene holds, for its first line.
    let mut summary: Vec<String> = Vec::new();
    let (pieces, road_m) = centreline(&mut rng, &mut summary);
    let objects = roadsides(&mut rng, frontages, road_m, &mut summary);
    let traffic = traffic(&mut rng, road_m, &mut summary);

    // The command that writes this file again.
    let restricted = if frontages == Frontage::ALL {
        String::new()
    } else {
        let names: Vec<_> = frontages.iter().map(|f| f.name()).collect();
        format!(" --frontages {}", names.join(","))
    };
    let command = format!("drbench scenes generate --seed {seed}{restricted}");
    let parts = SceneParts { pieces, road_extra: "", objects, traffic };
    GeneratedScene { yaml: parts.yaml(&command, index, &summary, &mut rng), name }
}

/// What a generated scene's file is made of, drawn.
struct SceneParts {
    /// The centreline's pieces, as YAML.
    pieces: Vec<String>,
    /// More of the road's fields, each as `, key: value`.
    road_extra: &'static str,
    /// The objects' and the traffic's YAML lines.
    objects: String,
    traffic: String,
}

impl SceneParts {
    /// The scene file: a first line saying which `command` wrote it and what
    /// it holds, the scene seed (drawn from `rng`), the road, the drive.
    fn yaml(&self, command: &str, index: usize, summary: &[String], rng: &mut KeyedRng) -> String {
        let mut yaml = String::new();
        let _ = writeln!(yaml, "# Generated by `{command}` (scene {index}): {}.", summary.join("; "));
        let _ = writeln!(yaml, "seed: {}", rng.next_u64() % 1_000_000);
        let pieces = self.pieces.join(", ");
        let _ = writeln!(yaml, "road: {{ width: {WIDTH_M}, lanes: {LANES}{}, pieces: [ {pieces} ] }}", self.road_extra);
        let _ = writeln!(yaml, "ego: {{ lane: {EGO_LANE}, run_length: {RUN_M} }}");
        let _ = writeln!(yaml, "objects:");
        yaml.push_str(&self.objects);
        if !self.traffic.is_empty() {
            let _ = writeln!(yaml, "traffic:");
            yaml.push_str(&self.traffic);
        }
        yaml
    }
}

/// The centreline: a straight, then maybe a bend and the rest straight,
/// some of it graded; the pieces as YAML and the road's length (m).
fn centreline(rng: &mut KeyedRng, summary: &mut Vec<String>) -> (Vec<String>, f64) {
    let grade = |rng: &mut KeyedRng| if rng.uniform() < 0.3 { round(rng.range(-0.04, 0.04), 3) } else { 0.0 };
    let piece = |length: f64, g: f64| {
        if g == 0.0 {
            format!("{{ straight: {length} }}")
        } else {
            format!("{{ straight: {{ length: {length}, grade: {g} }} }}")
        }
    };
    let mut pieces = Vec::new();
    let first = round(rng.range(20.0, 60.0), 1);
    pieces.push(piece(first, grade(rng)));
    let mut length = first;
    if rng.uniform() < 0.5 {
        let radius = round(rng.range(50.0, 150.0), 1);
        let angle = round(rng.range(15.0, 60.0), 1) * if rng.uniform() < 0.5 { 1.0 } else { -1.0 };
        let g = grade(rng);
        pieces.push(if g == 0.0 {
            format!("{{ arc: {{ radius: {radius}, angle_deg: {angle} }} }}")
        } else {
            format!("{{ arc: {{ radius: {radius}, angle_deg: {angle}, grade: {g} }} }}")
        });
        length += radius * angle.abs().to_radians();
        summary.push(format!("a {} bend", if angle > 0.0 { "left" } else { "right" }));
    }
    if length < ROAD_M {
        pieces.push(piece(round(ROAD_M - length + 0.05, 1), grade(rng)));
    }
    (pieces, length.max(ROAD_M))
}

/// Both roadsides, block by block: a frontage of `frontages` each, and
/// street furniture; the objects as YAML lines.
fn roadsides(rng: &mut KeyedRng, frontages: &[Frontage], road_m: f64, summary: &mut Vec<String>) -> String {
    let h = WIDTH_M / 2.0;
    let mut objects = String::new();
    for (side, sign) in [("left", 1.0), ("right", -1.0)] {
        let mut kinds: Vec<&str> = Vec::new();
        let mut s0 = 0.0;
        while s0 < road_m - 10.0 {
            let s1 = (s0 + rng.range(25.0, 60.0)).min(road_m);
            let block = Block { side, sign, h, s0: round(s0, 1), s1: round(s1, 1) };
            let frontage = Frontage::draw(frontages, rng.uniform());
            block.frontage(frontage, rng, &mut objects);
            kinds.push(frontage.name());
            // Furniture: a pole row, or now and then a sign or a platform
            // where no trees stand in their band.
            let poles = rng.uniform() < 0.5;
            if poles {
                block.poles(rng, &mut objects);
                kinds.push("poles");
            } else if frontage != Frontage::Trees && rng.uniform() < 0.35 {
                if frontage == Frontage::Hedge || rng.uniform() < 0.5 {
                    block.sign(rng, &mut objects);
                    kinds.push("sign");
                } else {
                    block.platform(rng, &mut objects);
                    kinds.push("platform");
                }
            }
            s0 = s1;
        }
        kinds.dedup();
        summary.push(format!("{side}: {}", kinds.join(", ")));
    }
    objects
}

/// Now and then one to three vehicles, some oncoming; as YAML lines.
fn traffic(rng: &mut KeyedRng, road_m: f64, summary: &mut Vec<String>) -> String {
    let mut traffic = String::new();
    if rng.uniform() < 0.6 {
        let vehicles = 1 + (rng.uniform() * 3.0) as usize;
        traffic = vehicles_yaml(rng, vehicles, road_m);
        summary.push(format!("{vehicles} vehicles"));
    }
    traffic
}

/// `vehicles` vehicles at 2-6 m/s, three in ten oncoming in the left lanes,
/// the rest in the ego's direction in the lanes beside and behind it; as
/// YAML lines.
fn vehicles_yaml(rng: &mut KeyedRng, vehicles: usize, road_m: f64) -> String {
    let mut traffic = String::new();
    for _ in 0..vehicles {
        let speed = round(rng.range(2.0, 6.0), 2);
        if rng.uniform() < 0.3 {
            let lane = if rng.uniform() < 0.5 { 2 } else { 3 };
            let start = round(rng.range(100.0, road_m), 1);
            let _ = writeln!(
                traffic,
                "  - {{ lane: {lane}, start_s: {start}, speed: {speed}, start_jitter: 4, oncoming: true }}"
            );
        } else {
            let lane = [0, 2, 3][(rng.uniform() * 3.0) as usize];
            let start = round(rng.range(10.0, 80.0), 1);
            let _ = writeln!(traffic, "  - {{ lane: {lane}, start_s: {start}, speed: {speed}, start_jitter: 4 }}");
        }
    }
    traffic
}

/// One stretch of one side of the road.
struct Block<'a> {
    side: &'a str,
    /// +1 left, -1 right.
    sign: f64,
    /// The carriageway's half width (m).
    h: f64,
    /// Where it starts and ends along the road (m).
    s0: f64,
    s1: f64,
}

impl Block<'_> {
    /// A row along the block, `offset` from the centreline.
    fn row(&self, offset: f64, spacing: f64, jitter: f64, lateral_jitter: f64) -> String {
        format!(
            "row: {{ side: {}, offset: {}, start: {}, end: {}, spacing: {spacing}, jitter: {jitter}, lateral_jitter: {lateral_jitter} }}",
            self.side,
            round(offset, 2),
            round(self.s0 + 1.0, 1),
            round(self.s1 - 1.0, 1)
        )
    }

    /// One object at `s`, its near face or centre `offset` from the centreline.
    fn at(&self, s: f64, offset: f64) -> String {
        format!("at: {{ s: {}, d: {} }}", round(s, 1), round(self.sign * offset, 2))
    }

    fn frontage(&self, kind: Frontage, rng: &mut KeyedRng, out: &mut String) {
        let length = self.s1 - self.s0;
        match kind {
            Frontage::Open => {}
            Frontage::Trees => {
                let spacing = round(rng.range(4.0, 9.0), 1);
                let tree = format!(
                    "tree: {{ foliage_density: {}, trunk_height: {}, canopy_radius: {} }}",
                    round(rng.range(0.4, 1.5), 2),
                    round(rng.range(1.6, 3.0), 2),
                    round(rng.range(1.5, 2.6), 2)
                );
                let row = self.row(self.h + rng.range(1.5, 2.3), spacing, 1.0, 0.4);
                let _ = write!(out, "  - {tree}\n    {row}\n");
            }
            Frontage::Wall => {
                let relief = match rng.uniform() {
                    u if u < 0.35 => String::new(),
                    u if u < 0.7 => format!(", pillars: {{ spacing: {} }}", round(rng.range(3.0, 8.0), 1)),
                    _ => format!(
                        ", recesses: {{ spacing: {}, width: {}, depth: {} }}",
                        round(rng.range(8.0, 30.0), 1),
                        round(rng.range(1.5, 4.0), 1),
                        round(rng.range(0.4, 1.0), 2)
                    ),
                };
                let wall = format!(
                    "wall: {{ length: {}, height: {}{relief} }}",
                    round(length - 1.0, 1),
                    round(rng.range(2.5, 6.0), 1)
                );
                let at = self.at(self.s0 + 0.5, self.h + 3.0 + rng.range(0.0, 1.5));
                let _ = write!(out, "  - {wall}\n    {at}\n");
            }
            Frontage::Buildings => {
                let offset = self.h + 3.0 + rng.range(0.5, 4.0);
                let mut s = self.s0 + rng.range(0.0, 4.0);
                while s + 8.0 < self.s1 {
                    let len = rng.range(8.0, 25.0).min(self.s1 - s - 0.5);
                    let building = format!(
                        "building: {{ length: {}, height: {} }}",
                        round(len, 1),
                        round(rng.range(6.0, 20.0), 1)
                    );
                    let _ = write!(out, "  - {building}\n    {}\n", self.at(s, offset));
                    s += len + rng.range(2.0, 8.0);
                }
            }
            Frontage::Hedge => {
                let hedge = format!(
                    "hedge: {{ length: {}, height: {} }}",
                    round(length - 1.0, 1),
                    round(rng.range(0.8, 1.6), 2)
                );
                let _ = write!(out, "  - {hedge}\n    {}\n", self.at(self.s0 + 0.5, self.h + 2.2));
            }
        }
    }

    fn poles(&self, rng: &mut KeyedRng, out: &mut String) {
        let row = self.row(self.h + 0.8, round(rng.range(4.0, 20.0), 1), 0.3, 0.0);
        let _ = write!(out, "  - pole: {{}}\n    {row}\n");
    }

    fn sign(&self, rng: &mut KeyedRng, out: &mut String) {
        let at = self.at(rng.range(self.s0 + 2.0, self.s1 - 2.0), self.h + 1.3);
        let _ = write!(out, "  - sign: {{}}\n    {at}\n");
    }

    fn platform(&self, rng: &mut KeyedRng, out: &mut String) {
        // A platform is 6 m long from its `s`.
        let at = self.at(rng.range(self.s0 + 1.0, (self.s1 - 7.0).max(self.s0 + 1.0)), self.h + 1.0);
        let _ = write!(out, "  - platform: {{}}\n    {at}\n");
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Scene;

    /// Sixty scenes are valid, vary, and are the same for the same seed.
    #[test]
    fn generated_scenes_are_valid_varied_and_reproducible() {
        let scenes = generate(60, 7, &Frontage::ALL);
        assert_eq!(scenes, generate(60, 7, &Frontage::ALL));
        assert_ne!(scenes, generate(60, 8, &Frontage::ALL));
        for g in &scenes {
            let path = std::path::PathBuf::from(format!("{}.yaml", g.name));
            if let Err(e) = Scene::from_yaml(&g.yaml, &path) {
                panic!("{e}\n{}", g.yaml);
            }
        }
        // Every kind of thing appears in several scenes.
        let keys = ["pole:", "tree:", "wall:", "pillars", "recesses", "building:", "platform:", "sign:", "hedge:"];
        for key in keys.into_iter().chain(["arc:", "grade:", "traffic:", "oncoming"]) {
            let n = scenes.iter().filter(|g| g.yaml.contains(key)).count();
            assert!(n >= 3, "{key} in {n} of 60 scenes");
        }
        // The names are distinct.
        let names: std::collections::BTreeSet<_> = scenes.iter().map(|g| &g.name).collect();
        assert_eq!(names.len(), 60);
    }

    /// Restricted frontages: only the allowed kinds stand behind the
    /// sidewalks, in proportion to their weights, and the file says how it
    /// was made.
    #[test]
    fn restricted_frontages_give_only_those_kinds() {
        let open = [Frontage::Open, Frontage::Trees];
        let scenes = generate(30, 7, &open);
        for g in &scenes {
            let path = std::path::PathBuf::from(format!("{}.yaml", g.name));
            Scene::from_yaml(&g.yaml, &path).unwrap_or_else(|e| panic!("{e}\n{}", g.yaml));
            assert!(g.yaml.starts_with("# Generated by `drbench scenes generate --seed 7 --frontages open,trees`"));
            for key in ["wall:", "building:", "hedge:"] {
                assert!(!g.yaml.contains(key), "{key} in {}", g.name);
            }
        }
        assert!(scenes.iter().filter(|g| g.yaml.contains("tree:")).count() >= 10);
        // Trees on 0.25 / 0.45 of the draws, open on the rest.
        let draws: Vec<Frontage> = (0..4000).map(|i| Frontage::draw(&open, i as f64 / 4000.0)).collect();
        let trees = draws.iter().filter(|&&f| f == Frontage::Trees).count() as f64 / 4000.0;
        assert!((trees - 0.25 / 0.45).abs() < 1e-3, "{trees}");
        assert!(draws.iter().all(|f| open.contains(f)));
        assert_eq!("hedge".parse::<Frontage>(), Ok(Frontage::Hedge));
        assert!("lawn".parse::<Frontage>().unwrap_err().contains("'lawn' is not a frontage"));
    }
}
