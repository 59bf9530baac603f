//! Learning at an episode's end, timed on one core: the ensemble's fit (eq 1) and the critic's
//! and actor's updates (eqs 9–10) on the replay buffer that `episodes` episodes leave (seeded
//! uniform random actions: the cost depends on the buffer's size, not on what is in it), in
//! the f64 reference arithmetic and in the f32 training of `limbic::nn::train32`. Each row
//! gives its GFLOP/s against the matrix-product rate of the same precision measured in the
//! same run, which says whether the products or everything around them limit it.

use crate::jobs::JobError;
use crate::plant::Plant;
use limbic::agent::{Agent, Method};
use limbic::nn::Precision;
use limbic::Rng;
use std::time::Instant;

/// The target of "Learning in a second" for a task, seconds per episode on one core.
fn target(task: &str) -> Option<f64> {
    match task {
        "cartpole" => Some(1.0),
        "jaco" => Some(3.0),
        _ => None,
    }
}

pub struct LearningRow {
    pub label: String,
    pub precision: Precision,
    pub seconds: f64,
    pub gflop: f64,
}

pub struct LearningTable {
    pub task: String,
    pub transitions: usize,
    pub rows: Vec<LearningRow>,
    /// GFLOP/s of the f32 kernel alone on the ensemble's widest layer at its training batch:
    /// the rate the f32 rows would reach if the products were all they did.
    pub kernel_gflops: f64,
}

/// The kernel's rate on one hidden layer's forward product at the training batch (the
/// backward products have the same sizes).
fn kernel_rate(width: usize, batch: usize) -> f64 {
    use limbic::nn::kernel::{gemm_acc, View};
    let w: Vec<f32> = (0..width * width).map(|i| (i % 7) as f32 * 0.01).collect();
    let x: Vec<f32> = (0..width * batch).map(|i| (i % 5) as f32 * 0.01).collect();
    let mut out = vec![0.0f32; width * batch];
    let reps = 200;
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let t = Instant::now();
        for _ in 0..reps {
            gemm_acc(
                &mut out,
                width,
                View::dense(&w, width, width),
                View::dense(&x, width, batch),
            );
        }
        best = best.min(t.elapsed().as_secs_f64() / reps as f64);
    }
    2.0 * (width * width * batch) as f64 / best * 1e-9
}

/// Fill a buffer from `episodes` random episodes, then time one episode-end learning in each
/// precision from the same networks and generator.
pub fn learning(plant: &mut dyn Plant, episodes: usize) -> Result<LearningTable, JobError> {
    let task = plant.task().clone();
    let (d, m) = (task.state_dim(), task.action_dim());
    let mut agent = Agent::new(&task, Method::Mb { horizon: 1 }, 0)?;
    let mut rng = Rng::seed_from_u64(7);
    let (lower, upper) = task.action_bounds();
    let (mut obs, mut next, mut u) = (vec![0.0; d], vec![0.0; d], vec![0.0; m]);
    for ep in 0..episodes {
        plant.reset(2000 + ep as u64);
        plant.observe(&mut obs);
        agent.start_episode();
        for _ in 0..task.episode_steps {
            for j in 0..m {
                u[j] = rng.uniform_in(lower[j], upper[j]);
            }
            plant.step(&u)?;
            plant.observe(&mut next);
            agent.record(&obs, &u, &next, ep as u32)?;
            obs.copy_from_slice(&next);
        }
    }
    let epochs = agent.model_epochs();
    let ens_spec = agent.ensemble.member_spec().clone();
    let members = agent.ensemble.n_members();
    let tc = &task.dynamics.training;
    let n = agent.replay.len();
    let n_holdout = (n as f64 * tc.holdout_fraction).round() as usize;
    let n_train = n - n_holdout;
    let batch = tc.batch_size.min(n_train);
    let steps = epochs * (n_train / batch);
    // A training step is a forward pass and a backward pass of about twice its products.
    let fwd = ens_spec.forward_flops() as f64;
    let ens_flop =
        members as f64 * (3.0 * fwd * (steps * batch) as f64 + fwd * (epochs * n_holdout) as f64);
    let acc = &task.controller.actor_critic;
    let ac_flop = actor_critic_flops(&agent, acc.batch_size.min(n), acc.updates_per_episode);
    let mut rows = Vec::new();
    for precision in [Precision::F64, Precision::F32] {
        let mut ens = agent.ensemble.clone();
        let mut ac = agent.actor_critic.clone();
        let mut r = Rng::seed_from_u64(11);
        ens.set_epochs(epochs);
        let t = Instant::now();
        ens.train_in(precision, &agent.replay, &mut r, &mut |_| {})?;
        let t_ens = t.elapsed().as_secs_f64();
        let t = Instant::now();
        ac.train_in(precision, &agent.replay, &mut r);
        let t_ac = t.elapsed().as_secs_f64();
        let name = if precision == Precision::F32 {
            "f32"
        } else {
            "f64"
        };
        rows.push(LearningRow {
            label: format!("ensemble fit, {steps} steps × {members} ({name})"),
            precision,
            seconds: t_ens,
            gflop: ens_flop * 1e-9,
        });
        rows.push(LearningRow {
            label: format!(
                "critic + actor, {} updates ({name})",
                acc.updates_per_episode
            ),
            precision,
            seconds: t_ac,
            gflop: ac_flop * 1e-9,
        });
        rows.push(LearningRow {
            label: format!("learning per episode ({name})"),
            precision,
            seconds: t_ens + t_ac,
            gflop: (ens_flop + ac_flop) * 1e-9,
        });
    }
    let width = ens_spec.sizes.iter().copied().max().unwrap_or(1);
    Ok(LearningTable {
        task: task.name.clone(),
        transitions: n,
        rows,
        kernel_gflops: kernel_rate(width, batch),
    })
}

