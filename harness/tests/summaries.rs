//! The summaries behind every experiment table (`returns::summarise`, `change::summarise`) on
//! two hand-made runs whose every headline number is worked out by hand below.

use limbic::agent::Method;
use limbic::task::TaskConfig;
use limbic_harness::jobs::experiment::{change, data, recompute, returns};
use limbic_harness::jobs::run::RunReport;
use serde_json::json;

/// 12 episodes. Seed A: return −100 + 5e (e = 0..11), H = 2 after the warm-up, decisions
/// 100 µs (p99 500), first solved at index 3 and solved again at 8. Seed B: return −200 + 10e,
/// H = 4, 300 µs (p99 800), never solved; each episode's mean decision is 50 µs above its
/// median. Both warm-up episodes carry decision times that must be ignored.
fn runs() -> Vec<RunReport> {
    let run = |slope: f64, start: f64, h: f64, us: f64, p99: f64, solved: &[usize]| {
        let episodes: Vec<_> = (0..12)
            .map(|e| {
                json!({
                    "index": e, "return": start + slope * e as f64, "solved": solved.contains(&e),
                    "longest_upright": 0, "mean_horizon": if e == 0 { 0.0 } else { h },
                    "decision_us_median": if e == 0 { 9_999.0 } else { us },
                    "decision_us_p99": if e == 0 { 1e6 } else { p99 },
                    "decision_us_mean": if e == 0 { 1e5 } else { us + 50.0 },
                    "mean_ilqr_iterations": 0.0, "learning_seconds": 0.0, "critic_loss": 0.0
                })
            })
            .collect();
        serde_json::from_value(json!({
            "task": "cartpole", "method": "mb", "horizon": 6, "seed": 0, "configuration": {},
            "first_solved_episode": solved.first(), "episodes": episodes, "seconds": 1.0
        }))
        .unwrap()
    };
    vec![
        run(5.0, -100.0, 2.0, 100.0, 500.0, &[3, 8]),
        run(10.0, -200.0, 4.0, 300.0, 800.0, &[]),
    ]
}

fn close(a: f64, b: f64) {
    assert!((a - b).abs() < 1e-12, "{a} against {b}");
}

#[test]
fn the_returns_summary_matches_the_hand_computation() {
    let task = TaskConfig::from_json(
        include_str!("../../models/cartpole.json"),
        "models/cartpole.json",
    )
    .unwrap();
    // The same runs 10 better per episode, as a second row against MB H = 6 (the reference).
    let better: Vec<RunReport> = runs()
        .into_iter()
        .map(|mut r| {
            r.episodes.iter_mut().for_each(|e| e.total_reward += 10.0);
            r
        })
        .collect();
    let methods = [Method::Mb { horizon: 6 }, Method::Emotion];
    let r = returns::summarise(
        (&task).into(),
        "8",
        "caption",
        &methods,
        &[runs(), better],
        12,
    );
    let m = &r.methods[0];
    assert_eq!(m.first_solved, vec![Some(4), None], "1-based");
    // Seed A is solved at indices 3 and 8, seed B never: 2 of the 24 episodes.
    assert_eq!(m.solved_episodes, (2, 24));
    // Last 5 episodes (e = 7..11): A −100 + 5·9 = −55, B −200 + 10·9 = −110; the ± is the
    // sample deviation over seeds (divides by n − 1): 55/√2.
    close(m.final_return_mean, -82.5);
    close(m.final_return_std, 55.0 / 2f64.sqrt());
    // Episodes 11–12: A (−50 − 45)/2 = −47.5, B (−100 − 90)/2 = −95.
    close(m.return_from_11_mean, -71.25);
    close(m.return_from_11_std, 47.5 / 2f64.sqrt());
    close(m.mean_horizon, 3.0);
    // 22 per-episode medians (11 of 100 µs, 11 of 300 µs): the upper median.
    close(m.decision_us_median, 300.0);
    close(m.decision_us_p99, 800.0);
    // The mean decision, warm-up left out: 11 episodes of 150 µs and 11 of 350 µs.
    close(m.decision_us_mean.unwrap(), 250.0);
    for e in 0..12 {
        let e_f = e as f64;
        close(m.return_mean[e], (-300.0 + 15.0 * e_f) / 2.0);
        close(m.return_std[e], (100.0 - 5.0 * e_f) / 2f64.sqrt());
    }
    assert!(m.final_distance.is_none(), "no reaching criterion");
    assert_eq!(m.return_from_11_per_seed, vec![-47.5, -95.0]);
    // Sample deviation of (−47.5, −95): 47.5/√2.
    close(m.return_from_11_spread.sample_std, 47.5 / 2f64.sqrt());
    assert_eq!(r.reference.as_deref(), Some("MB (H = 6)"));
    assert!(m.versus_reference.is_none(), "the reference row");
    // The second row: 10 better on both seeds. Welch: t = 10 / √(2 s²/2) with s² = 47.5²/2,
    // df = 2, whose two-sided p is 1 − t/√(2 + t²). Mann–Whitney: pooled ranks −95 (1),
    // −85 (2), −47.5 (3), −37.5 (4); U = 2 + 4 − 3 = 3, and 4 of the 6 splits lie at least 1
    // from the centre 2.
    let c = r.methods[1].versus_reference.as_ref().unwrap();
    close(c.difference, 10.0);
    let w = c.welch.unwrap();
    let t = 10.0 / (47.5f64 * 47.5 / 2.0).sqrt();
    close(w.statistic, t);
    assert!((w.df - 2.0).abs() < 1e-9, "df {}", w.df);
    assert!((w.p_value - (1.0 - t / (2.0 + t * t).sqrt())).abs() < 1e-9);
    let u = c.mann_whitney.unwrap();
    assert_eq!((u.statistic, u.n), (3.0, (2, 2)));
    close(u.p_value, 4.0 / 6.0);
    let table = returns::table(&r);
    assert!(
        table.contains("| MB (H = 6) | 4, — | -71.2 ± 33.6 | ["),
        "{table}"
    );
    assert!(
        table.contains("] | reference | -82.5 ± 38.9 | 2 of 24 |"),
        "{table}"
    );
    assert!(
        table.contains("| +10.0: p = 0.794 (Welch), 0.667 (U), n = 2/2 |"),
        "{table}"
    );
}

