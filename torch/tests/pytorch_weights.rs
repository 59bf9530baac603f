//! Weights made by libtorch (tch's `nn::Linear` modules in a `VarStore`, initialised by
//! libtorch, saved to and reloaded from libtorch's own file format) enter limbic through the
//! shared weight format: the native forward pass matches libtorch's, and a controller FMU built
//! with them in `resources/` starts from them and drives the cart-pole.

use limbic::agent::{Agent, Method};
use limbic::nn::interchange::{NormalizerWeights, WeightFile};
use limbic::nn::{Activation, Mlp, NativeNetwork, Network};
use limbic::task::TaskConfig;
use limbic_controller_fmu::variables as v;
use limbic_harness::plant::{CartPole, Plant};
use limbic_torch::export::network_weights;
use std::path::PathBuf;
use tch::nn::{self, Module};
use tch::{Device, Kind, Tensor};

struct TorchNet {
    layers: Vec<nn::Linear>,
}

impl TorchNet {
    fn new(vs: &nn::Path, sizes: &[usize]) -> Self {
        let layers = sizes
            .windows(2)
            .enumerate()
            .map(|(k, w)| {
                nn::linear(
                    vs / format!("layer{k}"),
                    w[0] as i64,
                    w[1] as i64,
                    Default::default(),
                )
            })
            .collect();
        TorchNet { layers }
    }

    fn forward(&self, x: &Tensor) -> Tensor {
        let last = self.layers.len() - 1;
        let mut h = x.shallow_clone();
        for (k, l) in self.layers.iter().enumerate() {
            h = l.forward(&h);
            if k < last {
                h = h.silu();
            }
        }
        h
    }

    fn weights(&self) -> limbic::nn::interchange::NetworkWeights {
        network_weights(&self.layers.iter().collect::<Vec<_>>(), Activation::Silu)
    }
}

fn task() -> TaskConfig {
    limbic_harness::tasks::load("cartpole").unwrap()
}

/// Actor, critic and ensemble at the task's sizes, made and initialised by libtorch, written
/// to libtorch's file format and read back into a fresh store (as a PyTorch user's would be).
fn libtorch_networks(
    task: &TaskConfig,
    dir: &std::path::Path,
) -> (nn::VarStore, Vec<(String, TorchNet)>) {
    tch::manual_seed(0);
    let (n, m) = (task.state_dim(), task.action_dim());
    let ac = &task.controller.actor_critic.hidden;
    let sizes = |inputs: usize, hidden: &[usize], outputs: usize| {
        let mut s = vec![inputs];
        s.extend_from_slice(hidden);
        s.push(outputs);
        s
    };
    let mut specs = vec![
        ("actor".to_string(), sizes(n, ac, m)),
        ("critic".to_string(), sizes(n + m, ac, 1)),
    ];
    for k in 0..task.dynamics.members {
        specs.push((
            format!("ensemble.{k}"),
            sizes(n + m, &task.dynamics.hidden, 2 * n),
        ));
    }
    let build = |vs: &nn::VarStore| -> Vec<(String, TorchNet)> {
        specs
            .iter()
            .map(|(name, s)| {
                (
                    name.clone(),
                    TorchNet::new(&(vs.root() / name.replace('.', "_")), s),
                )
            })
            .collect()
    };
    let mut written = nn::VarStore::new(Device::Cpu);
    let _ = build(&written);
    written.double();
    let file = dir.join("networks.safetensors");
    written.save(&file).unwrap();
    let mut read = nn::VarStore::new(Device::Cpu);
    let nets = build(&read);
    read.double();
    read.load(&file).unwrap();
    (read, nets)
}

fn weight_file(task: &TaskConfig, nets: &[(String, TorchNet)]) -> WeightFile {
    let mut w = WeightFile::default();
    for (name, net) in nets {
        w.networks.insert(name.clone(), net.weights());
    }
    let n = task.state_dim();
    let norm = |dim: usize, scale: f64| NormalizerWeights {
        mean: (0..dim).map(|k| 0.1 * k as f64).collect(),
        std: (0..dim).map(|k| scale + 0.05 * k as f64).collect(),
    };
    w.normalizers.insert("state".into(), norm(n, 0.8));
    w.normalizers
        .insert("ensemble.input".into(), norm(n + 1, 0.9));
    w.normalizers
        .insert("ensemble.output".into(), norm(n, 0.05));
    w
}

