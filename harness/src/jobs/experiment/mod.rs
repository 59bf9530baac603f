//! `limbic experiment`: the paper's experiments. `fear-conditioning` is Fig. 5; `--figure N`
//! runs the figure that the task file defines under `experiments.figures` (the cart-pole's
//! Figs. 7–9, the Jaco arm's Figs. 11–14; see [`figures`]): returns of several methods over
//! seeds, emotion traces of one run, or end-effector trajectories.
//!
//! Every run lives in `OUT/<method>_h<H>/seed<S>/` and is reused when a finished run with the
//! same configuration is there: runs are deterministic, so figures sharing runs (Fig. 12's
//! emotion run is Fig. 13's and Fig. 14's) and interrupted experiments cost nothing twice.
//! Runs are spread over threads without changing any result.

pub mod change;
pub mod claims;
pub mod command;
pub mod comparison;
pub mod data;
pub mod fear;
pub mod figures;
pub mod recompute;
pub mod returns;
pub mod rows;
pub mod statistics;
pub mod trace_table;
pub mod traces;
pub mod trajectories;
pub mod variant_targets;
pub mod variants;

pub use fear::run_fear_conditioning;
pub use figures::{figure_keys, figure_spec, file_stem, FigureSpec};
pub use returns::{table, ExperimentReport, MethodSummary};

use super::run::{run, Backend, PlantChange, RunOptions, RunReport};
use super::JobError;
use limbic::agent::Method;
use limbic::task::TaskConfig;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The report of a finished run in `dir` if it was made with this configuration by these
/// numerics: the same [`limbic::NUMERICS_VERSION`] (a report without one is older than every
/// version and is rerun) on the same class of machine ([`limbic::numerics_class`]), task,
/// seed, episodes, method, plant change, model and controller settings (the emotion's settings
/// only for the emotion-modulated method: the others never read them; a setting the report
/// predates counts as its default).
fn previous_run(dir: &Path, task: &TaskConfig, options: &RunOptions) -> Option<RunReport> {
    let text = std::fs::read_to_string(dir.join("report.json")).ok()?;
    let r: RunReport = serde_json::from_str(&text).ok()?;
    // Compared as typed settings, so that a report written before a setting existed (which
    // then had its default) still matches.
    let mut theirs: limbic::agent::ControllerConfig =
        serde_json::from_value(r.configuration["controller"].clone()).ok()?;
    if options.method != Method::Emotion {
        theirs.emotion = task.controller.emotion.clone();
    }
    let dynamics: limbic::dynamics::EnsembleConfig =
        serde_json::from_value(r.configuration["dynamics"].clone()).ok()?;
    let null = serde_json::Value::Null;
    let same = r.made_by.numerics == limbic::NUMERICS_VERSION
        && r.made_by.machine == limbic::numerics_class()
        && r.task == task.name
        && r.seed == options.seed
        && r.episodes.len() == options.episodes
        && theirs == task.controller
        && dynamics == task.dynamics
        && r.configuration["method"] == serde_json::to_value(options.method).ok()?
        && *r.configuration.get("plant_change").unwrap_or(&null)
            == serde_json::to_value(&options.plant_change).ok()?
        // Reports from before the plant and the declared ranges were recorded ran the task's
        // own; newer ones must have run this task's.
        && r.configuration.get("plant").is_none_or(|p| *p == task.plant)
        && r.configuration
            .get("observation")
            .is_none_or(|o| *o == serde_json::to_value(&task.observation).unwrap_or_default());
    same.then_some(r)
}

/// Where the run of `method` with `seed` lives under `out`.
pub fn run_dir(out: &Path, method: &Method, seed: u64) -> PathBuf {
    out.join(format!("{}_h{}", method.name(), method.horizon()))
        .join(format!("seed{seed}"))
}

pub fn label(m: &Method) -> String {
    match m {
        Method::Ilqr { horizon } => format!("iLQR (H = {horizon})"),
        Method::Mb { horizon: 0 } => "MF (H = 0, GAC)".into(),
        Method::Mb { horizon } => format!("MB (H = {horizon})"),
        Method::Emotion => "emotion-modulated".into(),
    }
}

/// Where the run of `method` with `seed` under a plant change lives (beside the unchanged
/// runs, never mixed with them).
pub fn change_run_dir(out: &Path, method: &Method, seed: u64) -> PathBuf {
    out.join(format!("{}_h{}_change", method.name(), method.horizon()))
        .join(format!("seed{seed}"))
}

/// Run (or reuse) every (method, seed) pair on `threads` threads; results in job order.
fn run_all(
    task: &TaskConfig,
    jobs: &[(Method, u64)],
    episodes: usize,
    threads: usize,
    out: &Path,
) -> Result<Vec<RunReport>, JobError> {
    run_all_with(task, jobs, episodes, threads, out, None)
}

