//! The scene's validation: every problem of a parsed scene at once, each
//! as (field path, problem), e.g. `objects[3].row.spacing: must be positive`.

use super::schema::*;

mod objects;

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
/// Most rails of a fence.
pub const MAX_RAILS: u32 = 10;
/// Lowest a street lamp's arm may hang over the road (m): the usual
/// headroom over a carriageway.
pub const LAMP_CLEARANCE_M: f64 = 4.5;
/// Most points of a traffic vehicle's speed profile.
pub const MAX_PROFILE_POINTS: usize = 10_000;
/// Names a scene may not have: a run's own directories beside the scenes'.
pub const RESERVED_NAMES: [&str; 2] = ["kitti", "plots"];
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
    check_name(&mut c, name);
    let road_length = check_road(&mut c, &spec.road);
    check_ego(&mut c, &spec.ego, &spec.road, road_length);
    // Objects and traffic are checked against the road as far as it may go.
    let road_length = road_length.min(MAX_ROAD_LENGTH);
    objects::check_objects(&mut c, &spec.objects, spec.road.width / 2.0, road_length);
    check_traffic(&mut c, &spec.traffic, &spec.road, road_length);
    check_sensor(&mut c, &spec.sensor);
    check_ablation(&mut c, spec);
    c.problems
}

/// The name is a directory of the run's outputs.
fn check_name(c: &mut Checker, name: &str) {
    let plain = |ch: char| ch.is_alphanumeric() || " _-.+".contains(ch);
    if name.is_empty() || name.chars().count() > MAX_NAME || !name.chars().all(plain) || name.starts_with('.') {
        c.fail(
            "name",
            format!("{name:?} must be 1 to {MAX_NAME} letters, digits, spaces and `_-.+`, not starting with `.` (it names a directory)"),
        );
    } else if RESERVED_NAMES.contains(&name) {
        c.fail(
            "name",
            format!("{name:?} names a directory a run writes beside its scenes' ({})", RESERVED_NAMES.join(", ")),
        );
    }
}

/// The road's cross-section and pieces; returns the road's length (m).
fn check_road(c: &mut Checker, r: &RoadSpec) -> f64 {
    c.size("road.width".into(), r.width, MAX_ROAD_WIDTH);
    c.within("road.curb_height".into(), r.curb_height, 0.0, MAX_CURB_HEIGHT);
    c.within("road.sidewalk_width".into(), r.sidewalk_width, 0.0, MAX_SIDEWALK_WIDTH);
    if !(1..=MAX_LANES).contains(&r.lanes) {
        c.fail("road.lanes", format!("must be in [1, {MAX_LANES}], got {}", r.lanes));
    }
    if r.pieces.is_empty() {
        c.fail("road.pieces", "needs at least one piece");
    }
    let road_length = r.pieces.iter().enumerate().map(|(i, p)| check_piece(c, i, p, r)).sum();
    if road_length > MAX_ROAD_LENGTH {
        c.fail("road.pieces", format!("the road is {road_length:.0} m long; at most {MAX_ROAD_LENGTH} m"));
    }
    road_length
}

/// One piece of the road; returns its length (m).
fn check_piece(c: &mut Checker, i: usize, p: &PieceSpec, r: &RoadSpec) -> f64 {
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
            l
        }
        PieceSpec::Straight(StraightSpec::Graded(GradedStraight { length, grade })) => {
            check_grade(c, "straight", grade);
            c.positive(format!("road.pieces[{i}].straight.length"), length);
            length
        }
        PieceSpec::Arc { radius, angle_deg, grade } => {
            check_grade(c, "arc", grade);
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
            radius * angle_deg.abs().to_radians()
        }
    }
}

/// The ego's start, speed, time limit and lane, and that its drive fits the road.
fn check_ego(c: &mut Checker, e: &EgoSpec, r: &RoadSpec, road_length: f64) {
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
}

/// The traffic: how many, and each vehicle's start, size, lane and speed.
fn check_traffic(c: &mut Checker, traffic: &[TrafficSpec], r: &RoadSpec, road_length: f64) {
    if traffic.len() > MAX_TRAFFIC {
        c.fail("traffic", format!("{} vehicles; at most {MAX_TRAFFIC}", traffic.len()));
    }
    let (first_s, last_s) = (-OBJECT_MARGIN, road_length + OBJECT_MARGIN);
    for (i, t) in traffic.iter().enumerate() {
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
        check_speed(c, &f, t);
    }
}

/// A vehicle's constant speed or its speed profile, exactly one of them.
fn check_speed(c: &mut Checker, f: &str, t: &TrafficSpec) {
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

/// The sensor's overrides, each within what a lidar could be.
fn check_sensor(c: &mut Checker, s: &SensorOverrides) {
    let opt = |c: &mut Checker, name: &str, v: Option<f64>, lo: f64, hi: f64| {
        if let Some(v) = v {
            if !(v.is_finite() && v >= lo && v <= hi) {
                c.fail(format!("sensor.{name}"), format!("must be in [{lo}, {hi}], got {v}"));
            }
        }
    };
    opt(c, "range_noise_sigma", s.range_noise_sigma, 0.0, 1.0);
    opt(c, "dropout_probability", s.dropout_probability, 0.0, 1.0);
    opt(c, "beam_divergence", s.beam_divergence, 0.0, 0.05);
    opt(c, "detection_range", s.detection_range, 1.0, 1e6);
    opt(c, "max_range", s.max_range, 1.0, 300.0);
    opt(c, "min_range", s.min_range, 0.0, 10.0);
    opt(c, "mount_height", s.mount_height, 0.5, 5.0);
}

/// A scene of a study has the variable the study reads from it.
fn check_ablation(c: &mut Checker, spec: &SceneSpec) {
    match spec.ablation {
        None => {}
        Some(Ablation::PoleSpacing) => {
            let spacings: Vec<f64> = spec.pole_row_spacings().collect();
            if spacings.is_empty() || spacings.iter().any(|&s| s != spacings[0]) {
                c.fail(
                    "ablation",
                    format!("`pole_spacing` needs rows of poles of one spacing (their spacing is the study's variable); the scene's pole rows have spacings {spacings:?}"),
                );
            }
        }
    }
}
