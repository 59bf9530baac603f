//! A plan held between solves (`controller.replan_every`): the nominal states x̄_j, controls
//! ū_j and iLQR feedback gains K_j of the steps after the first of the last solve, so that the
//! next decisions act with the plan's own local feedback law
//!
//!   u_j = clamp(ū_j + K_j (x − x̄_j), l, u)
//!
//! instead of solving again — receding-horizon iLQG's reuse of its time-varying controller
//! between replans (Tassa, Erez & Todorov 2012). Where the model is right and the state stays
//! near the plan, that is the first-order answer the next solve would give from the shifted
//! warm start, for a matrix-vector product instead of a solve.

use crate::error::PersistError;
use crate::persist::{Reader, Writer};

#[derive(Debug, Clone)]
pub struct HeldPlan {
    n: usize,
    m: usize,
    /// Steps held, for j = 1..: x̄_j (n each), ū_j (m each), K_j (n × m each, laid out as the
    /// iLQR workspace's: element (i, a) at i·m + a).
    states: Vec<f64>,
    controls: Vec<f64>,
    gains: Vec<f64>,
    /// How many held steps there are, and the next one to act.
    len: usize,
    next: usize,
}

impl HeldPlan {
    /// Room for `steps` held steps of n states and m controls.
    pub fn new(n: usize, m: usize, steps: usize) -> Self {
        HeldPlan {
            n,
            m,
            states: vec![0.0; steps * n],
            controls: vec![0.0; steps * m],
            gains: vec![0.0; steps * n * m],
            len: 0,
            next: 0,
        }
    }

    /// Whether a held step is left to act.
    pub fn is_active(&self) -> bool {
        self.next < self.len
    }

    pub fn clear(&mut self) {
        self.len = 0;
        self.next = 0;
    }

    /// Hold `steps` steps of a solve: `states` x̄_0..x̄_H, `controls` ū_0..ū_{H−1}, `gains`
    /// K_0..K_{H−1} (the workspace's layout); step j = 1..=steps is kept.
    pub fn hold(&mut self, states: &[f64], controls: &[f64], gains: &[f64], steps: usize) {
        let (n, m) = (self.n, self.m);
        let steps = steps.min(self.controls.len() / m.max(1));
        self.states[..steps * n].copy_from_slice(&states[n..(steps + 1) * n]);
        self.controls[..steps * m].copy_from_slice(&controls[m..(steps + 1) * m]);
        self.gains[..steps * n * m].copy_from_slice(&gains[n * m..(steps + 1) * n * m]);
        self.len = steps;
        self.next = 0;
    }

    /// How far x is from the next held step's nominal state x̄_j: the largest |x_i − x̄_j,i| /
    /// scale_i over the components (`controller.hold_tolerance` compares it with its bound).
    /// The plan's feedback law is a first-order answer near x̄_j only; far from it the plan no
    /// longer says what the next solve would.
    pub fn deviation(&self, x: &[f64], scale: &[f64]) -> f64 {
        let (n, j) = (self.n, self.next);
        let xbar = &self.states[j * n..(j + 1) * n];
        let mut worst: f64 = 0.0;
        for i in 0..n {
            worst = worst.max((x[i] - xbar[i]).abs() / scale[i].max(1e-12));
        }
        worst
    }

    /// The next held step's control at x, clamped to the box, into `u`; the step is used up.
    pub fn act(&mut self, x: &[f64], (lower, upper): (&[f64], &[f64]), u: &mut [f64]) {
        let (n, m, j) = (self.n, self.m, self.next);
        let xbar = &self.states[j * n..(j + 1) * n];
        let gain = &self.gains[j * n * m..(j + 1) * n * m];
        u.copy_from_slice(&self.controls[j * m..(j + 1) * m]);
        for i in 0..n {
            let dx = x[i] - xbar[i];
            for a in 0..m {
                u[a] += gain[i * m + a] * dx;
            }
        }
        for a in 0..m {
            u[a] = u[a].clamp(lower[a], upper[a]);
        }
        self.next += 1;
    }

    pub fn save(&self, w: &mut Writer) {
        w.u64(self.len as u64);
        w.u64(self.next as u64);
        let (n, m, len) = (self.n, self.m, self.len);
        w.f64s(&self.states[..len * n]);
        w.f64s(&self.controls[..len * m]);
        w.f64s(&self.gains[..len * n * m]);
    }

