//! The controller FMU against the FMI 2.0 rules: every exported function in every reachable
//! state of the Co-Simulation state machine (allowed ⇒ works, not allowed ⇒ fmi2Error and a
//! log line), null pointers, unknown value references, non-finite inputs, bad instantiation
//! arguments, `%` in log messages, and the C header against the library.

mod common;

use common::*;
use limbic_controller_fmu::variables as v;
use limbic_fmi::types::CallbackFunctions;
use limbic_harness::master::library::FMI2_FUNCTIONS;
use limbic_harness::master::Slave;
use std::ffi::{c_char, c_int, c_void, CString};
use std::ptr::{null, null_mut};

const OK: c_int = 0;
const DISCARD: c_int = 2;
const ERROR: c_int = 3;

#[derive(Debug, Clone, Copy, PartialEq)]
enum S {
    Instantiated,
    Initialization,
    StepComplete,
    Terminated,
    Error,
}
const STATES: [S; 5] = [
    S::Instantiated,
    S::Initialization,
    S::StepComplete,
    S::Terminated,
    S::Error,
];

/// The standard's table (FMI 2.0.4 §4.2.4) for these states, written out independently of
/// the implementation's.
fn allowed(f: &str, s: S) -> bool {
    use S::*;
    let any = |list: &[S]| list.contains(&s);
    match f {
        "fmi2SetDebugLogging" | "fmi2Reset" => true,
        "fmi2GetFMUstate" | "fmi2SetFMUstate" | "fmi2FreeFMUstate" => true,
        "fmi2SerializedFMUstateSize" | "fmi2SerializeFMUstate" | "fmi2DeSerializeFMUstate" => true,
        "fmi2SetupExperiment" | "fmi2EnterInitializationMode" => any(&[Instantiated]),
        "fmi2ExitInitializationMode" => any(&[Initialization]),
        "fmi2Terminate" | "fmi2DoStep" => any(&[StepComplete]),
        "fmi2GetReal"
        | "fmi2GetInteger"
        | "fmi2GetBoolean"
        | "fmi2GetString"
        | "fmi2GetDirectionalDerivative" => any(&[Initialization, StepComplete, Terminated, Error]),
        "fmi2SetReal"
        | "fmi2SetInteger"
        | "fmi2SetBoolean"
        | "fmi2SetString"
        | "fmi2SetRealInputDerivatives" => any(&[Instantiated, Initialization, StepComplete]),
        "fmi2GetRealOutputDerivatives" => any(&[StepComplete, Terminated, Error]),
        "fmi2CancelStep" => false,
        "fmi2GetStatus"
        | "fmi2GetRealStatus"
        | "fmi2GetIntegerStatus"
        | "fmi2GetBooleanStatus"
        | "fmi2GetStringStatus" => any(&[StepComplete, Terminated]),
        other => panic!("no table entry for {other}"),
    }
}

/// What an allowed call returns: OK, or fmi2Error for the unsupported ones, or fmi2Discard for
/// status kinds that do not apply.
fn works(f: &str) -> c_int {
    match f {
        "fmi2GetDirectionalDerivative"
        | "fmi2SetRealInputDerivatives"
        | "fmi2GetRealOutputDerivatives"
        | "fmi2CancelStep" => ERROR,
        "fmi2GetIntegerStatus" | "fmi2GetStringStatus" => DISCARD,
        _ => OK,
    }
}

fn in_state(
    lib: &std::sync::Arc<limbic_harness::master::Fmi2Library>,
    fmu: &limbic_harness::master::UnpackedFmu,
    s: S,
) -> Slave {
    let mut sl = slave(lib, fmu);
    let c = sl.component;
    unsafe {
        match s {
            S::Instantiated => {}
            S::Initialization => {
                assert_eq!((lib.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0), OK);
                assert_eq!((lib.enter_initialization_mode)(c), OK);
            }
            S::StepComplete => sl.initialize(0.0).unwrap(),
            S::Terminated => {
                sl.initialize(0.0).unwrap();
                sl.terminate().unwrap();
            }
            S::Error => {
                sl.initialize(0.0).unwrap();
                assert!(sl.set_real(&[0], &[f64::NAN]).is_err());
            }
        }
    }
    sl.clear_log();
    sl
}

