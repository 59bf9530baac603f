//! A small co-simulation master coupling the controller FMU to the plant FMU, in either of the
//! two ways masters step FMUs within a communication step:
//!
//! * **Gauss-Seidel**: the controller first, then the plant with the controller's fresh output
//!   (what `limbic run` does: the action decided at t_k acts over [t_k, t_k+1]);
//! * **Jacobi**: both from the previous communication point's values, as libcosim, ecos and
//!   OMSimulator do: over [t_k, t_k+1] the plant applies the action output at t_k, which the
//!   controller decided from the observation of t_k−1.
//!
//! An episode is `episode_steps` control periods; the step after its last one sets the
//! controller's `episode_end` (it learns) while the plant is reset (`reset`) for the next one.
//! The returns are the master's own: the task's reward of each observation and the action the
//! plant really applied.

use super::archive::UnpackedFmu;
use super::instance::FmiInstance;
use crate::error::JobError;
use crate::plant_fmu;
use crate::solved::SolvedJudge;
use limbic::task::TaskConfig;
use limbic_controller_fmu::variables as v;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scheme {
    GaussSeidel,
    Jacobi,
}

/// What each episode of a coupled run gave.
#[derive(Debug, Clone, PartialEq)]
pub struct CoupledEpisode {
    pub total_reward: f64,
    pub solved: bool,
}

/// The controller's parameters for a coupled run (method and horizon as the FMU codes them).
#[derive(Debug, Clone, Copy)]
pub struct ControllerSetup {
    pub method: i32,
    pub horizon: i32,
    pub seed: i32,
    pub action_delay: i32,
}

/// Open `fmu`'s library and instantiate it as `name`, logging off, in the standard its model
/// description declares (FMI 2.0 or 3.0).
pub fn open(fmu: &UnpackedFmu, name: &str) -> Result<Box<dyn FmiInstance>, JobError> {
    super::instance::open(fmu, name, false, false)
}

/// Couple `controller` and `plant` (both unpacked FMUs of `task`) for `episodes` episodes, one
/// communication step per control period.
pub fn run_coupled(
    task: &TaskConfig,
    controller: &UnpackedFmu,
    plant: &UnpackedFmu,
    setup: ControllerSetup,
    scheme: Scheme,
    episodes: usize,
) -> Result<Vec<CoupledEpisode>, JobError> {
    run_coupled_with(task, (controller, plant), setup, (scheme, 1), episodes)
}

/// [`run_coupled`] with `steps_per_period` communication steps of T/n per control period, as a
/// master that steps faster than the controller samples: it exchanges every value at every
/// communication point, and both FMUs sample and hold (`limbic_fmi::sample_hold`), so the
/// returns are those of one step per period.
pub fn run_coupled_with(
    task: &TaskConfig,
    (controller, plant): (&UnpackedFmu, &UnpackedFmu),
    setup: ControllerSetup,
    (scheme, steps_per_period): (Scheme, usize),
    episodes: usize,
) -> Result<Vec<CoupledEpisode>, JobError> {
    let mut ctrl = open(controller, "controller")?;
    ctrl.set_integer(
        &[v::METHOD, v::HORIZON, v::SEED, v::ACTION_DELAY],
        &[setup.method, setup.horizon, setup.seed, setup.action_delay],
    )?;
    ctrl.initialize(0.0)?;
    let mut pl = open(plant, "plant")?;
    pl.set_integer(&[plant_fmu::SEED], &[setup.seed])?;
    pl.initialize(0.0)?;
    let (obs_vr, act_vr) = crate::fmu_build::controller_ports(task);
    let (d, m) = (task.state_dim(), task.action_dim());
    let plant_obs: Vec<u32> = (0..d).map(plant_fmu::observation_vr).collect();
    let plant_act: Vec<u32> = (0..m).map(|j| plant_fmu::action_vr(d, j)).collect();
    let n = steps_per_period.max(1);
    let h = task.control_dt / n as f64;
    let mut judge = SolvedJudge::from_task(task)?;
    let (mut obs, mut sampled, mut next, mut u, mut applied, mut touched) = (
        vec![0.0; d],
        vec![0.0; d],
        vec![0.0; d],
        vec![0.0; m],
        vec![0.0; m],
        [false],
    );
    // Communication points count from 0; t = index · h, so no rounding accumulates.
    let mut point = 0usize;
    let mut out = Vec::with_capacity(episodes);
    // The first episode's reset period (no controller decision yet: its output is 0).
    pl.set_boolean(&[plant_fmu::RESET], &[true])?;
    for _ in 0..n {
        pl.do_step(point as f64 * h, h)?;
        point += 1;
    }
    pl.set_boolean(&[plant_fmu::RESET], &[false])?;
    for _ in 0..episodes {
        judge.start_episode();
        let mut total = 0.0;
        // The episode's control periods, then the one whose observation ends it: the
        // controller learns while the plant is reset for the next episode.
        for period in 0..=task.episode_steps {
            let end = period == task.episode_steps;
            ctrl.set_boolean(&[v::EPISODE_END], &[end])?;
            pl.set_boolean(&[plant_fmu::RESET], &[end])?;
            for k in 0..n {
                let t = point as f64 * h;
                pl.get_real(&plant_obs, &mut obs)?;
                ctrl.set_real(&obs_vr, &obs)?;
                match scheme {
                    Scheme::GaussSeidel => {
                        ctrl.do_step(t, h)?;
                        ctrl.get_real(&act_vr, &mut u)?;
                        pl.set_real(&plant_act, &u)?;
                        pl.do_step(t, h)?;
                    }
                    Scheme::Jacobi => {
                        // The plant gets the controller's output of this communication point,
                        // decided in the previous step; both then advance together.
                        ctrl.get_real(&act_vr, &mut u)?;
                        pl.set_real(&plant_act, &u)?;
                        ctrl.do_step(t, h)?;
                        pl.do_step(t, h)?;
                    }
                }
                // What the plant sampled at the control instant.
                if k == 0 {
                    sampled.copy_from_slice(&obs);
                    applied.copy_from_slice(&u);
                }
                point += 1;
            }
            if !end {
                total += task.reward.reward(&sampled, &applied);
                pl.get_real(&plant_obs, &mut next)?;
                pl.get_boolean(&[plant_fmu::TOUCHED_LIMIT], &mut touched)?;
                judge.observe(&next, touched[0]);
            }
        }
        pl.set_boolean(&[plant_fmu::RESET], &[false])?;
        out.push(CoupledEpisode {
            total_reward: total,
            solved: judge.solved(),
        });
    }
    Ok(out)
}