    pub fn restore(&mut self, r: &mut Reader<'_>) -> Result<(), PersistError> {
        let (len, next) = (r.usize()?, r.usize()?);
        let (n, m) = (self.n, self.m);
        let room = self.controls.len() / m.max(1);
        if len > room || next > len {
            return Err(PersistError::Corrupt(format!(
                "a held plan of {len} steps (next {next}) where at most {room} fit"
            )));
        }
        let corrupt = |what: &str| PersistError::Corrupt(format!("held plan's {what}"));
        let states = r.f64s()?;
        let controls = r.f64s()?;
        let gains = r.f64s()?;
        if states.len() != len * n || controls.len() != len * m || gains.len() != len * n * m {
            return Err(corrupt("lengths"));
        }
        self.states[..len * n].copy_from_slice(&states);
        self.controls[..len * m].copy_from_slice(&controls);
        self.gains[..len * n * m].copy_from_slice(&gains);
        self.len = len;
        self.next = next;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two states, one control: held step j's law, worked out by hand.
    #[test]
    fn a_held_step_acts_with_its_nominal_control_and_feedback_gain_clamped() {
        let mut p = HeldPlan::new(2, 1, 3);
        let states = [0.0, 0.0, 1.0, 2.0, 3.0, 4.0, 9.0, 9.0];
        let controls = [0.5, 0.25, -0.5, 0.0];
        // K_j for j = 0..3 (n × m = 2 values each).
        let gains = [9.0, 9.0, 0.5, -1.0, 2.0, 0.0, 7.0, 7.0];
        p.hold(&states, &controls, &gains, 2);
        assert!(p.is_active());
        let mut u = [0.0];
        // j = 1: 0.25 + 0.5 (1.5 − 1) − 1 (2 − 2) = 0.5.
        p.act(&[1.5, 2.0], (&[-1.0], &[1.0]), &mut u);
        assert_eq!(u[0], 0.5);
        // j = 2: −0.5 + 2 (5 − 3) = 3.5, clamped to 1.
        p.act(&[5.0, 0.0], (&[-1.0], &[1.0]), &mut u);
        assert_eq!(u[0], 1.0);
        assert!(!p.is_active(), "two steps held, two used");
    }

    /// The deviation from the next nominal state, per component scale, worked out by hand.
    #[test]
    fn a_held_steps_deviation_is_the_largest_scaled_distance_from_its_nominal_state() {
        let mut p = HeldPlan::new(2, 1, 3);
        let states = [0.0, 0.0, 1.0, 2.0, 3.0, 4.0];
        p.hold(&states, &[0.0, 0.0, 0.0], &[0.0; 6], 2);
        // j = 1: x̄ = (1, 2); |1.5 − 1| / 0.25 = 2, |2 − 2| / 1 = 0.
        assert_eq!(p.deviation(&[1.5, 2.0], &[0.25, 1.0]), 2.0);
        assert_eq!(p.deviation(&[1.0, -1.0], &[0.25, 1.0]), 3.0);
        let mut u = [0.0];
        p.act(&[1.0, 2.0], (&[-1.0], &[1.0]), &mut u);
        // j = 2: x̄ = (3, 4).
        assert_eq!(p.deviation(&[3.0, 4.0], &[0.25, 1.0]), 0.0);
    }

    #[test]
    fn a_held_plan_saves_and_restores_exactly_and_refuses_an_impossible_one() {
        let mut p = HeldPlan::new(2, 1, 3);
        let states = [0.0, 0.0, 1.0, 2.0, 3.0, 4.0];
        p.hold(
            &states,
            &[0.1, 0.2, 0.3],
            &[0.0, 0.0, 0.3, 0.7, 0.1, 0.2],
            2,
        );
        let mut u = [0.0];
        p.act(&[1.0, 1.0], (&[-1.0], &[1.0]), &mut u);
        let mut w = Writer::new();
        p.save(&mut w);
        let bytes = w.seal(b"LMBCHELD", 1);
        let open = || Reader::open(&bytes, b"LMBCHELD", "held plan", 1).unwrap();
        let mut q = HeldPlan::new(2, 1, 3);
        q.restore(&mut open()).unwrap();
        let (mut a, mut b) = ([0.0], [0.0]);
        p.act(&[2.5, 3.0], (&[-1.0], &[1.0]), &mut a);
        q.act(&[2.5, 3.0], (&[-1.0], &[1.0]), &mut b);
        assert_eq!(a[0].to_bits(), b[0].to_bits());
        assert!(!q.is_active());
        let mut small = HeldPlan::new(2, 1, 1);
        assert!(small.restore(&mut open()).is_err());
    }
}
