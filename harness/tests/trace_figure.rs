//! An emotion-trace figure (Fig. 9) from a real three-episode run: its table is the one its
//! data file recomputes, and its numbers are the run's own `traces.json`'s.

use limbic_harness::jobs::experiment::{data, recompute, run_figure, FigureOutcome};
use limbic_harness::jobs::run::EmotionTrace;
use std::path::PathBuf;

#[test]
fn a_trace_figures_table_is_its_data_files_and_its_runs_traces() {
    let task = limbic_harness::tasks::load("cartpole").unwrap();
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("trace-figure");
    let _ = std::fs::remove_dir_all(&out);
    let FigureOutcome::Traces(report) = run_figure(&task, "9", 1, 3, 1, &out).unwrap() else {
        panic!("figure 9 is a trace figure");
    };
    // Three episodes: the warm-up has no traces, so episodes 2 and 3 are shown.
    let shown: Vec<usize> = report.episodes.iter().map(|e| e.episode).collect();
    assert_eq!(shown, vec![2, 3]);

    let md = std::fs::read_to_string(out.join("figure9.md")).unwrap();
    let d = data::read(&out.join("figure9.data.json")).unwrap();
    assert_eq!(recompute::table(&recompute::summarise(&d).unwrap()), md);

    let text = std::fs::read_to_string(out.join("emotion_h0/seed0/traces.json")).unwrap();
    let traces: Vec<EmotionTrace> = serde_json::from_str(&text).unwrap();
    for e in &report.episodes {
        let t = traces.iter().find(|t| t.episode + 1 == e.episode).unwrap();
        let mean_spe = t.spe.iter().sum::<f64>() / t.spe.len() as f64;
        let planning = t.horizon.iter().filter(|&&h| h > 0).count();
        assert_eq!(e.mean_spe, mean_spe);
        assert_eq!((e.steps, e.planning_steps), (t.spe.len(), planning));
        let row = format!("| {} | {:.1} |", e.episode, e.ret);
        assert!(md.contains(&row), "{row} is not in\n{md}");
    }
}
