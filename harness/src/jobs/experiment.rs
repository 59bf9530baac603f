//! `limbic experiment --figure 7|8|9`: the paper's comparisons. Fig. 7: the return per episode
//! of the iLQR baseline (H = 25) and of H-step control with H ∈ {0, 2, 4, 6}; Fig. 8: MF,
//! six-step MB and emotion-modulated control (mean ± std over seeds, and a table of episodes to
//! first solve, final return and decision time per method); Fig. 9: the emotion and the
//! horizon over the steps of episodes 6, 26 and 46 of an emotion-modulated run.
//! Runs are independent and deterministic, so they are spread over threads without changing
//! any result.

use super::run::{run, RunOptions, RunReport};
use super::{io_error, JobError};
use crate::plot::{Figure, Panel, BLACK, BLUE, GREEN, ORANGE, RED};
use limbic::agent::Method;
use limbic::persist::write_atomic;
use limbic::task::TaskConfig;
use serde::Serialize;
use std::path::Path;
use std::sync::Mutex;

#[derive(Debug, Clone, Serialize)]
pub struct MethodSummary {
    pub method: String,
    pub horizon: usize,
    /// Per seed: the first solved episode (1-based), if any.
    pub first_solved: Vec<Option<usize>>,
    /// Mean and std over seeds of the mean return of the last 5 episodes.
    pub final_return_mean: f64,
    pub final_return_std: f64,
    /// Median over all decisions' per-episode medians, and the largest per-episode p99 (µs).
    pub decision_us_median: f64,
    pub decision_us_p99: f64,
    pub return_mean: Vec<f64>,
    pub return_std: Vec<f64>,
}

#[derive(Debug, Clone, Serialize)]
pub struct ExperimentReport {
    pub figure: u32,
    pub task: String,
    pub seeds: usize,
    pub episodes: usize,
    pub methods: Vec<MethodSummary>,
}

/// The report of a finished run in `dir` if it was made with this configuration.
fn previous_run(dir: &Path, task: &TaskConfig, options: &RunOptions) -> Option<RunReport> {
    let text = std::fs::read_to_string(dir.join("report.json")).ok()?;
    let r: RunReport = serde_json::from_str(&text).ok()?;
    let same = r.seed == options.seed
        && r.episodes.len() == options.episodes
        && r.configuration["controller"] == serde_json::to_value(&task.controller).ok()?
        && r.configuration["dynamics"] == serde_json::to_value(&task.dynamics).ok()?
        && r.configuration["method"] == serde_json::to_value(options.method).ok()?;
    same.then_some(r)
}

/// The methods a figure compares.
pub fn figure_methods(task: &TaskConfig, figure: u32) -> Vec<Method> {
    match figure {
        7 => {
            let mut m = vec![Method::Ilqr {
                horizon: task.controller.ilqr_horizon,
            }];
            m.extend([0, 2, 4, 6].map(|h| Method::Mb { horizon: h }));
            m
        }
        _ => vec![
            Method::Mb { horizon: 0 },
            Method::Mb {
                horizon: task.controller.mb_horizon,
            },
            Method::Emotion,
        ],
    }
}

fn label(m: &Method) -> String {
    match m {
        Method::Ilqr { horizon } => format!("iLQR (H = {horizon})"),
        Method::Mb { horizon: 0 } => "MF (H = 0, GAC)".into(),
        Method::Mb { horizon } => format!("MB (H = {horizon})"),
        Method::Emotion => "emotion-modulated".into(),
    }
}

