//! The Python classes: one environment (`CoreEnv`) and many stepped together on Rust threads (`CoreVectorEnv`); the PettingZoo and Gymnasium wrappers in `corral/` sit on them.

use std::path::PathBuf;
use std::sync::Arc;

use numpy::ndarray::{Array1, Array2, Array3};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3, PyReadonlyArray2, PyReadonlyArray3};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rayon::prelude::*;

use corral::WorldSpec;
use corral::world::Algorithm;

use crate::episode::{Controlled, Episode, EpisodeSettings, EpisodeStep, RewardWeights};
use crate::observation_layout::ObservationLayout;

fn algorithm(name: &str) -> PyResult<Algorithm> {
    match name {
        "adaptive" => Ok(Algorithm::Adaptive),
        "rigid" => Ok(Algorithm::Rigid),
        "patrol" => Ok(Algorithm::Patrol),
        "scripted" => Ok(Algorithm::Scripted),
        other => Err(PyValueError::new_err(format!(
            "algorithm: unknown `{other}` (adaptive, rigid, patrol, scripted)"
        ))),
    }
}

#[allow(clippy::too_many_arguments)]
fn settings(
    world: &str,
    controlled: &str,
    algorithm_name: Option<&str>,
    k_hunters: usize,
    k_targets: usize,
    k_surfaces: usize,
    k_messages: usize,
    global_state: bool,
    rewards: (f64, f64, f64, f64),
    log_stem: Option<String>,
) -> PyResult<EpisodeSettings> {
    let spec = WorldSpec::load(std::path::Path::new(world))
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let controlled = match controlled {
        "hunters" => Controlled::Hunters,
        "targets" => Controlled::Targets,
        "none" => Controlled::Nobody,
        other => {
            return Err(PyValueError::new_err(format!(
                "controlled: `{other}` is not hunters, targets or none"
            )));
        }
    };
    let proximity = match controlled {
        Controlled::Targets => spec.file.targets.model.proximity.angles_deg.len(),
        _ => spec.file.hunters.model.proximity.angles_deg.len(),
    };
    Ok(EpisodeSettings {
        spec: Arc::new(spec),
        controlled,
        algorithm: algorithm_name.map(algorithm).transpose()?,
        layout: ObservationLayout {
            hunters: k_hunters,
            targets: k_targets,
            surfaces: k_surfaces,
            messages: k_messages,
            proximity,
        },
        global_state,
        rewards: RewardWeights {
            capture: rewards.0,
            time: rewards.1,
            energy: rewards.2,
            collision: rewards.3,
        },
        log_stem: log_stem.map(PathBuf::from),
        live_port: None,
    })
}

fn runtime(error: String) -> PyErr {
    PyRuntimeError::new_err(error)
}

/// The per-agent infos of one step, and its events.
fn infos<'py>(py: Python<'py>, step: &EpisodeStep) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    let agents = PyList::empty(py);
    for a in &step.agents {
        let info = PyDict::new(py);
        info.set_item("contacts", a.contacts)?;
        info.set_item("max_impact_speed_cm_s", a.max_impact_speed_cm_s)?;
        info.set_item("energy_used_fraction", a.energy_used_fraction)?;
        info.set_item("terminated", a.terminated)?;
        agents.append(info)?;
    }
    dict.set_item("agents", agents)?;
    let events = PyList::empty(py);
    for (time_s, kind, text) in &step.events {
        events.append((time_s, kind.as_str(), text.as_str()))?;
    }
    dict.set_item("events", events)?;
    Ok(dict)
}

fn actions_of(
    array: &numpy::ndarray::ArrayView2<'_, f32>,
    agents: usize,
) -> PyResult<Vec<[f32; 2]>> {
    if array.shape() != [agents, 2] {
        return Err(PyValueError::new_err(format!(
            "actions: shape {:?}, expected ({agents}, 2)",
            array.shape()
        )));
    }
    Ok(array.rows().into_iter().map(|r| [r[0], r[1]]).collect())
}

/// One corral world as an environment.
#[pyclass(unsendable)]
pub struct CoreEnv {
    settings: EpisodeSettings,
    episode: Option<Episode>,
}

