//! Classical fear conditioning (paper Fig. 5): four epochs of 2 500 steps of Δt = 1 ms —
//! acquisition (CS with US), extinction (CS alone), retrieval (CS with US), extinction
//! retrieval (CS alone). The CS is presented throughout; the US, present in epochs 1 and 3, is
//! the second input to LA and the reinforcing signal R⁺ = US (R⁻ = 1 − R⁺); the weights learn
//! every step by eq (39).

use super::{Amygdala, AmygdalaConfig};
use crate::rng::Rng;
use serde::Serialize;

#[derive(Debug, Clone, Serialize)]
pub struct FearTrace {
    pub e_ilv: f64,
    pub dt: f64,
    pub cs: Vec<f64>,
    pub us: Vec<f64>,
    pub cem: Vec<f64>,
}

pub const EPOCH_STEPS: usize = 2500;

/// Run the four epochs with the paper's parameters and the given E_ILv (E_ILd = 0).
pub fn run(e_ilv: f64, seed: u64) -> FearTrace {
    let dt = 1e-3;
    let mut rng = Rng::seed_from_u64(seed);
    let mut net = Amygdala::new(AmygdalaConfig::paper(), &mut rng);
    let mut trace = FearTrace {
        e_ilv,
        dt,
        cs: Vec::new(),
        us: Vec::new(),
        cem: Vec::new(),
    };
    for epoch in 0..4 {
        let us = if epoch % 2 == 0 { 1.0 } else { 0.0 };
        for _ in 0..EPOCH_STEPS {
            let stimulus = [1.0, us];
            net.step(&stimulus, 0.0, e_ilv, dt);
            net.learn_step(&stimulus, us, 1.0 - us, dt);
            trace.cs.push(stimulus[0]);
            trace.us.push(us);
            trace.cem.push(net.cem);
        }
    }
    trace
}
