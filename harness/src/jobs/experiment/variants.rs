//! The generality experiment (`kind: "variants"`): the same methods, with one configuration,
//! on variants of the task that nobody tuned for — other masses, lengths, rails, forces,
//! friction, another physics engine. Per variant the runs live in `OUT/<variant>/` (a wiring's
//! emotion runs in `OUT/<variant>/wiring_<name>/`), each variant gets the returns figure's
//! summary, and one table and one figure compare them all.

use super::super::JobError;
use super::comparison::{cell, plus_minus, relabel};
use super::data;
use super::figures::{task_with, TaskVariant, Wiring};
use super::returns::{self, ExperimentReport};
use super::rows::{self, FigureRow};
pub use super::variant_targets::median_first_solved;
use super::{run_jobs, Job};
use crate::jobs::run::RunReport;
use crate::plot::{Figure, Panel, BLACK, BLUE, GREEN, ORANGE, RED};
use limbic::agent::Method;
use limbic::task::TaskConfig;
use serde::Serialize;
use std::path::Path;

/// One variant's rows.
#[derive(Debug, Clone, Serialize)]
pub struct VariantReport {
    pub name: String,
    pub description: String,
    pub set: serde_json::Map<String, serde_json::Value>,
    pub summary: ExperimentReport,
}

#[derive(Debug, Clone, Serialize)]
pub struct VariantsReport {
    pub figure: String,
    pub caption: String,
    pub task: String,
    pub seeds: usize,
    pub episodes: usize,
    pub variants: Vec<VariantReport>,
}

/// The rows of one variant: each method on the variant's task, then each wiring's emotion
/// runs on the variant with the wiring's settings ([`rows`]), under `OUT/<variant>/`.
fn variant_rows(
    task: &TaskConfig,
    methods: &[Method],
    wirings: &[Wiring],
    variant: &TaskVariant,
    out: &Path,
) -> Result<Vec<FigureRow>, JobError> {
    let what = format!("variant {}", variant.name);
    let base = task_with(task, &variant.set, &what)?;
    rows::rows(&base, methods, wirings, &out.join(&variant.name), &what)
}

/// The experiment's runs for `limbic experiment --plan`, in the order [`run`] makes them.
pub fn plan(
    task: &TaskConfig,
    methods: &[Method],
    wirings: &[Wiring],
    variants: &[TaskVariant],
    (seeds, episodes): (usize, usize),
    out: &Path,
) -> Result<Vec<super::PlannedRun>, JobError> {
    let mut planned = Vec::new();
    for v in variants {
        let r = variant_rows(task, methods, wirings, v, out)?;
        planned.extend(rows::plan(&r, (seeds, episodes), None, &v.set));
    }
    Ok(planned)
}

/// Run (or reuse) every run of the experiment, then summarise and draw it.
#[allow(clippy::too_many_arguments)]
pub fn run(
    task: &TaskConfig,
    key: &str,
    caption: &str,
    methods: &[Method],
    wirings: &[Wiring],
    variants: &[TaskVariant],
    (seeds, episodes, threads): (usize, usize, usize),
    out: &Path,
) -> Result<VariantsReport, JobError> {
    let all: Vec<Vec<FigureRow>> = variants
        .iter()
        .map(|v| variant_rows(task, methods, wirings, v, out))
        .collect::<Result<_, _>>()?;
    let jobs: Vec<Job> = variants
        .iter()
        .zip(&all)
        .flat_map(|(v, r)| rows::jobs(r, seeds, &format!("{:<16} ", v.name)))
        .collect();
    let runs = run_jobs(&jobs, episodes, threads, None)?;
    let mut chunks = runs.chunks(seeds.max(1));
    let mut reports = Vec::new();
    let mut groups = Vec::new();
    for (v, r) in variants.iter().zip(&all) {
        let per_row: Vec<Vec<RunReport>> = r
            .iter()
            .map(|_| chunks.next().map(|c| c.to_vec()).unwrap_or_default())
            .collect();
        let mut summary = returns::summarise(
            (&r[0].task).into(),
            key,
            &format!("{caption}: {}", v.description),
            &rows::methods(r),
            &per_row,
            episodes,
        );
        relabel(&mut summary.methods, r.iter().map(|row| &row.label));
        groups.push(data::DataGroup {
            name: v.name.clone(),
            description: v.description.clone(),
            set: v.set.clone(),
            rows: rows::data_rows(r, &per_row),
        });
        returns::write(&summary, &out.join(&v.name))?;
        reports.push(VariantReport {
            name: v.name.clone(),
            description: v.description.clone(),
            set: v.set.clone(),
            summary,
        });
    }
    let report = VariantsReport {
        figure: key.to_string(),
        caption: caption.to_string(),
        task: task.name.clone(),
        seeds,
        episodes,
        variants: reports,
    };
    write(&report, out)?;
    let kind = data::DataKind::Variants;
    super::write_figure_data(task, (key, caption), kind, (seeds, episodes), groups, out)?;
    Ok(report)
}

