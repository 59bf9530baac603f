//! `limbic run`: the learning loop of §V-A. Each episode the agent acts on the plant (with its
//! documented exploration), stores the transitions, and learns at the episode's end (the
//! ensemble, then critic and actor). Writes `report.json` and `learning_curve.svg`.

use super::controller::{InProcess, LoopController};
use super::solved::SolvedJudge;
use super::{io_error, JobError};
use crate::master::cosim::FmuController;
use crate::plant::Plant;
use crate::plot::{Figure, Panel, BLUE, GREY, ORANGE, RED};
use limbic::agent::{AgentError, Method};
use limbic::persist::write_atomic;
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::time::Instant;

impl From<AgentError> for JobError {
    fn from(e: AgentError) -> Self {
        JobError::Agent(e)
    }
}

/// Where the controller runs.
#[derive(Debug, Clone, Default)]
pub enum Backend {
    /// The agent called in this process.
    #[default]
    InProcess,
    /// The controller FMU, unpacked in this folder, driven through its FMI functions.
    Fmu(std::path::PathBuf),
    /// The agent in this process, its networks trained by libtorch on `device` (`cpu`,
    /// `cuda`); needs the harness's `torch` feature. Writes the learned `weights.json`.
    Torch { device: String },
}

#[derive(Debug, Clone)]
pub struct RunOptions {
    pub method: Method,
    pub backend: Backend,
    pub episodes: usize,
    pub seed: u64,
    pub quiet: bool,
    /// End the run after the first solved episode (regression tests).
    pub stop_when_solved: bool,
    /// Change the plant from this episode on (the change experiment; the controller is not
    /// told).
    pub plant_change: Option<PlantChange>,
}

/// A change of the plant's physics during a run: from episode `episode` (1-based) on, the
/// fields of `plant` replace those of the task's `plant` section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlantChange {
    pub episode: usize,
    pub plant: serde_json::Map<String, serde_json::Value>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct EpisodeReport {
    pub index: usize,
    #[serde(rename = "return")]
    pub total_reward: f64,
    pub solved: bool,
    /// Longest stretch meeting an `upright` solved criterion, in steps.
    pub longest_upright: usize,
    /// `reach` criterion: the end-effector's distance to the goal at the episode's end, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub final_distance: Option<f64>,
    pub mean_horizon: f64,
    pub decision_us_median: f64,
    pub decision_us_p99: f64,
    /// The mean decision, µs: what planning costs in all, where plans held between solves
    /// (`replan_every`) make the median a held step's (absent in reports made before it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub decision_us_mean: Option<f64>,
    pub mean_ilqr_iterations: f64,
    pub learning_seconds: f64,
    pub critic_loss: f64,
    /// Emotion-modulated runs: mean e = x_CeM over the episode, the number of steps planned
    /// with each horizon 0..=H_max, and the episodic reinforcing signal.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mean_emotion: Option<f64>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub horizon_counts: Vec<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ers: Option<f64>,
    /// Emotion-modulated runs: p10, p50 and p90 over the episode's steps of the squashed SPE
    /// and RPE that reached the amygdala.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spe_percentiles: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rpe_percentiles: Option<[f64; 3]>,
    /// Transitions kept out of training as outliers (`controller.outlier_z`).
    #[serde(default)]
    pub kept_out: usize,
    /// Transitions with an observation outside its declared range: decided on clamped values,
    /// kept out of training (`controller.input_policy = "warn"`).
    #[serde(default)]
    pub out_of_range: usize,
    /// The smallest and largest value of each observation over the episode (what the declared
    /// ranges are derived from).
    #[serde(default)]
    pub observation_min: Vec<f64>,
    #[serde(default)]
    pub observation_max: Vec<f64>,
}

/// p10, p50, p90 of `values` (None if empty).
fn deciles(values: &[f64]) -> Option<[f64; 3]> {
    if values.is_empty() {
        return None;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    Some([
        percentile(&v, 0.1),
        percentile(&v, 0.5),
        percentile(&v, 0.9),
    ])
}

/// Per-step emotion traces of one episode (written to `traces.json`).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct EmotionTrace {
    pub episode: usize,
    pub emotion: Vec<f64>,
    pub horizon: Vec<usize>,
    pub spe: Vec<f64>,
    pub rpe: Vec<f64>,
}

/// The observations of a run's last episode, from the first to the last (steps + 1 of them);
/// written to `last_episode.json` (the trajectory figures draw them).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct EpisodePath {
    pub episode: usize,
    pub observations: Vec<Vec<f64>>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RunReport {
    pub task: String,
    pub method: String,
    /// The fixed horizon, or H_max for the emotion-modulated controller.
    pub horizon: usize,
    pub seed: u64,
    pub configuration: serde_json::Value,
    pub first_solved_episode: Option<usize>,
    pub episodes: Vec<EpisodeReport>,
    pub seconds: f64,
    /// Runs through the FMU: the size of its saved state and the process's memory.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fmu: Option<super::controller::FmuSummary>,
    /// What made the run (absent from reports written before it was recorded: numerics 0).
    #[serde(default)]
    pub made_by: Provenance,
}

