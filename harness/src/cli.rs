//! The `limbic` command line: argument parsing and dispatch to the jobs, nothing else.

use crate::jobs::{fit, run as run_job, JobError};
use crate::plant::{CartPole, Plant};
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

/// The plant that simulates a task.
pub fn plant_for(task: limbic::task::TaskConfig) -> Result<Box<dyn Plant>, JobError> {
    let engine = task
        .plant
        .get("engine")
        .and_then(|e| e.as_str())
        .unwrap_or("");
    match engine {
        "rapier2d-f64" => Ok(Box::new(CartPole::new(task)?)),
        "bullet-float64" => Ok(Box::new(crate::plant::JacoArm::new(task)?)),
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
            let mut task = tasks::load_with(&task, &set)?;
            if continuing && task.controller.learn_every_steps.is_none() {
                task.controller.learn_every_steps = Some(task.episode_steps);
                println!(
                    "continuing: learning every {} transitions (controller.learn_every_steps)",
                    task.episode_steps
                );
            }
            let method = method_for(&task, method, horizon)?;
            let plant_change: Option<run_job::PlantChange> = match plant_change {
                None => None,
                Some(text) => Some(
                    serde_json::from_str(&text)
                        .map_err(|e| JobError::Usage(format!("--plant-change {text}: {e}")))?,
                ),
            };
            let backend = if backend == "torch" {
                println!(
                    "controller: in this process, its networks trained by libtorch on {device}"
                );
                run_job::Backend::Torch { device }
            } else if backend != "native" {
                return Err(JobError::Usage(format!(
                    "--backend {backend}: choose native or torch"
                )));
            } else if in_process {
                run_job::Backend::InProcess
            } else {
                let dir = crate::master::cosim::prepare_controller_fmu(&task, &out.join("fmu"))?;
                println!("controller: {} (FMU)", dir.display());
                run_job::Backend::Fmu(dir)
            };
            let mut plant = plant_for(task)?;
            let options = run_job::RunOptions {
                method,
                episodes,
                seed,
                quiet,
                stop_when_solved: false,
                plant_change,
                backend,
            };
            let r = if continuing {
                run_job::run_continuing(plant.as_mut(), &options, &out)?
            } else {
                run_job::run(plant.as_mut(), &options, &out)?
            };
            if let Some(f) = &r.fmu {
                let mib = |b: u64| b as f64 / (1u64 << 20) as f64;
                println!(
                    "controller FMU: serialised state {:.1} MiB ({}); process resident memory \
                     {:.1} MiB before instantiation, {:.1} MiB after the run (peak {:.1} MiB)",
                    mib(f.state_bytes as u64),
                    out.join("controller_state.bin").display(),
                    mib(f.resident_bytes_before),
                    mib(f.resident_bytes_after),
                    mib(f.resident_bytes_peak)
                );
            }
            let last = r.episodes.last();
            println!(
                "run {} {} ({} = {}): first solved episode {}, final return {:.1}; wrote {}/report.json, learning_curve.svg",
                r.task,
                r.method,
                if r.method == "emotion" { "H_max" } else { "H" },
                r.horizon,
                r.first_solved_episode.map_or("none".to_string(), |e| (e + 1).to_string()),
                last.map_or(f64::NAN, |e| e.total_reward),
                out.display()
            );
            Ok(())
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
            let version = if fmi == 3 {
                limbic_fmi::Version::Fmi3
            } else {
                limbic_fmi::Version::Fmi2
            };
            let task = tasks::load_with(&task, &set)?;
            let given_library = library.is_some();
            let library = match library {
                Some(l) => l,
                None => crate::fmu_build::locate_library(crate::fmu_build::CONTROLLER_LIBRARY)
                    .map_err(|e| JobError::Fmu(e.to_string()))?,
            };
            let state = match state {
                Some(p) => Some(std::fs::read(&p).map_err(crate::jobs::io_error(&p))?),
                None => None,
            };
            let weights = match weights {
                Some(p) => {
                    let text = std::fs::read_to_string(&p).map_err(crate::jobs::io_error(&p))?;
                    Some(limbic::nn::interchange::WeightFile::from_json(
                        &text,
                        &p.display().to_string(),
                    )?)
                }
                None => None,
            };
            let fmu_err = |e: crate::fmu_build::BuildError| JobError::Fmu(e.to_string());
            let path = crate::fmu_build::build_controller_fmu_for(
                version,
                &task,
                &library,
                &out,
                state.as_deref(),
                weights.as_ref(),
            )
            .map_err(fmu_err)?;
            println!("wrote {}", path.display());
            println!(
                "  {}",
                crate::portability::portability_note(&library).map_err(fmu_err)?
            );
            // The plant FMU wraps the rapier cart-pole; the Bullet arm runs in the harness.
            if task.plant.get("engine").and_then(|e| e.as_str()) == Some("rapier2d-f64") {
                let plant_library = if given_library {
                    library.with_file_name(crate::fmu_build::PLANT_LIBRARY)
                } else {
                    crate::fmu_build::locate_library(crate::fmu_build::PLANT_LIBRARY)
                        .map_err(|e| JobError::Fmu(e.to_string()))?
                };
                let path =
                    crate::fmu_build::build_plant_fmu_for(version, &task, &plant_library, &out)
                        .map_err(fmu_err)?;
                println!("wrote {}", path.display());
                println!(
                    "  {}",
                    crate::portability::portability_note(&plant_library).map_err(fmu_err)?
                );
            } else {
                println!(
                    "no plant FMU for {}: its plant runs in the harness (`limbic run --task {}`)",
                    task.name, task.name
                );
            }
            Ok(())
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
        } => {
            let task_arg = task.clone();
            let task = tasks::load_with(&task, &set)?;
            let number = match (name.as_deref(), figure.as_deref()) {
                (Some("fear-conditioning"), None) | (None, Some("5")) => {
                    crate::jobs::experiment::run_fear_conditioning(&out)?;
                    println!(
                        "wrote {}/fear_conditioning.svg and fear_conditioning.json",
                        out.display()
                    );
                    return Ok(());
                }
                (None, Some(n)) => n.to_string(),
                _ => {
                    let known = crate::jobs::experiment::figure_keys(&task);
                    return Err(JobError::Usage(format!(
                        "choose `limbic experiment fear-conditioning` or `limbic experiment --task {} --figure N` with N one of {known:?}",
                        task.name
                    )));
                }
            };
            if seeds == 0 || episodes == 0 {
                return Err(JobError::Usage(
                    "--seeds and --episodes must be positive".into(),
                ));
            }
            if plan {
                let runs = crate::jobs::experiment::plan(&task, &number, seeds, episodes, &out)?;
                let runs: Vec<_> = runs
                    .into_iter()
                    .map(|r| r.with_command(&task_arg, &set))
                    .collect();
                if json {
                    println!(
                        "{}",
                        serde_json::to_string_pretty(&runs).expect("plan serialises")
                    );
                } else {
                    for r in &runs {
                        println!(
                            "{:<8} H {:>2} seed {} {:>3} episodes  {}  {}",
                            r.method,
                            r.horizon,
                            r.seed,
                            r.episodes,
                            r.dir.display(),
                            if r.done { "done" } else { "to run" }
                        );
                    }
                }
                return Ok(());
            }
            use crate::jobs::experiment::{file_stem, run_figure, table, FigureOutcome};
            let stem = file_stem(&number);
            match run_figure(&task, &number, seeds, episodes, threads, &out)? {
                FigureOutcome::Returns(r) => {
                    print!("{}", table(&r));
                    println!(
                        "wrote {0}/{stem}.svg, {stem}.json, {stem}.md and one folder per run",
                        out.display()
                    );
                }
                FigureOutcome::Change(r) => {
                    print!("{}", crate::jobs::experiment::change::table(&r));
                    println!(
                        "wrote {0}/{stem}.svg, {stem}.json, {stem}.md and one folder per run",
                        out.display()
                    );
                }
                FigureOutcome::Traces(shown) => println!(
                    "wrote {}/{stem}.svg (episodes {shown:?} of the seed-0 emotion run)",
                    out.display()
                ),
                FigureOutcome::Trajectories(finals) => {
                    for (method, d) in finals {
                        println!(
                            "{method}: last episode ends {:.1} cm from the goal",
                            d * 100.0
                        );
                    }
                    println!("wrote {0}/{stem}.svg and {stem}.json", out.display());
                }
            }
            Ok(())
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
            let rows = crate::bench::run(&task, quick);
            crate::bench::print_table(&rows);
            println!();
            let matmul = crate::bench::matmul_rates(&rows);
            for name in &learning_tasks {
                let learning_task = if *name == task.name {
                    task.clone()
                } else {
                    tasks::load_with(name, &[])?
                };
                let mut plant = plant_for(learning_task)?;
                crate::bench_learning::print(
                    &crate::bench_learning::learning(plant.as_mut(), learning_episodes)?,
                    matmul,
                );
                println!();
            }
            crate::bench_fmi::print(&crate::bench_fmi::run(&task, quick)?);
            let mut plant = plant_for(task.clone())?;
            println!();
            crate::bench::print_plant(
                &task.name,
                &crate::bench::plant_rate(plant.as_mut(), quick)?,
            );
            if learn_episodes > 0 && !horizons.is_empty() {
                println!();
                crate::bench_decisions::print(&crate::bench_decisions::decisions(
                    plant.as_mut(),
                    &horizons,
                    learn_episodes,
                )?);
            }
            Ok(())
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
            let mut plant = plant_for(task.clone())?;
            let report = crate::jobs::soak::soak(
                &task,
                plant.as_mut(),
                &out.join("fmu"),
                &setup,
                crate::jobs::soak::print_sample,
            )?;
            crate::jobs::soak::print_summary(&report);
            let json = serde_json::to_string_pretty(&report).unwrap_or_default();
            std::fs::create_dir_all(&out).map_err(crate::jobs::io_error(&out))?;
            limbic::persist::write_atomic(&out.join("report.json"), json.as_bytes())?;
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
