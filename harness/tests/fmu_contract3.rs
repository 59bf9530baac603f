//! The controller FMU against the FMI 3.0 rules, as `fmu_contract.rs` holds it to FMI 2.0's:
//! every exported function in every reachable state of the Co-Simulation state machine without
//! event mode (allowed ⇒ works, or fmi3Error with "not supported" for a feature the model
//! description does not declare; not allowed ⇒ fmi3Error and a log line), `nValues` and the
//! step's output pointers checked, the instantiation functions of the other interface types
//! refused, and the C header against the library.

mod common;

use common::*;
use limbic_controller_fmu::variables as v;
use limbic_fmi::types3::TIME_VALUE_REFERENCE;
use limbic_harness::master::library3::FMI3_FUNCTIONS;
use limbic_harness::master::{Fmi3Library, Slave3, UnpackedFmu};
use std::ffi::{c_int, c_void, CString};
use std::ptr::{null, null_mut};
use std::sync::Arc;

const OK: c_int = 0;
const ERROR: c_int = 3;

#[derive(Debug, Clone, Copy, PartialEq)]
enum S {
    Instantiated,
    Initialization,
    StepMode,
    Terminated,
    Error,
}
const STATES: [S; 5] = [
    S::Instantiated,
    S::Initialization,
    S::StepMode,
    S::Terminated,
    S::Error,
];

/// The functions for features this FMU does not declare (no event mode, clocks, derivatives,
/// configuration mode, Model Exchange or Scheduled Execution): fmi3Error wherever the instance
/// is usable.
const UNSUPPORTED: [&str; 32] = [
    "fmi3EnterEventMode",
    "fmi3GetClock",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3ActivateModelPartition",
];

/// FMI 3.0's state machine for a Co-Simulation FMU without event mode (§4.2.1), for these
/// states, written out independently of the implementation's table.
fn allowed(f: &str, s: S) -> bool {
    use S::*;
    let any = |list: &[S]| list.contains(&s);
    if UNSUPPORTED.contains(&f) {
        return true;
    }
    match f {
        "fmi3SetDebugLogging" | "fmi3Reset" => true,
        "fmi3GetFMUState" | "fmi3SetFMUState" | "fmi3FreeFMUState" => true,
        "fmi3SerializedFMUStateSize" | "fmi3SerializeFMUState" | "fmi3DeserializeFMUState" => true,
        "fmi3EnterInitializationMode" => any(&[Instantiated]),
        "fmi3ExitInitializationMode" => any(&[Initialization]),
        "fmi3Terminate" | "fmi3DoStep" => any(&[StepMode]),
        g if g.starts_with("fmi3Get") => any(&[Initialization, StepMode, Terminated, Error]),
        s2 if s2.starts_with("fmi3Set") => any(&[Instantiated, Initialization, StepMode]),
        other => panic!("no table entry for {other}"),
    }
}

/// What an allowed call returns.
fn works(f: &str) -> c_int {
    if UNSUPPORTED.contains(&f) {
        ERROR
    } else {
        OK
    }
}

fn in_state(lib: &Arc<Fmi3Library>, fmu: &UnpackedFmu, s: S) -> Slave3 {
    let mut sl = slave3(lib, fmu);
    let c = sl.instance;
    match s {
        S::Instantiated => {}
        S::Initialization => unsafe {
            assert_eq!((lib.enter_initialization_mode)(c, 0, 0.0, 0.0, 0, 0.0), OK);
        },
        S::StepMode => sl.initialize(0.0).unwrap(),
        S::Terminated => {
            sl.initialize(0.0).unwrap();
            sl.terminate().unwrap();
        }
        S::Error => {
            sl.initialize(0.0).unwrap();
            assert!(sl.set_real(&[0], &[f64::NAN]).is_err());
        }
    }
    sl.clear_log();
    sl
}

