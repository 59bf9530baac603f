//! The change experiment (beyond the paper): the plant changes in the middle of the run — a
//! longer, heavier pole; a payload in the hand — and nobody tells the controller. Does the
//! emotion do what the paper says it is for: plan again when the habit fails, and return to
//! habit when skill returns?
//!
//! Per method (mean ± std over seeds) the return and the mean horizon per episode, with the
//! change marked, and a table: episodes to solve again after the change, the solved episodes
//! after it, the mean H and return of the 5 episodes before and after it, the mean return of
//! every episode after it, and the decision time.

use super::super::JobError;
use super::comparison::{cell, compare_rows, spread, Compared, Comparison, SeedSpread};
use super::label;
use crate::jobs::run::RunReport;
use crate::plot::{Figure, Panel, BLACK, BLUE, GREEN, ORANGE, RED};
use limbic::agent::Method;
use serde::Serialize;
use std::path::Path;

#[derive(Debug, Clone, Serialize)]
pub struct ChangeSummary {
    pub method: String,
    /// Per seed: episodes after the change until the first solved one (1 = the first episode
    /// with the changed plant was solved), None if never.
    pub resolve_after: Vec<Option<usize>>,
    /// Mean over seeds of the mean horizon of the 5 episodes before and after the change.
    pub horizon_before: f64,
    pub horizon_after: f64,
    /// Mean over seeds of the mean return of the 5 episodes before and after the change.
    pub return_before: f64,
    pub return_after: f64,
    /// Per seed: the mean return of the 5 episodes after the change; its sample deviation and
    /// 95% bootstrap interval over seeds, and the test against the reference row's (None for
    /// the reference itself or when the figure has none).
    pub return_after_per_seed: Vec<f64>,
    pub return_after_spread: SeedSpread,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub versus_reference: Option<Comparison>,
    /// Solved episodes with the changed plant, summed over seeds (of seeds × those episodes).
    pub solved_after: usize,
    /// Mean and sample std over seeds of the mean return of every episode with the changed
    /// plant: how well a method lives with the change, not just how it meets it.
    pub return_rest_mean: f64,
    pub return_rest_std: f64,
    /// Median of the per-episode decision medians after the warm-up (µs).
    pub decision_us_median: f64,
    pub return_mean: Vec<f64>,
    pub return_std: Vec<f64>,
    pub horizon_mean: Vec<f64>,
}

impl Compared for ChangeSummary {
    fn label(&self) -> &str {
        &self.method
    }
    fn set_label(&mut self, label: String) {
        self.method = label;
    }
    fn per_seed(&self) -> &[f64] {
        &self.return_after_per_seed
    }
    fn set_comparison(&mut self, c: Comparison) {
        self.versus_reference = Some(c);
    }
}

#[derive(Debug, Clone, Serialize)]
pub struct ChangeReport {
    pub figure: String,
    pub caption: String,
    pub task: String,
    pub seeds: usize,
    pub episodes: usize,
    /// The first episode (1-based) with the changed plant, and what changed.
    pub change_episode: usize,
    pub change: serde_json::Map<String, serde_json::Value>,
    /// The row the others are tested against (MB with the task's `mb_horizon`), if present.
    pub reference: Option<String>,
    pub methods: Vec<ChangeSummary>,
}

/// Mean and sample standard deviation over seeds (NaN with one seed).
fn mean_std(v: &[f64]) -> (f64, f64) {
    super::statistics::mean_and_sample_std(v)
}

/// Mean of `f` over the episodes with 0-based indices in `range` (clipped to the run).
fn window_mean(
    r: &RunReport,
    range: std::ops::Range<usize>,
    f: impl Fn(&crate::jobs::run::EpisodeReport) -> f64,
) -> f64 {
    let eps = &r.episodes[range.start.min(r.episodes.len())..range.end.min(r.episodes.len())];
    eps.iter().map(f).sum::<f64>() / eps.len().max(1) as f64
}

