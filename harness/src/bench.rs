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

pub fn print_table(rows: &[BenchRow]) {
    let reference = rows.first().map(|r| r.gflops).unwrap_or(f64::NAN);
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
            100.0 * r.gflops / reference
        );
    }
}

/// One row of the decision-latency table.
pub struct DecisionRow {
    pub method: String,
    pub horizon: usize,
    pub median_us: f64,
    pub p99_us: f64,
    pub mean_iterations: f64,
    /// Mean µs per decision in: model Jacobians, backward pass, QP, forward passes, terminal
    /// value / guide policy.
    pub breakdown_us: [f64; 5],
}

/// Decision latency of an agent that has learned from `episodes` episodes of the plant, over
/// the states of one further episode, for each horizon.
pub fn decisions(
    plant: &mut dyn crate::plant::Plant,
    horizons: &[usize],
    episodes: usize,
) -> Result<Vec<DecisionRow>, crate::jobs::JobError> {
    use limbic::agent::{Agent, Method};
    let task = plant.task().clone();
    let d = task.state_dim();
    let mut agent = Agent::new(&task, Method::Mb { horizon: 6 }, 0)?;
    let mut obs = vec![0.0; d];
    let mut next = vec![0.0; d];
    let mut states = Vec::new();
    for ep in 0..=episodes {
        plant.reset(1000 + ep as u64);
        plant.observe(&mut obs);
        agent.start_episode();
        for _ in 0..task.episode_steps {
            let u = agent.act(&obs, true)?.action;
            plant.step(&u)?;
            plant.observe(&mut next);
            if ep == episodes {
                states.push(obs.clone());
            } else {
                agent.record(&obs, &u, &next, ep as u32)?;
            }
            obs.copy_from_slice(&next);
        }
        if ep < episodes {
            agent.end_episode()?;
        }
    }
    let mut rows = Vec::new();
    for &h in horizons {
        agent.start_episode();
        let (mut times, mut iters, mut parts) = (Vec::new(), 0.0, [0.0; 5]);
        for x in &states {
            let dcs = agent.decide_with_horizon(x, h)?;
            times.push(dcs.seconds * 1e6);
            iters += dcs.iterations as f64;
            let t = dcs.timings;
            for (p, v) in parts.iter_mut().zip([
                t.jacobians,
                t.backward,
                t.qp,
                t.forward - t.terminal_forward,
                dcs.guide_seconds,
            ]) {
                *p += v * 1e6;
            }
        }
        times.sort_by(f64::total_cmp);
        let n = states.len() as f64;
        rows.push(DecisionRow {
            method: if h == 0 {
                "mf (GAC)".into()
            } else {
                "mb".into()
            },
            horizon: h,
            median_us: times[times.len() / 2],
            p99_us: times[((times.len() - 1) as f64 * 0.99).round() as usize],
            mean_iterations: iters / n,
            breakdown_us: parts.map(|p| p / n),
        });
    }
    Ok(rows)
}

pub fn print_decisions(rows: &[DecisionRow]) {
    println!(
        "{:<10} {:>3} {:>11} {:>11} {:>6} | {:>10} {:>10} {:>8} {:>10} {:>10}",
        "decision",
        "H",
        "median µs",
        "p99 µs",
        "iters",
        "jacobians",
        "backward",
        "QP",
        "forward",
        "terminal"
    );
    for r in rows {
        let b = r.breakdown_us;
        println!(
            "{:<10} {:>3} {:>11.0} {:>11.0} {:>6.2} | {:>10.0} {:>10.0} {:>8.0} {:>10.0} {:>10.0}",
            r.method,
            r.horizon,
            r.median_us,
            r.p99_us,
            r.mean_iterations,
            b[0],
            b[1],
            b[2],
            b[3],
            b[4]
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
