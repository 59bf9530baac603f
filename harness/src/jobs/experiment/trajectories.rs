//! Trajectory figures (Fig. 14): the path of the end-effector (three observation variables)
//! during the last episode of each method's seed-0 run (`last_episode.json`), drawn in an
//! oblique 3-D view with the bounding box for depth, and from above (x–y) and the side (x–z),
//! with the goal marked.

use super::super::{io_error, JobError};
use crate::jobs::run::EpisodePath;
use crate::plot::{Figure, Panel, BLACK, BLUE, GREY, ORANGE, RED};
use limbic::task::TaskConfig;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// One method's end-effector path in its last episode.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct TrajectoryPath {
    pub method: String,
    /// 1-based.
    pub episode: usize,
    pub points: Vec<[f64; 3]>,
}

/// Per path, the distances to the goal that the text quotes: at the start, the closest, at the
/// end (m).
pub fn distances(goal: [f64; 3], path: &TrajectoryPath) -> [f64; 3] {
    let d = |p: &[f64; 3]| (0..3).map(|k| (p[k] - goal[k]).powi(2)).sum::<f64>().sqrt();
    let all: Vec<f64> = path.points.iter().map(d).collect();
    let (first, last) = (all.first().copied(), all.last().copied());
    let closest = all.iter().copied().fold(f64::INFINITY, f64::min);
    [first.unwrap_or(f64::NAN), closest, last.unwrap_or(f64::NAN)]
}

/// The Markdown table of a trajectory figure, in cm.
pub fn table(title: &str, goal: [f64; 3], paths: &[TrajectoryPath]) -> String {
    let mut s = format!(
        "{title}\n\n| method | episode | steps | distance to the goal at the start | closest | at the end |\n\
         |---|---:|---:|---:|---:|---:|\n"
    );
    for p in paths {
        let [start, closest, end] = distances(goal, p);
        s += &format!(
            "| {} | {} | {} | {:.1} cm | {:.1} cm | {:.1} cm |\n",
            p.method,
            p.episode,
            p.points.len().saturating_sub(1),
            start * 100.0,
            closest * 100.0,
            end * 100.0
        );
    }
    s
}

/// The figure's title (also its table's).
pub fn title(task: &str, number: &str, caption: &str) -> String {
    format!("{task} — Fig. {number}: {caption}")
}

/// The oblique projection of the 3-D view: azimuth 35°, elevation 25°.
fn project(p: [f64; 3]) -> (f64, f64) {
    let (sa, ca) = 35f64.to_radians().sin_cos();
    let (se, ce) = 25f64.to_radians().sin_cos();
    let u = ca * p[0] - sa * p[1];
    let v = ce * p[2] + se * (sa * p[0] + ca * p[1]);
    (u, v)
}

/// Draw `figureN.svg` and `figureN.json`; returns each method's path.
pub fn draw(
    task: &TaskConfig,
    number: &str,
    caption: &str,
    runs: &[(String, PathBuf)],
    position: &[String; 3],
    goal: [f64; 3],
    out: &Path,
) -> Result<Vec<TrajectoryPath>, JobError> {
    let index: Vec<usize> = position
        .iter()
        .map(|n| {
            task.observation
                .iter()
                .position(|v| &v.name == n)
                .unwrap_or(0)
        })
        .collect();
    let mut paths = Vec::new();
    for (label, dir) in runs {
        let file = dir.join("last_episode.json");
        let text = std::fs::read_to_string(&file).map_err(io_error(&file))?;
        let path: EpisodePath = serde_json::from_str(&text).map_err(|e| {
            JobError::Usage(format!("{}: not an episode path ({e})", file.display()))
        })?;
        let points: Vec<[f64; 3]> = path
            .observations
            .iter()
            .map(|o| [o[index[0]], o[index[1]], o[index[2]]])
            .collect();
        paths.push(TrajectoryPath {
            method: label.clone(),
            episode: path.episode + 1,
            points,
        });
    }
    let colours = [BLUE, RED, ORANGE, BLACK];
    let (mut lo, mut hi) = (goal, goal);
    for path in &paths {
        for p in &path.points {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
    }
    let mut view = Panel::new(
        "3-D (oblique view; each axis named at the end of its edge)",
        "projected horizontal [m]",
        "projected vertical [m]",
    );
    // The bounding box's twelve edges, for depth.
    for k in 0..3 {
        for corner in 0..4 {
            let (a, b) = ((k + 1) % 3, (k + 2) % 3);
            let mut p = lo;
            if corner & 1 == 1 {
                p[a] = hi[a];
            }
            if corner & 2 == 2 {
                p[b] = hi[b];
            }
            let mut q = p;
            q[k] = hi[k];
            let (u0, v0) = project(p);
            let (u1, v1) = project(q);
            view = view.line("", vec![u0, u1], vec![v0, v1], GREY, true);
        }
    }
    // Each axis named at the far end of its edge from the box's lowest corner (three distinct
    // corners), with the range the edge spans.
    for k in 0..3 {
        let mut end = lo;
        end[k] = hi[k];
        let (u, v) = project(end);
        view = view.note(
            u,
            v,
            &format!("{} [m] {:.2} → {:.2}", position[k], lo[k], hi[k]),
        );
    }
    let mut top = Panel::new(
        "from above",
        &format!("{} [m]", position[0]),
        &format!("{} [m]", position[1]),
    );
    let mut side = Panel::new(
        "from the side",
        &format!("{} [m]", position[0]),
        &format!("{} [m]", position[2]),
    );
    let mut finals = Vec::new();
    for (path, c) in paths.iter().zip(colours) {
        let pts = &path.points;
        let name = format!("{} (episode {})", path.method, path.episode);
        let (us, vs): (Vec<f64>, Vec<f64>) = pts.iter().map(|&p| project(p)).unzip();
        view = view.line(&name, us, vs, c, false);
        top = top.line(
            &name,
            pts.iter().map(|p| p[0]).collect(),
            pts.iter().map(|p| p[1]).collect(),
            c,
            false,
        );
        side = side.line(
            &name,
            pts.iter().map(|p| p[0]).collect(),
            pts.iter().map(|p| p[2]).collect(),
            c,
            false,
        );
        finals.push((path.method.clone(), distances(goal, path)[2]));
    }
    // The goal as a cross in each view.
    let cross = |panel: Panel, (u, v): (f64, f64)| {
        let s = 0.01;
        panel
            .line("goal", vec![u - s, u + s], vec![v, v], BLACK, false)
            .line("", vec![u, u], vec![v - s, v + s], BLACK, false)
    };
    let view = cross(view, project(goal));
    let top = cross(top, (goal[0], goal[1]));
    let side = cross(side, (goal[0], goal[2]));
    Figure::new(&title(&task.name, number, caption), 3)
        .panel(view)
        .panel(top)
        .panel(side)
        .save(&out.join(format!("{}.svg", super::file_stem(number))))
        .map_err(io_error(out))?;
    let json = serde_json::json!({
        "figure": number,
        "goal": goal,
        "paths": paths,
        "final_distance": finals.iter().map(|(l, d)| serde_json::json!({"method": l, "distance": d})).collect::<Vec<_>>(),
    });
    limbic::persist::write_atomic(
        &out.join(format!("{}.json", super::file_stem(number))),
        serde_json::to_string_pretty(&json)
            .expect("json")
            .as_bytes(),
    )?;
    Ok(paths)
}
