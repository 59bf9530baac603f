//! The paper's claims for its learning figures (Figs. 8 and 12, §V: the emotion-modulated
//! method "reaches a higher reward value with less time", learns more efficiently than MF, and
//! decides faster than planning at a fixed horizon), checked for every emotion-modulated row of
//! a returns figure — limbic's wiring and the paper's — against the MF row and the reference
//! row (MB with the task's `mb_horizon`), with the interval and the tests each verdict rests on.
//!
//! A claim **holds** when the 95% bootstrap interval of the difference of the per-seed means
//! lies wholly on the claimed side of zero and Welch's two-sided p is below 0.05; it is
//! **reversed** when the interval lies wholly on the other side; otherwise it is **not shown**
//! by these seeds. The verdicts are part of the figure's table (`<stem>.md`), so `limbic
//! experiment --summarise` recomputes them from the data file and `--check` holds the text that
//! quotes them to it.

use super::comparison::p_value;
use super::statistics::{
    bootstrap_difference_interval, mann_whitney_u, mean_and_sample_std, welch_t,
    BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED,
};
use limbic::agent::Method;
use serde::Serialize;

/// What is claimed of an emotion-modulated row.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum Claim {
    /// A higher mean return over episodes 11 to the end than MF: it learns sooner.
    LearnsFasterThanMf,
    /// A higher mean return over episodes 11 to the end than the reference MB row.
    HigherRewardThanMb,
    /// A lower per-seed median decision time than the reference MB row.
    DecidesFasterThanMb,
    /// A lower per-seed mean decision time than the reference MB row: what planning costs in
    /// all, which plans held between solves (a held step is the median) cannot hide.
    CheaperInAllThanMb,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum Verdict {
    Holds,
    NotShown,
    Reversed,
}

/// One claim of one row, with its evidence.
#[derive(Debug, Clone, Serialize)]
pub struct ClaimCheck {
    pub row: String,
    pub claim: Claim,
    /// The row it is compared with.
    pub against: String,
    /// Mean of the row's per-seed values minus the other row's.
    pub difference: f64,
    /// The other row's mean (for the ratio a decision time is quoted with).
    pub against_mean: f64,
    pub interval_95: (f64, f64),
    pub welch_p: Option<f64>,
    pub mann_whitney_p: Option<f64>,
    pub n: (usize, usize),
    pub verdict: Verdict,
}

/// What the claims read of a returns table's row.
pub struct Row<'a> {
    pub label: &'a str,
    pub kind: Method,
    /// Per seed: the mean return over episodes 11 to the end, the median decision time (µs)
    /// and the mean decision time (µs; empty where the reports predate it).
    pub returns: &'a [f64],
    pub decisions: &'a [f64],
    pub decision_means: &'a [f64],
}

/// Every claim the figure's rows allow: nothing without an emotion-modulated row, the MF claim
/// only with an MF row, the MB claims only with the `reference` row.
pub fn check(rows: &[Row], reference: Option<&str>) -> Vec<ClaimCheck> {
    let mf = rows.iter().find(|m| m.kind == Method::Mb { horizon: 0 });
    let reference = reference.and_then(|label| rows.iter().find(|m| m.label == label));
    let mut checks = Vec::new();
    for row in rows.iter().filter(|m| m.kind == Method::Emotion) {
        if let Some(mf) = mf {
            checks.push(one(row, mf, Claim::LearnsFasterThanMf));
        }
        if let Some(mb) = reference {
            checks.push(one(row, mb, Claim::HigherRewardThanMb));
            checks.push(one(row, mb, Claim::DecidesFasterThanMb));
            if !row.decision_means.is_empty() && !mb.decision_means.is_empty() {
                checks.push(one(row, mb, Claim::CheaperInAllThanMb));
            }
        }
    }
    checks
}

/// `row` against `other` on the claim's quantity, in the claim's direction.
fn one(row: &Row, other: &Row, claim: Claim) -> ClaimCheck {
    // +1 where the claim is "more", −1 where it is "less".
    let (a, b, sign) = match claim {
        Claim::LearnsFasterThanMf | Claim::HigherRewardThanMb => (row.returns, other.returns, 1.0),
        Claim::DecidesFasterThanMb => (row.decisions, other.decisions, -1.0),
        Claim::CheaperInAllThanMb => (row.decision_means, other.decision_means, -1.0),
    };
    let interval = bootstrap_difference_interval(a, b, 0.95, BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED);
    let welch_p = welch_t(a, b).map(|t| t.p_value);
    let on_side = |x: f64| sign * x > 0.0;
    let verdict = if on_side(interval.0) && on_side(interval.1) && welch_p.is_some_and(|p| p < 0.05)
    {
        Verdict::Holds
    } else if on_side(-interval.0) && on_side(-interval.1) {
        Verdict::Reversed
    } else {
        Verdict::NotShown
    };
    let against_mean = mean_and_sample_std(b).0;
    ClaimCheck {
        row: row.label.to_string(),
        claim,
        against: other.label.to_string(),
        difference: mean_and_sample_std(a).0 - against_mean,
        against_mean,
        interval_95: interval,
        welch_p,
        mann_whitney_p: mann_whitney_u(a, b).map(|t| t.p_value),
        n: (a.len(), b.len()),
        verdict,
    }
}

/// The verdicts as a Markdown list (one line per claim) on `seeds` seeds, after the table.
pub fn text(seeds: usize, checks: &[ClaimCheck]) -> String {
    let p = |v: Option<f64>| v.map_or("—".to_string(), p_value);
    let mut s = format!(
        "The paper's claims, per emotion-modulated row ({} seeds; the 95% bootstrap interval of \
         the difference of the per-seed means, two-sided Welch and Mann–Whitney p):\n\n",
        seeds
    );
    for c in checks {
        let (what, unit, digits) = match c.claim {
            Claim::LearnsFasterThanMf => {
                ("learns faster than", "mean return over episodes 11–end", 1)
            }
            Claim::HigherRewardThanMb => ("earns more than", "mean return over episodes 11–end", 1),
            Claim::DecidesFasterThanMb => ("decides faster than", "decision median (µs)", 0),
            Claim::CheaperInAllThanMb => {
                ("spends less time deciding than", "decision mean (µs)", 0)
            }
        };
        let ratio = match c.claim {
            Claim::DecidesFasterThanMb | Claim::CheaperInAllThanMb => format!(
                " ({:.1}% of its time)",
                100.0 * (c.against_mean + c.difference) / c.against_mean
            ),
            _ => String::new(),
        };
        let verdict = match c.verdict {
            Verdict::Holds => "holds",
            Verdict::NotShown => "not shown",
            Verdict::Reversed => "reversed",
        };
        s += &format!(
            "- {} {what} {}: {unit} {:+.digits$} [{:+.digits$}, {:+.digits$}]{ratio}, p = {} \
             (Welch), {} (U), n = {}/{}: **{verdict}**\n",
            c.row,
            c.against,
            c.difference,
            c.interval_95.0,
            c.interval_95.1,
            p(c.welch_p),
            p(c.mann_whitney_p),
            c.n.0,
            c.n.1,
        );
    }
    s
}