/// Where an experiment's run of `method` and `seed` lives, and how it is run (in-process,
/// quietly, for all `episodes`, with the plant changed if `change` is given).
fn planned_run(
    out: &Path,
    method: Method,
    seed: u64,
    episodes: usize,
    change: Option<&PlantChange>,
) -> (PathBuf, RunOptions) {
    let dir = match change {
        None => run_dir(out, &method, seed),
        Some(_) => change_run_dir(out, &method, seed),
    };
    let options = RunOptions {
        method,
        episodes,
        seed,
        quiet: true,
        stop_when_solved: false,
        plant_change: change.cloned(),
        backend: Backend::InProcess,
    };
    (dir, options)
}

/// [`run_all`], with the plant changed during every run if `change` is given.
fn run_all_with(
    task: &TaskConfig,
    jobs: &[(Method, u64)],
    episodes: usize,
    threads: usize,
    out: &Path,
    change: Option<&PlantChange>,
) -> Result<Vec<RunReport>, JobError> {
    let jobs: Vec<Job> = jobs
        .iter()
        .map(|&(method, seed)| Job {
            task,
            method,
            seed,
            out,
            tag: String::new(),
        })
        .collect();
    run_jobs(&jobs, episodes, threads, change)
}

/// One run of an experiment: `method` with `seed` on `task`, in its folder under `out`
/// ([`run_dir`]); `tag` prefixes its progress line (a variant's name).
pub(crate) struct Job<'a> {
    pub task: &'a TaskConfig,
    pub method: Method,
    pub seed: u64,
    pub out: &'a Path,
    pub tag: String,
}

/// Run (or reuse) every job on `threads` threads; results in job order.
pub(crate) fn run_jobs(
    jobs: &[Job],
    episodes: usize,
    threads: usize,
    change: Option<&PlantChange>,
) -> Result<Vec<RunReport>, JobError> {
    let queue = Mutex::new(jobs.iter().enumerate());
    let results: Mutex<Vec<(usize, RunReport)>> = Mutex::new(Vec::new());
    let failure: Mutex<Option<JobError>> = Mutex::new(None);
    std::thread::scope(|scope| {
        for _ in 0..threads.max(1) {
            scope.spawn(|| loop {
                let Some((k, job)) = queue.lock().expect("queue").next() else {
                    break;
                };
                let (method, seed, task) = (job.method, job.seed, job.task);
                let (dir, options) = planned_run(job.out, method, seed, episodes, change);
                let outcome = match previous_run(&dir, task, &options) {
                    Some(r) => Ok(r),
                    None => crate::plant::plant_for(task.clone())
                        .map_err(JobError::from)
                        .and_then(|mut plant| run(plant.as_mut(), &options, &dir)),
                };
                match outcome {
                    Ok(r) => {
                        let last = r.episodes.last();
                        println!(
                            "{}{:<18} seed {seed}: first solved {:>4}, final return {:>8.1}{}, decision median {:>8.0} µs",
                            job.tag,
                            label(&method),
                            r.first_solved_episode.map_or("—".to_string(), |e| (e + 1).to_string()),
                            last.map_or(f64::NAN, |e| e.total_reward),
                            last.and_then(|e| e.final_distance)
                                .map_or(String::new(), |d| format!(", final distance {:.1} cm", d * 100.0)),
                            last.map_or(f64::NAN, |e| e.decision_us_median),
                        );
                        results.lock().expect("results").push((k, r));
                    }
                    Err(e) => {
                        *failure.lock().expect("failure") = Some(e);
                        break;
                    }
                }
            });
        }
    });
    if let Some(e) = failure.into_inner().expect("failure") {
        return Err(e);
    }
    let mut results = results.into_inner().expect("results");
    results.sort_by_key(|(k, _)| *k);
    Ok(results.into_iter().map(|(_, r)| r).collect())
}

/// One run a figure needs (`limbic experiment --plan`).
#[derive(Debug, Clone, serde::Serialize)]
pub struct PlannedRun {
    pub method: String,
    pub horizon: usize,
    pub seed: u64,
    pub episodes: usize,
    /// The run's folder (under the experiment's `--out`).
    pub dir: PathBuf,
    /// A report with this configuration is already in `dir`: `limbic experiment` reuses it.
    pub done: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub plant_change: Option<PlantChange>,
    /// `--set` overrides of this run beyond the command line's (a variant's, a wiring's).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub sets: Vec<String>,
    /// The `limbic` arguments that make this run (after `with_command`).
    pub args: Vec<String>,
}

