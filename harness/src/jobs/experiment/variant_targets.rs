//! The generality targets of "an emotion that knows when its habit is not good enough"
//! (issue 23), counted per emotion-modulated row over a variants figure: on how many variants
//! every seed solves within the run, the median first solve is at most the reference's + 2
//! episodes, the mean return over episodes 11 to the end is at least the reference's (within
//! 5% of its magnitude), and the median decision takes at most 20% of the reference's. The
//! reference is each variant's MB row with the task's horizon (six-step MB on the cart-pole).
//! A fifth column asks the same of the mean decision: a row that holds its plans between
//! solves meets the median target with held steps, and only the mean says what it pays in all.
//! Written under the variants table, so `--summarise` recomputes it from the data file.

use super::returns::{ExperimentReport, MethodSummary};
use limbic::agent::Method;

/// A variant's name and its rows' summary: what the targets read of a variants figure.
pub type NamedVariant<'a> = (&'a str, &'a ExperimentReport);

/// Episodes a median first solve may trail the reference's by.
pub const FIRST_SOLVED_SLACK: f64 = 2.0;
/// The fraction of the reference's return magnitude a mean return may fall short by.
pub const RETURN_SLACK: f64 = 0.05;
/// The largest median decision time, as a fraction of the reference's.
pub const DECISION_FRACTION: f64 = 0.2;

/// The median of the first solved episodes over seeds, an unsolved seed counting as later
/// than any episode (None when half or more never solved).
pub fn median_first_solved(m: &MethodSummary) -> Option<f64> {
    let mut v: Vec<f64> = m
        .first_solved
        .iter()
        .map(|e| e.map_or(f64::INFINITY, |e| e as f64))
        .collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    let median = if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    };
    median.is_finite().then_some(median)
}

/// One criterion's outcome over the variants: the variants that miss it.
#[derive(Debug, Clone, PartialEq)]
pub struct Tally {
    pub met: usize,
    pub missed: Vec<String>,
}

/// An emotion-modulated row's tallies.
#[derive(Debug, Clone, PartialEq)]
pub struct RowTargets {
    pub row: String,
    pub every_seed_solves: Tally,
    pub first_solved: Tally,
    pub mean_return: Tally,
    pub decision: Tally,
    /// Over the variants where both rows report a mean decision.
    pub mean_decision: Tally,
}

/// The four criteria for one row of one variant against that variant's reference.
pub fn meets(m: &MethodSummary, reference: &MethodSummary) -> [bool; 4] {
    let every_seed = !m.first_solved.is_empty() && m.first_solved.iter().all(Option::is_some);
    // A reference that never solves by its median leaves no bound to trail.
    let first = match (median_first_solved(m), median_first_solved(reference)) {
        (_, None) => true,
        (None, Some(_)) => false,
        (Some(e), Some(r)) => e <= r + FIRST_SOLVED_SLACK,
    };
    let (e, r) = (m.return_from_11_mean, reference.return_from_11_mean);
    let mean_return = e >= r - RETURN_SLACK * r.abs();
    let decision = m.decision_us_median <= DECISION_FRACTION * reference.decision_us_median;
    [every_seed, first, mean_return, decision]
}

/// The mean decision against [`DECISION_FRACTION`] of the reference's (None when either
/// report lacks a mean).
pub fn meets_in_mean(m: &MethodSummary, reference: &MethodSummary) -> Option<bool> {
    Some(m.decision_us_mean? <= DECISION_FRACTION * reference.decision_us_mean?)
}

fn reference_of(v: &ExperimentReport) -> Option<&MethodSummary> {
    let label = v.reference.as_deref()?;
    v.methods.iter().find(|m| m.method == label)
}

/// Per emotion-modulated row (by label, in the first variant's order), over the variants that
/// have both it and a reference.
pub fn tally(variants: &[NamedVariant]) -> Vec<RowTargets> {
    let Some((_, first)) = variants.first() else {
        return Vec::new();
    };
    let labels = first
        .methods
        .iter()
        .filter(|m| m.kind == Method::Emotion)
        .map(|m| m.method.clone());
    labels
        .map(|label| {
            let empty = || Tally {
                met: 0,
                missed: Vec::new(),
            };
            let mut t = RowTargets {
                row: label.clone(),
                every_seed_solves: empty(),
                first_solved: empty(),
                mean_return: empty(),
                decision: empty(),
                mean_decision: empty(),
            };
            for &(name, summary) in variants {
                let Some(reference) = reference_of(summary) else {
                    continue;
                };
                let Some(m) = summary.methods.iter().find(|m| m.method == label) else {
                    continue;
                };
                let outcomes = meets(m, reference);
                let tallies = [
                    &mut t.every_seed_solves,
                    &mut t.first_solved,
                    &mut t.mean_return,
                    &mut t.decision,
                ];
                for (tally, ok) in tallies.into_iter().zip(outcomes) {
                    count(tally, ok, name);
                }
                if let Some(ok) = meets_in_mean(m, reference) {
                    count(&mut t.mean_decision, ok, name);
                }
            }
            t
        })
        .collect()
}

fn count(tally: &mut Tally, ok: bool, variant: &str) {
    if ok {
        tally.met += 1;
    } else {
        tally.missed.push(variant.to_string());
    }
}

fn cell(t: &Tally) -> String {
    let n = t.met + t.missed.len();
    if t.missed.is_empty() {
        format!("{} of {n}", t.met)
    } else {
        format!("{} of {n} (not: {})", t.met, t.missed.join(", "))
    }
}

/// The Markdown table of [`tally`] for runs of `episodes` episodes, headed by what each
/// column asks.
pub fn table(variants: &[NamedVariant], episodes: usize) -> String {
    let rows = tally(variants);
    if rows.is_empty() {
        return String::new();
    }
    let reference = variants
        .first()
        .and_then(|(_, v)| v.reference.clone())
        .unwrap_or_else(|| "the reference".into());
    let mut s = format!(
        "Targets per emotion-modulated row, counted over variants (against {reference}):\n\n\
         | row | every seed solves within {} episodes | median first solved ≤ {reference}'s + {} | \
         mean return 11–{} ≥ {reference}'s (within {:.0}%) | median decision ≤ {:.0}% of {reference}'s | \
         mean decision ≤ {:.0}% of {reference}'s |\n\
         |---|---|---|---|---|---|\n",
        episodes,
        FIRST_SOLVED_SLACK,
        episodes,
        RETURN_SLACK * 100.0,
        DECISION_FRACTION * 100.0,
        DECISION_FRACTION * 100.0,
    );
    for t in &rows {
        s += &format!(
            "| {} | {} | {} | {} | {} | {} |\n",
            t.row,
            cell(&t.every_seed_solves),
            cell(&t.first_solved),
            cell(&t.mean_return),
            cell(&t.decision),
            cell(&t.mean_decision)
        );
    }
    s
}
