//! The shared weight format (`limbic::nn::interchange`): an agent's networks out and into
//! another agent exactly, through JSON text; wrong files refused with the agent unchanged.

use limbic::agent::{Agent, Method};
use limbic::nn::interchange::WeightFile;

mod common;

#[test]
fn weights_move_between_agents_exactly_through_json() {
    let task = common::small_task();
    let a = Agent::new(&task, Method::Mb { horizon: 0 }, 1).unwrap();
    let mut b = Agent::new(&task, Method::Mb { horizon: 0 }, 2).unwrap();
    let x = [0.1, -0.2, 0.3, -1.0, 0.05];
    let decide = |seed| {
        let mut fresh = Agent::new(&task, Method::Mb { horizon: 0 }, seed).unwrap();
        fresh.decide(&x).unwrap().action
    };
    let (ua, ub) = (decide(1), decide(2));
    assert!(ua != ub, "different seeds, different networks");

    let text = a.export_weights().to_json();
    let w = WeightFile::from_json(&text, "a.json").unwrap();
    assert!(w == a.export_weights(), "JSON round-trips every bit");
    assert!(w.networks.contains_key("actor") && w.networks.contains_key("ensemble.4"));
    b.import_weights(&w, "a.json").unwrap();
    assert!(b.export_weights() == a.export_weights());
    assert!(
        b.decide(&x).unwrap().action == ua,
        "same networks, same decision"
    );
}

#[test]
fn pytorch_layout_is_weight_rows_of_inputs() {
    // nn.Linear.weight is [n_out][n_in]: y = W x + b. Check the conversion on a 2-3-1 net.
    use limbic::nn::interchange::NetworkWeights;
    use limbic::nn::{Activation, Mlp, MlpSpec, MlpWorkspace};
    let spec = MlpSpec::new(vec![2, 3, 1], Activation::Tanh);
    let mut mlp = Mlp::zeros(spec.clone());
    let p: Vec<f64> = (0..spec.n_params())
        .map(|k| 0.1 * (k as f64 + 1.0))
        .collect();
    mlp.params_mut().copy_from_slice(&p);
    let w = NetworkWeights::from_params(&spec, &p);
    let x = [0.7, -0.4];
    let mut by_hand = w.layers[1].bias[0];
    for i in 0..3 {
        let z: f64 =
            w.layers[0].bias[i] + (0..2).map(|j| w.layers[0].weight[i][j] * x[j]).sum::<f64>();
        by_hand += w.layers[1].weight[0][i] * z.tanh();
    }
    let mut ws: MlpWorkspace = mlp.workspace();
    let y = mlp.forward(&mut ws, &x, 1)[0];
    assert!((y - by_hand).abs() < 1e-15, "{y} vs {by_hand}");
    assert!(w.to_params(&spec, "t", "n").unwrap() == p);
}

#[test]
fn wrong_files_are_refused_and_change_nothing() {
    let task = common::small_task();
    let mut agent = Agent::new(&task, Method::Mb { horizon: 0 }, 1).unwrap();
    let before = agent.export_weights();
    let other = {
        let mut t = task.clone();
        t.controller.actor_critic.hidden = vec![8, 8];
        Agent::new(&t, Method::Mb { horizon: 0 }, 3)
            .unwrap()
            .export_weights()
    };
    // Wrong actor sizes, but a valid ensemble member first: nothing may change.
    let mut w = before.clone();
    w.networks
        .insert("actor".into(), other.networks["actor"].clone());
    w.networks.get_mut("ensemble.0").unwrap().layers[0].bias[0] += 1.0;
    let e = agent
        .import_weights(&w, "bad.json")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("networks.actor") && e.contains("layer sizes"),
        "{e}"
    );
    assert!(agent.export_weights() == before);
    // Bad normaliser, NaN weights, wrong format tag.
    let mut w = before.clone();
    w.normalizers.get_mut("state").unwrap().mean.pop();
    assert!(agent
        .import_weights(&w, "bad.json")
        .unwrap_err()
        .to_string()
        .contains("normalizers.state"));
    let mut w = before.clone();
    w.networks.get_mut("critic").unwrap().layers[1].weight[0][0] = f64::NAN;
    assert!(agent
        .import_weights(&w, "bad.json")
        .unwrap_err()
        .to_string()
        .contains("non-finite"));
    let text = before.to_json().replace("limbic-weights", "other");
    assert!(WeightFile::from_json(&text, "x.json")
        .unwrap_err()
        .to_string()
        .contains("format"));
    assert!(agent.export_weights() == before);
}
