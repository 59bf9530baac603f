//! Return figures (Figs. 7, 8, 11, 12): the return per episode of each method, mean ± std over
//! seeds, and the table of episodes to first solve, final return (and, for reaching tasks,
//! final distance) and decision time.

use super::super::{io_error, JobError};
use super::comparison::{cell, compare_rows, plus_minus, spread, Compared, Comparison, SeedSpread};
use super::label;
use crate::jobs::run::RunReport;
use crate::plot::{Figure, Panel, BLACK, BLUE, GREEN, ORANGE, RED};
use limbic::agent::Method;
use limbic::persist::write_atomic;
use limbic::task::TaskConfig;
use serde::Serialize;
use std::path::Path;

#[derive(Debug, Clone, Serialize)]
pub struct MethodSummary {
    /// The row's label.
    pub method: String,
    /// What it runs (a wiring's row: the emotion-modulated method).
    pub kind: Method,
    pub horizon: usize,
    /// Per seed: the first solved episode (1-based), if any.
    pub first_solved: Vec<Option<usize>>,
    /// Solved episodes over every seed, and the episodes run: a row whose returns are level
    /// with another's can still hold the goal far less often (a pole kept near the top but
    /// dipping under the criterion's angle), which the mean return alone hides.
    #[serde(default)]
    pub solved_episodes: (usize, usize),
    /// Mean and sample std over seeds of the mean return of the last 5 episodes.
    pub final_return_mean: f64,
    pub final_return_std: f64,
    /// Mean and sample std over seeds of the mean return of episodes 11 to the last (the part of a
    /// run after the first learning; all episodes in runs of 10 or fewer).
    pub return_from_11_mean: f64,
    pub return_from_11_std: f64,
    /// Per seed: the mean return of episodes 11 to the last, and of the last 5 episodes.
    pub return_from_11_per_seed: Vec<f64>,
    pub final_return_per_seed: Vec<f64>,
    /// The mean return of episodes 11 to the last over seeds: sample deviation and 95%
    /// bootstrap interval.
    pub return_from_11_spread: SeedSpread,
    /// That return against the reference row's (None for the reference itself, or when the
    /// figure has none).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub versus_reference: Option<Comparison>,
    /// Mean over seeds of the mean planning horizon of the episodes after the warm-up.
    pub mean_horizon: f64,
    /// Median over all decisions' per-episode medians, and the largest per-episode p99 (µs).
    pub decision_us_median: f64,
    pub decision_us_p99: f64,
    /// Per seed: the median of its episodes' decision medians (µs).
    pub decision_us_per_seed: Vec<f64>,
    /// The mean of every decision after the warm-up (µs): what planning costs in all, where
    /// plans held between solves make the median a held step's. None when a report predates
    /// the per-episode means.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub decision_us_mean: Option<f64>,
    /// Per seed: the mean of its decisions after the warm-up (µs; empty where a report
    /// predates the per-episode means).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub decision_us_mean_per_seed: Vec<f64>,
    pub return_mean: Vec<f64>,
    pub return_std: Vec<f64>,
    /// Reaching tasks: mean and sample std over seeds of the mean final distance (m) of the last 5
    /// episodes, and of the final distance per episode.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub final_distance: Option<(f64, f64)>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub distance_mean: Vec<f64>,
}

/// What a summary needs of its task: the name and the reference row's horizon.
#[derive(Debug, Clone, Copy)]
pub struct TaskName<'a> {
    pub name: &'a str,
    pub mb_horizon: usize,
}

impl<'a> From<&'a TaskConfig> for TaskName<'a> {
    fn from(t: &'a TaskConfig) -> Self {
        TaskName {
            name: &t.name,
            mb_horizon: t.controller.mb_horizon,
        }
    }
}

impl Compared for MethodSummary {
    fn label(&self) -> &str {
        &self.method
    }
    fn set_label(&mut self, label: String) {
        self.method = label;
    }
    fn per_seed(&self) -> &[f64] {
        &self.return_from_11_per_seed
    }
    fn set_comparison(&mut self, c: Comparison) {
        self.versus_reference = Some(c);
    }
}

