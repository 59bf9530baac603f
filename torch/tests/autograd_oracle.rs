//! libtorch's autograd as the oracle of every derivative limbic's planner relies on: MLP
//! parameter gradients, input Jacobians and Hessians, the ensemble-mean Jacobians ∂μ̄/∂(x, u),
//! the critic's ∇Q and ∇²Q with respect to (x, u), and the GAC dual's gradient and Hessian
//! (eqs 60–61). All f64; relative error below 1e-8. The last test shows the comparison
//! catches a derivative perturbed by one part in a million.

use limbic::actor_critic::ActorCritic;
use limbic::dynamics::{Ensemble, Normalizer, ReplayBuffer};
use limbic::gac::{make_negative_definite, GacConfig, GuideProblem};
use limbic::nn::{Activation, Mlp, MlpSpec};
use limbic::task::TaskConfig;
use limbic::Rng;
use limbic_torch::graph::{self, CriticGraph, EnsembleGraph, MlpGraph};
use limbic_torch::values;
use tch::{Device, Tensor};

const TOL: f64 = 1e-8;
const CPU: Device = Device::Cpu;

/// ‖a − b‖∞ / ‖b‖∞: the error relative to the reference's scale.
fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len(), "lengths");
    let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-300);
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

fn check(what: &str, native: &[f64], oracle: &[f64]) {
    let e = rel_err(native, oracle);
    println!("{what}: relative error {e:.2e}");
    assert!(e < TOL, "{what}: native and autograd differ by {e:e}");
}

fn random(rng: &mut Rng, n: usize, scale: f64) -> Vec<f64> {
    (0..n).map(|_| scale * rng.normal()).collect()
}

fn task() -> TaskConfig {
    let mut t = TaskConfig::from_json(
        include_str!("../../models/cartpole.json"),
        "models/cartpole.json",
    )
    .unwrap();
    t.dynamics.hidden = vec![32, 32];
    t.dynamics.training.epochs = 2;
    t.controller.actor_critic.hidden = vec![24, 24];
    t.controller.actor_critic.updates_per_episode = 10;
    t
}

/// Random transitions on the cart-pole's layout, so that the normalisers are not trivial.
fn replay(rng: &mut Rng) -> ReplayBuffer {
    let mut r = ReplayBuffer::new(5, 1, 1000);
    for i in 0..200 {
        let x = [
            rng.normal(),
            2.0 * rng.normal(),
            5.0 * rng.normal(),
            rng.uniform_in(-1.0, 1.0),
            rng.uniform_in(-1.0, 1.0),
        ];
        let u = [rng.uniform_in(-1.0, 1.0)];
        let next: Vec<f64> = x.iter().map(|v| v + 0.1 * rng.normal()).collect();
        r.push(&x, &u, -rng.uniform(), &next, i / 50).unwrap();
    }
    r
}

#[test]
fn mlp_parameter_gradients_match_autograd() {
    let mut rng = Rng::seed_from_u64(1);
    for activation in [Activation::Tanh, Activation::Silu, Activation::Softplus] {
        let spec = MlpSpec::new(vec![5, 16, 12, 3], activation);
        let mlp = Mlp::new(spec.clone(), &mut rng);
        let batch = 7;
        let x = random(&mut rng, 5 * batch, 1.5);
        let c = random(&mut rng, 3 * batch, 1.0);
        let mut ws = mlp.workspace();
        mlp.forward(&mut ws, &x, batch);
        let mut grad = vec![0.0; mlp.params().len()];
        mlp.backward(&mut ws, &x, batch, &c, &mut grad);

        let g = MlpGraph::new(&spec, mlp.params(), CPU, true);
        let out = g.forward(&Tensor::from_slice(&x).view([batch as i64, 5]));
        (out * Tensor::from_slice(&c).view([batch as i64, 3]))
            .sum(graph::KIND)
            .backward();
        check(
            &format!("MLP parameter gradient ({activation:?})"),
            &grad,
            &g.gradient(),
        );
    }
}

#[test]
fn mlp_input_jacobian_gradient_and_hessian_match_autograd() {
    let mut rng = Rng::seed_from_u64(2);
    for activation in [Activation::Tanh, Activation::Silu, Activation::Softplus] {
        let spec = MlpSpec::new(vec![6, 20, 20, 4], activation);
        let mlp = Mlp::new(spec.clone(), &mut rng);
        let g = MlpGraph::new(&spec, mlp.params(), CPU, false);
        let x = random(&mut rng, 6, 1.0);
        let mut ws = mlp.workspace();
        let mut jac = vec![0.0; 24];
        mlp.input_jacobian(&mut ws, &x, 1, &mut jac);
        let xs = graph::leaf(&x, CPU);
        let y = g.forward(&xs.unsqueeze(0)).squeeze_dim(0);
        let oracle = values(&graph::jacobian(&y, &xs).tr()); // column-major, as limbic's
        check(
            &format!("MLP input Jacobian ({activation:?})"),
            &jac,
            &oracle,
        );

        let scalar = MlpSpec::new(vec![6, 20, 20, 1], activation);
        let mlp = Mlp::new(scalar.clone(), &mut rng);
        let g = MlpGraph::new(&scalar, mlp.params(), CPU, false);
        let (mut grad, mut hess) = (vec![0.0; 6], vec![0.0; 36]);
        let mut ws = mlp.workspace();
        mlp.input_gradient_hessian(&mut ws, &x, &mut grad, &mut hess);
        let xs = graph::leaf(&x, CPU);
        let y = g.forward(&xs.unsqueeze(0)).view(-1).get(0);
        let (tg, th) = graph::gradient_hessian(&y, &xs);
        check(
            &format!("MLP input gradient ({activation:?})"),
            &grad,
            &values(&tg),
        );
        check(
            &format!("MLP input Hessian ({activation:?})"),
            &hess,
            &values(&th.tr()),
        );
    }
}