/// The code behind a run's numbers.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// [`limbic::NUMERICS_VERSION`] of the binary: runs are reused only under the same one.
    pub numerics: u32,
    /// The commit the binary was built from (`git rev-parse HEAD` at build time, "-dirty" when
    /// tracked files differed from it; "unknown" outside a git checkout).
    pub commit: String,
    /// [`limbic::numerics_class`] of the machine that ran it: its f64 bits are that class's, so
    /// runs are reused only on the same class (empty in reports written before it was recorded).
    #[serde(default)]
    pub machine: String,
}

impl Provenance {
    /// This binary's.
    pub fn current() -> Self {
        Provenance {
            numerics: limbic::NUMERICS_VERSION,
            commit: env!("LIMBIC_COMMIT").to_string(),
            machine: limbic::numerics_class(),
        }
    }
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let i = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted[i]
}

/// Each component's smallest and largest value over `rows`.
fn extremes(rows: &[Vec<f64>]) -> (Vec<f64>, Vec<f64>) {
    let d = rows.first().map_or(0, Vec::len);
    let (mut lo, mut hi) = (vec![f64::INFINITY; d], vec![f64::NEG_INFINITY; d]);
    for row in rows {
        for (i, &v) in row.iter().enumerate() {
            (lo[i], hi[i]) = (lo[i].min(v), hi[i].max(v));
        }
    }
    (lo, hi)
}

pub fn run(plant: &mut dyn Plant, options: &RunOptions, out: &Path) -> Result<RunReport, JobError> {
    Ok(run_with_traces(plant, options, out)?.0)
}

/// [`run`], also returning the per-step emotion traces (empty unless the method is emotion).
pub fn run_with_traces(
    plant: &mut dyn Plant,
    options: &RunOptions,
    out: &Path,
) -> Result<(RunReport, Vec<EmotionTrace>), JobError> {
    run_windows(plant, options, out, false)
}

/// A task without episodes: the plant is reset once and runs on for `options.episodes`
/// windows of `episode_steps` steps; the controller never sees an episode's end and learns
/// every `controller.learn_every_steps` transitions. Each window is reported as an episode
/// (its return, whether it meets the solved criterion, decision times), so the report and the
/// learning curve read as those of an episodic run.
pub fn run_continuing(
    plant: &mut dyn Plant,
    options: &RunOptions,
    out: &Path,
) -> Result<RunReport, JobError> {
    if plant.task().controller.learn_every_steps.is_none() {
        return Err(JobError::Usage(
            "a continuing run learns only with controller.learn_every_steps set".into(),
        ));
    }
    Ok(run_windows(plant, options, out, true)?.0)
}

