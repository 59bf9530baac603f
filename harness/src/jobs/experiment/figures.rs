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
    /// to first solve, final return and decision time.
    Returns {
        caption: String,
        methods: Vec<Method>,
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
}

/// The figure `number` of `task`, or an error listing the ones it defines.
pub fn figure_spec(task: &TaskConfig, number: u32) -> Result<FigureSpec, ConfigError> {
    let figures = task
        .experiments
        .get("figures")
        .cloned()
        .unwrap_or(serde_json::Value::Null);
    let key = number.to_string();
    let Some(value) = figures.get(&key) else {
        let known: Vec<String> = figure_numbers(task).iter().map(|n| n.to_string()).collect();
        return Err(ConfigError::Invalid {
            file: task.source.clone(),
            field: "experiments.figures".into(),
            message: format!(
                "task {} defines no figure {number} (it defines: {})",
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
        FigureSpec::Returns { methods, .. } | FigureSpec::Trajectories { methods, .. } => {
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
    if let FigureSpec::Trajectories { position, .. } = &spec {
        for name in position {
            if !task.observation.iter().any(|v| &v.name == name) {
                return Err(fail(format!("no observation named {name:?}")));
            }
        }
    }
    Ok(spec)
}

/// The numbers of the figures a task defines, in order.
pub fn figure_numbers(task: &TaskConfig) -> Vec<u32> {
    let mut n: Vec<u32> = task
        .experiments
        .get("figures")
        .and_then(|f| f.as_object())
        .map(|m| m.keys().filter_map(|k| k.parse().ok()).collect())
        .unwrap_or_default();
    n.sort_unstable();
    n
}
