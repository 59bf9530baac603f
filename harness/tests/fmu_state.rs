//! The controller FMU's state: a serialised state restored into a fresh instance continues bit
//! for bit; truncated, corrupted or foreign bytes are refused with fmi2Error; and instances on
//! four threads are each identical to a single-threaded run.

mod common;

use common::*;
use limbic_controller_fmu::variables as v;

#[test]
fn serialised_state_restores_bit_for_bit_in_a_fresh_instance() {
    let task = small_task();
    let fmu = unpacked(&task, "fmu_state_round_trip");
    let lib = library(&fmu);
    let mut a = slave(&lib, &fmu);
    a.set_integer(&[v::SEED], &[11]).unwrap();
    a.initialize(0.0).unwrap();
    let mut x = HANGING.to_vec();
    // Two learned episodes and a half: weights, moments, buffer, warm start, amygdala.
    drive(&mut a, &mut x, 0, 75, 30);
    let bytes = a.serialize_state().unwrap();
    let x_saved = x.clone();
    let mut x2 = x.clone();
    let expected = drive(&mut a, &mut x, 75, 40, 30);

    let mut b = slave(&lib, &fmu);
    b.initialize(0.0).unwrap();
    b.restore_state(&bytes).unwrap();
    // Saving again right away gives the same bytes: nothing is lost or added on the way.
    assert!(
        b.serialize_state().unwrap() == bytes,
        "re-serialised state differs"
    );
    let got = drive(&mut b, &mut x2, 75, 40, 30);
    if let Some(i) = (0..got.len()).find(|&i| got[i] != expected[i]) {
        panic!(
            "the restored instance diverged at output {i} (step {}, slot {})",
            i / 7,
            i % 7
        );
    }

    // The same bytes, restored in an instance of another library load (as in a fresh process:
    // nothing in them points into memory).
    let lib2 = std::sync::Arc::new(
        limbic_harness::master::Fmi2Library::open(&fmu.library_path()).unwrap(),
    );
    // Restored before initialisation this time: the parameters come with the state.
    let mut c = slave(&lib2, &fmu);
    c.restore_state(&bytes).unwrap();
    c.initialize(0.0).unwrap();
    let mut x3 = x_saved;
    assert!(
        drive(&mut c, &mut x3, 75, 40, 30) == expected,
        "restored before init: diverged"
    );
}

#[test]
fn damaged_states_are_refused_and_the_instance_recovers() {
    let task = small_task();
    let fmu = unpacked(&task, "fmu_state_damaged");
    let lib = library(&fmu);
    let mut a = slave(&lib, &fmu);
    a.initialize(0.0).unwrap();
    let mut x = HANGING.to_vec();
    drive(&mut a, &mut x, 0, 35, 30);
    let bytes = a.serialize_state().unwrap();
    println!("serialised state: {} bytes", bytes.len());

    let mut flipped = bytes.clone();
    flipped[bytes.len() / 2] ^= 1;
    let cases: Vec<(&str, Vec<u8>)> = vec![
        ("empty", Vec::new()),
        ("truncated header", bytes[..10].to_vec()),
        ("truncated", bytes[..bytes.len() - 7].to_vec()),
        ("one bit flipped", flipped),
        ("garbage", vec![0xAB; 4096]),
    ];
    for (what, bad) in cases {
        let mut b = slave(&lib, &fmu);
        b.initialize(0.0).unwrap();
        b.clear_log();
        let e = b.restore_state(&bad).unwrap_err().to_string();
        assert!(e.contains("status 3"), "{what}: {e}");
        let log = b.log();
        assert!(
            log.iter()
                .any(|l| l.status == 3 && l.message.contains("FMU state refused")),
            "{what}: {log:?}"
        );
        // Usable again after fmi2Reset.
        b.reset().unwrap();
        b.initialize(0.0).unwrap();
        let mut y = HANGING.to_vec();
        drive(&mut b, &mut y, 0, 3, 30);
    }

    // A state of an FMU for another task (here: other network sizes) is refused by its GUID.
    let mut other_task = small_task();
    other_task.dynamics.hidden = vec![24, 25];
    let other = unpacked(&other_task, "fmu_state_other");
    let lib_other = library(&other);
    let mut o = slave(&lib_other, &other);
    o.initialize(0.0).unwrap();
    let e = o.restore_state(&bytes).unwrap_err().to_string();
    assert!(e.contains("belongs to FMU"), "{e}");
}

#[test]
fn four_threads_each_match_the_single_threaded_run() {
    let task = small_task();
    let fmu = unpacked(&task, "fmu_threads");
    let lib = library(&fmu);
    let run = |seed: i32| {
        let mut s = slave(&lib, &fmu);
        s.set_integer(&[v::SEED], &[seed]).unwrap();
        s.initialize(0.0).unwrap();
        let mut x = HANGING.to_vec();
        drive(&mut s, &mut x, 0, 70, 30)
    };
    let reference: Vec<Vec<u64>> = (0..4).map(run).collect();
    let threaded: Vec<Vec<u64>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..4).map(|seed| scope.spawn(move || run(seed))).collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(threaded, reference);
    assert_ne!(
        reference[0], reference[1],
        "different seeds must give different runs"
    );
}

/// An FMU packaged with a saved state in resources/ starts from it (and returns to it on
/// fmi2Reset): what it learned travels inside the .fmu.
#[test]
fn an_fmu_built_with_a_state_starts_from_it() {
    let task = small_task();
    let fmu = unpacked(&task, "fmu_state_initial");
    let lib = library(&fmu);
    let mut a = slave(&lib, &fmu);
    a.set_integer(&[v::SEED], &[2]).unwrap();
    a.initialize(0.0).unwrap();
    let mut x = HANGING.to_vec();
    drive(&mut a, &mut x, 0, 60, 30);
    let bytes = a.serialize_state().unwrap();
    let expected = drive(&mut a, &mut x.clone(), 60, 10, 30);

    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fmu_state_initial2");
    let _ = std::fs::remove_dir_all(&dir);
    let library_path =
        limbic_harness::fmu_build::locate_library(limbic_harness::fmu_build::CONTROLLER_LIBRARY)
            .unwrap();
    let packed = limbic_harness::fmu_build::build_controller_fmu(
        &task,
        &library_path,
        &dir,
        Some(&bytes),
        None,
    )
    .unwrap();
    let pre = limbic_harness::master::unpack(&packed, &dir.join("unpacked")).unwrap();
    let lib2 = library(&pre);
    let mut b = slave(&lib2, &pre);
    b.initialize(0.0).unwrap();
    let mut episodes = [0];
    b.get_integer(&[v::EPISODES], &mut episodes).unwrap();
    assert_eq!(episodes[0], 2, "the packaged state's two episodes");
    assert!(drive(&mut b, &mut x.clone(), 60, 10, 30) == expected);
    b.reset().unwrap();
    b.initialize(0.0).unwrap();
    assert!(
        drive(&mut b, &mut x, 60, 10, 30) == expected,
        "fmi2Reset returns to it"
    );
}
