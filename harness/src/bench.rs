//! `limbic bench`: one-core timings of the ensemble's hot paths next to a large matrix
//! product measured in the same run, so the achieved GFLOP/s can be read against what the
//! core can do at all.

use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, Par};
use limbic::dynamics::Ensemble;
use limbic::task::TaskConfig;
use limbic::Rng;
use std::time::Instant;

pub struct BenchRow {
    pub name: String,
    pub micros: f64,
    pub gflops: f64,
    /// f32 rows are compared with the f32 matrix product, f64 rows with the f64 one.
    pub f32: bool,
}

/// Median over `reps` timings of `inner` calls of `f`, in seconds per call.
fn time_per_call(reps: usize, inner: usize, mut f: impl FnMut()) -> f64 {
    for _ in 0..inner.max(1) {
        f(); // warm caches and workspaces
    }
    let mut samples: Vec<f64> = (0..reps)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..inner {
                f();
            }
            t.elapsed().as_secs_f64() / inner as f64
        })
        .collect();
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

fn row(name: impl Into<String>, seconds: f64, flops: f64) -> BenchRow {
    BenchRow {
        name: name.into(),
        micros: seconds * 1e6,
        gflops: flops / seconds * 1e-9,
        f32: false,
    }
}

fn row32(name: impl Into<String>, seconds: f64, flops: f64) -> BenchRow {
    BenchRow {
        f32: true,
        ..row(name, seconds, flops)
    }
}

pub fn run(task: &TaskConfig, quick: bool) -> Vec<BenchRow> {
    let reps = if quick { 5 } else { 25 };
    let mut rows = Vec::new();

    let n = 1024;
    let a = Mat::<f64>::from_fn(n, n, |i, j| ((i * 7 + j * 3) % 11) as f64 * 0.1);
    let b = Mat::<f64>::from_fn(n, n, |i, j| ((i * 5 + j) % 13) as f64 * 0.1);
    let mut c = Mat::<f64>::zeros(n, n);
    let t = time_per_call(reps.min(9), 1, || {
        matmul(
            c.as_mut(),
            Accum::Replace,
            a.as_ref(),
            b.as_ref(),
            1.0,
            Par::Seq,
        )
    });
    rows.push(row(
        format!("matmul {n}x{n}x{n} (faer, f64)"),
        t,
        2.0 * (n * n * n) as f64,
    ));
    let a32 = Mat::<f32>::from_fn(n, n, |i, j| ((i * 7 + j * 3) % 11) as f32 * 0.1);
    let b32 = Mat::<f32>::from_fn(n, n, |i, j| ((i * 5 + j) % 13) as f32 * 0.1);
    let mut c32 = Mat::<f32>::zeros(n, n);
    let t = time_per_call(reps.min(9), 1, || {
        matmul(
            c32.as_mut(),
            Accum::Replace,
            a32.as_ref(),
            b32.as_ref(),
            1.0,
            Par::Seq,
        )
    });
    rows.push(row32(
        format!("matmul {n}x{n}x{n} (faer, f32)"),
        t,
        2.0 * (n * n * n) as f64,
    ));

    let (d, a_dim) = (task.state_dim(), task.action_dim());
    let cfg = task.dynamics.clone();
    let mut rng = Rng::seed_from_u64(0);
    let mut ens = Ensemble::new(cfg.clone(), d, a_dim, &mut rng);
    let m = cfg.particles;
    let states: Vec<f64> = (0..m * d).map(|_| rng.normal()).collect();
    let actions: Vec<f64> = (0..m * a_dim).map(|_| rng.uniform_in(-1.0, 1.0)).collect();
    let (mut mean, mut var) = (vec![0.0; m * d], vec![0.0; m * d]);
    let per_sample = ens.member_spec().forward_flops() as f64;
    let t = time_per_call(reps, 20, || {
        for member in 0..cfg.members {
            ens.predict_member(member, &states, &actions, m, &mut mean, &mut var);
        }
    });
    rows.push(row(
        format!(
            "ensemble forward {}x{} particles {:?}",
            cfg.members,
            m,
            ens.member_spec().sizes
        ),
        t,
        per_sample * (cfg.members * m) as f64,
    ));

    let (mut next, mut fx, mut fu) = (vec![0.0; d], vec![0.0; d * d], vec![0.0; d * a_dim]);
    let sizes = ens.member_spec().sizes.clone();
    let n_in = sizes[0];
    // Forward pass plus the tangent products W_l · T_{l-1} (n_in columns) of layers 1.. .
    let tangent: usize = sizes
        .windows(2)
        .skip(1)
        .map(|w| 2 * w[0] * w[1] * n_in)
        .sum();
    let t = time_per_call(reps, 50, || {
        ens.mean_jacobian(&states[..d], &actions[..a_dim], &mut next, &mut fx, &mut fu)
    });
    rows.push(row(
        format!("ensemble mean Jacobian d/d(x,u), {} members", cfg.members),
        t,
        (per_sample + tangent as f64) * cfg.members as f64,
    ));

    let t = time_per_call(reps, 200, || {
        ens.mean_next(&states[..d], &actions[..a_dim], &mut next)
    });
    rows.push(row(
        format!("ensemble mean, 1 state, {} members (f64)", cfg.members),
        t,
        per_sample * cfg.members as f64,
    ));
    planning_rows(&mut ens, &states, &actions, reps, &mut rows);

    let (mut mu, mut v) = (vec![0.0; d], vec![0.0; d]);
    let var0 = vec![1e-4; d];
    let t = time_per_call(reps, 20, || {
        ens.propagate(
            &states[..d],
            &var0,
            &actions[..a_dim],
            &mut rng,
            &mut mu,
            &mut v,
        )
    });
    rows.push(row(
        format!("eq (2) propagation, {}x{} particles", cfg.members, m),
        t,
        per_sample * (cfg.members * m) as f64,
    ));
    rows
}