impl PlannedRun {
    /// Fill in the `limbic run` arguments for the task as given on the command line.
    pub fn with_command(mut self, task: &str, sets: &[String]) -> Self {
        let mut a: Vec<String> = vec!["run".into(), "--task".into(), task.into()];
        for s in sets.iter().chain(&self.sets) {
            a.extend(["--set".into(), s.clone()]);
        }
        let method = match self.method.as_str() {
            "mf" => "mb",
            m => m,
        };
        a.extend(["--method".into(), method.into()]);
        if method != "emotion" {
            a.extend(["--horizon".into(), self.horizon.to_string()]);
        }
        a.extend([
            "--seed".into(),
            self.seed.to_string(),
            "--episodes".into(),
            self.episodes.to_string(),
            "--in-process".into(),
            "--quiet".into(),
            "--out".into(),
            self.dir.display().to_string(),
        ]);
        if let Some(c) = &self.plant_change {
            a.extend([
                "--plant-change".into(),
                serde_json::to_string(c).expect("a plant change serialises"),
            ]);
        }
        self.args = a;
        self
    }
}

/// The runs figure `key` needs, in the order `run_figure` makes them, and which are done.
pub fn plan(
    task: &TaskConfig,
    key: &str,
    seeds: usize,
    episodes: usize,
    out: &Path,
) -> Result<Vec<PlannedRun>, JobError> {
    let what = format!("figure {key}");
    let seed0 = match figure_spec(task, key)? {
        FigureSpec::Returns {
            methods, wirings, ..
        } => {
            let rows = rows::rows(task, &methods, &wirings, out, &what)?;
            return Ok(rows::plan(
                &rows,
                (seeds, episodes),
                None,
                &Default::default(),
            ));
        }
        FigureSpec::Change {
            methods,
            wirings,
            at_episode,
            plant,
            ..
        } => {
            let rows = rows::rows(task, &methods, &wirings, out, &what)?;
            let change = PlantChange {
                episode: at_episode,
                plant,
            };
            let sets = Default::default();
            return Ok(rows::plan(&rows, (seeds, episodes), Some(&change), &sets));
        }
        FigureSpec::Variants {
            methods,
            wirings,
            variants,
            ..
        } => return variants::plan(task, &methods, &wirings, &variants, (seeds, episodes), out),
        FigureSpec::EmotionTraces { .. } => vec![Method::Emotion],
        FigureSpec::Trajectories { methods, .. } => methods,
    };
    // The traces and trajectory figures draw seed 0.
    Ok(seed0
        .into_iter()
        .map(|method| planned(task, method, 0, episodes, out, None))
        .collect())
}

/// The plan's entry for one run of `method` and `seed` on `task` under `out`.
pub(crate) fn planned(
    task: &TaskConfig,
    method: Method,
    seed: u64,
    episodes: usize,
    out: &Path,
    change: Option<&PlantChange>,
) -> PlannedRun {
    let (dir, options) = planned_run(out, method, seed, episodes, change);
    PlannedRun {
        method: method.name().to_string(),
        horizon: method.horizon(),
        seed,
        episodes,
        done: previous_run(&dir, task, &options).is_some(),
        dir,
        plant_change: change.cloned(),
        sets: Vec::new(),
        args: Vec::new(),
    }
}

/// Write a figure's data file ([`data`]) for `task` as run into `out`.
pub(crate) fn write_figure_data(
    task: &TaskConfig,
    (number, caption): (&str, &str),
    kind: data::DataKind,
    (seeds, episodes): (usize, usize),
    groups: Vec<data::DataGroup>,
    out: &Path,
) -> Result<(), JobError> {
    let d = data::FigureData {
        figure: number.to_string(),
        kind,
        caption: caption.to_string(),
        task: task.name.clone(),
        mb_horizon: task.controller.mb_horizon,
        seeds,
        episodes,
        written_by: format!("limbic {}", env!("CARGO_PKG_VERSION")),
        made_by: crate::jobs::run::Provenance::current(),
        configuration: serde_json::to_value(task).unwrap_or_default(),
        groups,
    };
    data::write(&d, out)
}

/// What `limbic experiment --figure N` made, for the command line to report.
pub enum FigureOutcome {
    Returns(ExperimentReport),
    /// The numbers of the episodes shown.
    Traces(trace_table::TracesReport),
    /// The table of the methods' distances to the goal.
    Trajectories(String),
    Change(change::ChangeReport),
    Variants(variants::VariantsReport),
}