#[pymethods]
impl CoreEnv {
    #[new]
    #[pyo3(signature = (world, controlled, algorithm, k_hunters, k_targets, k_surfaces, k_messages, global_state, rewards, log_stem, live_port=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        world: &str,
        controlled: &str,
        algorithm: Option<&str>,
        k_hunters: usize,
        k_targets: usize,
        k_surfaces: usize,
        k_messages: usize,
        global_state: bool,
        rewards: (f64, f64, f64, f64),
        log_stem: Option<String>,
        live_port: Option<u16>,
    ) -> PyResult<Self> {
        let mut settings = settings(
            world,
            controlled,
            algorithm,
            k_hunters,
            k_targets,
            k_surfaces,
            k_messages,
            global_state,
            rewards,
            log_stem,
        )?;
        settings.live_port = live_port;
        Ok(Self {
            settings,
            episode: None,
        })
    }

    /// Start an episode on `seed`: the agents' robot indices and their
    /// first observations, (agents, obs_dim) float32.
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seed: u64,
    ) -> PyResult<(Vec<usize>, Bound<'py, PyArray2<f32>>)> {
        if let Some(mut old) = self.episode.take() {
            old.finish().map_err(runtime)?;
        }
        let episode = Episode::start(&self.settings, seed).map_err(runtime)?;
        let agents = episode.agents.clone();
        let observations = self.observations(&episode).into_pyarray(py);
        self.episode = Some(episode);
        Ok((agents, observations))
    }

    /// One control period: (observations, rewards, terminated, truncated, infos).
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArray2<'py, f32>,
    ) -> PyResult<(
        Bound<'py, PyArray2<f32>>,
        Bound<'py, PyArray1<f64>>,
        bool,
        bool,
        Bound<'py, PyDict>,
    )> {
        let episode = self
            .episode
            .as_mut()
            .ok_or_else(|| PyRuntimeError::new_err("step before reset"))?;
        let actions = actions_of(&actions.as_array(), episode.agents.len())?;
        let step = episode.step(&actions).map_err(runtime)?;
        let episode = self.episode.as_ref().expect("just stepped");
        let rewards: Array1<f64> = step.agents.iter().map(|a| a.reward).collect();
        Ok((
            self.observations(episode).into_pyarray(py),
            rewards.into_pyarray(py),
            step.terminated,
            step.truncated,
            infos(py, &step)?,
        ))
    }

    /// The agents' robot indices and the observation's length, from an
    /// episode that is built and dropped (no log is written).
    fn probe(&self) -> PyResult<(Vec<usize>, usize)> {
        let mut settings = self.settings.clone();
        settings.log_stem = None;
        settings.live_port = None;
        let episode = Episode::start(&settings, 0).map_err(runtime)?;
        Ok((
            episode.agents.clone(),
            Episode::observation_dim(&settings, episode.sim.robot_count()),
        ))
    }

    /// The arena now, drawn `width_px` wide: (height, width, 3) uint8 RGB.
    fn render_rgb<'py>(
        &self,
        py: Python<'py>,
        width_px: u32,
    ) -> PyResult<Bound<'py, PyArray3<u8>>> {
        let episode = self
            .episode
            .as_ref()
            .ok_or_else(|| PyRuntimeError::new_err("render before reset"))?;
        let (rgb, w, h) = corral::logging::arena_image(&episode.sim, width_px);
        let image = Array3::from_shape_vec((h as usize, w as usize, 3), rgb)
            .expect("height x width x 3 bytes");
        Ok(image.into_pyarray(py))
    }

    /// The port the episode's live view is served on, if it is.
    fn live_port(&self) -> Option<u16> {
        self.episode.as_ref().and_then(|e| e.live_port)
    }

    /// Simulated seconds so far.
    fn time_s(&self) -> f64 {
        self.episode.as_ref().map_or(0.0, |e| e.sim.time_s())
    }

    /// The run's summary (what `corral run --summary-json` writes) as JSON text.
    fn summary_json(&self) -> PyResult<String> {
        let episode = self
            .episode
            .as_ref()
            .ok_or_else(|| PyRuntimeError::new_err("no episode yet"))?;
        serde_json::to_string(&episode.sim.summary(0.0)).map_err(|e| runtime(e.to_string()))
    }

    /// Finish the episode's log, if any (its summary stays readable).
    fn close(&mut self) -> PyResult<()> {
        if let Some(episode) = self.episode.as_mut() {
            episode.finish().map_err(runtime)?;
        }
        Ok(())
    }

    /// The observation vector's slot names.
    fn slot_names(&self) -> Vec<String> {
        let mut names = self.settings.layout.slot_names();
        if self.settings.global_state {
            let robots =
                self.settings.spec.file.hunters.count + self.settings.spec.file.targets.count;
            for r in 0..robots {
                for s in [
                    "x_fraction",
                    "y_fraction",
                    "cos_heading",
                    "sin_heading",
                    "kind",
                ] {
                    names.push(format!("global.robot{r}.{s}"));
                }
            }
        }
        names
    }

    /// Seconds of simulated time per step (one control period).
    fn control_period_s(&self) -> f64 {
        let spec = &self.settings.spec;
        spec.dt_s() * spec.steps_per_control() as f64
    }
}

