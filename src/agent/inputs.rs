//! Observations outside their declared range (beyond the paper).
//!
//! A task file declares a range for every observation. It is a plausibility bound for learning
//! (the outlier gate's floors and the delayed decision's clamp come from it), not a law of the
//! plant: a cart-pole can spin faster or travel farther than its author guessed. What such a
//! value does is `controller.input_policy`:
//!
//! - **warn** (the default): the decision is made on the value clamped into the range (the
//!   networks never see an input beyond what they are normalised for), every transition that
//!   touches it stays out of the replay buffer and the gate's statistics (one wild reading
//!   cannot move what was learned), and it is counted (`OutlierGate::out_of_range_episode`).
//!   The episode, its return and the emotion's prediction errors go on — on clamped values.
//! - **refuse**: it is a [`DataError::OutOfRange`], as it was before the policy existed.
//!
//! NaN and ±Inf are refused under either policy: there is no value to clamp them to.

use super::{Agent, AgentError, InputPolicy};
use crate::error::{check_finite, check_len, check_range, DataError};

impl Agent {
    /// The policy for observations outside their declared range (an FMU parameter that may
    /// change between steps).
    pub fn set_input_policy(&mut self, policy: InputPolicy) {
        self.config.input_policy = policy;
    }

    pub fn input_policy(&self) -> InputPolicy {
        self.config.input_policy
    }

    /// The observation's length and finiteness, always refused when wrong; then whether it lies
    /// inside the declared ranges (refused when not, under `Refuse`).
    pub(super) fn admit(&self, x: &[f64]) -> Result<bool, DataError> {
        check_len("observation", x, self.task.state_dim())?;
        check_finite("observation", x)?;
        match check_range("observation", x, (&self.obs_lower, &self.obs_upper)) {
            Ok(()) => Ok(true),
            Err(e) if self.config.input_policy == InputPolicy::Refuse => Err(e),
            Err(_) => Ok(false),
        }
    }

    /// Clamp `x` into the declared ranges, into `out` (same length).
    pub(super) fn clamp_into_ranges(&self, x: &[f64], out: &mut Vec<f64>) {
        out.clear();
        out.extend(
            x.iter()
                .zip(self.obs_lower.iter().zip(&self.obs_upper))
                .map(|(v, (lo, hi))| v.clamp(*lo, *hi)),
        );
    }

    /// Run `f` on the admitted observation: `x` itself when it is inside its ranges, else (under
    /// `Warn`) its clamped copy in reused scratch — no allocation either way.
    pub(super) fn with_admitted<T>(
        &mut self,
        x: &[f64],
        f: impl FnOnce(&mut Self, &[f64]) -> Result<T, AgentError>,
    ) -> Result<T, AgentError> {
        let inside = self.admit(x)?;
        self.with_admission(x, inside, f)
    }

    /// [`Agent::with_admitted`] for an observation [`Agent::admit`] has already checked and
    /// found `inside` its ranges or not (the learning loop checks each observation once).
    pub(super) fn with_admission<T>(
        &mut self,
        x: &[f64],
        inside: bool,
        f: impl FnOnce(&mut Self, &[f64]) -> Result<T, AgentError>,
    ) -> Result<T, AgentError> {
        if inside {
            return f(self, x);
        }
        let mut clamped = std::mem::take(&mut self.admitted);
        self.clamp_into_ranges(x, &mut clamped);
        let r = f(self, &clamped);
        self.admitted = clamped;
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::agent::Method;
    use crate::task::TaskConfig;

    fn agent(policy: InputPolicy) -> Agent {
        let mut task =
            TaskConfig::from_json(include_str!("../../models/cartpole.json"), "cartpole").unwrap();
        task.controller.input_policy = policy;
        Agent::new(&task, Method::Mb { horizon: 0 }, 0).unwrap()
    }

    /// An observation past θ̇'s bound: the declared range of index 2 is ±50 rad/s or less.
    fn fast(a: &Agent) -> (Vec<f64>, Vec<f64>) {
        let mut x = vec![0.0, 0.0, 0.0, -1.0, 0.0];
        x[2] = a.obs_upper[2] + 4.5;
        let mut clamped = x.clone();
        clamped[2] = a.obs_upper[2];
        (x, clamped)
    }

    #[test]
    fn warn_decides_on_the_clamped_value_and_refuse_refuses() {
        let mut a = agent(InputPolicy::Warn);
        let (x, clamped) = fast(&a);
        let on_clamped = a.decide(&clamped).unwrap().action;
        let mut b = agent(InputPolicy::Warn);
        assert_eq!(b.decide(&x).unwrap().action, on_clamped);
        let mut r = agent(InputPolicy::Refuse);
        assert!(matches!(
            r.decide(&x),
            Err(AgentError::Data(DataError::OutOfRange { index: 2, .. }))
        ));
        // NaN has no clamped value under either policy.
        let mut nan = x.clone();
        nan[0] = f64::NAN;
        assert!(matches!(
            b.decide(&nan),
            Err(AgentError::Data(DataError::NonFinite { index: 0, .. }))
        ));
    }

    #[test]
    fn a_transition_touching_an_out_of_range_value_is_counted_and_not_stored() {
        let mut a = agent(InputPolicy::Warn);
        let (fast_x, _) = fast(&a);
        let calm = vec![0.0, 0.0, 0.0, -1.0, 0.0];
        let u = [0.3];
        a.observe(&calm, &u, -1.0, &calm, 0, true).unwrap();
        a.observe(&calm, &u, -1.0, &fast_x, 0, true).unwrap();
        a.observe(&fast_x, &u, -2.0, &calm, 0, true).unwrap();
        assert_eq!(a.replay.len(), 1, "only the calm transition is stored");
        assert_eq!(a.gate.out_of_range_episode, 2);
        assert_eq!(a.gate.out_of_range_total, 2);
        // The episode's return counts every transition: the plant did earn those rewards.
        assert_eq!(a.episode_return(), -4.0);
        a.start_episode();
        assert_eq!(a.gate.out_of_range_episode, 0);
        assert_eq!(a.gate.out_of_range_total, 2);
        let mut r = agent(InputPolicy::Refuse);
        assert!(r.observe(&calm, &u, -1.0, &fast_x, 0, true).is_err());
        assert!(r.replay.is_empty());
    }
}
