//! The probabilistic ensemble: eq (2) against brute Monte Carlo, the mean Jacobian against
//! finite differences, learning a known noise level, and bit-identical training per seed.

use limbic::dynamics::moment_matching::{moment_match, moment_match_two_pass};
use limbic::dynamics::{Ensemble, EnsembleConfig, ReplayBuffer, Sampling, TrainingConfig};
use limbic::nn::Activation;
use limbic::Rng;

fn config(members: usize, particles: usize, hidden: Vec<usize>, epochs: usize) -> EnsembleConfig {
    EnsembleConfig {
        members,
        particles,
        hidden,
        activation: Activation::Silu,
        log_var_bounds: [-12.0, 1.0],
        training: TrainingConfig {
            learning_rate: 2e-3,
            weight_decay: 0.0,
            batch_size: 32,
            epochs,
            holdout_fraction: 0.1,
            sampling: Sampling::Shuffle,
        },
    }
}

/// x′ = A x + B u + ε, ε ~ N(0, σ²I): a system whose noise level is known.
fn linear_system_data(rng: &mut Rng, n: usize, noise: f64) -> ReplayBuffer {
    let mut buf = ReplayBuffer::new(2, 1, n);
    for i in 0..n {
        let x = [rng.uniform_in(-1.0, 1.0), rng.uniform_in(-1.0, 1.0)];
        let u = [rng.uniform_in(-1.0, 1.0)];
        let next = [
            x[0] + 0.1 * x[1] + noise * rng.normal(),
            0.9 * x[1] - 0.2 * x[0] + 0.3 * u[0] + noise * rng.normal(),
        ];
        buf.push(&x, &u, 0.0, &next, i as u32).unwrap();
    }
    buf
}

#[test]
fn eq2_matches_brute_monte_carlo_of_the_mixture() {
    let mut rng = Rng::seed_from_u64(10);
    let (n_particles, dim) = (100, 3);
    let means: Vec<f64> = (0..n_particles * dim).map(|_| 2.0 * rng.normal()).collect();
    let vars: Vec<f64> = (0..n_particles * dim)
        .map(|_| 0.1 + rng.uniform())
        .collect();
    let (mut mu, mut var) = (vec![0.0; dim], vec![0.0; dim]);
    moment_match(&means, &vars, dim, &mut mu, &mut var);
    let (mut mu2, mut var2) = (vec![0.0; dim], vec![0.0; dim]);
    moment_match_two_pass(&means, &vars, dim, &mut mu2, &mut var2);
    for d in 0..dim {
        assert!((mu[d] - mu2[d]).abs() < 1e-12 && (var[d] - var2[d]).abs() < 1e-12);
    }
    // Brute force: pick a particle uniformly, then draw from its Gaussian.
    let k = 1_000_000;
    let (mut s1, mut s2) = (vec![0.0; dim], vec![0.0; dim]);
    for _ in 0..k {
        let p = rng.below(n_particles);
        for d in 0..dim {
            let v = means[p * dim + d] + vars[p * dim + d].sqrt() * rng.normal();
            s1[d] += v;
            s2[d] += v * v;
        }
    }
    for d in 0..dim {
        let mc_mean = s1[d] / k as f64;
        let mc_var = s2[d] / k as f64 - mc_mean * mc_mean;
        // Five standard errors of each estimate (fourth moment bounded by 3σ⁴ + spread).
        let se_mean = (var[d] / k as f64).sqrt();
        let se_var = var[d] * (3.0 / k as f64).sqrt();
        assert!(
            (mc_mean - mu[d]).abs() < 5.0 * se_mean,
            "dim {d}: mean {mc_mean} vs {}",
            mu[d]
        );
        assert!(
            (mc_var - var[d]).abs() < 5.0 * se_var,
            "dim {d}: var {mc_var} vs {}",
            var[d]
        );
    }
}

#[test]
fn propagation_matches_brute_monte_carlo_through_the_networks() {
    let mut rng = Rng::seed_from_u64(11);
    // Random (untrained) members disagree strongly: a demanding case for eq (2).
    let mut ens = Ensemble::new(config(5, 4000, vec![16, 16], 1), 2, 1, &mut rng);
    let mu = [0.3, -0.5];
    let var = [0.04, 0.09];
    let u = [0.7];
    let (mut m_eq2, mut v_eq2) = ([0.0; 2], [0.0; 2]);
    ens.propagate(&mu, &var, &u, &mut rng, &mut m_eq2, &mut v_eq2);
    // Brute force: x ~ p(x), member uniformly at random, x′ ~ that member's Gaussian.
    let k = 100_000;
    let (mut s1, mut s2) = ([0.0; 2], [0.0; 2]);
    let (mut pm, mut pv) = ([0.0; 2], [0.0; 2]);
    for _ in 0..k {
        let x = [
            mu[0] + var[0].sqrt() * rng.normal(),
            mu[1] + var[1].sqrt() * rng.normal(),
        ];
        let n = rng.below(5);
        ens.predict_member(n, &x, &u, 1, &mut pm, &mut pv);
        for d in 0..2 {
            let v = pm[d] + pv[d].sqrt() * rng.normal();
            s1[d] += v;
            s2[d] += v * v;
        }
    }
    for d in 0..2 {
        let mc_mean = s1[d] / k as f64;
        let mc_var = s2[d] / k as f64 - mc_mean * mc_mean;
        // Both estimates are random (20 000 particles against 100 000 draws).
        let se = (v_eq2[d] / 20_000.0).sqrt() + (v_eq2[d] / k as f64).sqrt();
        assert!(
            (mc_mean - m_eq2[d]).abs() < 5.0 * se,
            "dim {d}: {mc_mean} vs {}",
            m_eq2[d]
        );
        assert!(
            (mc_var / v_eq2[d] - 1.0).abs() < 0.05,
            "dim {d}: {mc_var} vs {}",
            v_eq2[d]
        );
    }
}

