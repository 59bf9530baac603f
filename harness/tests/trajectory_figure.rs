//! The trajectory figure (paper Fig. 14) from two runs' `last_episode.json`: the final distance
//! it reports, and the files it writes.

use limbic_harness::jobs::experiment::{data, recompute, trajectories};
use limbic_harness::jobs::run::EpisodePath;
use std::path::PathBuf;

fn start_of(k: usize) -> f64 {
    [0.213, -0.257, 1.007][k]
}

#[test]
fn trajectory_figure_reports_final_distances_and_writes_svg_and_json() {
    let task = limbic_harness::tasks::load("jaco").unwrap();
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("trajectory-figure");
    let _ = std::fs::remove_dir_all(&out);
    let goal = [-0.2, -0.37, 0.95];
    let start = [0.213, -0.257, 1.007];
    let mut runs = Vec::new();
    for (k, end_offset) in [0.05, 0.01].iter().enumerate() {
        let dir = out.join(format!("run{k}"));
        std::fs::create_dir_all(&dir).unwrap();
        let observations: Vec<Vec<f64>> = (0..=50)
            .map(|s| {
                let f = s as f64 / 50.0;
                let mut o = vec![0.0; 21];
                for i in 0..3 {
                    o[12 + i] = start[i] + f * (goal[i] - start[i]);
                }
                o[12] += f * end_offset; // ends `end_offset` m off the goal along x
                o
            })
            .collect();
        let path = EpisodePath {
            episode: 49,
            observations,
        };
        std::fs::write(
            dir.join("last_episode.json"),
            serde_json::to_string(&path).unwrap(),
        )
        .unwrap();
        runs.push((format!("method {k}"), dir));
    }
    let position = ["ee_x".to_string(), "ee_y".to_string(), "ee_z".to_string()];
    let paths = trajectories::draw(&task, "14", "test", &runs, &position, goal, &out).unwrap();
    let [start, closest, end] = trajectories::distances(goal, &paths[0]);
    let start_distance = (0..3)
        .map(|k| (start_of(k) - goal[k]).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!((start - start_distance).abs() < 1e-12);
    assert!((end - 0.05).abs() < 1e-12 && closest <= end);
    let [_, _, end1] = trajectories::distances(goal, &paths[1]);
    assert!((end1 - 0.01).abs() < 1e-12);
    let table = trajectories::table("t", goal, &paths);
    assert!(table.contains("| method 1 | 50 | 50 | "), "{table}");
    assert!(table.contains(" | 1.0 cm |\n"), "{table}");
    // The figure's data file recomputes the same table.
    let d = data::FigureData {
        figure: "14".into(),
        kind: data::DataKind::Trajectories {
            goal,
            paths: paths.clone(),
        },
        caption: "test".into(),
        task: task.name.clone(),
        mb_horizon: 4,
        seeds: 1,
        episodes: 50,
        written_by: "test".into(),
        made_by: Default::default(),
        configuration: serde_json::Value::Null,
        groups: vec![],
    };
    data::write(&d, &out).unwrap();
    let back = data::read(&out.join("figure14.data.json")).unwrap();
    let title = trajectories::title(&task.name, "14", "test");
    assert_eq!(
        recompute::table(&recompute::summarise(&back).unwrap()),
        trajectories::table(&title, goal, &paths)
    );
    let svg = std::fs::read_to_string(out.join("figure14.svg")).unwrap();
    assert!(svg.contains("3-D (oblique view") && svg.contains("method 1 (episode 50)"));
    // The 3-D view names its three axes, with units.
    for axis in &position {
        assert!(
            svg.contains(&format!(">{axis} [m] ")),
            "{axis} is not named"
        );
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("figure14.json")).unwrap()).unwrap();
    assert_eq!(json["paths"][0]["points"].as_array().unwrap().len(), 51);
}