fn run_windows(
    plant: &mut dyn Plant,
    options: &RunOptions,
    out: &Path,
    continuing: bool,
) -> Result<(RunReport, Vec<EmotionTrace>), JobError> {
    let task = plant.task().clone();
    let mut judge = SolvedJudge::from_task(&task)?;
    std::fs::create_dir_all(out).map_err(io_error(out))?;
    let mut controller: Box<dyn LoopController> = match &options.backend {
        Backend::InProcess => Box::new(InProcess::new(&task, options.method, options.seed)?),
        Backend::Torch { device } => torch_controller(&task, options, device)?,
        Backend::Fmu(dir) => {
            let fmu = crate::master::archive::read_unpacked(dir)
                .map_err(|e| JobError::Fmu(e.to_string()))?;
            Box::new(FmuController::new(
                &fmu,
                &task,
                options.method,
                options.seed,
                false,
            )?)
        }
    };
    let mut seeds = crate::plant_fmu::episode_seeds(options.seed);
    let (d, steps) = (task.state_dim(), task.episode_steps);
    let start = Instant::now();
    let mut episodes = Vec::with_capacity(options.episodes);
    let mut traces: Vec<EmotionTrace> = Vec::new();
    let mut obs = vec![0.0; d];
    let mut next = vec![0.0; d];
    // Every episode overwrites the same rows: the loop allocates no observation copies.
    let mut path = EpisodePath {
        episode: 0,
        observations: vec![vec![0.0; d]; steps + 1],
    };
    for index in 0..options.episodes {
        if let Some(change) = &options.plant_change {
            if index + 1 == change.episode {
                plant.reconfigure(&change.plant)?;
            }
        }
        if !continuing || index == 0 {
            plant.reset(seeds.next_u64());
            plant.observe(&mut obs);
        }
        path.episode = index;
        path.observations[0].copy_from_slice(&obs);
        judge.start_episode();
        let mut times = Vec::with_capacity(steps);
        let (mut horizon_sum, mut iterations) = (0.0, 0.0);
        let mut trace = EmotionTrace {
            episode: index,
            ..EmotionTrace::default()
        };
        for k in 0..steps {
            let decision = controller.step(&obs, index as u32)?;
            plant.step(&decision.action)?;
            plant.observe(&mut next);
            judge.observe(&next, plant.touched_limit());
            path.observations[k + 1].copy_from_slice(&next);
            times.push(decision.seconds * 1e6);
            horizon_sum += decision.horizon as f64;
            if let Some((e, spe, rpe)) = decision.emotion {
                trace.emotion.push(e);
                trace.horizon.push(decision.horizon);
                trace.spe.push(spe);
                trace.rpe.push(rpe);
            }
            iterations += decision.iterations as f64;
            obs.copy_from_slice(&next);
        }
        let learning = if continuing {
            controller.end_window()?
        } else {
            controller.end_episode(&obs, index as u32)?
        };
        let total = learning.total_reward;
        times.sort_by(f64::total_cmp);
        let (observation_min, observation_max) = extremes(&path.observations);
        let report = EpisodeReport {
            index,
            total_reward: total,
            solved: judge.solved(),
            longest_upright: judge.longest_stretch(),
            final_distance: judge.distance(),
            mean_horizon: horizon_sum / steps as f64,
            decision_us_median: percentile(&times, 0.5),
            decision_us_p99: percentile(&times, 0.99),
            decision_us_mean: (!times.is_empty())
                .then(|| times.iter().sum::<f64>() / times.len() as f64),
            mean_ilqr_iterations: iterations / steps as f64,
            learning_seconds: learning.learning_seconds,
            critic_loss: learning.critic_loss,
            mean_emotion: (!trace.emotion.is_empty())
                .then(|| trace.emotion.iter().sum::<f64>() / trace.emotion.len() as f64),
            horizon_counts: if trace.horizon.is_empty() {
                Vec::new()
            } else {
                let h_max = task.controller.emotion.h_max;
                (0..=h_max)
                    .map(|h| trace.horizon.iter().filter(|&&x| x == h).count())
                    .collect()
            },
            ers: learning.ers,
            spe_percentiles: deciles(&trace.spe),
            rpe_percentiles: deciles(&trace.rpe),
            kept_out: learning.kept_out,
            out_of_range: learning.out_of_range,
            observation_min,
            observation_max,
        };
        if !trace.emotion.is_empty() {
            traces.push(trace);
        }
        if !options.quiet {
            let progress = match report.final_distance {
                Some(d) => format!("distance {:>5.1} cm", d * 100.0),
                None => format!("upright {:>3} steps", report.longest_upright),
            };
            println!(
                "episode {:>3}/{}  return {:>8.1}  {}  {progress}  H {:.1}  decision median {:>7.0} µs  p99 {:>7.0} µs  \
                 iLQR iterations {:.1}  learning {:.1} s{}",
                index + 1,
                options.episodes,
                report.total_reward,
                if report.solved { "solved" } else { "      " },
                report.mean_horizon,
                report.decision_us_median,
                report.decision_us_p99,
                report.mean_ilqr_iterations,
                report.learning_seconds,
                match report.out_of_range {
                    0 => String::new(),
                    n => format!("  {n} transitions out of range (clamped, not learned)"),
                }
            );
        }
        let solved = report.solved;
        episodes.push(report);
        if solved && options.stop_when_solved {
            break;
        }
    }
    let report = RunReport {
        task: task.name.clone(),
        method: options.method.name().to_string(),
        horizon: match options.method {
            Method::Emotion => task.controller.emotion.h_max,
            m => m.horizon(),
        },
        seed: options.seed,
        configuration: serde_json::json!({
            "controller": task.controller,
            "dynamics": task.dynamics,
            "method": options.method,
            "episodes": options.episodes,
            "plant_change": options.plant_change,
            "continuing": continuing,
            "plant": task.plant,
            "observation": task.observation,
        }),
        first_solved_episode: episodes.iter().find(|e| e.solved).map(|e| e.index),
        episodes,
        seconds: start.elapsed().as_secs_f64(),
        fmu: controller.finish(out)?,
        made_by: Provenance::current(),
    };
    let json = serde_json::to_string_pretty(&report).expect("report serialises");
    write_atomic(&out.join("report.json"), json.as_bytes())?;
    learning_curve(&report)
        .save(&out.join("learning_curve.svg"))
        .map_err(io_error(out))?;
    if !traces.is_empty() {
        let json = serde_json::to_string(&traces).expect("traces serialise");
        write_atomic(&out.join("traces.json"), json.as_bytes())?;
    }
    let json = serde_json::to_string(&path).expect("path serialises");
    write_atomic(&out.join("last_episode.json"), json.as_bytes())?;
    Ok((report, traces))
}

