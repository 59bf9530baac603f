//! `limbic fit`: collect random-policy episodes from a plant, train the probabilistic ensemble
//! on them, and measure how well it predicts episodes it has not seen.
//!
//! Writes into the output folder: `report.json` (held-out NLL, 1-step MSE, open-loop RMSE for
//! horizons 1..H, per-epoch training curve), `trajectories.svg` (predicted mean ± 2σ against
//! the true trajectory of a held-out episode), `training.svg`, `rollout_rmse.svg`, and the
//! collected transitions as `replay.bin`.

use super::{io_error, JobError};

mod figures;
mod report;
use crate::episode::{run_episode, Episode, RandomPolicy};
use crate::plant::Plant;
use figures::{rollout_figure, training_figure, trajectory_figure};
use limbic::config::Check;
use limbic::dynamics::{Ensemble, EpochStats, ReplayBuffer};
use limbic::persist::write_atomic;
use limbic::Rng;
pub use report::{
    FitOptions, FitReport, FitSettings, RandomPolicySettings, Timings, TrainingReport,
};
use std::path::Path;
use std::time::Instant;

/// Collect `episodes` random-policy episodes, each reset with a seed drawn from `rng`.
pub fn collect_random_episodes(
    plant: &mut dyn Plant,
    settings: &RandomPolicySettings,
    episodes: usize,
    rng: &mut Rng,
) -> Result<Vec<Episode>, JobError> {
    let a = plant.action_dim();
    (0..episodes)
        .map(|_| {
            let seed = rng.next_u64();
            let mut policy = RandomPolicy::new(settings.correlation, settings.scale, a, rng.fork());
            Ok(run_episode(plant, seed, &mut |_, u| policy.act(u))?)
        })
        .collect()
}

