//! The emotion's direction. The paper's wiring (§IV-B): a large state prediction error with a
//! small reward prediction error raises e = x_CeM and shortens the horizon; a small SPE with a
//! large RPE lowers e and lengthens it. limbic's wiring: every sign of trouble — an unusually
//! large SPE or RPE, an episode below the baseline — lowers e and lengthens the horizon, and
//! calm and success let the habit take over. Horizons follow eq (47).

use limbic::emotion::modulation::state_prediction_error;
use limbic::emotion::{EmotionModulator, Variant};
use limbic::task::TaskConfig;
use limbic::Rng;

fn modulator_with(variant: Variant) -> EmotionModulator {
    let task = TaskConfig::from_json(
        include_str!("../models/cartpole.json"),
        "models/cartpole.json",
    )
    .unwrap();
    let mut cfg = task.controller.emotion;
    cfg.variant = variant;
    EmotionModulator::new(cfg, &mut Rng::seed_from_u64(0))
}

fn modulator() -> EmotionModulator {
    modulator_with(Variant::Paper)
}

/// The paper's wiring under constant errors.
fn settle(spe: f64, rpe: f64) -> limbic::emotion::EmotionReading {
    let mut m = modulator();
    let mut reading = Default::default();
    for _ in 0..40 {
        m.observe_errors(spe, rpe);
        reading = m.step(0.05);
    }
    reading
}

#[test]
fn surprise_shortens_and_reward_error_lengthens_the_horizon() {
    let surprised = settle(5.0, 0.0);
    let neutral = settle(0.5, 0.5);
    let rewarded = settle(0.3, 5.0);
    println!("surprised {surprised:?}\nneutral {neutral:?}\nrewarded {rewarded:?}");
    assert!(surprised.emotion > neutral.emotion && neutral.emotion > rewarded.emotion);
    assert!(surprised.horizon < neutral.horizon && neutral.horizon <= rewarded.horizon);
    assert!(surprised.horizon < rewarded.horizon);
}

#[test]
fn horizon_is_eq_47_clamped() {
    let m = modulator();
    let h_max = m.config.h_max;
    assert_eq!(m.horizon_for(0.0), h_max);
    assert_eq!(m.horizon_for(1e3), 0);
    assert_eq!(m.horizon_for(1.4 / m.config.k), h_max - 1); // round(H_max − 1.4)
    assert_eq!(m.horizon_for(1.6 / m.config.k), h_max - 2); // round(H_max − 1.6)
}

#[test]
fn spe_is_the_gaussian_kl() {
    // KL(N(1, 4) ‖ N(0, 1)) = ½(4 + 1 − 1 − ln 4)
    let kl = state_prediction_error(&[1.0], &[4.0], &[0.0], 1.0);
    assert!((kl - 0.5 * (4.0 - 4f64.ln())).abs() < 1e-12);
    assert!(state_prediction_error(&[0.3, -0.2], &[0.01, 0.01], &[0.3, -0.2], 0.1).abs() < 1e-12);
}

/// One synthetic episode for the limbic wiring: `steps` transitions whose SPE and RPE are
/// log-normal around `scale` times their usual size, then the episode's return; the mean
/// horizon the emotion chose.
fn episode(m: &mut EmotionModulator, rng: &mut Rng, scale: f64, ret: f64) -> f64 {
    let steps = 200;
    let mut h = 0.0;
    for _ in 0..steps {
        let spe = scale * (0.5 * rng.normal()).exp();
        let rpe = scale * 0.01 * (0.5 * rng.normal()).exp();
        m.observe_errors(spe, rpe);
        h += m.step(0.05).horizon as f64;
    }
    m.end_episode(ret, 0.05);
    h / steps as f64
}

#[test]
fn falling_returns_and_rising_errors_raise_the_horizon_and_recovery_lowers_it() {
    let mut m = modulator_with(Variant::Limbic);
    let mut rng = Rng::seed_from_u64(7);
    // Skilled: usual errors, steady returns.
    let skilled: Vec<f64> = (0..15)
        .map(|_| episode(&mut m, &mut rng, 1.0, -60.0))
        .collect();
    // Trouble: errors five times their usual size, returns falling.
    let trouble: Vec<f64> = (0..3)
        .map(|k| episode(&mut m, &mut rng, 5.0, -150.0 - 50.0 * k as f64))
        .collect();
    // Recovery: the errors and the returns back to normal.
    let recovered: Vec<f64> = (0..15)
        .map(|_| episode(&mut m, &mut rng, 1.0, -60.0))
        .collect();
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let (before, during, after) = (mean(&skilled[10..]), mean(&trouble), mean(&recovered[10..]));
    println!("mean H skilled {before:.2}, in trouble {during:.2}, recovered {after:.2}");
    // Measured with this seed: 2.11 → 5.35 → 1.30.
    assert!(
        during > before + 2.0,
        "trouble must lengthen the horizon: {before} → {during}"
    );
    assert!(
        after < during - 2.0,
        "recovery must shorten it again: {during} → {after}"
    );
    assert!(
        after <= before + 0.5,
        "back to the skilled level: {before} vs {after}"
    );
}

