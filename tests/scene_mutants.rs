//! Property test of the scene loader (the bad-input work): mutants of the shipped
//! scenes (numbers set to extremes, lines dropped or duplicated, values
//! retyped, bytes inserted) are either refused with an error naming the file
//! or accepted, and every accepted one builds a world and runs
//! [`FRAMES`] frames of an episode (the lane keeper, the sweep, the
//! odometry). Never a panic, never a case past [`CASE_LIMIT`].
//!
//! Mutants that parse to a scene already run are not run again: the world
//! and its frames are a function of the parsed scene alone. The mutants are
//! the same every run; `DRBENCH_MUTANTS_KEY=N` draws another set, to explore.

use std::collections::HashSet;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{mpsc, Arc, Mutex};
use std::time::{Duration, Instant};

use drbench::episode::{run_observed, EpisodeObserver, Frame};
use sim::{Scene, SceneError};
use util::KeyedRng;

/// Mutants tried.
const CASES: usize = 10_000;
/// Frames of an episode each accepted mutant runs.
const FRAMES: u64 = 10;
/// Longest one case may take (s) before it counts as a hang; the slowest
/// accepted mutant takes about a second.
const CASE_LIMIT: Duration = Duration::from_secs(30);
/// What numbers are set to.
const EXTREMES: [&str; 10] = ["0", "-1", "1e308", "-1e308", ".nan", ".inf", "-.inf", "1e-300", "0.5", "100000"];
/// What a value is replaced with to change its type.
const RETYPES: [&str; 7] = ["\"text\"", "[1, 2]", "{a: 1}", "true", "~", "-", "[]"];

fn shipped_scenes() -> Vec<(PathBuf, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for dir in ["scenes", "scenes/ablation", "scenes/odometry", "scenes/physics", "scenes/train", "tests/scenes"] {
        for entry in std::fs::read_dir(root.join(dir)).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "yaml") {
                files.push(path);
            }
        }
    }
    files.sort();
    files.into_iter().map(|p| (p.clone(), std::fs::read_to_string(&p).unwrap())).collect()
}

/// Byte spans of the numbers in `text`.
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut spans = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts = b[i].is_ascii_digit() && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_'));
        if starts {
            let s = if i > 0 && b[i - 1] == b'-' { i - 1 } else { i };
            while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.' || b[i] == b'e') {
                i += 1;
            }
            spans.push((s, i));
        } else {
            i += 1;
        }
    }
    spans
}

/// Byte spans of the values after `key: ` on each line.
fn values(text: &str) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut start = 0;
    for line in text.split_inclusive('\n') {
        if let Some(colon) = line.find(": ") {
            let value = line[colon + 2..].trim_end();
            if !value.is_empty() && !value.starts_with('#') {
                spans.push((start + colon + 2, start + colon + 2 + value.len()));
            }
        }
        start += line.len();
    }
    spans
}

fn pick<'a, T>(rng: &mut KeyedRng, items: &'a [T]) -> Option<&'a T> {
    (!items.is_empty()).then(|| &items[(rng.next_u64() % items.len() as u64) as usize])
}

fn splice(text: &str, (s, e): (usize, usize), with: &str) -> Vec<u8> {
    [&text.as_bytes()[..s], with.as_bytes(), &text.as_bytes()[e..]].concat()
}

/// One to three mutations of `text`.
fn mutate(text: &str, rng: &mut KeyedRng) -> Vec<u8> {
    let mut bytes = text.as_bytes().to_vec();
    for _ in 0..1 + rng.next_u64() % 3 {
        // Mutations after the first may act on bytes an insertion left invalid.
        let Ok(text) = std::str::from_utf8(&bytes) else { break };
        let lines: Vec<&str> = text.split_inclusive('\n').collect();
        let line_at = |i: usize| lines[..i].iter().map(|l| l.len()).sum::<usize>();
        let line = (rng.next_u64() % lines.len() as u64) as usize;
        bytes = match rng.next_u64() % 6 {
            0 | 1 => match pick(rng, &numbers(text)) {
                Some(&span) => splice(text, span, pick(rng, &EXTREMES).unwrap()),
                None => bytes,
            },
            2 => splice(text, (line_at(line), line_at(line + 1)), ""),
            3 => splice(text, (line_at(line), line_at(line)), lines[line]),
            4 => match pick(rng, &values(text)) {
                Some(&span) => splice(text, span, pick(rng, &RETYPES).unwrap()),
                None => bytes,
            },
            _ => {
                let at = (rng.next_u64() % (bytes.len() as u64 + 1)) as usize;
                let n = 1 + rng.next_u64() % 4;
                // Mostly text (printable, tab, newline), sometimes any byte.
                let byte = |r: u64| match r % 8 {
                    0 => (r >> 8) as u8,
                    1 => b"\t\n"[(r >> 8) as usize % 2],
                    _ => b' ' + ((r >> 8) % 95) as u8,
                };
                let inserted: Vec<u8> = (0..n).map(|_| byte(rng.next_u64())).collect();
                [&bytes[..at], &inserted[..], &bytes[at..]].concat()
            }
        };
    }
    bytes
}

/// Stops the episode once it has run [`FRAMES`] frames.
struct StopAfter;

const STOPPED: &str = "stopped by the test";

impl EpisodeObserver for StopAfter {
    fn on_frame(&mut self, frame: &Frame) -> anyhow::Result<()> {
        if frame.world.frame >= FRAMES {
            anyhow::bail!(STOPPED);
        }
        Ok(())
    }
}

