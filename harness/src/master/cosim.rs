//! The controller FMU as the learning loop's controller: each step sets the observation,
//! calls `fmi2DoStep` and reads the action and what the decision cost; the end of an episode is
//! a step with `episode_end` set, in which the FMU learns.

use super::archive::UnpackedFmu;
use super::instance::FmiInstance;
use super::slave::SlaveError;
use crate::error::JobError;
use crate::loop_controller::{EpisodeEnd, FmuSummary, LoopController, StepDecision};
use limbic::agent::Method;
use limbic::task::TaskConfig;
use limbic_controller_fmu::variables as v;
use std::time::Instant;

pub struct FmuController {
    slave: Box<dyn FmiInstance>,
    resident_before: u64,
    observation: Vec<u32>,
    action: Vec<u32>,
    emotion: bool,
    /// Episodes acted at random before learning starts (no decision, no emotion reading).
    warmup_episodes: i32,
    time: f64,
    dt: f64,
    buf: Vec<f64>,
    /// A continuing run: the FMU's episode_return, kept_out and out_of_range (which count since
    /// the episode began) when the window started.
    window_start: (f64, i32, i32),
    /// With `controller.action_delay = 1` this loop is a Jacobi master: the plant applies the
    /// FMU's previous output over each period (zeros at an episode's start).
    delayed: Option<Vec<f64>>,
}

impl From<SlaveError> for JobError {
    fn from(e: SlaveError) -> Self {
        JobError::Fmu(e.to_string())
    }
}

impl FmuController {
    /// Instantiate `fmu` (unpacked) with `method` and `seed`, and initialise it.
    pub fn new(
        fmu: &UnpackedFmu,
        task: &TaskConfig,
        method: Method,
        seed: u64,
        echo_log: bool,
    ) -> Result<Self, JobError> {
        let resident_before = crate::loop_controller::resident_bytes();
        let mut slave = super::instance::open(fmu, "controller", echo_log, echo_log)?;
        let seed = i32::try_from(seed)
            .map_err(|_| JobError::Fmu(format!("seed {seed} does not fit the FMU's Integer")))?;
        let mut params = v::method_parameters(method);
        params.push((v::SEED, seed));
        let (vrs, vals): (Vec<u32>, Vec<i32>) = params.into_iter().unzip();
        slave.set_integer(&vrs, &vals)?;
        slave.initialize(0.0)?;
        let (observation, action) = crate::fmu_build::controller_ports(task);
        Ok(FmuController {
            slave,
            resident_before,
            observation,
            action,
            emotion: matches!(method, Method::Emotion),
            warmup_episodes: task.controller.warmup_episodes as i32,
            time: 0.0,
            dt: task.control_dt,
            buf: Vec::new(),
            window_start: (0.0, 0, 0),
            delayed: (task.controller.action_delay == 1).then(|| vec![0.0; task.action_dim()]),
        })
    }

    fn advance(&mut self, obs: &[f64], end: bool) -> Result<(), JobError> {
        self.slave.set_real(&self.observation, obs)?;
        self.slave.set_boolean(&[v::EPISODE_END], &[end])?;
        self.slave.do_step(self.time, self.dt)?;
        self.time += self.dt;
        Ok(())
    }

    fn reals(&mut self, vrs: &[u32]) -> Result<Vec<f64>, JobError> {
        self.buf.resize(vrs.len(), 0.0);
        self.slave.get_real(vrs, &mut self.buf)?;
        Ok(self.buf.clone())
    }

    /// The instance, for saving its state.
    pub fn slave(&mut self) -> &mut dyn FmiInstance {
        &mut *self.slave
    }
}

impl LoopController for FmuController {
    fn step(&mut self, obs: &[f64], _episode: u32) -> Result<StepDecision, JobError> {
        self.advance(obs, false)?;
        let mut action = self.reals(&self.action.clone())?;
        if let Some(previous) = &mut self.delayed {
            std::mem::swap(previous, &mut action);
        }
        let r = self.reals(&[v::DECISION_TIME, v::EMOTION, v::SPE, v::RPE])?;
        let mut ints = [0i32; 3];
        self.slave
            .get_integer(&[v::HORIZON_USED, v::ITERATIONS, v::EPISODES], &mut ints)?;
        let decided = ints[2] >= self.warmup_episodes;
        Ok(StepDecision {
            action,
            seconds: r[0],
            horizon: ints[0] as usize,
            iterations: ints[1] as usize,
            emotion: (self.emotion && decided).then_some((r[1], r[2], r[3])),
        })
    }