/// Call `f` with valid arguments.
unsafe fn call(sl: &mut Slave, f: &str, state_bytes: &[u8]) -> c_int {
    let lib = sl.lib.clone();
    let c = sl.component;
    let mut r = [0.0f64; 1];
    let mut i = [0 as c_int; 1];
    let mut s: *const c_char = null();
    let vr_obs = [0u32];
    // SAFETY: `c` is the slave's live instance; every array is a live local of the stated length
    // (or null with length 0), every out-pointer a live local.
    unsafe {
        match f {
            "fmi2SetDebugLogging" => (lib.set_debug_logging)(c, 1, 0, null()),
            "fmi2SetupExperiment" => (lib.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0),
            "fmi2EnterInitializationMode" => (lib.enter_initialization_mode)(c),
            "fmi2ExitInitializationMode" => (lib.exit_initialization_mode)(c),
            "fmi2Terminate" => (lib.terminate)(c),
            "fmi2Reset" => (lib.reset)(c),
            "fmi2GetReal" => (lib.get_real)(c, vr_obs.as_ptr(), 1, r.as_mut_ptr()),
            "fmi2GetInteger" => (lib.get_integer)(c, [v::HORIZON_USED].as_ptr(), 1, i.as_mut_ptr()),
            "fmi2GetBoolean" => (lib.get_boolean)(c, [v::LEARNING].as_ptr(), 1, i.as_mut_ptr()),
            "fmi2GetString" => (lib.get_string)(c, null(), 0, null_mut()),
            "fmi2SetReal" => (lib.set_real)(c, vr_obs.as_ptr(), 1, [0.25].as_ptr()),
            "fmi2SetInteger" => (lib.set_integer)(c, null(), 0, null()),
            "fmi2SetBoolean" => (lib.set_boolean)(c, [v::EPISODE_END].as_ptr(), 1, [0].as_ptr()),
            "fmi2SetString" => (lib.set_string)(c, null(), 0, null()),
            "fmi2GetFMUstate" | "fmi2FreeFMUstate" => {
                let mut st: *mut c_void = null_mut();
                let a = (lib.get_fmu_state)(c, &mut st);
                if a != OK {
                    return a;
                }
                (lib.free_fmu_state)(c, &mut st)
            }
            "fmi2SetFMUstate"
            | "fmi2SerializedFMUstateSize"
            | "fmi2SerializeFMUstate"
            | "fmi2DeSerializeFMUstate" => {
                let mut st: *mut c_void = null_mut();
                let a = (lib.deserialize_fmu_state)(
                    c,
                    state_bytes.as_ptr() as *const c_char,
                    state_bytes.len(),
                    &mut st,
                );
                if a != OK {
                    return a;
                }
                let mut size = 0usize;
                let mut buf = vec![0u8; state_bytes.len()];
                let b = match f {
                    "fmi2SetFMUstate" => (lib.set_fmu_state)(c, st),
                    "fmi2SerializedFMUstateSize" => {
                        (lib.serialized_fmu_state_size)(c, st, &mut size)
                    }
                    "fmi2SerializeFMUstate" => {
                        (lib.serialize_fmu_state)(c, st, buf.as_mut_ptr() as *mut c_char, buf.len())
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
            "fmi2GetDirectionalDerivative" => {
                (lib.get_directional_derivative)(c, null(), 0, null(), 0, null(), null_mut())
            }
            "fmi2SetRealInputDerivatives" => {
                (lib.set_real_input_derivatives)(c, null(), 0, null(), null())
            }
            "fmi2GetRealOutputDerivatives" => {
                (lib.get_real_output_derivatives)(c, null(), 0, null(), null_mut())
            }
            "fmi2DoStep" => (lib.do_step)(c, 0.0, 0.05, 1),
            "fmi2CancelStep" => (lib.cancel_step)(c),
            "fmi2GetStatus" => (lib.get_status)(c, 0, i.as_mut_ptr()),
            "fmi2GetRealStatus" => (lib.get_real_status)(c, 2, r.as_mut_ptr()),
            "fmi2GetIntegerStatus" => (lib.get_integer_status)(c, 0, i.as_mut_ptr()),
            "fmi2GetBooleanStatus" => (lib.get_boolean_status)(c, 3, i.as_mut_ptr()),
            "fmi2GetStringStatus" => (lib.get_string_status)(c, 1, &mut s),
            other => panic!("no call for {other}"),
        }
    }
}

#[test]
fn every_function_in_every_state() {
    let task = small_task();
    let fmu = unpacked(&task, "fmu_contract_states");
    let lib = library(&fmu);
    let state_bytes = {
        let mut s = in_state(&lib, &fmu, S::StepComplete);
        s.serialize_state().unwrap()
    };
    let stateful: Vec<&str> = FMI2_FUNCTIONS
        .iter()
        .copied()
        .filter(|f| {
            !matches!(
                *f,
                "fmi2GetTypesPlatform" | "fmi2GetVersion" | "fmi2Instantiate" | "fmi2FreeInstance"
            )
        })
        .collect();
    assert_eq!(stateful.len(), 30);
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
                        log.iter().any(|l| l.message.contains("not supported")),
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
                // The refusal is an fmi2Error: the instance is now in the error state, from
                // which fmi2Reset recovers.
                assert!(sl.do_step(0.0, 0.05).is_err());
                sl.reset().unwrap();
                sl.initialize(0.0).unwrap();
                sl.do_step(0.0, 0.05).unwrap();
            }
            checked += 1;
        }
    }
    assert_eq!(checked, 150);
    unsafe {
        let p = std::ffi::CStr::from_ptr((lib.get_types_platform)());
        assert_eq!(p.to_str().unwrap(), "default");
        let v = std::ffi::CStr::from_ptr((lib.get_version)());
        assert_eq!(v.to_str().unwrap(), "2.0");
    }
}

