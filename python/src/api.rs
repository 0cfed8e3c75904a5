//! The NumPy-level API: a scene's facts, a world stepped by hand with its
//! sweeps as arrays, the odometry on arrays, and whole episodes with a
//! built-in or a Python agent, their metrics those of `drbench run`.

use std::sync::Mutex;

use agents::{Action, Agent, AgentFault, AgentKind, Observation};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray1, PyReadonlyArray3};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::{guarded, load, points_array};

/// The facts of a scene file, after validation: `ValueError` names the
/// file and the field of a bad one.
#[pyfunction]
fn load_scene<'py>(py: Python<'py>, path: &str) -> PyResult<Bound<'py, PyDict>> {
    guarded("load_scene", || {
        let s = load(path)?;
        let d = PyDict::new(py);
        d.set_item("name", &s.name)?;
        d.set_item("file", s.file.display().to_string())?;
        d.set_item("road_length_m", s.road.length())?;
        d.set_item("road_width_m", s.road.width)?;
        d.set_item("run_length_m", s.spec.ego.run_length)?;
        d.set_item("v_des_mps", s.spec.ego.v_des)?;
        d.set_item("lane_d_m", s.spec.ego.d.unwrap_or_else(|| s.road.lane_center(s.spec.ego.lane)))?;
        d.set_item("primitives", sim::layout::static_primitives(&s).len())?;
        d.set_item("traffic", s.spec.traffic.len())?;
        d.set_item("sweep_shape", (s.lidar.rings, s.lidar.columns))?;
        Ok(d)
    })
}

/// A world stepped by hand: no agent, no odometry.
#[pyclass(module = "drbench._drbench")]
struct World {
    world: Mutex<sim::World>,
    scan: Mutex<sim::Scan>,
}

#[pymethods]
impl World {
    #[new]
    #[pyo3(signature = (scene, seed = 0))]
    fn new(scene: &str, seed: u64) -> PyResult<World> {
        guarded("World", || {
            let world = sim::World::new(&load(scene)?, seed);
            let scan = world.initial_scan();
            Ok(World { world: Mutex::new(world), scan: Mutex::new(scan) })
        })
    }

    /// One control period with (acceleration m/s^2, steering rad); returns
    /// the new sweep (as `sweep()`).
    fn step<'py>(&self, py: Python<'py>, accel: f64, steer: f64) -> PyResult<Bound<'py, PyDict>> {
        if !accel.is_finite() || !steer.is_finite() {
            return Err(PyValueError::new_err(format!("step: accel {accel} and steer {steer} must be finite")));
        }
        guarded("World.step", || {
            let mut guard = self.world.lock().expect("one caller at a time");
            let world: &mut sim::World = &mut guard;
            let (scan, _) = py.detach(|| world.step(sim::Control { accel, steer }));
            drop(guard);
            *self.scan.lock().expect("one caller at a time") = scan;
            self.sweep(py)
        })
    }

    /// The latest sweep: `points` (rings x columns x 3, sensor frame, m; 0
    /// where no return), `range` (rings x columns, m; 0 where none),
    /// `column_time` (s after `stamp`), `stamp` (s) and `frame`.
    fn sweep<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let scan = self.scan.lock().expect("one caller at a time");
        let d = PyDict::new(py);
        d.set_item(
            "points",
            points_array(py, scan.rings, scan.columns, scan.points.iter().flatten().copied().collect())?,
        )?;
        let range = Array2::from_shape_vec((scan.rings, scan.columns), scan.range.clone())
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        d.set_item("range", range.into_pyarray(py))?;
        d.set_item("column_time", scan.column_time.clone().into_pyarray(py))?;
        d.set_item("stamp", scan.stamp)?;
        d.set_item("frame", scan.frame)?;
        Ok(d)
    }

    /// The ego's state: x, y, yaw (rad), speed (m/s), s and d (m), and the simulated time (s).
    fn ego<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let world = self.world.lock().expect("one caller at a time");
        let st = world.ego_state();
        let (s, d_) = world.ego_frenet();
        let d = PyDict::new(py);
        for (k, v) in [
            ("x", st.pose.x),
            ("y", st.pose.y),
            ("yaw", st.pose.yaw),
            ("speed", st.speed),
            ("s", s),
            ("d", d_),
            ("time", world.time),
        ] {
            d.set_item(k, v)?;
        }
        Ok(d)
    }
}

/// The built-in LOAM-style odometry on sweeps given as arrays.
#[pyclass(module = "drbench._drbench")]
struct Odometry {
    loam: Mutex<odometry::Loam>,
}

#[pymethods]
impl Odometry {
    #[new]
    fn new() -> Odometry {
        Odometry { loam: Mutex::new(odometry::Loam::new(odometry::OdometryConfig::default())) }
    }

