//! One bad sensor sample cannot poison what the controller learns (issues 16, 24): a value outside
//! the task's declared range is a warning, decided on clamped and kept out of training (or, under
//! `input_policy` = refuse, refused) and the instance continues; a value at the range's edge in
//! the middle of episode 2 is kept out of training, and the seeded run still learns the swing-up
//! within two episodes of the clean run.
//!
//! Measured at the range edges after episode 1 (seed 0): the cart's velocity at 20 m/s lies 12.7
//! running deviations from its mean, the pole's angular velocity at 50 rad/s (its edge then)
//! 9.0 (both far from the model's prediction); with `controller.outlier_z` = 10 the first is
//! kept out, the second stored. A clean run's largest deviation (value and prediction both) is
//! 4.7.

mod common;

use common::*;
use limbic::agent::Method;
use limbic::task::TaskConfig;
use limbic_controller_fmu::variables as v;
use limbic_harness::jobs::run::{run, Backend, RunOptions, RunReport};
use limbic_harness::plant::{CartPole, Plant, PlantError};
use std::cell::Cell;
use std::path::PathBuf;

/// `v` and `theta_dot`, the cart-pole's second and third observations.
const V: usize = 1;
const THETA_DOT: usize = 2;

/// The cart-pole, with the cart's velocity replaced by `value` at `at` = (episode, step), both
/// from 0: a sensor that glitches once.
struct Glitching {
    plant: CartPole,
    episode: Cell<i64>,
    step: Cell<usize>,
    at: (i64, usize),
    value: f64,
}

impl Plant for Glitching {
    fn task(&self) -> &TaskConfig {
        self.plant.task()
    }
    fn reset(&mut self, seed: u64) {
        self.episode.set(self.episode.get() + 1);
        self.step.set(0);
        self.plant.reset(seed)
    }
    fn observe(&self, obs: &mut [f64]) {
        self.plant.observe(obs);
        if (self.episode.get(), self.step.get()) == self.at {
            obs[V] = self.value;
        }
    }
    fn step(&mut self, action: &[f64]) -> Result<(), PlantError> {
        self.step.set(self.step.get() + 1);
        self.plant.step(action)
    }
    fn touched_limit(&self) -> bool {
        self.plant.touched_limit()
    }
    fn reconfigure(
        &mut self,
        patch: &serde_json::Map<String, serde_json::Value>,
    ) -> Result<(), PlantError> {
        self.plant.reconfigure(patch)
    }
}

/// A seeded mb (H = 6) run through the controller FMU, with a glitch of `value` at step 100 of
/// episode 2, or none.
fn learn(name: &str, task: TaskConfig, glitch: Option<f64>) -> RunReport {
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let fmu = limbic_harness::master::cosim::prepare_controller_fmu(&task, &out.join("fmu"));
    let mut plant = Glitching {
        plant: CartPole::new(task).unwrap(),
        episode: Cell::new(-1),
        step: Cell::new(0),
        at: if glitch.is_some() { (1, 100) } else { (-2, 0) },
        value: glitch.unwrap_or(0.0),
    };
    let options = RunOptions {
        method: Method::Mb { horizon: 6 },
        episodes: 12,
        seed: 0,
        quiet: true,
        stop_when_solved: true,
        plant_change: None,
        backend: Backend::Fmu(fmu.unwrap()),
    };
    run(&mut plant, &options, &out).unwrap()
}

/// Measured with seed 0: the clean run first solves at episode 4; with v = 20 m/s (the edge of
/// its declared range) at step 100 of episode 2, two transitions (into and out of the glitch)
/// are kept out and the run first solves at episode 4 too (with the gate off, `outlier_z`:
/// null, the same glitch delays the first solve to episode 5).
#[test]
fn an_observation_at_the_range_edge_is_kept_out_and_learning_goes_on() {
    let task = limbic_harness::tasks::load("cartpole").unwrap();
    let edge = task.observation[V].max;
    assert_eq!(edge, 20.0, "the test's premise: v's declared range");
    let clean = learn("outliers-clean", task.clone(), None);
    let glitched = learn("outliers-edge", task, Some(edge));
    let first = |r: &RunReport| r.first_solved_episode.map(|e| e + 1);
    println!(
        "first solved: clean {:?}, with the glitch {:?}; kept out per episode {:?}",
        first(&clean),
        first(&glitched),
        glitched
            .episodes
            .iter()
            .map(|e| e.kept_out)
            .collect::<Vec<_>>()
    );
    assert!(clean.episodes.iter().all(|e| e.kept_out == 0));
    assert_eq!(
        glitched.episodes[1].kept_out, 2,
        "into and out of the glitch"
    );
    let clean_first = first(&clean).expect("the clean run solves");
    assert!(
        first(&glitched).is_some_and(|e| e <= clean_first + 2),
        "the glitched run did not solve within 2 episodes of the clean run's {clean_first}"
    );
}

