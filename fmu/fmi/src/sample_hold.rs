//! Sample and hold: a discrete model with a fixed period T under a master that steps faster.
//!
//! Co-simulation masters commonly step every FMU with one communication step h smaller than a
//! discrete controller's sample period (the FMU Compliance Checker's default is stopTime / 500,
//! Reference-FMUs' `fmusim` steps at its output interval). A sampled model accepts every h that
//! divides its period (h = T/n, n ≥ 1, within 1e-9 relative) as long as a step does not cross a
//! control instant; steps of different such sizes may follow each other. The model acts at the
//! control instants — a controller decides in the step that starts at one, a plant integrates a
//! whole period in the step that ends at one — and holds its outputs in between, so decisions
//! and trajectories are the same for every n.

use super::FmuError;

/// Relative tolerance on "h divides T" and on reaching a control instant: masters compute their
/// communication points in their own arithmetic.
pub const TOLERANCE: f64 = 1e-9;

/// Where a step lies in the period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tick {
    /// The step starts at a control instant (sample the inputs, decide).
    pub starts_period: bool,
    /// The step ends at the next control instant (the period is complete).
    pub ends_period: bool,
    elapsed_after: f64,
}

/// The time since the last control instant, advanced by each accepted step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleHold {
    pub period: f64,
    /// Seconds since the last control instant, in [0, period).
    pub elapsed: f64,
}

impl SampleHold {
    pub fn new(period: f64) -> Self {
        SampleHold {
            period,
            elapsed: 0.0,
        }
    }

    /// Where a step of `step` seconds from now lies, or why it is refused; nothing changes until
    /// [`SampleHold::commit`].
    pub fn check(&self, step: f64, who: &str) -> Result<Tick, FmuError> {
        let t = self.period;
        let n = (t / step).round();
        let divides = n >= 1.0 && (n * step - t).abs() <= TOLERANCE * t;
        let after = self.elapsed + step;
        if !divides || after > t * (1.0 + TOLERANCE) {
            let why = if divides {
                format!(
                    "it would cross the control instant {:.9} s after this step's start",
                    t - self.elapsed
                )
            } else {
                "it does not divide the period".to_string()
            };
            return Err(FmuError::new(format!(
                "communicationStepSize {step}: {who} samples and holds with a control period of \
                 {t} s; a step must divide it — h = {t}/n: {} … — and not cross a control \
                 instant ({why})",
                accepted_examples(t)
            )));
        }
        let ends_period = (after - t).abs() <= TOLERANCE * t;
        Ok(Tick {
            starts_period: self.elapsed == 0.0,
            ends_period,
            elapsed_after: if ends_period { 0.0 } else { after },
        })
    }

    /// The step of `tick` was taken.
    pub fn commit(&mut self, tick: Tick) {
        self.elapsed = tick.elapsed_after;
    }

    /// The state saved in an FMU state: `elapsed` must lie in [0, period).
    pub fn restore(&mut self, elapsed: f64) -> Result<(), String> {
        if !(elapsed.is_finite() && (0.0..self.period).contains(&elapsed)) {
            return Err(format!(
                "time since the last control instant {elapsed} is not in [0, {})",
                self.period
            ));
        }
        self.elapsed = elapsed;
        Ok(())
    }
}

/// The first few step sizes a period accepts, for an error message.
fn accepted_examples(t: f64) -> String {
    [1.0, 2.0, 4.0, 5.0, 10.0]
        .iter()
        .map(|n| format!("{}", t / n))
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(clock: &mut SampleHold, steps: &[f64]) -> Vec<(bool, bool)> {
        steps
            .iter()
            .map(|&h| {
                let tick = clock.check(h, "this model").unwrap();
                clock.commit(tick);
                (tick.starts_period, tick.ends_period)
            })
            .collect()
    }

    #[test]
    fn a_divisor_of_the_period_starts_and_ends_one_period_every_n_steps() {
        for n in [1usize, 2, 3, 5, 7, 10, 50] {
            let mut clock = SampleHold::new(0.05);
            let h = 0.05 / n as f64;
            let ticks = run(&mut clock, &vec![h; 3 * n]);
            for (i, (starts, ends)) in ticks.into_iter().enumerate() {
                assert_eq!(starts, i % n == 0, "n = {n}, step {i}");
                assert_eq!(ends, i % n == n - 1, "n = {n}, step {i}");
            }
            assert_eq!(clock.elapsed, 0.0);
        }
    }

    #[test]
    fn mixed_divisors_are_accepted_while_they_stay_inside_a_period() {
        let mut clock = SampleHold::new(0.05);
        let ticks = run(&mut clock, &[0.025, 0.0125, 0.0125, 0.05, 0.01]);
        let expected = [
            (true, false),
            (false, false),
            (false, true),
            (true, true),
            (true, false),
        ];
        assert_eq!(ticks, expected);
        // 0.01 in: 0.025 still fits, a whole period would cross the instant at 0.05.
        assert!(clock.check(0.025, "this model").is_ok());
        let e = clock.check(0.05, "this model").unwrap_err().message;
        assert!(e.contains("cross the control instant"), "{e}");
    }

    #[test]
    fn a_step_that_does_not_divide_the_period_is_refused_with_the_sizes_accepted() {
        let clock = SampleHold::new(0.05);
        for h in [0.02, 0.03, 0.1, 0.05 * (1.0 + 1e-6)] {
            let e = clock.check(h, "this controller").unwrap_err().message;
            assert!(e.contains("does not divide the period"), "{h}: {e}");
            assert!(e.contains("0.05, 0.025, 0.0125, 0.01, 0.005"), "{e}");
        }
        // Rounding of a master's arithmetic is not a different step.
        assert!(clock.check(0.05 * (1.0 + 1e-12), "x").is_ok());
        assert!(clock.check(0.1 / 6.0, "x").is_ok());
    }

    #[test]
    fn restore_refuses_a_time_outside_the_period() {
        let mut clock = SampleHold::new(0.05);
        assert!(clock.restore(0.025).is_ok());
        for bad in [-0.01, 0.05, 0.2, f64::NAN] {
            assert!(clock.restore(bad).is_err(), "{bad}");
        }
    }
}
