//! What an FMU model implements, and the variable table that both its `modelDescription.xml`
//! and the FMI layer's argument checks are made from (one table, so they cannot disagree).

use super::logger::Logger;
use super::machine::State;
use std::path::Path;
use thiserror::Error;

/// Why a call failed: the FMI status it returns and the message the master's logger gets.
#[derive(Debug, Error)]
#[error("{message}")]
pub struct FmuError {
    pub fatal: bool,
    pub message: String,
}

impl FmuError {
    pub fn new(message: impl Into<String>) -> Self {
        FmuError {
            fatal: false,
            message: message.into(),
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// One scalar variable. Parameters and most outputs have a start value (`initial="exact"`):
/// outputs hold it until the first step computes them. An output the FMU computes during
/// initialisation (the plant's first observation, drawn from its seed) is `calculated`: it has
/// no start value and is listed among the model structure's initial unknowns.
#[derive(Debug, Clone)]
pub struct Variable {
    pub name: String,
    pub value_reference: u32,
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
    pub description: String,
    pub unit: Option<String>,
    pub start: String,
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// `initial="calculated"` (outputs only): computed during initialisation, no start value.
    pub calculated: bool,
}

impl Variable {
    /// A variable with a zero (or false) start value, no unit and no range.
    pub fn new(
        name: impl Into<String>,
        value_reference: u32,
        ty: VarType,
        (causality, variability): (Causality, Variability),
        description: impl Into<String>,
    ) -> Self {
        Variable {
            name: name.into(),
            value_reference,
            ty,
            causality,
            variability,
            description: description.into(),
            unit: None,
            start: if ty == VarType::Boolean { "false" } else { "0" }.to_string(),
            min: None,
            max: None,
            calculated: false,
        }
    }

    /// An output computed during initialisation (`initial="calculated"`, no start value).
    pub fn calculated(mut self) -> Self {
        self.calculated = true;
        self
    }

    pub fn unit(mut self, unit: Option<&str>) -> Self {
        self.unit = unit.map(str::to_string);
        self
    }

    pub fn start(mut self, start: impl ToString) -> Self {
        self.start = start.to_string();
        self
    }

    pub fn range(mut self, min: Option<f64>, max: Option<f64>) -> Self {
        (self.min, self.max) = (min, max);
        self
    }

    /// May the master set this variable in `state`? Parameters and inputs before
    /// initialisation ends; afterwards inputs and tunable parameters only (FMI 2.0 §4.2.4).
    pub fn settable_in(&self, state: State) -> bool {
        match (self.causality, state) {
            (Causality::Output, _) => false,
            (_, State::Instantiated | State::InitializationMode) => true,
            (Causality::Input, State::StepComplete) => true,
            (Causality::Parameter, State::StepComplete) => self.variability == Variability::Tunable,
            _ => false,
        }
    }
}

/// A model behind the FMI layer. The layer has already checked the call against the state
/// machine, every pointer, and that each value reference names a variable of the right type
/// that may be set now; the model checks values (NaN, ranges) and does the work.
pub trait FmuModel: Sized + Send + 'static {
    /// Build from the unpacked `resources/` folder (None if the master gave no location);
    /// refuse a GUID that is not the one this model's description was generated with.
    fn instantiate(resources: Option<&Path>, guid: &str, log: &Logger) -> Result<Self, FmuError>;
    fn variables(&self) -> &[Variable];
    fn setup_experiment(&mut self, _start_time: f64, _stop_time: Option<f64>) {}
    fn exit_initialization(&mut self, log: &Logger) -> Result<(), FmuError>;
    fn get_real(&self, vr: u32) -> f64;
    fn get_integer(&self, vr: u32) -> i32;
    fn get_boolean(&self, vr: u32) -> bool;
    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), FmuError>;
    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), FmuError>;
    fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), FmuError>;
    /// Whether a finite value outside variable `vr`'s declared [min, max] is taken with a
    /// warning (`fmi2Warning`/`fmi3Warning` and a log line; the model then decides what the
    /// value means) rather than refused with an error. NaN and ±Inf are refused either way.
    fn warns_out_of_range(&self, _vr: u32) -> bool {
        false
    }
    fn do_step(&mut self, time: f64, step: f64, log: &Logger) -> Result<(), FmuError>;
    /// Back to the state right after instantiation (parameters at their start values).
    fn reset(&mut self) -> Result<(), FmuError>;
    /// Whether the FMU state functions are offered (`canGetAndSetFMUstate`).
    fn has_state(&self) -> bool {
        true
    }
    /// Everything, as self-contained, versioned, checksummed bytes.
    fn save_state(&self) -> Vec<u8>;
    /// Check bytes without applying them (`fmi2DeSerializeFMUstate`).
    fn check_state(&self, bytes: &[u8]) -> Result<(), FmuError>;
    /// Apply bytes; on error the model is unchanged.
    fn restore_state(&mut self, bytes: &[u8], log: &Logger) -> Result<(), FmuError>;
}