/// Products of one episode's actor-critic updates: per update, the target critic and the actor
/// forward (the TD target), the critic's step (forward + backward ≈ 3 passes), and the
/// actor's step (its 3 passes and the critic's forward and input-gradient pass, 2 more).
fn actor_critic_flops(agent: &Agent, batch: usize, updates: usize) -> f64 {
    let critic = agent
        .actor_critic
        .critic_parts()
        .0
        .mlp
        .spec()
        .forward_flops() as f64;
    let actor = agent.actor_critic.actor_spec().forward_flops() as f64;
    updates as f64 * batch as f64 * (critic + actor + 3.0 * critic + 3.0 * actor + 2.0 * critic)
}

/// `matmul` GFLOP/s of each precision (the first rows of `limbic bench`'s main table).
pub fn print(table: &LearningTable, matmul_gflops: (f64, f64)) {
    println!(
        "{:<44} {:>10} {:>8} {:>10} {:>10} | target",
        format!(
            "learning, {} ({} transitions)",
            table.task, table.transitions
        ),
        "time",
        "GFLOP",
        "GFLOP/s",
        "of matmul"
    );
    for r in &table.rows {
        let rate = r.gflop / r.seconds;
        let reference = if r.precision == Precision::F32 {
            matmul_gflops.1
        } else {
            matmul_gflops.0
        };
        let mut note = match (
            r.label.starts_with("learning per episode"),
            target(&table.task),
        ) {
            (true, Some(t)) => {
                if r.seconds <= t {
                    format!("≤ {t} s: met; ")
                } else {
                    format!("≤ {t} s: missed by {:.2} s; ", r.seconds - t)
                }
            }
            _ => String::new(),
        };
        if r.precision == Precision::F32 {
            // What limits it: the products alone at the kernel's rate, against the rest.
            let floor = r.gflop / table.kernel_gflops;
            note += &format!(
                "products alone {floor:.2} s at the kernel's {:.0} GFLOP/s ({:.0}% of the time)",
                table.kernel_gflops,
                100.0 * floor / r.seconds
            );
        } else if r.label.starts_with("learning per episode") {
            // The f64 floor: the arithmetic at faer's large-product rate, which products of
            // these sizes never exceed. Where it is above the target, no f64 code meets it.
            let floor = r.gflop / reference;
            note += &format!(
                "products alone ≥ {floor:.2} s at faer's f64 1024³ rate of {reference:.0} GFLOP/s"
            );
        }
        println!(
            "{:<44} {:>8.3} s {:>8.1} {:>10.2} {:>9.0}% | {note}",
            r.label,
            r.seconds,
            r.gflop,
            rate,
            100.0 * rate / reference
        );
    }
}
