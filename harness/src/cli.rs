//! The `limbic` command line: argument parsing and dispatch to the jobs, nothing else.

use crate::jobs::{fit, JobError};
use crate::plant::{CartPole, Plant};
use crate::tasks;
use clap::{Parser, Subcommand};
use std::path::PathBuf;

#[derive(Debug, Parser)]
#[command(
    name = "limbic",
    version,
    about = "Emotion-modulated model-based / model-free control: experiments and tools"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Collect random-policy episodes and fit the probabilistic ensemble dynamics model.
    Fit {
        /// A built-in task name (cartpole) or the path of a task file.
        #[arg(long, default_value = "cartpole")]
        task: String,
        #[arg(long, default_value_t = 20)]
        episodes: usize,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Override the task file's dynamics.training.epochs.
        #[arg(long)]
        epochs: Option<usize>,
        #[arg(long, default_value = "results/fit")]
        out: PathBuf,
        /// No per-epoch progress lines.
        #[arg(long)]
        quiet: bool,
    },
    /// Time the ensemble's hot paths on one core against a large matrix product.
    Bench {
        #[arg(long, default_value = "cartpole")]
        task: String,
        /// Fewer repetitions.
        #[arg(long)]
        quick: bool,
    },
    /// List the built-in tasks.
    Tasks,
}

/// The plant that simulates a task.
pub fn plant_for(task: limbic::task::TaskConfig) -> Result<Box<dyn Plant>, JobError> {
    let engine = task
        .plant
        .get("engine")
        .and_then(|e| e.as_str())
        .unwrap_or("");
    match engine {
        "rapier2d-f64" => Ok(Box::new(CartPole::new(task)?)),
        other => Err(JobError::Config(limbic::ConfigError::Invalid {
            file: task.source.clone(),
            field: "plant.engine".into(),
            message: format!("no plant for engine {other:?}"),
        })),
    }
}

pub fn run(cli: Cli) -> Result<(), JobError> {
    match cli.command {
        Command::Fit {
            task,
            episodes,
            seed,
            epochs,
            out,
            quiet,
        } => {
            let task = tasks::load(&task)?;
            let mut plant = plant_for(task)?;
            let options = fit::FitOptions {
                episodes,
                seed,
                epochs,
                quiet,
            };
            let r = fit::run(plant.as_mut(), &options, &out)?;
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
            println!("wrote {}/report.json, trajectories.svg, training.svg, rollout_rmse.svg, replay.bin", out.display());
            Ok(())
        }
        Command::Bench { task, quick } => {
            let task = tasks::load(&task)?;
            crate::bench::print_table(&crate::bench::run(&task, quick));
            Ok(())
        }
        Command::Tasks => {
            for name in tasks::embedded_names() {
                let t = tasks::load(name)?;
                println!("{name}: {}", t.description);
            }
            Ok(())
        }
    }
}
