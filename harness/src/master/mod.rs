//! The harness as an FMI 2.0 Co-Simulation master: it unpacks `.fmu` archives
//! ([`archive`]), opens their libraries with `libloading` ([`library`]), drives instances
//! ([`slave`]), and couples a controller FMU to a plant ([`cosim`]), or to the plant FMU in
//! either of the ways third-party masters step them ([`coupling`]).

pub mod archive;
pub mod cosim;
pub mod coupling;
pub mod library;
pub mod slave;

pub use archive::{unpack, ModelDescription, UnpackedFmu};
pub use library::Fmi2Library;
pub use slave::{LogLine, Slave, SlaveError};
