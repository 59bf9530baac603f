//! The `limbic` command line: argument parsing and dispatch to the jobs, nothing else.

use crate::jobs::{fit, JobError};
use crate::tasks;
use clap::{Parser, Subcommand};
use limbic::agent::Method;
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
pub enum FmuCommand {
    /// Write DIR/limbic_<task>.fmu (the controller) and DIR/limbic_<task>_plant.fmu (the
    /// rapier plant, from liblimbic_plant_fmu.so beside the controller library).
    Build {
        #[arg(long, default_value = "cartpole")]
        task: String,
        /// Override a task-file field by its dotted path, e.g. `--set emotion.k=40` or
        /// `--set controller.ilqr.max_iterations=3` (the value is JSON; a bare word is a
        /// string). Repeatable.
        #[arg(long = "set", value_name = "PATH=VALUE")]
        set: Vec<String>,
        #[arg(long, default_value = "results/fmu")]
        out: PathBuf,
        /// The controller library (default: liblimbic_fmu.so next to this executable).
        #[arg(long)]
        library: Option<PathBuf>,
        /// A serialised FMU state for resources/initial_state.bin: instances start from it.
        #[arg(long)]
        state: Option<PathBuf>,
        /// Networks in limbic's weight format (e.g. exported from PyTorch by
        /// examples/export_torch_weights.py) for resources/weights.json: every new controller
        /// of the FMU starts from them.
        #[arg(long)]
        weights: Option<PathBuf>,
        /// The FMI standard of the archive: 2 (FMI 2.0, the default) or 3 (FMI 3.0). One
        /// library serves both; the model description and the binary's folder differ.
        #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u8).range(2..=3))]
        fmi: u8,
    },
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Collect random-policy episodes and fit the probabilistic ensemble dynamics model.
    Fit {
        /// A built-in task name (cartpole) or the path of a task file.
        #[arg(long, default_value = "cartpole")]
        task: String,
        /// Override a task-file field by its dotted path, e.g. `--set emotion.k=40` or
        /// `--set controller.ilqr.max_iterations=3` (the value is JSON; a bare word is a
        /// string). Repeatable.
        #[arg(long = "set", value_name = "PATH=VALUE")]
        set: Vec<String>,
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
    /// Learn to control the plant: ilqr (the baseline), mb (H-step model-based control) or mf
    /// (mb with H = 0, the model-free GAC policy).
    Run {
        #[arg(long, default_value = "cartpole")]
        task: String,
        /// Override a task-file field by its dotted path, e.g. `--set emotion.k=40` or
        /// `--set controller.ilqr.max_iterations=3` (the value is JSON; a bare word is a
        /// string). Repeatable.
        #[arg(long = "set", value_name = "PATH=VALUE")]
        set: Vec<String>,
        /// Default: the task file's `controller.method` (emotion for the cart-pole).
        #[arg(long, value_enum)]
        method: Option<MethodArg>,
        /// Planning horizon (default: `controller.mb_horizon` for mb, 25 for ilqr; 0 for mf).
        #[arg(long)]
        horizon: Option<usize>,
        #[arg(long, default_value_t = 50)]
        episodes: usize,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        #[arg(long, default_value = "results/run")]
        out: PathBuf,
        #[arg(long)]
        quiet: bool,
        /// Call the controller in this process instead of through its FMU (which `limbic run`
        /// packages into OUT/fmu/ and drives through the FMI 2.0 functions by default).
        #[arg(long)]
        in_process: bool,
        /// A task without episodes: reset the plant once, run `--episodes` windows of
        /// `episode_steps` steps without ever ending an episode, and learn every
        /// `controller.learn_every_steps` transitions (one window's worth unless set).
        #[arg(long)]
        continuing: bool,
        /// Who trains the networks: `native`, or `torch` (libtorch, in this process; needs a
        /// build with `--features limbic-harness/torch`; writes OUT/weights.json, which
        /// `limbic fmu build --weights` packages).
        #[arg(long, default_value = "native")]
        backend: String,
        /// libtorch's device for `--backend torch`: cpu, cuda or cuda:N.
        #[arg(long, default_value = "cpu")]
        device: String,
        /// Change the plant during the run, as the change experiment does:
        /// `{"episode": 26, "plant": {"pole_length": 0.9}}` (JSON).
        #[arg(long, value_name = "JSON")]
        plant_change: Option<String>,
    },
    /// Package FMUs: `limbic fmu build --task cartpole --out DIR`.
    Fmu {
        #[command(subcommand)]
        command: FmuCommand,
    },
    /// Rerun one of the paper's experiments: `fear-conditioning` (Fig. 5), or `--figure N` as
    /// the task file defines it (cart-pole: 7 ilqr and mb with H = 0, 2, 4, 6; 8 mf, mb,
    /// emotion; 9 emotion traces. jaco: 11 ilqr and mb with H = 2, 4, 6; 12 mf, mb H = 4,
    /// emotion; 13 emotion traces; 14 end-effector trajectories).
    Experiment {
        /// `fear-conditioning`, or leave out and give --figure.
        name: Option<String>,
        #[arg(long, default_value = "cartpole")]
        task: String,
        /// Override a task-file field by its dotted path, e.g. `--set emotion.k=40` or
        /// `--set controller.ilqr.max_iterations=3` (the value is JSON; a bare word is a
        /// string). Repeatable.
        #[arg(long = "set", value_name = "PATH=VALUE")]
        set: Vec<String>,
        /// A figure the task file defines: a number, or `change` (the plant changes mid-run).
        #[arg(long)]
        figure: Option<String>,
        #[arg(long, default_value_t = 5)]
        seeds: usize,
        #[arg(long, default_value_t = 50)]
        episodes: usize,
        /// Runs in parallel (each run is single-threaded and deterministic).
        #[arg(long, default_value_t = 2)]
        threads: usize,
        #[arg(long, default_value = "results/experiment")]
        out: PathBuf,
        /// Print the runs the figure needs (method, horizon, seed, episodes, folder, whether
        /// a matching report is already there, and the `limbic` arguments that make it) instead
        /// of running them; `--json` for the machine-readable list (the Ray front's plan).
        #[arg(long)]
        plan: bool,
        #[arg(long, requires = "plan")]
        json: bool,
        /// Of a variants figure, only this variant (repeatable); its table and figure then cover
        /// the variants named. The runs' folders are the whole figure's, so a later full run
        /// with the same --out reuses them.
        #[arg(long = "variant", value_name = "NAME")]
        variants: Vec<String>,
        /// Recompute figures' tables from their data files alone (`<stem>.data.json`, written
        /// beside every returns, change and variants table; the ones in docs/figures/) and
        /// print them. Runs nothing.
        #[arg(long, value_name = "FILE", num_args = 1.., conflicts_with_all = ["figure", "plan", "name"])]
        summarise: Vec<PathBuf>,
        /// With --summarise: fail unless this document (e.g. docs/results.md) holds every
        /// recomputed table verbatim.
        #[arg(long, value_name = "DOC", requires = "summarise")]
        check: Option<PathBuf>,
    },
    /// Time the ensemble's hot paths on one core against a large matrix product.
    Bench {
        #[arg(long, default_value = "cartpole")]
        task: String,
        /// Override a task-file field by its dotted path, e.g. `--set emotion.k=40` or
        /// `--set controller.ilqr.max_iterations=3` (the value is JSON; a bare word is a
        /// string). Repeatable.
        #[arg(long = "set", value_name = "PATH=VALUE")]
        set: Vec<String>,
        /// Fewer repetitions.
        #[arg(long)]
        quick: bool,
        /// Also time decisions for these horizons (after learning from a few episodes).
        #[arg(long, value_delimiter = ',', default_value = "0,1,2,4,6,25")]
        horizons: Vec<usize>,
        /// Episodes the agent learns from before the decision timing (0 skips it).
        #[arg(long, default_value_t = 3)]
        learn_episodes: usize,
        /// Time one episode-end learning of these tasks (empty: none).
        #[arg(long, value_delimiter = ',', default_value = "cartpole,jaco")]
        learning_tasks: Vec<String>,
        /// Episodes of random actions whose buffer the learning rows train on.
        #[arg(long, default_value_t = 20)]
        learning_episodes: usize,
    },
    /// Drive the controller FMU through its FMI functions for many steps against the plant and
    /// print resident memory, the FMU state's size and decision times (nothing may creep up).
    Soak {
        #[arg(long, default_value = "cartpole")]
        task: String,
        #[arg(long = "set", value_name = "PATH=VALUE")]
        set: Vec<String>,
        #[arg(long, default_value_t = 1_000_000)]
        steps: usize,
        /// An episode ends (and, with learning on, the FMU learns) every this many steps.
        #[arg(long, default_value_t = 200)]
        episode_steps: usize,
        /// Greedy decisions only: nothing learned changes.
        #[arg(long)]
        no_learning: bool,
        /// Default: the task file's `controller.method`.
        #[arg(long, value_enum)]
        method: Option<MethodArg>,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// One line (memory, state size, speed) every this many steps.
        #[arg(long, default_value_t = 100_000)]
        report_every: usize,
        /// Where the FMU is unpacked and report.json is written.
        #[arg(long, default_value = "results/soak")]
        out: PathBuf,
    },
    /// List the built-in tasks.
    Tasks,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum MethodArg {
    Ilqr,
    Mb,
    Mf,
    Emotion,
}

/// The controller a method name and optional horizon select for `task`.
pub fn method_for(
    task: &limbic::task::TaskConfig,
    method: Option<MethodArg>,
    horizon: Option<usize>,
) -> Result<Method, JobError> {
    let default_mb = task.controller.mb_horizon;
    let Some(method) = method else {
        return match horizon {
            None => Ok(task.controller.method),
            Some(_) => Err(JobError::Usage("--horizon needs --method".into())),
        };
    };
    Ok(match method {
        MethodArg::Ilqr => Method::Ilqr {
            horizon: horizon.unwrap_or(task.controller.ilqr_horizon),
        },
        MethodArg::Mb => Method::Mb {
            horizon: horizon.unwrap_or(default_mb),
        },
        MethodArg::Emotion => match horizon {
            None => Method::Emotion,
            Some(_) => {
                return Err(JobError::Usage(
                    "--method emotion sets its own horizon (controller.emotion.h_max)".into(),
                ))
            }
        },
        MethodArg::Mf => match horizon {
            None | Some(0) => Method::Mb { horizon: 0 },
            Some(h) => {
                return Err(JobError::Usage(format!(
                    "--method mf is H = 0; got --horizon {h}"
                )))
            }
        },
    })
}

/// The plant that simulates a task (kept here for the callers that found it here).
pub use crate::plant::plant_for;

pub fn run(cli: Cli) -> Result<(), JobError> {
    match cli.command {
        Command::Fit {
            task,
            set,
            episodes,
            seed,
            epochs,
            out,
            quiet,
        } => {
            let task = tasks::load_with(&task, &set)?;
            let mut plant = plant_for(task)?;
            let options = fit::FitOptions {
                episodes,
                seed,
                epochs,
                quiet,
            };
            let r = fit::run(plant.as_mut(), &options, &out)?;
            fit::print_summary(&r, &out);
            Ok(())
        }
        Command::Run {
            task,
            set,
            method,
            horizon,
            episodes,
            seed,
            out,
            quiet,
            in_process,
            continuing,
            backend,
            device,
            plant_change,
        } => {
            let task = tasks::load_with(&task, &set)?;
            let method = method_for(&task, method, horizon)?;
            crate::jobs::launch::run_command(
                task,
                &crate::jobs::launch::RunArgs {
                    method,
                    episodes,
                    seed,
                    out,
                    quiet,
                    in_process,
                    continuing,
                    backend,
                    device,
                    plant_change,
                },
            )
        }
        Command::Fmu {
            command:
                FmuCommand::Build {
                    task,
                    set,
                    out,
                    library,
                    state,
                    weights,
                    fmi,
                },
        } => {
            let task = tasks::load_with(&task, &set)?;
            crate::jobs::package::build(
                &task,
                &crate::jobs::package::PackageOptions {
                    out,
                    library,
                    state,
                    weights,
                    fmi,
                },
            )
        }
        Command::Experiment {
            name,
            task,
            set,
            figure,
            seeds,
            episodes,
            threads,
            out,
            plan,
            json,
            variants,
            summarise,
            check,
        } => {
            if !summarise.is_empty() {
                return crate::jobs::experiment::command::summarise(&summarise, check.as_deref());
            }
            let loaded = tasks::load_with(&task, &set)?;
            crate::jobs::experiment::command::run(
                &loaded,
                &crate::jobs::experiment::command::ExperimentArgs {
                    task,
                    set,
                    name,
                    figure,
                    seeds,
                    episodes,
                    threads,
                    out,
                    plan,
                    json,
                    variants,
                },
            )
        }
        Command::Bench {
            task,
            set,
            quick,
            horizons,
            learn_episodes,
            learning_tasks,
            learning_episodes,
        } => {
            let task = tasks::load_with(&task, &set)?;
            crate::bench::command(
                &task,
                &crate::bench::BenchArgs {
                    quick,
                    horizons,
                    learn_episodes,
                    learning_tasks,
                    learning_episodes,
                },
            )
        }
        Command::Soak {
            task,
            set,
            steps,
            episode_steps,
            no_learning,
            method,
            seed,
            report_every,
            out,
        } => {
            let task = tasks::load_with(&task, &set)?;
            let method = method_for(&task, method, None)?;
            let setup = crate::jobs::soak::SoakSetup {
                steps,
                episode_steps,
                learning: !no_learning,
                method,
                seed,
                report_every,
            };
            crate::jobs::soak::command(&task, &setup, &out)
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
