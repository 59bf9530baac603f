//! `limbic experiment fear-conditioning`: the paper's Fig. 5.

use super::super::{io_error, JobError};
use crate::plot::{Figure, Panel, BLACK, BLUE, RED};
use limbic::persist::write_atomic;
use std::path::Path;

/// `limbic experiment fear-conditioning`: the paper's Fig. 5 with E_ILv = 0 and E_ILv = 10.
pub fn run_fear_conditioning(out: &Path) -> Result<(), JobError> {
    use limbic::emotion::fear_conditioning;
    std::fs::create_dir_all(out).map_err(io_error(out))?;
    let traces = [
        fear_conditioning::run(0.0, 0),
        fear_conditioning::run(10.0, 0),
    ];
    let json = serde_json::to_string(&traces).expect("traces serialise");
    write_atomic(&out.join("fear_conditioning.json"), json.as_bytes())?;
    // Every 10th sample (10 ms) is plenty for the figure; the JSON keeps all of them.
    let every = |v: &[f64]| v.iter().step_by(10).copied().collect::<Vec<f64>>();
    let t: Vec<f64> = (0..traces[0].cem.len())
        .step_by(10)
        .map(|k| k as f64 * traces[0].dt)
        .collect();
    let fig = Figure::new("classical fear conditioning (paper Fig. 5)", 1)
        .panel(Panel::new("conditioned stimulus", "time [s]", "CS").line(
            "",
            t.clone(),
            every(&traces[0].cs),
            BLACK,
            false,
        ))
        .panel(Panel::new("unconditioned stimulus", "time [s]", "US").line(
            "",
            t.clone(),
            every(&traces[0].us),
            BLACK,
            false,
        ))
        .panel(
            Panel::new("output cell", "time [s]", "x_CeM")
                .line("E_ILv = 0", t.clone(), every(&traces[0].cem), BLUE, false)
                .line("E_ILv = 10", t, every(&traces[1].cem), RED, false),
        );
    fig.save(&out.join("fear_conditioning.svg"))
        .map_err(io_error(out))?;
    for tr in &traces {
        let epoch_end = |k: usize| tr.cem[(k + 1) * fear_conditioning::EPOCH_STEPS - 1];
        println!(
            "E_ILv = {:>4}: x_CeM at the end of acquisition {:.3}, extinction {:.3}, retrieval {:.3}, extinction retrieval {:.3}",
            tr.e_ilv,
            epoch_end(0),
            epoch_end(1),
            epoch_end(2),
            epoch_end(3)
        );
    }
    Ok(())
}
