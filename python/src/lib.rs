//! `drbench._drbench`: the Rust side of the Python package. The Gymnasium
//! classes (`drbench.DriftEnv`, `drbench.DriftVectorEnv`) are Python
//! wrappers over `Env` and `VecEnv` here; `load_scene`, `World`,
//! `Odometry` and `run_episode` are the NumPy-level API. Every call catches
//! a Rust panic and raises it as `RuntimeError`; bad input raises
//! `ValueError` naming the file, the field or the argument.

mod api;
mod env;

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use numpy::ndarray::{Array1, Array2, Array3};
use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use env::{ActionKind, EnvConfig, EnvCore, Info, ObsArrays, StepOut, IMAGE};

/// Runs `f`, turning a Rust panic into a Python `RuntimeError`.
fn guarded<T>(what: &str, f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(panic) => {
            let msg = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "unknown panic".into());
            Err(PyRuntimeError::new_err(format!("{what}: internal error (a Rust panic): {msg}")))
        }
    }
}

/// Loads and validates a scene file, or raises `ValueError` naming the file and field.
fn load(path: &str) -> PyResult<sim::Scene> {
    sim::Scene::load(&PathBuf::from(path)).map_err(|e| PyValueError::new_err(e.to_string()))
}

fn action_kind(name: &str) -> PyResult<ActionKind> {
    match name {
        "offset" | "offset-stanley" => Ok(ActionKind::OffsetStanley),
        "offset-planner" => Ok(ActionKind::OffsetPlanner),
        "control" => Ok(ActionKind::Control),
        other => Err(PyValueError::new_err(format!(
            "action: `{other}` is not one of `offset` (Stanley tracks it), `offset-planner`, `control`"
        ))),
    }
}

fn config(scene: &str, action: &str, drl_weight: f64, points: bool, exact_phase: bool) -> PyResult<EnvConfig> {
    if !drl_weight.is_finite() || drl_weight < 0.0 {
        return Err(PyValueError::new_err(format!("drl_weight: {drl_weight} is not a non-negative number")));
    }
    Ok(EnvConfig { scene: Arc::new(load(scene)?), action: action_kind(action)?, drl_weight, points, exact_phase })
}

fn info_dict<'py>(py: Python<'py>, info: &Info) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("ape_xy_m", info.ape_xy_m)?;
    d.set_item("error_xy_m", info.error_xy_m)?;
    d.set_item("drl_m", info.drl_m)?;
    d.set_item("progress_m", info.progress_m)?;
    d.set_item("collisions", info.collisions)?;
    d.set_item("road_departures", info.road_departures)?;
    d.set_item("frame", info.frame)?;
    d.set_item("start_phase_m", info.start_phase_m)?;
    Ok(d)
}

/// The observation as a dict of arrays; `n` environments stacked on a first axis when given.
fn obs_dict<'py>(
    py: Python<'py>,
    obs: Vec<ObsArrays>,
    n: Option<usize>,
    sweep: (usize, usize),
) -> PyResult<Bound<'py, PyDict>> {
    let k = obs.len();
    let mut image = Vec::with_capacity(k * IMAGE.0 * IMAGE.1);
    let mut ego = Vec::with_capacity(k * 3);
    let mut points: Option<Vec<f32>> = obs.first().and_then(|o| o.points.as_ref()).map(|_| Vec::new());
    for o in obs {
        image.extend_from_slice(&o.image);
        ego.extend_from_slice(&o.ego);
        if let (Some(all), Some(p)) = (points.as_mut(), o.points) {
            all.extend_from_slice(&p);
        }
    }
    let d = PyDict::new(py);
    let shape = |rest: &[usize]| -> Vec<usize> {
        n.map(|n| vec![n]).unwrap_or_default().into_iter().chain(rest.iter().copied()).collect()
    };
    // The vectors move into NumPy: no copy per element.
    let to_array = |v: Vec<f32>, s: Vec<usize>| -> PyResult<Bound<'py, PyAny>> {
        Ok(numpy::ndarray::ArrayD::from_shape_vec(s, v)
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))?
            .into_pyarray(py)
            .into_any())
    };
    d.set_item("range_image", to_array(image, shape(&[IMAGE.0, IMAGE.1]))?)?;
    d.set_item("ego", to_array(ego, shape(&[3]))?)?;
    if let Some(p) = points {
        d.set_item("points", to_array(p, shape(&[sweep.0, sweep.1, 3]))?)?;
    }
    Ok(d)
}

fn action_vec(action: PyReadonlyArray1<'_, f64>) -> Vec<f64> {
    action.as_array().to_vec()
}

/// What `step` returns: (observation, reward, terminated, truncated, info).
type Step<'py> = (Bound<'py, PyDict>, f64, bool, bool, Bound<'py, PyDict>);

