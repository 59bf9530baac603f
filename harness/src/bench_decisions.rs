//! Decision latency: an agent learns from a few episodes of the plant, then decides at the
//! states of one more episode with each horizon, on the f32 and the f64 planning paths, and
//! with H = 6 under wall-clock and iteration budgets. Targets of the latency issue are printed
//! beside the rows they concern, met or missed by how much.

use crate::jobs::JobError;
use crate::plant::Plant;
use limbic::agent::{Agent, DecisionBudget, Method, Precision};

/// One row of the decision-latency table.
pub struct DecisionRow {
    pub label: String,
    pub horizon: usize,
    pub median_us: f64,
    pub p99_us: f64,
    pub mean_iterations: f64,
    pub mean_trials: f64,
    /// Mean µs per decision in: model Jacobians, backward pass, QP, forward passes, terminal
    /// value / guide policy.
    pub breakdown_us: [f64; 5],
    /// Share of decisions that stopped early for the budget.
    pub stopped: f64,
}

/// The latency goals (task, H, µs) of "Decisions in a millisecond", one core.
const TARGETS: [(&str, usize, f64); 4] = [
    ("cartpole", 0, 25.0),
    ("cartpole", 6, 1000.0),
    ("cartpole", 25, 4000.0),
    ("jaco", 4, 4000.0),
];

pub struct DecisionTable {
    pub task: String,
    pub rows: Vec<DecisionRow>,
}

/// Learn from `episodes` episodes, then time decisions over one more episode's states.
pub fn decisions(
    plant: &mut dyn Plant,
    horizons: &[usize],
    episodes: usize,
) -> Result<DecisionTable, JobError> {
    let task = plant.task().clone();
    let d = task.state_dim();
    let mut agent = Agent::new(&task, Method::Mb { horizon: 6 }, 0)?;
    let mut obs = vec![0.0; d];
    let mut next = vec![0.0; d];
    let mut states = Vec::new();
    for ep in 0..=episodes {
        plant.reset(1000 + ep as u64);
        plant.observe(&mut obs);
        agent.start_episode();
        for _ in 0..task.episode_steps {
            let u = agent.act(&obs, true)?.action;
            plant.step(&u)?;
            plant.observe(&mut next);
            if ep == episodes {
                states.push(obs.clone());
            } else {
                agent.record(&obs, &u, &next, ep as u32)?;
            }
            obs.copy_from_slice(&next);
        }
        if ep < episodes {
            agent.end_episode()?;
        }
    }
    let mut rows = Vec::new();
    for (precision, name) in [(Precision::F32, "f32"), (Precision::F64, "f64")] {
        agent.set_planning_precision(precision);
        for &h in horizons {
            let label = if h == 0 { "mf (GAC)" } else { "mb" };
            rows.push(time(&mut agent, &states, h, format!("{label} {name}"))?);
        }
    }
    agent.set_planning_precision(Precision::F32);
    let budget_h = if horizons.contains(&6) {
        6
    } else {
        *horizons.iter().max().unwrap_or(&0)
    };
    if budget_h > 0 {
        for budget_us in [200.0, 500.0, 1000.0] {
            agent.set_decision_budget(DecisionBudget {
                seconds: Some(budget_us * 1e-6),
                max_iterations: None,
            });
            // Warm the phase-cost estimates the deadline checks use, then measure.
            time(&mut agent, &states, budget_h, String::new())?;
            rows.push(time(
                &mut agent,
                &states,
                budget_h,
                format!("mb f32, budget {budget_us:.0} µs"),
            )?);
        }
        for iterations in [0, 1] {
            agent.set_decision_budget(DecisionBudget {
                seconds: None,
                max_iterations: Some(iterations),
            });
            rows.push(time(
                &mut agent,
                &states,
                budget_h,
                format!("mb f32, ≤ {iterations} iterations"),
            )?);
        }
        agent.set_decision_budget(DecisionBudget::default());
    }
    Ok(DecisionTable {
        task: task.name.clone(),
        rows,
    })
}

