//! The external-agent protocol: its messages carry the documented fields
//! (docs/agent-protocol.md), and an agent's faults are its own: each ends
//! with a reason that says what happened at which frame, its stderr is kept,
//! and its process is reaped. The agents here are `sh` one-liners, so no
//! interpreter is needed.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use agents::external::{ExternalAgent, ExternalSpec};
use agents::{Agent, AgentFault, Observation};
use sim::{Scene, World};

const HELLO: &str = r#"echo '{"type":"hello","protocol":1}'"#;

fn scene() -> Arc<Scene> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/scenes/short_poles.yaml");
    Arc::new(Scene::load(&path).unwrap())
}

fn log_path(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("drbench-external-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join("agent.log")
}

/// Runs the agent `script` (an `sh -c` body) for up to `frames` frames.
fn drive(name: &str, script: &str, frames: usize) -> (Option<AgentFault>, Vec<u32>, String) {
    let command = format!("sh -c {}", shlex::try_quote(script).unwrap());
    drive_spec(ExternalSpec::parse(&format!("{name}={command}"), Duration::from_secs(1)).unwrap(), frames)
}

/// Runs `spec` for up to `frames` frames on the world's first state: the
/// first fault, the process ids seen, and the agent's log.
fn drive_spec(spec: ExternalSpec, frames: usize) -> (Option<AgentFault>, Vec<u32>, String) {
    let scene = scene();
    let log = log_path(&spec.name);
    let mut agent = ExternalAgent::new(Arc::new(spec), scene.clone(), 0, log.clone());
    let world = World::new(&scene, 0);
    let scan = world.initial_scan();
    let traffic = world.traffic_states();
    let obs = Observation::of_world(&world, &scan, &traffic);
    agent.reset();
    let mut pids = Vec::new();
    let mut fault = None;
    for _ in 0..frames {
        let result = agent.act(&obs);
        pids.extend(agent.process_id());
        if let Err(f) = result {
            fault = Some(f);
            break;
        }
    }
    drop(agent);
    (fault, pids, std::fs::read_to_string(&log).unwrap_or_default())
}

/// A process that is gone and reaped has no /proc entry (a zombie keeps one).
fn reaped(pid: u32) -> bool {
    !Path::new(&format!("/proc/{pid}")).exists()
}

fn reason(fault: Option<AgentFault>) -> String {
    fault.expect("the agent faults").0
}

#[test]
fn a_well_behaved_agent_drives_and_is_reaped() {
    let script = format!(
        r#"read h; {HELLO}; read e; while read o; do echo '{{"type":"control","accel":0.5,"steer":0.0,"telemetry":{{"x":1}}}}'; done"#
    );
    let (fault, pids, _) = drive("good", &script, 5);
    assert_eq!(fault, None);
    assert!(pids.len() == 5 && pids.iter().all(|p| *p == pids[0]), "one process for the episode: {pids:?}");
    assert!(reaped(pids[0]));
}

#[test]
fn a_crash_names_the_exit_status_and_keeps_stderr() {
    let (fault, pids, log) =
        drive("crash", &format!("read h; {HELLO}; read e; read o; echo 'Traceback: boom' >&2; exit 3"), 5);
    let reason = reason(fault);
    assert!(reason.starts_with("agent `crash` at frame 0: its output closed before a control"), "{reason}");
    assert!(reason.contains("exit status: 3") && reason.contains("agent.log"), "{reason}");
    assert!(log.contains("Traceback: boom"), "{log}");
    assert!(reaped(pids[0]));
}

#[test]
fn a_hang_past_the_timeout_is_killed_and_reaped() {
    let start = Instant::now();
    let (fault, pids, _) = drive("hang", &format!("read h; {HELLO}; read e; read o; exec sleep 60"), 5);
    let reason = reason(fault);
    assert!(reason.contains("at frame 0: no control within 1 s"), "{reason}");
    assert!(reaped(pids[0]), "the hanging agent still runs");
    assert!(start.elapsed() < Duration::from_secs(30), "the harness waited for the hang");
}

#[test]
fn malformed_and_non_finite_replies_are_refused_with_the_line() {
    let reply = |line: &str| format!("read h; {HELLO}; read e; read o; echo '{line}'; exec sleep 60");
    for (line, expected) in [
        ("garbage", "not a control: expected value at line 1 column 1: `garbage`"),
        (r#"{"type":"control","accel":NaN,"steer":0}"#, "not a control: expected value"),
        (r#"{"type":"control","accel":1e999,"steer":0}"#, "not a control: number out of range"),
        (r#"{"type":"control","steer":0}"#, "missing field `accel`"),
        (r#"{"type":"control","accel":0,"steer":0,"gas":1}"#, "unknown field `gas`"),
        (r#"{"type":"hello","accel":0,"steer":0}"#, "a `hello` instead of a control"),
        (
            r#"{"type":"control","accel":0,"steer":0,"telemetry":{"x":null}}"#,
            "telemetry `x` is null, not a finite number",
        ),
        (r#"{"type":"control","accel":0,"steer":0,"telemetry":{"a b":1}}"#, "telemetry name `a b`"),
    ] {
        let (fault, pids, _) = drive("bad", &reply(line), 3);
        let reason = reason(fault);
        assert!(reason.contains(expected), "{line}: {reason}");
        assert!(reaped(pids[0]), "{line}");
    }
}

#[test]
fn handshake_faults_are_named() {
    let (fault, _, _) = drive("old", r#"read h; echo '{"type":"hello","protocol":2}'; exec sleep 60"#, 1);
    assert!(reason(fault).contains("it speaks protocol 2; this drbench speaks 1"));
    let (fault, _, _) =
        drive("typo", r#"read h; echo '{"type":"hello","protocol":1,"scans":"json"}'; exec sleep 60"#, 1);
    assert!(reason(fault).contains("not a hello: unknown field `scans`"));
    let (fault, _, _) = drive("silent", "exit 0", 1);
    assert!(reason(fault).contains("its output closed before a hello: it exited (exit status: 0)"));
    let spec = ExternalSpec::parse("missing=/no/such/agent --flag", Duration::from_secs(1)).unwrap();
    let (fault, pids, _) = drive_spec(spec, 1);
    assert!(reason(fault).contains("cannot start `/no/such/agent`") && pids.is_empty());
}

/// The keys of a JSON object, sorted.
fn keys(v: &serde_json::Value) -> Vec<&str> {
    let mut k: Vec<&str> = v.as_object().expect("an object").keys().map(String::as_str).collect();
    k.sort_unstable();
    k
}

#[test]
fn messages_carry_the_documented_fields() {
    use agents::external::protocol::{binary_scan, ObservationMessage, ScanFormat};
    let scene = scene();
    let world = World::new(&scene, 0);
    let scan = world.initial_scan();
    let traffic = world.traffic_states();
    let obs = Observation::of_world(&world, &scan, &traffic);
    let message = |format| serde_json::to_value(ObservationMessage::of(&obs, 7, format)).unwrap();
    let m = message(ScanFormat::Binary);
    assert_eq!(keys(&m), ["ego", "frame", "scan", "time", "traffic", "type"]);
    assert_eq!((m["type"].as_str(), m["frame"].as_u64()), (Some("observation"), Some(7)));
    assert_eq!(keys(&m["ego"]), ["accel", "d", "heading_error", "pose", "s", "speed", "steer"]);
    assert_eq!(keys(&m["ego"]["pose"]), ["x", "y", "yaw"]);
    assert_eq!(keys(&m["traffic"][0]), ["d", "height", "length", "pose", "s", "speed_s", "width"]);
    assert_eq!(keys(&m["scan"]), ["bytes", "columns", "rings", "stamp"]);
    // 16 x 1800 ranges, then as many points (x, y, z), little-endian f32.
    assert_eq!(m["scan"]["bytes"].as_u64(), Some(460_800));
    let bytes = binary_scan(&scan);
    assert_eq!(bytes.len(), 460_800);
    let i = (0..scan.range.len()).find(|&i| scan.has_return(i)).unwrap();
    let f32_at = |k: usize| f32::from_le_bytes(bytes[4 * k..4 * k + 4].try_into().unwrap());
    assert_eq!(f32_at(i), scan.range[i]);
    assert_eq!([f32_at(28_800 + 3 * i), f32_at(28_800 + 3 * i + 1), f32_at(28_800 + 3 * i + 2)], scan.points[i]);
    let json = message(ScanFormat::Json);
    assert_eq!(keys(&json["scan"]), ["columns", "range", "rings", "stamp"]);
    assert_eq!(json["scan"]["range"].as_array().unwrap().len(), 28_800);
    assert!(message(ScanFormat::None).get("scan").is_none());
}

#[test]
fn the_episode_message_carries_the_road_the_car_the_sensor_and_the_objects() {
    let saved = log_path("episode").with_file_name("episode.json");
    let script = format!(
        r#"read h; echo '{{"type":"hello","protocol":1,"objects":true}}'; read e; printf '%s\n' "$e" > {}; exec sleep 60"#,
        shlex::try_quote(saved.to_str().unwrap()).unwrap()
    );
    let (fault, _, _) = drive("episode", &script, 1);
    assert!(reason(fault).contains("no control"));
    let e: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&saved).unwrap()).unwrap();
    let top = ["dt", "lane_d", "objects", "road", "run_length", "sensor", "time_limit", "type", "v_des", "vehicle"];
    assert_eq!(keys(&e), top);
    let road = ["centerline", "curb_height", "lane_centers", "lanes", "length", "sidewalk_width", "width"];
    assert_eq!(keys(&e["road"]), road);
    let sensor = ["azimuths", "columns", "elevations", "max_range", "min_range", "mount_height", "period", "rings"];
    assert_eq!(keys(&e["sensor"]), sensor);
    let vehicle = [
        "height",
        "length",
        "max_accel",
        "max_decel",
        "max_speed",
        "max_steer",
        "max_steer_rate",
        "rear_axle_to_center",
        "wheelbase",
        "width",
    ];
    assert_eq!(keys(&e["vehicle"]), vehicle);
    // short_poles: a 60 m straight, sampled every metre, both ends included.
    let centerline = e["road"]["centerline"].as_array().unwrap();
    assert_eq!(centerline.len(), 61);
    assert_eq!(centerline[60], serde_json::json!([60.0, 60.0, 0.0, 0.0, 0.0, 0.0]));
    assert_eq!(
        (e["sensor"]["elevations"].as_array().unwrap().len(), e["sensor"]["azimuths"].as_array().unwrap().len()),
        (16, 1800)
    );
    let objects = e["objects"].as_array().unwrap();
    let pole = objects.iter().find(|o| o["class"] == "pole").expect("the scene has poles");
    assert_eq!(keys(pole), ["base", "class", "height", "lean", "radius", "shape"]);
    assert_eq!(pole["shape"], "cylinder");
    let canopy = objects.iter().find(|o| o["class"] == "canopy").expect("the scene has trees");
    assert_eq!(keys(canopy), ["center", "class", "density", "radius", "shape"]);
}