pub fn run_figure(
    task: &TaskConfig,
    number: u32,
    seeds: usize,
    episodes: usize,
    threads: usize,
    out: &Path,
) -> Result<ExperimentReport, JobError> {
    std::fs::create_dir_all(out).map_err(io_error(out))?;
    let methods = figure_methods(task, number);
    let jobs: Vec<(usize, Method, u64)> = methods
        .iter()
        .enumerate()
        .flat_map(|(i, &m)| (0..seeds as u64).map(move |s| (i, m, s)))
        .collect();
    let queue = Mutex::new(jobs.into_iter());
    let results: Mutex<Vec<(usize, u64, RunReport)>> = Mutex::new(Vec::new());
    let failure: Mutex<Option<JobError>> = Mutex::new(None);
    std::thread::scope(|scope| {
        for _ in 0..threads.max(1) {
            scope.spawn(|| loop {
                let Some((i, method, seed)) = queue.lock().expect("queue").next() else { break };
                let dir = out.join(format!("{}_h{}", method.name(), method.horizon())).join(format!("seed{seed}"));
                let outcome = crate::cli::plant_for(task.clone()).and_then(|mut plant| {
                    let options = RunOptions {
                        method,
                        episodes,
                        seed,
                        quiet: true,
                        stop_when_solved: false,
                        backend: super::run::Backend::InProcess,
                    };
                    // A finished run with the same configuration is reused (resuming an
                    // interrupted experiment, or sharing runs between figures): runs are
                    // deterministic, so rerunning it would give the same report.
                    match previous_run(&dir, task, &options) {
                        Some(r) => Ok(r),
                        None => run(plant.as_mut(), &options, &dir),
                    }
                });
                match outcome {
                    Ok(r) => {
                        println!(
                            "{:<18} seed {seed}: first solved {:>4}, final return {:>8.1}, decision median {:>8.0} µs",
                            label(&method),
                            r.first_solved_episode.map_or("—".to_string(), |e| (e + 1).to_string()),
                            r.episodes.last().map_or(f64::NAN, |e| e.total_reward),
                            r.episodes.last().map_or(f64::NAN, |e| e.decision_us_median),
                        );
                        results.lock().expect("results").push((i, seed, r));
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
    results.sort_by_key(|(i, s, _)| (*i, *s));
    let mut summaries = Vec::new();
    for (i, method) in methods.iter().enumerate() {
        let runs: Vec<&RunReport> = results
            .iter()
            .filter(|(j, _, _)| *j == i)
            .map(|(_, _, r)| r)
            .collect();
        let mean_std = |v: &[f64]| {
            let n = v.len() as f64;
            let m = v.iter().sum::<f64>() / n;
            (
                m,
                (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / n).sqrt(),
            )
        };
        let (mut return_mean, mut return_std) = (Vec::new(), Vec::new());
        for e in 0..episodes {
            let v: Vec<f64> = runs.iter().map(|r| r.episodes[e].total_reward).collect();
            let (m, s) = mean_std(&v);
            return_mean.push(m);
            return_std.push(s);
        }
        let finals: Vec<f64> = runs
            .iter()
            .map(|r| {
                let tail = &r.episodes[r.episodes.len().saturating_sub(5)..];
                tail.iter().map(|e| e.total_reward).sum::<f64>() / tail.len() as f64
            })
            .collect();
        let (fm, fs) = mean_std(&finals);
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
        summaries.push(MethodSummary {
            method: label(method),
            horizon: method.horizon(),
            first_solved: runs
                .iter()
                .map(|r| r.first_solved_episode.map(|e| e + 1))
                .collect(),
            final_return_mean: fm,
            final_return_std: fs,
            decision_us_median: medians.get(medians.len() / 2).copied().unwrap_or(f64::NAN),
            decision_us_p99: p99,
            return_mean,
            return_std,
        });
    }
    let report = ExperimentReport {
        figure: number,
        task: task.name.clone(),
        seeds,
        episodes,
        methods: summaries,
    };
    let json = serde_json::to_string_pretty(&report).expect("report serialises");
    write_atomic(&out.join(format!("figure{number}.json")), json.as_bytes())?;
    figure(&report)
        .save(&out.join(format!("figure{number}.svg")))
        .map_err(io_error(out))?;
    std::fs::write(out.join(format!("figure{number}.md")), table(&report))
        .map_err(io_error(out))?;
    Ok(report)
}

fn figure(r: &ExperimentReport) -> Figure {
    let colours = [BLACK, BLUE, GREEN, ORANGE, RED];
    let e: Vec<f64> = (1..=r.episodes).map(|k| k as f64).collect();
    let mut p = Panel::new(
        "return per episode (mean ± std over seeds)",
        "episode",
        "return",
    );
    for (m, c) in r.methods.iter().zip(colours) {
        let lo = m
            .return_mean
            .iter()
            .zip(&m.return_std)
            .map(|(a, s)| a - s)
            .collect();
        let hi = m
            .return_mean
            .iter()
            .zip(&m.return_std)
            .map(|(a, s)| a + s)
            .collect();
        p = p.band("", e.clone(), lo, hi, c).line(
            &m.method,
            e.clone(),
            m.return_mean.clone(),
            c,
            false,
        );
    }
    Figure::new(
        &format!("{} — Fig. {}: {} seeds", r.task, r.figure, r.seeds),
        1,
    )
    .panel(p)
}

/// The Markdown table of the summary.
pub fn table(r: &ExperimentReport) -> String {
    let mut s = String::from(
        "| method | first solved episode per seed | final return (last 5 episodes, mean ± std) | decision median | decision p99 (worst episode) |\n|---|---|---|---:|---:|\n",
    );
    for m in &r.methods {
        let solved: Vec<String> = m
            .first_solved
            .iter()
            .map(|e| e.map_or("—".into(), |e| e.to_string()))
            .collect();
        s += &format!(
            "| {} | {} | {:.1} ± {:.1} | {:.2} ms | {:.2} ms |\n",
            m.method,
            solved.join(", "),
            m.final_return_mean,
            m.final_return_std,
            m.decision_us_median * 1e-3,
            m.decision_us_p99 * 1e-3
        );
    }
    s
}

/// `limbic experiment fear-conditioning`: the paper's Fig. 5 with E_ILv = 0 and E_ILv = 10.
pub fn run_fear_conditioning(out: &Path) -> Result<(), JobError> {
    use limbic::emotion::fear_conditioning;
    std::fs::create_dir_all(out).map_err(io_error(out))?;
    let traces = [
        fear_conditioning::run(0.0, 0),
        fear_conditioning::run(10.0, 0),
    ];
    let json = serde_json::to_string(&traces).expect("traces serialise");
    write_atomic(&out.join("fear_conditioning.json"), json.as_bytes())?;
    // Every 10th sample (10 ms) is plenty for the figure; the JSON keeps all of them.
    let every = |v: &[f64]| v.iter().step_by(10).copied().collect::<Vec<f64>>();
    let t: Vec<f64> = (0..traces[0].cem.len())
        .step_by(10)
        .map(|k| k as f64 * traces[0].dt)
        .collect();
    let fig = Figure::new("classical fear conditioning (paper Fig. 5)", 1)
        .panel(Panel::new("conditioned stimulus", "time [s]", "CS").line(
            "",
            t.clone(),
            every(&traces[0].cs),
            BLACK,
            false,
        ))
        .panel(Panel::new("unconditioned stimulus", "time [s]", "US").line(
            "",
            t.clone(),
            every(&traces[0].us),
            BLACK,
            false,
        ))
        .panel(
            Panel::new("output cell", "time [s]", "x_CeM")
                .line("E_ILv = 0", t.clone(), every(&traces[0].cem), BLUE, false)
                .line("E_ILv = 10", t, every(&traces[1].cem), RED, false),
        );
    fig.save(&out.join("fear_conditioning.svg"))
        .map_err(io_error(out))?;
    for tr in &traces {
        let epoch_end = |k: usize| tr.cem[(k + 1) * fear_conditioning::EPOCH_STEPS - 1];
        println!(
            "E_ILv = {:>4}: x_CeM at the end of acquisition {:.3}, extinction {:.3}, retrieval {:.3}, extinction retrieval {:.3}",
            tr.e_ilv,
            epoch_end(0),
            epoch_end(1),
            epoch_end(2),
            epoch_end(3)
        );
    }
    Ok(())
}

/// Fig. 9: one emotion-modulated run, then e and H over the steps of episodes 6, 26 and 46
/// (or, in shorter runs, of three episodes spread over it). Returns the episodes shown.
pub fn run_figure9(
    task: &TaskConfig,
    seed: u64,
    episodes: usize,
    out: &Path,
) -> Result<Vec<usize>, JobError> {
    let mut plant = crate::cli::plant_for(task.clone())?;
    let options = RunOptions {
        method: Method::Emotion,
        episodes,
        seed,
        quiet: false,
        stop_when_solved: false,
        backend: super::run::Backend::InProcess,
    };
    let (_, traces) = super::run::run_with_traces(plant.as_mut(), &options, out)?;
    let wanted: Vec<usize> = if episodes >= 46 {
        vec![5, 25, 45]
    } else {
        vec![episodes / 6, episodes / 2, episodes - 1]
    };
    let mut fig = Figure::new(
        &format!(
            "{} — Fig. 9: emotion and planning horizon (seed {seed})",
            task.name
        ),
        2,
    );
    for &i in &wanted {
        let Some(t) = traces.iter().find(|t| t.episode == i) else {
            continue;
        };
        let steps: Vec<f64> = (0..t.emotion.len()).map(|k| k as f64).collect();
        let scaled = |v: &[f64]| v.iter().map(|x| x / 10.0).collect::<Vec<_>>();
        fig = fig
            .panel(
                Panel::new(&format!("episode {}: emotion", i + 1), "step", "e = x_CeM")
                    .line("e", steps.clone(), t.emotion.clone(), RED, false)
                    .line(
                        "squashed SPE / 10",
                        steps.clone(),
                        scaled(&t.spe),
                        BLUE,
                        true,
                    )
                    .line(
                        "squashed RPE / 10",
                        steps.clone(),
                        scaled(&t.rpe),
                        GREEN,
                        true,
                    ),
            )
            .panel(
                Panel::new(&format!("episode {}: horizon", i + 1), "step", "H").line(
                    "H",
                    steps,
                    t.horizon.iter().map(|&h| h as f64).collect(),
                    BLACK,
                    false,
                ),
            );
    }
    fig.save(&out.join("figure9.svg")).map_err(io_error(out))?;
    Ok(wanted.iter().map(|i| i + 1).collect())
}