/// The planner's f32 copy of the ensemble mean: one state, a batch of 4 (a line search's
/// candidates), and one state with its Jacobian in the same pass.
fn planning_rows(
    ens: &mut Ensemble,
    states: &[f64],
    actions: &[f64],
    reps: usize,
    rows: &mut Vec<BenchRow>,
) {
    let (d, a) = (ens.state_dim(), ens.action_dim());
    let members = ens.n_members();
    let p = ens.planning_model();
    let (step, jac) = (p.step_flops(), p.jacobian_flops());
    let mut next = vec![0.0; 4 * d];
    let t = time_per_call(reps, 400, || {
        p.step_batch(&states[..d], &actions[..a], 1, &mut next[..d])
    });
    rows.push(row32(
        format!("planning mean, 1 state, {members} members (f32)"),
        t,
        step,
    ));
    let t = time_per_call(reps, 200, || {
        p.step_batch(&states[..4 * d], &actions[..4 * a], 4, &mut next)
    });
    rows.push(row32(
        format!("planning mean, 4 states, {members} members (f32)"),
        t,
        4.0 * step,
    ));
    let (mut fx, mut fu) = (vec![0.0; d * d], vec![0.0; d * a]);
    let t = time_per_call(reps, 100, || {
        p.step_with_jacobian(
            &states[..d],
            &actions[..a],
            &mut next[..d],
            &mut fx,
            &mut fu,
        )
    });
    rows.push(row32("planning mean + Jacobian, 1 point (f32)", t, jac));
}

/// The f64 and f32 matrix-product rates (GFLOP/s) that `run` measured first.
pub fn matmul_rates(rows: &[BenchRow]) -> (f64, f64) {
    let rate = |f32: bool| {
        rows.iter()
            .find(|r| r.f32 == f32)
            .map(|r| r.gflops)
            .unwrap_or(f64::NAN)
    };
    (rate(false), rate(true))
}