#[test]
fn null_pointers_and_unknown_value_references_are_refused() {
    let task = small_task();
    let fmu = unpacked(&task, "fmu_contract_nulls");
    let lib = library(&fmu);
    unsafe {
        // No instance at all: nothing to log to, the status says it.
        assert_eq!((lib.do_step)(null_mut(), 0.0, 0.05, 1), ERROR);
        assert_eq!((lib.get_real)(null_mut(), null(), 0, null_mut()), ERROR);
        let mut not_an_instance = [0u64; 16];
        let bogus = not_an_instance.as_mut_ptr() as *mut c_void;
        assert_eq!((lib.reset)(bogus), ERROR);
        (lib.free_instance)(null_mut());
        (lib.free_instance)(bogus);
    }
    type Case = (&'static str, fn(&Slave) -> c_int, &'static str);
    let cases: [Case; 10] = [
        (
            "null vr",
            |s| unsafe { (s.lib.get_real)(s.component, null(), 1, [0.0].as_mut_ptr()) },
            "null pointer",
        ),
        (
            "null value",
            |s| unsafe { (s.lib.get_real)(s.component, [0].as_ptr(), 1, null_mut()) },
            "null pointer",
        ),
        (
            "unknown Real",
            |s| unsafe { (s.lib.get_real)(s.component, [9999].as_ptr(), 1, [0.0].as_mut_ptr()) },
            "unknown Real value reference 9999",
        ),
        (
            "Integer vr as Real",
            |s| unsafe {
                (s.lib.get_real)(s.component, [v::METHOD].as_ptr(), 1, [0.0].as_mut_ptr())
            },
            "unknown Real",
        ),
        (
            "string vr",
            |s| unsafe { (s.lib.get_string)(s.component, [0].as_ptr(), 1, [null()].as_mut_ptr()) },
            "unknown String",
        ),
        (
            "set an output",
            |s| unsafe {
                (s.lib.set_real)(
                    s.component,
                    [v::Layout::new(5, 1).action(0)].as_ptr(),
                    1,
                    [0.5].as_ptr(),
                )
            },
            "cannot be set",
        ),
        (
            "set a fixed parameter after init",
            |s| unsafe { (s.lib.set_integer)(s.component, [v::SEED].as_ptr(), 1, [3].as_ptr()) },
            "cannot be set in state StepComplete",
        ),
        (
            "null FMUstate out",
            |s| unsafe { (s.lib.get_fmu_state)(s.component, null_mut()) },
            "null pointer",
        ),
        (
            "foreign FMUstate",
            |s| unsafe {
                let mut junk = [7u64; 8];
                (s.lib.set_fmu_state)(s.component, junk.as_mut_ptr() as *mut c_void)
            },
            "not a state of this FMU",
        ),
        (
            "bad step size",
            |s| unsafe { (s.lib.do_step)(s.component, 0.0, -1.0, 1) },
            "positive step",
        ),
    ];
    for (what, f, expect) in cases {
        let mut s = slave(&lib, &fmu);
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
    // Out-of-range parameters are refused before anything changes.
    let mut s = slave(&lib, &fmu);
    s.clear_log();
    let e = s.set_integer(&[v::METHOD], &[7]).unwrap_err().to_string();
    assert!(e.contains("outside [0, 3]"), "{e}");
    s.reset().unwrap();
    let e = s
        .set_real(&[v::EXPLORATION_STD], &[-0.5])
        .unwrap_err()
        .to_string();
    assert!(e.contains("outside"), "{e}");
}

#[test]
fn non_finite_inputs_are_refused_and_reset_recovers() {
    let task = small_task();
    let fmu = unpacked(&task, "fmu_contract_nan");
    let lib = library(&fmu);
    let mut s = slave(&lib, &fmu);
    s.initialize(0.0).unwrap();
    let action_vr = v::Layout::of(&task).action(0);
    let mut x = HANGING.to_vec();
    drive(&mut s, &mut x, 0, 5, 30);
    let mut before = [0.0; 1];
    s.get_real(&[action_vr], &mut before).unwrap();
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        s.clear_log();
        let obs = [0.0, 0.0, bad, -1.0, 0.0];
        let e = s.set_real(&[0, 1, 2, 3, 4], &obs).unwrap_err().to_string();
        assert!(e.contains("status 3"), "{e}");
        let log = s.log();
        assert!(
            log.iter()
                .any(|l| l.message.contains("observation.theta_dot")
                    && l.message.contains("not a finite number")),
            "{log:?}"
        );
        // No action was computed from it: the outputs are still the last step's, and no
        // step can be taken until the instance is reset.
        let mut after = [0.0; 1];
        s.get_real(&[action_vr], &mut after).unwrap();
        assert_eq!(after[0].to_bits(), before[0].to_bits());
        assert!(s.do_step(0.25, 0.05).is_err());
        s.reset().unwrap();
        s.initialize(0.0).unwrap();
        let mut y = HANGING.to_vec();
        drive(&mut s, &mut y, 0, 3, 30);
        s.get_real(&[action_vr], &mut before).unwrap();
        assert!(before[0].is_finite());
    }
}

