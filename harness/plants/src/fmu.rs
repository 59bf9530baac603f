//! The rapier cart-pole as an FMU model (`limbic_cartpole_plant.fmu`, FMI 2.0 or 3.0), so that
//! any FMI master can connect plant and controller. It lives with the plants: rapier never
//! reaches the controller's library.
//!
//! The plant is sampled with the task's control period T (`limbic_fmi::sample_hold`): a step
//! h = T/n that starts at a control instant samples the `action.*` and `reset` inputs, the step
//! that ends the period integrates the whole period with the sampled action (or draws the next
//! episode) and outputs the new observation, and the outputs hold in between — so the
//! trajectory is the same for every n, and at h = T each step applies the action for one period.
//! Initialisation draws the first episode's state from the task's initial-state distribution
//! (episode k from the k-th seed of a generator seeded by `seed`, as `limbic run` draws them):
//! the observation outputs are `calculated`. A period with `reset` set starts the next episode
//! instead of integrating; a reset before the first integration keeps the state drawn at
//! initialisation, so that masters that pulse `reset` at the start and masters that do not see
//! the same episodes.

use crate::{CartPole, Simulation};
use limbic_conventions::PlantTask;
use limbic_conventions::Rng;
use limbic_fmi::{
    Causality, FmuError, FmuModel, Logger, SampleHold, VarType, Variability, Variable,
};
use std::path::Path;

use limbic_fmi::layout::FIXED_BASE;

/// Observation i at reference i, action j right after the observations (as the controller lays
/// out its task blocks); the plant's own variables at fixed references above any task's blocks.
pub fn observation_vr(i: usize) -> u32 {
    i as u32
}

pub fn action_vr(observations: usize, j: usize) -> u32 {
    (observations + j) as u32
}

pub const TOUCHED_LIMIT: u32 = FIXED_BASE + 100;
pub const RESET: u32 = FIXED_BASE + 300;
pub const SEED: u32 = FIXED_BASE + 400;
pub const EPISODES: u32 = FIXED_BASE + 401;

/// The seed stream of `limbic run` (episode k starts from its k-th draw).
pub fn episode_seeds(seed: u64) -> Rng {
    Rng::seed_from_u64(seed ^ 0x005E_ED0F_E915_0DE5)
}

/// The GUID of the plant FMU for the task file `task_text`.
pub fn plant_guid(task_text: &str) -> String {
    limbic_fmi::description::guid("limbic cart-pole plant fmu layout 2", task_text)
}

/// The plant FMU's variables: the observation as outputs (named as the controller's inputs),
/// the action as inputs.
pub fn plant_variables(task: &PlantTask) -> Vec<Variable> {
    use Causality::*;
    use VarType::*;
    use Variability::*;
    let mut v = Vec::new();
    for (i, o) in task.observation.iter().enumerate() {
        let name = format!("observation.{}", o.name);
        let vr = observation_vr(i);
        let what = format!("Observed {}", o.description);
        v.push(
            Variable::new(name, vr, Real, (Output, Discrete), what)
                .unit(o.unit.as_deref())
                .range(Some(o.min), Some(o.max))
                .calculated(),
        );
    }
    let what = "The last step hit the rail's end";
    v.push(Variable::new(
        "touched_limit",
        TOUCHED_LIMIT,
        Boolean,
        (Output, Discrete),
        what,
    ));
    for (j, a) in task.action.iter().enumerate() {
        let name = format!("action.{}", a.name);
        let what = format!("{} in [{}, {}] (clamped)", a.description, a.min, a.max);
        let vr = action_vr(task.state_dim(), j);
        v.push(
            Variable::new(name, vr, Real, (Input, Continuous), what)
                .unit(a.unit.as_deref())
                .range(Some(a.min), Some(a.max)),
        );
    }
    let what = "Start an episode in this step (draw the initial state) instead of integrating";
    v.push(Variable::new(
        "reset",
        RESET,
        Boolean,
        (Input, Discrete),
        what,
    ));
    let what = "Seed of the initial-state draws";
    v.push(Variable::new("seed", SEED, Integer, (Parameter, Fixed), what).range(Some(0.0), None));
    let what = "Episodes started (the one drawn at initialisation, then one per reset step)";
    v.push(Variable::new("episodes", EPISODES, Integer, (Output, Discrete), what).calculated());
    v
}

pub struct CartPolePlantFmu {
    task: PlantTask,
    guid: String,
    variables: Vec<Variable>,
    plant: CartPole,
    seed: i32,
    seeds: Rng,
    action: Vec<f64>,
    reset: bool,
    observation: Vec<f64>,
    touched: bool,
    episodes: i32,
    /// No integration step since the last draw: a reset keeps the state.
    fresh: bool,
    /// Where the master's communication steps lie in the control period, and the inputs
    /// sampled at its start.
    clock: SampleHold,
    held_action: Vec<f64>,
    held_reset: bool,
}

impl CartPolePlantFmu {
    pub fn new(task: PlantTask, task_text: &str) -> Result<Self, FmuError> {
        Self::with_guid(task, plant_guid(task_text))
    }

