//! Malformed and impossible scenes are refused with the file, the field,
//! where YAML gives one the line and column, and the problem.

use std::path::Path;

use sim::Scene;

const GOOD: &str = "\
seed: 1
road:
  width: 14
  lanes: 4
  pieces:
    - straight: 100
ego:
  lane: 1
  run_length: 80
objects:
  - pole: { radius: 0.15 }
    at: { s: 20, d: 7.8 }
";

fn error_of(yaml: &str) -> String {
    match Scene::from_yaml(yaml, Path::new("scenes/broken.yaml")) {
        Ok(_) => panic!("accepted:\n{yaml}"),
        Err(e) => e.to_string(),
    }
}

fn assert_mentions(msg: &str, parts: &[&str]) {
    assert!(msg.starts_with("scenes/broken.yaml: "), "no file name in: {msg}");
    for p in parts {
        assert!(msg.contains(p), "`{p}` missing from: {msg}");
    }
}

#[test]
fn the_good_scene_loads() {
    let s = Scene::from_yaml(GOOD, Path::new("scenes/good.yaml")).unwrap();
    assert_eq!(s.name, "good");
    assert_eq!(s.road.length(), 100.0);
}

#[test]
fn unknown_key_names_line_and_column() {
    let msg = error_of(&GOOD.replace("radius: 0.15", "radius: 0.15, colour: red"));
    assert_mentions(&msg, &["objects[0].pole", "unknown field `colour`", "line 11 column"]);
}

#[test]
fn yaml_syntax_error_names_line() {
    let msg = error_of(&GOOD.replace("lanes: 4", "lanes: [4"));
    assert_mentions(&msg, &["line "]);
}

#[test]
fn wrong_type_and_missing_field() {
    assert_mentions(
        &error_of(&GOOD.replace("width: 14", "width: wide")),
        &["road.width", "invalid type", "line 3 column"],
    );
    assert_mentions(&error_of(&GOOD.replace("  run_length: 80\n", "")), &["ego", "missing field `run_length`"]);
}

#[test]
fn negative_size() {
    assert_mentions(
        &error_of(&GOOD.replace("radius: 0.15", "radius: -0.2")),
        &["objects[0].pole.radius", "must be in (0, 1000]", "-0.2"],
    );
}

#[test]
fn not_a_number() {
    assert_mentions(&error_of(&GOOD.replace("s: 20", "s: .nan")), &["objects[0].at.s", "finite"]);
    assert_mentions(&error_of(&GOOD.replace("run_length: 80", "run_length: .inf")), &["ego.run_length", "finite"]);
}

#[test]
fn object_on_the_road() {
    assert_mentions(&error_of(&GOOD.replace("d: 7.8", "d: 3.0")), &["objects[0]", "stands on the road"]);
    let row = GOOD.replace("at: { s: 20, d: 7.8 }", "row: { side: right, offset: 6.5, start: 0, end: 90, spacing: 5 }");
    assert_mentions(&error_of(&row), &["objects[0]", "stands on the road"]);
}

#[test]
fn run_length_past_the_road_end() {
    assert_mentions(
        &error_of(&GOOD.replace("run_length: 80", "run_length: 120")),
        &["ego.run_length", "past the road's end"],
    );
}

#[test]
fn every_problem_is_reported_at_once() {
    let yaml = GOOD
        .replace("radius: 0.15", "radius: -1")
        .replace("run_length: 80", "run_length: 500")
        .replace("lane: 1", "lane: 7");
    let msg = error_of(&yaml);
    assert_mentions(&msg, &["objects[0].pole.radius", "ego.run_length", "ego.lane", "lane 7 does not exist"]);
}

#[test]
fn shape_and_placement_must_be_single() {
    let two = GOOD.replace("  - pole: { radius: 0.15 }\n", "  - pole: { radius: 0.15 }\n    tree: {}\n");
    assert_mentions(&error_of(&two), &["objects[0]", "exactly one of pole, tree"]);
    let none = GOOD.replace("    at: { s: 20, d: 7.8 }\n", "");
    assert_mentions(&error_of(&none), &["objects[0]", "exactly one of `at`"]);
}