#[derive(Debug, Clone, Serialize)]
pub struct ExperimentReport {
    pub figure: String,
    pub caption: String,
    pub task: String,
    pub seeds: usize,
    pub episodes: usize,
    /// The row the others are tested against (MB with the task's `mb_horizon`), if present.
    pub reference: Option<String>,
    pub methods: Vec<MethodSummary>,
}

/// Mean and sample standard deviation over seeds (NaN with one seed).
fn mean_std(v: &[f64]) -> (f64, f64) {
    super::statistics::mean_and_sample_std(v)
}

/// Mean over the last 5 episodes (fewer in short runs) of a per-episode quantity.
fn tail_mean(r: &RunReport, f: impl Fn(&crate::jobs::run::EpisodeReport) -> f64) -> f64 {
    let tail = &r.episodes[r.episodes.len().saturating_sub(5)..];
    tail.iter().map(f).sum::<f64>() / tail.len() as f64
}

/// `runs[i]` holds the runs (one per seed) of `methods[i]`; `task` names the task and gives
/// the reference row's horizon (its `mb_horizon`).
pub fn summarise(
    task: TaskName<'_>,
    number: &str,
    caption: &str,
    methods: &[Method],
    runs: &[Vec<RunReport>],
    episodes: usize,
) -> ExperimentReport {
    let mut summaries = Vec::new();
    for (method, runs) in methods.iter().zip(runs) {
        let (mut return_mean, mut return_std, mut distance_mean) =
            (Vec::new(), Vec::new(), Vec::new());
        let reaching = runs
            .iter()
            .all(|r| r.episodes.iter().all(|e| e.final_distance.is_some()));
        for e in 0..episodes {
            let v: Vec<f64> = runs.iter().map(|r| r.episodes[e].total_reward).collect();
            let (m, s) = mean_std(&v);
            return_mean.push(m);
            return_std.push(s);
            if reaching {
                let d: Vec<f64> = runs
                    .iter()
                    .filter_map(|r| r.episodes[e].final_distance)
                    .collect();
                distance_mean.push(mean_std(&d).0);
            }
        }
        let finals: Vec<f64> = runs
            .iter()
            .map(|r| tail_mean(r, |e| e.total_reward))
            .collect();
        let (fm, fs) = mean_std(&finals);
        let from_11: Vec<f64> = runs
            .iter()
            .map(|r| {
                let eps = &r.episodes[if r.episodes.len() > 10 { 10 } else { 0 }..];
                eps.iter().map(|e| e.total_reward).sum::<f64>() / eps.len() as f64
            })
            .collect();
        let (m11, s11) = mean_std(&from_11);
        let horizons: Vec<f64> = runs
            .iter()
            .map(|r| {
                let eps = &r.episodes[1.min(r.episodes.len())..];
                eps.iter().map(|e| e.mean_horizon).sum::<f64>() / eps.len().max(1) as f64
            })
            .collect();
        let final_distance = reaching.then(|| {
            let d: Vec<f64> = runs
                .iter()
                .map(|r| tail_mean(r, |e| e.final_distance.unwrap_or(f64::NAN)))
                .collect();
            mean_std(&d)
        });
        // Decision times of the episodes after the random warm-up.
        let mut medians: Vec<f64> = runs
            .iter()
            .flat_map(|r| r.episodes.iter().skip(1).map(|e| e.decision_us_median))
            .collect();
        medians.sort_by(f64::total_cmp);
        let p99 = runs
            .iter()
            .flat_map(|r| r.episodes.iter().skip(1).map(|e| e.decision_us_p99))
            .fold(0.0, f64::max);
        let decision_us_per_seed = runs
            .iter()
            .map(|r| {
                let mut m: Vec<f64> = r
                    .episodes
                    .iter()
                    .skip(1)
                    .map(|e| e.decision_us_median)
                    .collect();
                m.sort_by(f64::total_cmp);
                m.get(m.len() / 2).copied().unwrap_or(f64::NAN)
            })
            .collect();
        // Episodes have equal lengths, and a figure's runs equal counts of them, so the mean of
        // the per-seed means of the episodes' means is the mean decision.
        let per_seed_means: Option<Vec<f64>> = runs
            .iter()
            .map(|r| {
                let m: Option<Vec<f64>> = r
                    .episodes
                    .iter()
                    .skip(1)
                    .map(|e| e.decision_us_mean)
                    .collect();
                m.filter(|m| !m.is_empty())
                    .map(|m| m.iter().sum::<f64>() / m.len() as f64)
            })
            .collect();
        let decision_us_mean = per_seed_means
            .as_ref()
            .filter(|m| !m.is_empty())
            .map(|m| m.iter().sum::<f64>() / m.len() as f64);
        summaries.push(MethodSummary {
            method: label(method),
            kind: *method,
            horizon: method.horizon(),
            first_solved: runs
                .iter()
                .map(|r| r.first_solved_episode.map(|e| e + 1))
                .collect(),
            solved_episodes: (
                runs.iter()
                    .map(|r| r.episodes.iter().filter(|e| e.solved).count())
                    .sum(),
                runs.iter().map(|r| r.episodes.len()).sum(),
            ),
            final_return_mean: fm,
            final_return_std: fs,
            return_from_11_mean: m11,
            return_from_11_std: s11,
            return_from_11_spread: spread(&from_11),
            return_from_11_per_seed: from_11,
            final_return_per_seed: finals,
            versus_reference: None,
            mean_horizon: mean_std(&horizons).0,
            decision_us_median: medians.get(medians.len() / 2).copied().unwrap_or(f64::NAN),
            decision_us_p99: p99,
            decision_us_per_seed,
            decision_us_mean,
            decision_us_mean_per_seed: per_seed_means.unwrap_or_default(),
            return_mean,
            return_std,
            final_distance,
            distance_mean,
        });
    }
    let reference = compare_rows(&mut summaries, methods, task.mb_horizon);
    ExperimentReport {
        figure: number.to_string(),
        caption: caption.to_string(),
        task: task.name.to_string(),
        seeds: runs.first().map_or(0, |r| r.len()),
        episodes,
        reference,
        methods: summaries,
    }
}

