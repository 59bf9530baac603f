//! The FMI layer's own cost: one control step (set the observation and `episode_end`,
//! `fmi2DoStep`, get the action) through the controller FMU's shared library, against the same
//! calls on the same model in-process (no C ABI, no state machine, no panic guard). Method mf
//! (H = 0) with learning off, so the step's work is small and the difference shows.

use crate::jobs::JobError;
use limbic::task::TaskConfig;
use limbic_controller_fmu::variables as v;
use limbic_controller_fmu::ControllerFmu;
use limbic_fmi::{FmuModel, Logger};
use std::time::Instant;

pub struct FmiBench {
    pub in_process_us: f64,
    pub through_library_us: f64,
    /// One `fmi2GetReal` of one value through the library, in ns (the bare call cost).
    pub get_real_ns: f64,
}

/// The cart-pole observation the step is measured at (the one of the first measurements).
const CARTPOLE_OBS: [f64; 5] = [0.1, -0.2, 0.3, -0.95, 0.31];

/// The observation to step at: the cart-pole's above, any other task's the middle of each
/// declared range (every observation is set, and inside its range: the FMU refuses others).
fn observation(task: &TaskConfig) -> Vec<f64> {
    let spec = &task.observation;
    if spec.len() == CARTPOLE_OBS.len()
        && spec
            .iter()
            .zip(CARTPOLE_OBS)
            .all(|(s, x)| (s.min..=s.max).contains(&x))
    {
        return CARTPOLE_OBS.to_vec();
    }
    spec.iter().map(|s| 0.5 * (s.min + s.max)).collect()
}

/// Median over rounds of the mean step time, alternating the two ways round by round so that
/// drift in the machine's speed falls on both alike.
pub fn run(task: &TaskConfig, quick: bool) -> Result<FmiBench, JobError> {
    let dir = std::env::temp_dir().join(format!("limbic-bench-fmi-{}", std::process::id()));
    let unpacked = crate::master::cosim::prepare_controller_fmu(task, &dir)?;
    let fmu = crate::master::archive::read_unpacked(&unpacked)
        .map_err(|e| JobError::Fmu(e.to_string()))?;
    let mut slave = crate::master::coupling::open(&fmu, "bench")?;
    slave.set_integer(&[v::METHOD], &[0])?;
    slave.set_boolean(&[v::LEARNING], &[false])?;
    slave.initialize(0.0)?;

    let text = std::fs::read_to_string(unpacked.join("resources/task.json"))
        .map_err(crate::jobs::io_error(&unpacked))?;
    let mut model = ControllerFmu::new(task.clone(), &text);
    let log = Logger::new(None, "bench", false);
    let fail = |e: limbic_fmi::FmuError| JobError::Fmu(e.message);
    model.set_integer(v::METHOD, 0).map_err(fail)?;
    model.set_boolean(v::LEARNING, false).map_err(fail)?;
    model.exit_initialization(&log).map_err(fail)?;

    let layout = v::Layout::of(task);
    let obs = observation(task);
    let dt = task.control_dt;
    let obs_vr: Vec<u32> = (0..obs.len()).map(|i| layout.observation(i)).collect();
    let action_vr = layout.action(0);
    let (rounds, steps) = if quick { (15, 100) } else { (41, 400) };
    let mut t_lib = Vec::with_capacity(rounds);
    let mut t_model = Vec::with_capacity(rounds);
    let mut action = [0.0];
    // Each side keeps its own clock: the library checks that every step continues the last.
    let mut slave_time = 0.0;
    let mut model_time = 0.0;
    for round in 0..=rounds {
        let t = Instant::now();
        for _ in 0..steps {
            slave.set_real(&obs_vr, &obs)?;
            slave.set_boolean(&[v::EPISODE_END], &[false])?;
            slave.do_step(slave_time, dt)?;
            slave.get_real(&[action_vr], &mut action)?;
            slave_time += dt;
        }
        let lib_us = t.elapsed().as_secs_f64() * 1e6 / steps as f64;
        let t = Instant::now();
        for _ in 0..steps {
            for (i, &x) in obs.iter().enumerate() {
                model.set_real(layout.observation(i), x).map_err(fail)?;
            }
            model.set_boolean(v::EPISODE_END, false).map_err(fail)?;
            model.do_step(model_time, dt, &log).map_err(fail)?;
            action[0] = std::hint::black_box(model.get_real(action_vr));
            model_time += dt;
        }
        let model_us = t.elapsed().as_secs_f64() * 1e6 / steps as f64;
        if round > 0 {
            // Round 0 warms caches and workspaces.
            t_lib.push(lib_us);
            t_model.push(model_us);
        }
    }
    let calls = 20_000;
    let t = Instant::now();
    for _ in 0..calls {
        slave.get_real(&[action_vr], &mut action)?;
    }
    let get_real_ns = t.elapsed().as_secs_f64() * 1e9 / calls as f64;
    let _ = std::fs::remove_dir_all(&dir);
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    Ok(FmiBench {
        in_process_us: median(&mut t_model),
        through_library_us: median(&mut t_lib),
        get_real_ns,
    })
}

pub fn print(b: &FmiBench) {
    println!(
        "FMI layer (mf, H = 0, learning off): step in-process {:.2} µs, through the library \
         {:.2} µs, difference {:+.2} µs per step (target ≤ 1 µs); one fmi2GetReal {:.0} ns",
        b.in_process_us,
        b.through_library_us,
        b.through_library_us - b.in_process_us,
        b.get_real_ns
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Found when `limbic bench --task jaco` stopped at the FMI layer: it set the cart-pole's
    /// five values into the arm's 21 observations, outside the declared joint ranges.
    #[test]
    fn every_task_is_stepped_inside_its_declared_ranges() {
        for name in ["cartpole", "jaco"] {
            let task = crate::tasks::load(name).unwrap();
            let obs = observation(&task);
            assert_eq!(obs.len(), task.state_dim(), "{name}");
            for (x, s) in obs.iter().zip(&task.observation) {
                assert!((s.min..=s.max).contains(x), "{name}: {} = {x}", s.name);
            }
        }
        let cartpole = crate::tasks::load("cartpole").unwrap();
        assert_eq!(observation(&cartpole), CARTPOLE_OBS.to_vec());
    }
}