/// Under `input_policy` = 1 (refuse), just outside the range (and far outside): fmi2Error with
/// the reason logged and nothing changed (the instance's state serialises to the same bytes);
/// the master restores its last FMU state, as the standard's error state asks, and the run goes
/// on with nothing learned lost.
#[test]
fn an_observation_outside_its_range_is_refused_under_refuse_and_the_instance_continues() {
    let task = small_task();
    let edge = task.observation[THETA_DOT].max;
    let fmu = unpacked(&task, "outliers-refused");
    let lib = library(&fmu);
    let mut s = slave(&lib, &fmu);
    s.set_integer(&[v::INPUT_POLICY], &[1]).unwrap();
    s.initialize(0.0).unwrap();
    let mut x = HANGING.to_vec();
    drive(&mut s, &mut x, 0, 35, 30);
    let obs: Vec<u32> = (0..5).collect();
    s.set_real(&obs, &x).unwrap();
    let saved = s.serialize_state().unwrap();
    for bad in [edge + 1e-9 * edge, 1e6, 1e30, -1e300] {
        let mut glitched = x.clone();
        glitched[THETA_DOT] = bad;
        s.clear_log();
        assert!(s.set_real(&obs, &glitched).is_err(), "{bad} accepted");
        assert!(
            s.serialize_state().unwrap() == saved,
            "a refused call changed the state"
        );
        s.restore_state(&saved).unwrap();
        let log = s.log();
        assert!(
            log.iter()
                .any(|l| l.message.contains("outside") && l.message.contains("theta_dot")),
            "no reason logged for {bad}: {log:?}"
        );
        let mut back = [0.0; 5];
        s.get_real(&obs, &mut back).unwrap();
        assert_eq!(back.to_vec(), x, "a refused call changed the inputs");
    }
    // The edge itself is accepted, and stepping goes on.
    let mut at_edge = x.clone();
    at_edge[THETA_DOT] = edge;
    s.set_real(&obs, &at_edge).unwrap();
    s.do_step(35.0 * 0.05, 0.05).unwrap();
    drive(&mut s, &mut x, 36, 30, 30);
    let mut episodes = [0];
    s.get_integer(&[v::EPISODES], &mut episodes).unwrap();
    assert_eq!(episodes[0], 2);
}

/// The default `input_policy` (0, warn): a finite value outside its range is taken with
/// fmi2Warning and a log line that names it; the step decides on the clamped value (the same
/// action as for the edge itself), both transitions touching it are counted in `out_of_range`
/// and kept out of the replay buffer, and the episode goes on. NaN is still an error.
#[test]
fn an_observation_outside_its_range_is_a_warning_clamped_and_kept_out_of_training() {
    let task = small_task();
    let edge = task.observation[THETA_DOT].max;
    let fmu = unpacked(&task, "outliers-warned");
    let lib = library(&fmu);
    let obs: Vec<u32> = (0..5).collect();
    let action = v::Layout::new(5, 1).action(0);
    // Two instances in lockstep: one sees the wild values, the other their clamped edge.
    let mut wild = slave(&lib, &fmu);
    let mut edged = slave(&lib, &fmu);
    let mut x = HANGING.to_vec();
    for s in [&mut wild, &mut edged] {
        s.initialize(0.0).unwrap();
        x = HANGING.to_vec();
        drive(s, &mut x, 0, 35, 30);
    }
    for (k, bad) in [edge + 1e-9 * edge, 1e6, 1e30].into_iter().enumerate() {
        let mut glitched = x.clone();
        glitched[THETA_DOT] = bad;
        wild.clear_log();
        wild.set_real(&obs, &glitched).unwrap();
        let log = wild.log();
        assert!(
            log.iter().any(|l| l.status == 1
                && l.message.contains("theta_dot")
                && l.message.contains("outside")),
            "no warning for {bad}: {log:?}"
        );
        let mut at_edge = x.clone();
        at_edge[THETA_DOT] = edge;
        edged.set_real(&obs, &at_edge).unwrap();
        let t = (35 + 2 * k) as f64 * 0.05;
        let (mut a_wild, mut a_edged) = ([0.0], [0.0]);
        for (s, a) in [(&mut wild, &mut a_wild), (&mut edged, &mut a_edged)] {
            s.do_step(t, 0.05).unwrap();
            s.get_real(&[action], a).unwrap();
            s.set_real(&obs, &x).unwrap();
            s.do_step(t + 0.05, 0.05).unwrap();
        }
        assert_eq!(a_wild, a_edged, "{bad}: not decided on the clamped value");
        let mut counted = [0];
        wild.get_integer(&[v::OUT_OF_RANGE], &mut counted).unwrap();
        assert_eq!(counted[0] as usize, 2 * (k + 1), "into and out of {bad}");
    }
    // NaN has no clamped value: an error, as before.
    let mut nan = x.clone();
    nan[THETA_DOT] = f64::NAN;
    assert!(wild.set_real(&obs, &nan).is_err());
}