/// One drbench environment (the Rust side of `drbench.DriftEnv`).
#[pyclass(module = "drbench._drbench")]
struct Env {
    core: Mutex<EnvCore>,
}

#[pymethods]
impl Env {
    #[new]
    #[pyo3(signature = (scene, action = "offset", drl_weight = 0.01, points = false, exact_phase = false))]
    fn new(scene: &str, action: &str, drl_weight: f64, points: bool, exact_phase: bool) -> PyResult<Env> {
        guarded("Env", || {
            Ok(Env { core: Mutex::new(EnvCore::new(config(scene, action, drl_weight, points, exact_phase)?)) })
        })
    }

    /// The action's bounds as two lists, (low, high).
    fn action_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        let core = self.core.lock().expect("one caller at a time");
        core.config.action_bounds().into_iter().unzip()
    }

    /// The points' layout (rings, columns) of this scene's sensor.
    fn sweep_shape(&self) -> (usize, usize) {
        self.core.lock().expect("one caller at a time").config.sweep_shape()
    }

    /// The scene's name.
    fn scene_name(&self) -> String {
        self.core.lock().expect("one caller at a time").config.scene.name.clone()
    }

    /// Starts the episode of `seed`: (observation, info).
    fn reset<'py>(&self, py: Python<'py>, seed: u64) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyDict>)> {
        guarded("reset", || {
            let mut guard = self.core.lock().expect("one caller at a time");
            let core: &mut EnvCore = &mut guard;
            let shape = core.config.sweep_shape();
            let (obs, info) = py.detach(|| core.reset(seed));
            Ok((obs_dict(py, vec![obs], None, shape)?, info_dict(py, &info)?))
        })
    }

    /// One frame: (observation, reward, terminated, truncated, info); a bad
    /// action raises `ValueError` and changes nothing.
    fn step<'py>(&self, py: Python<'py>, action: PyReadonlyArray1<'py, f64>) -> PyResult<Step<'py>> {
        guarded("step", || {
            let action = action_vec(action);
            let mut guard = self.core.lock().expect("one caller at a time");
            let core: &mut EnvCore = &mut guard;
            let shape = core.config.sweep_shape();
            let out: StepOut = py.detach(|| core.step(&action)).map_err(|e| PyValueError::new_err(e.to_string()))?;
            Ok((
                obs_dict(py, vec![out.obs], None, shape)?,
                out.reward,
                out.terminated,
                out.truncated,
                info_dict(py, &out.info)?,
            ))
        })
    }

    /// The episode's metrics as `metrics.json` holds them (a JSON string),
    /// ending the episode; None before any reset.
    #[pyo3(signature = (agent = "python"))]
    fn finish(&self, agent: &str) -> PyResult<Option<String>> {
        guarded("finish", || {
            let mut core = self.core.lock().expect("one caller at a time");
            core.finish(agent)
                .map(|m| serde_json::to_string_pretty(&m).map_err(|e| PyRuntimeError::new_err(e.to_string())))
                .transpose()
        })
    }
}

/// N environments of one configuration, stepped in rayon's pool with the GIL
/// released (the Rust side of `drbench.DriftVectorEnv`). Autoreset is
/// Gymnasium's next-step mode: the step after an episode ends resets that
/// environment (with the next seed of its own sequence) and returns its first
/// observation, reward 0, neither terminated nor truncated.
#[pyclass(module = "drbench._drbench")]
struct VecEnv {
    envs: Mutex<Vec<Slot>>,
    sweep: (usize, usize),
}

struct Slot {
    core: EnvCore,
    seed: u64,
    needs_reset: bool,
}

#[pymethods]
impl VecEnv {
    #[new]
    #[pyo3(signature = (scene, num_envs, action = "offset", drl_weight = 0.01, points = false, exact_phase = false))]
    fn new(
        scene: &str,
        num_envs: usize,
        action: &str,
        drl_weight: f64,
        points: bool,
        exact_phase: bool,
    ) -> PyResult<VecEnv> {
        if num_envs == 0 || num_envs > 1024 {
            return Err(PyValueError::new_err(format!("num_envs: {num_envs} is not in 1..=1024")));
        }
        guarded("VecEnv", || {
            let config = config(scene, action, drl_weight, points, exact_phase)?;
            let sweep = config.sweep_shape();
            let envs = (0..num_envs)
                .map(|_| Slot { core: EnvCore::new(config.clone()), seed: 0, needs_reset: true })
                .collect();
            Ok(VecEnv { envs: Mutex::new(envs), sweep })
        })
    }

