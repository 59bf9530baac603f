//! The controller FMU's variables, made from the task configuration. The task-sized blocks are
//! laid out from the task's dimensions, one after the other from 0 (see [`Layout`]); the
//! controller's own signals and parameters sit at fixed references above any task's blocks, so
//! that a master that knows them for one task knows them for all, and no task can collide with
//! them (the description generator checks that every reference is unique).

use limbic::task::{TaskConfig, MAX_COMPONENTS};
use limbic_fmi::{Causality, VarType, Variability, Variable};

/// Where the task-sized blocks lie: observation i at i, the reward input after the observations,
/// action j after the reward.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Layout {
    pub observations: u32,
    pub actions: u32,
}

impl Layout {
    pub fn of(task: &TaskConfig) -> Self {
        Self::new(task.observation.len(), task.action.len())
    }

    pub fn new(observations: usize, actions: usize) -> Self {
        Self {
            observations: observations as u32,
            actions: actions as u32,
        }
    }

    pub fn observation(&self, i: usize) -> u32 {
        i as u32
    }

    pub fn reward(&self) -> u32 {
        self.observations
    }

    pub fn action(&self, j: usize) -> u32 {
        self.observations + 1 + j as u32
    }

    /// One past the last task-sized reference.
    pub fn end(&self) -> u32 {
        self.observations + 1 + self.actions
    }
}

/// The controller's fixed references start here: above the largest blocks a task may declare
/// (the plant FMU's start there too).
pub use limbic_fmi::layout::FIXED_BASE;
const _: () = assert!((2 * MAX_COMPONENTS as u32) < FIXED_BASE);

pub const DECISION_TIME: u32 = FIXED_BASE + 300;
pub const EMOTION: u32 = FIXED_BASE + 301;
pub const SPE: u32 = FIXED_BASE + 302;
pub const RPE: u32 = FIXED_BASE + 303;
pub const EPISODE_RETURN: u32 = FIXED_BASE + 304;
pub const REWARD_OUT: u32 = FIXED_BASE + 305;
pub const CRITIC_LOSS: u32 = FIXED_BASE + 306;
pub const ERS: u32 = FIXED_BASE + 307;
pub const SPE_RAW: u32 = FIXED_BASE + 308;
pub const RPE_RAW: u32 = FIXED_BASE + 309;
pub const EXPLORATION_STD: u32 = FIXED_BASE + 400;
pub const EMOTION_GAIN: u32 = FIXED_BASE + 401;
pub const DECISION_BUDGET: u32 = FIXED_BASE + 402;
pub const ERS_GAIN: u32 = FIXED_BASE + 403;
pub const METHOD: u32 = FIXED_BASE + 500;
pub const HORIZON: u32 = FIXED_BASE + 501;
pub const MAX_HORIZON: u32 = FIXED_BASE + 502;
pub const SEED: u32 = FIXED_BASE + 503;
pub const ILQR_HORIZON: u32 = FIXED_BASE + 504;
pub const MAX_ITERATIONS: u32 = FIXED_BASE + 505;
pub const EMOTION_VARIANT: u32 = FIXED_BASE + 506;
pub const ACTION_DELAY: u32 = FIXED_BASE + 507;
pub const INPUT_POLICY: u32 = FIXED_BASE + 508;
pub const LEARNING_MODE: u32 = FIXED_BASE + 509;
pub const TAKEOVER_STEPS: u32 = FIXED_BASE + 510;
pub const LEARN_EVERY_STEPS: u32 = FIXED_BASE + 511;
pub const HORIZON_USED: u32 = FIXED_BASE + 600;
pub const ITERATIONS: u32 = FIXED_BASE + 601;
pub const EPISODES: u32 = FIXED_BASE + 602;
pub const STEPS: u32 = FIXED_BASE + 603;
pub const KEPT_OUT: u32 = FIXED_BASE + 604;
pub const OUT_OF_RANGE: u32 = FIXED_BASE + 605;
pub const EPISODE_END: u32 = FIXED_BASE + 700;
pub const LEARNING: u32 = FIXED_BASE + 800;
pub const EXTERNAL_REWARD: u32 = FIXED_BASE + 801;

/// `method`'s codes.
pub const METHODS: [&str; 4] = ["mf", "mb", "ilqr", "emotion"];

/// The `method` parameter's code for `method`.
pub fn method_code(method: limbic::agent::Method) -> i32 {
    METHODS
        .iter()
        .position(|m| *m == method.name())
        .unwrap_or(3) as i32
}

