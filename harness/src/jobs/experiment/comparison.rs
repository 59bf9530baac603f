//! Each row of a returns table against the reference row (MB with the task's `mb_horizon`:
//! H = 6 on the cart-pole, 4 on the Jaco arm), over seeds: the spread of a per-seed quantity
//! and two-sided tests of the difference ([`super::statistics`]).

use super::statistics::{
    bootstrap_mean_interval, mann_whitney_u, mean_and_sample_std, welch_t, TestOutcome,
    BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED,
};
use limbic::agent::Method;
use serde::Serialize;

/// A per-seed quantity's mean, sample standard deviation and 95% bootstrap interval of the
/// mean.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct SeedSpread {
    pub mean: f64,
    pub sample_std: f64,
    pub interval_95: (f64, f64),
}

pub fn spread(per_seed: &[f64]) -> SeedSpread {
    let (mean, sample_std) = mean_and_sample_std(per_seed);
    SeedSpread {
        mean,
        sample_std,
        interval_95: bootstrap_mean_interval(per_seed, 0.95, BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED),
    }
}

/// A row's per-seed values against the reference row's.
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    /// The reference row's label.
    pub reference: String,
    /// This row's mean minus the reference's.
    pub difference: f64,
    /// None where the test is undefined (fewer than two seeds, or no spread).
    pub welch: Option<TestOutcome>,
    pub mann_whitney: Option<TestOutcome>,
}

pub fn compare(per_seed: &[f64], reference: &[f64], reference_label: &str) -> Comparison {
    Comparison {
        reference: reference_label.to_string(),
        difference: mean_and_sample_std(per_seed).0 - mean_and_sample_std(reference).0,
        welch: welch_t(per_seed, reference),
        mann_whitney: mann_whitney_u(per_seed, reference),
    }
}

/// A row of a table that can be compared with the reference row.
pub trait Compared {
    fn label(&self) -> &str;
    fn set_label(&mut self, label: String);
    /// The per-seed values tested.
    fn per_seed(&self) -> &[f64];
    fn set_comparison(&mut self, c: Comparison);
}

/// Compare every row but the reference (`methods`' MB with `mb_horizon`) with it; returns the
/// reference's label.
pub fn compare_rows<T: Compared>(
    rows: &mut [T],
    methods: &[Method],
    mb_horizon: usize,
) -> Option<String> {
    let k = reference_index(methods, mb_horizon)?;
    let (label, values) = (rows[k].label().to_string(), rows[k].per_seed().to_vec());
    for (i, row) in rows.iter_mut().enumerate() {
        if i != k {
            let c = compare(row.per_seed(), &values, &label);
            row.set_comparison(c);
        }
    }
    Some(label)
}

/// The reference row: the fixed-horizon MB of the task's `mb_horizon`, if the figure has it.
pub fn reference_index(methods: &[Method], mb_horizon: usize) -> Option<usize> {
    methods
        .iter()
        .position(|m| matches!(m, Method::Mb { horizon } if *horizon == mb_horizon && *horizon > 0))
}

impl SeedSpread {
    /// "[lo, hi]; sample std", for a table cell.
    pub fn cell(&self) -> String {
        format!("{}; {:.1}", self.interval_cell(), self.sample_std)
    }

    /// "[lo, hi]", for a table whose ± already gives the sample std.
    pub fn interval_cell(&self) -> String {
        format!("[{:.1}, {:.1}]", self.interval_95.0, self.interval_95.1)
    }
}

/// "mean ± sample std" to `digits` decimals, or the mean alone where one seed leaves the
/// deviation undefined.
pub fn plus_minus(mean: f64, sample_std: f64, digits: usize) -> String {
    if sample_std.is_nan() {
        format!("{mean:.digits$}")
    } else {
        format!("{mean:.digits$} ± {sample_std:.digits$}")
    }
}

/// A row's comparison for a table cell: "+10.0: p = 0.012 (Welch), 0.029 (U), n = 5/5";
/// "reference" for the reference row itself; "—" when the table has no reference row.
pub fn cell(reference: Option<&str>, c: Option<&Comparison>) -> String {
    let Some(c) = c else {
        return if reference.is_some() {
            "reference"
        } else {
            "—"
        }
        .into();
    };
    let p = |t: Option<TestOutcome>| t.map_or("—".into(), |t| p_value(t.p_value));
    let n = c
        .mann_whitney
        .map_or(String::new(), |t| format!(", n = {}/{}", t.n.0, t.n.1));
    format!(
        "{:+.1}: p = {} (Welch), {} (U){n}",
        c.difference,
        p(c.welch),
        p(c.mann_whitney)
    )
}

/// A p-value for a table: three decimals, or two significant digits below 0.001 (so that a
/// small p never reads as 0).
pub fn p_value(p: f64) -> String {
    if p < 0.001 {
        format!("{p:.1e}")
    } else {
        format!("{p:.3}")
    }
}

/// Give summarised rows the labels of the rows they summarise (a summary labels a row by its
/// method; a wiring's row is the emotion-modulated method under a name of its own).
pub fn relabel<'a, T: Compared>(rows: &mut [T], labels: impl IntoIterator<Item = &'a String>) {
    for (row, label) in rows.iter_mut().zip(labels) {
        row.set_label(label.clone());
    }
}
