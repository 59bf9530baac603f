//! `experiments.run.solved` of a task file: when an episode counts as solved.
//!
//! * `upright` (the cart-pole): an observation variable stays above a threshold for a number of
//!   consecutive steps, optionally without the plant touching a hard limit in that stretch.
//! * `reach` (the Jaco arm): the point given by three observation variables ends the episode
//!   within a distance of a goal.

use limbic::config::Check;
use limbic::task::TaskConfig;
use limbic::ConfigError;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Upright {
    pub observation: String,
    pub above: f64,
    pub consecutive_steps: usize,
    pub without_limit_contact: bool,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Reach {
    /// The observation variables holding the point's x, y, z.
    pub position: [String; 3],
    pub goal: [f64; 3],
    /// m.
    pub within: f64,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum SolvedCriterion {
    Upright(Upright),
    Reach(Reach),
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RunSettings {
    solved: SolvedCriterion,
}

#[derive(Debug, Clone)]
enum Rule {
    Upright {
        index: usize,
        above: f64,
        consecutive: usize,
        without_limit_contact: bool,
    },
    Reach {
        index: [usize; 3],
        goal: [f64; 3],
        within: f64,
    },
}

/// Follows one episode step by step and says whether it was solved.
#[derive(Debug, Clone)]
pub struct SolvedJudge {
    rule: Rule,
    run: usize,
    longest: usize,
    distance: f64,
}

impl SolvedJudge {
    pub fn from_task(task: &TaskConfig) -> Result<Self, ConfigError> {
        let s: RunSettings = crate::tasks::experiment_settings(task, "run")?;
        let c = Check::new(&task.source).section("experiments.run.solved");
        let find = |field: &str, name: &str| {
            task.observation
                .iter()
                .position(|v| v.name == name)
                .ok_or_else(|| c.fail(field, format!("no observation named {name:?}")))
        };
        let rule = match s.solved {
            SolvedCriterion::Upright(u) => {
                c.count(
                    "upright.consecutive_steps",
                    u.consecutive_steps,
                    1,
                    task.episode_steps,
                )?;
                c.all_finite("upright.above", &[u.above])?;
                Rule::Upright {
                    index: find("upright.observation", &u.observation)?,
                    above: u.above,
                    consecutive: u.consecutive_steps,
                    without_limit_contact: u.without_limit_contact,
                }
            }
            SolvedCriterion::Reach(r) => {
                c.all_finite("reach.goal", &r.goal)?;
                c.positive("reach.within", r.within)?;
                Rule::Reach {
                    index: [
                        find("reach.position[0]", &r.position[0])?,
                        find("reach.position[1]", &r.position[1])?,
                        find("reach.position[2]", &r.position[2])?,
                    ],
                    goal: r.goal,
                    within: r.within,
                }
            }
        };
        Ok(SolvedJudge {
            rule,
            run: 0,
            longest: 0,
            distance: f64::NAN,
        })
    }

    pub fn start_episode(&mut self) {
        self.run = 0;
        self.longest = 0;
        self.distance = f64::NAN;
    }

    /// The observation after a step, and whether that step touched a hard limit.
    pub fn observe(&mut self, obs: &[f64], touched_limit: bool) {
        match &self.rule {
            Rule::Upright {
                index,
                above,
                without_limit_contact,
                ..
            } => {
                let ok = obs[*index] > *above && !(*without_limit_contact && touched_limit);
                self.run = if ok { self.run + 1 } else { 0 };
                self.longest = self.longest.max(self.run);
            }
            Rule::Reach { index, goal, .. } => {
                self.distance = (0..3)
                    .map(|k| (obs[index[k]] - goal[k]).powi(2))
                    .sum::<f64>()
                    .sqrt();
            }
        }
    }

    pub fn solved(&self) -> bool {
        match &self.rule {
            Rule::Upright { consecutive, .. } => self.longest >= *consecutive,
            Rule::Reach { within, .. } => self.distance < *within,
        }
    }

    /// Upright rule: the longest stretch meeting it, in steps (0 for `reach`).
    pub fn longest_stretch(&self) -> usize {
        self.longest
    }

    /// Reach rule: the distance to the goal after the last step observed.
    pub fn distance(&self) -> Option<f64> {
        matches!(self.rule, Rule::Reach { .. }).then_some(self.distance)
    }
}
