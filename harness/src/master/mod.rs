//! The harness as an FMI 2.0 and FMI 3.0 Co-Simulation master: it unpacks `.fmu` archives
//! ([`archive`]), opens their libraries with `libloading` ([`library`], [`library3`]), drives
//! instances ([`slave`], [`slave3`], over what they share: [`calls`], [`log_sink`]; either
//! behind [`instance::FmiInstance`]), and couples a controller FMU to a plant ([`cosim`]), or
//! to the plant FMU in either of the ways third-party masters step them ([`coupling`]).

pub mod archive;
pub mod calls;
pub mod cosim;
pub mod coupling;
pub mod instance;
pub mod library;
pub mod library3;
pub mod log_sink;
pub mod slave;
pub mod slave3;

pub use archive::{unpack, ModelDescription, UnpackedFmu};
pub use instance::FmiInstance;
pub use library::Fmi2Library;
pub use library3::Fmi3Library;
pub use slave::{LogLine, Slave, SlaveError};
pub use slave3::Slave3;
