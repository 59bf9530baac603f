//! The limbic harness: plants, jobs and the `limbic` command line. Everything that must never
//! reach the FMU (rapier, later Bullet and libtorch) lives in this crate.

pub mod bench;
pub mod bench_decisions;
pub mod bench_fmi;
pub mod cli;
pub mod episode;
pub mod fmu_build;
pub mod jobs;
pub mod master;
pub mod plant;
pub mod plant_fmu;
pub mod plot;
pub mod tasks;