#[test]
fn in_the_limbic_wiring_a_surprise_in_either_error_lengthens_the_horizon() {
    for which in ["spe", "rpe"] {
        let mut m = modulator_with(Variant::Limbic);
        let mut rng = Rng::seed_from_u64(8);
        for _ in 0..2_000 {
            m.observe_errors(
                (0.4 * rng.normal()).exp(),
                0.01 * (0.4 * rng.normal()).exp(),
            );
            m.step(0.05);
        }
        m.observe_errors(1.0, 0.01);
        let calm = m.step(0.05);
        let (spe, rpe) = if which == "spe" {
            (20.0, 0.01)
        } else {
            (1.0, 0.2)
        };
        m.observe_errors(spe, rpe);
        let surprised = m.step(0.05);
        println!("{which}: calm {calm:?}, surprised {surprised:?}");
        assert!(surprised.emotion < calm.emotion, "{which}");
        assert!(surprised.horizon > calm.horizon, "{which}");
    }
}

#[test]
fn the_normalisers_save_and_restore_bit_for_bit() {
    use limbic::persist::{Reader, Snapshot, Writer};
    let mut m = modulator_with(Variant::Limbic);
    let mut rng = Rng::seed_from_u64(9);
    for _ in 0..500 {
        m.observe_errors((0.4 * rng.normal()).exp(), (0.4 * rng.normal()).exp());
        m.step(0.05);
    }
    m.end_episode(-80.0, 0.05);
    let mut w = Writer::new();
    m.save(&mut w);
    let bytes = w.seal(b"EMOTEST1", 1);
    let mut other = modulator_with(Variant::Limbic);
    other
        .restore(&mut Reader::open(&bytes, b"EMOTEST1", "test", 1).unwrap())
        .unwrap();
    assert_eq!(other.spe_stats, m.spe_stats);
    assert_eq!(other.rpe_stats, m.rpe_stats);
    for _ in 0..50 {
        let (s, r) = ((0.4 * rng.normal()).exp(), (0.4 * rng.normal()).exp());
        m.observe_errors(s, r);
        other.observe_errors(s, r);
        let (a, b) = (m.step(0.05), other.step(0.05));
        assert_eq!(a.emotion.to_bits(), b.emotion.to_bits());
        assert_eq!(
            (a.spe.to_bits(), a.rpe.to_bits()),
            (b.spe.to_bits(), b.rpe.to_bits())
        );
    }
}

/// `emotion.all_or_none`: the agent plans at H_max whenever eq (47) gives any horizon, and the
/// same decisions without the gate do plan at horizons between (so the gate is what binds).
#[test]
fn the_all_or_none_gate_plans_at_h_max_or_not_at_all() {
    let horizons = |gate: bool| {
        let mut task = TaskConfig::from_json(
            include_str!("../models/cartpole.json"),
            "models/cartpole.json",
        )
        .unwrap();
        task.dynamics.hidden = vec![24, 24];
        task.controller.actor_critic.hidden = vec![16, 16];
        task.controller.emotion.all_or_none = gate;
        let mut agent =
            limbic::agent::Agent::new(&task, limbic::agent::Method::Emotion, 5).unwrap();
        agent.start_episode();
        let mut rng = Rng::seed_from_u64(1);
        let mut seen = Vec::new();
        for _ in 0..60 {
            let x = [
                rng.normal() * 0.5,
                rng.normal(),
                rng.normal() * 3.0,
                rng.normal().cos(),
                rng.normal().sin(),
            ];
            seen.push(agent.decide(&x).unwrap().horizon);
        }
        (seen, task.controller.emotion.h_max)
    };
    let (free, h_max) = horizons(false);
    assert!(
        free.iter().any(|&h| h > 0 && h < h_max),
        "eq (47) gave only 0 and H_max here: {free:?}"
    );
    let (gated, _) = horizons(true);
    assert!(gated.iter().all(|&h| h == 0 || h == h_max), "{gated:?}");
    assert!(gated.contains(&h_max), "{gated:?}");
}

/// `emotion.running_reward_terminal`: the emotion's H-step decision is then the iLQR baseline's
/// at that horizon, bit for bit (the same seed gives both the same networks), and without it
/// the critic's terminal value makes it another.
#[test]
fn a_running_reward_terminal_plans_as_the_ilqr_baseline_does() {
    let task = |running: bool| {
        let mut task = TaskConfig::from_json(
            include_str!("../models/cartpole.json"),
            "models/cartpole.json",
        )
        .unwrap();
        task.controller.emotion.running_reward_terminal = running;
        task
    };
    let x = [0.1, -0.2, 0.5, 0.8, 0.6];
    let h = 6;
    let action = |task: &TaskConfig, method| {
        let mut agent = limbic::agent::Agent::new(task, method, 7).unwrap();
        let d = agent.decide_with_horizon(&x, h).unwrap();
        assert_eq!(d.horizon, h);
        d.action.iter().map(|a| a.to_bits()).collect::<Vec<_>>()
    };
    let ilqr = action(&task(false), limbic::agent::Method::Ilqr { horizon: h });
    let emotion = limbic::agent::Method::Emotion;
    assert_eq!(action(&task(true), emotion), ilqr);
    assert_ne!(action(&task(false), emotion), ilqr);
}