/// `figureN.json`, `figureN.svg` and `figureN.md` in `out`.
pub fn write(report: &ExperimentReport, out: &Path) -> Result<(), JobError> {
    write_files(out, &report.figure, report, figure(report), &table(report))
}

/// A figure's three files in `out`: `<stem>.json` (the report), `<stem>.svg`, `<stem>.md`
/// (the table), for figure `key`.
pub(super) fn write_files(
    out: &Path,
    key: &str,
    report: &impl Serialize,
    drawn: Figure,
    table: &str,
) -> Result<(), JobError> {
    let n = super::file_stem(key);
    let json = serde_json::to_string_pretty(report).expect("report serialises");
    write_atomic(&out.join(format!("{n}.json")), json.as_bytes())?;
    drawn
        .save(&out.join(format!("{n}.svg")))
        .map_err(io_error(out))?;
    write_table(out, key, table)
}

/// A figure's table, `<stem>.md` in `out`, for figure `key`.
pub(super) fn write_table(out: &Path, key: &str, table: &str) -> Result<(), JobError> {
    let n = super::file_stem(key);
    write_atomic(&out.join(format!("{n}.md")), table.as_bytes())?;
    Ok(())
}

fn figure(r: &ExperimentReport) -> Figure {
    let colours = [BLACK, BLUE, GREEN, ORANGE, RED];
    let e: Vec<f64> = (1..=r.episodes).map(|k| k as f64).collect();
    let mut p = Panel::new(
        "return per episode (mean ± sample std over seeds)",
        "episode",
        "return",
    );
    // Rows past the palette's five colours reuse them, dashed and without a band.
    for (k, (m, &c)) in r.methods.iter().zip(colours.iter().cycle()).enumerate() {
        let dashed = k >= colours.len();
        if dashed {
            p = p.line(&m.method, e.clone(), m.return_mean.clone(), c, true);
            continue;
        }
        let lo = m
            .return_mean
            .iter()
            .zip(&m.return_std)
            .map(|(a, s)| a - s.max(0.0)) // one seed: no band
            .collect();
        let hi = m
            .return_mean
            .iter()
            .zip(&m.return_std)
            .map(|(a, s)| a + s.max(0.0))
            .collect();
        p = p.band("", e.clone(), lo, hi, c).line(
            &m.method,
            e.clone(),
            m.return_mean.clone(),
            c,
            false,
        );
    }
    let mut fig = Figure::new(
        &format!("{} — Fig. {} ({} seeds)", r.task, r.figure, r.seeds),
        1,
    )
    .panel(p);
    if r.methods.iter().all(|m| !m.distance_mean.is_empty()) {
        let mut d = Panel::new(
            "final distance to the goal (mean over seeds)",
            "episode",
            "distance [cm]",
        );
        for (k, (m, &c)) in r.methods.iter().zip(colours.iter().cycle()).enumerate() {
            d = d.line(
                &m.method,
                e.clone(),
                m.distance_mean.iter().map(|x| x * 100.0).collect(),
                c,
                k >= colours.len(),
            );
        }
        fig = fig.panel(d);
    }
    fig
}

