//! The bad-input table (docs/bad-input.md, the bad-input work): kinds of bad input a
//! user can give (scene files, command-line arguments, model files,
//! datasets, output paths), each run through the binary. Every one must
//! fail with a non-zero status, no panic, and a message naming what is
//! wrong; the table of (case, command, message) must be what
//! docs/bad-input.md says. `DRBENCH_BLESS=1` rewrites the document from the
//! messages.

mod common;

use std::fs;
use std::path::Path;
use std::process::Command;

use common::{root, BIN};
use ranker::dataset::{FORMAT, IMAGES, MANIFEST};
use ranker::{Manifest, Sample};

/// One bad input: what it is, the files it needs (path, bytes) and the
/// arguments; `expect` are parts the message must contain.
struct Case {
    case: &'static str,
    files: Vec<(&'static str, Vec<u8>)>,
    args: Vec<&'static str>,
    expect: Vec<&'static str>,
}

fn case(
    case: &'static str,
    files: Vec<(&'static str, Vec<u8>)>,
    args: &[&'static str],
    expect: &[&'static str],
) -> Case {
    Case { case, files, args: args.to_vec(), expect: expect.to_vec() }
}

/// The short test scene with `from` replaced by `to` (which must be there).
fn scene_with(from: &str, to: &str) -> Vec<u8> {
    let text = fs::read_to_string(root().join("tests/scenes/short_poles.yaml")).unwrap();
    assert!(text.contains(from), "{from}");
    text.replacen(from, to, 1).into_bytes()
}

fn good_scene() -> Vec<u8> {
    fs::read(root().join("tests/scenes/short_poles.yaml")).unwrap()
}

fn manifest(samples: usize, drift: f64) -> Vec<u8> {
    let sample = |i: usize| Sample {
        scene: "s".into(),
        offset_m: i as f64,
        seed: 0,
        station: 0,
        s_m: 10.0,
        drift_m: drift,
        drift_rate: None,
        error_xy_m: None,
        edges: None,
    };
    let m = Manifest {
        format: FORMAT.into(),
        rows: 16,
        columns: 1800,
        r_max_m: 100.0,
        horizon_m: 20.0,
        station_spacing_m: 10.0,
        offsets_m: vec![0.0],
        command: "test".into(),
        shard: None,
        near_traffic_dropped: None,
        samples: (0..samples).map(sample).collect(),
    };
    serde_json::to_vec(&m).unwrap()
}

/// A dataset of two blank images in `data/`, and `ranks` as `r.ranks`.
fn two_images_and_ranks(ranks: &[u8]) -> Vec<(&'static str, Vec<u8>)> {
    vec![
        ("data/manifest.json", manifest(2, 0.1)),
        ("data/images.bin", vec![0; 2 * 16 * 1800 * 2]),
        ("data/classes.bin", vec![0; 2 * 16 * 1800]),
        ("r.ranks", ranks.to_vec()),
    ]
}

/// The dataset of `two_images_and_ranks` (the same scene) in `other/`, made
/// with another horizon if `horizon_m` is not its 20 m.
fn other_dataset(horizon_m: f64) -> Vec<(&'static str, Vec<u8>)> {
    let mut m: Manifest = serde_json::from_slice(&manifest(2, 0.1)).unwrap();
    m.horizon_m = horizon_m;
    vec![
        ("other/manifest.json", serde_json::to_vec(&m).unwrap()),
        ("other/images.bin", vec![0; 2 * 16 * 1800 * 2]),
        ("other/classes.bin", vec![0; 2 * 16 * 1800]),
    ]
}

fn cases() -> Vec<Case> {
    let scene = |b: Vec<u8>| vec![("bad.yaml", b)];
    let validate = ["validate", "bad.yaml"];
    let run_ours = ["run", "good.yaml", "--agents", "ours", "--model", "bad.bpk", "--out", "out"];
    let good = || ("good.yaml", good_scene());
    vec![
        case("scene file missing", vec![], &["validate", "missing.yaml"], &["missing.yaml", "cannot read"]),
        case("scene not UTF-8", scene(vec![0xff, 0xfe, 0x00, 0x12]), &validate, &["bad.yaml"]),
        case("scene not YAML", scene(b"road: [1, 2\n".to_vec()), &validate, &["bad.yaml"]),
        case("unknown key", scene(scene_with("seed:", "colour: red\nseed:")), &validate, &["bad.yaml", "colour"]),
        case(
            "required key missing",
            scene(scene_with("  run_length: 30\n", "")),
            &validate,
            &["bad.yaml", "run_length"],
        ),
        case("wrong type", scene(scene_with("lanes: 4", "lanes: two")), &validate, &["bad.yaml", "road.lanes"]),
        case(
            "duplicate key",
            scene(scene_with("seed:", "seed: 1\nseed:")),
            &validate,
            &["bad.yaml", "duplicate field `seed`"],
        ),
        case("NaN", scene(scene_with("width: 14", "width: .nan")), &validate, &["bad.yaml", "road.width"]),
        case(
            "negative size",
            scene(scene_with("pole: {}", "pole: { radius: -1 }")),
            &validate,
            &["bad.yaml", "pole.radius"],
        ),
        case(
            "ablation scene without one pole spacing",
            scene(
                String::from_utf8(scene_with("  - tree: {}", "  - pole: {}"))
                    .unwrap()
                    .replacen("seed:", "ablation: pole_spacing\nseed:", 1)
                    .into_bytes(),
            ),
            &validate,
            &["bad.yaml", "ablation", "[6.0, 7.0]"],
        ),
        case(
            "road of 1e9 m",
            scene(scene_with("straight: 60", "straight: 999999999")),
            &validate,
            &["bad.yaml", "road.pieces"],
        ),
        case(
            "sidewalk 100 km wide",
            scene(scene_with("  pieces:", "  sidewalk_width: 100000\n  pieces:")),
            &validate,
            &["road.sidewalk_width"],
        ),
        case(
            "grade of 50%",
            scene(scene_with("straight: 60", "straight: { length: 60, grade: 0.5 }")),
            &validate,
            &["grade"],
        ),
        case(
            "arc tighter than the road",
            scene(scene_with("straight: 60", "arc: { radius: 2, angle_deg: 90 }")),
            &validate,
            &["arc.radius"],
        ),
        case(
            "run past the road's end",
            scene(scene_with("run_length: 30", "run_length: 300")),
            &validate,
            &["ego.run_length"],
        ),
        case(
            "crawling ego (v_des 1e-300)",
            scene(scene_with("run_length:", "v_des: 1e-300\n  run_length:")),
            &validate,
            &["ego.v_des"],
        ),
        case("row spacing 0.0001 m", scene(scene_with("spacing: 6", "spacing: 0.0001")), &validate, &["row.spacing"]),
        case("row ending at 1e308 m", scene(scene_with("end: 58", "end: 1e308")), &validate, &["row.end"]),
        case(
            "object on the road",
            scene(scene_with("offset: 7.8", "offset: 2.0")),
            &validate,
            &["objects[0]", "stands on the road"],
        ),
        case("pole 1e6 m tall", scene(scene_with("pole: {}", "pole: { height: 1e6 }")), &validate, &["pole.height"]),
        case(
            "façade's windows wider than their bay",
            scene(scene_with(
                "  - pole: {}\n    row: { side: left, offset: 7.8, start: 2, end: 58, spacing: 6, jitter: 0.5 }",
                "  - building: { length: 20, facade: { window_width: 3, window_spacing: 2.5 } }\n    at: { s: 5, d: 9 }",
            )),
            &validate,
            &["building.facade.window_width"],
        ),
        case(
            "door taller than the ground storey's windows",
            scene(scene_with(
                "  - pole: {}\n    row: { side: left, offset: 7.8, start: 2, end: 58, spacing: 6, jitter: 0.5 }",
                "  - building: { length: 20, facade: { door_height: 2.6 } }\n    at: { s: 5, d: 9 }",
            )),
            &validate,
            &["building.facade.door_height", "window heads (2.25 m)"],
        ),
        case(
            "parked cars filling 150% of their places",
            scene(scene_with(
                "  - pole: {}\n    row: { side: left, offset: 7.8, start: 2, end: 58, spacing: 6, jitter: 0.5 }",
                "  - parked_car: { occupancy: 1.5 }\n    row: { side: left, offset: 8.1, start: 2, end: 58, spacing: 6 }",
            )),
            &validate,
            &["parked_car.occupancy"],
        ),
        case("a scene named as a run's own directory", scene(scene_with("seed:", "name: plots\nseed:")), &validate, &["name"]),
        case("name with a path", scene(scene_with("seed:", "name: ../../etc\nseed:")), &validate, &["name"]),
        case(
            "sensor range 1e9 m",
            scene(scene_with("traffic:", "sensor: { max_range: 1e9 }\ntraffic:")),
            &validate,
            &["sensor.max_range"],
        ),
        case("--seeds 0", vec![good()], &["run", "good.yaml", "--seeds", "0", "--out", "out"], &["--seeds"]),
        case("unknown agent", vec![good()], &["run", "good.yaml", "--agents", "nope", "--out", "out"], &["nope"]),
        case(
            "--agent-cmd without a name",
            vec![good()],
            &["run", "good.yaml", "--agent-cmd", "python3 mine.py", "--out", "out"],
            &["--agent-cmd", "NAME=COMMAND"],
        ),
        case(
            "--agent-cmd with a path for a name",
            vec![good()],
            &["run", "good.yaml", "--agent-cmd", "../x=python3 mine.py", "--out", "out"],
            &["--agent-cmd", "../x"],
        ),
        case(
            "--agent-cmd named like a built-in",
            vec![good()],
            &["run", "good.yaml", "--agent-cmd", "vc=python3 mine.py", "--out", "out"],
            &["--agent-cmd", "built-in"],
        ),
        case(
            "--agent-timeout 0",
            vec![good()],
            &["run", "good.yaml", "--agent-timeout", "0", "--out", "out"],
            &["--agent-timeout", "positive number of seconds"],
        ),
        case("--shard 3/2", vec![good()], &["run", "good.yaml", "--shard", "3/2", "--out", "out"], &["3/2"]),
        case(
            "--episode-timeout nan",
            vec![good()],
            &["run", "good.yaml", "--episode-timeout", "nan", "--out", "out"],
            &["positive number of seconds"],
        ),
        case("--jobs with letters", vec![good()], &["run", "good.yaml", "--jobs", "two", "--out", "out"], &["--jobs"]),
        case(
            "--lateral-jitter -0.1",
            vec![good()],
            &["dataset", "good.yaml", "--lateral-jitter=-0.1", "--out", "data"],
            &["--lateral-jitter", "non-negative"],
        ),
        case(
            "--lateral-jitter off the road",
            vec![good()],
            &["dataset", "good.yaml", "--lateral-jitter", "3", "--out", "data"],
            &["--lateral-jitter 3 m", "off the road"],
        ),
        case(
            "dataset of a billion seeds",
            vec![good()],
            &["dataset", "good.yaml", "--seeds", "1000000000", "--out", "data"],
            &["--seeds 1000000000", "at most 1000000"],
        ),
        case(
            "dataset --shard 5/4",
            vec![good()],
            &["dataset", "good.yaml", "--shard", "5/4", "--out", "data"],
            &["5/4", "1 <= K <= N"],
        ),
        case(
            "dataset seeds past 2^64",
            vec![good()],
            &["dataset", "good.yaml", "--first-seed", "18446744073709551615", "--seeds", "2", "--out", "data"],
            &["--first-seed", "past 2^64"],
        ),
        case("model file missing", vec![good()], &run_ours, &["bad.bpk"]),
        case("model file empty", vec![good(), ("bad.bpk", vec![])], &run_ours, &["bad.bpk"]),
        case(
            "model file of random bytes",
            vec![good(), ("bad.bpk", (0..4096u32).map(|i| (i.wrapping_mul(2_654_435_761) >> 24) as u8).collect())],
            &run_ours,
            &["bad.bpk"],
        ),
        case("model file that is a scene", vec![good(), ("bad.bpk", good_scene())], &run_ours, &["bad.bpk"]),
        case("dataset missing", vec![], &["train", "nodata", "--out", "m.bpk"], &["nodata", "manifest.json"]),
        case("dataset-stats of no dataset", vec![], &["dataset-stats", "nodata"], &["nodata", "manifest.json"]),
        case(
            "dataset manifest not JSON",
            vec![("data/manifest.json", b"{ samples".to_vec())],
            &["train", "data", "--out", "m.bpk"],
            &["manifest.json"],
        ),
        case(
            "dataset label null (NaN in JSON)",
            vec![("data/manifest.json", manifest(1, f64::NAN))],
            &["train", "data", "--out", "m.bpk"],
            &["manifest.json"],
        ),
        case(
            "dataset images too short",
            vec![("data/manifest.json", manifest(2, 0.1)), ("data/images.bin", vec![0; 100])],
            &["train", "data", "--out", "m.bpk"],
            &["images.bin", "bytes"],
        ),
        case(
            "datasets to merge with other horizons",
            [two_images_and_ranks(b""), other_dataset(15.0)].concat(),
            &["dataset-merge", "data", "other", "--out", "merged"],
            &["other/manifest.json", "horizon_m is 15", "data's is 20"],
        ),
        case(
            "a scene in both datasets to merge",
            [two_images_and_ranks(b""), other_dataset(20.0)].concat(),
            &["dataset-merge", "data", "other", "--out", "merged"],
            &["other/manifest.json", "scene s is in data too"],
        ),
        case(
            "merge written over its input",
            [two_images_and_ranks(b""), other_dataset(20.0)].concat(),
            &["dataset-merge", "data", "other", "--out", "data"],
            &["--out data", "one of the datasets"],
        ),
        case(
            "ranks file of the wrong length",
            two_images_and_ranks(b"0.5\n"),
            &["explain", "data", "--against-ranks", "r.ranks", "--out", "pics"],
            &["r.ranks", "1 ranks", "2 images"],
        ),
        case(
            "ranks file with NaN",
            two_images_and_ranks(b"0.5\nNaN\n"),
            &["explain", "data", "--against-ranks", "r.ranks", "--out", "pics"],
            &["r.ranks", "line 2"],
        ),
        case(
            "--out is a file",
            vec![good(), ("out", b"x".to_vec())],
            &["run", "good.yaml", "--agents", "vc", "--out", "out"],
            &["out"],
        ),
        case(
            "scenes generate --n 0",
            vec![],
            &["scenes", "generate", "--n", "0", "--seed", "1", "--out", "gen"],
            &["--n"],
        ),
        case(
            "scenes generate with an unknown frontage",
            vec![],
            &["scenes", "generate", "--n", "2", "--seed", "1", "--frontages", "open,lawn", "--out", "gen"],
            &["--frontages", "lawn"],
        ),
        case(
            "scenes generate into a file",
            vec![("gen", b"x".to_vec())],
            &["scenes", "generate", "--n", "2", "--seed", "1", "--out", "gen"],
            &["gen", "cannot create"],
        ),
        case(
            "reference file missing",
            vec![good()],
            &["run", "good.yaml", "--reference", "oracle-offset=nope.json", "--out", "out"],
            &["nope.json", "--reference oracle-offset"],
        ),
        case(
            "reference file not an oracle file",
            vec![good(), ("o.json", b"{\"kind\": \"per_scene\"}".to_vec())],
            &["run", "good.yaml", "--reference", "oracle-offset=o.json", "--out", "out"],
            &["o.json", "not an oracle file", "missing field"],
        ),
        case(
            "reference without NAME=",
            vec![good()],
            &["run", "good.yaml", "--reference", "o.json", "--out", "out"],
            &["--reference", "NAME=FILE"],
        ),
        case(
            "oracle with an offset that is NaN",
            vec![good()],
            &["oracle", "good.yaml", "--offsets=0,NaN", "--out", "o.json"],
            &["--offsets", "finite"],
        ),
        case(
            "oracle with offsets that fit no road",
            vec![good()],
            &["oracle", "good.yaml", "--offsets=9,-9", "--out", "o.json"],
            &["--offsets", "good.yaml"],
        ),
        case(
            "oracle for one offset that fits no road",
            vec![good()],
            &["oracle", "good.yaml", "--offsets=9", "--one-for-all", "--out", "o.json"],
            &["--one-for-all", "no offset"],
        ),
        case("report of a directory without runs", vec![("empty/.keep", vec![])], &["report", "empty"], &["empty"]),
        case("compare with a missing run", vec![("empty/.keep", vec![])], &["compare", "empty", "nope"], &["nope"]),
        case(
            "compare of runs with no episode in common",
            vec![("a/.keep", vec![]), ("b/.keep", vec![])],
            &["compare", "a", "b"],
            &["a and b share no finished episode"],
        ),
    ]
}

/// The message as the table shows it: one line, the test's directory removed.
fn shown(stderr: &str, dir: &Path) -> String {
    let text = stderr.trim().replace(&format!("{}/", dir.display()), "").replace(&dir.display().to_string(), ".");
    text.lines().map(str::trim).filter(|l| !l.is_empty()).collect::<Vec<_>>().join(" <br> ").replace('|', "\\|")
}

#[test]
fn bad_input_gets_a_clear_error_as_the_table_says() {
    assert!(MANIFEST == "manifest.json" && IMAGES == "images.bin", "the cases name these files");
    let mut table = String::from("| case | command | message |\n|---|---|---|\n");
    let mut problems = Vec::new();
    for (i, c) in cases().into_iter().enumerate() {
        let dir = std::env::temp_dir().join(format!("drbench-bad-input-{}-{i}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        for (path, bytes) in &c.files {
            let path = dir.join(path);
            fs::create_dir_all(path.parent().unwrap()).unwrap();
            fs::write(path, bytes).unwrap();
        }
        let out = Command::new(BIN).args(&c.args).current_dir(&dir).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        let message = shown(&err, &dir);
        if out.status.success() || err.contains("panicked") || !c.expect.iter().all(|e| err.contains(e)) {
            problems.push(format!("{}: status {}, expected {:?} in:\n{err}", c.case, out.status, c.expect));
        }
        // Arguments with spaces quoted, as a shell needs them.
        let args: Vec<String> =
            c.args.iter().map(|a| if a.contains(' ') { format!("\"{a}\"") } else { a.to_string() }).collect();
        table.push_str(&format!("| {} | `drbench {}` | {message} |\n", c.case, args.join(" ")));
        let _ = fs::remove_dir_all(&dir);
    }
    assert!(problems.is_empty(), "{}", problems.join("\n\n"));
    let doc_path = root().join("docs/bad-input.md");
    let doc = fs::read_to_string(&doc_path).unwrap_or_default();
    let (head, _) = doc.split_once("| case |").unwrap_or((&doc, ""));
    let expected = format!("{head}{table}");
    if std::env::var_os("DRBENCH_BLESS").is_some() {
        fs::write(&doc_path, &expected).unwrap();
    } else {
        assert!(
            doc == expected,
            "docs/bad-input.md is not what the binary says; DRBENCH_BLESS=1 rewrites it:\n{table}"
        );
    }
}
