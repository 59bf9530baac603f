//! Stateful fuzzing of the controller FMU's FMI 2.0 surface (issue 16): random sequences of
//! every FMI 2.0 function with random arguments — null, freed and foreign pointers, unknown and
//! wrongly typed value references, NaN, ±Inf, huge and out-of-range values, serialised states
//! that are valid, bit-flipped, truncated or garbage — against a reference model of the
//! standard's state table written here, independently of the library's own.
//!
//! Checked after every call: the status is the one the table (and the model description's
//! ranges) allow; a refused call changes nothing the instance would serialise; no panic reached
//! the master (a panic would be `fmi2Fatal` and an "internal error" log line); after
//! `fmi2Reset` the instance serialises to the same bytes as a freshly instantiated one; a state
//! restored with `fmi2SetFMUstate` serialises to the bytes it was taken with.
//!
//! CI runs a seeded run (`fuzz_fmi_calls`, 1000 cases of up to 100 calls); the long run is
//! `FUZZ_CASES=5000 cargo test --release -p limbic-harness --test fuzz_fmi -- --ignored fuzz`
//! (results in docs/results.md).

mod common;
mod fmi_reference;
mod fmi_sut;

use common::{library, slave};
use fmi_reference::*;
use fmi_sut::*;
use proptest::test_runner::{Config, FileFailurePersistence, RngAlgorithm, RngSeed};
use proptest_state_machine::StateMachineTest;
use std::ffi::c_char;

struct FmiTest;

impl StateMachineTest for FmiTest {
    type SystemUnderTest = Sut;
    type Reference = Ref;

    fn init_test(_: &Ref) -> Sut {
        let (fmu, fresh) = fixture();
        let lib = library(fmu);
        Sut {
            slave: Some(slave(&lib, fmu)),
            lib,
            fmu,
            states: Vec::new(),
            serialized: Vec::new(),
            freed_instance: None,
            fresh,
            s: S::Instantiated,
        }
    }

    fn apply(mut sut: Sut, after: &Ref, t: T) -> Sut {
        let refused = after.expect == ERROR;
        let snapshot = refused.then(|| sut.snapshot());
        sut.slave.as_ref().unwrap().clear_log();
        let status = sut.call(&t);
        cover(sut.s, &t, status);
        sut.s = after.s;
        let log = sut.slave.as_ref().unwrap().log();
        assert!(
            !log.iter().any(|l| l.message.contains("internal error")),
            "{t:?}: a panic reached the FMI layer: {log:?}"
        );
        assert_eq!(status, after.expect, "{t:?}: status; log {log:?}");
        if let Some(snapshot) = snapshot {
            assert!(
                sut.snapshot() == snapshot,
                "{t:?}: a refused call changed the instance"
            );
        }
        if after.reset {
            assert!(
                sut.snapshot() == sut.fresh,
                "after fmi2Reset the instance is not a fresh one"
            );
        }
        if let (Some(i), T::SetState(_)) = (after.restored, &t) {
            let p = sut.states[i].0;
            let (lib, c) = (sut.lib.clone(), sut.c());
            let mut size = 0usize;
            // SAFETY: `p` is a live state of this test; the buffer has `size` bytes.
            let taken = unsafe {
                assert_eq!((lib.serialized_fmu_state_size)(c, p, &mut size), OK);
                let mut buf = vec![0u8; size];
                assert_eq!(
                    (lib.serialize_fmu_state)(c, p, buf.as_mut_ptr() as *mut c_char, size),
                    OK
                );
                buf
            };
            assert!(
                sut.snapshot() == taken,
                "a restored state does not serialise as taken"
            );
        }
        sut
    }

    fn check_invariants(sut: &Sut, r: &Ref) {
        assert_eq!(sut.states.len(), r.states.len(), "states taken");
        assert_eq!(sut.serialized.len(), r.serialized, "states serialised");
        for (k, (&(_, alive), &(ref_alive, _))) in sut.states.iter().zip(&r.states).enumerate() {
            assert_eq!(alive, ref_alive, "state {k} alive");
        }
    }

    fn teardown(mut sut: Sut) {
        let (lib, c) = (sut.lib.clone(), sut.c());
        for (p, alive) in &mut sut.states {
            if *alive {
                // SAFETY: a live state of this test, freed once.
                unsafe { (lib.free_fmu_state)(c, p) };
            }
        }
    }
}

fn config(cases: u32) -> Config {
    Config {
        cases,
        failure_persistence: Some(Box::new(FileFailurePersistence::Off)),
        rng_algorithm: RngAlgorithm::ChaCha,
        rng_seed: RngSeed::Fixed(seed()),
        ..Config::default()
    }
}

/// `FUZZ_SEED` (default 1): the seed of the case generator.
fn seed() -> u64 {
    std::env::var("FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1)
}

/// `FUZZ_CASES` for the long run (default 2000).
fn long_cases() -> u32 {
    std::env::var("FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(2000)
}

proptest_state_machine::prop_state_machine! {
    #![proptest_config(config(1000))]
    fn fuzz_fmi_calls_seeded(sequential 1..100 => FmiTest);
}

/// The seeded run, then its coverage.
#[test]
fn fuzz_fmi_calls() {
    fuzz_fmi_calls_seeded();
    report_coverage();
}

proptest_state_machine::prop_state_machine! {
    #![proptest_config(config(long_cases()))]
    fn fuzz_fmi_calls_long_run(sequential 1..120 => FmiTest);
}

#[test]
#[ignore = "the long fuzz run: FUZZ_CASES=5000 cargo test --release -p limbic-harness --test fuzz_fmi -- --ignored fuzz"]
fn fuzz_fmi_calls_long() {
    fuzz_fmi_calls_long_run();
    report_coverage();
}
