//! The controller FMU's model without the C ABI: a saved state restored into a fresh model
//! continues bit for bit for every method (this caught the iLQR's cross-decision warm start
//! missing from the state), and parameters are checked.

use limbic::task::TaskConfig;
use limbic_controller_fmu::variables as v;
use limbic_controller_fmu::ControllerFmu;
use limbic_fmi::{FmuModel, Logger};

#[path = "../../../tests/common/mod.rs"]
mod common;
use common::{small_task, world};

fn drive(m: &mut ControllerFmu, x: &mut Vec<f64>, t0: usize, n: usize) -> Vec<u64> {
    let log = Logger::new(None, "x", false);
    let mut bits = vec![];
    for t in t0..t0 + n {
        let end = t % 30 == 29;
        for i in 0..5 {
            m.set_real(i, x[i as usize]).unwrap();
        }
        m.set_boolean(v::EPISODE_END, end).unwrap();
        m.do_step(0.0, 0.05, &log).unwrap();
        let u = m.get_real(v::Layout::new(5, 1).action(0));
        bits.push(u.to_bits());
        *x = if end {
            vec![0.0, 0.0, 0.0, -1.0, 0.0]
        } else {
            world(x, u)
        };
    }
    bits
}

#[test]
fn restored_models_continue_bit_for_bit_for_every_method() {
    let t = small_task();
    // The FMU reads its task back from text; so does this test.
    let text = serde_json::to_string_pretty(&t).unwrap();
    let t = TaskConfig::from_json(&text, "task.json").unwrap();
    let log = Logger::new(None, "x", false);
    for method in [0, 1, 2, 3] {
        let mut a = ControllerFmu::new(t.clone(), &text);
        a.set_integer(v::METHOD, method).unwrap();
        a.set_integer(v::SEED, 11).unwrap();
        a.exit_initialization(&log).unwrap();
        let mut x = vec![0.0, 0.0, 0.0, -1.0, 0.0];
        drive(&mut a, &mut x, 0, 75);
        let bytes = a.save_state();
        let mut x2 = x.clone();
        let e = drive(&mut a, &mut x, 75, 40);
        let mut b = ControllerFmu::new(t.clone(), &text);
        b.exit_initialization(&log).unwrap();
        b.check_state(&bytes).unwrap();
        b.restore_state(&bytes, &log).unwrap();
        let g = drive(&mut b, &mut x2, 75, 40);
        assert_eq!(g, e, "method {method}: the restored model diverged");
    }
}
