//! The limbic harness: plants, jobs and the `limbic` command line. Everything that must never
//! reach the FMU (rapier, later Bullet and libtorch) lives in this crate.

pub mod bench;
pub mod plant;
pub mod tasks;