#[test]
fn bad_instantiation_arguments_give_null_and_a_reason() {
    let task = small_task();
    let fmu = unpacked(&task, "fmu_contract_instantiate");
    let lib = library(&fmu);
    let uri = fmu.resource_uri();
    let e = Slave::instantiate(lib.clone(), "x", "{not-the-guid}", Some(&uri), true, false)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("does not match"), "{e}");
    let e = Slave::instantiate(lib.clone(), "x", &fmu.description.guid, None, true, false)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("fmuResourceLocation"), "{e}");
    let e = Slave::instantiate(
        lib.clone(),
        "x",
        &fmu.description.guid,
        Some("http://example.com/resources"),
        true,
        false,
    )
    .err()
    .unwrap()
    .to_string();
    assert!(e.contains("not a file: URI"), "{e}");
    unsafe {
        let guid = CString::new(fmu.description.guid.clone()).unwrap();
        let uri = CString::new(uri).unwrap();
        // Model Exchange is not offered; null functions cannot even be told why.
        let callbacks = CallbackFunctions {
            logger: None,
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: null_mut(),
        };
        let c = (lib.instantiate)(
            c"x".as_ptr(),
            0,
            guid.as_ptr(),
            uri.as_ptr(),
            &callbacks,
            0,
            0,
        );
        assert!(c.is_null());
        let c = (lib.instantiate)(c"x".as_ptr(), 1, guid.as_ptr(), uri.as_ptr(), null(), 0, 0);
        assert!(c.is_null());
        let c = (lib.instantiate)(null(), 1, guid.as_ptr(), uri.as_ptr(), &callbacks, 0, 0);
        assert!(c.is_null());
    }
}