fn time(
    agent: &mut Agent,
    states: &[Vec<f64>],
    h: usize,
    label: String,
) -> Result<DecisionRow, JobError> {
    agent.start_episode();
    let (mut times, mut iters, mut parts, mut stopped) = (Vec::new(), 0.0, [0.0; 5], 0.0);
    let mut trials = 0.0;
    for x in states {
        let dcs = agent.decide_with_horizon(x, h)?;
        times.push(dcs.seconds * 1e6);
        iters += dcs.iterations as f64;
        trials += dcs.trials as f64;
        stopped += f64::from(u8::from(dcs.budget_stopped));
        let t = dcs.timings;
        for (p, v) in parts.iter_mut().zip([
            t.jacobians,
            t.backward,
            t.qp,
            t.forward - t.terminal_forward,
            dcs.guide_seconds,
        ]) {
            *p += v * 1e6;
        }
    }
    times.sort_by(f64::total_cmp);
    let n = states.len() as f64;
    Ok(DecisionRow {
        label,
        horizon: h,
        median_us: times[times.len() / 2],
        p99_us: times[((times.len() - 1) as f64 * 0.99).round() as usize],
        mean_iterations: iters / n,
        mean_trials: trials / n,
        breakdown_us: parts.map(|p| p / n),
        stopped: stopped / n,
    })
}

/// The latency goal for this row, and whether the median met it.
fn target_note(task: &str, r: &DecisionRow) -> String {
    if r.label.contains("budget") {
        let b: f64 = r
            .label
            .split_whitespace()
            .find_map(|w| w.parse().ok())
            .unwrap_or(f64::NAN);
        // The goal: with a 1 ms budget, the p99 of H = 6 decisions within 1.1 ms.
        if b != 1000.0 || r.horizon != 6 {
            return format!("p99 = {:.2} × budget", r.p99_us / b);
        }
        let limit = 1.1 * b;
        return if r.p99_us <= limit {
            format!("p99 ≤ {limit:.0}: met")
        } else {
            format!(
                "p99 ≤ {limit:.0}: missed by {:.0}%",
                100.0 * (r.p99_us / limit - 1.0)
            )
        };
    }
    if !r.label.contains("f32") {
        return String::new();
    }
    match TARGETS
        .iter()
        .find(|(t, h, _)| *t == task && *h == r.horizon)
    {
        Some(&(_, _, goal)) if r.median_us <= goal => format!("≤ {goal:.0}: met"),
        Some(&(_, _, goal)) => format!(
            "≤ {goal:.0}: missed by {:.0}%",
            100.0 * (r.median_us / goal - 1.0)
        ),
        None => String::new(),
    }
}

/// Least-squares median ≈ a + b·H over the f32 planned rows, and its R².
fn linear_fit(rows: &[DecisionRow]) -> Option<(f64, f64, f64)> {
    let pts: Vec<(f64, f64)> = rows
        .iter()
        .filter(|r| r.label == "mb f32")
        .map(|r| (r.horizon as f64, r.median_us))
        .collect();
    if pts.len() < 2 {
        return None;
    }
    let n = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let b = sxy / sxx;
    let a = my - b * mx;
    let ss_res: f64 = pts.iter().map(|p| (p.1 - a - b * p.0).powi(2)).sum();
    let ss_tot: f64 = pts.iter().map(|p| (p.1 - my).powi(2)).sum();
    Some((a, b, 1.0 - ss_res / ss_tot))
}

pub fn print(table: &DecisionTable) {
    println!(
        "{:<26} {:>3} {:>10} {:>10} {:>6} {:>6} {:>7} | {:>9} {:>8} {:>6} {:>8} {:>8} | target (µs, median)",
        "decision", "H", "median µs", "p99 µs", "iters", "trials", "stopped", "jacobians", "backward", "QP",
        "forward", "terminal"
    );
    for r in &table.rows {
        let b = r.breakdown_us;
        println!(
            "{:<26} {:>3} {:>10.0} {:>10.0} {:>6.2} {:>6.2} {:>6.0}% | {:>9.0} {:>8.0} {:>6.0} {:>8.0} {:>8.0} | {}",
            r.label,
            r.horizon,
            r.median_us,
            r.p99_us,
            r.mean_iterations,
            r.mean_trials,
            100.0 * r.stopped,
            b[0],
            b[1],
            b[2],
            b[3],
            b[4],
            target_note(&table.task, r)
        );
    }
    if let Some((a, b, r2)) = linear_fit(&table.rows) {
        println!(
            "f32 medians ≈ {a:.0} µs + {b:.0} µs · H (R² = {r2:.3} over the planned horizons)"
        );
    }
}
