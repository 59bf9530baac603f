//! `limbic soak`: the controller FMU driven through its FMI functions for a long time against
//! its plant, to show that nothing creeps up — resident memory, the FMU state's size, decision
//! times. Episodes end every `episode_steps` steps; with learning on, the replay buffer fills
//! and from then on memory must stay flat.

use crate::jobs::controller::resident_bytes;
use crate::jobs::histogram::Histogram;
use crate::jobs::{io_error, JobError};
use crate::plant::Plant;
use limbic::agent::Method;
use limbic::task::TaskConfig;
use limbic_controller_fmu::variables::{self as v, Layout};
use serde::Serialize;
use std::path::Path;
use std::time::Instant;

#[derive(Debug, Clone)]
pub struct SoakSetup {
    pub steps: usize,
    pub episode_steps: usize,
    pub learning: bool,
    pub method: Method,
    pub seed: u64,
    /// A progress line (and a sample of memory and state size) every this many steps.
    pub report_every: usize,
}

/// One sample, taken every `report_every` steps.
#[derive(Debug, Clone, Serialize)]
pub struct SoakSample {
    pub step: usize,
    pub episodes: usize,
    pub resident_bytes: u64,
    pub fmu_state_bytes: usize,
    pub steps_per_s: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct SoakReport {
    pub task: String,
    pub method: String,
    pub learning: bool,
    pub steps: usize,
    pub episode_steps: usize,
    pub samples: Vec<SoakSample>,
    /// Decisions (steps that are not an episode's end), in a fixed histogram (within 2.3%).
    pub decision_p50_us: f64,
    pub decision_p99_us: f64,
    pub decision_max_us: f64,
    /// Episode ends (the last transition, and learning when it is on).
    pub episode_end_p50_us: f64,
    pub episode_end_max_us: f64,
    pub steps_per_s: f64,
}

impl SoakReport {
    /// Resident memory of the first, the last and the largest sample.
    pub fn resident_first_last_max(&self) -> (u64, u64, u64) {
        let r: Vec<u64> = self.samples.iter().map(|s| s.resident_bytes).collect();
        let first = r.first().copied().unwrap_or(0);
        let last = r.last().copied().unwrap_or(0);
        (first, last, r.iter().copied().max().unwrap_or(0))
    }
}

/// Drive `task`'s controller FMU (unpacked in `dir`) against `plant` for `setup.steps` steps.
pub fn soak(
    task: &TaskConfig,
    plant: &mut dyn Plant,
    dir: &Path,
    setup: &SoakSetup,
    mut progress: impl FnMut(&SoakSample),
) -> Result<SoakReport, JobError> {
    let unpacked = crate::master::cosim::prepare_controller_fmu(task, dir)?;
    let fmu = crate::master::archive::read_unpacked(&unpacked)
        .map_err(|e| JobError::Fmu(e.to_string()))?;
    let mut slave = crate::master::coupling::open(&fmu, "soak")?;
    let seed = i32::try_from(setup.seed)
        .map_err(|_| JobError::Usage(format!("seed {} does not fit", setup.seed)))?;
    let mut params = v::method_parameters(setup.method);
    params.push((v::SEED, seed));
    let (vrs, vals): (Vec<u32>, Vec<i32>) = params.into_iter().unzip();
    slave.set_integer(&vrs, &vals)?;
    slave.set_boolean(&[v::LEARNING], &[setup.learning])?;
    slave.initialize(0.0)?;

    let layout = Layout::of(task);
    let obs_vr: Vec<u32> = (0..task.observation.len())
        .map(|i| layout.observation(i))
        .collect();
    let act_vr: Vec<u32> = (0..task.action.len()).map(|j| layout.action(j)).collect();
    let mut obs = vec![0.0; obs_vr.len()];
    let mut action = vec![0.0; act_vr.len()];
    let (mut decisions, mut ends) = (Histogram::default(), Histogram::default());
    let mut samples = Vec::new();
    let (dt, episode_steps) = (task.control_dt, setup.episode_steps.max(1));
    let mut episodes = 0usize;
    plant.reset(setup.seed);
    let start = Instant::now();
    let mut last_sample = (Instant::now(), 0usize);
    for step in 0..setup.steps {
        let end = step % episode_steps == episode_steps - 1;
        plant.observe(&mut obs);
        slave.set_real(&obs_vr, &obs)?;
        slave.set_boolean(&[v::EPISODE_END], &[end])?;
        let t = Instant::now();
        slave.do_step(step as f64 * dt, dt)?;
        let us = t.elapsed().as_secs_f64() * 1e6;
        if end { &mut ends } else { &mut decisions }.add(us);
        if end {
            episodes += 1;
            plant.reset(setup.seed.wrapping_add(episodes as u64));
        } else {
            slave.get_real(&act_vr, &mut action)?;
            plant
                .step(&action)
                .map_err(|e| JobError::Fmu(e.to_string()))?;
        }
        if (step + 1) % setup.report_every.max(1) == 0 || step + 1 == setup.steps {
            let (since, at) = last_sample;
            let sample = SoakSample {
                step: step + 1,
                episodes,
                resident_bytes: resident_bytes(),
                fmu_state_bytes: slave.serialize_state()?.len(),
                steps_per_s: (step + 1 - at) as f64 / since.elapsed().as_secs_f64().max(1e-9),
            };
            progress(&sample);
            samples.push(sample);
            last_sample = (Instant::now(), step + 1);
        }
    }
    let seconds = start.elapsed().as_secs_f64();
    Ok(SoakReport {
        task: task.name.clone(),
        method: setup.method.name().to_string(),
        learning: setup.learning,
        steps: setup.steps,
        episode_steps,
        decision_p50_us: decisions.quantile(0.5),
        decision_p99_us: decisions.quantile(0.99),
        decision_max_us: decisions.max(),
        episode_end_p50_us: ends.quantile(0.5),
        episode_end_max_us: ends.max(),
        steps_per_s: setup.steps as f64 / seconds.max(1e-9),
        samples,
    })
}

pub fn print_sample(s: &SoakSample) {
    println!(
        "step {:>9}  episodes {:>6}  RSS {:>8.1} MiB  FMU state {:>9} bytes  {:>8.0} steps/s",
        s.step,
        s.episodes,
        s.resident_bytes as f64 / (1024.0 * 1024.0),
        s.fmu_state_bytes,
        s.steps_per_s
    );
}

pub fn print_summary(r: &SoakReport) {
    let (first, last, max) = r.resident_first_last_max();
    let mib = |b: u64| b as f64 / (1024.0 * 1024.0);
    println!(
        "soak {} {} (learning {}): {} steps, {:.0} steps/s; decision p50 {:.1} µs, p99 {:.1} µs, \
         max {:.1} µs; episode end p50 {:.1} ms, max {:.1} ms; RSS first {:.1} MiB, last {:.1} \
         MiB, max {:.1} MiB",
        r.task,
        r.method,
        if r.learning { "on" } else { "off" },
        r.steps,
        r.steps_per_s,
        r.decision_p50_us,
        r.decision_p99_us,
        r.decision_max_us,
        r.episode_end_p50_us / 1e3,
        r.episode_end_max_us / 1e3,
        mib(first),
        mib(last),
        mib(max)
    );
}

/// `limbic soak`: the run, a line per report interval, the summary and `report.json`.
pub fn command(task: &TaskConfig, setup: &SoakSetup, out: &Path) -> Result<(), JobError> {
    let mut plant = crate::plant::plant_for(task.clone())?;
    let report = soak(task, plant.as_mut(), &out.join("fmu"), setup, print_sample)?;
    print_summary(&report);
    let json = serde_json::to_string_pretty(&report).unwrap_or_default();
    std::fs::create_dir_all(out).map_err(io_error(out))?;
    limbic::persist::write_atomic(&out.join("report.json"), json.as_bytes())?;
    Ok(())
}
