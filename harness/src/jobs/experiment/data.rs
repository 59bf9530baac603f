//! The data behind a figure's tables: `<stem>.data.json`, written beside the table by every
//! returns, change, variants, emotion-trace and trajectory figure, and read back by `limbic
//! experiment --summarise FILE` ([`super::recompute`]), which recomputes the tables from that file alone — with the same
//! functions that made them.
//!
//! It holds every run's report (per episode: return, solved, mean H, decision times, final
//! distance, …) without the per-run copy of the configuration, which is stored once: the task
//! as run, `--set` overrides included, and per variant the fields it changes.

use super::super::{io_error, JobError};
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
    /// An emotion-trace figure: the traces of the episodes it shows (1-based `shown`) of its
    /// one run (the one row).
    Traces {
        shown: Vec<usize>,
        traces: Vec<crate::jobs::run::EmotionTrace>,
    },
    /// A trajectory figure: each row's (method's) last-episode path of its seed-0 run.
    Trajectories {
        goal: [f64; 3],
        paths: Vec<super::trajectories::TrajectoryPath>,
    },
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
    /// The numerics version and commit of the binary that wrote it (every run also records its
    /// own, in `made_by`; reports older than the stamp have numerics 0).
    #[serde(default)]
    pub made_by: crate::jobs::run::Provenance,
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
    /// The task-file fields the row sets on top of its group's (a wiring's).
    #[serde(default, skip_serializing_if = "Fields::is_empty")]
    pub set: Fields,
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
            set: Fields::new(),
        }
    }

    pub fn with_set(self, set: Fields) -> Self {
        DataRow { set, ..self }
    }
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