impl CoreEnv {
    fn observations(&self, episode: &Episode) -> Array2<f32> {
        let robots = episode.sim.robot_count();
        let dim = Episode::observation_dim(&self.settings, robots);
        let mut flat = Vec::with_capacity(dim * episode.agents.len());
        episode.observations(&mut flat);
        Array2::from_shape_vec((episode.agents.len(), dim), flat).expect("agents x dim values")
    }
}

/// Many environments of one world, stepped together on Rust threads
/// (rayon), each one run single-threaded; an episode that ends is reset
/// at once with the next seed, as Gymnasium's vector environments do.
#[pyclass(unsendable)]
pub struct CoreVectorEnv {
    settings: EpisodeSettings,
    episodes: Vec<Episode>,
    next_seed: u64,
    agents: usize,
    dim: usize,
}

#[pymethods]
impl CoreVectorEnv {
    #[new]
    #[pyo3(signature = (world, num_envs, controlled, algorithm, k_hunters, k_targets, k_surfaces, k_messages, global_state, rewards))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        world: &str,
        num_envs: usize,
        controlled: &str,
        algorithm: Option<&str>,
        k_hunters: usize,
        k_targets: usize,
        k_surfaces: usize,
        k_messages: usize,
        global_state: bool,
        rewards: (f64, f64, f64, f64),
    ) -> PyResult<Self> {
        if num_envs == 0 {
            return Err(PyValueError::new_err("num_envs: must be at least 1"));
        }
        let settings = settings(
            world,
            controlled,
            algorithm,
            k_hunters,
            k_targets,
            k_surfaces,
            k_messages,
            global_state,
            rewards,
            None,
        )?;
        let probe = Episode::start(&settings, 0).map_err(runtime)?;
        let agents = probe.agents.len();
        let dim = Episode::observation_dim(&settings, probe.sim.robot_count());
        Ok(Self {
            settings,
            episodes: Vec::new(),
            next_seed: 0,
            agents,
            dim,
        })
    }

    /// Start episodes on `seeds`: one per environment in order when the
    /// batch has none yet or `indices` is `None`, else one for each of
    /// `indices` (the others keep running). Returns every environment's
    /// observation (num_envs, agents, obs_dim). Later resets take seeds
    /// after the largest used so far.
    #[pyo3(signature = (seeds, indices=None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seeds: Vec<u64>,
        indices: Option<Vec<usize>>,
    ) -> PyResult<Bound<'py, PyArray3<f32>>> {
        let indices = match indices {
            Some(indices) if !self.episodes.is_empty() => indices,
            _ => (0..seeds.len()).collect(),
        };
        if indices.len() != seeds.len() {
            return Err(PyValueError::new_err(format!(
                "seeds: {} given for {} environments",
                seeds.len(),
                indices.len()
            )));
        }
        let settings = self.settings.clone();
        let started: Result<Vec<Episode>, String> = py.detach(|| {
            seeds
                .par_iter()
                .map(|&seed| Episode::start(&settings, seed))
                .collect()
        });
        let started = started.map_err(runtime)?;
        if self.episodes.is_empty() {
            self.episodes = started;
        } else {
            for (&e, episode) in indices.iter().zip(started) {
                self.episodes[e] = episode;
            }
        }
        if let Some(&largest) = seeds.iter().max() {
            self.next_seed = self.next_seed.max(largest.saturating_add(1));
        }
        Ok(self.observations().into_pyarray(py))
    }

    /// The seed the next reset without seeds starts from.
    fn next_seed(&self) -> u64 {
        self.next_seed
    }

    /// Step every environment one control period with `actions`
    /// (num_envs, agents, 2), every entry finite. Returns observations,
    /// rewards (num_envs, agents), each environment's reward summed over
    /// its agents (num_envs), terminated and truncated (num_envs), and the
    /// observations the ended episodes finished on, in environment order
    /// (ended, agents, obs_dim), before their environments were reset
    /// (None when none ended). The check and the sums are done here:
    /// numpy's `isfinite().all()` and `sum(axis=1)` on arrays this small
    /// were a tenth of a paper-world step.
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArray3<'py, f32>,
    ) -> PyResult<(
        Bound<'py, PyArray3<f32>>,
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyArray1<bool>>,
        Option<Bound<'py, PyArray3<f32>>>,
    )> {
        let view = actions.as_array();
        let (envs, agents) = (self.episodes.len(), self.agents);
        if view.shape() != [envs, agents, 2] {
            return Err(PyValueError::new_err(format!(
                "actions: shape {:?}, expected ({envs}, {agents}, 2)",
                view.shape()
            )));
        }
        if !view.iter().all(|a| a.is_finite()) {
            return Err(PyValueError::new_err("actions: holds NaN or infinity"));
        }
        let per_env: Vec<Vec<[f32; 2]>> = view
            .outer_iter()
            .map(|env| env.rows().into_iter().map(|r| [r[0], r[1]]).collect())
            .collect();
        // One world steps on this thread: handing it to the pool would cost
        // a thread wake-up per step (a quarter of a paper-world step).
        let steps: Result<Vec<EpisodeStep>, String> = if self.episodes.len() == 1 {
            self.episodes
                .iter_mut()
                .zip(&per_env)
                .map(|(episode, actions)| episode.step(actions))
                .collect()
        } else {
            py.detach(|| {
                self.episodes
                    .par_iter_mut()
                    .zip(per_env.par_iter())
                    .map(|(episode, actions)| episode.step(actions))
                    .collect()
            })
        };
        let steps = steps.map_err(runtime)?;
        let mut rewards = Array2::<f64>::zeros((envs, agents));
        let mut reward_sums = Array1::<f64>::zeros(envs);
        let mut ended = Vec::new();
        let mut final_flat = Vec::new();
        for (e, step) in steps.iter().enumerate() {
            for (a, agent) in step.agents.iter().enumerate() {
                rewards[[e, a]] = agent.reward;
                reward_sums[e] += agent.reward;
            }
            if step.terminated || step.truncated {
                self.episodes[e].observations(&mut final_flat);
                ended.push(e);
            }
        }
        let final_observations = if ended.is_empty() {
            None
        } else {
            Some(
                Array3::from_shape_vec((ended.len(), agents, self.dim), final_flat)
                    .expect("ended x agents x dim values")
                    .into_pyarray(py),
            )
        };
        // Reset the ended ones, each with the next seed, in index order.
        // (Only when one ended: handing even an empty list to the pool
        // costs a thread wake-up.)
        if !ended.is_empty() {
            let seeds: Vec<(usize, u64)> = ended
                .iter()
                .enumerate()
                .map(|(k, &e)| (e, self.next_seed + k as u64))
                .collect();
            self.next_seed += ended.len() as u64;
            let settings = self.settings.clone();
            let fresh: Result<Vec<(usize, Episode)>, String> = py.detach(|| {
                seeds
                    .par_iter()
                    .map(|&(e, seed)| Episode::start(&settings, seed).map(|ep| (e, ep)))
                    .collect()
            });
            for (e, episode) in fresh.map_err(runtime)? {
                self.episodes[e] = episode;
            }
        }
        let terminated: Array1<bool> = steps.iter().map(|s| s.terminated).collect();
        let truncated: Array1<bool> = steps.iter().map(|s| s.truncated).collect();
        Ok((
            self.observations().into_pyarray(py),
            rewards.into_pyarray(py),
            reward_sums.into_pyarray(py),
            terminated.into_pyarray(py),
            truncated.into_pyarray(py),
            final_observations,
        ))
    }

    /// Agents per environment and the observation's length.
    fn shape(&self) -> (usize, usize) {
        (self.agents, self.dim)
    }
}

impl CoreVectorEnv {
    fn observations(&self) -> Array3<f32> {
        let mut flat = Vec::with_capacity(self.episodes.len() * self.agents * self.dim);
        for episode in &self.episodes {
            episode.observations(&mut flat);
        }
        Array3::from_shape_vec((self.episodes.len(), self.agents, self.dim), flat)
            .expect("envs x agents x dim values")
    }
}
