//! `limbic fmu build`: package the controller FMU for a task, and the plant FMU where the
//! task's plant has one.

use super::{io_error, JobError};
use limbic::task::TaskConfig;
use std::path::PathBuf;

/// What `limbic fmu build` was given besides the task.
#[derive(Debug, Clone)]
pub struct PackageOptions {
    pub out: PathBuf,
    /// The controller library to package (default: the one this build made).
    pub library: Option<PathBuf>,
    /// A serialised FMU state to start from.
    pub state: Option<PathBuf>,
    /// Network weights (the interchange format) to start from.
    pub weights: Option<PathBuf>,
    /// 2 or 3.
    pub fmi: u8,
}

/// Write the FMUs and say where, and what C runtime their libraries need.
pub fn build(task: &TaskConfig, options: &PackageOptions) -> Result<(), JobError> {
    let version = if options.fmi == 3 {
        limbic_fmi::Version::Fmi3
    } else {
        limbic_fmi::Version::Fmi2
    };
    let given_library = options.library.is_some();
    let library = match options.library.clone() {
        Some(l) => l,
        None => crate::fmu_build::locate_library(crate::fmu_build::CONTROLLER_LIBRARY)
            .map_err(|e| JobError::Fmu(e.to_string()))?,
    };
    let state = match &options.state {
        Some(p) => Some(std::fs::read(p).map_err(io_error(p))?),
        None => None,
    };
    let weights = match &options.weights {
        Some(p) => {
            let text = std::fs::read_to_string(p).map_err(io_error(p))?;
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
        task,
        &library,
        &options.out,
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
            crate::fmu_build::build_plant_fmu_for(version, task, &plant_library, &options.out)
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
