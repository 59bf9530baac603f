//! The replay buffer of transitions (x, u, r, x′) that the dynamics model and, later, the
//! actor-critic learn from. A ring of fixed capacity (the oldest transitions leave first),
//! saved and loaded in the checksummed format of [`crate::persist`].

use crate::error::{check_finite, check_len, DataError, PersistError};
use crate::persist::{write_atomic, Reader, Writer};
use std::path::Path;

const MAGIC: &[u8; 8] = b"LMBCRPLY";
const VERSION: u32 = 1;

#[derive(Debug, Clone, PartialEq)]
pub struct ReplayBuffer {
    state_dim: usize,
    action_dim: usize,
    capacity: usize,
    /// Physical index of the oldest transition.
    start: usize,
    len: usize,
    states: Vec<f64>,
    actions: Vec<f64>,
    rewards: Vec<f64>,
    next_states: Vec<f64>,
    episodes: Vec<u32>,
}

/// A view of one stored transition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transition<'a> {
    pub state: &'a [f64],
    pub action: &'a [f64],
    pub reward: f64,
    pub next_state: &'a [f64],
    pub episode: u32,
}

impl ReplayBuffer {
    pub fn new(state_dim: usize, action_dim: usize, capacity: usize) -> Self {
        assert!(capacity > 0 && state_dim > 0 && action_dim > 0);
        ReplayBuffer {
            state_dim,
            action_dim,
            capacity,
            start: 0,
            len: 0,
            states: Vec::new(),
            actions: Vec::new(),
            rewards: Vec::new(),
            next_states: Vec::new(),
            episodes: Vec::new(),
        }
    }

    /// Become a copy of `other`, reusing this buffer's allocations.
    pub fn copy_from(&mut self, other: &ReplayBuffer) {
        self.state_dim = other.state_dim;
        self.action_dim = other.action_dim;
        self.capacity = other.capacity;
        self.start = other.start;
        self.len = other.len;
        self.states.clone_from(&other.states);
        self.actions.clone_from(&other.actions);
        self.rewards.clone_from(&other.rewards);
        self.next_states.clone_from(&other.next_states);
        self.episodes.clone_from(&other.episodes);
    }

    pub fn len(&self) -> usize {
        self.len
    }
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
    pub fn state_dim(&self) -> usize {
        self.state_dim
    }
    pub fn action_dim(&self) -> usize {
        self.action_dim
    }
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// Store a transition. Non-finite values and wrong lengths are refused: the model must
    /// never learn from NaN or Inf.
    pub fn push(
        &mut self,
        state: &[f64],
        action: &[f64],
        reward: f64,
        next_state: &[f64],
        episode: u32,
    ) -> Result<(), DataError> {
        check_len("transition state", state, self.state_dim)?;
        check_len("transition action", action, self.action_dim)?;
        check_len("transition next state", next_state, self.state_dim)?;
        check_finite("transition state", state)?;
        check_finite("transition action", action)?;
        check_finite("transition reward", &[reward])?;
        check_finite("transition next state", next_state)?;
        let (d, a) = (self.state_dim, self.action_dim);
        if self.len < self.capacity {
            self.states.extend_from_slice(state);
            self.actions.extend_from_slice(action);
            self.rewards.push(reward);
            self.next_states.extend_from_slice(next_state);
            self.episodes.push(episode);
            self.len += 1;
        } else {
            let i = self.start;
            self.states[i * d..(i + 1) * d].copy_from_slice(state);
            self.actions[i * a..(i + 1) * a].copy_from_slice(action);
            self.rewards[i] = reward;
            self.next_states[i * d..(i + 1) * d].copy_from_slice(next_state);
            self.episodes[i] = episode;
            self.start = (self.start + 1) % self.capacity;
        }
        Ok(())
    }