/// Call `f` with valid arguments (empty arrays for the types no variable has).
unsafe fn call(sl: &mut Slave3, f: &str, state_bytes: &[u8]) -> c_int {
    let lib = sl.lib.clone();
    let c = sl.instance;
    let (mut r, mut i, mut b) = ([0.0f64; 1], [0i32; 1], [0u8; 6]);
    let mut n = 0usize;
    let vr = [0u32];
    // SAFETY: `c` is the slave's live instance; every array is a live local of the stated length
    // (or null with length 0), every out-pointer a live local.
    unsafe {
        match f {
            "fmi3SetDebugLogging" => (lib.set_debug_logging)(c, 1, 0, null()),
            "fmi3EnterInitializationMode" => {
                (lib.enter_initialization_mode)(c, 0, 0.0, 0.0, 0, 0.0)
            }
            "fmi3ExitInitializationMode" => (lib.exit_initialization_mode)(c),
            "fmi3EnterEventMode" => (lib.enter_event_mode)(c),
            "fmi3Terminate" => (lib.terminate)(c),
            "fmi3Reset" => (lib.reset)(c),
            "fmi3GetFloat64" => (lib.get_float64)(c, vr.as_ptr(), 1, r.as_mut_ptr(), 1),
            "fmi3GetInt32" => (lib.get_int32)(c, [v::HORIZON_USED].as_ptr(), 1, i.as_mut_ptr(), 1),
            "fmi3GetBoolean" => (lib.get_boolean)(c, [v::LEARNING].as_ptr(), 1, b.as_mut_ptr(), 1),
            "fmi3GetFloat32" => (lib.get_float32)(c, null(), 0, null_mut(), 0),
            "fmi3GetInt8" => (lib.get_int8)(c, null(), 0, null_mut(), 0),
            "fmi3GetUInt8" => (lib.get_uint8)(c, null(), 0, null_mut(), 0),
            "fmi3GetInt16" => (lib.get_int16)(c, null(), 0, null_mut(), 0),
            "fmi3GetUInt16" => (lib.get_uint16)(c, null(), 0, null_mut(), 0),
            "fmi3GetUInt32" => (lib.get_uint32)(c, null(), 0, null_mut(), 0),
            "fmi3GetInt64" => (lib.get_int64)(c, null(), 0, null_mut(), 0),
            "fmi3GetUInt64" => (lib.get_uint64)(c, null(), 0, null_mut(), 0),
            "fmi3GetString" => (lib.get_string)(c, null(), 0, null_mut(), 0),
            "fmi3GetBinary" => (lib.get_binary)(c, null(), 0, null_mut(), null_mut(), 0),
            "fmi3GetClock" => (lib.get_clock)(c, null(), 0, null_mut()),
            "fmi3SetFloat64" => (lib.set_float64)(c, vr.as_ptr(), 1, [0.25].as_ptr(), 1),
            "fmi3SetInt32" => (lib.set_int32)(c, null(), 0, null(), 0),
            "fmi3SetBoolean" => (lib.set_boolean)(c, [v::EPISODE_END].as_ptr(), 1, [0].as_ptr(), 1),
            "fmi3SetFloat32" => (lib.set_float32)(c, null(), 0, null(), 0),
            "fmi3SetInt8" => (lib.set_int8)(c, null(), 0, null(), 0),
            "fmi3SetUInt8" => (lib.set_uint8)(c, null(), 0, null(), 0),
            "fmi3SetInt16" => (lib.set_int16)(c, null(), 0, null(), 0),
            "fmi3SetUInt16" => (lib.set_uint16)(c, null(), 0, null(), 0),
            "fmi3SetUInt32" => (lib.set_uint32)(c, null(), 0, null(), 0),
            "fmi3SetInt64" => (lib.set_int64)(c, null(), 0, null(), 0),
            "fmi3SetUInt64" => (lib.set_uint64)(c, null(), 0, null(), 0),
            "fmi3SetString" => (lib.set_string)(c, null(), 0, null(), 0),
            "fmi3SetBinary" => (lib.set_binary)(c, null(), 0, null(), null(), 0),
            "fmi3SetClock" => (lib.set_clock)(c, null(), 0, null()),
            "fmi3GetNumberOfVariableDependencies" => {
                (lib.get_number_of_variable_dependencies)(c, 0, &mut n)
            }
            "fmi3GetVariableDependencies" => (lib.get_variable_dependencies)(
                c,
                0,
                null_mut(),
                null_mut(),
                null_mut(),
                null_mut(),
                0,
            ),
            "fmi3GetFMUState" | "fmi3FreeFMUState" => {
                let mut st: *mut c_void = null_mut();
                let a = (lib.get_fmu_state)(c, &mut st);
                if a != OK {
                    return a;
                }
                (lib.free_fmu_state)(c, &mut st)
            }
            "fmi3SetFMUState"
            | "fmi3SerializedFMUStateSize"
            | "fmi3SerializeFMUState"
            | "fmi3DeserializeFMUState" => {
                let mut st: *mut c_void = null_mut();
                let a = (lib.deserialize_fmu_state)(
                    c,
                    state_bytes.as_ptr(),
                    state_bytes.len(),
                    &mut st,
                );
                if a != OK {
                    return a;
                }
                let mut buf = vec![0u8; state_bytes.len()];
                let b = match f {
                    "fmi3SetFMUState" => (lib.set_fmu_state)(c, st),
                    "fmi3SerializedFMUStateSize" => (lib.serialized_fmu_state_size)(c, st, &mut n),
                    "fmi3SerializeFMUState" => {
                        (lib.serialize_fmu_state)(c, st, buf.as_mut_ptr(), buf.len())
                    }
                    _ => OK,
                };
                let free = (lib.free_fmu_state)(c, &mut st);
                if b != OK {
                    b
                } else {
                    free
                }
            }
            "fmi3GetDirectionalDerivative" => {
                (lib.get_directional_derivative)(c, null(), 0, null(), 0, null(), 0, null_mut(), 0)
            }
            "fmi3GetAdjointDerivative" => {
                (lib.get_adjoint_derivative)(c, null(), 0, null(), 0, null(), 0, null_mut(), 0)
            }
            "fmi3EnterConfigurationMode" => (lib.enter_configuration_mode)(c),
            "fmi3ExitConfigurationMode" => (lib.exit_configuration_mode)(c),
            "fmi3GetIntervalDecimal" => {
                (lib.get_interval_decimal)(c, null(), 0, null_mut(), null_mut())
            }
            "fmi3GetIntervalFraction" => {
                (lib.get_interval_fraction)(c, null(), 0, null_mut(), null_mut(), null_mut())
            }
            "fmi3GetShiftDecimal" => (lib.get_shift_decimal)(c, null(), 0, null_mut()),
            "fmi3GetShiftFraction" => {
                (lib.get_shift_fraction)(c, null(), 0, null_mut(), null_mut())
            }
            "fmi3SetIntervalDecimal" => (lib.set_interval_decimal)(c, null(), 0, null()),
            "fmi3SetIntervalFraction" => (lib.set_interval_fraction)(c, null(), 0, null(), null()),
            "fmi3SetShiftDecimal" => (lib.set_shift_decimal)(c, null(), 0, null()),
            "fmi3SetShiftFraction" => (lib.set_shift_fraction)(c, null(), 0, null(), null()),
            "fmi3EvaluateDiscreteStates" => (lib.evaluate_discrete_states)(c),
            "fmi3UpdateDiscreteStates" => {
                let p = b.as_mut_ptr();
                (lib.update_discrete_states)(
                    c,
                    p,
                    p.add(1),
                    p.add(2),
                    p.add(3),
                    p.add(4),
                    &mut r[0],
                )
            }
            "fmi3EnterContinuousTimeMode" => (lib.enter_continuous_time_mode)(c),
            "fmi3CompletedIntegratorStep" => {
                let p = b.as_mut_ptr();
                (lib.completed_integrator_step)(c, 1, p, p.add(1))
            }
            "fmi3SetTime" => (lib.set_time)(c, 0.0),
            "fmi3SetContinuousStates" => (lib.set_continuous_states)(c, null(), 0),
            "fmi3GetContinuousStateDerivatives" => {
                (lib.get_continuous_state_derivatives)(c, null_mut(), 0)
            }
            "fmi3GetEventIndicators" => (lib.get_event_indicators)(c, null_mut(), 0),
            "fmi3GetContinuousStates" => (lib.get_continuous_states)(c, null_mut(), 0),
            "fmi3GetNominalsOfContinuousStates" => {
                (lib.get_nominals_of_continuous_states)(c, null_mut(), 0)
            }
            "fmi3GetNumberOfEventIndicators" => (lib.get_number_of_event_indicators)(c, &mut n),
            "fmi3GetNumberOfContinuousStates" => (lib.get_number_of_continuous_states)(c, &mut n),
            "fmi3EnterStepMode" => (lib.enter_step_mode)(c),
            "fmi3GetOutputDerivatives" => {
                (lib.get_output_derivatives)(c, null(), 0, null(), null_mut(), 0)
            }
            "fmi3DoStep" => {
                let p = b.as_mut_ptr();
                (lib.do_step)(c, 0.0, 0.05, 1, p, p.add(1), p.add(2), &mut r[0])
            }
            "fmi3ActivateModelPartition" => (lib.activate_model_partition)(c, 0, 0.0),
            other => panic!("no call for {other}"),
        }
    }
}