#[test]
fn impossible_road_and_traffic() {
    let tight = GOOD.replace("    - straight: 100\n", "    - straight: 100\n    - arc: { radius: 5, angle_deg: 90 }\n");
    assert_mentions(&error_of(&tight), &["road.pieces[1].arc.radius", "tighter"]);
    let traffic = format!("{GOOD}traffic:\n  - {{ lane: 1, start_s: 30, speed: 2, profile: [ {{ t: 0, v: 1 }} ] }}\n");
    assert_mentions(&error_of(&traffic), &["traffic[0]", "exactly one of `speed` and `profile`"]);
    let backwards =
        format!("{GOOD}traffic:\n  - {{ lane: 1, start_s: 30, profile: [ {{ t: 5, v: 1 }}, {{ t: 2, v: 1 }} ] }}\n");
    assert_mentions(&error_of(&backwards), &["traffic[0].profile[1].t", "increase"]);
}

#[test]
fn missing_file_is_named() {
    let e = Scene::load(Path::new("scenes/does_not_exist.yaml")).unwrap_err().to_string();
    assert!(e.contains("scenes/does_not_exist.yaml") && e.contains("cannot read"), "{e}");
}

#[test]
fn trees_and_hedges_are_checked_field_by_field() {
    let tree = GOOD.replace("pole: { radius: 0.15 }", "tree: { trunk_height: 0.8, radius_jitter: 1.5 }");
    assert_mentions(
        &error_of(&tree),
        &["objects[0].tree.trunk_height_jitter", "must leave 0.3 m of trunk", "objects[0].tree.radius_jitter"],
    );
    let hedge = GOOD.replace("pole: { radius: 0.15 }", "hedge: { depth: -1, foliage_density: .nan }");
    assert_mentions(&error_of(&hedge), &["objects[0].hedge.depth", "objects[0].hedge.foliage_density"]);
    // Two shapes at once are refused, hedges included.
    let both = GOOD.replace("pole: { radius: 0.15 }", "pole: {}\n    hedge: {}");
    assert_mentions(
        &error_of(&both),
        &["objects[0]", "exactly one of pole, tree, wall, building, platform, sign, hedge"],
    );
}

#[test]
fn a_grade_is_read_and_checked() {
    let graded = GOOD.replace("- straight: 100", "- straight: { length: 100, grade: 0.04 }");
    let s = Scene::from_yaml(&graded, Path::new("scenes/graded.yaml")).unwrap();
    assert!((s.road.height(50.0) - 2.0).abs() < 1e-6, "{}", s.road.height(50.0));
    assert_mentions(
        &error_of(&GOOD.replace("- straight: 100", "- straight: { length: 100, grade: 0.4 }")),
        &["road.pieces[0].straight.grade", "+-0.15", "0.4"],
    );
    assert_mentions(
        &error_of(&GOOD.replace("- straight: 100", "- straight: { length: 100, grade: .nan }")),
        &["road.pieces[0].straight.grade", "NaN"],
    );
    // A misspelt key of the long form is not silently read as a level piece.
    assert_mentions(
        &error_of(&GOOD.replace("- straight: 100", "- straight: { length: 100, grad: 0.04 }")),
        &["road.pieces[0].straight", "unknown field `grad`"],
    );
}

#[test]
fn absurd_sizes_are_refused_at_once_with_the_limit() {
    assert_mentions(
        &error_of(&GOOD.replace("- straight: 100", "- straight: 999999999")),
        &["road.pieces", "999999999 m long", "at most 20000 m"],
    );
    let row = |r: &str| GOOD.replace("at: { s: 20, d: 7.8 }", &format!("row: {{ side: left, offset: 7.8, {r} }}"));
    assert_mentions(
        &error_of(&row("start: 0, end: 90, spacing: 0.0001")),
        &["objects[0].row.spacing", "overlap", "0.0001"],
    );
    assert_mentions(
        &error_of(&row("start: 0, end: 90, spacing: 0.5, jitter: 0.2")),
        &["objects[0].row.spacing", "overlap"],
    );
    assert_mentions(
        &error_of(&row("start: -1e308, end: 90, spacing: 5")),
        &["objects[0].row.start", "-1e308 m is beyond the road"],
    );
    assert_mentions(&error_of(&GOOD.replace("s: 20", "s: 1e308")), &["objects[0].at.s", "1e308 m is beyond the road"]);
    assert_mentions(
        &error_of(&GOOD.replace("pole: { radius: 0.15 }", "wall: { length: 1e9, height: 3 }")),
        &["objects[0].wall.length", "runs beyond the road"],
    );
    // Two rows of a pole a metre along 19 km: each row is fine, together too many.
    let long = GOOD.replace("- straight: 100", "- straight: 19000").replace(
        "  - pole: { radius: 0.15 }\n    at: { s: 20, d: 7.8 }\n",
        "  - pole: {}\n    row: { side: left, offset: 7.8, start: 0, end: 18900, spacing: 1 }\n  - pole: {}\n    row: { side: right, offset: 7.8, start: 0, end: 18900, spacing: 1 }\n",
    );
    assert_mentions(&error_of(&long), &["objects: the rows expand to 37802 objects", "at most 20000"]);
}

