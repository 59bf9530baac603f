//! Holds `limbic::NUMERICS_VERSION` to what the code computes: short seeded runs of MF, MB and
//! the emotion must give the fingerprints recorded for the version, so a change that alters a
//! seeded result fails here until the version is raised (and `limbic experiment` then reruns
//! the stored runs the old numerics made instead of reusing them).
//!
//! Also the common random numbers the version 1 change brought: every method starts a seed with
//! the same networks and the same warm-up episode.

use limbic::agent::Method;
use limbic_harness::jobs::experiment::figures::{figure_spec, task_with, FigureSpec};
use limbic_harness::jobs::run::{run, Backend, RunOptions, RunReport};
use limbic_harness::plant::plant_for;
use limbic_harness::tasks;
use std::path::PathBuf;

/// A machine class, the version its fingerprints were recorded at, and one per method.
type Record = (&'static str, u32, [(&'static str, u64); 4]);

/// Per class of machine ([`limbic::numerics_class`]: the f64 products run through faer,
/// whose kernels, and so the order of a sum's terms, follow the vector extensions) the version
/// its fingerprints were recorded at and, per method, FNV-1a over every episode's return, mean
/// horizon and critic loss bits (seed 4, three episodes of the cart-pole, the warm-up and two
/// learned ones, in process, with the task file's configuration; with two episodes MF's bits
/// did not yet depend on the actor's DPG step). Version 1's two-episode fingerprints were the
/// same on the AVX2 and the AVX-512 class; version 2's are recorded on AVX-512 only. A class
/// without a record here checks repeatability only.
///
/// The emotion runs twice: with the task file's wiring (`emotion`, which a change of the task
/// file's defaults changes without a change of the numerics: the reuse of stored runs compares
/// their configurations on its own) and with Fig. 8's wiring `limbic_no_probe`
/// (`emotion_no_probe`, the cart-pole's default until 2026-12-22, whose fingerprint was
/// recorded then as `emotion`): that one changes only with the numerics.
const RECORDS: [Record; 1] = [(
    "x86_64 avx2+fma, avx512f",
    2,
    [
        ("mf", 0xC7D5_0C14_7400_2689),
        ("mb_h2", 0x81C2_3DC7_A93F_1D88),
        ("emotion_no_probe", 0xE5AC_775D_8AA1_374D),
        ("emotion", 0xEC34_2BC4_33B2_430A),
    ],
)];

const SEED: u64 = 4;
const EPISODES: usize = 3;

fn run_method(method: Method, name: &str) -> RunReport {
    let mut task = tasks::load("cartpole").unwrap();
    if name == "emotion_no_probe" {
        // Fig. 8's wiring of that name: the task file's own settings for it, not a copy here.
        let FigureSpec::Returns { wirings, .. } = figure_spec(&task, "8").unwrap() else {
            panic!("the cart-pole's Fig. 8 is a returns figure");
        };
        let w = wirings
            .iter()
            .find(|w| w.name == "limbic_no_probe")
            .unwrap();
        task = task_with(&task, &w.set, &w.name).unwrap();
    }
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
        ("emotion_no_probe", Method::Emotion),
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

    let class = limbic::numerics_class();
    let Some((_, recorded_at, fingerprints)) = RECORDS.iter().find(|(c, _, _)| *c == class) else {
        // Repeatability still holds here, bit for bit; no bits are recorded for this class.
        let again = fingerprint(&run_method(Method::Emotion, "emotion-again"));
        assert_eq!(again, measured[3].1, "a repeat gave other numbers");
        println!("no fingerprints recorded for this {class}: not compared (record the above)");
        return;
    };
    assert_eq!(
        limbic::NUMERICS_VERSION,
        *recorded_at,
        "NUMERICS_VERSION was raised: record the fingerprints printed above for it"
    );
    for ((name, f), (_, expected)) in measured.iter().zip(fingerprints) {
        assert_eq!(
            *f, *expected,
            "{name}'s seeded numbers changed: raise limbic::NUMERICS_VERSION, say why in its \
             history, and record the fingerprints printed above"
        );
    }
}
