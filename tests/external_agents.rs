//! External agents through the binary (`--agent-cmd`): the examples drive,
//! the protocol carries the state faithfully (the Python lane keeper drives
//! the path its Rust twin drives), faults end only their own episodes, and
//! resume notices a changed agent. Needs `python3` (standard library only).

mod common;

use std::fs;
use std::path::Path;

use agents::{Action, Agent, AgentFault, Observation, Telemetry};
use common::*;
use drbench::episode::run_episode;
use sim::{Control, Scene};

fn python_agent(name: &str, script: &str) -> String {
    format!("{name}=python3 {}", root().join(script).display())
}

fn metrics(dir: &Path, episode: &str) -> serde_json::Value {
    let text = fs::read_to_string(dir.join(episode).join("metrics.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

/// examples/agents/keep_lane.py's laws in Rust, to the same floating-point
/// operations: what the Python agent must drive like.
#[derive(Default)]
struct KeepLaneTwin {
    integral: f64,
}

impl Agent for KeepLaneTwin {
    fn name(&self) -> &str {
        "keep_lane_twin"
    }
    fn reset(&mut self) {
        self.integral = 0.0;
    }
    fn act(&mut self, obs: &Observation) -> Result<Action, AgentFault> {
        // The curvature of the nearest centreline sample the episode message lists.
        let length = obs.road.length();
        let n = (length / agents::external::protocol::CENTERLINE_STEP_M).ceil().max(1.0);
        let step = length * 1.0 / n;
        let i = (obs.ego.s / step).round_ties_even().clamp(0.0, n);
        let curvature = obs.road.center(length * i / n).curvature;
        let ego = &obs.ego;
        let cross = ego.d - obs.lane_d;
        let steer = ego.heading_error
            + (-1.5 * cross).atan2(1.0 + ego.state.speed)
            + (obs.vehicle.wheelbase * curvature).atan();
        let err = obs.v_des - ego.state.speed;
        self.integral = (self.integral + err * obs.dt).clamp(-5.0, 5.0);
        let accel = 0.7 * err + 0.2 * self.integral;
        Ok(Action { control: Control { accel, steer }, telemetry: Telemetry::default() })
    }
}

#[test]
fn the_python_lane_keeper_drives_the_path_of_its_rust_twin() {
    let dir = tmp_dir("keep-lane");
    let scene_path = test_scene("short_curve.yaml");
    let agent = python_agent("keep_lane", "examples/agents/keep_lane.py");
    let args = ["run", scene_path.to_str().unwrap(), "--agent-cmd", &agent, "--agents", "keep_lane"];
    ok(&drbench(&[&args[..], &["--seeds", "1", "--out", dir.to_str().unwrap()]].concat()));
    let m = metrics(&dir, "short_curve/keep_lane-seed0");
    assert_eq!((m["finished"].as_bool(), m["collisions"].as_u64()), (Some(true), Some(0)), "{m}");
    assert!(m.get("failure").is_none() && m["agent_command"].as_str().unwrap().contains("keep_lane.py"), "{m}");

    let scene = Scene::load(&scene_path).unwrap();
    // Seed 0's repeat drive, as `run` drove it.
    let scene = drbench::episode::repeat::moved_start(&scene, drbench::episode::repeat::start_phase_m(&scene, 0));
    let twin = run_episode(&scene, &mut KeepLaneTwin::default(), 0);
    let python = fs::read_to_string(dir.join("short_curve/keep_lane-seed0/groundtruth.tum")).unwrap();
    assert_eq!(python.lines().count(), twin.groundtruth.len());
    let mut worst = 0.0f64;
    for (line, truth) in python.lines().zip(&twin.groundtruth) {
        let v: Vec<f64> = line.split(' ').map(|x| x.parse().unwrap()).collect();
        let p = truth.pose.translation.vector;
        worst = worst.max((v[1] - p.x).hypot(v[2] - p.y));
    }
    // The files keep 6 decimals; the two drives differ by no more.
    assert!(worst < 1e-5, "the Python agent drove up to {worst} m off its twin's path");
    // And it keeps its lane through both bends.
    let lane_d = scene.road.lane_center(scene.spec.ego.lane);
    for p in &twin.groundtruth {
        let v = p.pose.translation.vector;
        let off = scene.road.to_frenet(v.x, v.y).1 - lane_d;
        assert!(off.abs() < 0.15, "{off} m off the lane centre at t = {}", p.t);
    }

    let telemetry = fs::read_to_string(dir.join("short_curve/keep_lane-seed0/telemetry.csv")).unwrap();
    assert!(telemetry.starts_with("frame,time_s,cross_track_m\n0,0.000,"), "{telemetry}");
}

/// An agent that drives straight and does `fault` at frame 3.
fn faulty(dir: &Path, name: &str, fault: &str) -> String {
    let script = format!(
        r#"import json, os, sys, time
def read():
    line = sys.stdin.buffer.readline()
    return json.loads(line) if line else None
def send(m):
    sys.stdout.write(json.dumps(m) + "\n")
    sys.stdout.flush()
print("pid", os.getpid(), file=sys.stderr, flush=True)
read()
send({{"type": "hello", "protocol": 1}})
read()
while True:
    o = read()
    if o is None or o["type"] == "end":
        break
    if o["frame"] == 3:
        {fault}
    send({{"type": "control", "accel": 0.0, "steer": 0.0}})
"#
    );
    let path = dir.join(format!("{name}.py"));
    fs::write(&path, script).unwrap();
    format!("{name}=python3 {}", path.display())
}

#[test]
fn faulty_agents_fail_their_own_episodes_and_the_run_goes_on() {
    let dir = tmp_dir("faulty");
    let out = dir.join("run");
    let agents = [
        faulty(&dir, "crash", r#"raise RuntimeError("boom")"#),
        faulty(&dir, "hang", "time.sleep(60)"),
        faulty(&dir, "nan", r#"send({"type": "control", "accel": float("nan"), "steer": 0.0})"#),
        faulty(&dir, "garbage", r#"print("I am not JSON", flush=True)"#),
        python_agent("keep_lane", "examples/agents/keep_lane.py"),
    ];
    let scene = test_scene("short_poles.yaml");
    let mut args = vec!["run", scene.to_str().unwrap(), "--seeds", "1", "--out", out.to_str().unwrap()];
    // A timeout well above a healthy reply (0.2 ms) on a loaded machine.
    args.extend(["--agent-timeout", "2", "--agents", "crash,hang,nan,garbage,keep_lane"]);
    for a in &agents {
        args.extend(["--agent-cmd", a]);
    }
    let stdout = ok(&drbench(&args));
    assert!(stdout.contains("5 episodes run"), "{stdout}");

    for (agent, reason) in [
        ("crash", "its output closed before a control: it exited (exit status: 1)"),
        ("hang", "no control within 2 s"),
        ("nan", "not a control: expected value at line 1 column 30: `{\"type\": \"control\", \"accel\": NaN"),
        ("garbage", "not a control: expected value at line 1 column 1: `I am not JSON`"),
    ] {
        let m = metrics(&out, &format!("short_poles/{agent}-seed0"));
        let failure = m["failure"].as_str().unwrap_or_default();
        assert!(failure.starts_with(&format!("agent `{agent}` at frame 3: {reason}")), "{agent}: {failure}");
        assert!(failure.ends_with("(its stderr is in agent.log)"), "{failure}");
        assert_eq!((m["finished"].as_bool(), m["frames"].as_u64()), (Some(false), Some(3)), "{m}");
        // The process is gone: killed if it hung, reaped either way.
        let log = fs::read_to_string(out.join(format!("short_poles/{agent}-seed0/agent.log"))).unwrap();
        let pid = log.lines().next().and_then(|l| l.strip_prefix("pid ")).expect("the agent logs its pid");
        assert!(!Path::new(&format!("/proc/{pid}")).exists(), "{agent}'s process {pid} is still there");
    }
    let crash_log = fs::read_to_string(out.join("short_poles/crash-seed0/agent.log")).unwrap();
    assert!(crash_log.contains("RuntimeError: boom"), "{crash_log}");
    let good = metrics(&out, "short_poles/keep_lane-seed0");
    assert!(good["finished"].as_bool().unwrap() && good.get("failure").is_none(), "{good}");

    let summary = fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(summary.contains("## Failed episodes"), "{summary}");
    assert!(summary.contains("- short_poles/hang-seed0: agent `hang` at frame 3: no control within 2 s"), "{summary}");
    let csv = fs::read_to_string(out.join("summary.csv")).unwrap();
    let crash_row = csv.lines().find(|l| l.starts_with("short_poles,crash,")).unwrap();
    assert!(crash_row.ends_with("(its stderr is in agent.log)"), "{crash_row}");
}

#[test]
fn the_scan_example_reads_the_binary_sweep() {
    let dir = tmp_dir("scan-side");
    let scene = test_scene("poles_left.yaml");
    let agent = python_agent("scan_side", "examples/agents/scan_side.py");
    let args = ["run", scene.to_str().unwrap(), "--agent-cmd", &agent, "--seeds", "1", "--agents", "scan_side"];
    ok(&drbench(&[&args[..], &["--out", dir.to_str().unwrap()]].concat()));
    let m = metrics(&dir, "poles_left/scan_side-seed0");
    assert_eq!(m["finished"].as_bool(), Some(true), "{m}");
    let csv = fs::read_to_string(dir.join("poles_left/scan_side-seed0/telemetry.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    assert_eq!(header, ["frame", "time_s", "returns_left", "returns_right", "target_d_m"]);
    // The poles stand on the left: it counts more returns there and moves toward them.
    let last: Vec<f64> = csv.lines().last().unwrap().split(',').map(|v| v.parse().unwrap()).collect();
    assert!(last[2] > last[3], "left {} right {}", last[2], last[3]);
    let lane_d = Scene::load(&scene).unwrap();
    let lane_d = lane_d.road.lane_center(lane_d.spec.ego.lane);
    assert!(last[4] > lane_d, "target {} from lane {lane_d}", last[4]);
}

#[test]
fn resume_redoes_an_external_agents_episodes_when_its_program_changes() {
    let dir = tmp_dir("resume-external");
    let script = dir.join("mine.py");
    fs::copy(root().join("examples/agents/keep_lane.py"), &script).unwrap();
    let out = dir.join("run");
    let agent = format!("mine=python3 {}", script.display());
    let scene = test_scene("short_poles.yaml");
    let args = ["run", scene.to_str().unwrap(), "--agent-cmd", &agent, "--agents", "mine", "--seeds", "1"];
    let run = || ok(&drbench(&[&args[..], &["--out", out.to_str().unwrap()]].concat()));
    assert!(run().contains("1 episodes run, 0 already finished"));
    assert!(run().contains("0 episodes run, 1 already finished"));
    fs::write(&script, fs::read_to_string(&script).unwrap() + "\n# changed\n").unwrap();
    assert!(run().contains("1 episodes run, 0 already finished"));
}

#[test]
fn the_protocol_documents_example_agent_drives_as_printed() {
    let doc = fs::read_to_string(root().join("docs/agent-protocol.md")).unwrap();
    let section = &doc[doc.find("## A complete agent").expect("the section is there")..];
    let start = section.find("```python\n").expect("a python block") + "```python\n".len();
    let code = &section[start..start + section[start..].find("```").unwrap()];
    let dir = tmp_dir("doc-agent");
    let script = dir.join("doc_agent.py");
    fs::write(&script, code).unwrap();
    let agent = format!("doc=python3 {}", script.display());
    let scene = test_scene("short_poles.yaml");
    let out = dir.join("run");
    let args = ["run", scene.to_str().unwrap(), "--agent-cmd", &agent, "--agents", "doc", "--seeds", "1"];
    ok(&drbench(&[&args[..], &["--out", out.to_str().unwrap()]].concat()));
    let m = metrics(&out, "short_poles/doc-seed0");
    assert_eq!((m["finished"].as_bool(), m["collisions"].as_u64()), (Some(true), Some(0)), "{m}");
}