/// An ensemble trained briefly on random transitions (so its normalisers are not trivial),
/// its members as tch graphs, and its normalisers.
fn trained_ensemble(seed: u64) -> (Ensemble, Vec<MlpGraph>, Normalizer, Normalizer, Rng) {
    let t = task();
    let mut rng = Rng::seed_from_u64(seed);
    let mut ens = Ensemble::new(t.dynamics.clone(), 5, 1, &mut rng);
    ens.train(&replay(&mut rng), &mut rng, &mut |_| {}).unwrap();
    let members = (0..ens.n_members())
        .map(|n| MlpGraph::new(ens.member_spec(), ens.member_parameters(n), CPU, false))
        .collect();
    let (inp, out) = ens.normalizers();
    let (inp, out) = (inp.clone(), out.clone());
    (ens, members, inp, out, rng)
}

fn ensemble_graph<'a>(
    members: &'a [MlpGraph],
    inp: &'a Normalizer,
    out: &'a Normalizer,
) -> EnsembleGraph<'a> {
    EnsembleGraph {
        members,
        input_mean: &inp.mean,
        input_std: &inp.std,
        output_mean: &out.mean,
        output_std: &out.std,
    }
}

/// A state and action on the cart-pole's layout, about where the learners see them.
fn random_point(rng: &mut Rng) -> ([f64; 5], [f64; 1]) {
    let x = [
        rng.normal(),
        rng.normal(),
        3.0 * rng.normal(),
        rng.uniform_in(-1.0, 1.0),
        rng.uniform_in(-1.0, 1.0),
    ];
    (x, [rng.uniform_in(-1.0, 1.0)])
}

#[test]
fn ensemble_mean_jacobians_match_autograd() {
    let (mut ens, members, inp, out, mut rng) = trained_ensemble(3);
    let g = ensemble_graph(&members, &inp, &out);
    for _ in 0..5 {
        let (x, u) = random_point(&mut rng);
        let (mut next, mut fx, mut fu) = (vec![0.0; 5], vec![0.0; 25], vec![0.0; 5]);
        ens.mean_jacobian(&x, &u, &mut next, &mut fx, &mut fu);
        let (xs, us) = (graph::leaf(&x, CPU), graph::leaf(&u, CPU));
        let y = g.mean_next(&xs, &us);
        check("ensemble mean μ̄", &next, &values(&y));
        // Without the identity of x′ = x + Δ, which would dominate the scale.
        let minus_identity = |mut j: Vec<f64>| {
            (0..5).for_each(|i| j[i * 5 + i] -= 1.0);
            j
        };
        check(
            "ensemble ∂μ̄/∂x − I",
            &minus_identity(fx.clone()),
            &minus_identity(values(&graph::jacobian(&y, &xs).tr())),
        );
        check(
            "ensemble ∂μ̄/∂u",
            &fu,
            &values(&graph::jacobian(&y, &us).tr()),
        );
    }
}

