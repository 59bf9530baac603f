//! The amygdala network: equilibria of eqs (42)–(44) under constant inputs, and the shape of
//! the fear-conditioning response (paper Fig. 5).

use limbic::emotion::fear_conditioning::{run, EPOCH_STEPS};
use limbic::emotion::{Amygdala, AmygdalaConfig};
use limbic::Rng;

fn relu(v: f64) -> f64 {
    v.max(0.0)
}

#[test]
fn constant_inputs_settle_to_the_equilibria_of_eqs_42_to_44() {
    for (e_ild, e_ilv, seed) in [(0.0, 0.0, 1), (0.5, 0.0, 2), (0.0, 10.0, 3), (2.0, 3.0, 4)] {
        let cfg = AmygdalaConfig::paper();
        let mut net = Amygdala::new(cfg.clone(), &mut Rng::seed_from_u64(seed));
        // Random positive weights everywhere so that every path is exercised.
        let mut rng = Rng::seed_from_u64(seed + 100);
        for w in [
            &mut net.w_la_ba,
            &mut net.w_la_itcd,
            &mut net.w_ba_itcv,
            &mut net.w_ba_cem,
            &mut net.w_itcv_cem,
        ] {
            w.iter_mut().for_each(|v| *v = rng.uniform_in(0.0, 0.3));
        }
        let e = [1.0, 0.3];
        for _ in 0..5000 {
            net.step(&e, e_ild, e_ilv, 1e-3);
        }
        let n = cfg.cells;
        let (a, b) = (cfg.a, cfg.b);
        let sum =
            |w: &[f64], x: &[f64], i: usize| (0..n).map(|k| w[i * n + k] * relu(x[k])).sum::<f64>();
        for i in 0..n {
            let s = sum(&net.w_la_itcd, &net.la, i) + e_ild;
            let itcd = b * s / (a + s); // eq (42)
            assert!(
                (net.itcd[i] - itcd).abs() < 1e-6,
                "ITCd {i}: {} vs {itcd}",
                net.itcd[i]
            );
            let s = sum(&net.w_ba_itcv, &net.ba, i) + e_ilv;
            let itcv = b * s / (a + s + cfg.itcd_to_itcv * relu(net.itcd[i])); // eq (43)
            assert!(
                (net.itcv[i] - itcv).abs() < 1e-6,
                "ITCv {i}: {} vs {itcv}",
                net.itcv[i]
            );
        }
        let exc: f64 = (0..n).map(|k| net.w_ba_cem[k] * relu(net.ba[k])).sum();
        let inh: f64 = cfg.f_c
            * (0..n)
                .map(|k| net.w_itcv_cem[k] * relu(net.itcv[k]))
                .sum::<f64>();
        let cem = b * exc / (a + exc + inh); // eq (44)
        assert!((net.cem - cem).abs() < 1e-6, "CeM {} vs {cem}", net.cem);
        assert!(net.cem > 0.0 && net.cem < b);
    }
}

fn epoch(t: &[f64], k: usize) -> &[f64] {
    &t[k * EPOCH_STEPS..(k + 1) * EPOCH_STEPS]
}

#[test]
fn the_fear_response_is_acquired_extinguished_and_retrieved_faster() {
    let plain = run(0.0, 0);
    let regulated = run(10.0, 0);
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    // Time (steps) to reach half of the acquisition plateau.
    let half = |t: &[f64], k: usize, level: f64| {
        epoch(t, k)
            .iter()
            .position(|&c| c > level)
            .unwrap_or(EPOCH_STEPS)
    };
    for t in [&plain.cem, &regulated.cem] {
        let acq = epoch(t, 0);
        let plateau = acq[EPOCH_STEPS - 1];
        assert!(
            plateau > 10.0 * acq[10],
            "acquisition: {} -> {plateau}",
            acq[10]
        );
        assert!(epoch(t, 1)[EPOCH_STEPS - 1] < 0.05 * plateau, "extinction");
        assert!(epoch(t, 2)[EPOCH_STEPS - 1] > 0.8 * plateau, "retrieval");
        assert!(
            epoch(t, 3)[EPOCH_STEPS - 1] < 0.05 * plateau,
            "extinction retrieval"
        );
        let (first, again) = (half(t, 0, 0.5 * plateau), half(t, 2, 0.5 * plateau));
        assert!(
            again < first,
            "retrieval ({again} steps) should be faster than acquisition ({first})"
        );
    }
    // E_ILv = 10: a lower response while fear is acquired, and faster extinction.
    assert!(mean(epoch(&regulated.cem, 0)) < mean(epoch(&plain.cem, 0)));
    let below = |t: &[f64]| {
        epoch(t, 1)
            .iter()
            .position(|&c| c < 0.25)
            .unwrap_or(EPOCH_STEPS)
    };
    assert!(
        below(&regulated.cem) < below(&plain.cem) / 2,
        "E_ILv = 10 should speed extinction"
    );
}
