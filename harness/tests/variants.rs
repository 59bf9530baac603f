//! The generality experiment's definition: every variant of the cart-pole's `variants` figure
//! makes a valid task whose plant runs (the RK4 engine included), the paper's wiring is a row
//! of its own, and the median first solve counts an unsolved seed as later than any episode.

use limbic::agent::Method;
use limbic_harness::jobs::experiment::comparison::{self, SeedSpread};
use limbic_harness::jobs::experiment::figures::{figure_spec, task_with, FigureSpec};
use limbic_harness::jobs::experiment::returns::MethodSummary;
use limbic_harness::jobs::experiment::rows;
use limbic_harness::jobs::experiment::variants::median_first_solved;
use limbic_harness::plant::plant_for;
use limbic_harness::tasks;

#[test]
fn every_variant_makes_a_task_whose_plant_runs() {
    let task = tasks::load("cartpole").unwrap();
    let FigureSpec::Variants {
        variants, wirings, ..
    } = figure_spec(&task, "variants").unwrap()
    else {
        panic!("the cart-pole's variants figure is a variants figure");
    };
    assert!(variants.len() >= 8);
    let mut engines = std::collections::BTreeSet::new();
    for v in &variants {
        let t = task_with(&task, &v.set, &v.name).unwrap();
        assert_ne!(t.plant, task.plant, "{} changes the plant", v.name);
        engines.insert(t.plant["engine"].as_str().unwrap().to_string());
        let mut plant = plant_for(t).unwrap();
        plant.reset(0);
        for _ in 0..20 {
            plant.step(&[1.0]).unwrap();
        }
        let mut obs = vec![0.0; plant.observation_dim()];
        plant.observe(&mut obs);
        assert!(obs.iter().all(|x| x.is_finite()), "{}: {obs:?}", v.name);
    }
    assert!(engines.contains("rapier2d-f64") && engines.contains("cartpole-rk4"));
    let paper = wirings.iter().find(|w| w.name == "paper").unwrap();
    let wired = task_with(&task, &paper.set, "paper").unwrap();
    assert_ne!(wired.controller.emotion, task.controller.emotion);
}

/// The issue-23 rows: the emotion with warm probes and its plans held (and gated), and six-step
/// MB with its plans held as a row of its own — an MB row, after the plain MB rows, so the reference stays
/// the MB that solves at every decision.
#[test]
fn a_wiring_may_name_its_method_and_the_reference_stays_the_plain_mb_row() {
    let task = tasks::load("cartpole").unwrap();
    let FigureSpec::Variants {
        methods, wirings, ..
    } = figure_spec(&task, "variants").unwrap()
    else {
        panic!("the cart-pole's variants figure is a variants figure");
    };
    let dir = std::path::Path::new("out");
    let rows = rows::rows(&task, &methods, &wirings, dir, "variants").unwrap();
    let held = rows
        .iter()
        .find(|r| r.label == "MB (H = 6) (held3)")
        .unwrap();
    assert_eq!(held.method, Method::Mb { horizon: 6 });
    assert_eq!(held.task.controller.replan_every_of(held.method), 3);
    assert_eq!(held.dir, dir.join("wiring_held3"));
    let gated = rows
        .iter()
        .find(|r| r.label == "emotion-modulated (warm_gate wiring)")
        .unwrap();
    assert_eq!(gated.task.controller.replan_every_of(Method::Emotion), 3);
    assert!(gated.task.controller.emotion.all_or_none);
    assert!(gated.task.controller.emotion.deliberation_warm);
    let kinds: Vec<Method> = rows.iter().map(|r| r.method).collect();
    let reference = comparison::reference_index(&kinds, 6).unwrap();
    assert_eq!(rows[reference].label, "MB (H = 6)");
    assert_eq!(rows[reference].task.controller.replan_every, 1);
}

#[test]
fn a_variant_that_breaks_the_task_files_checks_is_refused() {
    let task = tasks::load("cartpole").unwrap();
    let mut set = serde_json::Map::new();
    set.insert("plant.pole_mass".into(), serde_json::json!(-1.0));
    // The controller's task accepts it (the plant section is the plant's); the plant refuses.
    let t = task_with(&task, &set, "negative pole").unwrap();
    assert!(plant_for(t).is_err());
    let mut set = serde_json::Map::new();
    set.insert("plant.no_such_field".into(), serde_json::json!(1.0));
    let t = task_with(&task, &set, "unknown field").unwrap();
    assert!(plant_for(t).is_err());
}