/// The Markdown table of the summary (with a final-distance column for reaching tasks).
pub fn table(r: &ExperimentReport) -> String {
    let reaching = r.methods.iter().any(|m| m.final_distance.is_some());
    let mut s = String::from(
        "| method | first solved episode per seed | mean return, episodes 11–end (mean ± sample std over seeds) | its 95% interval | against the reference | final return (last 5 episodes, mean ± sample std) | solved episodes |",
    );
    if reaching {
        s += " final distance (last 5 episodes) |";
    }
    s += " mean H | decision median | decision mean | decision p99 (worst episode) |\n|---|---|---|---|---|---|---:|";
    if reaching {
        s += "---|";
    }
    s += "---:|---:|---:|---:|\n";
    for m in &r.methods {
        let solved: Vec<String> = m
            .first_solved
            .iter()
            .map(|e| e.map_or("—".into(), |e| e.to_string()))
            .collect();
        s += &format!(
            "| {} | {} | {} | {} | {} | {} | {} of {} |",
            m.method,
            solved.join(", "),
            plus_minus(m.return_from_11_mean, m.return_from_11_std, 1),
            m.return_from_11_spread.interval_cell(),
            cell(r.reference.as_deref(), m.versus_reference.as_ref()),
            plus_minus(m.final_return_mean, m.final_return_std, 1),
            m.solved_episodes.0,
            m.solved_episodes.1,
        );
        if reaching {
            s += &m.final_distance.map_or(" — |".to_string(), |(d, sd)| {
                format!(" {} cm |", plus_minus(d * 100.0, sd * 100.0, 1))
            });
        }
        s += &format!(
            " {:.2} | {:.3} ms | {} | {:.2} ms |\n",
            m.mean_horizon,
            m.decision_us_median * 1e-3,
            m.decision_us_mean
                .map_or("—".to_string(), |us| format!("{:.3} ms", us * 1e-3)),
            m.decision_us_p99 * 1e-3
        );
    }
    let claims = claims(r);
    if !claims.is_empty() {
        s += "\n";
        s += &super::claims::text(r.seeds, &claims);
    }
    s
}

/// The verdicts on the paper's claims for the figure's emotion-modulated rows
/// ([`super::claims`]).
pub fn claims(r: &ExperimentReport) -> Vec<super::claims::ClaimCheck> {
    let rows: Vec<super::claims::Row> = r
        .methods
        .iter()
        .map(|m| super::claims::Row {
            label: &m.method,
            kind: m.kind,
            returns: &m.return_from_11_per_seed,
            decisions: &m.decision_us_per_seed,
            decision_means: &m.decision_us_mean_per_seed,
        })
        .collect();
    super::claims::check(&rows, r.reference.as_deref())
}