/// The Integer parameters that select `method` in the controller FMU: its code and, for mb and
/// ilqr, its horizon.
pub fn method_parameters(method: limbic::agent::Method) -> Vec<(u32, i32)> {
    use limbic::agent::Method;
    let mut params = vec![(METHOD, method_code(method))];
    match method {
        Method::Mb { horizon } => params.push((HORIZON, horizon as i32)),
        Method::Ilqr { horizon } => params.push((ILQR_HORIZON, horizon as i32)),
        Method::Emotion => {}
    }
    params
}

fn bool_start(b: bool) -> &'static str {
    if b {
        "true"
    } else {
        "false"
    }
}

/// An observation's start value: 0, or the range's nearest end when 0 lies outside it (a joint
/// angle whose range is [0.62, 5.66] starts at 0.62).
pub fn observation_start(min: f64, max: f64) -> f64 {
    0.0f64.clamp(min, max)
}

/// The variable table of `task`'s controller FMU.
pub fn controller_variables(task: &TaskConfig) -> Vec<Variable> {
    use Causality::*;
    use VarType::*;
    use Variability::*;
    let c = &task.controller;
    let layout = Layout::of(task);
    let mut b = Vec::new();
    for (i, v) in task.observation.iter().enumerate() {
        b.push(
            Variable::new(
                format!("observation.{}", v.name),
                layout.observation(i),
                Real,
                (Input, Continuous),
                format!(
                    "Observed {} (set before each fmi2DoStep, read at each control instant; a \
                     finite value outside [min, max] is taken with a warning and clamped, or \
                     refused: see input_policy)",
                    v.description
                ),
            )
            .unit(v.unit.as_deref())
            .range(Some(v.min), Some(v.max))
            // Inside the range, so that a master that sets no inputs runs the FMU as described.
            .start(match observation_start(v.min, v.max) {
                0.0 => "0".to_string(),
                s => format!("{s:?}"),
            }),
        );
    }
    b.push(Variable::new(
        "reward",
        layout.reward(),
        Real,
        (Input, Continuous),
        "Reward of the transition into this step's observation; read only when \
         external_reward is true (otherwise the task's quadratic reward is computed inside)",
    ));
    b.push(
        Variable::new(
            "episode_end",
            EPISODE_END,
            Boolean,
            (Input, Discrete),
            "True in the step whose observation ends the episode (read at a control instant): \
         the FMU records the last transition, learns (when learning is on), outputs no new \
         action, and starts the next episode at the following control instant",
        )
        .start(bool_start(false)),
    );
    for (j, a) in task.action.iter().enumerate() {
        b.push(
            Variable::new(
                format!("action.{}", a.name),
                layout.action(j),
                Real,
                (Output, Discrete),
                format!(
                    "Command: {} in [{}, {}], decided at each control instant from that step's \
                 inputs and held until the next one",
                    a.description, a.min, a.max
                ),
            )
            .unit(a.unit.as_deref())
            .range(Some(a.min), Some(a.max)),
        );
    }
    let outputs: [(&str, u32, &str, Option<&str>); 10] = [
        ("decision_time", DECISION_TIME, "Wall time of this step's decision", Some("s")),
        ("emotion", EMOTION, "Emotion e = x_CeM of the amygdala network (eq 47; 0 unless method = emotion)", None),
        ("spe", SPE, "Squashed state prediction error fed to the amygdala (eq 45; 0 unless method = emotion)", None),
        ("rpe", RPE, "Squashed reward prediction error fed to the amygdala (eq 46; 0 unless method = emotion)", None),
        ("episode_return", EPISODE_RETURN, "Sum of the rewards of this episode so far (of the episode just ended, in an episode_end step)", None),
        ("reward_last", REWARD_OUT, "Reward of the last transition (computed or the reward input)", None),
        ("critic_loss", CRITIC_LOSS, "Critic's TD loss after the last episode's learning", None),
        ("ers", ERS, "Episodic reinforcing signal of the last episode's end (method emotion)", None),
        ("spe_raw", SPE_RAW, "The raw state prediction error behind spe: eq (45)'s KL, against the model's residual in variant 1 (method emotion)", None),
        ("rpe_raw", RPE_RAW, "The raw reward prediction error behind rpe: the critic's squared TD error, eq (46) (method emotion)", None),
    ];
    for (name, vr, description, unit) in outputs {
        b.push(Variable::new(name, vr, Real, (Output, Discrete), description).unit(unit));
    }
    let int_outputs = [
        (
            "horizon_used",
            HORIZON_USED,
            "Planning horizon H of this step's decision (0 = model-free GAC policy)",
        ),
        (
            "iterations",
            ITERATIONS,
            "iLQR iterations of this step's decision",
        ),
        (
            "episodes",
            EPISODES,
            "Episodes completed (ended by episode_end)",
        ),
        ("steps", STEPS, "Decisions made in the current episode"),
        (
            "kept_out",
            KEPT_OUT,
            "Transitions of this episode (of the episode just ended, in an episode_end step) \
             kept out of training as outliers: far from every value seen and not predicted by \
             the model (controller.outlier_z)",
        ),
        (
            "out_of_range",
            OUT_OF_RANGE,
            "Transitions of this episode (of the episode just ended, in an episode_end step) \
             with an observation outside its declared range: decided on clamped values and kept \
             out of training (input_policy = 0)",
        ),
    ];
    for (name, vr, description) in int_outputs {
        b.push(Variable::new(
            name,
            vr,
            Integer,
            (Output, Discrete),
            description,
        ));
    }
    let method_code = method_code(c.method);
    b.push(
        Variable::new(
            "method",
            METHOD,
            Integer,
            (Parameter, Fixed),
            "Controller: 0 = mf (model-free GAC policy, H = 0), 1 = mb (H-step model-based with \
         the horizon parameter), 2 = ilqr (H = ilqr_horizon, no terminal value), \
         3 = emotion (the amygdala sets H up to max_horizon)",
        )
        .start(method_code.to_string())
        .range(Some(0.0), Some(3.0)),
    );
    b.push(
        Variable::new(
            "horizon",
            HORIZON,
            Integer,
            (Parameter, Fixed),
            "Fixed planning horizon H of method mb",
        )
        .start(c.mb_horizon.to_string())
        .range(Some(0.0), Some(c.max_horizon as f64)),
    );
    b.push(
        Variable::new(
            "ilqr_horizon",
            ILQR_HORIZON,
            Integer,
            (Parameter, Fixed),
            "Horizon of method ilqr (the paper's baseline uses 25)",
        )
        .start(c.ilqr_horizon.to_string())
        .range(Some(1.0), Some(c.max_horizon as f64)),
    );
    b.push(
        Variable::new(
            "max_horizon",
            MAX_HORIZON,
            Integer,
            (Parameter, Fixed),
            "H_max of eq (47): the emotion's longest horizon (method emotion)",
        )
        .start(c.emotion.h_max.to_string())
        .range(Some(0.0), Some(c.max_horizon as f64)),
    );
    b.push(
        Variable::new(
            "emotion_gain",
            EMOTION_GAIN,
            Real,
            (Parameter, Fixed),
            "k of eq (47): H = clamp(round(H_max - k e), 0, H_max)",
        )
        .start(format!("{:?}", c.emotion.k))
        .range(Some(0.0), None),
    );
    b.push(
        Variable::new(
            "emotion_variant",
            EMOTION_VARIANT,
            Integer,
            (Parameter, Fixed),
            "How the prediction errors reach the amygdala: 0 = the paper's wiring (tanh-squashed \
         SPE against observation_std excites LA, RPE drives E_ILv), 1 = limbic's (errors \
         normalised by the model's residual and running statistics; surprise and failed \
         episodes lengthen the horizon)",
        )
        .start(match c.emotion.variant {
            limbic::emotion::Variant::Paper => "0",
            limbic::emotion::Variant::Limbic => "1",
        })
        .range(Some(0.0), Some(1.0)),
    );
    b.push(
        Variable::new(
            "action_delay",
            ACTION_DELAY,
            Integer,
            (Parameter, Fixed),
            "Control periods before an action output is applied: 0 when the master steps this FMU \
         before the plant and hands the plant its fresh output (Gauss-Seidel), 1 when it steps \
         every FMU from the previous communication point's values (Jacobi: libcosim, ecos, \
         OMSimulator's default) — the controller then pairs each transition with the action \
         really applied and decides for the state after the pending action",
        )
        .start(c.action_delay.to_string())
        .range(Some(0.0), Some(1.0)),
    );
    b.push(
        Variable::new(
            "input_policy",
            INPUT_POLICY,
            Integer,
            (Parameter, Tunable),
            "A finite observation outside its declared [min, max]: 0 = warn (fmi2Warning and a \
         log line; the decision uses the value clamped into the range and the transitions \
         touching it are kept out of training, counted in out_of_range), 1 = refuse \
         (fmi2Error). NaN and ±Inf are refused either way",
        )
        .start(match c.input_policy {
            limbic::agent::InputPolicy::Warn => "0",
            limbic::agent::InputPolicy::Refuse => "1",
        })
        .range(Some(0.0), Some(1.0)),
    );
    b.push(
        Variable::new(
            "learning_mode",
            LEARNING_MODE,
            Integer,
            (Parameter, Fixed),
            "Where learning runs: 0 = blocking (the episode-ending fmi2DoStep returns when \
         learning is done), 1 = background (it returns at once; a worker thread trains copies \
         on a snapshot of the data while the controller acts with the networks it has, and the \
         new ones take over at the takeover_steps-th step, waiting there only if the worker is \
         not finished: the run does not depend on the machine's speed)",
        )
        .start(match c.learning {
            limbic::agent::LearningMode::Blocking => "0",
            limbic::agent::LearningMode::Background => "1",
        })
        .range(Some(0.0), Some(1.0)),
    );
    b.push(
        Variable::new(
            "takeover_steps",
            TAKEOVER_STEPS,
            Integer,
            (Parameter, Fixed),
            "learning_mode 1: the control steps after a learning starts at which its networks \
         take over; -1 = at the next learning's start (the next episode_end)",
        )
        .start(c.takeover_steps.map_or(-1, |n| n as i64).to_string())
        .range(Some(-1.0), Some(i32::MAX as f64)),
    );
    b.push(
        Variable::new(
            "learn_every_steps",
            LEARN_EVERY_STEPS,
            Integer,
            (Parameter, Fixed),
            "Learn every this many recorded transitions as well as at each episode_end (a \
         running process that never ends an episode); 0 = at episode ends only",
        )
        .start(c.learn_every_steps.unwrap_or(0).to_string())
        .range(Some(0.0), Some(i32::MAX as f64)),
    );
    b.push(
        Variable::new(
            "ers_gain",
            ERS_GAIN,
            Real,
            (Parameter, Fixed),
            "Variant 1: tonic E_ILv through the next episode per unit of negative episodic \
         reinforcing signal (an episode worse than usual makes the next one plan more)",
        )
        .start(format!("{:?}", c.emotion.ers_gain))
        .range(Some(0.0), None),
    );
    b.push(
        Variable::new(
            "seed",
            SEED,
            Integer,
            (Parameter, Fixed),
            "Seed of every random draw (initial weights, exploration, minibatches)",
        )
        .range(Some(0.0), None),
    );
    b.push(
        Variable::new(
            "exploration_std",
            EXPLORATION_STD,
            Real,
            (Parameter, Tunable),
            "Standard deviation of the Gaussian exploration noise added to actions while learning",
        )
        .start(format!("{:?}", c.exploration_std))
        .range(Some(0.0), None),
    );
    b.push(
        Variable::new(
            "decision_budget",
            DECISION_BUDGET,
            Real,
            (Parameter, Tunable),
            "Wall-clock budget of one decision (0 = none): planning stops before it would be \
         exceeded and returns the best plan so far (never worse under the model than the \
         actor's); method emotion caps its horizon by what fits. Decisions then depend on the \
         machine's speed",
        )
        .start(format!(
            "{:?}",
            c.decision_budget_us.map_or(0.0, |us| us * 1e-6)
        ))
        .unit(Some("s"))
        .range(Some(0.0), None),
    );
    b.push(
        Variable::new(
            "max_iterations_per_decision",
            MAX_ITERATIONS,
            Integer,
            (Parameter, Tunable),
            "iLQR iterations per decision (-1 = the task's ilqr.max_iterations): the anytime \
         planner, deterministic",
        )
        .start(
            c.max_iterations_per_decision
                .map_or(-1, |i| i as i64)
                .to_string(),
        )
        .range(Some(-1.0), None),
    );
    b.push(
        Variable::new(
            "learning",
            LEARNING,
            Boolean,
            (Parameter, Tunable),
            "Learn from experience: store transitions, explore, train at each episode_end. \
         Off: greedy decisions, nothing learned changes",
        )
        .start(bool_start(true)),
    );
    b.push(
        Variable::new(
            "external_reward",
            EXTERNAL_REWARD,
            Boolean,
            (Parameter, Fixed),
            "Take rewards from the reward input instead of the task's quadratic reward",
        )
        .start(bool_start(false)),
    );
    b
}
