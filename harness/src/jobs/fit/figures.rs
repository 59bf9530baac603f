//! The figures of `limbic fit`: predicted against true trajectories, the training curve, and
//! open-loop error against horizon.

use super::report::{FitReport, FitSettings};
use crate::episode::Episode;
use crate::plot::{Figure, Panel, BLACK, BLUE, GREY, ORANGE};
use limbic::dynamics::Ensemble;
use limbic::Rng;

/// The true trajectory of one held-out episode and, every `rollout_horizon` steps, an
/// open-loop prediction restarted from the true state (mean ± 2σ).
pub(super) fn trajectory_figure(
    ens: &mut Ensemble,
    ep: &Episode,
    index: usize,
    (names, axes): (&[String], &[String]),
    control_dt: f64,
    s: &FitSettings,
    rng: &mut Rng,
) -> Figure {
    let (d, a) = (ens.state_dim(), ens.action_dim());
    let h = s.rollout_horizon;
    let steps = ep.steps();
    let dt_steps: Vec<f64> = (0..=steps).map(|t| t as f64).collect();
    let mut pred_mean = vec![vec![f64::NAN; steps + 1]; d];
    let mut pred_lo = pred_mean.clone();
    let mut pred_hi = pred_mean.clone();
    let (mut means, mut vars) = (vec![0.0; h * d], vec![0.0; h * d]);
    let mut actions = vec![0.0; h * a];
    for start in (0..steps).step_by(h) {
        let len = h.min(steps - start);
        for k in 0..len {
            actions[k * a..(k + 1) * a].copy_from_slice(&ep.actions[start + k]);
        }
        ens.rollout(
            &ep.observations[start],
            &actions[..len * a],
            rng,
            &mut means[..len * d],
            &mut vars[..len * d],
        );
        for j in 0..d {
            // Each segment starts at the true state; the NaN before it breaks the line.
            pred_mean[j][start] = ep.observations[start][j];
            pred_lo[j][start] = ep.observations[start][j];
            pred_hi[j][start] = ep.observations[start][j];
            for k in 0..len {
                let (m, sd) = (means[k * d + j], vars[k * d + j].sqrt());
                pred_mean[j][start + k + 1] = m;
                pred_lo[j][start + k + 1] = m - 2.0 * sd;
                pred_hi[j][start + k + 1] = m + 2.0 * sd;
            }
            if start + len < steps {
                // Leave a gap between segments.
                pred_mean[j][start + len] = f64::NAN;
            }
        }
    }
    let step_axis = format!("step ({control_dt} s each)");
    let mut fig = Figure::new(
        &format!("held-out episode {index}: true trajectory and {h}-step open-loop predictions (mean ± 2σ)"),
        2,
    );
    for j in 0..d {
        let truth: Vec<f64> = ep.observations.iter().map(|o| o[j]).collect();
        fig = fig.panel(
            Panel::new(&names[j], &step_axis, &axes[j])
                .band(
                    "prediction ± 2σ",
                    dt_steps.clone(),
                    pred_lo[j].clone(),
                    pred_hi[j].clone(),
                    BLUE,
                )
                .line("true", dt_steps.clone(), truth, BLACK, false)
                .line(
                    "predicted mean",
                    dt_steps.clone(),
                    pred_mean[j].clone(),
                    BLUE,
                    false,
                ),
        );
    }
    let u: Vec<f64> = ep.actions.iter().map(|u| u[0]).collect();
    fig.panel(
        Panel::new("action", &step_axis, "u (box units, −1 to 1)").line(
            "random policy",
            dt_steps[..steps].to_vec(),
            u,
            GREY,
            false,
        ),
    )
}

pub(super) fn training_figure(r: &FitReport) -> Figure {
    let e: Vec<f64> = r.training.epochs.iter().map(|s| s.epoch as f64).collect();
    let train: Vec<f64> = r.training.epochs.iter().map(|s| s.train_nll).collect();
    let held: Vec<f64> = r.training.epochs.iter().map(|s| s.holdout_nll).collect();
    let mse: Vec<f64> = r
        .training
        .epochs
        .iter()
        .map(|s| s.holdout_mse.log10())
        .collect();
    Figure::new("ensemble training (eq 1, normalised units)", 2)
        .panel(
            Panel::new("NLL per transition", "epoch", "eq (1) loss")
                .line("train", e.clone(), train, BLUE, false)
                .line("held-out split", e.clone(), held, ORANGE, false),
        )
        .panel(
            Panel::new("held-out squared error", "epoch", "log10 MSE").line(
                "held-out split",
                e,
                mse,
                ORANGE,
                false,
            ),
        )
}

pub(super) fn rollout_figure(r: &FitReport, names: &[String]) -> Figure {
    let h: Vec<f64> = (1..=r.rollout_rmse.len()).map(|k| k as f64).collect();
    let colours = [BLUE, ORANGE, crate::plot::GREEN, crate::plot::RED, GREY];
    let panel = |log: bool| {
        let f = |v: &[f64]| -> Vec<f64> {
            v.iter().map(|&x| if log { x.log10() } else { x }).collect()
        };
        let (title, y) = if log {
            ("the same, logarithmic", "log10 RMSE (each in its unit)")
        } else {
            (
                "open-loop RMSE on held-out episodes",
                "RMSE (each in its variable's unit)",
            )
        };
        let mut p = Panel::new(title, "horizon [steps]", y)
            .line(
                "all dimensions",
                h.clone(),
                f(&r.rollout_rmse),
                BLACK,
                false,
            )
            .line(
                "windows without limit contact",
                h.clone(),
                f(&r.rollout_rmse_free),
                BLACK,
                true,
            );
        for (j, name) in names.iter().enumerate() {
            let ys: Vec<f64> = r.rollout_rmse_per_dim.iter().map(|row| row[j]).collect();
            p = p.line(name, h.clone(), f(&ys), colours[j % colours.len()], false);
        }
        p
    };
    Figure::new(&format!("{}: prediction error against horizon", r.task), 2)
        .panel(panel(false))
        .panel(panel(true))
}