/// The Markdown table: a row per variant and method.
pub fn table(r: &VariantsReport) -> String {
    let mut s = format!(
        "| variant | method | first solved per seed | median first solved | mean return, episodes 11–{} (± sample std over seeds) | its 95% interval | against the reference | last 5 episodes | mean H | decision median | decision mean |\n|---|---|---|---:|---:|---|---|---:|---:|---:|---:|\n",
        r.episodes
    );
    for v in &r.variants {
        for m in &v.summary.methods {
            let solved: Vec<String> = m
                .first_solved
                .iter()
                .map(|e| e.map_or("—".into(), |e| e.to_string()))
                .collect();
            s += &format!(
                "| {} | {} | {} | {} | {} | {} | {} | {} | {:.2} | {:.3} ms | {} |\n",
                v.name,
                m.method,
                solved.join(", "),
                median_first_solved(m).map_or("—".into(), |e| format!("{e:.1}")),
                plus_minus(m.return_from_11_mean, m.return_from_11_std, 1),
                m.return_from_11_spread.interval_cell(),
                cell(v.summary.reference.as_deref(), m.versus_reference.as_ref()),
                plus_minus(m.final_return_mean, m.final_return_std, 1),
                m.mean_horizon,
                m.decision_us_median * 1e-3,
                m.decision_us_mean
                    .map_or("—".to_string(), |us| format!("{:.3} ms", us * 1e-3))
            );
        }
    }
    let named: Vec<_> = r
        .variants
        .iter()
        .map(|v| (v.name.as_str(), &v.summary))
        .collect();
    let targets = super::variant_targets::table(&named, r.episodes);
    if !targets.is_empty() {
        s += "\n";
        s += &targets;
    }
    s
}

fn figure(r: &VariantsReport) -> Figure {
    let colours = [BLACK, BLUE, GREEN, ORANGE, RED];
    let e: Vec<f64> = (1..=r.episodes).map(|k| k as f64).collect();
    let mut fig = Figure::new(
        &format!(
            "{} — {} ({} seeds, mean return per episode)",
            r.task, r.caption, r.seeds
        ),
        3,
    );
    for v in &r.variants {
        let mut p = Panel::new(&v.name, "episode", "return");
        // Rows past the palette's five colours reuse them, dashed: every row is drawn.
        for (k, (m, &c)) in v
            .summary
            .methods
            .iter()
            .zip(colours.iter().cycle())
            .enumerate()
        {
            let dashed = k >= colours.len();
            p = p.line(&m.method, e.clone(), m.return_mean.clone(), c, dashed);
        }
        fig = fig.panel(p);
    }
    fig
}

/// `<key>.json`, `<key>.svg` and `<key>.md` in `out`.
pub fn write(report: &VariantsReport, out: &Path) -> Result<(), JobError> {
    returns::write_files(out, &report.figure, report, figure(report), &table(report))
}
