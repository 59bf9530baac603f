//! Emotion-trace figures (Figs. 9 and 13): the emotion e, the squashed SPE and RPE that drive
//! it, and the horizon H over the steps of chosen episodes of the seed-0 emotion-modulated run
//! (its `traces.json`).

use super::super::{io_error, JobError};
use crate::jobs::run::{EmotionTrace, RunReport};
use crate::plot::{Figure, Panel, BLACK, BLUE, GREEN, RED};
use limbic::task::TaskConfig;
use std::path::Path;

/// The 1-based episodes to show: the wanted ones, or in a shorter run three spread over it.
fn shown_episodes(wanted: &[usize], episodes: usize) -> Vec<usize> {
    if wanted.iter().all(|&e| e <= episodes) {
        wanted.to_vec()
    } else {
        let mut v = vec![1.max(episodes / 6), 1.max(episodes / 2), episodes];
        v.dedup();
        v
    }
}

/// Draw `figureN.svg` from the run in `run_dir`; returns the episodes shown (1-based) and
/// their traces.
pub fn draw(
    task: &TaskConfig,
    number: &str,
    caption: &str,
    report: &RunReport,
    run_dir: &Path,
    wanted: &[usize],
    out: &Path,
) -> Result<(Vec<usize>, Vec<EmotionTrace>), JobError> {
    let path = run_dir.join("traces.json");
    let text = std::fs::read_to_string(&path).map_err(io_error(&path))?;
    let traces: Vec<EmotionTrace> = serde_json::from_str(&text)
        .map_err(|e| JobError::Usage(format!("{}: not a traces file ({e})", path.display())))?;
    // An episode without traces (the random warm-up decides without emotion) is stood in for
    // by the next one that has them.
    let shown: Vec<usize> = shown_episodes(wanted, report.episodes.len())
        .into_iter()
        .filter_map(|e| {
            traces
                .iter()
                .map(|t| t.episode + 1)
                .filter(|&k| k >= e)
                .min()
        })
        .collect();
    let mut fig = Figure::new(
        &format!(
            "{} — Fig. {number}: {caption} (seed {})",
            task.name, report.seed
        ),
        3,
    );
    for &episode in &shown {
        let Some(t) = traces.iter().find(|t| t.episode + 1 == episode) else {
            continue;
        };
        let steps: Vec<f64> = (0..t.emotion.len()).map(|k| k as f64).collect();
        fig = fig
            .panel(
                Panel::new(&format!("episode {episode}: emotion"), "step", "e = x_CeM").line(
                    "e",
                    steps.clone(),
                    t.emotion.clone(),
                    RED,
                    false,
                ),
            )
            .panel(
                Panel::new(
                    &format!("episode {episode}: prediction errors"),
                    "step",
                    "squashed, in (0, 1)",
                )
                .line("SPE", steps.clone(), t.spe.clone(), BLUE, false)
                .line("RPE", steps.clone(), t.rpe.clone(), GREEN, true),
            )
            .panel(
                Panel::new(&format!("episode {episode}: horizon"), "step", "H").line(
                    "H",
                    steps,
                    t.horizon.iter().map(|&h| h as f64).collect(),
                    BLACK,
                    false,
                ),
            );
    }
    fig.save(&out.join(format!("{}.svg", super::file_stem(number))))
        .map_err(io_error(out))?;
    let kept = traces
        .into_iter()
        .filter(|t| shown.contains(&(t.episode + 1)))
        .collect();
    Ok((shown, kept))
}

#[cfg(test)]
mod tests {
    use super::shown_episodes;

    #[test]
    fn short_runs_show_three_spread_episodes() {
        assert_eq!(shown_episodes(&[6, 26, 46], 50), vec![6, 26, 46]);
        assert_eq!(shown_episodes(&[1, 21, 41], 12), vec![2, 6, 12]);
        assert_eq!(shown_episodes(&[6, 26, 46], 2), vec![1, 2]);
    }
}
