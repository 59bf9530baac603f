//! The data behind a figure's tables: `<stem>.data.json`, written beside the table by every
//! returns, change and variants figure, and read back by `limbic experiment --summarise FILE`,
//! which recomputes the tables from that file alone — with the same functions that made them.
//!
//! It holds every run's report (per episode: return, solved, mean H, decision times, final
//! distance, …) without the per-run copy of the configuration, which is stored once: the task
//! as run, `--set` overrides included, and per variant the fields it changes.

use super::super::{io_error, JobError};
use super::change::{self, ChangeReport};
use super::returns::{self, ExperimentReport, TaskName};
use super::variants::{self, VariantReport, VariantsReport};
use crate::jobs::run::RunReport;
use limbic::agent::Method;
use limbic::persist::write_atomic;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

type Fields = serde_json::Map<String, serde_json::Value>;

/// Which summary the rows feed.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum DataKind {
    Returns,
    /// The plant changes at `at_episode` (1-based) to `plant`.
    Change {
        at_episode: usize,
        plant: Fields,
    },
    Variants,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FigureData {
    pub figure: String,
    #[serde(flatten)]
    pub kind: DataKind,
    pub caption: String,
    pub task: String,
    /// The reference row's horizon.
    pub mb_horizon: usize,
    pub seeds: usize,
    pub episodes: usize,
    /// The limbic version that wrote the file.
    pub written_by: String,
    /// The task as run.
    pub configuration: serde_json::Value,
    /// One group per variant; returns and change figures have one, unnamed.
    pub groups: Vec<DataGroup>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct DataGroup {
    pub name: String,
    pub description: String,
    /// The task-file fields the variant changes.
    pub set: Fields,
    pub rows: Vec<DataRow>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct DataRow {
    /// The row's name in the table.
    pub label: String,
    pub method: Method,
    /// One per seed, `configuration` emptied.
    pub runs: Vec<RunReport>,
}

impl DataRow {
    pub fn new(label: String, method: Method, runs: &[RunReport]) -> Self {
        let runs = runs
            .iter()
            .map(|r| RunReport {
                configuration: serde_json::Value::Null,
                ..r.clone()
            })
            .collect();
        DataRow {
            label,
            method,
            runs,
        }
    }
}

/// The rows of a figure: `methods[i]` with its runs `per_method[i]`, labelled as the tables
/// label them.
pub fn rows(methods: &[Method], per_method: &[Vec<RunReport>]) -> Vec<DataRow> {
    methods
        .iter()
        .zip(per_method)
        .map(|(m, runs)| DataRow::new(super::label(m), *m, runs))
        .collect()
}

impl DataGroup {
    /// The one group of a returns or change figure.
    pub fn whole(rows: Vec<DataRow>) -> Self {
        DataGroup {
            name: String::new(),
            description: String::new(),
            set: Fields::new(),
            rows,
        }
    }
}

/// Where a figure's data goes.
pub fn path(out: &Path, stem: &str) -> PathBuf {
    out.join(format!("{stem}.data.json"))
}

pub fn write(data: &FigureData, out: &Path) -> Result<(), JobError> {
    let stem = super::file_stem(&data.figure);
    let json = serde_json::to_string(data).expect("figure data serialises");
    write_atomic(&path(out, &stem), json.as_bytes())?;
    Ok(())
}

pub fn read(file: &Path) -> Result<FigureData, JobError> {
    let text = std::fs::read_to_string(file).map_err(io_error(file))?;
    serde_json::from_str(&text).map_err(|e| {
        JobError::Usage(format!(
            "{} is not a figure's data file ({e})",
            file.display()
        ))
    })
}

/// A returns figure's report, from its one group (or one variant's).
fn returns_report(d: &FigureData, g: &DataGroup, caption: &str) -> ExperimentReport {
    let methods: Vec<Method> = g.rows.iter().map(|r| r.method).collect();
    let runs: Vec<Vec<RunReport>> = g.rows.iter().map(|r| r.runs.clone()).collect();
    let task = TaskName {
        name: &d.task,
        mb_horizon: d.mb_horizon,
    };
    let mut r = returns::summarise(task, &d.figure, caption, &methods, &runs, d.episodes);
    for (m, row) in r.methods.iter_mut().zip(&g.rows) {
        m.method = row.label.clone();
    }
    r
}

/// What the data's figure summarises to: its report.
pub enum Summary {
    Returns(ExperimentReport),
    Change(ChangeReport),
    Variants(VariantsReport),
}

pub fn summarise(d: &FigureData) -> Result<Summary, JobError> {
    let one = || {
        d.groups
            .first()
            .ok_or_else(|| JobError::Usage(format!("figure {}'s data has no rows", d.figure)))
    };
    Ok(match &d.kind {
        DataKind::Returns => Summary::Returns(returns_report(d, one()?, &d.caption)),
        DataKind::Change { at_episode, plant } => {
            let g = one()?;
            let methods: Vec<Method> = g.rows.iter().map(|r| r.method).collect();
            let runs: Vec<Vec<RunReport>> = g.rows.iter().map(|r| r.runs.clone()).collect();
            let mut r = change::summarise(
                &d.task,
                &d.figure,
                &d.caption,
                &methods,
                &runs,
                d.episodes,
                *at_episode,
                plant,
                d.mb_horizon,
            );
            for (m, row) in r.methods.iter_mut().zip(&g.rows) {
                m.method = row.label.clone();
            }
            Summary::Change(r)
        }
        DataKind::Variants => Summary::Variants(VariantsReport {
            figure: d.figure.clone(),
            caption: d.caption.clone(),
            task: d.task.clone(),
            seeds: d.seeds,
            episodes: d.episodes,
            variants: d
                .groups
                .iter()
                .map(|g| VariantReport {
                    name: g.name.clone(),
                    description: g.description.clone(),
                    set: g.set.clone(),
                    summary: returns_report(d, g, &format!("{}: {}", d.caption, g.description)),
                })
                .collect(),
        }),
    })
}

/// The Markdown table(s) of a summary, as the figure's `<stem>.md` has them.
pub fn table(s: &Summary) -> String {
    match s {
        Summary::Returns(r) => returns::table(r),
        Summary::Change(r) => change::table(r),
        Summary::Variants(r) => variants::table(r),
    }
}
