//! What the learning loop of `limbic run` drives ([`LoopController`]): the agent in this
//! process (`crate::jobs::controller::InProcess`) or the same agent behind its FMU
//! (`crate::master::cosim::FmuController`). Its own module so that the FMI master can implement
//! it without depending on the jobs.

use crate::error::JobError;

/// One decision as the loop records it.
#[derive(Debug, Clone, Default)]
pub struct StepDecision {
    pub action: Vec<f64>,
    pub seconds: f64,
    pub horizon: usize,
    pub iterations: usize,
    /// (e, SPE, RPE) for the emotion-modulated controller.
    pub emotion: Option<(f64, f64, f64)>,
}

/// What the end of an episode reports.
#[derive(Debug, Clone, Default)]
pub struct EpisodeEnd {
    pub total_reward: f64,
    pub learning_seconds: f64,
    pub critic_loss: f64,
    pub ers: Option<f64>,
    /// Transitions of the episode kept out of training as outliers (`agent::outliers`).
    pub kept_out: usize,
    /// Transitions of the episode with an observation outside its declared range
    /// (`agent::inputs`).
    pub out_of_range: usize,
}

pub trait LoopController {
    /// Decide at `obs`, first recording the transition from this episode's previous decision.
    fn step(&mut self, obs: &[f64], episode: u32) -> Result<StepDecision, JobError>;
    /// The episode ended at `obs`: record the last transition and learn.
    fn end_episode(&mut self, obs: &[f64], episode: u32) -> Result<EpisodeEnd, JobError>;
    /// A continuing run's window ended (no episode end, no learning but what
    /// `learn_every_steps` does): the window's return and counts, as an episode's end reports
    /// them.
    fn end_window(&mut self) -> Result<EpisodeEnd, JobError>;
    /// After the run: save what the controller learned into `out` (the FMU's serialised state)
    /// and say how large it is.
    fn finish(&mut self, _out: &std::path::Path) -> Result<Option<FmuSummary>, JobError> {
        Ok(None)
    }
}

/// What a run through the FMU leaves: its serialised state (written as
/// `controller_state.bin`, which `limbic fmu build --state` embeds) and the process's resident
/// memory before the instance existed and after the run.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct FmuSummary {
    pub state_bytes: usize,
    pub resident_bytes_before: u64,
    pub resident_bytes_after: u64,
    /// The process's peak resident memory over the run (`VmHWM`).
    #[serde(default)]
    pub resident_bytes_peak: u64,
}

/// This process's resident set size (`VmRSS` of /proc/self/status), 0 where unavailable.
pub fn resident_bytes() -> u64 {
    proc_status_kb("VmRSS:")
}

/// This process's peak resident set size so far (`VmHWM`).
pub fn peak_resident_bytes() -> u64 {
    proc_status_kb("VmHWM:")
}

fn proc_status_kb(key: &str) -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with(key))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|kb| kb.parse::<u64>().ok())
        })
        .map_or(0, |kb| kb * 1024)
}
