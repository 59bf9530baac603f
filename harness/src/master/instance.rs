//! What the harness's masters ask of an FMU instance, whichever standard it was made through:
//! [`open`] reads the unpacked FMU's fmiVersion and gives an FMI 2.0 [`Slave`] or an FMI 3.0
//! [`Slave3`] behind one interface (FMI 2.0's names: Real is Float64, Integer is Int32), so the
//! couplings, the soak and the benchmarks run either.

use super::archive::{UnpackedFmu, Version};
use super::library::Fmi2Library;
use super::library3::Fmi3Library;
use super::slave::{LogLine, Slave, SlaveError};
use super::slave3::Slave3;
use crate::error::JobError;
use std::sync::Arc;

pub trait FmiInstance: Send {
    fn standard(&self) -> Version;
    /// Set up at `start_time`, enter and leave initialisation.
    fn initialize(&mut self, start_time: f64) -> Result<(), SlaveError>;
    fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result<(), SlaveError>;
    fn get_real(&mut self, vr: &[u32], values: &mut [f64]) -> Result<(), SlaveError>;
    fn set_integer(&mut self, vr: &[u32], values: &[i32]) -> Result<(), SlaveError>;
    fn get_integer(&mut self, vr: &[u32], values: &mut [i32]) -> Result<(), SlaveError>;
    fn set_boolean(&mut self, vr: &[u32], values: &[bool]) -> Result<(), SlaveError>;
    fn get_boolean(&mut self, vr: &[u32], values: &mut [bool]) -> Result<(), SlaveError>;
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), SlaveError>;
    fn terminate(&mut self) -> Result<(), SlaveError>;
    fn reset(&mut self) -> Result<(), SlaveError>;
    fn serialize_state(&mut self) -> Result<Vec<u8>, SlaveError>;
    fn restore_state(&mut self, bytes: &[u8]) -> Result<(), SlaveError>;
    fn log(&self) -> Vec<LogLine>;
}

macro_rules! delegate {
    ($t:ty, $v:expr) => {
        impl FmiInstance for $t {
            fn standard(&self) -> Version {
                $v
            }
            fn initialize(&mut self, start_time: f64) -> Result<(), SlaveError> {
                <$t>::initialize(self, start_time)
            }
            fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result<(), SlaveError> {
                <$t>::set_real(self, vr, values)
            }
            fn get_real(&mut self, vr: &[u32], values: &mut [f64]) -> Result<(), SlaveError> {
                <$t>::get_real(self, vr, values)
            }
            fn set_integer(&mut self, vr: &[u32], values: &[i32]) -> Result<(), SlaveError> {
                <$t>::set_integer(self, vr, values)
            }
            fn get_integer(&mut self, vr: &[u32], values: &mut [i32]) -> Result<(), SlaveError> {
                <$t>::get_integer(self, vr, values)
            }
            fn set_boolean(&mut self, vr: &[u32], values: &[bool]) -> Result<(), SlaveError> {
                <$t>::set_boolean(self, vr, values)
            }
            fn get_boolean(&mut self, vr: &[u32], values: &mut [bool]) -> Result<(), SlaveError> {
                <$t>::get_boolean(self, vr, values)
            }
            fn do_step(&mut self, t: f64, h: f64) -> Result<(), SlaveError> {
                <$t>::do_step(self, t, h)
            }
            fn terminate(&mut self) -> Result<(), SlaveError> {
                <$t>::terminate(self)
            }
            fn reset(&mut self) -> Result<(), SlaveError> {
                <$t>::reset(self)
            }
            fn serialize_state(&mut self) -> Result<Vec<u8>, SlaveError> {
                <$t>::serialize_state(self)
            }
            fn restore_state(&mut self, bytes: &[u8]) -> Result<(), SlaveError> {
                <$t>::restore_state(self, bytes)
            }
            fn log(&self) -> Vec<LogLine> {
                <$t>::log(self)
            }
        }
    };
}

delegate!(Slave, Version::Fmi2);
delegate!(Slave3, Version::Fmi3);

/// Open `fmu`'s library and instantiate it as `name` in the standard its description declares.
pub fn open(
    fmu: &UnpackedFmu,
    name: &str,
    logging_on: bool,
    echo: bool,
) -> Result<Box<dyn FmiInstance>, JobError> {
    let load = |e: super::library::LibraryError| JobError::Fmu(e.to_string());
    let guid = &fmu.description.guid;
    Ok(match fmu.description.version {
        Version::Fmi2 => {
            let lib = Arc::new(Fmi2Library::open(&fmu.library_path()).map_err(load)?);
            let uri = fmu.resource_uri();
            Box::new(Slave::instantiate(
                lib,
                name,
                guid,
                Some(&uri),
                logging_on,
                echo,
            )?)
        }
        Version::Fmi3 => {
            let lib = Arc::new(Fmi3Library::open(&fmu.library_path()).map_err(load)?);
            let path = fmu.resource_path();
            Box::new(Slave3::instantiate(
                lib,
                name,
                guid,
                Some(&path),
                logging_on,
                echo,
            )?)
        }
    })
}