#[test]
fn critic_gradient_and_hessians_match_autograd() {
    let t = task();
    let mut rng = Rng::seed_from_u64(4);
    let mut ac = ActorCritic::new(
        t.controller.actor_critic.clone(),
        5,
        &[-1.0],
        &[1.0],
        &mut rng,
    );
    ac.train(&replay(&mut rng), &mut rng);
    let (critic, norm, centre, half) = ac.critic_parts();
    let net = MlpGraph::new(critic.mlp.spec(), critic.mlp.params(), CPU, false);
    let (norm, centre, half) = (norm.clone(), centre.to_vec(), half.to_vec());
    let g = CriticGraph {
        critic: &net,
        state_mean: &norm.mean,
        state_std: &norm.std,
        action_centre: &centre,
        action_half: &half,
    };
    for _ in 0..5 {
        let (x, u) = random_point(&mut rng);
        let (mut grad, mut hess) = (vec![0.0; 6], vec![0.0; 36]);
        let q = ac.q_derivatives(&x, &u, &mut grad, &mut hess);
        let xu = graph::leaf(&[x.as_slice(), u.as_slice()].concat(), CPU);
        let qt = g.q(&xu.narrow(0, 0, 5), &xu.narrow(0, 5, 1));
        check("critic Q", &[q], &[f64::try_from(&qt.detach()).unwrap()]);
        let (tg, th) = graph::gradient_hessian(&qt, &xu);
        let (tg, th) = (values(&tg), values(&th.tr()));
        check("critic ∇ₓQ", &grad[..5], &tg[..5]);
        check("critic ∇ᵤQ", &grad[5..], &tg[5..]);
        // ∇²ₓQ (the 5 × 5 block) and ∇²ᵤQ (the last entry), column-major blocks of the 6 × 6.
        let block = |h: &[f64], rows: std::ops::Range<usize>| -> Vec<f64> {
            rows.clone()
                .flat_map(|j| rows.clone().map(move |i| h[j * 6 + i]))
                .collect()
        };
        check("critic ∇²ₓQ", &block(&hess, 0..5), &block(&th, 0..5));
        check("critic ∇²ᵤQ", &block(&hess, 5..6), &block(&th, 5..6));
        check("critic ∇ₓ∇ᵤQ", &hess, &th);
    }
}

#[test]
fn gac_dual_gradient_and_hessian_match_autograd() {
    let mut rng = Rng::seed_from_u64(5);
    let cfg = GacConfig {
        kl_bound: 1e-4,
        entropy_bound: 0.05,
        min_curvature: 1e-3,
    };
    for m in 1..=4 {
        let mut p = GuideProblem::new(m);
        p.sigma2 = (0..m).map(|_| 0.05 + rng.uniform()).collect();
        p.g0 = random(&mut rng, m, 1.0);
        let a = random(&mut rng, m * m, 1.0);
        for j in 0..m {
            for i in 0..m {
                p.h0[j * m + i] = 0.5 * (a[j * m + i] + a[i * m + j]);
            }
        }
        make_negative_definite(&mut p.h0, m, cfg.min_curvature);
        for (eta, omega) in [(0.3, 0.0), (2.0, 0.5), (25.0, 3.0)] {
            let d = p.dual(eta, omega, &cfg);
            let (e, o) = (
                graph::leaf(&[eta], CPU).get(0),
                graph::leaf(&[omega], CPU).get(0),
            );
            let (e0, o0) = (e.shallow_clone(), o.shallow_clone());
            let value = graph::gac_dual(
                &e,
                &o,
                &p.sigma2,
                &p.g0,
                &p.h0,
                cfg.kl_bound,
                cfg.entropy_bound,
            );
            let grads = graph::gradient(&value, &[&e0, &o0], true);
            let (ge, go) = (&grads[0], &grads[1]);
            let hee = graph::gradient(ge, &[&e0, &o0], true);
            let hoo = graph::gradient(go, &[&e0, &o0], false);
            let oracle_grad = [f64::try_from(ge).unwrap(), f64::try_from(go).unwrap()];
            let oracle_hess = [
                f64::try_from(&hee[0]).unwrap(),
                f64::try_from(&hee[1]).unwrap(),
                f64::try_from(&hoo[1]).unwrap(),
            ];
            let label = format!("m = {m}, η = {eta}, ω = {omega}");
            check(
                &format!("GAC dual value ({label})"),
                &[d.value],
                &[f64::try_from(&value.detach()).unwrap()],
            );
            check(
                &format!("GAC dual gradient, eqs 60–61 ({label})"),
                &d.grad,
                &oracle_grad,
            );
            check(
                &format!("GAC dual Hessian ({label})"),
                &d.hess,
                &oracle_hess,
            );
        }
    }
}

#[test]
fn a_perturbed_derivative_is_caught() {
    // The ensemble Jacobian of the test above, with one entry off by one part in a million:
    // the comparison must reject it (and accept the unperturbed one).
    let (mut ens, members, inp, out, _) = trained_ensemble(6);
    let g = ensemble_graph(&members, &inp, &out);
    let (x, u) = ([0.1, -0.2, 0.5, 0.8, 0.6], [0.3]);
    let (mut next, mut fx, mut fu) = (vec![0.0; 5], vec![0.0; 25], vec![0.0; 5]);
    ens.mean_jacobian(&x, &u, &mut next, &mut fx, &mut fu);
    let xs = graph::leaf(&x, CPU);
    let y = g.mean_next(&xs, &graph::leaf(&u, CPU));
    let oracle = values(&graph::jacobian(&y, &xs).tr());
    assert!(rel_err(&fx, &oracle) < TOL);
    let largest = (0..25)
        .max_by(|&a, &b| fx[a].abs().total_cmp(&fx[b].abs()))
        .unwrap();
    fx[largest] *= 1.0 + 1e-6;
    let e = rel_err(&fx, &oracle);
    println!("perturbed by 1e-6: relative error {e:.2e}");
    assert!(e > TOL, "a perturbation of 1e-6 went unnoticed");
}