#[test]
fn every_fmi3_function_in_every_state() {
    let task = small_task();
    let fmu = unpacked3(&task, "fmu_contract3_states");
    let lib = library3(&fmu);
    let state_bytes = in_state(&lib, &fmu, S::StepMode).serialize_state().unwrap();
    let instantiation = [
        "fmi3GetVersion",
        "fmi3InstantiateModelExchange",
        "fmi3InstantiateCoSimulation",
        "fmi3InstantiateScheduledExecution",
        "fmi3FreeInstance",
    ];
    let stateful: Vec<&str> = FMI3_FUNCTIONS
        .iter()
        .copied()
        .filter(|f| !instantiation.contains(f))
        .collect();
    assert_eq!(stateful.len(), 70);
    let mut checked = 0;
    for s in STATES {
        for f in &stateful {
            let mut sl = in_state(&lib, &fmu, s);
            let status = unsafe { call(&mut sl, f, &state_bytes) };
            let log = sl.log();
            if allowed(f, s) {
                assert_eq!(status, works(f), "{f} in {s:?}: {log:?}");
                if works(f) == ERROR {
                    assert!(
                        log.iter().any(
                            |l| l.message.contains("not supported") && l.message.starts_with(f)
                        ),
                        "{f} in {s:?}: {log:?}"
                    );
                }
            } else {
                assert_eq!(status, ERROR, "{f} in {s:?} must be refused");
                assert!(
                    log.iter()
                        .any(|l| l.status == ERROR && l.message.contains("not allowed")),
                    "{f} in {s:?}: no log line: {log:?}"
                );
            }
            if status == ERROR {
                // An fmi3Error leaves the instance in the error state, from which fmi3Reset
                // recovers.
                assert!(sl.do_step(0.0, 0.05).is_err());
                sl.reset().unwrap();
                sl.initialize(0.0).unwrap();
                sl.do_step(0.0, 0.05).unwrap();
            }
            checked += 1;
        }
    }
    assert_eq!(checked, 350);
    let version = unsafe { std::ffi::CStr::from_ptr((lib.get_version)()) };
    assert_eq!(version.to_str().unwrap(), "3.0");
}

