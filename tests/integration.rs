//! End-to-end tests of the drbench binary and of behaviour across crates.

use std::borrow::Cow;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use agents::{Action, Agent, AgentFault, Observation};
use drbench::episode::run_episode;
use sim::{Class, Control, Scene};

mod common;
use common::*;

/// The telemetry scalar `name` of one frame.
fn scalar(frame: &[(Cow<'static, str>, f64)], name: &str) -> f64 {
    frame.iter().find(|(n, _)| n == name).unwrap_or_else(|| panic!("no telemetry `{name}`")).1
}

/// Every file below `dir`, relative path -> bytes, leaving out wall-clock timings (timing.json, run.json).
fn tree(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if !["timing.json", "run.json"].contains(&p.file_name().unwrap().to_str().unwrap()) {
                out.push((p.strip_prefix(dir).unwrap().display().to_string(), fs::read(&p).unwrap()));
            }
        }
    }
    out.sort();
    out
}

#[test]
fn same_seed_gives_the_same_bytes_on_one_and_two_threads() {
    let scene = test_scene("short_poles.yaml");
    let (a, b) = (tmp_dir("jobs1"), tmp_dir("jobs2"));
    for (dir, jobs) in [(&a, "1"), (&b, "2")] {
        ok(&drbench(&[
            "run",
            scene.to_str().unwrap(),
            "--agents",
            "vc,ladfn,ours",
            "--seeds",
            "2",
            "--jobs",
            jobs,
            "--out",
            dir.to_str().unwrap(),
        ]));
    }
    let (ta, tb) = (tree(&a), tree(&b));
    let names: Vec<&str> = ta.iter().map(|(n, _)| n.as_str()).collect();
    for want in [
        "short_poles/vc-seed0/metrics.json",
        "short_poles/vc-seed1/groundtruth.tum",
        "short_poles/ours-seed1/odometry.tum",
        "short_poles/ladfn-seed0/odometry.csv",
        "short_poles/ladfn-seed0/telemetry.csv",
        "plots/paths_short_poles.png",
        "plots/ape_vs_drl.png",
        "summary.md",
        "summary.csv",
        "summary.json",
    ] {
        assert!(names.contains(&want), "{want} missing: {names:?}");
    }
    assert_eq!(ta.len(), tb.len());
    for ((na, ba), (nb, bb)) in ta.iter().zip(&tb) {
        assert_eq!(na, nb);
        assert!(ba == bb, "{na} differs between --jobs 1 and --jobs 2");
    }
}

