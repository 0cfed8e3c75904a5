//! The scene's validation: every problem of a parsed scene at once, each
//! as (field path, problem), e.g. `objects[3].row.spacing: must be positive`.

use super::schema::*;

/// Steepest grade a road piece may have (rise per metre): the steepest
/// urban streets are about 15%.
const MAX_GRADE: f64 = 0.15;
/// Longest road (m): a scene is a street, not a map (a 20 km road already
/// needs a coarser ground grid, 160 MB and about 7 s to build).
pub const MAX_ROAD_LENGTH: f64 = 20_000.0;
/// How far beyond the road's ends an object may stand (m).
pub const OBJECT_MARGIN: f64 = 500.0;
/// Most objects in a scene, rows expanded.
pub const MAX_OBJECTS: f64 = 20_000.0;
/// Most traffic vehicles in a scene.
pub const MAX_TRAFFIC: usize = 200;
/// Longest simulated time (s) of an episode's time limit and of a traffic
/// profile: 100,000 frames at 10 Hz, about an hour of compute at 30 ms a frame.
pub const MAX_SIM_TIME: f64 = 10_000.0;
/// Widest carriageway (m): the widest urban avenues are about 50 m.
pub const MAX_ROAD_WIDTH: f64 = 60.0;
/// Most lanes.
pub const MAX_LANES: u32 = 16;
/// Highest curb (m): curbs are 0.1-0.2 m.
pub const MAX_CURB_HEIGHT: f64 = 0.5;
/// Widest sidewalk (m).
pub const MAX_SIDEWALK_WIDTH: f64 = 20.0;
/// Largest dimension of an object (m): the tallest building is 830 m.
pub const MAX_OBJECT_SIZE: f64 = 1000.0;
/// Largest dimension of a traffic vehicle (m): a truck with a trailer is about 25 m long.
pub const MAX_VEHICLE_SIZE: f64 = 30.0;
/// Fastest traffic (m/s).
pub const MAX_TRAFFIC_SPEED: f64 = 50.0;
/// Densest foliage (Beer-Lambert extinction, 1/m): clipped hedges are
/// 1-2.5; the studies' "solid" canopies are 1000 (a beam goes 5 mm).
pub const MAX_FOLIAGE_DENSITY: f64 = 10_000.0;
/// Most points of a traffic vehicle's speed profile.
pub const MAX_PROFILE_POINTS: usize = 10_000;
/// Longest scene name (characters).
pub const MAX_NAME: usize = 100;