#[test]
fn mean_jacobian_matches_finite_differences_through_the_normalisation() {
    let mut rng = Rng::seed_from_u64(12);
    let data = linear_system_data(&mut rng, 400, 0.05);
    let mut ens = Ensemble::new(config(3, 1, vec![24, 24], 3), 2, 1, &mut rng);
    ens.train(&data, &mut rng, &mut |_| {}).unwrap();
    let (x, u) = ([0.2, -0.4], [0.5]);
    let (mut next, mut fx, mut fu) = ([0.0; 2], [0.0; 4], [0.0; 2]);
    ens.mean_jacobian(&x, &u, &mut next, &mut fx, &mut fu);
    let mean_of = |ens: &mut Ensemble, x: &[f64], u: &[f64]| {
        let (mut m, mut v) = ([0.0; 2], [0.0; 2]);
        ens.predict(x, u, &mut m, &mut v);
        m
    };
    let m0 = mean_of(&mut ens, &x, &u);
    for d in 0..2 {
        assert!((m0[d] - next[d]).abs() < 1e-12, "mean agrees with eq (2)");
    }
    let h = 1e-5;
    let (mut fd_x, mut fd_u) = ([0.0; 4], [0.0; 2]);
    for j in 0..3 {
        let (mut xp, mut xm, mut up, mut um) = (x, x, u, u);
        if j < 2 {
            xp[j] += h;
            xm[j] -= h;
        } else {
            up[0] += h;
            um[0] -= h;
        }
        let (p, m) = (mean_of(&mut ens, &xp, &up), mean_of(&mut ens, &xm, &um));
        for i in 0..2 {
            let g = (p[i] - m[i]) / (2.0 * h);
            if j < 2 {
                fd_x[j * 2 + i] = g;
            } else {
                fd_u[i] = g;
            }
        }
    }
    let rel = |a: &[f64], b: &[f64]| {
        let n: f64 = a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum();
        (n / b.iter().map(|y| y * y).sum::<f64>()).sqrt()
    };
    assert!(rel(&fx, &fd_x) < 1e-6, "f_x {fx:?} vs {fd_x:?}");
    assert!(rel(&fu, &fd_u) < 1e-6, "f_u {fu:?} vs {fd_u:?}");
}

#[test]
fn learns_the_dynamics_and_the_noise_level_of_a_known_system() {
    let mut rng = Rng::seed_from_u64(13);
    let noise = 0.05;
    let data = linear_system_data(&mut rng, 3000, noise);
    let mut ens = Ensemble::new(config(5, 20, vec![32, 32], 40), 2, 1, &mut rng);
    let summary = ens.train(&data, &mut rng, &mut |_| {}).unwrap();
    assert!(summary.epochs.last().unwrap().holdout_nll < summary.epochs[0].holdout_nll);
    let (x, u) = ([0.4, -0.3], [0.2]);
    let (mut m, mut v) = ([0.0; 2], [0.0; 2]);
    ens.predict(&x, &u, &mut m, &mut v);
    let truth = [x[0] + 0.1 * x[1], 0.9 * x[1] - 0.2 * x[0] + 0.3 * u[0]];
    for d in 0..2 {
        assert!(
            (m[d] - truth[d]).abs() < 0.02,
            "mean dim {d}: {} vs {}",
            m[d],
            truth[d]
        );
        let sd = v[d].sqrt();
        assert!(
            (sd / noise - 1.0).abs() < 0.25,
            "σ dim {d}: {sd} vs {noise}"
        );
    }
}

#[test]
fn same_seed_gives_bit_identical_weights() {
    let train = |seed: u64| {
        let mut rng = Rng::seed_from_u64(seed);
        let data = linear_system_data(&mut rng, 300, 0.05);
        let mut ens = Ensemble::new(config(2, 4, vec![16], 3), 2, 1, &mut rng);
        ens.train(&data, &mut rng, &mut |_| {}).unwrap();
        (0..2)
            .flat_map(|n| ens.member_parameters(n).to_vec())
            .map(f64::to_bits)
            .collect::<Vec<_>>()
    };
    assert_eq!(train(5), train(5));
    assert_ne!(train(5), train(6));
}