#[test]
fn log_categories_are_honoured_and_percent_signs_survive_printf() {
    let task = small_task();
    let fmu = unpacked(&task, "fmu_contract_log");
    let lib = library(&fmu);
    let mut s = slave(&lib, &fmu);
    let names = [CString::new("log%sCategory%d").unwrap()];
    let ptrs: Vec<*const c_char> = names.iter().map(|n| n.as_ptr()).collect();
    let status = unsafe { (lib.set_debug_logging)(s.component, 1, 1, ptrs.as_ptr()) };
    assert_eq!(status, ERROR);
    let log = s.log();
    assert!(
        log.iter()
            .any(|l| l.message.contains("\"log%sCategory%d\"")),
        "the message must reach the logger intact through printf: {log:?}"
    );
    s.reset().unwrap();
    // loggingOn switched every category on; logFmiCalls can be switched off and on again.
    let calls = [CString::new("logFmiCalls").unwrap()];
    let ptrs: Vec<*const c_char> = calls.iter().map(|n| n.as_ptr()).collect();
    assert_eq!(
        unsafe { (lib.set_debug_logging)(s.component, 0, 1, ptrs.as_ptr()) },
        OK
    );
    s.clear_log();
    s.initialize(0.0).unwrap();
    assert!(s.log().iter().all(|l| l.category != "logFmiCalls"));
    assert_eq!(
        unsafe { (lib.set_debug_logging)(s.component, 1, 1, ptrs.as_ptr()) },
        OK
    );
    s.clear_log();
    drive(&mut s, &mut HANGING.to_vec(), 0, 1, 30);
    // Each call is logged with its arguments.
    let calls: Vec<String> = s
        .log()
        .iter()
        .filter(|l| l.category == "logFmiCalls")
        .map(|l| l.message.clone())
        .collect();
    assert!(
        calls
            .iter()
            .any(|m| m
                .starts_with("fmi2DoStep(currentCommunicationPoint=0, communicationStepSize=0.05")),
        "{calls:?}"
    );
    let set_obs = format!(
        "fmi2SetReal(vr=[0, 1, 2, 3, 4], nvr=5, value=[{:?}, ",
        HANGING[0]
    );
    assert!(calls.iter().any(|m| m.starts_with(&set_obs)), "{calls:?}");
    assert!(
        calls
            .iter()
            .any(|m| m.starts_with("fmi2GetReal(vr=[6, ") && m.ends_with("nvr=5)")),
        "{calls:?}"
    );
    // Episode ends are events.
    s.clear_log();
    drive(&mut s, &mut HANGING.to_vec(), 1, 29, 30);
    assert!(
        s.log()
            .iter()
            .any(|l| l.category == "logEvents" && l.message.contains("episode 1 ended")),
        "{:?}",
        s.log()
            .iter()
            .filter(|l| l.category == "logEvents")
            .collect::<Vec<_>>()
    );
}

