//! The controller FMU's variables, made from the task configuration: the observation and the
//! action components by name, then the controller's signals and parameters. Value references
//! are fixed per role (observations from 0, actions from 200, ...) so that a master that knows
//! one task's layout knows them all.

use crate::fmi::{Causality, VarType, Variability, Variable};
use crate::task::TaskConfig;

pub const OBSERVATION: u32 = 0;
pub const REWARD_IN: u32 = 100;
pub const ACTION: u32 = 200;
pub const DECISION_TIME: u32 = 300;
pub const EMOTION: u32 = 301;
pub const SPE: u32 = 302;
pub const RPE: u32 = 303;
pub const EPISODE_RETURN: u32 = 304;
pub const REWARD_OUT: u32 = 305;
pub const CRITIC_LOSS: u32 = 306;
pub const ERS: u32 = 307;
pub const EXPLORATION_STD: u32 = 400;
pub const EMOTION_GAIN: u32 = 401;
pub const METHOD: u32 = 500;
pub const HORIZON: u32 = 501;
pub const MAX_HORIZON: u32 = 502;
pub const SEED: u32 = 503;
pub const ILQR_HORIZON: u32 = 504;
pub const HORIZON_USED: u32 = 600;
pub const ITERATIONS: u32 = 601;
pub const EPISODES: u32 = 602;
pub const STEPS: u32 = 603;
pub const EPISODE_END: u32 = 700;
pub const LEARNING: u32 = 800;
pub const EXTERNAL_REWARD: u32 = 801;

/// `method`'s codes.
pub const METHODS: [&str; 4] = ["mf", "mb", "ilqr", "emotion"];

struct Builder(Vec<Variable>);

impl Builder {
    #[allow(clippy::too_many_arguments)]
    fn add(
        &mut self,
        name: &str,
        vr: u32,
        ty: VarType,
        causality: Causality,
        variability: Variability,
        description: &str,
        unit: Option<&str>,
        start: String,
        range: (Option<f64>, Option<f64>),
    ) {
        self.0.push(Variable {
            name: name.to_string(),
            value_reference: vr,
            ty,
            causality,
            variability,
            description: description.to_string(),
            unit: unit.map(str::to_string),
            start,
            min: range.0,
            max: range.1,
        });
    }
}

fn bool_start(b: bool) -> String {
    (if b { "true" } else { "false" }).to_string()
}

