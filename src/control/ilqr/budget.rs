//! Anytime planning: what one solve may spend, and the measured costs that predict whether
//! the next phase still fits.
//!
//! A solve is a sequence of phases — linearise the model along the trajectory, the backward
//! pass, line-search trials — each of which only ever keeps an improving trajectory. So it can
//! stop between any two phases and return a plan no worse than the one it started from. Under a
//! wall-clock deadline it starts a phase only if the phase's predicted time (an exponential
//! average of that phase's measured seconds per horizon step over past solves) ends before the
//! deadline; under an iteration cap it stops after that many iterations, which is the same
//! behaviour made deterministic.

use std::time::Instant;

/// Limits of one solve. The default limits nothing.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SolveLimits {
    /// Start no phase predicted to end after this instant.
    pub deadline: Option<Instant>,
    /// At most this many iterations (below the configured `max_iterations`; 0 allowed).
    pub max_iterations: Option<usize>,
}

impl SolveLimits {
    pub fn is_limited(&self) -> bool {
        self.deadline.is_some() || self.max_iterations.is_some()
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Phase {
    Linearize,
    Backward,
    Trial,
}

/// Seconds per horizon step of each phase, averaged over solves (weight 1/8 for the newest),
/// with the average absolute deviation: a phase is predicted at mean + 2 deviations, so that
/// phases slower than usual rarely overrun the deadline. Timing only: not part of any saved
/// state, and unused unless a deadline is set.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PhaseCosts {
    per_step: [Option<Spread>; 3],
}

/// An exponential average and average absolute deviation.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Spread {
    pub mean: f64,
    pub deviation: f64,
}

const NEWEST_WEIGHT: f64 = 0.125;

impl Spread {
    pub fn update(slot: &mut Option<Spread>, v: f64) {
        *slot = Some(match *slot {
            None => Spread {
                mean: v,
                deviation: 0.0,
            },
            Some(s) => Spread {
                mean: s.mean + NEWEST_WEIGHT * (v - s.mean),
                deviation: s.deviation + NEWEST_WEIGHT * ((v - s.mean).abs() - s.deviation),
            },
        });
    }

    /// A cautious prediction: mean + 2 deviations.
    pub fn cautious(&self) -> f64 {
        self.mean + 2.0 * self.deviation
    }

    /// Shrink by 1% (a skipped phase is measured no more; this retries a stale estimate).
    pub fn shrink(&mut self) {
        self.mean *= 0.99;
        self.deviation *= 0.99;
    }
}

impl PhaseCosts {
    fn slot(phase: Phase) -> usize {
        match phase {
            Phase::Linearize => 0,
            Phase::Backward => 1,
            Phase::Trial => 2,
        }
    }

    pub(super) fn observe(&mut self, phase: Phase, seconds: f64, steps: usize) {
        Spread::update(
            &mut self.per_step[Self::slot(phase)],
            seconds / steps.max(1) as f64,
        );
    }

    /// A phase skipped for the deadline is measured no more; its estimate shrinks by 1% per
    /// skip so that a stale (too high) estimate is retried eventually instead of never.
    pub(super) fn skipped(&mut self, phases: &[Phase]) {
        for &p in phases {
            if let Some(v) = self.per_step[Self::slot(p)].as_mut() {
                v.shrink();
            }
        }
    }

    /// Predicted seconds of the phases for a horizon of `steps` (0 for a phase never measured:
    /// the first solve measures it).
    pub(super) fn predict(&self, phases: &[Phase], steps: usize) -> f64 {
        phases
            .iter()
            .map(|&p| self.per_step[Self::slot(p)].map_or(0.0, |s| s.cautious()) * steps as f64)
            .sum()
    }
}

/// Whether `seconds` more work ends before the deadline (always, without one).
pub(super) fn fits(limits: &SolveLimits, seconds: f64) -> bool {
    match limits.deadline {
        None => true,
        Some(d) => Instant::now() + std::time::Duration::from_secs_f64(seconds.max(0.0)) <= d,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn costs_average_per_step_and_predict_linearly_in_the_horizon() {
        let mut c = PhaseCosts::default();
        assert_eq!(c.predict(&[Phase::Trial], 6), 0.0);
        c.observe(Phase::Trial, 6e-4, 6);
        assert!((c.predict(&[Phase::Trial], 3) - 3e-4).abs() < 1e-15);
        c.observe(Phase::Trial, 2.4e-3, 6);
        // mean 1e-4 + (4e-4 − 1e-4)/8, deviation 3e-4/8, per step; predicted mean + 2 dev.
        let expected = 1.375e-4 + 2.0 * 3.75e-5;
        assert!((c.predict(&[Phase::Trial], 1) - expected).abs() < 1e-15);
        c.observe(Phase::Backward, 1e-4, 1);
        let both = c.predict(&[Phase::Trial, Phase::Backward], 2);
        assert!((both - 2.0 * (expected + 1e-4)).abs() < 1e-15);
        c.skipped(&[Phase::Backward]);
        assert!((c.predict(&[Phase::Backward], 1) - 0.99e-4).abs() < 1e-15);
    }

    #[test]
    fn nothing_fits_after_the_deadline() {
        let past = SolveLimits {
            deadline: Some(Instant::now()),
            max_iterations: None,
        };
        std::thread::sleep(std::time::Duration::from_millis(1));
        assert!(!fits(&past, 0.0));
        assert!(fits(&SolveLimits::default(), 1e9));
    }
}