#[test]
fn the_c_header_declares_what_the_library_exports() {
    let header = include_str!("../../include/limbic_fmi2.h");
    let declared: Vec<&str> = header
        .lines()
        .filter_map(|l| l.trim().strip_prefix("LIMBIC_FMI2_DECLARE("))
        .filter_map(|rest| rest.split(',').nth(1))
        .map(str::trim)
        .collect();
    let mut sorted_declared = declared.clone();
    sorted_declared.sort_unstable();
    let mut expected: Vec<&str> = FMI2_FUNCTIONS.to_vec();
    expected.sort_unstable();
    assert_eq!(sorted_declared, expected);
    // Every declared function resolves in the library (Fmi2Library::open requires each).
    let fmu = unpacked(&small_task(), "fmu_contract_header");
    let _ = library(&fmu);
    // The header's value references are the FMU's.
    let constants = [
        ("LIMBIC_VR_FIXED_BASE", v::FIXED_BASE),
        ("LIMBIC_VR_DECISION_TIME", v::DECISION_TIME),
        ("LIMBIC_VR_EMOTION", v::EMOTION),
        ("LIMBIC_VR_SPE", v::SPE),
        ("LIMBIC_VR_RPE", v::RPE),
        ("LIMBIC_VR_EPISODE_RETURN", v::EPISODE_RETURN),
        ("LIMBIC_VR_REWARD_LAST", v::REWARD_OUT),
        ("LIMBIC_VR_CRITIC_LOSS", v::CRITIC_LOSS),
        ("LIMBIC_VR_ERS", v::ERS),
        ("LIMBIC_VR_SPE_RAW", v::SPE_RAW),
        ("LIMBIC_VR_RPE_RAW", v::RPE_RAW),
        ("LIMBIC_VR_EXPLORATION_STD", v::EXPLORATION_STD),
        ("LIMBIC_VR_EMOTION_GAIN", v::EMOTION_GAIN),
        ("LIMBIC_VR_DECISION_BUDGET", v::DECISION_BUDGET),
        ("LIMBIC_VR_ERS_GAIN", v::ERS_GAIN),
        ("LIMBIC_VR_METHOD", v::METHOD),
        ("LIMBIC_VR_HORIZON", v::HORIZON),
        ("LIMBIC_VR_MAX_HORIZON", v::MAX_HORIZON),
        ("LIMBIC_VR_SEED", v::SEED),
        ("LIMBIC_VR_ILQR_HORIZON", v::ILQR_HORIZON),
        ("LIMBIC_VR_MAX_ITERATIONS_PER_DECISION", v::MAX_ITERATIONS),
        ("LIMBIC_VR_EMOTION_VARIANT", v::EMOTION_VARIANT),
        ("LIMBIC_VR_ACTION_DELAY", v::ACTION_DELAY),
        ("LIMBIC_VR_INPUT_POLICY", v::INPUT_POLICY),
        ("LIMBIC_VR_LEARNING_MODE", v::LEARNING_MODE),
        ("LIMBIC_VR_TAKEOVER_STEPS", v::TAKEOVER_STEPS),
        ("LIMBIC_VR_LEARN_EVERY_STEPS", v::LEARN_EVERY_STEPS),
        ("LIMBIC_VR_HORIZON_USED", v::HORIZON_USED),
        ("LIMBIC_VR_ITERATIONS", v::ITERATIONS),
        ("LIMBIC_VR_EPISODES", v::EPISODES),
        ("LIMBIC_VR_STEPS", v::STEPS),
        ("LIMBIC_VR_KEPT_OUT", v::KEPT_OUT),
        ("LIMBIC_VR_OUT_OF_RANGE", v::OUT_OF_RANGE),
        ("LIMBIC_VR_EPISODE_END", v::EPISODE_END),
        ("LIMBIC_VR_LEARNING", v::LEARNING),
        ("LIMBIC_VR_EXTERNAL_REWARD", v::EXTERNAL_REWARD),
    ];
    let in_header = header
        .lines()
        .filter(|l| l.trim().starts_with("LIMBIC_VR_") && l.contains(" = "))
        .count();
    assert_eq!(
        in_header,
        constants.len(),
        "every LIMBIC_VR_ constant is checked"
    );
    header_layout_macros_match();
    for (name, value) in constants {
        let line = header
            .lines()
            .find(|l| l.trim().starts_with(&format!("{name} =")))
            .unwrap_or_else(|| panic!("{name} missing"));
        let n: u32 = line
            .split('=')
            .nth(1)
            .unwrap()
            .trim()
            .trim_end_matches(',')
            .parse()
            .unwrap();
        assert_eq!(n, value, "{name}");
    }
}

/// The header's macros for the task-sized blocks give the references the FMU lays out: a C
/// program evaluates them for a few task sizes.
fn header_layout_macros_match() {
    let dir = std::env::temp_dir().join(format!("limbic-header-layout-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let source = dir.join("layout.c");
    std::fs::write(
        &source,
        r#"#include <stdio.h>
#include "limbic_fmi2.h"
int main(void) {
    const int sizes[3][2] = {{5, 1}, {21, 6}, {1024, 1024}};
    for (int k = 0; k < 3; k++) {
        int n = sizes[k][0], m = sizes[k][1];
        printf("%u %u %u %u\n", (unsigned)LIMBIC_VR_OBSERVATION(n - 1), (unsigned)LIMBIC_VR_REWARD(n),
               (unsigned)LIMBIC_VR_ACTION(n, 0), (unsigned)LIMBIC_VR_ACTION(n, m - 1));
    }
    return 0;
}
"#,
    )
    .unwrap();
    let include = concat!(env!("CARGO_MANIFEST_DIR"), "/../include");
    let exe = dir.join("layout");
    let built = std::process::Command::new("gcc")
        .args(["-std=c99", "-Wall", "-Werror", "-I", include, "-o"])
        .arg(&exe)
        .arg(&source)
        .status()
        .unwrap();
    assert!(built.success());
    let out = std::process::Command::new(&exe).output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    let expected: String = [(5, 1), (21, 6), (1024, 1024)]
        .iter()
        .map(|&(n, m)| {
            let l = v::Layout::new(n, m);
            format!(
                "{} {} {} {}\n",
                l.observation(n - 1),
                l.reward(),
                l.action(0),
                l.action(m - 1)
            )
        })
        .collect();
    assert_eq!(text, expected);
    assert!(v::Layout::new(1024, 1024).end() <= v::FIXED_BASE);
    let _ = std::fs::remove_dir_all(&dir);
}