#[test]
fn the_change_summary_matches_the_hand_computation() {
    let method = Method::Mb { horizon: 6 };
    let r = change::summarise(
        "cartpole",
        "change",
        "caption",
        &[method],
        &[runs()],
        12,
        7,
        &serde_json::Map::new(),
        6,
    );
    let m = &r.methods[0];
    // The change takes effect at index 6: A is solved again at index 8, the third episode.
    assert_eq!(m.resolve_after, vec![Some(3), None]);
    // Before: indices 1..=5; after: 6..=10.
    close(m.horizon_before, 3.0);
    close(m.horizon_after, 3.0);
    close(m.return_before, (-85.0 - 170.0) / 2.0);
    close(m.return_after, (-60.0 - 120.0) / 2.0);
    close(m.decision_us_median, 300.0);
    close(m.horizon_mean[0], 0.0);
    close(m.horizon_mean[5], 3.0);
    assert_eq!(m.return_after_per_seed, vec![-60.0, -120.0]);
    // Every changed episode, 6..=11: A −70 … −45 (mean −57.5, solved at 8), B −140 … −90
    // (mean −115, never solved).
    assert_eq!(m.solved_after, 1);
    close(m.return_rest_mean, (-57.5 - 115.0) / 2.0);
    close(m.return_rest_std, 57.5 / 2f64.sqrt());
    let table = change::table(&r);
    assert!(
        table.contains("| solved episodes after the change (of 12) |"),
        "{table}"
    );
    // −86.25 is a tie, written to even.
    assert!(table.contains("| -86.2 ± 40.7 |"), "{table}");
    assert_eq!(r.reference.as_deref(), Some("MB (H = 6)"));
    assert!(m.versus_reference.is_none(), "the reference row");
}

#[test]
fn a_figures_data_file_recomputes_its_table() {
    let method = Method::Mb { horizon: 6 };
    let d = data::FigureData {
        figure: "8".into(),
        kind: data::DataKind::Returns,
        caption: "caption".into(),
        task: "cartpole".into(),
        mb_horizon: 6,
        seeds: 2,
        episodes: 12,
        written_by: "test".into(),
        made_by: Default::default(),
        configuration: serde_json::Value::Null,
        groups: vec![data::DataGroup::whole(vec![data::DataRow::new(
            "MB (H = 6)".into(),
            method,
            &runs(),
        )])],
    };
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("figure_data");
    std::fs::create_dir_all(&dir).unwrap();
    data::write(&d, &dir).unwrap();
    let back = data::read(&dir.join("figure8.data.json")).unwrap();
    let task = TaskConfig::from_json(
        include_str!("../../models/cartpole.json"),
        "models/cartpole.json",
    )
    .unwrap();
    let direct = returns::summarise((&task).into(), "8", "caption", &[method], &[runs()], 12);
    assert_eq!(
        recompute::table(&recompute::summarise(&back).unwrap()),
        returns::table(&direct)
    );
    std::fs::write(dir.join("broken.json"), "{}").unwrap();
    let err = data::read(&dir.join("broken.json")).unwrap_err();
    assert!(
        err.to_string().contains("not a figure's data file"),
        "{err}"
    );

    // A document holds the table only verbatim: every line, in order, one block.
    let table = returns::table(&direct);
    let doc = format!("# Results\n\nSome text.\n\n{table}\nMore text.\n");
    assert!(recompute::holds_table(&doc, &table));
    let lines: Vec<&str> = table.lines().collect();
    let last = lines.len() - 1;
    let changed = doc.replacen(lines[last], &lines[last].replacen('.', ",", 1), 1);
    assert!(
        !recompute::holds_table(&changed, &table),
        "a changed number"
    );
    let cut = doc.replacen(&format!("{}\n", lines[last]), "", 1);
    assert!(!recompute::holds_table(&cut, &table), "a missing row");
    assert!(!recompute::holds_table(&doc, ""), "nothing to find");
}

/// Every figure data file in docs/figures/ recomputes to a table that docs/results.md quotes
/// verbatim (what `limbic experiment --summarise docs/figures/*.data.json --check
/// docs/results.md` checks).
#[test]
fn docs_results_quotes_every_committed_figures_table_as_it_recomputes() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let doc = std::fs::read_to_string(root.join("docs/results.md")).unwrap();
    let mut checked = Vec::new();
    for entry in std::fs::read_dir(root.join("docs/figures")).unwrap() {
        let path = entry.unwrap().path();
        if !path.to_string_lossy().ends_with(".data.json") {
            continue;
        }
        let d = data::read(&path).unwrap();
        let table = recompute::table(&recompute::summarise(&d).unwrap());
        assert!(
            recompute::holds_table(&doc, &table),
            "docs/results.md does not quote {}'s table as it recomputes:\n{table}",
            path.display()
        );
        checked.push(path);
    }
    println!("{} data files checked: {checked:?}", checked.len());
}
