//! An FMI 3.0 library's functions, opened as [`Fmi2Library`](super::Fmi2Library) is: every
//! function of the common and Co-Simulation APIs (and the Model Exchange and Scheduled
//! Execution entry points, which a Co-Simulation FMU may answer with an error but must export
//! for masters that bind them all). `fmi3Boolean` is one byte here (`u8`).

use super::library::{fmi_library, LibraryError, C};
use limbic_fmi::types3::{IntermediateUpdateCallback, LogMessageCallback, OpaqueCallback};
use std::ffi::{c_char, c_int, c_void};
use std::path::Path;

type Vr = *const u32;
type B = u8;
type Str = *const c_char;

fmi_library! { Fmi3Library, FMI3_FUNCTIONS, "FMI 3.0":
    get_version: "fmi3GetVersion" => fn() -> Str;
    set_debug_logging: "fmi3SetDebugLogging" => fn(C, B, usize, *const Str) -> c_int;
    instantiate_model_exchange: "fmi3InstantiateModelExchange" => fn(Str, Str, Str, B, B,
        *mut c_void, LogMessageCallback) -> C;
    instantiate_co_simulation: "fmi3InstantiateCoSimulation" => fn(Str, Str, Str, B, B, B, B,
        Vr, usize, *mut c_void, LogMessageCallback, IntermediateUpdateCallback) -> C;
    instantiate_scheduled_execution: "fmi3InstantiateScheduledExecution" => fn(Str, Str, Str, B,
        B, *mut c_void, LogMessageCallback, OpaqueCallback, OpaqueCallback, OpaqueCallback) -> C;
    free_instance: "fmi3FreeInstance" => fn(C);
    enter_initialization_mode: "fmi3EnterInitializationMode" => fn(C, B, f64, f64, B, f64) -> c_int;
    exit_initialization_mode: "fmi3ExitInitializationMode" => fn(C) -> c_int;
    enter_event_mode: "fmi3EnterEventMode" => fn(C) -> c_int;
    terminate: "fmi3Terminate" => fn(C) -> c_int;
    reset: "fmi3Reset" => fn(C) -> c_int;
    get_float32: "fmi3GetFloat32" => fn(C, Vr, usize, *mut f32, usize) -> c_int;
    get_float64: "fmi3GetFloat64" => fn(C, Vr, usize, *mut f64, usize) -> c_int;
    get_int8: "fmi3GetInt8" => fn(C, Vr, usize, *mut i8, usize) -> c_int;
    get_uint8: "fmi3GetUInt8" => fn(C, Vr, usize, *mut u8, usize) -> c_int;
    get_int16: "fmi3GetInt16" => fn(C, Vr, usize, *mut i16, usize) -> c_int;
    get_uint16: "fmi3GetUInt16" => fn(C, Vr, usize, *mut u16, usize) -> c_int;
    get_int32: "fmi3GetInt32" => fn(C, Vr, usize, *mut i32, usize) -> c_int;
    get_uint32: "fmi3GetUInt32" => fn(C, Vr, usize, *mut u32, usize) -> c_int;
    get_int64: "fmi3GetInt64" => fn(C, Vr, usize, *mut i64, usize) -> c_int;
    get_uint64: "fmi3GetUInt64" => fn(C, Vr, usize, *mut u64, usize) -> c_int;
    get_boolean: "fmi3GetBoolean" => fn(C, Vr, usize, *mut B, usize) -> c_int;
    get_string: "fmi3GetString" => fn(C, Vr, usize, *mut Str, usize) -> c_int;
    get_binary: "fmi3GetBinary" => fn(C, Vr, usize, *mut usize, *mut *const u8, usize) -> c_int;
    get_clock: "fmi3GetClock" => fn(C, Vr, usize, *mut B) -> c_int;
    set_float32: "fmi3SetFloat32" => fn(C, Vr, usize, *const f32, usize) -> c_int;
    set_float64: "fmi3SetFloat64" => fn(C, Vr, usize, *const f64, usize) -> c_int;
    set_int8: "fmi3SetInt8" => fn(C, Vr, usize, *const i8, usize) -> c_int;
    set_uint8: "fmi3SetUInt8" => fn(C, Vr, usize, *const u8, usize) -> c_int;
    set_int16: "fmi3SetInt16" => fn(C, Vr, usize, *const i16, usize) -> c_int;
    set_uint16: "fmi3SetUInt16" => fn(C, Vr, usize, *const u16, usize) -> c_int;
    set_int32: "fmi3SetInt32" => fn(C, Vr, usize, *const i32, usize) -> c_int;
    set_uint32: "fmi3SetUInt32" => fn(C, Vr, usize, *const u32, usize) -> c_int;
    set_int64: "fmi3SetInt64" => fn(C, Vr, usize, *const i64, usize) -> c_int;
    set_uint64: "fmi3SetUInt64" => fn(C, Vr, usize, *const u64, usize) -> c_int;
    set_boolean: "fmi3SetBoolean" => fn(C, Vr, usize, *const B, usize) -> c_int;
    set_string: "fmi3SetString" => fn(C, Vr, usize, *const Str, usize) -> c_int;
    set_binary: "fmi3SetBinary" => fn(C, Vr, usize, *const usize, *const *const u8, usize) -> c_int;
    set_clock: "fmi3SetClock" => fn(C, Vr, usize, *const B) -> c_int;
    get_number_of_variable_dependencies: "fmi3GetNumberOfVariableDependencies" => fn(C, u32,
        *mut usize) -> c_int;
    get_variable_dependencies: "fmi3GetVariableDependencies" => fn(C, u32, *mut usize, *mut u32,
        *mut usize, *mut c_int, usize) -> c_int;
    get_fmu_state: "fmi3GetFMUState" => fn(C, *mut *mut c_void) -> c_int;
    set_fmu_state: "fmi3SetFMUState" => fn(C, *mut c_void) -> c_int;
    free_fmu_state: "fmi3FreeFMUState" => fn(C, *mut *mut c_void) -> c_int;
    serialized_fmu_state_size: "fmi3SerializedFMUStateSize" => fn(C, *mut c_void, *mut usize) -> c_int;
    serialize_fmu_state: "fmi3SerializeFMUState" => fn(C, *mut c_void, *mut u8, usize) -> c_int;
    deserialize_fmu_state: "fmi3DeserializeFMUState" => fn(C, *const u8, usize, *mut *mut c_void) -> c_int;
    get_directional_derivative: "fmi3GetDirectionalDerivative" => fn(C, Vr, usize, Vr, usize,
        *const f64, usize, *mut f64, usize) -> c_int;
    get_adjoint_derivative: "fmi3GetAdjointDerivative" => fn(C, Vr, usize, Vr, usize,
        *const f64, usize, *mut f64, usize) -> c_int;
    enter_configuration_mode: "fmi3EnterConfigurationMode" => fn(C) -> c_int;
    exit_configuration_mode: "fmi3ExitConfigurationMode" => fn(C) -> c_int;
    get_interval_decimal: "fmi3GetIntervalDecimal" => fn(C, Vr, usize, *mut f64, *mut c_int) -> c_int;
    get_interval_fraction: "fmi3GetIntervalFraction" => fn(C, Vr, usize, *mut u64, *mut u64,
        *mut c_int) -> c_int;
    get_shift_decimal: "fmi3GetShiftDecimal" => fn(C, Vr, usize, *mut f64) -> c_int;
    get_shift_fraction: "fmi3GetShiftFraction" => fn(C, Vr, usize, *mut u64, *mut u64) -> c_int;
    set_interval_decimal: "fmi3SetIntervalDecimal" => fn(C, Vr, usize, *const f64) -> c_int;
    set_interval_fraction: "fmi3SetIntervalFraction" => fn(C, Vr, usize, *const u64,
        *const u64) -> c_int;
    set_shift_decimal: "fmi3SetShiftDecimal" => fn(C, Vr, usize, *const f64) -> c_int;
    set_shift_fraction: "fmi3SetShiftFraction" => fn(C, Vr, usize, *const u64, *const u64) -> c_int;
    evaluate_discrete_states: "fmi3EvaluateDiscreteStates" => fn(C) -> c_int;
    update_discrete_states: "fmi3UpdateDiscreteStates" => fn(C, *mut B, *mut B, *mut B, *mut B,
        *mut B, *mut f64) -> c_int;
    enter_continuous_time_mode: "fmi3EnterContinuousTimeMode" => fn(C) -> c_int;
    completed_integrator_step: "fmi3CompletedIntegratorStep" => fn(C, B, *mut B, *mut B) -> c_int;
    set_time: "fmi3SetTime" => fn(C, f64) -> c_int;
    set_continuous_states: "fmi3SetContinuousStates" => fn(C, *const f64, usize) -> c_int;
    get_continuous_state_derivatives: "fmi3GetContinuousStateDerivatives" => fn(C, *mut f64,
        usize) -> c_int;
    get_event_indicators: "fmi3GetEventIndicators" => fn(C, *mut f64, usize) -> c_int;
    get_continuous_states: "fmi3GetContinuousStates" => fn(C, *mut f64, usize) -> c_int;
    get_nominals_of_continuous_states: "fmi3GetNominalsOfContinuousStates" => fn(C, *mut f64,
        usize) -> c_int;
    get_number_of_event_indicators: "fmi3GetNumberOfEventIndicators" => fn(C, *mut usize) -> c_int;
    get_number_of_continuous_states: "fmi3GetNumberOfContinuousStates" => fn(C, *mut usize) -> c_int;
    enter_step_mode: "fmi3EnterStepMode" => fn(C) -> c_int;
    get_output_derivatives: "fmi3GetOutputDerivatives" => fn(C, Vr, usize, *const i32, *mut f64,
        usize) -> c_int;
    do_step: "fmi3DoStep" => fn(C, f64, f64, B, *mut B, *mut B, *mut B, *mut f64) -> c_int;
    activate_model_partition: "fmi3ActivateModelPartition" => fn(C, u32, f64) -> c_int;
}
