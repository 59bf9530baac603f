//! The files of the controller FMU's `resources/` folder (what `limbic fmu build` writes and the
//! model reads at instantiation).

/// Name of the task configuration inside `resources/` (as in the plant FMU).
pub use limbic_fmi::layout::TASK_FILE;
/// Name of an optional starting state (serialised FMU state) inside `resources/`.
pub const INITIAL_STATE_FILE: &str = "initial_state.bin";
/// Weights in limbic's shared format that every new agent of the FMU starts from.
pub const WEIGHTS_FILE: &str = "weights.json";