/// One variant of 30-episode runs on the cart-pole, its rows as given.
fn variant_report(
    name: &str,
    methods: Vec<MethodSummary>,
    seeds: usize,
    reference: Option<&str>,
) -> limbic_harness::jobs::experiment::variants::VariantReport {
    limbic_harness::jobs::experiment::variants::VariantReport {
        name: name.into(),
        description: String::new(),
        set: serde_json::Map::new(),
        summary: limbic_harness::jobs::experiment::returns::ExperimentReport {
            figure: "variants".into(),
            caption: String::new(),
            task: "cartpole".into(),
            seeds,
            episodes: 30,
            reference: reference.map(str::to_string),
            methods,
        },
    }
}

fn summary(first_solved: Vec<Option<usize>>) -> MethodSummary {
    MethodSummary {
        method: "m".into(),
        kind: limbic::agent::Method::Emotion,
        horizon: 0,
        first_solved,
        solved_episodes: (0, 0),
        final_return_mean: 0.0,
        final_return_std: 0.0,
        return_from_11_mean: 0.0,
        return_from_11_std: 0.0,
        return_from_11_per_seed: Vec::new(),
        final_return_per_seed: Vec::new(),
        return_from_11_spread: SeedSpread {
            mean: 0.0,
            sample_std: 0.0,
            interval_95: (0.0, 0.0),
        },
        versus_reference: None,
        mean_horizon: 0.0,
        decision_us_median: 0.0,
        decision_us_p99: 0.0,
        decision_us_per_seed: Vec::new(),
        decision_us_mean: None,
        decision_us_mean_per_seed: Vec::new(),
        return_mean: Vec::new(),
        return_std: Vec::new(),
        final_distance: None,
        distance_mean: Vec::new(),
    }
}

#[test]
fn the_median_first_solve_counts_an_unsolved_seed_as_later_than_any() {
    assert_eq!(
        median_first_solved(&summary(vec![Some(9), None, Some(4)])),
        Some(9.0)
    );
    assert_eq!(
        median_first_solved(&summary(vec![Some(9), None, None])),
        None
    );
    assert_eq!(
        median_first_solved(&summary(vec![Some(3), Some(8), Some(5), Some(6)])),
        Some(5.5)
    );
    assert_eq!(median_first_solved(&summary(vec![])), None);
}

#[test]
fn a_variants_figure_can_be_reduced_to_the_variants_named() {
    use limbic_harness::jobs::experiment::command::only_variants;
    let task = tasks::load("cartpole").unwrap();
    let names = vec!["rk4_friction".to_string(), "held_out".to_string()];
    let reduced = only_variants(&task, "variants", &names).unwrap();
    let FigureSpec::Variants { variants, .. } = figure_spec(&reduced, "variants").unwrap() else {
        panic!("still a variants figure");
    };
    // The file's order, not the command line's.
    let kept: Vec<_> = variants.iter().map(|v| v.name.as_str()).collect();
    assert_eq!(kept, ["held_out", "rk4_friction"]);
    // The rest of the task is untouched.
    assert_eq!(reduced.controller, task.controller);
    assert_eq!(reduced.plant, task.plant);
    let err = only_variants(&task, "variants", &["no_such".to_string()]).unwrap_err();
    assert!(err.to_string().contains("held_out"), "{err}");
    assert!(
        only_variants(&task, "8", &names).is_err(),
        "figure 8 has no variants"
    );
}