pub fn print_table(rows: &[BenchRow]) {
    let reference = |f32: bool| {
        rows.iter()
            .find(|r| r.f32 == f32)
            .map(|r| r.gflops)
            .unwrap_or(f64::NAN)
    };
    println!(
        "{:<58} {:>12} {:>10} {:>10}",
        "benchmark (one core)", "time [µs]", "GFLOP/s", "of matmul"
    );
    for r in rows {
        println!(
            "{:<58} {:>12.1} {:>10.2} {:>9.0}%",
            r.name,
            r.micros,
            r.gflops,
            100.0 * r.gflops / reference(r.f32)
        );
    }
}

/// The plant's own speed: wall time of one control period (seeded random actions, resets
/// every episode) and the physics steps per second that makes.
pub struct PlantRow {
    pub control_step_us: f64,
    pub physics_steps: usize,
    pub physics_steps_per_second: f64,
}

pub fn plant_rate(
    plant: &mut dyn crate::plant::Plant,
    quick: bool,
) -> Result<PlantRow, crate::jobs::JobError> {
    let task = plant.task().clone();
    let mut rng = Rng::seed_from_u64(99);
    let mut u = vec![0.0; task.action_dim()];
    let episodes = if quick { 2 } else { 10 };
    let mut samples = Vec::new();
    for ep in 0..episodes {
        plant.reset(ep as u64);
        let t = Instant::now();
        for _ in 0..task.episode_steps {
            for (k, a) in u.iter_mut().enumerate() {
                *a = rng.uniform_in(task.action[k].min, task.action[k].max) * 0.3;
            }
            plant.step(&u)?;
        }
        samples.push(t.elapsed().as_secs_f64() / task.episode_steps as f64);
    }
    samples.sort_by(f64::total_cmp);
    let per_step = samples[samples.len() / 2];
    let n = plant.physics_steps_per_control();
    Ok(PlantRow {
        control_step_us: per_step * 1e6,
        physics_steps: n,
        physics_steps_per_second: n as f64 / per_step,
    })
}

pub fn print_plant(task: &str, r: &PlantRow) {
    println!(
        "plant {task}: {:.1} µs per control period ({} physics steps): {:.0} physics steps/s",
        r.control_step_us, r.physics_steps, r.physics_steps_per_second
    );
}

/// What `limbic bench` was given besides the task.
#[derive(Debug, Clone)]
pub struct BenchArgs {
    pub quick: bool,
    /// Horizons whose decisions are timed after learning from `learn_episodes` episodes.
    pub horizons: Vec<usize>,
    pub learn_episodes: usize,
    /// Tasks whose episode-end learning is timed.
    pub learning_tasks: Vec<String>,
    /// Random episodes whose buffer the learning rows train on.
    pub learning_episodes: usize,
}

/// `limbic bench`: every table, printed in turn.
pub fn command(
    task: &limbic::task::TaskConfig,
    a: &BenchArgs,
) -> Result<(), crate::jobs::JobError> {
    let rows = run(task, a.quick);
    print_table(&rows);
    println!();
    let matmul = matmul_rates(&rows);
    for name in &a.learning_tasks {
        let learning_task = if *name == task.name {
            task.clone()
        } else {
            crate::tasks::load_with(name, &[])?
        };
        let mut plant = crate::plant::plant_for(learning_task)?;
        crate::bench_learning::print(
            &crate::bench_learning::learning(plant.as_mut(), a.learning_episodes)?,
            matmul,
        );
        println!();
    }
    crate::bench_fmi::print(&crate::bench_fmi::run(task, a.quick)?);
    let mut plant = crate::plant::plant_for(task.clone())?;
    println!();
    print_plant(&task.name, &plant_rate(plant.as_mut(), a.quick)?);
    if a.learn_episodes > 0 && !a.horizons.is_empty() {
        println!();
        crate::bench_decisions::print(&crate::bench_decisions::decisions(
            plant.as_mut(),
            &a.horizons,
            a.learn_episodes,
        )?);
    }
    Ok(())
}
