//! `limbic-torch-bench [--device cpu|cuda] [--quick]`: the native backend against libtorch on
//! the cart-pole's ensemble (5 members [6, 200, 200, 10], f64), in one run, on one CPU thread
//! (or the named CUDA device for the tch side): forward of 5 × 20 particles, the ensemble-mean
//! Jacobian at one state, and one training epoch (2,000 transitions in batches of 64).

use limbic::dynamics::Ensemble;
use limbic::nn::{NativeNetwork, Network};
use limbic::task::TaskConfig;
use limbic::Rng;
use limbic_torch::graph::{self, EnsembleGraph, MlpGraph};
use limbic_torch::TorchMlp;
use std::time::Instant;

/// One training step of member `m` on a batch: (member, inputs, batch size, targets) → loss.
type TrainStep<'a> = dyn FnMut(usize, &[f64], usize, &[f64]) -> f64 + 'a;

fn median_seconds(reps: usize, mut f: impl FnMut()) -> f64 {
    f();
    let mut t: Vec<f64> = (0..reps)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_secs_f64()
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

/// A Gaussian negative log-likelihood on the members' [mean, log-variance] outputs against
/// fixed targets: the shape of eq (1), the same closure for both backends.
fn nll(targets: &[f64], d: usize) -> impl FnMut(&[f64], &mut [f64]) -> f64 + '_ {
    move |out: &[f64], grad: &mut [f64]| {
        let batch = out.len() / (2 * d);
        let mut l = 0.0;
        for s in 0..batch {
            for k in 0..d {
                let (mu, lv) = (out[s * 2 * d + k], out[s * 2 * d + d + k]);
                let e = mu - targets[(s * d + k) % targets.len()];
                let inv = (-lv).exp();
                l += 0.5 * (e * e * inv + lv);
                grad[s * 2 * d + k] = e * inv / batch as f64;
                grad[s * 2 * d + d + k] = 0.5 * (1.0 - e * e * inv) / batch as f64;
            }
        }
        l / batch as f64
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let quick = args.iter().any(|a| a == "--quick");
    let device_name = args
        .iter()
        .position(|a| a == "--device")
        .and_then(|i| args.get(i + 1))
        .map_or("cpu", |s| s.as_str());
    let device = limbic_torch::device(device_name)?;
    tch::set_num_threads(1);
    let reps = if quick { 5 } else { 21 };

    let task = TaskConfig::from_json(
        include_str!("../../../models/cartpole.json"),
        "models/cartpole.json",
    )?;
    let (d, a) = (task.state_dim(), task.action_dim());
    let mut rng = Rng::seed_from_u64(0);
    let mut ens = Ensemble::new(task.dynamics.clone(), d, a, &mut rng);
    let spec = ens.member_spec().clone();
    let n_in = d + a;
    let particles = task.dynamics.particles;
    let x: Vec<f64> = (0..n_in * particles).map(|_| rng.normal()).collect();

    let mut rows: Vec<(String, f64, f64)> = Vec::new();

    // Forward: 5 members × 20 particles.
    let mut natives: Vec<NativeNetwork> = (0..ens.n_members())
        .map(|n| ens.member(n).clone())
        .collect();
    let mut torches: Vec<TorchMlp> = natives
        .iter()
        .map(|n| TorchMlp::from_native(n, device))
        .collect();
    let mut y = vec![0.0; 2 * d * particles];
    let native = median_seconds(reps, || {
        for m in natives.iter_mut() {
            m.forward(&x, particles, &mut y);
        }
    });
    let tch_t = median_seconds(reps, || {
        for m in torches.iter_mut() {
            m.forward(&x, particles, &mut y);
        }
    });
    rows.push((
        format!(
            "ensemble forward, {} members × {particles} particles",
            natives.len()
        ),
        native,
        tch_t,
    ));

    // Ensemble-mean Jacobian ∂μ̄/∂(x, u) at one state: native forward mode against autograd.
    let (xs, us) = (&x[..d], &x[d..n_in]);
    let (mut next, mut fx, mut fu) = (vec![0.0; d], vec![0.0; d * d], vec![0.0; d * a]);
    let native = median_seconds(reps, || {
        ens.mean_jacobian(xs, us, &mut next, &mut fx, &mut fu)
    });
    let graphs: Vec<MlpGraph> = (0..ens.n_members())
        .map(|n| MlpGraph::new(&spec, ens.member_parameters(n), device, false))
        .collect();
    let (inp, out) = ens.normalizers();
    let (inp, out) = (inp.clone(), out.clone());
    let g = EnsembleGraph {
        members: &graphs,
        input_mean: &inp.mean,
        input_std: &inp.std,
        output_mean: &out.mean,
        output_std: &out.std,
    };
    let tch_t = median_seconds(reps, || {
        let (xl, ul) = (graph::leaf(xs, device), graph::leaf(us, device));
        let yv = g.mean_next(&xl, &ul);
        let jx = graph::jacobian(&yv, &xl);
        let ju = graph::jacobian(&yv, &ul);
        let _ = (limbic_torch::values(&jx), limbic_torch::values(&ju));
    });
    rows.push((
        "ensemble-mean Jacobian ∂μ̄/∂(x, u), one state".into(),
        native,
        tch_t,
    ));

    // One training epoch: every member, 2,000 transitions in batches of 64.
    let n = if quick { 640 } else { 2000 };
    let batch = task.dynamics.training.batch_size;
    let inputs: Vec<f64> = (0..n_in * n).map(|_| rng.normal()).collect();
    let targets: Vec<f64> = (0..d * n).map(|_| rng.normal()).collect();
    let epoch = |nets: &mut TrainStep| {
        for member in 0..5 {
            for start in (0..n).step_by(batch) {
                let b = batch.min(n - start);
                nets(
                    member,
                    &inputs[start * n_in..(start + b) * n_in],
                    b,
                    &targets[start * d..(start + b) * d],
                );
            }
        }
    };
    let reps_train = if quick { 1 } else { 3 };
    let native = median_seconds(reps_train, || {
        epoch(&mut |m, xb, b, tb| natives[m].train_step(xb, b, &mut nll(tb, d)))
    });
    let tch_t = median_seconds(reps_train, || {
        epoch(&mut |m, xb, b, tb| torches[m].train_step(xb, b, &mut nll(tb, d)))
    });
    rows.push((
        format!("training epoch, 5 members, {n} transitions, batch {batch}"),
        native,
        tch_t,
    ));

    println!(
        "native (faer) vs libtorch {} (tch), f64, one CPU thread",
        device_name
    );
    println!(
        "{:<60} {:>12} {:>12} {:>8}",
        "operation", "native", "tch", "tch/native"
    );
    for (name, nat, t) in rows {
        let fmt = |s: f64| {
            if s < 1e-3 {
                format!("{:.1} µs", s * 1e6)
            } else {
                format!("{:.2} ms", s * 1e3)
            }
        };
        println!(
            "{name:<60} {:>12} {:>12} {:>7.2}x",
            fmt(nat),
            fmt(t),
            t / nat
        );
    }
    Ok(())
}
