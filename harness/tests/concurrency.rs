//! Eight instances on eight threads (issue 16): each runs a fixed script of mixed calls —
//! steps with learning, get/set and serialised FMU states, reset, free and instantiate again,
//! a state carried into the new instance — and its outputs must equal the same script run
//! alone, bit for bit. The instances share one library (and its registry of live instances).

mod common;

use common::*;
use limbic_controller_fmu::variables as v;
use limbic_harness::master::{Fmi2Library, UnpackedFmu};
use std::sync::Arc;

/// The script for `seed`: the bits of every output it reads, in order.
fn script(lib: &Arc<Fmi2Library>, fmu: &UnpackedFmu, seed: i32) -> Vec<u64> {
    let mut bits = Vec::new();
    let mut s = slave(lib, fmu);
    s.set_integer(&[v::SEED], &[seed]).unwrap();
    s.initialize(0.0).unwrap();
    let mut x = HANGING.to_vec();
    // Learn over two episodes, then take a state.
    bits.extend(drive(&mut s, &mut x, 0, 60, 30));
    let saved = s.serialize_state().unwrap();
    bits.push(saved.len() as u64);
    let x_saved = x.clone();
    let ahead = drive(&mut s, &mut x, 60, 15, 30);
    bits.extend(&ahead);
    // Back to the state: the same 15 steps again.
    s.restore_state(&saved).unwrap();
    let mut x2 = x_saved.clone();
    let again = drive(&mut s, &mut x2, 60, 15, 30);
    assert_eq!(
        again, ahead,
        "seed {seed}: a restored state continues as before"
    );
    bits.extend(again);
    // Reset: a fresh start from the task's initial state.
    s.reset().unwrap();
    s.set_integer(&[v::SEED], &[seed]).unwrap();
    s.initialize(0.0).unwrap();
    bits.extend(drive(&mut s, &mut HANGING.to_vec(), 0, 20, 30));
    // Free it, instantiate another and carry the saved state over.
    drop(s);
    let mut t = slave(lib, fmu);
    t.initialize(0.0).unwrap();
    t.restore_state(&saved).unwrap();
    let carried = drive(&mut t, &mut x_saved.clone(), 60, 15, 30);
    assert_eq!(carried, ahead, "seed {seed}: the state in a new instance");
    bits.extend(carried);
    bits
}

#[test]
fn eight_threads_of_mixed_calls_each_match_their_single_threaded_run() {
    let task = small_task();
    let fmu = unpacked(&task, "concurrency");
    let lib = library(&fmu);
    let reference: Vec<Vec<u64>> = (0..8).map(|seed| script(&lib, &fmu, seed)).collect();
    let threaded: Vec<Vec<u64>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..8)
            .map(|seed| {
                let (lib, fmu) = (&lib, &fmu);
                scope.spawn(move || script(lib, fmu, seed))
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (seed, (a, b)) in threaded.iter().zip(&reference).enumerate() {
        assert_eq!(a, b, "seed {seed}");
    }
    assert_ne!(reference[0], reference[1], "seeds differ");
}
