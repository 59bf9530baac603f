//! The paper's figures that a task file defines (`experiments.figures`, keyed by the figure's
//! number): which runs each needs and what it draws. The cart-pole defines Figs. 7–9, the
//! Jaco arm Figs. 11–14; `limbic experiment --task T --figure N` looks the figure up here.

use limbic::agent::Method;
use limbic::config::parse_value;
use limbic::task::TaskConfig;
use limbic::ConfigError;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum FigureSpec {
    /// The return per episode of each method, mean ± std over seeds, and a table of episodes
    /// to first solve, final return and decision time. `wirings` add emotion-modulated rows
    /// with settings of their own (as in `Variants`).
    Returns {
        caption: String,
        methods: Vec<Method>,
        #[serde(default)]
        wirings: Vec<Wiring>,
    },
    /// The emotion e and the horizon H over the steps of the given episodes (1-based) of the
    /// seed-0 emotion-modulated run.
    EmotionTraces {
        caption: String,
        episodes: Vec<usize>,
    },
    /// The path of a point (three observation variables) during the last episode of each
    /// method's seed-0 run, in 3-D and from above and the side, with the goal.
    Trajectories {
        caption: String,
        methods: Vec<Method>,
        position: [String; 3],
        goal: [f64; 3],
    },
    /// The change experiment: from episode `at_episode` (1-based) on, the fields of `plant`
    /// replace the task's plant parameters; returns and mean horizons per episode around it
    /// (`wirings` as in `Returns`).
    Change {
        caption: String,
        methods: Vec<Method>,
        #[serde(default)]
        wirings: Vec<Wiring>,
        at_episode: usize,
        plant: serde_json::Map<String, serde_json::Value>,
    },
    /// The generality experiment: every method on every variant of the task (a variant is a
    /// set of `--set` overrides: plant parameters, declared ranges, another engine), one
    /// configuration for all of them; per variant the returns figure's summary, and one table
    /// and figure over all. `wirings` add emotion-modulated rows with settings of their own
    /// (the paper's wiring beside the task's), each in a folder of its own.
    Variants {
        caption: String,
        methods: Vec<Method>,
        #[serde(default)]
        wirings: Vec<Wiring>,
        variants: Vec<TaskVariant>,
    },
}

/// One variant of the task in the generality experiment.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskVariant {
    /// A short name: the variant's folder under the experiment's `--out`.
    pub name: String,
    pub description: String,
    /// `--set` paths and their values (JSON). They are applied in the order of their paths
    /// (a JSON object keeps no order here), so two entries must not set the same field.
    pub set: serde_json::Map<String, serde_json::Value>,
}

/// A row with settings of its own (e.g. `controller.emotion.variant`): the emotion-modulated
/// controller unless `method` names another (e.g. six-step MB with its plans held).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wiring {
    pub name: String,
    #[serde(default = "emotion_method")]
    pub method: limbic::agent::Method,
    pub set: serde_json::Map<String, serde_json::Value>,
}

fn emotion_method() -> limbic::agent::Method {
    limbic::agent::Method::Emotion
}

/// `task` with `set` applied as `--set` overrides would be (the result passes the task
/// file's checks, or the error says which variant broke them).
pub fn task_with(
    task: &TaskConfig,
    set: &serde_json::Map<String, serde_json::Value>,
    what: &str,
) -> Result<TaskConfig, ConfigError> {
    let mut value = serde_json::to_value(task).expect("a task serialises");
    for (path, v) in set {
        crate::tasks::apply_set(&mut value, &format!("{path}={v}"), &task.source)?;
    }
    TaskConfig::from_json(&value.to_string(), &format!("{} ({what})", task.source))
}