#[cfg(feature = "torch")]
fn torch_controller(
    task: &limbic::task::TaskConfig,
    options: &RunOptions,
    device: &str,
) -> Result<Box<dyn LoopController>, JobError> {
    let device = limbic_torch::device(device).map_err(|e| JobError::Usage(e.to_string()))?;
    tch::set_num_threads(1);
    Ok(Box::new(InProcess::with_trainer(
        task,
        options.method,
        options.seed,
        Box::new(limbic_torch::TorchTraining { device }),
        true,
    )?))
}

#[cfg(not(feature = "torch"))]
fn torch_controller(
    _task: &limbic::task::TaskConfig,
    _options: &RunOptions,
    _device: &str,
) -> Result<Box<dyn LoopController>, JobError> {
    Err(JobError::Usage(
        "this limbic was built without the torch backend: `source scripts/torch.sh && cargo build \
         --release --workspace --features limbic-harness/torch`"
            .into(),
    ))
}

/// log10 of a time in µs as ms; the random warm-up episode (no decisions timed) is left out.
fn log_ms(us: f64) -> f64 {
    if us > 0.0 {
        (us * 1e-3).log10()
    } else {
        f64::NAN
    }
}

fn learning_curve(r: &RunReport) -> Figure {
    let e: Vec<f64> = r.episodes.iter().map(|e| (e.index + 1) as f64).collect();
    let returns = r.episodes.iter().map(|e| e.total_reward).collect();
    let solved = r
        .episodes
        .iter()
        .map(|e| if e.solved { e.total_reward } else { f64::NAN })
        .collect();
    let median = r
        .episodes
        .iter()
        .map(|e| log_ms(e.decision_us_median))
        .collect();
    let p99 = r
        .episodes
        .iter()
        .map(|e| log_ms(e.decision_us_p99))
        .collect();
    let continuing = r.configuration["continuing"] == true;
    let (unit, kind) = if continuing {
        ("window", ", continuing (no episode ends)")
    } else {
        ("episode", "")
    };
    let title = match r.method.as_str() {
        "emotion" => format!("{} — emotion-modulated, seed {}{kind}", r.task, r.seed),
        m => format!(
            "{} — {} (H = {}), seed {}{kind}",
            r.task, m, r.horizon, r.seed
        ),
    };
    let solved_label = if continuing {
        "solved windows"
    } else {
        "solved episodes"
    };
    let mut fig = Figure::new(&title, 2)
        .panel(
            Panel::new("learning curve", unit, "return")
                .line("return", e.clone(), returns, BLUE, false)
                .line(solved_label, e.clone(), solved, ORANGE, false),
        )
        .panel(
            Panel::new("decision time", unit, "log10 ms")
                .line("median", e.clone(), median, BLUE, false)
                .line("p99", e.clone(), p99, GREY, true),
        );
    // Emotion runs: how the horizon and the emotion moved from episode to episode.
    if r.episodes.iter().any(|ep| ep.mean_emotion.is_some()) {
        let horizon = r.episodes.iter().map(|ep| ep.mean_horizon).collect();
        let emotion = r
            .episodes
            .iter()
            .map(|ep| ep.mean_emotion.unwrap_or(f64::NAN))
            .collect();
        fig = fig
            .panel(Panel::new("mean planning horizon", unit, "H").line(
                "mean H",
                e.clone(),
                horizon,
                BLUE,
                false,
            ))
            .panel(
                Panel::new("mean emotion", unit, "e = x_CeM")
                    .line("mean e", e, emotion, RED, false),
            );
    }
    fig
}

/// The command line's summary of a run (`limbic run`).
pub fn print_summary(r: &RunReport, out: &Path) {
    if let Some(f) = &r.fmu {
        let mib = |b: u64| b as f64 / (1u64 << 20) as f64;
        println!(
            "controller FMU: serialised state {:.1} MiB ({}); process resident memory \
             {:.1} MiB before instantiation, {:.1} MiB after the run (peak {:.1} MiB)",
            mib(f.state_bytes as u64),
            out.join("controller_state.bin").display(),
            mib(f.resident_bytes_before),
            mib(f.resident_bytes_after),
            mib(f.resident_bytes_peak)
        );
    }
    let last = r.episodes.last();
    println!(
        "run {} {} ({} = {}): first solved episode {}, final return {:.1}; wrote {}/report.json, learning_curve.svg",
        r.task,
        r.method,
        if r.method == "emotion" { "H_max" } else { "H" },
        r.horizon,
        r.first_solved_episode.map_or("none".to_string(), |e| (e + 1).to_string()),
        last.map_or(f64::NAN, |e| e.total_reward),
        out.display()
    );
}