#[test]
fn an_interrupted_run_resumes_without_redoing_finished_episodes() {
    let out = tmp_dir("resume");
    let scenes = [test_scene("short_poles.yaml"), test_scene("short_curve.yaml")];
    let args = |extra: &[&str]| -> Vec<String> {
        let mut v: Vec<String> = vec!["run".into()];
        v.extend(scenes.iter().map(|s| s.display().to_string()));
        v.extend(["--agents", "vc", "--seeds", "4", "--jobs", "1", "--out"].map(String::from));
        v.push(out.display().to_string());
        v.extend(extra.iter().map(|s| s.to_string()));
        v
    };
    let mut child = Command::new(BIN)
        .args(args(&[]))
        .current_dir(root())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // Interrupt as soon as the first episode is complete.
    let first = out.join("short_curve/vc-seed0/metrics.json");
    let start = Instant::now();
    while !first.exists() {
        assert!(start.elapsed() < Duration::from_secs(120), "no episode finished");
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let finished: Vec<PathBuf> =
        tree(&out).into_iter().map(|(n, _)| out.join(n)).filter(|p| p.ends_with("metrics.json")).collect();
    assert!(!finished.is_empty() && finished.len() < 8, "{} episodes finished before the kill", finished.len());
    let stamps: Vec<_> = finished.iter().map(|p| fs::metadata(p).unwrap().modified().unwrap()).collect();

    let stdout = ok(&Command::new(BIN).args(args(&[])).current_dir(root()).output().unwrap());
    assert!(
        stdout.contains(&format!("{} episodes run, {} already finished", 8 - finished.len(), finished.len())),
        "{stdout}"
    );
    for (p, t) in finished.iter().zip(stamps) {
        assert_eq!(fs::metadata(p).unwrap().modified().unwrap(), t, "{} was redone", p.display());
    }
    let csv = fs::read_to_string(out.join("summary.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 8, "{csv}");
    // No temporary file is left behind.
    assert!(tree(&out).iter().all(|(n, _)| !n.ends_with(".tmp")));
}

/// An interrupted `drbench dataset` keeps its finished drives: run again,
/// it drives only the others (and again one whose images were damaged),
/// and writes the same dataset as an uninterrupted run.
#[test]
fn an_interrupted_dataset_resumes_with_its_finished_drives() {
    let dir = tmp_dir("dataset-resume");
    let scene = test_scene("short_poles.yaml");
    let args = |out: &Path| -> Vec<String> {
        let mut v: Vec<String> = vec!["dataset".into(), scene.display().to_string()];
        v.extend(["--offsets=-5,-3,-1", "--seeds", "2", "--jobs", "1", "--out"].map(String::from));
        v.push(out.display().to_string());
        v
    };
    let whole = dir.join("whole");
    ok(&Command::new(BIN).args(args(&whole)).current_dir(root()).output().unwrap());
    assert!(!whole.join("drives").exists(), "the finished drives are removed once the dataset is written");

    let resumed = dir.join("resumed");
    let mut child = Command::new(BIN)
        .args(args(&resumed))
        .current_dir(root())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // Interrupt once two drives are complete (their record is written last).
    let records = || -> Vec<PathBuf> {
        let drives = fs::read_dir(resumed.join("drives")).into_iter().flatten().flatten();
        drives.map(|d| d.path().join("drive.json")).filter(|p| p.exists()).collect()
    };
    let start = Instant::now();
    while records().len() < 2 {
        assert!(start.elapsed() < Duration::from_secs(120), "no drive finished");
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let finished = records();
    assert!(finished.len() < 6 && !resumed.join("manifest.json").exists(), "{} drives finished", finished.len());
    // One finished drive loses its images: it is driven again.
    fs::write(finished[0].with_file_name("images.bin"), b"").unwrap();

    let stdout = ok(&Command::new(BIN).args(args(&resumed)).current_dir(root()).output().unwrap());
    assert!(stdout.contains(&format!("{} drives finished by an earlier run reused", finished.len() - 1)), "{stdout}");
    for file in ["images.bin", "classes.bin"] {
        assert!(fs::read(whole.join(file)).unwrap() == fs::read(resumed.join(file)).unwrap(), "{file} differs");
    }
    let samples = |d: &Path| {
        let m: serde_json::Value = serde_json::from_slice(&fs::read(d.join("manifest.json")).unwrap()).unwrap();
        (m["samples"].clone(), m["near_traffic_dropped"].clone())
    };
    assert_eq!(samples(&whole), samples(&resumed));
    assert!(!resumed.join("drives").exists());
}

/// A dataset made in shards merges into the one run's dataset: the same
/// images, classes and samples, whatever order the shards are given in; a
/// shard missing or given twice is refused.
#[test]
fn dataset_shards_merge_into_the_one_runs_dataset() {
    let dir = tmp_dir("dataset-shards");
    let scene = test_scene("short_poles.yaml");
    let make = |out: &Path, shard: Option<&str>| {
        let mut v: Vec<String> = vec!["dataset".into(), scene.display().to_string()];
        v.extend(["--offsets=-5,-3,-1", "--seeds", "2", "--first-seed", "100", "--jobs", "1"].map(String::from));
        if let Some(k) = shard {
            v.extend(["--shard".to_string(), k.to_string()]);
        }
        v.extend(["--out".to_string(), out.display().to_string()]);
        ok(&Command::new(BIN).args(v).current_dir(root()).output().unwrap());
    };
    let whole = dir.join("whole");
    make(&whole, None);
    // Six drives in four shards: two of two drives, two of one.
    let shards: Vec<PathBuf> = (1..=4).map(|k| dir.join(format!("shard{k}"))).collect();
    for (k, out) in shards.iter().enumerate() {
        make(out, Some(&format!("{}/4", k + 1)));
    }
    let manifest = |d: &Path| -> serde_json::Value {
        serde_json::from_slice(&fs::read(d.join("manifest.json")).unwrap()).unwrap()
    };
    // Shard 1 holds drives 0 and 4: seed 100 and seed 101.
    let seeds: std::collections::BTreeSet<u64> =
        manifest(&shards[0])["samples"].as_array().unwrap().iter().map(|s| s["seed"].as_u64().unwrap()).collect();
    assert_eq!(seeds, [100, 101].into());
    let merged = dir.join("merged");
    let order: Vec<&str> = [3, 0, 2, 1].iter().map(|&k| shards[k].to_str().unwrap()).collect();
    let mut args = vec!["dataset-merge"];
    args.extend(&order);
    args.extend(["--out", merged.to_str().unwrap()]);
    ok(&drbench(&args));
    for file in ["images.bin", "classes.bin"] {
        assert!(fs::read(whole.join(file)).unwrap() == fs::read(merged.join(file)).unwrap(), "{file} differs");
    }
    let (w, m) = (manifest(&whole), manifest(&merged));
    assert!(w["samples"] == m["samples"] && w["near_traffic_dropped"] == m["near_traffic_dropped"]);
    assert!(w["samples"].as_array().unwrap().iter().all(|s| s["seed"] == 100 || s["seed"] == 101));
    assert!(m.get("shard").is_none() && m["command"].as_str().unwrap().contains("--shard 1/4"), "{m:#}");
    // A shard missing, or one given twice.
    let refused = |dirs: &[&Path], expect: &str| {
        let mut args: Vec<&str> = vec!["dataset-merge"];
        args.extend(dirs.iter().map(|d| d.to_str().unwrap()));
        let out = dir.join("refused");
        args.extend(["--out", out.to_str().unwrap()]);
        let o = drbench(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success() && err.contains(expect) && !out.exists(), "{err}");
    };
    refused(&[&shards[0], &shards[1], &shards[2]], "shards 4/4 are missing");
    refused(&[&shards[0], &shards[1], &shards[2], &shards[2]], "is shard 3/4, as");
    refused(&[&shards[0], &whole], "is not a shard");
}

/// An installed binary needs no file of the repository: `ours` runs from
/// any directory on the model built into it; `--version` names the commit,
/// and an episode another build finished is run again.
#[test]
fn the_binary_runs_ours_anywhere_and_redoes_another_builds_episodes() {
    let dir = tmp_dir("anywhere");
    let scene = test_scene("short_poles.yaml");
    let run = |agent: &str, out: &str| {
        let args = ["run", scene.to_str().unwrap(), "--agents", agent, "--seeds", "1", "--out", out];
        ok(&Command::new(BIN).args(args).current_dir(&*dir).output().unwrap())
    };
    run("ours", "ours");
    let metrics = |path: PathBuf| -> serde_json::Value { serde_json::from_slice(&fs::read(path).unwrap()).unwrap() };
    let m = metrics(dir.join("ours/short_poles/ours-seed0/metrics.json"));
    let shipped = util::fnv1a(&fs::read(root().join("models/ranker.bpk")).unwrap());
    assert_eq!(m["model_hash"], format!("{shipped:016x}"));
    let version = ok(&drbench(&["--version"]));
    let commit = Command::new("git").args(["rev-parse", "--short=12", "HEAD"]).current_dir(root()).output().unwrap();
    let commit = String::from_utf8_lossy(&commit.stdout).trim().to_string();
    assert!(!commit.is_empty() && version.contains(&commit), "{version} does not name {commit}");
    assert_eq!(version.trim(), format!("drbench {}", m["drbench_version"].as_str().unwrap()));

    run("vc", "vc");
    let path = dir.join("vc/short_poles/vc-seed0/metrics.json");
    let mut m = metrics(path.clone());
    m["drbench_version"] = "0.1.0 (another build)".into();
    fs::write(&path, serde_json::to_vec(&m).unwrap()).unwrap();
    assert!(run("vc", "vc").contains("1 episodes run, 0 already finished"));
    assert!(run("vc", "vc").contains("0 episodes run, 1 already finished"));
}

#[test]
fn shards_merge_into_the_summary_of_the_whole_run() {
    let scene = test_scene("short_poles.yaml");
    let s = scene.to_str().unwrap();
    let (whole, s1, s2, merged) = (tmp_dir("whole"), tmp_dir("shard1"), tmp_dir("shard2"), tmp_dir("merged"));
    ok(&drbench(&["run", s, "--agents", "vc", "--seeds", "3", "--out", whole.to_str().unwrap()]));
    ok(&drbench(&["run", s, "--agents", "vc", "--seeds", "3", "--shard", "1/2", "--out", s1.to_str().unwrap()]));
    ok(&drbench(&["run", s, "--agents", "vc", "--seeds", "3", "--shard", "2/2", "--out", s2.to_str().unwrap()]));
    assert_eq!(fs::read_to_string(s1.join("summary.csv")).unwrap().lines().count(), 1 + 2);
    assert_eq!(fs::read_to_string(s2.join("summary.csv")).unwrap().lines().count(), 1 + 1);
    ok(&drbench(&["report", s1.to_str().unwrap(), s2.to_str().unwrap(), "--out", merged.to_str().unwrap()]));
    let report_files =
        ["summary.md", "summary.csv", "summary.json", "plots/paths_short_poles.png", "plots/ape_vs_drl.png"];
    for f in report_files {
        assert_eq!(fs::read(whole.join(f)).unwrap(), fs::read(merged.join(f)).unwrap(), "{f}");
    }
    // And the report rebuilt in place equals the one the run wrote.
    let before: Vec<Vec<u8>> = report_files.iter().map(|f| fs::read(whole.join(f)).unwrap()).collect();
    for f in report_files {
        fs::remove_file(whole.join(f)).unwrap();
    }
    ok(&drbench(&["report", whole.to_str().unwrap()]));
    for (f, b) in report_files.iter().zip(before) {
        assert_eq!(b, fs::read(whole.join(f)).unwrap(), "{f} rebuilt differs");
    }
    let bad = drbench(&["run", s, "--shard", "3/2", "--out", merged.to_str().unwrap()]);
    assert!(!bad.status.success() && String::from_utf8_lossy(&bad.stderr).contains("1 <= K <= N"));
}

/// `compare` pairs two runs' episodes by scene, agent and seed: a run against
/// itself changes nothing; a run whose drift is doubled changes it by +100%,
/// distinguishably; runs with no episode in common are an error.
#[test]
fn compare_measures_one_run_against_another_by_seed() {
    let scene = test_scene("short_poles.yaml");
    let (before, after) = (tmp_dir("compare_before"), tmp_dir("compare_after"));
    let b = before.to_str().unwrap();
    ok(&drbench(&["run", scene.to_str().unwrap(), "--agents", "vc", "--seeds", "3", "--out", b]));
    let same = ok(&drbench(&["compare", b, b]));
    assert!(same.contains("| short_poles | vc | 3 |") && same.contains("+0.0% [+0.0, +0.0] n.d."), "{same}");
    for seed in 0..3 {
        let (from, to) =
            (before.join(format!("short_poles/vc-seed{seed}")), after.join(format!("short_poles/vc-seed{seed}")));
        fs::create_dir_all(&to).unwrap();
        let mut m: serde_json::Value = serde_json::from_slice(&fs::read(from.join("metrics.json")).unwrap()).unwrap();
        let ape = m["ape_xy_m"]["mean"].as_f64().unwrap();
        m["ape_xy_m"]["mean"] = (2.0 * ape).into();
        fs::write(to.join("metrics.json"), serde_json::to_vec(&m).unwrap()).unwrap();
    }
    let json = ok(&drbench(&["compare", b, after.to_str().unwrap(), "--json"]));
    let rows: serde_json::Value = serde_json::from_str(&json).unwrap();
    let row = &rows.as_array().unwrap()[0];
    assert_eq!((row["scene"].as_str(), row["pairs"].as_u64()), (Some("short_poles"), Some(3)), "{json}");
    let change = &row["ape"];
    assert!((change["change_pct"].as_f64().unwrap() - 100.0).abs() < 1e-9, "{json}");
    assert!(change["ci95_pct"][0].as_f64().unwrap() > 99.9 && row["drl"]["change_pct"].as_f64() == Some(0.0), "{json}");
    let none = drbench(&["compare", b, tmp_dir("compare_empty").to_str().unwrap()]);
    assert!(!none.status.success() && String::from_utf8_lossy(&none.stderr).contains("share no finished episode"));
}

#[test]
fn rerun_log_is_written_and_readable() {
    let out = tmp_dir("rerun");
    // ladfn and ours, so the logs also carry the planner's paths, the edge
    // points, and the range image, GradCAM map and features.
    ok(&drbench(&[
        "run",
        test_scene("short_poles.yaml").to_str().unwrap(),
        "--agents",
        "ladfn,ours",
        "--rerun",
        "--seeds",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]));
    for agent in ["ladfn", "ours"] {
        let rrd = out.join(format!("short_poles/{agent}-seed0/episode.rrd"));
        let bytes = fs::read(&rrd).unwrap();
        assert_eq!(&bytes[..4], b"RRF2", "not an rrd file");
        assert!(bytes.len() > 100_000, "only {} bytes", bytes.len());
        // With the rerun CLI of the same version installed (.ci/run installs
        // it), the viewer's own loader must accept the file.
        if let Ok(v) = Command::new("rerun").args(["rrd", "verify", rrd.to_str().unwrap()]).output() {
            assert!(
                v.status.success(),
                "rerun rrd verify: {}{}",
                String::from_utf8_lossy(&v.stdout),
                String::from_utf8_lossy(&v.stderr)
            );
        } else if std::env::var_os("CI").is_some() {
            panic!("the rerun CLI is not installed");
        }
    }
}

#[test]
fn save_scans_writes_the_kitti_odometry_layout() {
    let out = tmp_dir("kitti");
    ok(&drbench(&[
        "run",
        test_scene("short_poles.yaml").to_str().unwrap(),
        "--agents",
        "vc",
        "--save-scans",
        "--seeds",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]));
    let ep = out.join("short_poles/vc-seed0");
    let kitti = ep.join("kitti");
    let frames = fs::read_to_string(ep.join("groundtruth.tum")).unwrap().lines().count();
    let bins = fs::read_dir(kitti.join("velodyne")).unwrap().count();
    assert_eq!(bins, frames, "one sweep per ground-truth pose");
    let poses = fs::read_to_string(kitti.join("poses.txt")).unwrap();
    assert_eq!(poses.lines().count(), frames);
    let first: Vec<f64> = poses.lines().next().unwrap().split(' ').map(|v| v.parse().unwrap()).collect();
    assert_eq!(first, vec![1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    // The last pose has come forward by the run length (x of the 3x4).
    let last: Vec<f64> = poses.lines().last().unwrap().split(' ').map(|v| v.parse().unwrap()).collect();
    assert!((last[3] - 30.0).abs() < 0.5, "{last:?}");
    // float32 x y z intensity, points in the sensor frame within range.
    let bin = fs::read(kitti.join("velodyne/000010.bin")).unwrap();
    assert!(bin.len().is_multiple_of(16) && bin.len() > 16 * 10_000, "{} bytes", bin.len());
    let f: Vec<f32> = bin.chunks(4).map(|c| f32::from_le_bytes(c.try_into().unwrap())).collect();
    assert!(f.chunks(4).all(|p| (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt() <= 100.0 && p[3] == 0.0));
    assert!(kitti.join("calib.txt").is_file() && kitti.join("times.txt").is_file());
    // The run's exports gathered as one KITTI dataset, a sequence per episode.
    let dataset = out.join("kitti");
    let index = fs::read_to_string(dataset.join("sequences.txt")).unwrap();
    assert_eq!(index, "00 short_poles vc 0\n01 short_poles vc 1\n");
    for (n, seed) in [("00", 0), ("01", 1)] {
        let episode = out.join(format!("short_poles/vc-seed{seed}/kitti"));
        let sequence = dataset.join(format!("sequences/{n}"));
        for file in ["poses.txt", "times.txt", "calib.txt", "velodyne/000010.bin"] {
            assert_eq!(fs::read(sequence.join(file)).unwrap(), fs::read(episode.join(file)).unwrap(), "{n}/{file}");
        }
        let poses = fs::read(dataset.join(format!("poses/{n}.txt"))).unwrap();
        assert_eq!(poses, fs::read(episode.join("poses.txt")).unwrap());
        let sweeps = |dir: &std::path::Path| fs::read_dir(dir.join("velodyne")).unwrap().count();
        assert_eq!(sweeps(&sequence), sweeps(&episode));
    }
    assert!(!out.join(".kitti.partial").exists());
}

#[test]
fn validate_refuses_a_bad_scene_with_a_clear_message() {
    let dir = tmp_dir("validate");
    let bad = dir.join("bad.yaml");
    let text = fs::read_to_string(test_scene("short_poles.yaml")).unwrap().replace("offset: 7.8", "offset: 2.0");
    fs::write(&bad, text).unwrap();
    let out = drbench(&["validate", test_scene("short_curve.yaml").to_str().unwrap(), bad.to_str().unwrap()]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.yaml") && err.contains("objects[0]") && err.contains("stands on the road"), "{err}");
    assert!(String::from_utf8_lossy(&out.stdout).contains("ok "));
    // `run` refuses it before running anything, and writes nothing.
    let run_dir = dir.join("run");
    let out = drbench(&["run", bad.to_str().unwrap(), "--out", run_dir.to_str().unwrap()]);
    assert!(!out.status.success() && !run_dir.exists());
    let out = drbench(&[
        "run",
        test_scene("short_poles.yaml").to_str().unwrap(),
        "--agents",
        "nope",
        "--out",
        run_dir.to_str().unwrap(),
    ]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown agent `nope`"));
}

#[test]
fn a_closed_standard_output_ends_a_command_quietly() {
    // As `drbench validate ... | head -0`: the reader is gone before the
    // first line is written. The command still does its work and ends with
    // success, without a panic (`println!`'s) on standard error.
    let scene = test_scene("short_poles.yaml");
    for args in
        [vec!["validate", scene.to_str().unwrap()], vec!["bench", "planner", "--samples", "64", "--cycles", "1"]]
    {
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let out = Command::new(BIN)
            .args(&args)
            .current_dir(root())
            .stdout(writer)
            .stderr(std::process::Stdio::piped())
            .output()
            .expect("run drbench");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success() && !err.contains("panicked"), "{args:?}: {:?}\n{err}", out.status);
    }
}

/// `drbench run` of vc on one seed of the short test scene into `out`.
fn run_short_vc(out: &Path, extra: &[&str]) -> Output {
    let scene = test_scene("short_poles.yaml");
    let mut args =
        vec!["run", scene.to_str().unwrap(), "--agents", "vc", "--seeds", "1", "--out", out.to_str().unwrap()];
    args.extend_from_slice(extra);
    drbench(&args)
}

/// An episode past its wall-time limit is stopped: the run fails naming the
/// episode and the limit, and leaves no metrics.json for it (it would count
/// as finished); a limit that is no positive number is refused.
#[test]
fn an_episode_past_its_timeout_fails_the_run_and_leaves_no_metrics() {
    let dir = tmp_dir("timeout");
    let scene = test_scene("short_poles.yaml");
    let out = run_short_vc(&dir, &["--episode-timeout", "1e-6"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("short_poles/vc-seed0") && err.contains("--episode-timeout"), "{err}");
    assert!(!dir.join("short_poles/vc-seed0/metrics.json").exists());
    for bad in ["0", "nan", "inf", "soon"] {
        let out = drbench(&["run", scene.to_str().unwrap(), "--episode-timeout", bad, "--out", dir.to_str().unwrap()]);
        assert!(String::from_utf8_lossy(&out.stderr).contains("positive number of seconds"), "{bad}");
    }
}

/// An episode whose files cannot be written (here a full disk: the temporary
/// file of one output is /dev/full) fails the run naming the file and the
/// OS error, and leaves no metrics.json (it would count as finished) nor
/// the temporary file.
#[test]
fn an_episode_that_cannot_write_fails_the_run_and_leaves_no_metrics() {
    for file in ["odometry.tum", "metrics.json"] {
        let dir = tmp_dir(&format!("full-{file}"));
        let episode = dir.join("short_poles/vc-seed0");
        fs::create_dir_all(&episode).unwrap();
        let tmp = episode.join(format!("{file}.tmp"));
        std::os::unix::fs::symlink("/dev/full", &tmp).unwrap();
        let out = run_short_vc(&dir, &[]);
        assert!(!out.status.success());
        let err = String::from_utf8_lossy(&out.stderr);
        // The message names the file the run was writing (its temporary twin is gone).
        let named = episode.join(file).display().to_string();
        assert!(err.contains(&named) && err.contains("No space left on device"), "{err}");
        assert!(!episode.join("metrics.json").exists() && !tmp.exists(), "{file}");
    }
}

/// Signed lateral error of the ground-truth path against the lane centre,
/// after the first `settle` metres.
fn lane_errors(scene: &Scene, poses: &[drbench::measure::drift::StampedPose], settle: f64) -> Vec<f64> {
    let lane = scene.road.lane_center(scene.spec.ego.lane);
    poses
        .iter()
        .filter_map(|p| {
            let (s, d) = scene.road.to_frenet(p.pose.translation.x, p.pose.translation.y);
            (s > scene.spec.ego.start_s + settle).then_some(d - lane)
        })
        .collect()
}

#[test]
fn stanley_holds_the_lane_centre_on_straight_and_curved_roads() {
    for (name, tol) in [("short_poles.yaml", 0.05), ("short_curve.yaml", 0.15)] {
        let scene = Scene::load(&test_scene(name)).unwrap();
        let mut agent = agents::by_name("vc", None).unwrap();
        let out = run_episode(&scene, agent.as_mut(), 0);
        assert!(
            out.metrics.finished && out.metrics.collisions == 0 && out.metrics.road_departures == 0,
            "{name}: {:?}",
            out.metrics
        );
        let errs = lane_errors(&scene, &out.groundtruth, 5.0);
        let worst = errs.iter().fold(0.0f64, |a, e| a.max(e.abs()));
        assert!(worst < tol, "{name}: lateral error up to {worst} m");
        assert!((out.metrics.mean_speed_mps - 3.0).abs() < 0.2, "{name}: speed {}", out.metrics.mean_speed_mps);
    }
}

/// Drives straight at 3 m/s whatever is ahead.
struct Rammer;
impl Agent for Rammer {
    fn name(&self) -> &str {
        "rammer"
    }
    fn reset(&mut self) {}
    fn act(&mut self, obs: &Observation) -> Result<Action, AgentFault> {
        Ok(Action { control: Control { accel: 3.0 - obs.ego.state.speed, steer: 0.0 }, ..Default::default() })
    }
}

#[test]
fn collisions_are_detected_and_vc_keeps_its_distance() {
    let scene = Scene::load(&test_scene("parked_car.yaml")).unwrap();
    let out = run_episode(&scene, &mut Rammer, 0);
    assert_eq!(out.metrics.collisions, 1, "{:?}", out.metrics);
    assert_eq!(out.metrics.collision_classes, vec!["vehicle".to_string()]);
    assert_eq!(out.metrics.min_traffic_clearance_m, Some(0.0));
    // The baseline stops behind the parked car instead, and runs out of time.
    let mut vc = agents::by_name("vc", None).unwrap();
    let out = run_episode(&scene, vc.as_mut(), 0);
    assert_eq!(out.metrics.collisions, 0);
    assert!(!out.metrics.finished && out.metrics.sim_time_s >= 25.0 - 1e-9);
    let gap = out.metrics.min_traffic_clearance_m.unwrap();
    assert!(gap > 1.0 && gap < 6.0, "stopped {gap} m behind");
}

#[test]
fn the_planner_drives_through_traffic_within_its_limits() {
    use agents::planned::{LaneCentre, PlannerAgent};
    let scene = Scene::load(&test_scene("overtake.yaml")).unwrap();
    let mut agent = PlannerAgent::new(LaneCentre, planner::PlannerConfig::default());
    let out = run_episode(&scene, &mut agent, 0);
    let m = &out.metrics;
    assert!(m.finished, "{m:?}");
    assert_eq!((m.collisions, m.road_departures), (0, 0), "{m:?}");
    assert!(m.min_traffic_clearance_m.unwrap() > 0.3, "{m:?}");
    let get = |frame: &Vec<_>, key: &str| scalar(frame, key);
    let frames = &out.telemetry;
    let infeasible = frames.iter().filter(|f| get(f, "plan_feasible") < 0.5).count();
    assert!(infeasible * 50 <= frames.len(), "{infeasible} of {} plans infeasible", frames.len());
    let worst = |key: &str| frames.iter().map(|f| get(f, key)).fold(0.0, f64::max);
    assert!(worst("plan_max_speed_excess") < 0.3, "speed excess {}", worst("plan_max_speed_excess"));
    assert!(worst("plan_max_accel_excess") < 0.3, "acceleration excess {}", worst("plan_max_accel_excess"));
    assert!(worst("plan_road_residual") < 0.1, "road residual {}", worst("plan_road_residual"));
}

#[test]
fn ladfn_moves_toward_the_side_with_more_edges() {
    let left = fs::read_to_string(test_scene("poles_left.yaml")).unwrap();
    for (text, sign) in [(left.clone(), 1.0), (left.replace("side: left", "side: right"), -1.0)] {
        let scene = Scene::from_yaml(&text, Path::new("poles.yaml")).unwrap();
        let mut ladfn = agents::by_name("ladfn", None).unwrap();
        let out = run_episode(&scene, ladfn.as_mut(), 0);
        assert!(out.metrics.finished && out.metrics.collisions == 0 && out.metrics.road_departures == 0);
        let last = out.groundtruth.last().unwrap().pose.translation;
        let (_, d) = scene.road.to_frenet(last.x, last.y);
        // From the lane at -1.75 to well over on the poles' side.
        assert!(sign * d > 3.0, "ended at d = {d} with the poles on the {}", if sign > 0.0 { "left" } else { "right" });
        let get = |f: &Vec<_>, k: &str| scalar(f, k);
        let f = &out.telemetry[50];
        let (l, r) = (get(f, "edges_left"), get(f, "edges_right"));
        assert!(if sign > 0.0 { l > r } else { r > l }, "edges left {l}, right {r}");
    }
}

#[test]
fn ours_moves_toward_the_side_its_features_are_on() {
    let left = fs::read_to_string(test_scene("poles_left.yaml")).unwrap();
    for (text, side) in [(left.clone(), "left"), (left.replace("side: left", "side: right"), "right")] {
        let scene = Scene::from_yaml(&text, Path::new("poles.yaml")).unwrap();
        let mut ours = agents::by_name("ours", None).unwrap();
        let out = run_episode(&scene, ours.as_mut(), 0);
        assert!(out.metrics.finished && out.metrics.collisions == 0 && out.metrics.road_departures == 0);
        let get = |f: &Vec<_>, k: &str| scalar(f, k);
        // The features are the poles (the other side is bare sidewalk,
        // dropped as ground), so y_feat lies on the poles' side of the ego.
        // Not necessarily in the image half the selection keeps: with the
        // car turned toward the poles, the poles far ahead are seen right of
        // its heading.
        let mut agree = 0;
        for (f, p) in out.telemetry[10..].iter().zip(&out.groundtruth[10..]) {
            let y = get(f, "y_feat_m");
            let (_, d) = scene.road.to_frenet(p.pose.translation.x, p.pose.translation.y);
            // A car that has reached y_feat (at the road's edge, say) has it on neither side.
            agree += ((side == "left") == (y > d) || (y - d).abs() < 0.05) as usize;
        }
        let frames = out.telemetry.len() - 10;
        assert!(agree * 10 >= frames * 9, "{side}: y_feat on the poles' side in {agree} of {frames} frames");
        // And the car follows: it ends on the side most frames chose.
        let preferred_left = out.telemetry[10..].iter().filter(|f| get(f, "features_left") == 1.0).count() * 2 > frames;
        let last = out.groundtruth.last().unwrap().pose.translation;
        let (_, d) = scene.road.to_frenet(last.x, last.y);
        let start_d = scene.road.lane_center(scene.spec.ego.lane);
        assert!(
            if preferred_left { d > start_d + 1.0 } else { d < start_d - 1.0 },
            "{side}: preferred {} but ended at d = {d}",
            if preferred_left { "left" } else { "right" }
        );
    }
}

#[test]
fn dataset_train_and_run_with_the_trained_model() {
    let dir = tmp_dir("pipeline");
    let data = dir.join("data");
    let model = dir.join("model/ranker.bpk");
    let scenes = [test_scene("short_poles.yaml"), test_scene("poles_left.yaml")];
    let mut args: Vec<&str> = vec!["dataset"];
    args.extend(scenes.iter().map(|s| s.to_str().unwrap()));
    // short_poles's car drives in lane 2 (d = 1.75 m): these offsets keep clear of it.
    args.extend(["--offsets", "-5,-3,-1", "--seeds", "2", "--out", data.to_str().unwrap()]);
    let stdout = ok(&drbench(&args));
    assert!(stdout.contains("images from 2 scenes") && stdout.contains("(0 images left out"), "{stdout}");
    let manifest: serde_json::Value = serde_json::from_slice(&fs::read(data.join("manifest.json")).unwrap()).unwrap();
    let samples = manifest["samples"].as_array().unwrap();
    assert!(samples.len() > 20, "{} samples", samples.len());
    assert_eq!(fs::metadata(data.join("images.bin")).unwrap().len(), samples.len() as u64 * 16 * 1800 * 2);
    assert!(samples.iter().all(|s| s["drift_m"].as_f64().unwrap() >= 0.0 && s["drift_rate"].as_f64().unwrap() >= 0.0));
    // The error vector's ground-plane part is no longer than the drift (its norm with the vertical).
    assert!(samples.iter().all(|s| {
        let e: Vec<f64> = s["error_xy_m"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        e[0].hypot(e[1]) <= s["drift_m"].as_f64().unwrap() + 1e-4
    }));
    // Held at d = 0 or 3 m the kinematic drive passes through the car: those
    // stations are left out and counted, those at -3 m kept.
    let near = dir.join("near");
    let s = test_scene("short_poles.yaml");
    ok(&drbench(&[
        "dataset",
        s.to_str().unwrap(),
        "--offsets=-3,0,3",
        "--seeds",
        "1",
        "--out",
        near.to_str().unwrap(),
    ]));
    let m: serde_json::Value = serde_json::from_slice(&fs::read(near.join("manifest.json")).unwrap()).unwrap();
    let at = |o: f64| m["samples"].as_array().unwrap().iter().filter(|s| s["offset_m"].as_f64() == Some(o)).count();
    assert!(m["near_traffic_dropped"].as_u64().unwrap() > 0 && at(0.0) < at(-3.0) && at(3.0) < at(-3.0), "{m:#}");

    let stats = ok(&drbench(&["dataset-stats", data.to_str().unwrap()]));
    assert!(stats.contains("label: drift over the stretch") && stats.contains("label: drift rate"), "{stats}");
    assert!(stats.contains("label: spread of the error over the seeds"), "{stats}");
    assert!(stats.contains("; 0 images left out near traffic") && stats.contains("split-half agreement"), "{stats}");
    let stdout = ok(&drbench(&["train", data.to_str().unwrap(), "--out", model.to_str().unwrap(), "--epochs", "2"]));
    assert!(stdout.contains("epoch   2") && stdout.contains("triplet accuracy"), "{stdout}");
    let prov: serde_json::Value = serde_json::from_slice(&fs::read(dir.join("model/ranker.json")).unwrap()).unwrap();
    assert_eq!(prov["epochs"].as_array().unwrap().len(), 2);
    assert_eq!(prov["dataset_hash"].as_str().unwrap().len(), 16);
    assert!(prov["command"].as_str().unwrap().contains("train"));
    assert!(prov["dataset_command"].as_str().unwrap().contains("short_poles.yaml"), "{prov:#}");
    // The provenance states the ceiling the accuracy is to be read against.
    let ceiling = prov["validation"]["ceiling"]["pairs"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&ceiling), "{ceiling}");
    assert!(stdout.contains("; ceiling "), "{stdout}");
    assert!(prov["validation"]["versus"]["rivals"].as_array().unwrap().len() >= 4, "{prov:#}");
    // Against itself, on the same items, the model leads by exactly nothing.
    let pictures = dir.join("pictures");
    let m = model.to_str().unwrap();
    let own = dir.join("own.ranks");
    let own_str = own.to_str().unwrap();
    let args = [
        "explain",
        data.to_str().unwrap(),
        "--model",
        m,
        "--against",
        m,
        "--ranks-out",
        own_str,
        "--out",
        pictures.to_str().unwrap(),
    ];
    let explained = ok(&drbench(&args));
    assert!(explained.contains("on every pair and triplet of each station"), "{explained}");
    assert!(explained.contains("pairs +0.000 [+0.000, +0.000] n.d."), "{explained}");
    // Its own ranks, written out and read back, score as the model does.
    let again = ["explain", data.to_str().unwrap(), "--model", m, "--against-ranks", own_str, "--out"];
    let again = ok(&drbench(&[&again[..], &[pictures.to_str().unwrap()]].concat()));
    assert!(again.contains("own.ranks pairs") && again.contains("pairs +0.000 [+0.000, +0.000] n.d."), "{again}");
    // Ranks from a file are scored on the same items: ranks that tie
    // everywhere get half of every pair and a sixth of every triplet. A
    // file of the wrong length, or with a rank that is not a number, is
    // refused, naming the file and the line.
    let given = |name: &str, text: String| {
        let path = dir.join(name);
        fs::write(&path, text).unwrap();
        let p = path.to_str().unwrap().to_string();
        drbench(&["explain", data.to_str().unwrap(), "--against-ranks", &p, "--out", pictures.to_str().unwrap()])
    };
    let flat = ok(&given("flat.ranks", "0\n".repeat(samples.len())));
    assert!(flat.contains("flat.ranks pairs 0.500 [0.500, 0.500], triplets 0.167 [0.167, 0.167]"), "{flat}");
    let short = given("short.ranks", "0\n".repeat(samples.len() - 1));
    let err = String::from_utf8_lossy(&short.stderr);
    assert!(!short.status.success() && err.contains("short.ranks") && err.contains("ranks for a dataset of"), "{err}");
    let nan = given("nan.ranks", format!("0\nNaN\n{}", "0\n".repeat(samples.len() - 2)));
    let err = String::from_utf8_lossy(&nan.stderr);
    assert!(!nan.status.success() && err.contains("nan.ranks: line 2"), "{err}");

    let run = dir.join("run");
    let s = test_scene("short_poles.yaml");
    let args = ["run", s.to_str().unwrap(), "--agents", "ours", "--model", model.to_str().unwrap(), "--out"];
    let mut a = args.to_vec();
    a.push(run.to_str().unwrap());
    ok(&drbench(&a));
    assert!(run.join("short_poles/ours-seed0/metrics.json").is_file());

    // A missing or broken model stops the run before any episode, naming the file.
    let broken = dir.join("broken.bpk");
    fs::write(&broken, &fs::read(&model).unwrap()[..100]).unwrap();
    for bad in [dir.join("missing.bpk"), broken] {
        let out_dir = dir.join("bad-run");
        let mut a = args.to_vec();
        a[5] = bad.to_str().unwrap();
        a.push(out_dir.to_str().unwrap());
        let out = drbench(&a);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && err.contains(bad.file_name().unwrap().to_str().unwrap()), "{err}");
        assert!(!out_dir.join("short_poles").exists(), "an episode ran with a bad model");
    }
    // A dataset that lost its images is refused with the file named.
    fs::remove_file(data.join("images.bin")).unwrap();
    let out = drbench(&["train", data.to_str().unwrap(), "--out", model.to_str().unwrap()]);
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("images.bin"));
}

/// The lidar-only traffic mask (`ours-lidar`) takes most of a passing car
/// and little of the poles and trees around it, or of a porous tree row
/// where nothing moves (its returns come from random depths).
#[test]
fn the_lidar_traffic_mask_finds_the_moving_car_and_spares_the_roadside() {
    use agents::moving_traffic::agreement_with_classes;
    let share = |t: &[(usize, usize)], pick: &dyn Fn(Class) -> bool| {
        let (seen, masked) = Class::ALL
            .iter()
            .filter(|c| pick(**c))
            .fold((0, 0), |(s, m), c| (s + t[*c as usize].0, m + t[*c as usize].1));
        masked as f64 / seen.max(1) as f64
    };
    let t = agreement_with_classes(&Scene::load(&test_scene("short_poles.yaml")).unwrap(), 0, 400);
    let (car, rest) = (share(&t, &|c| c == Class::Vehicle), share(&t, &|c| c != Class::Vehicle));
    assert!(car > 0.6 && rest < 0.03, "car pixels masked {car}, others {rest}");
    let t = agreement_with_classes(&Scene::load(&test_scene("trees_porous.yaml")).unwrap(), 0, 400);
    let rest = share(&t, &|_| true);
    assert!(rest < 0.05, "porous trees masked {rest}");
}

/// Seeds are repeat drives: each seed starts a fraction of a sweep's travel
/// further along the road, every agent of a seed at the same place; with
/// `--exact-phase` every seed starts where the scene says. An episode run
/// the other way is run again on resume.
#[test]
fn seeds_are_repeat_drives_shared_by_the_agents_of_a_seed() {
    let dir = tmp_dir("repeat");
    let scene = test_scene("short_poles.yaml");
    let s = scene.to_str().unwrap();
    let run = |extra: &[&str]| {
        let mut args = vec!["run", s, "--agents", "vc,ladfn", "--seeds", "2", "--out", dir.to_str().unwrap()];
        args.extend_from_slice(extra);
        ok(&drbench(&args))
    };
    run(&[]);
    let phase = |agent: &str, seed: u64| -> f64 {
        let path = dir.join(format!("short_poles/{agent}-seed{seed}/metrics.json"));
        let m: serde_json::Value = serde_json::from_slice(&fs::read(path).unwrap()).unwrap();
        m["start_phase_m"].as_f64().unwrap()
    };
    let scene = Scene::load(&scene).unwrap();
    let travel = scene.spec.ego.v_des * scene.lidar.period;
    for seed in 0..2 {
        assert_eq!(phase("vc", seed), phase("ladfn", seed));
        assert!((0.0..travel).contains(&phase("vc", seed)), "{} of {travel}", phase("vc", seed));
    }
    assert_ne!(phase("vc", 0), phase("vc", 1));
    // The first true pose is the moved start's.
    let truth = drbench::io::plots::read_tum(&dir.join("short_poles/vc-seed1/groundtruth.tum")).unwrap();
    let (s0, _) = scene.road.to_frenet(truth[0][1], truth[0][2]);
    assert!((s0 - scene.spec.ego.start_s - phase("vc", 1)).abs() < 0.3, "{s0}");
    assert!(run(&["--exact-phase"]).contains("4 episodes run, 0 already finished"));
    assert_eq!((phase("vc", 0), phase("vc", 1)), (0.0, 0.0));
    assert!(run(&["--exact-phase"]).contains("0 episodes run, 4 already finished"));
}

/// `drbench oracle` drives vc at each offset on its own seeds and writes each
/// scene's best; `run --reference` drives that offset under the reference's
/// name, and the summary reads every agent against the headroom. A file
/// without the scene, or not an oracle file, is refused naming it.
#[test]
fn the_oracle_chooses_an_offset_that_a_reference_then_drives() {
    let dir = tmp_dir("oracle");
    let scene = test_scene("short_poles.yaml");
    let s = scene.to_str().unwrap();
    let file = dir.join("oracle.json");
    let f = file.to_str().unwrap();
    let printed = ok(&drbench(&["oracle", s, "--seeds", "2", "--first-seed", "100", "--offsets=-1,1.5", "--out", f]));
    assert!(printed.contains("| short_poles |") && printed.contains("best (m)"), "{printed}");
    let oracle: serde_json::Value = serde_json::from_slice(&fs::read(&file).unwrap()).unwrap();
    assert_eq!(oracle["kind"], "per_scene");
    assert_eq!(oracle["seeds"], serde_json::json!([100, 101]));
    let sc = &oracle["scenes"][0];
    // (offset, APE, safe: no collision nor road departure on any seed).
    let apes: Vec<(f64, f64, bool)> = sc["offsets"]
        .as_array()
        .unwrap()
        .iter()
        .map(|o| {
            let safe = o["collisions"] == 0 && o["road_departures"] == 0;
            (o["offset_m"].as_f64().unwrap(), o["ape_xy_m"].as_f64().unwrap(), safe)
        })
        .collect();
    assert_eq!(apes.len(), 2);
    let best = apes.iter().filter(|a| a.2).min_by(|a, b| a.1.total_cmp(&b.1)).unwrap().0;
    assert_eq!(sc["best_offset_m"].as_f64(), Some(best));
    // Its drives are kept beside it, on its seeds only.
    assert!(dir.join("oracle.runs/short_poles/vc@-1.00-seed101/metrics.json").is_file());
    assert!(!dir.join("oracle.runs/short_poles/vc-seed0").exists());

    let out = dir.join("bench");
    let reference = format!("oracle-offset={f}");
    let args = ["run", s, "--agents", "vc,oracle-offset", "--reference", &reference, "--seeds", "2"];
    ok(&drbench(&[&args[..], &["--out", out.to_str().unwrap()]].concat()));
    let m: serde_json::Value =
        serde_json::from_slice(&fs::read(out.join("short_poles/oracle-offset-seed0/metrics.json")).unwrap()).unwrap();
    assert_eq!(m["agent"], "oracle-offset");
    // It ends the run at its offset.
    let truth = drbench::io::plots::read_tum(&out.join("short_poles/oracle-offset-seed0/groundtruth.tum")).unwrap();
    let end = truth.last().unwrap();
    let (_, d) = Scene::load(&scene).unwrap().road.to_frenet(end[1], end[2]);
    assert!((d - best).abs() < 0.3, "ends at {d} m, holds {best}");
    let summary = fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(summary.contains("headroom: oracle-offset against vc"), "{summary}");
    assert!(summary.contains("| short_poles | oracle-offset |"), "{summary}");

    // One offset for every scene.
    let rule = dir.join("rule.json");
    let one = ["oracle", s, "--seeds", "2", "--offsets=-1,1.5", "--one-for-all", "--out", rule.to_str().unwrap()];
    assert!(ok(&drbench(&one)).contains("(chosen)"));
    let rule: serde_json::Value = serde_json::from_slice(&fs::read(&rule).unwrap()).unwrap();
    assert_eq!((rule["kind"].as_str(), rule["one_for_all"]["offset_m"].as_f64()), (Some("one_for_all"), Some(best)));

    // One seed: no interval, and the file still reads.
    let one = dir.join("one.json");
    let args1 = ["oracle", s, "--seeds", "1", "--offsets=-1,1.5", "--out", one.to_str().unwrap()];
    ok(&drbench(&args1));
    let reference1 = format!("o1={}", one.display());
    let o = out.to_str().unwrap();
    ok(&drbench(&["run", s, "--agents", "o1", "--reference", &reference1, "--seeds", "1", "--out", o]));

    // Bad files: another scene's, and not an oracle file at all.
    let other = test_scene("short_curve.yaml");
    let bad = drbench(&["run", other.to_str().unwrap(), "--reference", &reference, "--out", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(!bad.status.success() && err.contains(f) && err.contains("no offset for scene `short_curve`"), "{err}");
    fs::write(&file, b"{\"kind\": 3}").unwrap();
    let bad = drbench(&["run", s, "--reference", &reference, "--out", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(!bad.status.success() && err.contains(f) && err.contains("not an oracle file"), "{err}");
}

/// `vc` held 1 m left: a library user's own agent.
fn held_left() -> Box<dyn Agent> {
    Box::new(agents::Stanley::holding(1.0))
}

#[test]
fn a_custom_agent_runs_beside_the_built_ins_and_is_driven_again_when_its_version_changes() {
    use drbench::commands::run::{load_scenes, run_agents, RunOptions};
    use drbench::episode::roster::AgentChoice;
    let dir = tmp_dir("custom-agent");
    let mut opts = RunOptions::new(vec![test_scene("short_poles.yaml")], dir.0.clone());
    opts.seeds = 1;
    opts.show_progress = false;
    let scenes = load_scenes(&opts.scenes).unwrap();
    let vc = AgentChoice::BuiltIn(agents::AgentKind::Vc);
    let mine = |version: &str| AgentChoice::custom("left", version, |_, _| held_left()).unwrap();
    let first = run_agents(&opts, &scenes, &[vc.clone(), mine("v1")]).unwrap();
    assert_eq!(first.ran, 2);
    assert_eq!(first.summary.agents(), ["vc", "left"]);
    let metrics = fs::read_to_string(dir.0.join("short_poles/left-seed0/metrics.json")).unwrap();
    assert!(metrics.contains("\"agent\": \"left\""), "{metrics}");
    // The same version resumes; another is driven again, and only it.
    assert_eq!(run_agents(&opts, &scenes, &[vc.clone(), mine("v1")]).unwrap().ran, 0);
    assert_eq!(run_agents(&opts, &scenes, &[vc, mine("v2")]).unwrap().ran, 1);
    // A built-in agent's name is refused.
    assert!(AgentChoice::custom("ours", "v1", |_, _| held_left()).is_err());
}
