//! The controller FMU's model without the C ABI: a saved state restored into a fresh model
//! continues bit for bit for every method (this caught the iLQR's cross-decision warm start
//! missing from the state), and parameters are checked.

use limbic::fmi::{FmuModel, Logger};
use limbic::fmu::variables as v;
use limbic::fmu::ControllerFmu;
use limbic::task::TaskConfig;

fn world(x: &[f64], u: f64) -> Vec<f64> {
    let (th, w) = (x[4].atan2(x[3]), x[2]);
    let w2 = 0.98 * w + 0.05 * (9.8 * th.sin() + 3.0 * u);
    let th2 = th + 0.05 * w2;
    vec![
        x[0] + 0.05 * x[1],
        0.9 * x[1] + 0.1 * u,
        w2,
        th2.cos(),
        th2.sin(),
    ]
}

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
        let u = m.get_real(v::ACTION);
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
    let mut t = TaskConfig::from_json(include_str!("../models/cartpole.json"), "c").unwrap();
    t.dynamics.hidden = vec![24, 24];
    t.controller.actor_critic.hidden = vec![16, 16];
    t.controller.actor_critic.updates_per_episode = 20;
    t.controller.model_steps_per_episode = 20;
    t.controller.emotion.h_max = 3;
    t.controller.mb_horizon = 2;
    t.episode_steps = 30;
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
