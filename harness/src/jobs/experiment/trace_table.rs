//! The numbers of an emotion-trace figure (Figs. 9 and 13): per shown episode, what the text
//! says of its curves — the mean emotion, the squashed SPE's mean and maximum, the mean RPE,
//! the mean horizon and how many steps planned at all. Written as the figure's `<stem>.md`
//! and recomputed by `--summarise` from the traces its data file holds, so a sentence about
//! the figure can be checked against the figure's own data.

use crate::jobs::run::{EmotionTrace, RunReport};
use serde::{Deserialize, Serialize};

/// One shown episode, in numbers (means over its steps).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TracedEpisode {
    /// 1-based.
    pub episode: usize,
    pub ret: f64,
    pub solved: bool,
    pub steps: usize,
    pub mean_emotion: f64,
    pub mean_spe: f64,
    pub max_spe: f64,
    pub mean_rpe: f64,
    pub mean_horizon: f64,
    /// Steps that planned (H > 0).
    pub planning_steps: usize,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct TracesReport {
    pub figure: String,
    pub caption: String,
    pub task: String,
    pub seed: u64,
    pub episodes: Vec<TracedEpisode>,
}

fn mean(v: &[f64]) -> f64 {
    if v.is_empty() {
        f64::NAN
    } else {
        v.iter().sum::<f64>() / v.len() as f64
    }
}

/// The shown episodes' numbers; `traces` holds at least the shown episodes (0-based `episode`
/// inside), `run` the run they come from.
pub fn summarise(
    (task, figure, caption): (&str, &str, &str),
    run: &RunReport,
    traces: &[EmotionTrace],
    shown: &[usize],
) -> TracesReport {
    let episodes = shown
        .iter()
        .filter_map(|&e| {
            let t = traces.iter().find(|t| t.episode + 1 == e)?;
            let ep = run.episodes.get(e - 1)?;
            let horizon: Vec<f64> = t.horizon.iter().map(|&h| h as f64).collect();
            Some(TracedEpisode {
                episode: e,
                ret: ep.total_reward,
                solved: ep.solved,
                steps: t.emotion.len(),
                mean_emotion: mean(&t.emotion),
                mean_spe: mean(&t.spe),
                max_spe: t.spe.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                mean_rpe: mean(&t.rpe),
                mean_horizon: mean(&horizon),
                planning_steps: t.horizon.iter().filter(|&&h| h > 0).count(),
            })
        })
        .collect();
    TracesReport {
        figure: figure.into(),
        caption: caption.into(),
        task: task.into(),
        seed: run.seed,
        episodes,
    }
}

/// The Markdown table.
pub fn table(r: &TracesReport) -> String {
    let mut s = format!(
        "{} — Fig. {}: {} (seed {})\n\n\
         | episode | return | solved | steps | mean e | mean SPE | max SPE | mean RPE | mean H | steps with H > 0 |\n\
         |---:|---:|---|---:|---:|---:|---:|---:|---:|---:|\n",
        r.task, r.figure, r.caption, r.seed
    );
    for e in &r.episodes {
        s += &format!(
            "| {} | {:.1} | {} | {} | {:.3} | {:.3} | {:.3} | {:.3} | {:.2} | {} of {} |\n",
            e.episode,
            e.ret,
            if e.solved { "yes" } else { "no" },
            e.steps,
            e.mean_emotion,
            e.mean_spe,
            e.max_spe,
            e.mean_rpe,
            e.mean_horizon,
            e.planning_steps,
            e.steps
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run_with(returns: &[f64]) -> RunReport {
        let episodes: Vec<serde_json::Value> = returns
            .iter()
            .enumerate()
            .map(|(i, &ret)| {
                serde_json::json!({
                    "index": i, "return": ret, "solved": ret > -60.0, "longest_upright": 0,
                    "mean_horizon": 0.0, "decision_us_median": 0.0, "decision_us_p99": 0.0,
                    "mean_ilqr_iterations": 0.0, "learning_seconds": 0.0, "critic_loss": 0.0
                })
            })
            .collect();
        serde_json::from_value(serde_json::json!({
            "task": "t", "method": "emotion", "horizon": 6, "seed": 3, "configuration": null,
            "first_solved_episode": null, "episodes": episodes, "seconds": 0.0
        }))
        .expect("a minimal report")
    }

    #[test]
    fn an_episodes_numbers_are_its_traces_means_counts_and_maximum() {
        let run = run_with(&[-400.0, -55.5]);
        let trace = EmotionTrace {
            episode: 1,
            emotion: vec![0.0, 1.0, 2.0, 5.0],
            horizon: vec![0, 6, 0, 2],
            spe: vec![0.1, 0.9, 0.2, 0.4],
            rpe: vec![0.5, 0.5, 0.0, 0.0],
        };
        // Episode 1 has no trace (the warm-up) and is left out; 3 is past the run.
        let r = summarise(("t", "9", "c"), &run, &[trace], &[1, 2, 3]);
        assert_eq!(r.episodes.len(), 1);
        let e = &r.episodes[0];
        assert_eq!((e.episode, e.steps, e.planning_steps), (2, 4, 2));
        assert_eq!((e.ret, e.solved), (-55.5, true));
        assert!((e.mean_emotion - 2.0).abs() < 1e-12);
        assert!((e.mean_spe - 0.4).abs() < 1e-12);
        assert_eq!(e.max_spe, 0.9);
        assert!((e.mean_rpe - 0.25).abs() < 1e-12);
        assert!((e.mean_horizon - 2.0).abs() < 1e-12);
        let t = table(&r);
        assert!(
            t.contains("| 2 | -55.5 | yes | 4 | 2.000 | 0.400 | 0.900 | 0.250 | 2.00 | 2 of 4 |")
        );
        assert!(t.starts_with("t — Fig. 9: c (seed 3)"));
    }
}