    /// Resets every environment, the i-th with `seeds[i]`: (observations, infos).
    fn reset<'py>(&self, py: Python<'py>, seeds: Vec<u64>) -> PyResult<(Bound<'py, PyDict>, Vec<Bound<'py, PyDict>>)> {
        guarded("reset", || {
            let mut guard = self.envs.lock().expect("one caller at a time");
            let envs: &mut Vec<Slot> = &mut guard;
            if seeds.len() != envs.len() {
                return Err(PyValueError::new_err(format!(
                    "seeds: {} given for {} environments",
                    seeds.len(),
                    envs.len()
                )));
            }
            let out: Vec<(ObsArrays, Info)> = py.detach(|| {
                parallel(envs, |slot, i| {
                    slot.seed = seeds[i];
                    slot.needs_reset = false;
                    slot.core.reset(seeds[i])
                })
            });
            let (obs, infos): (Vec<_>, Vec<_>) = out.into_iter().unzip();
            let n = obs.len();
            Ok((
                obs_dict(py, obs, Some(n), self.sweep)?,
                infos.iter().map(|i| info_dict(py, i)).collect::<PyResult<_>>()?,
            ))
        })
    }

    /// Steps every environment with its row of `actions` (num_envs x action
    /// length): (observations, rewards, terminated, truncated, infos). A bad
    /// row raises `ValueError` naming it, and no environment steps.
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &self,
        py: Python<'py>,
        actions: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<(
        Bound<'py, PyDict>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyArray1<bool>>,
        Vec<Bound<'py, PyDict>>,
    )> {
        guarded("step", || {
            let actions: Array2<f64> = actions.as_array().to_owned();
            let mut guard = self.envs.lock().expect("one caller at a time");
            let envs: &mut Vec<Slot> = &mut guard;
            if actions.nrows() != envs.len() {
                return Err(PyValueError::new_err(format!(
                    "actions: {} rows for {} environments",
                    actions.nrows(),
                    envs.len()
                )));
            }
            for (i, slot) in envs.iter().enumerate().filter(|(_, s)| !s.needs_reset) {
                slot.core
                    .check(&actions.row(i).to_vec())
                    .map_err(|e| PyValueError::new_err(format!("actions[{i}]: {e}")))?;
            }
            let out: Vec<StepOut> = py.detach(|| {
                parallel(envs, |slot, i| {
                    if slot.needs_reset {
                        slot.seed += 1;
                        slot.needs_reset = false;
                        let (obs, info) = slot.core.reset(slot.seed);
                        return StepOut { obs, info, ..StepOut::default() };
                    }
                    let out = slot.core.step(&actions.row(i).to_vec()).expect("checked above");
                    slot.needs_reset = out.terminated || out.truncated;
                    out
                })
            });
            let n = out.len();
            let rewards = Array1::from_iter(out.iter().map(|o| o.reward)).into_pyarray(py);
            let terminated = Array1::from_iter(out.iter().map(|o| o.terminated)).into_pyarray(py);
            let truncated = Array1::from_iter(out.iter().map(|o| o.truncated)).into_pyarray(py);
            let infos = out.iter().map(|o| info_dict(py, &o.info)).collect::<PyResult<Vec<_>>>()?;
            let obs = obs_dict(py, out.into_iter().map(|o| o.obs).collect(), Some(n), self.sweep)?;
            Ok((obs, rewards, terminated, truncated, infos))
        })
    }

    /// The number of environments.
    fn __len__(&self) -> usize {
        self.envs.lock().expect("one caller at a time").len()
    }
}

/// `f` on every slot, each a task of rayon's pool, as `drbench run` drives
/// its episodes: a slot's own parallel work (the lidar's sweep) is stolen
/// by whichever worker is idle, where threads of their own would wait on
/// the pool for it. Environments are independent and deterministic, so the
/// outcome is the same on any number of cores.
fn parallel<T: Send>(envs: &mut [Slot], f: impl Fn(&mut Slot, usize) -> T + Sync) -> Vec<T> {
    use rayon::prelude::*;
    envs.par_iter_mut().enumerate().with_max_len(1).map(|(i, slot)| f(slot, i)).collect()
}

/// A `(rings, columns, 3)` array of `points` as float32, for `World.sweep`.
fn points_array(
    py: Python<'_>,
    rings: usize,
    columns: usize,
    flat: Vec<f32>,
) -> PyResult<Bound<'_, numpy::PyArray3<f32>>> {
    Ok(Array3::from_shape_vec((rings, columns, 3), flat)
        .map_err(|e| PyRuntimeError::new_err(e.to_string()))?
        .into_pyarray(py))
}

/// The extension module.
#[pymodule]
fn _drbench(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", drbench::VERSION)?;
    m.add_class::<Env>()?;
    m.add_class::<VecEnv>()?;
    api::register(m)?;
    Ok(())
}
