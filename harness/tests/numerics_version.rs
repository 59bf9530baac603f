//! Holds `limbic::NUMERICS_VERSION` to what the code computes: short seeded runs of MF, MB and
//! the emotion must give the fingerprints recorded for the version, so a change that alters a
//! seeded result fails here until the version is raised (and `limbic experiment` then reruns
//! the stored runs the old numerics made instead of reusing them).
//!
//! Also the common random numbers the version 1 change brought: every method starts a seed with
//! the same networks and the same warm-up episode.

use limbic::agent::Method;
use limbic_harness::jobs::run::{run, Backend, RunOptions, RunReport};
use limbic_harness::plant::plant_for;
use limbic_harness::tasks;
use std::path::PathBuf;

/// The version the fingerprints below were recorded at.
const RECORDED_AT: u32 = 1;

/// The machines the fingerprints were recorded on: the f64 products run through faer, whose
/// kernels (and so the order of a sum's terms) depend on the vector extensions, so bits are
/// only comparable within one class.
const RECORDED_ON: &str = "x86_64 avx2+fma, no avx512f";

/// Per method: FNV-1a over every episode's return, mean horizon and critic loss bits (seed 4,
/// two episodes of the cart-pole, the warm-up and the first learned one, in process, with the
/// task file's configuration).
const FINGERPRINTS: [(&str, u64); 3] = [
    ("mf", 0x16EE_A1A9_C0BF_7575),
    ("mb_h2", 0x700C_EEB3_DC7B_0DE4),
    ("emotion", 0xFC29_D8CA_6998_CB17),
];

const SEED: u64 = 4;
const EPISODES: usize = 2;

fn machine_class() -> String {
    #[cfg(target_arch = "x86_64")]
    {
        let avx2 = std::arch::is_x86_feature_detected!("avx2")
            && std::arch::is_x86_feature_detected!("fma");
        let avx512 = std::arch::is_x86_feature_detected!("avx512f");
        format!(
            "x86_64 {}, {}",
            if avx2 { "avx2+fma" } else { "no avx2+fma" },
            if avx512 { "avx512f" } else { "no avx512f" }
        )
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        std::env::consts::ARCH.to_string()
    }
}

fn run_method(method: Method, name: &str) -> RunReport {
    let task = tasks::load("cartpole").unwrap();
    let mut plant = plant_for(task).unwrap();
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("numerics-{name}"));
    let options = RunOptions {
        method,
        episodes: EPISODES,
        seed: SEED,
        quiet: true,
        stop_when_solved: false,
        plant_change: None,
        backend: Backend::InProcess,
    };
    run(plant.as_mut(), &options, &out).unwrap()
}

fn fingerprint(report: &RunReport) -> u64 {
    let mut h = 0xCBF2_9CE4_8422_2325u64;
    for e in &report.episodes {
        for x in [e.total_reward, e.mean_horizon, e.critic_loss] {
            for b in x.to_bits().to_le_bytes() {
                h = (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01B3);
            }
        }
    }
    h
}

#[test]
fn seeded_runs_give_the_fingerprints_recorded_for_this_numerics_version() {
    let methods = [
        ("mf", Method::Mb { horizon: 0 }),
        ("mb_h2", Method::Mb { horizon: 2 }),
        ("emotion", Method::Emotion),
    ];
    let reports: Vec<RunReport> = methods.iter().map(|(n, m)| run_method(*m, n)).collect();
    let measured: Vec<(&str, u64)> = methods
        .iter()
        .zip(&reports)
        .map(|((n, _), r)| (*n, fingerprint(r)))
        .collect();
    for (name, f) in &measured {
        println!("(\"{name}\", 0x{f:016X}),");
    }

    // Common random numbers: the warm-up episode is the same for every method.
    let first: Vec<f64> = reports.iter().map(|r| r.episodes[0].total_reward).collect();
    assert!(
        first.iter().all(|r| r.to_bits() == first[0].to_bits()),
        "the methods' warm-up episodes differ for one seed: {first:?}"
    );
    assert!(reports
        .iter()
        .all(|r| r.made_by.numerics == limbic::NUMERICS_VERSION));

    let class = machine_class();
    if class != RECORDED_ON {
        // Repeatability still holds here, bit for bit; the recorded bits are another class's.
        let again = fingerprint(&run_method(Method::Emotion, "emotion-again"));
        assert_eq!(again, measured[2].1, "a repeat gave other numbers");
        println!("fingerprints recorded on {RECORDED_ON}, not on this {class}: not compared");
        return;
    }
    assert_eq!(
        limbic::NUMERICS_VERSION,
        RECORDED_AT,
        "NUMERICS_VERSION was raised: record the fingerprints printed above for it"
    );
    for ((name, f), (_, expected)) in measured.iter().zip(FINGERPRINTS) {
        assert_eq!(
            *f, expected,
            "{name}'s seeded numbers changed: raise limbic::NUMERICS_VERSION, say why in its \
             history, and record the fingerprints printed above"
        );
    }
}
