//! The rows of a returns, change or variants figure: each listed method on the task, then one
//! emotion-modulated row per wiring (`wirings` in the figure's definition: the paper's wiring
//! beside the task's own), run on the task with the wiring's settings and kept in a folder of
//! its own (`wiring_<name>/`), so that the wirings are compared on the same seeds as the methods.

use super::super::JobError;
use super::data::DataRow;
use super::figures::{task_with, Wiring};
use super::{label, run_jobs, Job, PlannedRun};
use crate::jobs::run::{PlantChange, RunReport};
use limbic::agent::Method;
use limbic::task::TaskConfig;
use std::path::{Path, PathBuf};

pub type Fields = serde_json::Map<String, serde_json::Value>;

/// One row: what runs, under which name, where.
pub struct FigureRow {
    pub task: TaskConfig,
    pub method: Method,
    pub label: String,
    /// The folder its runs live in (`run_dir` below it).
    pub dir: PathBuf,
    /// The task-file settings the row adds to the figure's task (a wiring's; empty for a
    /// method's).
    pub set: Fields,
}

/// The label of a wiring's row.
pub fn wiring_label(name: &str) -> String {
    format!("emotion-modulated ({name} wiring)")
}

/// The label of a wiring's row of `method`: the emotion's as above, another method's by its
/// own label and the wiring's name.
fn row_label(method: &Method, name: &str) -> String {
    match method {
        Method::Emotion => wiring_label(name),
        other => format!("{} ({name})", label(other)),
    }
}

/// The rows of `methods` and `wirings` on `task`, their runs under `dir`; `what` names the
/// figure (or variant) in an error.
pub fn rows(
    task: &TaskConfig,
    methods: &[Method],
    wirings: &[Wiring],
    dir: &Path,
    what: &str,
) -> Result<Vec<FigureRow>, JobError> {
    let mut rows: Vec<FigureRow> = methods
        .iter()
        .map(|m| FigureRow {
            task: task.clone(),
            method: *m,
            label: label(m),
            dir: dir.to_path_buf(),
            set: Fields::new(),
        })
        .collect();
    for w in wirings {
        rows.push(FigureRow {
            task: task_with(task, &w.set, &format!("{what}, wiring {}", w.name))?,
            method: w.method,
            label: row_label(&w.method, &w.name),
            dir: dir.join(format!("wiring_{}", w.name)),
            set: w.set.clone(),
        });
    }
    Ok(rows)
}

/// Every row's runs for seeds `0..seeds`, as jobs in row order (`tag` prefixes their progress
/// lines).
pub(crate) fn jobs<'a>(rows: &'a [FigureRow], seeds: usize, tag: &str) -> Vec<Job<'a>> {
    rows.iter()
        .flat_map(|r| {
            (0..seeds as u64).map(move |seed| Job {
                task: &r.task,
                method: r.method,
                seed,
                out: &r.dir,
                tag: tag.to_string(),
            })
        })
        .collect()
}

/// Run (or reuse) every row's runs; per row, its runs in seed order.
pub fn run(
    rows: &[FigureRow],
    (seeds, episodes, threads): (usize, usize, usize),
    change: Option<&PlantChange>,
) -> Result<Vec<Vec<RunReport>>, JobError> {
    let runs = run_jobs(&jobs(rows, seeds, ""), episodes, threads, change)?;
    Ok(runs.chunks(seeds.max(1)).map(|c| c.to_vec()).collect())
}

/// The rows' planned runs (`limbic experiment --plan`), each with the `--set`s that make it:
/// `extra` (a variant's) and the row's own.
pub fn plan(
    rows: &[FigureRow],
    (seeds, episodes): (usize, usize),
    change: Option<&PlantChange>,
    extra: &Fields,
) -> Vec<PlannedRun> {
    let as_sets =
        |set: &Fields| -> Vec<String> { set.iter().map(|(k, x)| format!("{k}={x}")).collect() };
    let mut planned = Vec::new();
    for r in rows {
        let mut sets = as_sets(extra);
        sets.extend(as_sets(&r.set));
        for seed in 0..seeds as u64 {
            let mut p = super::planned(&r.task, r.method, seed, episodes, &r.dir, change);
            p.sets = sets.clone();
            planned.push(p);
        }
    }
    planned
}

/// The rows as the figure's data file stores them.
pub fn data_rows(rows: &[FigureRow], per_row: &[Vec<RunReport>]) -> Vec<DataRow> {
    rows.iter()
        .zip(per_row)
        .map(|(r, runs)| DataRow::new(r.label.clone(), r.method, runs).with_set(r.set.clone()))
        .collect()
}

/// The rows' methods, in order (a wiring's row is the emotion-modulated method).
pub fn methods(rows: &[FigureRow]) -> Vec<Method> {
    rows.iter().map(|r| r.method).collect()
}