pub fn run(plant: &mut dyn Plant, options: &FitOptions, out: &Path) -> Result<FitReport, JobError> {
    let task = plant.task().clone();
    let settings = FitSettings::from_task(&task)?;
    if options.episodes < 2 {
        return Err(JobError::Usage(
            "--episodes must be at least 2 (one is held out)".into(),
        ));
    }
    std::fs::create_dir_all(out).map_err(io_error(out))?;
    let mut rng = Rng::seed_from_u64(options.seed);
    let (d, a) = (task.state_dim(), task.action_dim());

    let t0 = Instant::now();
    let episodes =
        collect_random_episodes(plant, &settings.random_policy, options.episodes, &mut rng)?;
    let collection = t0.elapsed().as_secs_f64();
    let mut order: Vec<usize> = (0..episodes.len()).collect();
    rng.shuffle(&mut order);
    let n_held = ((episodes.len() as f64 * settings.holdout_fraction).round() as usize)
        .clamp(1, episodes.len() - 1);
    let mut heldout_episodes = order[..n_held].to_vec();
    let mut train_episodes = order[n_held..].to_vec();
    heldout_episodes.sort_unstable();
    train_episodes.sort_unstable();

    let steps = task.episode_steps;
    let mut train = ReplayBuffer::new(d, a, episodes.len() * steps);
    for &i in &train_episodes {
        episodes[i].store(&mut train, i as u32)?;
    }
    let mut all = train.clone();
    for &i in &heldout_episodes {
        episodes[i].store(&mut all, i as u32)?;
    }
    all.save(&out.join("replay.bin"))?;

    let mut cfg = task.dynamics.clone();
    if let Some(e) = options.epochs {
        cfg.training.epochs = e;
    }
    cfg.validate(&Check::new("--epochs").section("dynamics"))?;
    let total_epochs = cfg.training.epochs;
    let mut ensemble = Ensemble::new(cfg.clone(), d, a, &mut rng);
    let t1 = Instant::now();
    let quiet = options.quiet;
    let summary = ensemble.train(&train, &mut rng, &mut |s: &EpochStats| {
        if !quiet {
            println!(
                "epoch {:>4}/{total_epochs}  train NLL {:>9.4}  held-out NLL {:>9.4}  held-out MSE {:.3e}  [{:.1} s]",
                s.epoch,
                s.train_nll,
                s.holdout_nll,
                s.holdout_mse,
                t1.elapsed().as_secs_f64()
            );
        }
    })?;
    let training = t1.elapsed().as_secs_f64();

    let t2 = Instant::now();
    let held: Vec<&Episode> = heldout_episodes.iter().map(|&i| &episodes[i]).collect();
    let one_step = one_step_metrics(&mut ensemble, &held);
    let rollouts = rollout_metrics(&mut ensemble, &held, &settings, &mut rng);
    let evaluation = t2.elapsed().as_secs_f64();

    let report = FitReport {
        task: task.name.clone(),
        seed: options.seed,
        episodes: episodes.len(),
        n_train_transitions: train.len(),
        n_heldout_transitions: held.iter().map(|e| e.steps()).sum(),
        train_episodes,
        heldout_episodes,
        heldout_nll: one_step.nll,
        heldout_mse_1step: one_step.mse,
        heldout_mse_1step_per_dim: one_step.mse_per_dim,
        zero_change_mse_1step: one_step.zero_change_mse,
        heldout_mse_1step_free: one_step.free_mse,
        heldout_mse_1step_free_per_dim: one_step.free_mse_per_dim,
        heldout_limit_fraction: one_step.limit_fraction,
        rollout_rmse: rollouts.all.rmse,
        rollout_rmse_per_dim: rollouts.all.rmse_per_dim,
        n_rollouts: rollouts.all.count,
        rollout_rmse_free: rollouts.free.rmse,
        n_rollouts_free: rollouts.free.count,
        mean_random_policy_return: episodes.iter().map(Episode::total_reward).sum::<f64>()
            / episodes.len() as f64,
        training: TrainingReport {
            members: cfg.members,
            particles: cfg.particles,
            hidden: cfg.hidden.clone(),
            epochs: summary.epochs,
            best_epoch: summary.best_epoch,
        },
        seconds: Timings {
            collection,
            training,
            evaluation,
        },
    };
    let json = serde_json::to_string_pretty(&report).expect("report serialises");
    write_atomic(&out.join("report.json"), json.as_bytes())?;
    let names: Vec<String> = task.observation.iter().map(|v| v.name.clone()).collect();
    let axes: Vec<String> = task
        .observation
        .iter()
        .map(|v| match &v.unit {
            Some(unit) => format!("{} [{unit}]", v.name),
            None => format!("{} (no unit)", v.name),
        })
        .collect();
    trajectory_figure(
        &mut ensemble,
        held[0],
        heldout_episodes_first(&report),
        (&names, &axes),
        task.control_dt,
        &settings,
        &mut rng,
    )
    .save(&out.join("trajectories.svg"))
    .map_err(io_error(out))?;
    training_figure(&report)
        .save(&out.join("training.svg"))
        .map_err(io_error(out))?;
    rollout_figure(&report, &names)
        .save(&out.join("rollout_rmse.svg"))
        .map_err(io_error(out))?;
    Ok(report)
}

fn heldout_episodes_first(r: &FitReport) -> usize {
    r.heldout_episodes[0]
}

struct OneStep {
    nll: f64,
    mse: f64,
    mse_per_dim: Vec<f64>,
    zero_change_mse: f64,
    free_mse: f64,
    free_mse_per_dim: Vec<f64>,
    limit_fraction: f64,
}

fn one_step_metrics(ens: &mut Ensemble, held: &[&Episode]) -> OneStep {
    let d = ens.state_dim();
    let (mut mean, mut var) = (vec![0.0; d], vec![0.0; d]);
    let (mut nll, mut zero, mut n, mut n_free) = (0.0, 0.0, 0usize, 0usize);
    let mut se = vec![0.0; d];
    let mut se_free = vec![0.0; d];
    let log_2pi = (2.0 * std::f64::consts::PI).ln();
    for ep in held {
        for t in 0..ep.steps() {
            let (x, u, y) = (&ep.observations[t], &ep.actions[t], &ep.observations[t + 1]);
            ens.predict(x, u, &mut mean, &mut var);
            for k in 0..d {
                let v = var[k].max(1e-300);
                let e = y[k] - mean[k];
                nll += 0.5 * (log_2pi + v.ln() + e * e / v);
                se[k] += e * e;
                if !ep.touched_limit[t] {
                    se_free[k] += e * e;
                }
                zero += (y[k] - x[k]).powi(2);
            }
            n += 1;
            n_free += usize::from(!ep.touched_limit[t]);
        }
    }
    let mse_per_dim: Vec<f64> = se.iter().map(|s| s / n as f64).collect();
    let free_mse_per_dim: Vec<f64> = se_free.iter().map(|s| s / n_free.max(1) as f64).collect();
    OneStep {
        nll: nll / n as f64,
        mse: mse_per_dim.iter().sum::<f64>() / d as f64,
        mse_per_dim,
        zero_change_mse: zero / (n * d) as f64,
        free_mse: free_mse_per_dim.iter().sum::<f64>() / d as f64,
        free_mse_per_dim,
        limit_fraction: 1.0 - n_free as f64 / n as f64,
    }
}

