//! Using the controller core as a library: learn a probabilistic ensemble of a damped
//! pendulum from random transitions, then predict with eq (2) and linearise the mean model.
//!
//! Run with `cargo run --release --example ensemble_quickstart`.

use limbic::dynamics::{Ensemble, EnsembleConfig, ReplayBuffer, Sampling, TrainingConfig};
use limbic::nn::Activation;
use limbic::Rng;

/// One 50 ms step of a damped pendulum [θ, θ̇] driven by a torque u, plus a little noise.
fn pendulum(x: [f64; 2], u: f64, rng: &mut Rng) -> [f64; 2] {
    let (dt, g_over_l, damping) = (0.05, 9.81, 0.1);
    let acc = -g_over_l * x[0].sin() - damping * x[1] + 2.0 * u;
    let omega = x[1] + dt * acc;
    [
        x[0] + dt * omega + 1e-3 * rng.normal(),
        omega + 1e-3 * rng.normal(),
    ]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut rng = Rng::seed_from_u64(0);
    let mut data = ReplayBuffer::new(2, 1, 5_000);
    for i in 0..5_000 {
        let x = [rng.uniform_in(-3.0, 3.0), rng.uniform_in(-6.0, 6.0)];
        let u = rng.uniform_in(-1.0, 1.0);
        data.push(&x, &[u], 0.0, &pendulum(x, u, &mut rng), i / 100)?;
    }

    let config = EnsembleConfig {
        members: 5,
        particles: 20,
        hidden: vec![64, 64],
        activation: Activation::Silu,
        log_var_bounds: [-14.0, 1.0],
        training: TrainingConfig {
            learning_rate: 2e-3,
            weight_decay: 0.0,
            batch_size: 64,
            epochs: 30,
            holdout_fraction: 0.1,
            sampling: Sampling::Shuffle,
        },
    };
    let mut model = Ensemble::new(config, 2, 1, &mut rng);
    model.train(&data, &mut rng, &mut |e| {
        if e.epoch % 10 == 0 {
            println!(
                "epoch {:>2}: held-out NLL {:.3}, MSE {:.2e}",
                e.epoch, e.holdout_nll, e.holdout_mse
            );
        }
    })?;

    let (x, u) = ([0.5, -1.0], [0.3]);
    let truth = pendulum(x, u[0], &mut Rng::seed_from_u64(1));
    let (mut mean, mut var) = ([0.0; 2], [0.0; 2]);
    model.predict(&x, &u, &mut mean, &mut var);
    println!(
        "x′ true ≈ {truth:.4?}, eq (2): mean {mean:.4?}, σ {:.1e}, {:.1e}",
        var[0].sqrt(),
        var[1].sqrt()
    );

    let (mut next, mut fx, mut fu) = ([0.0; 2], [0.0; 4], [0.0; 2]);
    model.mean_jacobian(&x, &u, &mut next, &mut fx, &mut fu);
    println!(
        "∂x′/∂x = [[{:.3}, {:.3}], [{:.3}, {:.3}]], ∂x′/∂u = [{:.3}, {:.3}]",
        fx[0], fx[2], fx[1], fx[3], fu[0], fu[1]
    );
    Ok(())
}
