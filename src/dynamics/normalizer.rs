//! Per-dimension affine normalisation of the ensemble's inputs (x, u) and outputs (Δx).
//!
//! The members see z-scored inputs and predict the z-scored state change, which keeps the
//! cart position (metres), angular velocity (rad/s) and the bounded cos/sin features on one
//! scale. Statistics come from the data of each `train` call.

#[derive(Debug, Clone, PartialEq)]
pub struct Normalizer {
    pub mean: Vec<f64>,
    pub std: Vec<f64>,
}

/// Below this a dimension is treated as constant (std 1), so it cannot blow up.
const MIN_STD: f64 = 1e-6;

impl Normalizer {
    pub fn identity(dim: usize) -> Self {
        Normalizer {
            mean: vec![0.0; dim],
            std: vec![1.0; dim],
        }
    }

    /// Fit to `rows` samples laid out sample after sample.
    pub fn fit(data: &[f64], dim: usize) -> Self {
        let n = data.len() / dim;
        let mut mean = vec![0.0; dim];
        let mut var = vec![0.0; dim];
        for row in data.chunks_exact(dim) {
            mean.iter_mut().zip(row).for_each(|(m, v)| *m += v);
        }
        mean.iter_mut().for_each(|m| *m /= n.max(1) as f64);
        for row in data.chunks_exact(dim) {
            for d in 0..dim {
                var[d] += (row[d] - mean[d]).powi(2);
            }
        }
        let std = var
            .iter()
            .map(|v| {
                let s = (v / n.max(1) as f64).sqrt();
                if s < MIN_STD {
                    1.0
                } else {
                    s
                }
            })
            .collect();
        Normalizer { mean, std }
    }

    pub fn dim(&self) -> usize {
        self.mean.len()
    }

    #[inline]
    pub fn encode_into(&self, raw: &[f64], out: &mut [f64]) {
        for d in 0..raw.len() {
            out[d] = (raw[d] - self.mean[d]) / self.std[d];
        }
    }
}

impl crate::persist::Snapshot for Normalizer {
    fn save(&self, w: &mut crate::persist::Writer) {
        w.f64s(&self.mean);
        w.f64s(&self.std);
    }
    fn restore(
        &mut self,
        r: &mut crate::persist::Reader<'_>,
    ) -> Result<(), crate::error::PersistError> {
        r.f64s_into("normaliser mean", &mut self.mean)?;
        r.f64s_into("normaliser std", &mut self.std)
    }
}