#[allow(clippy::too_many_arguments)]
pub fn summarise(
    task: &str,
    key: &str,
    caption: &str,
    methods: &[Method],
    runs: &[Vec<RunReport>],
    episodes: usize,
    change_episode: usize,
    change: &serde_json::Map<String, serde_json::Value>,
    mb_horizon: usize,
) -> ChangeReport {
    let at = change_episode - 1; // 0-based index of the first changed episode
    let mut summaries: Vec<ChangeSummary> = methods
        .iter()
        .zip(runs)
        .map(|(m, runs)| {
            let per_episode = |f: &dyn Fn(&crate::jobs::run::EpisodeReport) -> f64| {
                (0..episodes)
                    .map(|e| mean_std(&runs.iter().map(|r| f(&r.episodes[e])).collect::<Vec<_>>()))
                    .collect::<Vec<_>>()
            };
            let returns = per_episode(&|e| e.total_reward);
            let horizons = per_episode(&|e| e.mean_horizon);
            let mean_over_seeds = |range: std::ops::Range<usize>, horizon: bool| {
                mean_std(
                    &runs
                        .iter()
                        .map(|r| {
                            window_mean(r, range.clone(), |e| {
                                if horizon {
                                    e.mean_horizon
                                } else {
                                    e.total_reward
                                }
                            })
                        })
                        .collect::<Vec<_>>(),
                )
                .0
            };
            let before = at.saturating_sub(5)..at;
            let after = at..at + 5;
            let after_per_seed: Vec<f64> = runs
                .iter()
                .map(|r| window_mean(r, after.clone(), |e| e.total_reward))
                .collect();
            let rest: Vec<f64> = runs
                .iter()
                .map(|r| window_mean(r, at..episodes, |e| e.total_reward))
                .collect();
            let (return_rest_mean, return_rest_std) = mean_std(&rest);
            let solved_after = runs
                .iter()
                .map(|r| r.episodes.iter().skip(at).filter(|e| e.solved).count())
                .sum();
            let mut medians: Vec<f64> = runs
                .iter()
                .flat_map(|r| r.episodes.iter().skip(1).map(|e| e.decision_us_median))
                .collect();
            medians.sort_by(f64::total_cmp);
            ChangeSummary {
                method: label(m),
                resolve_after: runs
                    .iter()
                    .map(|r| {
                        r.episodes
                            .iter()
                            .skip(at)
                            .position(|e| e.solved)
                            .map(|k| k + 1)
                    })
                    .collect(),
                horizon_before: mean_over_seeds(before.clone(), true),
                horizon_after: mean_over_seeds(after.clone(), true),
                return_before: mean_over_seeds(before, false),
                return_after: mean_over_seeds(after, false),
                return_after_spread: spread(&after_per_seed),
                return_after_per_seed: after_per_seed,
                versus_reference: None,
                solved_after,
                return_rest_mean,
                return_rest_std,
                decision_us_median: medians.get(medians.len() / 2).copied().unwrap_or(f64::NAN),
                return_mean: returns.iter().map(|p| p.0).collect(),
                return_std: returns.iter().map(|p| p.1).collect(),
                horizon_mean: horizons.iter().map(|p| p.0).collect(),
            }
        })
        .collect();
    let reference = compare_rows(&mut summaries, methods, mb_horizon);
    ChangeReport {
        reference,
        figure: key.to_string(),
        caption: caption.to_string(),
        task: task.to_string(),
        seeds: runs.first().map_or(0, |r| r.len()),
        episodes,
        change_episode,
        change: change.clone(),
        methods: summaries,
    }
}

/// `<key>.json`, `<key>.svg` and `<key>.md` in `out`.
pub fn write(report: &ChangeReport, out: &Path) -> Result<(), JobError> {
    super::returns::write_files(out, &report.figure, report, figure(report), &table(report))
}

fn figure(r: &ChangeReport) -> Figure {
    let colours = [BLACK, BLUE, GREEN, ORANGE, RED];
    let e: Vec<f64> = (1..=r.episodes).map(|k| k as f64).collect();
    let at = r.change_episode as f64 - 0.5;
    let mut ret = Panel::new(
        "return per episode (mean ± sample std over seeds)",
        "episode",
        "return",
    );
    let mut hor = Panel::new("mean planning horizon (mean over seeds)", "episode", "H");
    let (mut lo_all, mut hi_all, mut h_max) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
    // Rows past the palette's five colours reuse them, dashed and without a band.
    for (k, (m, &c)) in r.methods.iter().zip(colours.iter().cycle()).enumerate() {
        let dashed = k >= colours.len();
        let bound = |sign: f64| -> Vec<f64> {
            m.return_mean
                .iter()
                .zip(&m.return_std)
                .map(|(a, s)| a + sign * s.max(0.0)) // one seed: no band
                .collect()
        };
        let (lo, hi) = (bound(-1.0), bound(1.0));
        lo_all = lo.iter().copied().fold(lo_all, f64::min);
        hi_all = hi.iter().copied().fold(hi_all, f64::max);
        h_max = m.horizon_mean.iter().copied().fold(h_max, f64::max);
        if !dashed {
            ret = ret.band("", e.clone(), lo, hi, c);
        }
        ret = ret.line(&m.method, e.clone(), m.return_mean.clone(), c, dashed);
        hor = hor.line(&m.method, e.clone(), m.horizon_mean.clone(), c, dashed);
    }
    // The change as a vertical dashed line in both panels.
    ret = ret.line(
        "plant changes",
        vec![at, at],
        vec![lo_all, hi_all],
        RED,
        true,
    );
    hor = hor.line("", vec![at, at], vec![0.0, h_max.max(1.0)], RED, true);
    // The caption (what changed) is in the JSON and the table; the title stays short enough
    // for the panel.
    Figure::new(
        &format!(
            "{} — the plant changes at episode {} ({} seeds)",
            r.task, r.change_episode, r.seeds
        ),
        1,
    )
    .panel(ret)
    .panel(hor)
}

/// The Markdown table of the summary.
pub fn table(r: &ChangeReport) -> String {
    let mut s = format!(
        "Plant change at episode {} of {}: {}.\n\n| method | episodes to solve again, per seed | solved episodes after the change (of {}) | mean H, 5 episodes before → after | mean return, 5 before → after | after: its 95% interval; sample std | after, against the reference | mean return, episodes {}–{} (± sample std) | decision median |\n|---|---|---:|---|---|---|---|---|---:|\n",
        r.change_episode,
        r.episodes,
        serde_json::Value::Object(r.change.clone()),
        r.seeds * (r.episodes + 1).saturating_sub(r.change_episode),
        r.change_episode,
        r.episodes,
    );
    for m in &r.methods {
        let again: Vec<String> = m
            .resolve_after
            .iter()
            .map(|e| e.map_or("—".into(), |e| e.to_string()))
            .collect();
        s += &format!(
            "| {} | {} | {} | {:.2} → {:.2} | {:.1} → {:.1} | {} | {} | {} | {:.3} ms |\n",
            m.method,
            again.join(", "),
            m.solved_after,
            m.horizon_before,
            m.horizon_after,
            m.return_before,
            m.return_after,
            m.return_after_spread.cell(),
            cell(r.reference.as_deref(), m.versus_reference.as_ref()),
            super::comparison::plus_minus(m.return_rest_mean, m.return_rest_std, 1),
            m.decision_us_median * 1e-3
        );
    }
    s
}