    /// Registers one organised sweep: `points` (rings x columns x 3, m, the
    /// sensor frame at each column's firing; NaN or all-zero where no
    /// return) and `times` (columns, the sweep fraction in [0, 1] at which
    /// each column fired). Returns the sensor pose at the sweep's end in the
    /// first sweep's frame, a 4 x 4 matrix.
    fn register<'py>(
        &self,
        py: Python<'py>,
        points: PyReadonlyArray3<'py, f64>,
        times: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let p = points.as_array();
        let t = times.as_array();
        let (rings, columns, three) = p.dim();
        if three != 3 || t.len() != columns || rings == 0 || rings > 1024 || columns > 100_000 {
            return Err(PyValueError::new_err(format!(
                "register: points must be (rings <= 1024, columns, 3) and times (columns,); got {:?} and {:?}",
                p.dim(),
                t.len()
            )));
        }
        if let Some(bad) = t.iter().find(|v| !(0.0..=1.0).contains(*v)) {
            return Err(PyValueError::new_err(format!("register: times must be sweep fractions in [0, 1], got {bad}")));
        }
        let sweep = odometry::Sweep::from_organised(rings, columns, |r, c| {
            let q = [p[[r, c, 0]], p[[r, c, 1]], p[[r, c, 2]]];
            let none = q.iter().any(|v| !v.is_finite()) || q == [0.0; 3];
            (!none).then_some((q, t[c]))
        });
        guarded("Odometry.register", || {
            let mut guard = self.loam.lock().expect("one caller at a time");
            let loam: &mut odometry::Loam = &mut guard;
            let estimate = py.detach(|| loam.process(&sweep));
            let m = estimate.pose.to_homogeneous();
            Ok(Array2::from_shape_fn((4, 4), |(i, j)| m[(i, j)]).into_pyarray(py))
        })
    }
}

/// A Python callable as an agent: called with the observation's dict, it
/// returns (acceleration, steering); an exception or a bad reply ends its
/// episode as failed, as an external agent's fault does.
struct PythonAgent {
    call: Py<PyAny>,
}

impl Agent for PythonAgent {
    fn name(&self) -> &str {
        "python"
    }
    fn reset(&mut self) {}
    fn act(&mut self, obs: &Observation) -> Result<Action, AgentFault> {
        Python::attach(|py| {
            let d = PyDict::new(py);
            let e = &obs.ego;
            let set = |k: &str, v: f64| d.set_item(k, v);
            for (k, v) in [
                ("time", obs.time),
                ("speed", e.state.speed),
                ("s", e.s),
                ("d", e.d),
                ("heading_error", e.heading_error),
                ("v_des", obs.v_des),
                ("lane_d", obs.lane_d),
            ] {
                set(k, v).map_err(|err| AgentFault(err.to_string()))?;
            }
            let reply =
                self.call.call1(py, (d,)).map_err(|err| AgentFault(format!("the Python agent raised {err}")))?;
            let (accel, steer): (f64, f64) = reply
                .extract(py)
                .map_err(|_| AgentFault("the Python agent must return (acceleration, steering)".into()))?;
            if !accel.is_finite() || !steer.is_finite() {
                return Err(AgentFault(format!("the Python agent returned ({accel}, {steer})")));
            }
            Ok(Action { control: sim::Control { accel, steer }, ..Action::default() })
        })
    }
}

/// Runs one whole episode of `scene` with `agent` (a built-in's name, or a
/// callable taking the observation's dict and returning (acceleration,
/// steering)) on `seed`'s repeat drive, as `drbench run` does, and returns
/// its metrics as `metrics.json` holds them (a JSON string).
#[pyfunction]
#[pyo3(signature = (scene, agent, seed = 0, exact_phase = false))]
fn run_episode(
    py: Python<'_>,
    scene: &str,
    agent: &Bound<'_, PyAny>,
    seed: u64,
    exact_phase: bool,
) -> PyResult<String> {
    guarded("run_episode", || {
        let scene = load(scene)?;
        let mut driver: Box<dyn Agent> = if let Ok(name) = agent.extract::<String>() {
            let kind = name.parse::<AgentKind>().map_err(|e| PyValueError::new_err(format!("agent: {e}")))?;
            kind.build(None).map_err(|e| PyValueError::new_err(e.to_string()))?
        } else if agent.is_callable() {
            Box::new(PythonAgent { call: agent.clone().unbind() })
        } else {
            return Err(PyValueError::new_err("agent: give a built-in agent's name or a callable"));
        };
        let (moved, phase) = drbench::episode::repeat::seed_drive(&scene, seed, exact_phase);
        // A Python agent takes the GIL back itself at every frame.
        let mut out = py.detach(|| drbench::episode::run_episode(&moved, driver.as_mut(), seed));
        out.metrics.start_phase_m = phase;
        serde_json::to_string_pretty(&out.metrics).map_err(|e| PyRuntimeError::new_err(e.to_string()))
    })
}

/// Adds the API to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(load_scene, m)?)?;
    m.add_function(wrap_pyfunction!(run_episode, m)?)?;
    m.add_class::<World>()?;
    m.add_class::<Odometry>()?;
    Ok(())
}
