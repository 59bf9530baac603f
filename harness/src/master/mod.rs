//! The harness as an FMI 2.0 Co-Simulation master: it unpacks `.fmu` archives
//! ([`archive`]), opens their libraries with `libloading` ([`library`]), drives instances
//! ([`slave`]), and couples a controller FMU to a plant ([`cosim`]).

pub mod archive;
pub mod cosim;
pub mod library;
pub mod slave;

pub use archive::{unpack, ModelDescription, UnpackedFmu};
pub use library::Fmi2Library;
pub use slave::{LogLine, Slave, SlaveError};
