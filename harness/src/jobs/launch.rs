//! `limbic run` from the command line's arguments: the backend the controller runs on (its
//! FMU, in this process, or trained by libtorch), a continuing run's learning, then the run
//! and its summary.

use super::run::{print_summary, run, run_continuing, Backend, PlantChange, RunOptions};
use super::JobError;
use limbic::agent::Method;
use limbic::task::TaskConfig;
use std::path::PathBuf;

/// What `limbic run` was given besides the task.
#[derive(Debug, Clone)]
pub struct RunArgs {
    pub method: Method,
    pub episodes: usize,
    pub seed: u64,
    pub out: PathBuf,
    pub quiet: bool,
    /// The controller in this process rather than through its FMU.
    pub in_process: bool,
    /// One plant reset, windows of `episode_steps` reported like episodes.
    pub continuing: bool,
    /// `native` or `torch`.
    pub backend: String,
    /// libtorch's device with `torch`.
    pub device: String,
    /// A change of the plant's parameters during the run (JSON, [`PlantChange`]).
    pub plant_change: Option<String>,
}

/// Run `a.method` on `task` as the command line asked, and print the summary.
pub fn run_command(mut task: TaskConfig, a: &RunArgs) -> Result<(), JobError> {
    if a.continuing && task.controller.learn_every_steps.is_none() {
        task.controller.learn_every_steps = Some(task.episode_steps);
        println!(
            "continuing: learning every {} transitions (controller.learn_every_steps)",
            task.episode_steps
        );
    }
    let plant_change: Option<PlantChange> = match &a.plant_change {
        None => None,
        Some(text) => Some(
            serde_json::from_str(text)
                .map_err(|e| JobError::Usage(format!("--plant-change {text}: {e}")))?,
        ),
    };
    let backend = if a.backend == "torch" {
        println!(
            "controller: in this process, its networks trained by libtorch on {}",
            a.device
        );
        Backend::Torch {
            device: a.device.clone(),
        }
    } else if a.backend != "native" {
        return Err(JobError::Usage(format!(
            "--backend {}: choose native or torch",
            a.backend
        )));
    } else if a.in_process {
        Backend::InProcess
    } else {
        let dir = crate::master::cosim::prepare_controller_fmu(&task, &a.out.join("fmu"))?;
        println!("controller: {} (FMU)", dir.display());
        Backend::Fmu(dir)
    };
    let mut plant = crate::plant::plant_for(task)?;
    let options = RunOptions {
        method: a.method,
        episodes: a.episodes,
        seed: a.seed,
        quiet: a.quiet,
        stop_when_solved: false,
        plant_change,
        backend,
    };
    let r = if a.continuing {
        run_continuing(plant.as_mut(), &options, &a.out)?
    } else {
        run(plant.as_mut(), &options, &a.out)?
    };
    print_summary(&r, &a.out);
    Ok(())
}