/// Squared errors of open-loop predictions, summed per horizon and dimension.
struct RolloutErrors {
    se: Vec<Vec<f64>>,
    count: usize,
}

struct RolloutStats {
    rmse: Vec<f64>,
    rmse_per_dim: Vec<Vec<f64>>,
    count: usize,
}

impl RolloutErrors {
    fn new(h: usize, d: usize) -> Self {
        RolloutErrors {
            se: vec![vec![0.0; d]; h],
            count: 0,
        }
    }

    fn stats(&self) -> RolloutStats {
        let n = self.count.max(1) as f64;
        let d = self.se.first().map_or(1, Vec::len) as f64;
        RolloutStats {
            rmse: self
                .se
                .iter()
                .map(|row| (row.iter().sum::<f64>() / (n * d)).sqrt())
                .collect(),
            rmse_per_dim: self
                .se
                .iter()
                .map(|row| row.iter().map(|s| (s / n).sqrt()).collect())
                .collect(),
            count: self.count,
        }
    }
}

struct Rollouts {
    all: RolloutStats,
    free: RolloutStats,
}

fn rollout_metrics(
    ens: &mut Ensemble,
    held: &[&Episode],
    s: &FitSettings,
    rng: &mut Rng,
) -> Rollouts {
    let (d, a) = (ens.state_dim(), ens.action_dim());
    let h = s.rollout_horizon;
    let mut all = RolloutErrors::new(h, d);
    let mut free = RolloutErrors::new(h, d);
    let (mut means, mut vars) = (vec![0.0; h * d], vec![0.0; h * d]);
    let mut actions = vec![0.0; h * a];
    for ep in held {
        for start in (0..ep.steps().saturating_sub(h - 1)).step_by(s.rollout_stride) {
            for k in 0..h {
                actions[k * a..(k + 1) * a].copy_from_slice(&ep.actions[start + k]);
            }
            ens.rollout(
                &ep.observations[start],
                &actions,
                rng,
                &mut means,
                &mut vars,
            );
            let touched = ep.touched_limit[start..start + h].iter().any(|&c| c);
            for errors in [Some(&mut all), (!touched).then_some(&mut free)]
                .into_iter()
                .flatten()
            {
                for k in 0..h {
                    let truth = &ep.observations[start + k + 1];
                    for j in 0..d {
                        errors.se[k][j] += (means[k * d + j] - truth[j]).powi(2);
                    }
                }
                errors.count += 1;
            }
        }
    }
    Rollouts {
        all: all.stats(),
        free: free.stats(),
    }
}

/// The command line's summary of a fit (`limbic fit`).
pub fn print_summary(r: &FitReport, out: &Path) {
    println!(
        "fit {}: {} train / {} held-out transitions; held-out NLL {:.3} nats, 1-step MSE {:.3e} (x′ = x: {:.3e}; \
         away from limits, {:.0}% of steps: {:.3e}), open-loop RMSE h=1 {:.3e}, h=10 {:.3e}, h={} {:.3e}",
        r.task,
        r.n_train_transitions,
        r.n_heldout_transitions,
        r.heldout_nll,
        r.heldout_mse_1step,
        r.zero_change_mse_1step,
        100.0 * (1.0 - r.heldout_limit_fraction),
        r.heldout_mse_1step_free,
        r.rollout_rmse[0],
        r.rollout_rmse[9.min(r.rollout_rmse.len() - 1)],
        r.rollout_rmse.len(),
        r.rollout_rmse[r.rollout_rmse.len() - 1],
    );
    println!(
        "wrote {}/report.json, trajectories.svg, training.svg, rollout_rmse.svg, replay.bin",
        out.display()
    );
}
