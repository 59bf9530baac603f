//! The limbic harness: jobs, experiments, the FMI masters and the `limbic` command line, around
//! the plants (`limbic-plants`, driven with the whole task beside them: [`plant`], [`plant_fmu`]).
//! What must never reach an FMU (the command line, archives, dynamic loading, libtorch) lives in
//! this crate.

pub mod bench;
pub mod bench_decisions;
pub mod bench_fmi;
pub mod bench_learning;
pub mod cli;
pub mod episode;
pub mod error;
pub mod fmu_build;
pub mod jobs;
pub mod loop_controller;
pub mod master;
pub mod plant;
pub mod plant_fmu;
pub mod plot;
pub mod portability;
pub mod solved;
pub mod tasks;