#[test]
fn fmi3_arguments_are_checked() {
    let task = small_task();
    let fmu = unpacked3(&task, "fmu_contract3_arguments");
    let lib = library3(&fmu);
    type Case = (&'static str, fn(&Slave3) -> c_int, &'static str);
    let cases: [Case; 7] = [
        (
            "nValues differs",
            |s| unsafe { (s.lib.get_float64)(s.instance, [0].as_ptr(), 1, [0.0].as_mut_ptr(), 2) },
            "nValues = 2 for 1 value references",
        ),
        (
            "Int32 vr as Float64",
            |s| unsafe {
                (s.lib.get_float64)(s.instance, [v::METHOD].as_ptr(), 1, [0.0].as_mut_ptr(), 1)
            },
            "unknown Real value reference",
        ),
        (
            "a Float32 variable",
            |s| unsafe { (s.lib.get_float32)(s.instance, [0].as_ptr(), 1, [0.0].as_mut_ptr(), 1) },
            "no variable of the type fmi3GetFloat32 reads",
        ),
        (
            "set time",
            |s| unsafe {
                (s.lib.set_float64)(
                    s.instance,
                    [TIME_VALUE_REFERENCE].as_ptr(),
                    1,
                    [1.0].as_ptr(),
                    1,
                )
            },
            "unknown Real value reference",
        ),
        (
            "null step flag",
            |s| unsafe {
                let mut b = [0u8; 2];
                let p = b.as_mut_ptr();
                (s.lib.do_step)(s.instance, 0.0, 0.05, 1, p, null_mut(), p.add(1), &mut 0.0)
            },
            "terminateSimulation is a null pointer",
        ),
        (
            "NaN observation",
            |s| unsafe { (s.lib.set_float64)(s.instance, [2].as_ptr(), 1, [f64::NAN].as_ptr(), 1) },
            "not a finite number",
        ),
        (
            "bad step size",
            |s| unsafe {
                let mut b = [0u8; 3];
                let p = b.as_mut_ptr();
                (s.lib.do_step)(s.instance, 0.0, -1.0, 1, p, p.add(1), p.add(2), &mut 0.0)
            },
            "positive step",
        ),
    ];
    for (what, f, expect) in cases {
        let mut s = slave3(&lib, &fmu);
        s.initialize(0.0).unwrap();
        s.clear_log();
        assert_eq!(f(&s), ERROR, "{what}");
        let log = s.log();
        assert!(
            log.iter().any(|l| l.message.contains(expect)),
            "{what}: {log:?}"
        );
        s.reset().unwrap();
    }
    // The independent variable: the time of the last communication point.
    let mut s = slave3(&lib, &fmu);
    s.initialize(0.25).unwrap();
    let mut t = [0.0];
    s.get_real(&[TIME_VALUE_REFERENCE], &mut t).unwrap();
    assert_eq!(t[0], 0.25);
    s.set_real(&(0..5).collect::<Vec<u32>>(), &HANGING).unwrap();
    s.do_step(0.25, 0.05).unwrap();
    s.get_real(&[TIME_VALUE_REFERENCE], &mut t).unwrap();
    assert_eq!(t[0], 0.25 + 0.05);
    // Event mode and intermediate variables are refused at instantiation, and so are the
    // other interface types.
    let name = CString::new("x").unwrap();
    let token = CString::new(fmu.description.guid.as_str()).unwrap();
    let path = CString::new(fmu.resource_path()).unwrap();
    unsafe {
        let p = |event: u8, n: usize| {
            (lib.instantiate_co_simulation)(
                name.as_ptr(),
                token.as_ptr(),
                path.as_ptr(),
                0,
                0,
                event,
                0,
                [0u32].as_ptr(),
                n,
                null_mut(),
                None,
                None,
            )
        };
        assert!(p(1, 0).is_null());
        assert!(p(0, 1).is_null());
        let good = p(0, 0);
        assert!(!good.is_null());
        (lib.free_instance)(good);
        let wrong = CString::new("{not-the-token}").unwrap();
        let w = (lib.instantiate_co_simulation)(
            name.as_ptr(),
            wrong.as_ptr(),
            path.as_ptr(),
            0,
            0,
            0,
            0,
            null(),
            0,
            null_mut(),
            None,
            None,
        );
        assert!(w.is_null());
        let me = (lib.instantiate_model_exchange)(
            name.as_ptr(),
            token.as_ptr(),
            path.as_ptr(),
            0,
            0,
            null_mut(),
            None,
        );
        assert!(me.is_null());
        let se = (lib.instantiate_scheduled_execution)(
            name.as_ptr(),
            token.as_ptr(),
            path.as_ptr(),
            0,
            0,
            null_mut(),
            None,
            None,
            None,
            None,
        );
        assert!(se.is_null());
        // No instance at all: nothing to log to, the status says it.
        assert_eq!((lib.reset)(null_mut()), ERROR);
        let mut junk = [0u64; 16];
        assert_eq!((lib.terminate)(junk.as_mut_ptr() as *mut c_void), ERROR);
        (lib.free_instance)(null_mut());
    }
}

#[test]
fn the_fmi3_header_declares_what_the_library_exports() {
    let header = include_str!("../../include/limbic_fmi3.h");
    let mut declared: Vec<&str> = header
        .lines()
        .filter_map(|l| l.trim().strip_prefix("LIMBIC_FMI3_DECLARE("))
        .filter_map(|rest| rest.split(',').nth(1))
        .map(str::trim)
        .collect();
    declared.sort_unstable();
    let mut expected: Vec<&str> = FMI3_FUNCTIONS.to_vec();
    expected.sort_unstable();
    assert_eq!(declared, expected);
    // Every declared function resolves in the library (Fmi3Library::open requires each).
    let fmu = unpacked3(&small_task(), "fmu_contract3_header");
    let _ = library3(&fmu);
    assert!(header.contains(&format!("LIMBIC_VR_TIME = {TIME_VALUE_REFERENCE}")));
}