/// Issue 23's targets on hand-made rows: variant `a` meets all four, variant `b` misses each
/// once — a seed never solves, the median first solve trails by 3, the return falls short by
/// 6% of the reference's, the decision takes 25% of the reference's.
#[test]
fn the_targets_count_each_criterion_per_variant() {
    use limbic_harness::jobs::experiment::variant_targets::{meets, meets_in_mean, table, tally};
    use limbic_harness::jobs::experiment::variants::VariantsReport;
    let row = |label: &str, kind: Method, solved: Vec<Option<usize>>, ret: f64, us: f64| {
        let mut m = summary(solved);
        m.method = label.into();
        m.kind = kind;
        m.return_from_11_mean = ret;
        m.decision_us_median = us;
        m.decision_us_mean = Some(us);
        m
    };
    let mb = |solved, ret| row("MB (H = 6)", Method::Mb { horizon: 6 }, solved, ret, 1000.0);
    let variant = |name: &str, methods| variant_report(name, methods, 3, Some("MB (H = 6)"));
    let e = "emotion-modulated";
    let report = VariantsReport {
        figure: "variants".into(),
        caption: String::new(),
        task: "cartpole".into(),
        seeds: 3,
        episodes: 30,
        variants: vec![
            variant(
                "a",
                vec![
                    mb(vec![Some(5), Some(6), Some(9)], -100.0),
                    // Median 8 = 6 + 2; −104.9 ≥ −105; 200 µs = 20%.
                    row(
                        e,
                        Method::Emotion,
                        vec![Some(8), Some(4), Some(20)],
                        -104.9,
                        200.0,
                    ),
                ],
            ),
            variant(
                "b",
                vec![
                    mb(vec![Some(5), Some(6), Some(9)], -100.0),
                    // Median 9 > 8; −106 < −105; 250 µs > 20%.
                    row(
                        e,
                        Method::Emotion,
                        vec![Some(9), None, Some(3)],
                        -106.0,
                        250.0,
                    ),
                ],
            ),
        ],
    };
    let named: Vec<_> = report
        .variants
        .iter()
        .map(|v| (v.name.as_str(), &v.summary))
        .collect();
    let t = tally(&named);
    assert_eq!(t.len(), 1, "the MB row is no emotion row");
    assert_eq!(t[0].row, e);
    for tally in [
        &t[0].every_seed_solves,
        &t[0].first_solved,
        &t[0].mean_return,
        &t[0].decision,
        &t[0].mean_decision,
    ] {
        assert_eq!(
            (tally.met, tally.missed.clone()),
            (1, vec!["b".to_string()])
        );
    }
    // A reference that never solves by its median leaves no bound on the first solve.
    let never = mb(vec![None, None, Some(9)], -300.0);
    let late = row(e, Method::Emotion, vec![None, Some(29), None], -200.0, 1.0);
    assert_eq!(meets(&late, &never), [false, true, true, true]);
    // The mean decision is judged on its own: a row holding its plans meets the median target
    // with cheap held steps and misses the mean's; a report without means is not counted.
    let mut held = row(e, Method::Emotion, vec![Some(5)], -100.0, 1.0);
    held.decision_us_mean = Some(400.0);
    assert!(meets(&held, &never)[3]);
    assert_eq!(meets_in_mean(&held, &never), Some(false));
    held.decision_us_mean = None;
    assert_eq!(meets_in_mean(&held, &never), None);
    let text = table(&named, report.episodes);
    assert!(
        text.contains("| emotion-modulated | 1 of 2 (not: b) |"),
        "{text}"
    );
    // The variants table (what `--summarise` recomputes) ends with it.
    let whole = limbic_harness::jobs::experiment::variants::table(&report);
    assert!(whole.ends_with(&text), "{whole}");
}

/// A variant with more rows than the palette has colours draws every one of them (the first
/// figure of numerics 2 silently dropped its eighth and ninth rows, `warm_gate` among them).
#[test]
fn the_variants_figure_draws_every_row() {
    use limbic_harness::jobs::experiment::variants::{write, VariantsReport};
    let labels: Vec<String> = (0..9).map(|k| format!("row number {k}")).collect();
    let methods = labels
        .iter()
        .map(|l| {
            let mut m = summary(vec![Some(3)]);
            m.method = l.clone();
            m.return_mean = (0..30).map(|e| -300.0 + e as f64).collect();
            m.return_std = vec![0.0; 30];
            m
        })
        .collect();
    let report = VariantsReport {
        figure: "variants".into(),
        caption: "rows".into(),
        task: "cartpole".into(),
        seeds: 1,
        episodes: 30,
        variants: vec![variant_report("v", methods, 1, None)],
    };
    let dir = std::env::temp_dir().join(format!("limbic-variants-rows-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    write(&report, &dir).unwrap();
    let svg = std::fs::read_to_string(dir.join("variants.svg")).unwrap();
    for l in &labels {
        assert!(svg.contains(l.as_str()), "{l} is missing from the figure");
    }
    std::fs::remove_dir_all(&dir).ok();
}
