//! `limbic experiment --summarise FILE`: a figure's tables recomputed from its data file
//! ([`super::data`]) by the summaries that made them.

use super::super::JobError;
use super::change::{self, ChangeReport};
use super::comparison::relabel;
use super::data::{DataGroup, DataKind, FigureData};
use super::returns::{self, ExperimentReport, TaskName};
use super::trace_table::{self, TracesReport};
use super::variants::{self, VariantReport, VariantsReport};
use crate::jobs::run::RunReport;
use limbic::agent::Method;

/// A returns figure's report, from its one group (or one variant's).
fn returns_report(d: &FigureData, g: &DataGroup, caption: &str) -> ExperimentReport {
    let methods: Vec<Method> = g.rows.iter().map(|r| r.method).collect();
    let runs: Vec<Vec<RunReport>> = g.rows.iter().map(|r| r.runs.clone()).collect();
    let task = TaskName {
        name: &d.task,
        mb_horizon: d.mb_horizon,
    };
    let mut r = returns::summarise(task, &d.figure, caption, &methods, &runs, d.episodes);
    relabel(&mut r.methods, g.rows.iter().map(|r| &r.label));
    r
}

/// What the data's figure summarises to: its report.
pub enum Summary {
    Returns(ExperimentReport),
    Change(ChangeReport),
    Variants(VariantsReport),
    Traces(TracesReport),
    /// A trajectory figure's table.
    Trajectories(String),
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
            relabel(&mut r.methods, g.rows.iter().map(|r| &r.label));
            Summary::Change(r)
        }
        DataKind::Traces { shown, traces } => {
            let run = one()?
                .rows
                .first()
                .and_then(|r| r.runs.first())
                .ok_or_else(|| JobError::Usage(format!("figure {}'s data has no run", d.figure)))?;
            let names = (d.task.as_str(), d.figure.as_str(), d.caption.as_str());
            Summary::Traces(trace_table::summarise(names, run, traces, shown))
        }
        DataKind::Trajectories { goal, paths } => {
            let title = super::trajectories::title(&d.task, &d.figure, &d.caption);
            Summary::Trajectories(super::trajectories::table(&title, *goal, paths))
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
        Summary::Traces(r) => trace_table::table(r),
        Summary::Trajectories(t) => t.clone(),
    }
}

/// Whether `doc` holds `table` as it is recomputed: every line, in order, as one block (a
/// line's trailing spaces aside). A table quoted with other numbers, cut or reordered is not.
pub fn holds_table(doc: &str, table: &str) -> bool {
    let want: Vec<&str> = table.lines().map(str::trim_end).collect();
    let have: Vec<&str> = doc.lines().map(str::trim_end).collect();
    !want.is_empty() && have.windows(want.len()).any(|w| w == want.as_slice())
}
