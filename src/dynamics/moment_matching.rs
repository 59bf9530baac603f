//! Eq (2): the ensemble's particle predictions, each a Gaussian N(μ_p, diag σ_p²), are
//! approximated by one Gaussian N(μ̄, diag σ̄²) with the mixture's first two moments:
//!
//!   μ̄ = 1/(N·M) Σ_n Σ_m μ_{n,m},   σ̄² = 1/(N·M) Σ_n Σ_m (μ²_{n,m} + σ²_{n,m}) − μ̄².
//!
//! Every member receives the same number M of particles, so the paper's double average is a
//! plain average over all particles.

/// `means`, `vars`: `n_particles` vectors of length `dim`, one after another.
pub fn moment_match(
    means: &[f64],
    vars: &[f64],
    dim: usize,
    mean_out: &mut [f64],
    var_out: &mut [f64],
) {
    assert_eq!(means.len(), vars.len());
    assert!(dim > 0 && means.len().is_multiple_of(dim) && !means.is_empty());
    let n = (means.len() / dim) as f64;
    mean_out[..dim].fill(0.0);
    var_out[..dim].fill(0.0);
    for (mu, var) in means.chunks_exact(dim).zip(vars.chunks_exact(dim)) {
        for d in 0..dim {
            mean_out[d] += mu[d];
            var_out[d] += mu[d] * mu[d] + var[d];
        }
    }
    for d in 0..dim {
        mean_out[d] /= n;
        // The subtraction can dip below zero by rounding when all particles agree.
        var_out[d] = (var_out[d] / n - mean_out[d] * mean_out[d]).max(0.0);
    }
}

/// The same moments computed the numerically careful way (mean first, then the law of total
/// variance about it); used by tests as a second computation and by callers who need accuracy
/// when the mean is large compared with the spread.
pub fn moment_match_two_pass(
    means: &[f64],
    vars: &[f64],
    dim: usize,
    mean_out: &mut [f64],
    var_out: &mut [f64],
) {
    let n = (means.len() / dim) as f64;
    mean_out[..dim].fill(0.0);
    var_out[..dim].fill(0.0);
    for mu in means.chunks_exact(dim) {
        mean_out.iter_mut().zip(mu).for_each(|(m, v)| *m += v / n);
    }
    for (mu, var) in means.chunks_exact(dim).zip(vars.chunks_exact(dim)) {
        for d in 0..dim {
            var_out[d] += (var[d] + (mu[d] - mean_out[d]).powi(2)) / n;
        }
    }
}