/// The variable table of `task`'s controller FMU.
pub fn controller_variables(task: &TaskConfig) -> Vec<Variable> {
    use Causality::*;
    use VarType::*;
    use Variability::*;
    let c = &task.controller;
    let none = (None, None);
    let mut b = Builder(Vec::new());
    for (i, v) in task.observation.iter().enumerate() {
        b.add(
            &format!("observation.{}", v.name),
            OBSERVATION + i as u32,
            Real,
            Input,
            Continuous,
            &format!("Observed {} (set before each fmi2DoStep)", v.description),
            v.unit.as_deref(),
            "0".into(),
            none,
        );
    }
    b.add(
        "reward",
        REWARD_IN,
        Real,
        Input,
        Continuous,
        "Reward of the transition into this step's observation; read only when \
         external_reward is true (otherwise the task's quadratic reward is computed inside)",
        None,
        "0".into(),
        none,
    );
    b.add(
        "episode_end",
        EPISODE_END,
        Boolean,
        Input,
        Discrete,
        "True in the step whose observation ends the episode: the FMU records the last \
         transition, learns (when learning is on), outputs no new action, and starts the next \
         episode at the following step",
        None,
        bool_start(false),
        none,
    );
    for (j, a) in task.action.iter().enumerate() {
        b.add(
            &format!("action.{}", a.name),
            ACTION + j as u32,
            Real,
            Output,
            Discrete,
            &format!(
                "Command: {} in [{}, {}], computed from the inputs of this step; apply it \
                 until the next step",
                a.description, a.min, a.max
            ),
            a.unit.as_deref(),
            "0".into(),
            none,
        );
    }
    let outputs: [(&str, u32, &str, Option<&str>); 8] = [
        ("decision_time", DECISION_TIME, "Wall time of this step's decision", Some("s")),
        ("emotion", EMOTION, "Emotion e = x_CeM of the amygdala network (eq 47; 0 unless method = emotion)", None),
        ("spe", SPE, "Squashed state prediction error fed to the amygdala (eq 45; 0 unless method = emotion)", None),
        ("rpe", RPE, "Squashed reward prediction error fed to the amygdala (eq 46; 0 unless method = emotion)", None),
        ("episode_return", EPISODE_RETURN, "Sum of the rewards of this episode so far (of the episode just ended, in an episode_end step)", None),
        ("reward_last", REWARD_OUT, "Reward of the last transition (computed or the reward input)", None),
        ("critic_loss", CRITIC_LOSS, "Critic's TD loss after the last episode's learning", None),
        ("ers", ERS, "Episodic reinforcing signal of the last episode's end (method emotion)", None),
    ];
    for (name, vr, description, unit) in outputs {
        b.add(
            name,
            vr,
            Real,
            Output,
            Discrete,
            description,
            unit,
            "0".into(),
            none,
        );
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
    ];
    for (name, vr, description) in int_outputs {
        b.add(
            name,
            vr,
            Integer,
            Output,
            Discrete,
            description,
            None,
            "0".into(),
            none,
        );
    }
    let method_code = METHODS
        .iter()
        .position(|m| *m == c.method.name())
        .unwrap_or(3);
    b.add(
        "method",
        METHOD,
        Integer,
        Parameter,
        Fixed,
        "Controller: 0 = mf (model-free GAC policy, H = 0), 1 = mb (H-step model-based with \
         the horizon parameter), 2 = ilqr (H = ilqr_horizon, no terminal value), \
         3 = emotion (the amygdala sets H up to max_horizon)",
        None,
        method_code.to_string(),
        (Some(0.0), Some(3.0)),
    );
    b.add(
        "horizon",
        HORIZON,
        Integer,
        Parameter,
        Fixed,
        "Fixed planning horizon H of method mb",
        None,
        c.mb_horizon.to_string(),
        (Some(0.0), Some(c.max_horizon as f64)),
    );
    b.add(
        "ilqr_horizon",
        ILQR_HORIZON,
        Integer,
        Parameter,
        Fixed,
        "Horizon of method ilqr (the paper's baseline uses 25)",
        None,
        c.ilqr_horizon.to_string(),
        (Some(1.0), Some(c.max_horizon as f64)),
    );
    b.add(
        "max_horizon",
        MAX_HORIZON,
        Integer,
        Parameter,
        Fixed,
        "H_max of eq (47): the emotion's longest horizon (method emotion)",
        None,
        c.emotion.h_max.to_string(),
        (Some(0.0), Some(c.max_horizon as f64)),
    );
    b.add(
        "emotion_gain",
        EMOTION_GAIN,
        Real,
        Parameter,
        Fixed,
        "k of eq (47): H = clamp(round(H_max - k e), 0, H_max)",
        None,
        format!("{:?}", c.emotion.k),
        (Some(0.0), None),
    );
    b.add(
        "seed",
        SEED,
        Integer,
        Parameter,
        Fixed,
        "Seed of every random draw (initial weights, exploration, minibatches)",
        None,
        "0".into(),
        (Some(0.0), None),
    );
    b.add(
        "exploration_std",
        EXPLORATION_STD,
        Real,
        Parameter,
        Tunable,
        "Standard deviation of the Gaussian exploration noise added to actions while learning",
        None,
        format!("{:?}", c.exploration_std),
        (Some(0.0), None),
    );
    b.add(
        "learning",
        LEARNING,
        Boolean,
        Parameter,
        Tunable,
        "Learn from experience: store transitions, explore, train at each episode_end. \
         Off: greedy decisions, nothing learned changes",
        None,
        bool_start(true),
        none,
    );
    b.add(
        "external_reward",
        EXTERNAL_REWARD,
        Boolean,
        Parameter,
        Fixed,
        "Take rewards from the reward input instead of the task's quadratic reward",
        None,
        bool_start(false),
        none,
    );
    b.0
}
