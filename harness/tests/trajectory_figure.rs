//! The trajectory figure (paper Fig. 14) from two runs' `last_episode.json`: the final distance
//! it reports, and the files it writes.

use limbic_harness::jobs::experiment::trajectories;
use limbic_harness::jobs::run::EpisodePath;
use std::path::PathBuf;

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
    let finals = trajectories::draw(&task, "14", "test", &runs, &position, goal, &out).unwrap();
    assert!((finals[0].1 - 0.05).abs() < 1e-12 && (finals[1].1 - 0.01).abs() < 1e-12);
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
