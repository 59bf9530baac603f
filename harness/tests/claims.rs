//! The verdicts on the paper's claims (`jobs::experiment::claims`) on hand-made rows whose
//! answers are plain: one emotion row better than MF and MB on every seed and far faster, one
//! level with MF and worse and slower than MB.

use limbic::agent::Method;
use limbic_harness::jobs::experiment::claims::{text, Claim, Verdict};
use limbic_harness::jobs::experiment::returns::{self, TaskName};
use limbic_harness::jobs::run::RunReport;
use serde_json::json;

/// One run per value: 12 episodes returning `ret` each (after a warm-up of −500), deciding in
/// `us` µs after the warm-up.
fn runs(returns: &[f64], us: &[f64]) -> Vec<RunReport> {
    returns
        .iter()
        .zip(us)
        .map(|(&ret, &us)| {
            let episodes: Vec<_> = (0..12)
                .map(|e| {
                    json!({
                        "index": e, "return": if e == 0 { -500.0 } else { ret }, "solved": false,
                        "longest_upright": 0, "mean_horizon": 1.0,
                        "decision_us_median": if e == 0 { 5.0 } else { us },
                        "decision_us_p99": us, "mean_ilqr_iterations": 0.0,
                        "learning_seconds": 0.0, "critic_loss": 0.0
                    })
                })
                .collect();
            serde_json::from_value(json!({
                "task": "cartpole", "method": "x", "horizon": 0, "seed": 0, "configuration": {},
                "first_solved_episode": null, "episodes": episodes, "seconds": 1.0
            }))
            .unwrap()
        })
        .collect()
}

#[test]
fn each_emotion_row_gets_a_verdict_on_each_claim_with_its_evidence() {
    let methods = [
        Method::Mb { horizon: 0 },
        Method::Mb { horizon: 6 },
        Method::Emotion,
        Method::Emotion,
    ];
    let per_row = [
        runs(&[-250.0, -240.0, -260.0, -255.0, -245.0], &[10.0; 5]),
        runs(
            &[-75.0, -70.0, -80.0, -72.0, -78.0],
            &[990.0, 1000.0, 1010.0, 1005.0, 995.0],
        ),
        runs(
            &[-58.0, -55.0, -60.0, -57.0, -59.0],
            &[12.0, 14.0, 16.0, 13.0, 15.0],
        ),
        runs(
            &[-260.0, -240.0, -250.0, -270.0, -230.0],
            &[1500.0, 1400.0, 1600.0, 1450.0, 1550.0],
        ),
    ];
    let task = TaskName {
        name: "cartpole",
        mb_horizon: 6,
    };
    let mut r = returns::summarise(task, "8", "caption", &methods, &per_row, 12);
    r.methods[3].method = "emotion-modulated (paper wiring)".into();

    let checks = returns::claims(&r);
    let verdicts: Vec<(&str, Claim, Verdict)> = checks
        .iter()
        .map(|c| (c.row.as_str(), c.claim, c.verdict))
        .collect();
    use Claim::*;
    use Verdict::*;
    let (limbic, paper) = ("emotion-modulated", "emotion-modulated (paper wiring)");
    assert_eq!(
        verdicts,
        vec![
            (limbic, LearnsFasterThanMf, Holds),
            (limbic, HigherRewardThanMb, Holds),
            (limbic, DecidesFasterThanMb, Holds),
            (paper, LearnsFasterThanMf, NotShown),
            (paper, HigherRewardThanMb, Reversed),
            (paper, DecidesFasterThanMb, Reversed),
        ]
    );
    // The evidence: −57.8 against −250.0 and −75.0; 14 µs against 1000 µs; the paper row's
    // −250 against MF's −250.
    let close = |a: f64, b: f64| assert!((a - b).abs() < 1e-9, "{a} against {b}");
    close(checks[0].difference, 192.2);
    close(checks[1].difference, 17.2);
    close(checks[2].difference, -986.0);
    close(checks[3].difference, 0.0);
    for c in &checks {
        assert!(c.interval_95.0 <= c.difference && c.difference <= c.interval_95.1);
        assert_eq!(c.n, (5, 5));
        assert!(c.welch_p.is_some() && c.mann_whitney_p.is_some());
    }
    // Every seed of the limbic row beats every seed of MB: the exact U test's smallest p.
    close(checks[1].mann_whitney_p.unwrap(), 2.0 / 252.0);

    let t = text(r.seeds, &checks);
    assert_eq!(t.matches("**holds**").count(), 3);
    assert_eq!(t.matches("**reversed**").count(), 2);
    assert!(
        t.contains("- emotion-modulated decides faster than MB (H = 6): decision median (µs) -986 [-992, -980]"),
        "{t}"
    );
    assert!(t.contains("(1.4% of its time)"), "{t}");
    assert!(!t.contains("p = 0.000"), "a small p reads as such: {t}");
    // The table carries the verdicts, so --summarise recomputes and --check holds them.
    assert!(returns::table(&r).ends_with(&t));
    // A figure without an emotion row makes no claim.
    let r7 = returns::summarise(task, "7", "caption", &methods[..2], &per_row[..2], 12);
    assert!(returns::claims(&r7).is_empty() && !returns::table(&r7).contains("claims"));
}

/// A row that holds its plans decides in a held step's time by the median but pays for every
/// solve in the mean: the two decision claims part, and each is judged on its own numbers.
#[test]
fn held_plans_pass_the_median_claim_and_fail_the_mean_one() {
    let with_means = |us: &[f64], means: &[f64]| -> Vec<RunReport> {
        runs(&[-60.0, -61.0, -59.0, -62.0, -58.0], us)
            .into_iter()
            .zip(means)
            .map(|(mut r, &m)| {
                for (k, e) in r.episodes.iter_mut().enumerate() {
                    e.decision_us_mean = Some(if k == 0 { 1e6 } else { m });
                }
                r
            })
            .collect()
    };
    let methods = [Method::Mb { horizon: 6 }, Method::Emotion];
    let per_row = [
        with_means(
            &[990.0, 1000.0, 1010.0, 1005.0, 995.0],
            &[1000.0, 1010.0, 990.0, 1005.0, 995.0],
        ),
        with_means(
            &[1.0, 1.2, 0.9, 1.1, 0.8],
            &[2500.0, 2400.0, 2600.0, 2450.0, 2550.0],
        ),
    ];
    let task = TaskName {
        name: "jaco",
        mb_horizon: 6,
    };
    let r = returns::summarise(task, "12", "caption", &methods, &per_row, 12);
    assert_eq!(r.methods[1].decision_us_mean_per_seed.len(), 5);
    let checks = returns::claims(&r);
    let verdict = |claim| checks.iter().find(|c| c.claim == claim).map(|c| c.verdict);
    assert_eq!(verdict(Claim::DecidesFasterThanMb), Some(Verdict::Holds));
    assert_eq!(verdict(Claim::CheaperInAllThanMb), Some(Verdict::Reversed));
    let mean = checks
        .iter()
        .find(|c| c.claim == Claim::CheaperInAllThanMb)
        .unwrap();
    assert!(
        (mean.difference - 1500.0).abs() < 1e-9,
        "{}",
        mean.difference
    );
    let t = text(r.seeds, &checks);
    assert!(
        t.contains("spends less time deciding than MB (H = 6): decision mean (µs) +1500"),
        "{t}"
    );
    assert!(t.contains("(250.0% of its time)"), "{t}");
}