/// Run figure `number` of `task` into `out` (`seeds` applies to return figures; the others
/// draw seed 0).
pub fn run_figure(
    task: &TaskConfig,
    number: &str,
    seeds: usize,
    episodes: usize,
    threads: usize,
    out: &Path,
) -> Result<FigureOutcome, JobError> {
    std::fs::create_dir_all(out).map_err(super::io_error(out))?;
    match figure_spec(task, number)? {
        FigureSpec::Returns {
            caption,
            methods,
            wirings,
        } => {
            let rows = rows::rows(task, &methods, &wirings, out, &format!("figure {number}"))?;
            let per_row = rows::run(&rows, (seeds, episodes, threads), None)?;
            let mut report = returns::summarise(
                task.into(),
                number,
                &caption,
                &rows::methods(&rows),
                &per_row,
                episodes,
            );
            comparison::relabel(&mut report.methods, rows.iter().map(|r| &r.label));
            returns::write(&report, out)?;
            let kind = data::DataKind::Returns;
            let all = vec![data::DataGroup::whole(rows::data_rows(&rows, &per_row))];
            write_figure_data(task, (number, &caption), kind, (seeds, episodes), all, out)?;
            Ok(FigureOutcome::Returns(report))
        }
        FigureSpec::EmotionTraces {
            caption,
            episodes: wanted,
        } => {
            let runs = run_all(task, &[(Method::Emotion, 0)], episodes, threads, out)?;
            let dir = run_dir(out, &Method::Emotion, 0);
            let (shown, traced) =
                traces::draw(task, number, &caption, &runs[0], &dir, &wanted, out)?;
            let names = (task.name.as_str(), number, caption.as_str());
            let report = trace_table::summarise(names, &runs[0], &traced, &shown);
            returns::write_table(out, number, &trace_table::table(&report))?;
            let row = data::DataRow::new(label(&Method::Emotion), Method::Emotion, &runs[..1]);
            let kind = data::DataKind::Traces {
                shown,
                traces: traced,
            };
            let all = vec![data::DataGroup::whole(vec![row])];
            write_figure_data(task, (number, &caption), kind, (1, episodes), all, out)?;
            Ok(FigureOutcome::Traces(report))
        }
        FigureSpec::Trajectories {
            caption,
            methods,
            position,
            goal,
        } => {
            let jobs: Vec<(Method, u64)> = methods.iter().map(|&m| (m, 0)).collect();
            let runs = run_all(task, &jobs, episodes, threads, out)?;
            let dirs: Vec<(String, PathBuf)> = methods
                .iter()
                .map(|m| (label(m), run_dir(out, m, 0)))
                .collect();
            let paths = trajectories::draw(task, number, &caption, &dirs, &position, goal, out)?;
            let title = trajectories::title(&task.name, number, &caption);
            let table = trajectories::table(&title, goal, &paths);
            returns::write_table(out, number, &table)?;
            let rows = methods
                .iter()
                .zip(&runs)
                .map(|(m, r)| data::DataRow::new(label(m), *m, std::slice::from_ref(r)))
                .collect();
            let kind = data::DataKind::Trajectories { goal, paths };
            let all = vec![data::DataGroup::whole(rows)];
            write_figure_data(task, (number, &caption), kind, (1, episodes), all, out)?;
            Ok(FigureOutcome::Trajectories(table))
        }
        FigureSpec::Change {
            caption,
            methods,
            wirings,
            at_episode,
            plant,
        } => {
            if at_episode > episodes {
                return Err(JobError::Usage(format!(
                    "the plant changes at episode {at_episode}: run at least that many episodes"
                )));
            }
            let spec = PlantChange {
                episode: at_episode,
                plant: plant.clone(),
            };
            let rows = rows::rows(task, &methods, &wirings, out, &format!("figure {number}"))?;
            let per_row = rows::run(&rows, (seeds, episodes, threads), Some(&spec))?;
            let mut report = change::summarise(
                &task.name,
                number,
                &caption,
                &rows::methods(&rows),
                &per_row,
                episodes,
                at_episode,
                &plant,
                task.controller.mb_horizon,
            );
            comparison::relabel(&mut report.methods, rows.iter().map(|r| &r.label));
            change::write(&report, out)?;
            let kind = data::DataKind::Change {
                at_episode,
                plant: plant.clone(),
            };
            let all = vec![data::DataGroup::whole(rows::data_rows(&rows, &per_row))];
            write_figure_data(task, (number, &caption), kind, (seeds, episodes), all, out)?;
            Ok(FigureOutcome::Change(report))
        }
        FigureSpec::Variants {
            caption,
            methods,
            wirings,
            variants: list,
        } => {
            let report = variants::run(
                task,
                number,
                &caption,
                &methods,
                &wirings,
                &list,
                (seeds, episodes, threads),
                out,
            )?;
            Ok(FigureOutcome::Variants(report))
        }
    }
}