    fn with_guid(task: PlantTask, guid: String) -> Result<Self, FmuError> {
        let plant = CartPole::new(task.clone()).map_err(|e| FmuError::new(e.to_string()))?;
        let mut observation = vec![0.0; task.state_dim()];
        plant.observe(&mut observation);
        Ok(CartPolePlantFmu {
            guid,
            variables: plant_variables(&task),
            action: vec![0.0; task.action_dim()],
            seeds: episode_seeds(0),
            seed: 0,
            reset: false,
            touched: false,
            episodes: 0,
            fresh: false,
            clock: SampleHold::new(task.control_dt),
            held_action: vec![0.0; task.action_dim()],
            held_reset: false,
            observation,
            plant,
            task,
        })
    }

    pub fn guid(&self) -> &str {
        &self.guid
    }
}

impl FmuModel for CartPolePlantFmu {
    fn instantiate(resources: Option<&Path>, guid: &str, _log: &Logger) -> Result<Self, FmuError> {
        let dir = resources.ok_or_else(|| FmuError::new("no fmuResourceLocation"))?;
        let path = dir.join(limbic_fmi::layout::TASK_FILE);
        let text = std::fs::read_to_string(&path)
            .map_err(|e| FmuError::new(format!("cannot read {}: {e}", path.display())))?;
        let task = PlantTask::from_json(&text, &path.display().to_string())
            .map_err(|e| FmuError::new(e.to_string()))?;
        let model = CartPolePlantFmu::new(task, &text)?;
        if model.guid != guid {
            return Err(FmuError::new(format!(
                "fmuGUID {guid} does not match this FMU's {}",
                model.guid
            )));
        }
        Ok(model)
    }

    fn variables(&self) -> &[Variable] {
        &self.variables
    }

    fn exit_initialization(&mut self, _log: &Logger) -> Result<(), FmuError> {
        self.seeds = episode_seeds(self.seed as u64);
        self.plant.reset(self.seeds.next_u64());
        self.plant.observe(&mut self.observation);
        self.episodes = 1;
        self.touched = false;
        self.fresh = true;
        Ok(())
    }

    fn get_real(&self, vr: u32) -> f64 {
        let (n, m) = (self.observation.len() as u32, self.action.len() as u32);
        match vr {
            v if v < n => self.observation[v as usize],
            v if v < n + m => self.action[(v - n) as usize],
            _ => f64::NAN,
        }
    }

    fn get_integer(&self, vr: u32) -> i32 {
        match vr {
            SEED => self.seed,
            EPISODES => self.episodes,
            _ => 0,
        }
    }

    fn get_boolean(&self, vr: u32) -> bool {
        match vr {
            TOUCHED_LIMIT => self.touched,
            RESET => self.reset,
            _ => false,
        }
    }

    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), FmuError> {
        // The FMI layer passes only declared references: the Real inputs are the actions.
        let n = self.observation.len() as u32;
        match vr
            .checked_sub(n)
            .and_then(|j| self.action.get_mut(j as usize))
        {
            Some(a) => *a = value,
            None => return Err(FmuError::new(format!("Real {vr} cannot be set"))),
        }
        Ok(())
    }

    fn set_integer(&mut self, _vr: u32, value: i32) -> Result<(), FmuError> {
        self.seed = value;
        Ok(())
    }

    fn set_boolean(&mut self, _vr: u32, value: bool) -> Result<(), FmuError> {
        self.reset = value;
        Ok(())
    }

    fn do_step(&mut self, _time: f64, step: f64, _log: &Logger) -> Result<(), FmuError> {
        let tick = self.clock.check(step, "this plant")?;
        if tick.starts_period {
            self.held_action.copy_from_slice(&self.action);
            self.held_reset = self.reset;
        }
        if tick.ends_period {
            self.end_period()?;
        }
        self.clock.commit(tick);
        Ok(())
    }

    fn reset(&mut self) -> Result<(), FmuError> {
        *self = CartPolePlantFmu::with_guid(self.task.clone(), self.guid.clone())?;
        Ok(())
    }

    /// rapier's internal solver state is not captured, so the plant offers no FMU state.
    fn has_state(&self) -> bool {
        false
    }

    fn save_state(&self) -> Vec<u8> {
        Vec::new()
    }

    fn check_state(&self, _bytes: &[u8]) -> Result<(), FmuError> {
        Err(FmuError::new("no FMU state"))
    }

    fn restore_state(&mut self, _bytes: &[u8], _log: &Logger) -> Result<(), FmuError> {
        Err(FmuError::new("no FMU state"))
    }
}

impl CartPolePlantFmu {
    /// One whole control period with the inputs sampled at its start.
    fn end_period(&mut self) -> Result<(), FmuError> {
        if self.held_reset {
            if !self.fresh {
                self.plant.reset(self.seeds.next_u64());
                self.episodes += 1;
                self.fresh = true;
            }
            self.touched = false;
        } else {
            self.plant
                .step(&self.held_action)
                .map_err(|e| FmuError::new(e.to_string()))?;
            self.touched = self.plant.touched_limit();
            self.fresh = false;
        }
        self.plant.observe(&mut self.observation);
        Ok(())
    }
}
