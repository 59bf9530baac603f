//! The emotion's direction (paper §IV-B): a large state prediction error with a small reward
//! prediction error raises e = x_CeM and shortens the horizon; a small SPE with a large RPE
//! lowers e and lengthens it. Horizons follow eq (47).

use limbic::emotion::modulation::state_prediction_error;
use limbic::emotion::EmotionModulator;
use limbic::task::TaskConfig;
use limbic::Rng;

fn modulator() -> EmotionModulator {
    let task = TaskConfig::from_json(
        include_str!("../models/cartpole.json"),
        "models/cartpole.json",
    )
    .unwrap();
    EmotionModulator::new(task.controller.emotion, &mut Rng::seed_from_u64(0))
}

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