#[derive(Default)]
struct Tally {
    unreadable: usize,
    unparsed: usize,
    invalid: usize,
    accepted: usize,
    ran: usize,
    failures: Vec<String>,
}

/// Loads one mutant and, if it is new and accepted, runs its frames.
fn case(id: usize, path: &Path, mutant: &[u8], seen: &Mutex<HashSet<String>>, tally: &Mutex<Tally>) {
    let loaded = match std::str::from_utf8(mutant) {
        Ok(text) => Scene::from_yaml(text, path),
        // Not UTF-8: what the loader says of such a file (one file per case:
        // the workers run side by side).
        Err(_) => {
            let file = std::env::temp_dir().join(format!("drbench-mutant-{}-{id}.yaml", std::process::id()));
            std::fs::write(&file, mutant).unwrap();
            let loaded = Scene::load(&file);
            std::fs::remove_file(&file).unwrap();
            loaded
        }
    };
    let mut t = tally.lock().unwrap();
    let scene = match loaded {
        Err(SceneError::Io { .. }) => return t.unreadable += 1,
        Err(SceneError::Parse { .. }) => return t.unparsed += 1,
        Err(SceneError::Invalid { .. }) => return t.invalid += 1,
        Ok(scene) => scene,
    };
    t.accepted += 1;
    drop(t);
    if !seen.lock().unwrap().insert(format!("{:?}", scene.spec)) {
        return;
    }
    let stopped = run_observed(&scene, &mut agents::Stanley::default(), 0, &mut [&mut StopAfter]);
    let mut t = tally.lock().unwrap();
    t.ran += 1;
    match stopped {
        Err(e) if e.to_string() == STOPPED => {}
        // The episode ended before its frames: a collision, the finish.
        Ok(_) => {}
        Err(e) => t.failures.push(format!("{}: episode failed: {e}", path.display())),
    }
}

#[test]
fn mutants_of_the_shipped_scenes_are_refused_or_run() {
    let scenes = Arc::new(shipped_scenes());
    for (path, text) in scenes.iter() {
        if let Err(e) = Scene::from_yaml(text, path) {
            panic!("a shipped scene must be valid (the limits too tight?): {e}");
        }
    }
    let key: u64 =
        std::env::var("DRBENCH_MUTANTS_KEY").map_or(0x5CE7E, |k| k.parse().expect("DRBENCH_MUTANTS_KEY is a number"));
    let next = Arc::new(AtomicUsize::new(0));
    let seen = Arc::new(Mutex::new(HashSet::new()));
    let tally = Arc::new(Mutex::new(Tally::default()));
    // Each worker reports (case, its start) and (case, None) when done; the
    // watchdog below tells a hang from a slow run.
    let (report, reports) = mpsc::channel::<(usize, Option<Instant>)>();
    let workers = 2;
    for _ in 0..workers {
        let (scenes, next, seen, tally, report) =
            (scenes.clone(), next.clone(), seen.clone(), tally.clone(), report.clone());
        std::thread::spawn(move || loop {
            let i = next.fetch_add(1, Ordering::Relaxed);
            if i >= CASES {
                return;
            }
            let mut rng = KeyedRng::new(&[key, i as u64]);
            let (path, text) = &scenes[i % scenes.len()];
            let mutant = mutate(text, &mut rng);
            report.send((i, Some(Instant::now()))).unwrap();
            if let Err(panic) = catch_unwind(AssertUnwindSafe(|| case(i, path, &mutant, &seen, &tally))) {
                let message = panic
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()));
                tally.lock().unwrap().failures.push(format!(
                    "{}: panic {:?} on the mutant:\n{}",
                    path.display(),
                    message,
                    String::from_utf8_lossy(&mutant)
                ));
            }
            report.send((i, None)).unwrap();
        });
    }
    drop(report);
    let mut running = std::collections::HashMap::new();
    let (mut done, start) = (0, Instant::now());
    while done < CASES {
        match reports.recv_timeout(Duration::from_millis(200)) {
            Ok((i, Some(t))) => {
                running.insert(i, t);
            }
            Ok((i, None)) => {
                running.remove(&i);
                done += 1;
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {}
            Err(mpsc::RecvTimeoutError::Disconnected) => break,
        }
        for (&i, t) in &running {
            if t.elapsed() > CASE_LIMIT {
                let (path, text) = &scenes[i % scenes.len()];
                let mutant = mutate(text, &mut KeyedRng::new(&[key, i as u64]));
                panic!(
                    "case {i} ({}) has run {:?}, past {CASE_LIMIT:?}: a hang, on the mutant:\n{}",
                    path.display(),
                    t.elapsed(),
                    String::from_utf8_lossy(&mutant)
                );
            }
        }
    }
    let t = tally.lock().unwrap();
    eprintln!(
        "{done} mutants in {:.1} s: {} unreadable, {} not the schema, {} invalid, {} accepted ({} distinct, run {FRAMES} frames)",
        start.elapsed().as_secs_f64(),
        t.unreadable,
        t.unparsed,
        t.invalid,
        t.accepted,
        t.ran
    );
    assert!(t.failures.is_empty(), "{} failures:\n{}", t.failures.len(), t.failures.join("\n\n"));
    assert_eq!(done, CASES);
    // The mutants must reach both sides of the validator, or the test tests little.
    assert!(t.invalid > CASES / 10 && t.ran > CASES / 50, "too few mutants refused or run");
}