/// The figure `number` of `task`, or an error listing the ones it defines.
pub fn figure_spec(task: &TaskConfig, key: &str) -> Result<FigureSpec, ConfigError> {
    let figures = task
        .experiments
        .get("figures")
        .cloned()
        .unwrap_or(serde_json::Value::Null);
    let Some(value) = figures.get(key) else {
        let known = figure_keys(task);
        return Err(ConfigError::Invalid {
            file: task.source.clone(),
            field: "experiments.figures".into(),
            message: format!(
                "task {} defines no figure {key} (it defines: {})",
                task.name,
                if known.is_empty() {
                    "none".to_string()
                } else {
                    known.join(", ")
                }
            ),
        });
    };
    let spec: FigureSpec = parse_value(value, &task.source, &format!("experiments.figures.{key}"))?;
    let field = format!("experiments.figures.{key}");
    let fail = |message: String| ConfigError::Invalid {
        file: task.source.clone(),
        field: field.clone(),
        message,
    };
    let check_method = |m: &Method| match m {
        Method::Mb { horizon } | Method::Ilqr { horizon }
            if *horizon > task.controller.max_horizon =>
        {
            Err(fail(format!(
                "horizon {horizon} exceeds controller.max_horizon {}",
                task.controller.max_horizon
            )))
        }
        _ => Ok(()),
    };
    match &spec {
        FigureSpec::Returns { methods, .. }
        | FigureSpec::Trajectories { methods, .. }
        | FigureSpec::Change { methods, .. }
        | FigureSpec::Variants { methods, .. } => {
            if methods.is_empty() {
                return Err(fail("lists no methods".into()));
            }
            methods.iter().try_for_each(check_method)?;
        }
        FigureSpec::EmotionTraces { episodes, .. } => {
            if episodes.is_empty() || episodes.contains(&0) {
                return Err(fail(
                    "episodes must be a non-empty list of 1-based episode numbers".into(),
                ));
            }
        }
    }
    if let FigureSpec::Change {
        at_episode, plant, ..
    } = &spec
    {
        if *at_episode < 2 {
            return Err(fail("at_episode must be 2 or later (1-based)".into()));
        }
        let section = task.plant.as_object();
        if let Some(k) = plant
            .keys()
            .find(|k| !section.is_some_and(|s| s.contains_key(*k)))
        {
            return Err(fail(format!("the plant has no parameter {k:?} to change")));
        }
    }
    if let FigureSpec::Variants { variants, .. } = &spec {
        let mut names = std::collections::BTreeSet::new();
        for v in variants {
            if !safe_name(&v.name) || !names.insert(v.name.clone()) {
                return Err(fail(format!(
                    "variant names must be unique, non-empty and of letters, digits, _ and - \
                     (a folder each): {:?}",
                    v.name
                )));
            }
            task_with(task, &v.set, &format!("variant {}", v.name))?;
        }
        if variants.is_empty() {
            return Err(fail("lists no variants".into()));
        }
    }
    if let FigureSpec::Returns { wirings, .. }
    | FigureSpec::Change { wirings, .. }
    | FigureSpec::Variants { wirings, .. } = &spec
    {
        let mut names = std::collections::BTreeSet::new();
        for w in wirings {
            if !safe_name(&w.name) || !names.insert(w.name.clone()) {
                return Err(fail(format!(
                    "wiring names must be unique, non-empty and of letters, digits, _ and - \
                     (a folder each): {:?}",
                    w.name
                )));
            }
            task_with(task, &w.set, &format!("wiring {}", w.name))?;
        }
    }
    if let FigureSpec::Trajectories { position, .. } = &spec {
        for name in position {
            if !task.observation.iter().any(|v| &v.name == name) {
                return Err(fail(format!("no observation named {name:?}")));
            }
        }
    }
    Ok(spec)
}

/// A name that can be a folder: non-empty, of ASCII letters, digits, `_` and `-`.
fn safe_name(name: &str) -> bool {
    !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}

/// The keys of the figures a task defines: numbers in order, then named ones (`change`).
pub fn figure_keys(task: &TaskConfig) -> Vec<String> {
    let mut keys: Vec<String> = task
        .experiments
        .get("figures")
        .and_then(|f| f.as_object())
        .map(|m| m.keys().cloned().collect())
        .unwrap_or_default();
    keys.sort_by_key(|k| (k.parse::<u64>().map_or(u64::MAX, |n| n), k.clone()));
    keys
}

/// The file stem of figure `key`'s outputs: `figure7`, or the name itself (`change`).
pub fn file_stem(key: &str) -> String {
    if key.parse::<u64>().is_ok() {
        format!("figure{key}")
    } else {
        key.to_string()
    }
}