    /// The i-th transition, oldest first.
    pub fn get(&self, i: usize) -> Transition<'_> {
        assert!(i < self.len, "transition {i} of {}", self.len);
        let p = (self.start + i) % self.capacity;
        let (d, a) = (self.state_dim, self.action_dim);
        Transition {
            state: &self.states[p * d..(p + 1) * d],
            action: &self.actions[p * a..(p + 1) * a],
            reward: self.rewards[p],
            next_state: &self.next_states[p * d..(p + 1) * d],
            episode: self.episodes[p],
        }
    }

    pub fn iter(&self) -> impl Iterator<Item = Transition<'_>> {
        (0..self.len).map(|i| self.get(i))
    }

    pub fn to_bytes(&self) -> Vec<u8> {
        let mut w = Writer::new();
        for v in [
            self.state_dim,
            self.action_dim,
            self.capacity,
            self.start,
            self.len,
        ] {
            w.u64(v as u64);
        }
        w.f64s(&self.states);
        w.f64s(&self.actions);
        w.f64s(&self.rewards);
        w.f64s(&self.next_states);
        w.u32s(&self.episodes);
        w.seal(MAGIC, VERSION)
    }

    pub fn from_bytes(bytes: &[u8]) -> Result<Self, PersistError> {
        let mut r = Reader::open(bytes, MAGIC, "replay buffer", VERSION)?;
        let mut dims = [0usize; 5];
        for d in &mut dims {
            *d = usize::try_from(r.u64()?).map_err(|_| PersistError::Corrupt("size".into()))?;
        }
        let [state_dim, action_dim, capacity, start, len] = dims;
        let buf = ReplayBuffer {
            state_dim,
            action_dim,
            capacity,
            start,
            len,
            states: r.f64s()?,
            actions: r.f64s()?,
            rewards: r.f64s()?,
            next_states: r.f64s()?,
            episodes: r.u32s()?,
        };
        r.finish()?;
        let consistent = state_dim > 0
            && action_dim > 0
            && capacity > 0
            && len <= capacity
            && (start == 0 || (len == capacity && start < capacity))
            && buf.states.len() == len * state_dim
            && buf.next_states.len() == len * state_dim
            && buf.actions.len() == len * action_dim
            && buf.rewards.len() == len
            && buf.episodes.len() == len;
        if !consistent {
            return Err(PersistError::Corrupt("replay buffer sizes disagree".into()));
        }
        // A file is outside input like any other: it must not smuggle NaN into training.
        for (what, v) in [
            ("states", &buf.states),
            ("actions", &buf.actions),
            ("rewards", &buf.rewards),
            ("next states", &buf.next_states),
        ] {
            if let Err(e) = check_finite("replay buffer", v) {
                return Err(PersistError::Corrupt(format!("{what}: {e}")));
            }
        }
        Ok(buf)
    }

    pub fn save(&self, path: &Path) -> Result<(), PersistError> {
        write_atomic(path, &self.to_bytes())
    }

    pub fn load(path: &Path) -> Result<Self, PersistError> {
        let bytes = std::fs::read(path).map_err(|source| PersistError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Self::from_bytes(&bytes)
    }
}

/// The buffer's own checksummed format, nested; the dimensions must match the configuration.
impl crate::persist::Snapshot for ReplayBuffer {
    fn save(&self, w: &mut Writer) {
        w.bytes(&self.to_bytes());
    }
    fn restore(&mut self, r: &mut Reader<'_>) -> Result<(), PersistError> {
        let restored = ReplayBuffer::from_bytes(r.bytes()?)?;
        if (restored.state_dim, restored.action_dim, restored.capacity)
            != (self.state_dim, self.action_dim, self.capacity)
        {
            return Err(PersistError::Corrupt(
                "replay buffer dimensions or capacity differ from the configuration".into(),
            ));
        }
        *self = restored;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ring_keeps_the_newest_and_round_trips() {
        let mut b = ReplayBuffer::new(2, 1, 3);
        for i in 0..5 {
            let f = i as f64;
            b.push(&[f, -f], &[0.5 * f], f, &[f + 1.0, 0.0], i).unwrap();
        }
        assert_eq!(b.len(), 3);
        let eps: Vec<u32> = b.iter().map(|t| t.episode).collect();
        assert_eq!(eps, vec![2, 3, 4]);
        let c = ReplayBuffer::from_bytes(&b.to_bytes()).unwrap();
        assert_eq!(b, c);
    }

    #[test]
    fn a_file_with_nan_inside_is_refused_even_with_a_valid_checksum() {
        let mut w = Writer::new();
        for v in [1u64, 1, 1, 0, 1] {
            w.u64(v);
        }
        w.f64s(&[f64::NAN]);
        w.f64s(&[0.0]);
        w.f64s(&[0.0]);
        w.f64s(&[0.0]);
        w.u32s(&[0]);
        let e = ReplayBuffer::from_bytes(&w.seal(MAGIC, VERSION)).unwrap_err();
        assert!(e.to_string().contains("non-finite"), "{e}");
    }

    #[test]
    fn refuses_non_finite_and_wrong_sizes() {
        let mut b = ReplayBuffer::new(2, 1, 10);
        let e = b
            .push(&[0.0, f64::NAN], &[0.0], 0.0, &[0.0, 0.0], 0)
            .unwrap_err();
        assert!(matches!(e, DataError::NonFinite { index: 1, .. }), "{e}");
        assert!(b
            .push(&[0.0, 0.0], &[f64::INFINITY], 0.0, &[0.0, 0.0], 0)
            .is_err());
        assert!(b.push(&[0.0], &[0.0], 0.0, &[0.0, 0.0], 0).is_err());
        assert!(b.is_empty());
    }
}