    fn end_episode(&mut self, obs: &[f64], _episode: u32) -> Result<EpisodeEnd, JobError> {
        let t = Instant::now();
        self.advance(obs, true)?;
        let learning_seconds = t.elapsed().as_secs_f64();
        if let Some(previous) = &mut self.delayed {
            previous.iter_mut().for_each(|u| *u = 0.0);
        }
        let r = self.reals(&[v::EPISODE_RETURN, v::CRITIC_LOSS, v::ERS])?;
        let mut counts = [0i32; 2];
        self.slave
            .get_integer(&[v::KEPT_OUT, v::OUT_OF_RANGE], &mut counts)?;
        Ok(EpisodeEnd {
            total_reward: r[0],
            learning_seconds,
            critic_loss: r[1],
            ers: self.emotion.then_some(r[2]),
            kept_out: counts[0].max(0) as usize,
            out_of_range: counts[1].max(0) as usize,
        })
    }

    fn end_window(&mut self) -> Result<EpisodeEnd, JobError> {
        let r = self.reals(&[v::EPISODE_RETURN, v::CRITIC_LOSS])?;
        let mut counts = [0i32; 2];
        self.slave
            .get_integer(&[v::KEPT_OUT, v::OUT_OF_RANGE], &mut counts)?;
        let (ret, kept, out) =
            std::mem::replace(&mut self.window_start, (r[0], counts[0], counts[1]));
        Ok(EpisodeEnd {
            total_reward: r[0] - ret,
            learning_seconds: 0.0,
            critic_loss: r[1],
            ers: None,
            kept_out: (counts[0] - kept).max(0) as usize,
            out_of_range: (counts[1] - out).max(0) as usize,
        })
    }

    fn finish(&mut self, out: &std::path::Path) -> Result<Option<FmuSummary>, JobError> {
        let resident_after = crate::loop_controller::resident_bytes();
        let bytes = self.slave.serialize_state()?;
        limbic::persist::write_atomic(&out.join("controller_state.bin"), &bytes)?;
        Ok(Some(FmuSummary {
            state_bytes: bytes.len(),
            resident_bytes_before: self.resident_before,
            resident_bytes_after: resident_after,
            resident_bytes_peak: crate::loop_controller::peak_resident_bytes(),
        }))
    }
}

/// Package `task`'s controller FMU into `dir` (with the library next to this executable) and
/// unpack it into `dir/unpacked`; returns the unpacked folder, ready for
/// [`crate::jobs::run::Backend::Fmu`].
pub fn prepare_controller_fmu(
    task: &TaskConfig,
    dir: &std::path::Path,
) -> Result<std::path::PathBuf, JobError> {
    prepare_controller_fmu_for(limbic_fmi::Version::Fmi2, task, dir)
}

/// [`prepare_controller_fmu`] in either standard.
pub fn prepare_controller_fmu_for(
    version: limbic_fmi::Version,
    task: &TaskConfig,
    dir: &std::path::Path,
) -> Result<std::path::PathBuf, JobError> {
    let library = crate::fmu_build::locate_library(crate::fmu_build::CONTROLLER_LIBRARY)
        .map_err(|e| JobError::Fmu(e.to_string()))?;
    let fmu = crate::fmu_build::build_controller_fmu_for(version, task, &library, dir, None, None)
        .map_err(|e| JobError::Fmu(e.to_string()))?;
    let unpacked = dir.join("unpacked");
    if unpacked.exists() {
        std::fs::remove_dir_all(&unpacked).map_err(crate::error::io_error(&unpacked))?;
    }
    super::archive::unpack(&fmu, &unpacked).map_err(|e| JobError::Fmu(e.to_string()))?;
    Ok(unpacked)
}