/// `v` as a message shows it: in full, or in e-notation when huge.
fn number(v: f64) -> String {
    if v.abs() < 1e6 {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// Collects every problem of a parsed scene: (field path, problem).
struct Checker {
    problems: Vec<(String, String)>,
}

impl Checker {
    fn fail(&mut self, field: impl Into<String>, problem: impl Into<String>) {
        self.problems.push((field.into(), problem.into()));
    }
    /// Finite and > 0.
    fn positive(&mut self, field: String, v: f64) {
        if !v.is_finite() {
            self.fail(field, format!("must be a finite number, got {v}"));
        } else if v <= 0.0 {
            self.fail(field, format!("must be positive, got {v}"));
        }
    }
    /// Finite, > 0 and at most `max`.
    fn size(&mut self, field: String, v: f64, max: f64) {
        if !(v.is_finite() && v > 0.0 && v <= max) {
            self.fail(field, format!("must be in (0, {max}], got {v}"));
        }
    }
    fn non_negative(&mut self, field: String, v: f64) {
        if !v.is_finite() || v < 0.0 {
            self.fail(field, format!("must be a finite number >= 0, got {v}"));
        }
    }
    /// Finite and in [lo, hi].
    fn within(&mut self, field: String, v: f64, lo: f64, hi: f64) {
        if !(v.is_finite() && (lo..=hi).contains(&v)) {
            self.fail(field, format!("must be in [{lo}, {hi}], got {v}"));
        }
    }
    fn finite(&mut self, field: String, v: f64) -> bool {
        let ok = v.is_finite();
        if !ok {
            self.fail(field, format!("must be a finite number, got {v}"));
        }
        ok
    }
}

/// Every problem of `spec`, whose name (given or the file's stem) is `name`.
pub(super) fn validate(spec: &SceneSpec, name: &str) -> Vec<(String, String)> {
    let mut c = Checker { problems: Vec::new() };
    // The name is a directory of the run's outputs.
    let plain = |ch: char| ch.is_alphanumeric() || " _-.+".contains(ch);
    if name.is_empty() || name.chars().count() > MAX_NAME || !name.chars().all(plain) || name.starts_with('.') {
        c.fail(
            "name",
            format!("{name:?} must be 1 to {MAX_NAME} letters, digits, spaces and `_-.+`, not starting with `.` (it names a directory)"),
        );
    }
    let r = &spec.road;
    c.size("road.width".into(), r.width, MAX_ROAD_WIDTH);
    c.within("road.curb_height".into(), r.curb_height, 0.0, MAX_CURB_HEIGHT);
    c.within("road.sidewalk_width".into(), r.sidewalk_width, 0.0, MAX_SIDEWALK_WIDTH);
    if !(1..=MAX_LANES).contains(&r.lanes) {
        c.fail("road.lanes", format!("must be in [1, {MAX_LANES}], got {}", r.lanes));
    }
    if r.pieces.is_empty() {
        c.fail("road.pieces", "needs at least one piece");
    }
    let mut road_length = 0.0;
    for (i, p) in r.pieces.iter().enumerate() {
        let check_grade = |c: &mut Checker, kind: &str, grade: f64| {
            if !(grade.is_finite() && grade.abs() <= MAX_GRADE) {
                c.fail(
                    format!("road.pieces[{i}].{kind}.grade"),
                    format!("must be within +-{MAX_GRADE} (rise per metre), got {grade}"),
                );
            }
        };
        match *p {
            PieceSpec::Straight(StraightSpec::Length(l)) => {
                c.positive(format!("road.pieces[{i}].straight"), l);
                road_length += l;
            }
            PieceSpec::Straight(StraightSpec::Graded(GradedStraight { length, grade })) => {
                check_grade(&mut c, "straight", grade);
                c.positive(format!("road.pieces[{i}].straight.length"), length);
                road_length += length;
            }
            PieceSpec::Arc { radius, angle_deg, grade } => {
                check_grade(&mut c, "arc", grade);
                c.positive(format!("road.pieces[{i}].arc.radius"), radius);
                if c.finite(format!("road.pieces[{i}].arc.angle_deg"), angle_deg)
                    && (angle_deg == 0.0 || angle_deg.abs() > 180.0)
                {
                    c.fail(
                        format!("road.pieces[{i}].arc.angle_deg"),
                        format!("must be in [-180, 180] and not 0, got {angle_deg}"),
                    );
                }
                let half_span = r.width / 2.0 + r.sidewalk_width;
                if radius.is_finite() && radius <= half_span {
                    c.fail(
                        format!("road.pieces[{i}].arc.radius"),
                        format!("{radius} m is tighter than the road's half width with sidewalk ({half_span} m)"),
                    );
                }
                road_length += radius * angle_deg.abs().to_radians();
            }
        }
    }
    if road_length > MAX_ROAD_LENGTH {
        c.fail("road.pieces", format!("the road is {road_length:.0} m long; at most {MAX_ROAD_LENGTH} m"));
    }

    let e = &spec.ego;
    c.non_negative("ego.start_s".into(), e.start_s);
    c.positive("ego.run_length".into(), e.run_length);
    if !(e.v_des.is_finite() && e.v_des > 0.0 && e.v_des <= 20.0) {
        c.fail("ego.v_des", format!("must be in (0, 20] m/s, got {}", e.v_des));
    }
    if let Some(t) = e.time_limit {
        c.positive("ego.time_limit".into(), t);
    }
    if e.time_limit() > MAX_SIM_TIME {
        let field = if e.time_limit.is_some() { "ego.time_limit" } else { "ego.v_des" };
        c.fail(
            field,
            format!(
                "the time limit is {} s (by default 3 run_length / v_des + 20 s); at most {MAX_SIM_TIME} s",
                number(e.time_limit().round())
            ),
        );
    }
    if e.lane >= r.lanes && e.d.is_none() {
        c.fail("ego.lane", format!("lane {} does not exist: the road has {} lanes", e.lane, r.lanes));
    }
    if let Some(d) = e.d {
        if c.finite("ego.d".into(), d) && d.abs() > r.width / 2.0 - 1.0 {
            c.fail("ego.d", format!("{d} m puts the ego off the carriageway (half width {} m)", r.width / 2.0));
        }
    }
    // Leave the vehicle's length of road beyond the finish.
    let end = e.start_s + e.run_length + 5.0;
    if end.is_finite() && road_length.is_finite() && end > road_length {
        c.fail(
            "ego.run_length",
            format!("start_s + run_length + 5 m = {end:.1} m runs past the road's end at {road_length:.1} m"),
        );
    }

    let mut objects = 0.0;
    for (i, o) in spec.objects.iter().enumerate() {
        let f = format!("objects[{i}]");
        check_object(&mut c, &f, o, r.width / 2.0);
        objects += check_extent(&mut c, &f, o, road_length.min(MAX_ROAD_LENGTH));
    }
    if objects > MAX_OBJECTS {
        c.fail("objects", format!("the rows expand to {objects:.0} objects (a wall's pillars and recesses counted); at most {MAX_OBJECTS}"));
    }
    if spec.traffic.len() > MAX_TRAFFIC {
        c.fail("traffic", format!("{} vehicles; at most {MAX_TRAFFIC}", spec.traffic.len()));
    }

    let (first_s, last_s) = (-OBJECT_MARGIN, road_length.min(MAX_ROAD_LENGTH) + OBJECT_MARGIN);
    for (i, t) in spec.traffic.iter().enumerate() {
        let f = format!("traffic[{i}]");
        c.within(format!("{f}.start_s"), t.start_s, first_s, last_s);
        c.within(format!("{f}.start_jitter"), t.start_jitter, 0.0, last_s - first_s);
        c.size(format!("{f}.length"), t.length, MAX_VEHICLE_SIZE);
        c.size(format!("{f}.width"), t.width, MAX_VEHICLE_SIZE);
        c.size(format!("{f}.height"), t.height, MAX_VEHICLE_SIZE);
        if t.lane >= r.lanes && t.d.is_none() {
            c.fail(format!("{f}.lane"), format!("lane {} does not exist: the road has {} lanes", t.lane, r.lanes));
        }
        if let Some(d) = t.d {
            let reach = r.width / 2.0 + r.sidewalk_width;
            c.within(format!("{f}.d"), d, -reach, reach);
        }
        match (&t.speed, &t.profile) {
            (Some(v), None) => c.within(format!("{f}.speed"), *v, 0.0, MAX_TRAFFIC_SPEED),
            (None, Some(p)) => {
                if !(1..=MAX_PROFILE_POINTS).contains(&p.len()) {
                    c.fail(format!("{f}.profile"), format!("needs 1 to {MAX_PROFILE_POINTS} points, has {}", p.len()));
                }
                for (j, sp) in p.iter().enumerate() {
                    c.within(format!("{f}.profile[{j}].t"), sp.t, 0.0, MAX_SIM_TIME);
                    c.within(format!("{f}.profile[{j}].v"), sp.v, 0.0, MAX_TRAFFIC_SPEED);
                    if j > 0 && sp.t <= p[j - 1].t {
                        c.fail(format!("{f}.profile[{j}].t"), "times must increase");
                    }
                }
            }
            _ => c.fail(f, "give exactly one of `speed` and `profile`"),
        }
    }

    let s = &spec.sensor;
    let opt = |c: &mut Checker, name: &str, v: Option<f64>, lo: f64, hi: f64| {
        if let Some(v) = v {
            if !(v.is_finite() && v >= lo && v <= hi) {
                c.fail(format!("sensor.{name}"), format!("must be in [{lo}, {hi}], got {v}"));
            }
        }
    };
    opt(&mut c, "range_noise_sigma", s.range_noise_sigma, 0.0, 1.0);
    opt(&mut c, "dropout_probability", s.dropout_probability, 0.0, 1.0);
    opt(&mut c, "beam_divergence", s.beam_divergence, 0.0, 0.05);
    opt(&mut c, "detection_range", s.detection_range, 1.0, 1e6);
    opt(&mut c, "max_range", s.max_range, 1.0, 300.0);
    opt(&mut c, "min_range", s.min_range, 0.0, 10.0);
    opt(&mut c, "mount_height", s.mount_height, 0.5, 5.0);
    c.problems
}

/// Checks that an object (or row) stands along the road, not beyond it, and
/// that a row's objects do not overlap; returns how many objects it makes,
/// a wall's pillars and recesses counted (0 when its placement is invalid).
fn check_extent(c: &mut Checker, f: &str, o: &ObjectSpec, road_length: f64) -> f64 {
    let (lo, hi) = (-OBJECT_MARGIN, road_length + OBJECT_MARGIN);
    let beyond = |s: f64| s.is_finite() && !(lo..=hi).contains(&s);
    let problem = |s: f64| {
        let s = number(s);
        format!("{s} m is beyond the road ({road_length:.0} m long, objects within {OBJECT_MARGIN} m of it)")
    };
    // How long the object is along the road, and the field that says so.
    let (along, length_field) = match o {
        ObjectSpec { pole: Some(p), .. } => (2.0 * p.radius, None),
        ObjectSpec { tree: Some(t), .. } => (2.0 * t.trunk_radius * (1.0 + t.radius_jitter), None),
        ObjectSpec { sign: Some(_), .. } => (0.08, None),
        ObjectSpec { wall: Some(w), .. } => (w.length, Some("wall")),
        ObjectSpec { building: Some(b), .. } => (b.length, Some("building")),
        ObjectSpec { platform: Some(p), .. } => (p.length, Some("platform")),
        ObjectSpec { hedge: Some(h), .. } => (h.length, Some("hedge")),
        _ => (0.0, None),
    };
    let (first, last, count) = match (&o.at, &o.row) {
        (Some(at), _) => {
            if beyond(at.s) {
                c.fail(format!("{f}.at.s"), problem(at.s));
                return 0.0;
            }
            (at.s, at.s, 1.0)
        }
        (None, Some(row)) => {
            for (name, s) in [("start", row.start), ("end", row.end)] {
                if beyond(s) {
                    c.fail(format!("{f}.row.{name}"), problem(s));
                    return 0.0;
                }
            }
            if !(row.spacing.is_finite() && row.spacing > 0.0 && row.end.is_finite() && row.start.is_finite()) {
                return 0.0;
            }
            // The row's objects must not overlap, whatever their jitter.
            if along.is_finite() && row.spacing - 2.0 * row.jitter < along {
                c.fail(
                    format!("{f}.row.spacing"),
                    format!(
                        "the row's objects overlap: spacing {} m minus twice the jitter {} m leaves less than their {along:.2} m along the road",
                        row.spacing, row.jitter
                    ),
                );
            }
            (row.start, row.end, ((row.end - row.start) / row.spacing).floor().max(0.0) + 1.0)
        }
        (None, None) => return 0.0,
    };
    // A wall is a piece per pillar and per recess besides its own.
    let parts = o.wall.map_or(1.0, |w| {
        1.0 + [w.pillars, w.recesses].iter().flatten().map(|r| (w.length / r.spacing).ceil()).sum::<f64>()
    });
    if let Some(kind) = length_field.filter(|_| first.is_finite() && beyond(last + along)) {
        c.fail(
            format!("{f}.{kind}.length"),
            format!("{along} m from s = {first} runs beyond the road ({road_length:.0} m long, objects within {OBJECT_MARGIN} m of it)"),
        );
    }
    count * parts
}

/// Checks one object (or row): its one shape, its one placement, and that
/// its nearest edge stays off the carriageway.
fn check_object(c: &mut Checker, f: &str, o: &ObjectSpec, half_width: f64) {
    let shapes = [
        o.pole.is_some(),
        o.tree.is_some(),
        o.wall.is_some(),
        o.building.is_some(),
        o.platform.is_some(),
        o.sign.is_some(),
        o.hedge.is_some(),
    ];
    if shapes.iter().filter(|&&b| b).count() != 1 {
        c.fail(f, "give exactly one of pole, tree, wall, building, platform, sign, hedge");
        return;
    }
    // How far the object reaches toward the road from its `d`.
    let reach = if let Some(p) = &o.pole {
        c.size(format!("{f}.pole.radius"), p.radius, MAX_OBJECT_SIZE);
        c.size(format!("{f}.pole.height"), p.height, MAX_OBJECT_SIZE);
        p.radius
    } else if let Some(t) = &o.tree {
        c.size(format!("{f}.tree.trunk_radius"), t.trunk_radius, MAX_OBJECT_SIZE);
        c.size(format!("{f}.tree.trunk_height"), t.trunk_height, MAX_OBJECT_SIZE);
        c.size(format!("{f}.tree.canopy_radius"), t.canopy_radius, MAX_OBJECT_SIZE);
        c.size(format!("{f}.tree.foliage_density"), t.foliage_density, MAX_FOLIAGE_DENSITY);
        c.non_negative(format!("{f}.tree.trunk_height_jitter"), t.trunk_height_jitter);
        if t.trunk_height - t.trunk_height_jitter < 0.3 {
            c.fail(
                format!("{f}.tree.trunk_height_jitter"),
                format!(
                    "trunk_height - trunk_height_jitter must leave 0.3 m of trunk, got {}",
                    t.trunk_height - t.trunk_height_jitter
                ),
            );
        }
        if !(t.radius_jitter.is_finite() && (0.0..0.9).contains(&t.radius_jitter)) {
            c.fail(format!("{f}.tree.radius_jitter"), format!("must be in [0, 0.9), got {}", t.radius_jitter));
        }
        if !(t.trunk_lean_deg.is_finite() && (0.0..=30.0).contains(&t.trunk_lean_deg)) {
            c.fail(format!("{f}.tree.trunk_lean_deg"), format!("must be in [0, 30] deg, got {}", t.trunk_lean_deg));
        }
        t.trunk_radius // the canopy may overhang the road, above the traffic
    } else if let Some(w) = &o.wall {
        c.size(format!("{f}.wall.length"), w.length, MAX_OBJECT_SIZE);
        c.size(format!("{f}.wall.height"), w.height, MAX_OBJECT_SIZE);
        c.size(format!("{f}.wall.thickness"), w.thickness, MAX_OBJECT_SIZE);
        for (name, rel) in [("pillars", w.pillars), ("recesses", w.recesses)] {
            if let Some(rel) = rel {
                c.positive(format!("{f}.wall.{name}.spacing"), rel.spacing);
                c.size(format!("{f}.wall.{name}.width"), rel.width, MAX_OBJECT_SIZE);
                c.size(format!("{f}.wall.{name}.depth"), rel.depth, MAX_OBJECT_SIZE);
                if rel.width >= rel.spacing {
                    c.fail(format!("{f}.wall.{name}.width"), "must be smaller than the spacing");
                }
            }
        }
        w.pillars.map_or(0.0, |p| p.depth)
    } else if let Some(b) = &o.building {
        c.size(format!("{f}.building.length"), b.length, MAX_OBJECT_SIZE);
        c.size(format!("{f}.building.depth"), b.depth, MAX_OBJECT_SIZE);
        c.size(format!("{f}.building.height"), b.height, MAX_OBJECT_SIZE);
        0.0
    } else if let Some(p) = &o.platform {
        c.size(format!("{f}.platform.length"), p.length, MAX_OBJECT_SIZE);
        c.size(format!("{f}.platform.depth"), p.depth, MAX_OBJECT_SIZE);
        c.size(format!("{f}.platform.height"), p.height, MAX_OBJECT_SIZE);
        0.0
    } else if let Some(s) = &o.sign {
        c.size(format!("{f}.sign.height"), s.height, MAX_OBJECT_SIZE);
        c.size(format!("{f}.sign.width"), s.width, MAX_OBJECT_SIZE);
        s.width / 2.0
    } else if let Some(h) = &o.hedge {
        c.size(format!("{f}.hedge.length"), h.length, MAX_OBJECT_SIZE);
        c.size(format!("{f}.hedge.height"), h.height, MAX_OBJECT_SIZE);
        c.size(format!("{f}.hedge.depth"), h.depth, MAX_OBJECT_SIZE);
        c.size(format!("{f}.hedge.foliage_density"), h.foliage_density, MAX_FOLIAGE_DENSITY);
        0.0
    } else {
        unreachable!()
    };
    let nearest = match (&o.at, &o.row) {
        (Some(at), None) => {
            c.finite(format!("{f}.at.s"), at.s);
            c.within(format!("{f}.at.d"), at.d, -OBJECT_MARGIN, OBJECT_MARGIN);
            if !at.d.is_finite() {
                return;
            }
            at.d.abs() - reach
        }
        (None, Some(row)) => {
            c.size(format!("{f}.row.offset"), row.offset, OBJECT_MARGIN);
            c.finite(format!("{f}.row.start"), row.start);
            c.positive(format!("{f}.row.spacing"), row.spacing);
            c.non_negative(format!("{f}.row.jitter"), row.jitter);
            c.within(format!("{f}.row.lateral_jitter"), row.lateral_jitter, 0.0, OBJECT_MARGIN);
            if c.finite(format!("{f}.row.end"), row.end) && row.end < row.start {
                c.fail(format!("{f}.row.end"), format!("{} is before start {}", row.end, row.start));
            }
            row.offset - row.lateral_jitter - reach
        }
        _ => {
            c.fail(f, "give exactly one of `at` (one object) and `row` (a row of them)");
            return;
        }
    };
    if nearest.is_finite() && nearest < half_width {
        c.fail(f, format!("stands on the road: its nearest edge is {nearest:.2} m from the centreline, inside the carriageway's half width {half_width} m"));
    }
}