#[test]
fn facades_are_checked_field_by_field() {
    let building = |facade: &str| {
        GOOD.replace(
            "pole: { radius: 0.15 }",
            &format!("building: {{ length: 20, depth: 10, height: 9, facade: {facade} }}"),
        )
        .replace("d: 7.8", "d: 8")
    };
    assert_mentions(
        &error_of(&building("{ window_width: 3, window_height: .nan, balconies: 2 }")),
        &[
            "objects[0].building.facade.window_width",
            "must be smaller than window_spacing",
            "objects[0].building.facade.window_height",
            "objects[0].building.facade.balconies",
        ],
    );
    assert_mentions(
        &error_of(&building("{ door_width: 2.5, door_height: 2.3, door_every: -1 }")),
        &["objects[0].building.facade.door_every"],
    );
    assert_mentions(
        &error_of(&building("{ door_width: 2.5, door_height: 2.3 }")),
        &[
            "objects[0].building.facade.door_width",
            "must be smaller than window_spacing (2.5 m)",
            "objects[0].building.facade.door_height",
            "at most the ground storey's window heads (2.25 m), got 2.3",
        ],
    );
    // Balconies 1.2 m deep in front of a face at 8 m reach onto a 14 m road
    // from 7 m; without balconies the building stands clear.
    assert_mentions(&error_of(&building("{ balcony_depth: 1.5 }").replace("d: 8", "d: 8.2")), &["stands on the road"]);
    assert!(Scene::from_yaml(&building("{ balconies: 0, balcony_depth: 1.5 }"), Path::new("ok.yaml")).is_ok());
}

#[test]
fn street_clutter_is_checked_field_by_field() {
    let object = |yaml: &str| GOOD.replace("pole: { radius: 0.15 }", yaml).replace("d: 7.8", "d: 8.5");
    assert_mentions(
        &error_of(&object("parked_car: { width: -1, occupancy: 1.5 }")),
        &["objects[0].parked_car.width", "objects[0].parked_car.occupancy", "must be in [0, 1]"],
    );
    assert_mentions(
        &error_of(&object("fence: { length: 10, rails: 0, picket_spacing: 0.03 }")),
        &["objects[0].fence.rails", "must be from 1 to 10", "objects[0].fence.picket_spacing", "at least 0.04 m"],
    );
    assert_mentions(&error_of(&object("fence: { height: 2 }")), &["missing field `length`"]);
    assert_mentions(&error_of(&object("lamp: { height: 3 }")), &["objects[0].lamp.height", "at least 4.5 m"]);
    assert_mentions(
        &error_of(&object("bin: { radius: .nan }\n    bollard: {}")),
        &["give exactly one of", "parked_car, fence, lamp, bin, bollard, bush"],
    );
    assert_mentions(&error_of(&object("bush: { foliage_density: -2 }")), &["objects[0].bush.foliage_density"]);
    // A car 1.8 m wide centred 7.5 m out reaches onto the 14 m road.
    assert_mentions(&error_of(&object("parked_car: {}").replace("d: 8.5", "d: 7.5")), &["stands on the road"]);
    for ok in [
        "parked_car: {}",
        "fence: { length: 10, picket_spacing: 0.12 }",
        "lamp: {}",
        "bin: {}",
        "bollard: {}",
        "bush: {}",
    ] {
        if let Err(e) = Scene::from_yaml(&object(ok), Path::new("ok.yaml")) {
            panic!("{ok}: {e}");
        }
    }
}

#[test]
fn a_name_a_run_writes_beside_the_scenes_is_refused() {
    for name in ["kitti", "plots"] {
        assert_mentions(&error_of(&format!("name: {name}\n{GOOD}")), &["name:", "names a directory a run writes"]);
    }
    assert!(Scene::from_yaml(&format!("name: kitti2\n{GOOD}"), Path::new("ok.yaml")).is_ok());
}