fn out_dir(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn libtorch_weights_give_the_same_forward_pass_natively() {
    let task = task();
    let dir = out_dir("pytorch-weights-forward");
    let (_vs, nets) = libtorch_networks(&task, &dir);
    let text = weight_file(&task, &nets).to_json();
    let w = WeightFile::from_json(&text, "weights.json").unwrap();
    let mut worst: f64 = 0.0;
    for (name, net) in &nets {
        let nw = &w.networks[name];
        let spec = limbic::nn::MlpSpec::new(nw.sizes.clone(), nw.activation);
        let params = nw.to_params(&spec, "weights.json", name).unwrap();
        let mut mlp = Mlp::zeros(spec.clone());
        mlp.params_mut().copy_from_slice(&params);
        let mut native =
            NativeNetwork::from_mlp(mlp, limbic::nn::AdamConfig::with_learning_rate(1e-3));
        let batch = 16;
        let x: Vec<f64> = (0..nw.sizes[0] * batch)
            .map(|k| ((k * 37 % 101) as f64 / 50.0) - 1.0)
            .collect();
        let mut y = vec![0.0; nw.sizes.last().unwrap() * batch];
        native.forward(&x, batch, &mut y);
        let reference = limbic_torch::values(&tch::no_grad(|| {
            net.forward(
                &Tensor::from_slice(&x)
                    .view([batch as i64, nw.sizes[0] as i64])
                    .to_kind(Kind::Double),
            )
        }));
        let scale = reference.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let err = y
            .iter()
            .zip(&reference)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
            / scale;
        println!("{name}: native vs libtorch forward, relative error {err:.2e}");
        worst = worst.max(err);
    }
    assert!(
        worst < 1e-6,
        "native and libtorch forward differ by {worst:e}"
    );
}

#[test]
fn an_fmu_built_with_libtorch_weights_starts_from_them_and_drives_the_cart_pole() {
    let task = task();
    let dir = out_dir("pytorch-weights-fmu");
    let (_vs, nets) = libtorch_networks(&task, &dir);
    let w = weight_file(&task, &nets);
    let library =
        limbic_harness::fmu_build::locate_library(limbic_harness::fmu_build::CONTROLLER_LIBRARY)
            .unwrap();
    let fmu_path =
        limbic_harness::fmu_build::build_controller_fmu(&task, &library, &dir, None, Some(&w))
            .unwrap();
    let unpacked = dir.join("unpacked");
    limbic_harness::master::archive::unpack(&fmu_path, &unpacked).unwrap();
    assert!(unpacked.join("resources/weights.json").exists());
    let fmu = limbic_harness::master::archive::read_unpacked(&unpacked).unwrap();

    // The same networks in an in-process agent: the FMU must decide exactly as it does.
    let mut agent = Agent::new(&task, Method::Mb { horizon: 0 }, 0).unwrap();
    agent.import_weights(&w, "weights.json").unwrap();

    let lib = std::sync::Arc::new(
        limbic_harness::master::Fmi2Library::open(&fmu.library_path()).unwrap(),
    );
    let mut slave = limbic_harness::master::Slave::instantiate(
        lib,
        "controller",
        &fmu.description.guid,
        Some(&fmu.resource_uri()),
        false,
        false,
    )
    .unwrap();
    slave.set_integer(&[v::METHOD, v::SEED], &[0, 0]).unwrap();
    slave.set_boolean(&[v::LEARNING], &[false]).unwrap();
    slave.initialize(0.0).unwrap();
    let (obs_vr, act_vr) = limbic_harness::fmu_build::controller_ports(&task);
    let mut plant = CartPole::new(task.clone()).unwrap();
    plant.reset(3);
    let mut x = vec![0.0; task.state_dim()];
    let mut u = vec![0.0; task.action_dim()];
    let dt = task.control_dt;
    let mut total = 0.0;
    for k in 0..task.episode_steps {
        plant.observe(&mut x);
        slave.set_real(&obs_vr, &x).unwrap();
        slave.do_step(k as f64 * dt, dt).unwrap();
        slave.get_real(&act_vr, &mut u).unwrap();
        let expected = agent.decide(&x).unwrap().action;
        assert!(
            u == expected,
            "step {k}: FMU {u:?}, in-process agent with the same weights {expected:?}"
        );
        assert!(u.iter().all(|a| a.abs() <= 1.0));
        total += plant.reward(&x, &u);
        plant.step(&u).unwrap();
    }
    println!("one cart-pole episode driven by the FMU from libtorch weights: return {total:.1}");
    // And an FMU without the weights decides differently: they were really used.
    let mut untrained = Agent::new(&task, Method::Mb { horizon: 0 }, 0).unwrap();
    plant.reset(3);
    plant.observe(&mut x);
    assert!(untrained.decide(&x).unwrap().action != agent.decide(&x).unwrap().action);
}
