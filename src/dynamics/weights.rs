//! The ensemble's members and normalisers in and out of the shared weight format
//! ([`crate::nn::interchange`]): `ensemble.<n>`, `ensemble.input`, `ensemble.output`.

use super::{Ensemble, Normalizer};
use crate::error::ConfigError;
use crate::nn::interchange::{NetworkWeights, NormalizerWeights, WeightFile};
use crate::nn::Network;

fn normalizer(
    w: &WeightFile,
    name: &str,
    dim: usize,
    file: &str,
) -> Result<Option<Normalizer>, ConfigError> {
    match w.normalizers.get(name) {
        None => Ok(None),
        Some(n) if n.mean.len() == dim => Ok(Some(Normalizer {
            mean: n.mean.clone(),
            std: n.std.clone(),
        })),
        Some(n) => Err(ConfigError::Invalid {
            file: file.into(),
            field: format!("normalizers.{name}"),
            message: format!("{} values, the ensemble needs {dim}", n.mean.len()),
        }),
    }
}

impl Ensemble {
    /// Take whatever `w` holds for the ensemble; everything is checked before anything
    /// changes, so a refused file leaves the ensemble as it was.
    pub fn import_weights(&mut self, w: &WeightFile, file: &str) -> Result<(), ConfigError> {
        let spec = self.member_spec().clone();
        let mut params = Vec::new();
        for n in 0..self.members.len() {
            if let Some(net) = w.networks.get(&format!("ensemble.{n}")) {
                params.push((n, net.to_params(&spec, file, &format!("ensemble.{n}"))?));
            }
        }
        let (d, a) = (self.state_dim, self.action_dim);
        let input = normalizer(w, "ensemble.input", d + a, file)?;
        let output = normalizer(w, "ensemble.output", d, file)?;
        self.touch();
        for (n, p) in params {
            self.members[n].set_parameters(&p);
        }
        if let Some(i) = input {
            self.input_norm = i;
        }
        if let Some(o) = output {
            self.output_norm = o;
        }
        Ok(())
    }

    /// Add the ensemble's members and normalisers to `w`.
    pub fn export_weights(&self, w: &mut WeightFile) {
        for (n, m) in self.members.iter().enumerate() {
            w.networks.insert(
                format!("ensemble.{n}"),
                NetworkWeights::from_params(m.spec(), m.parameters()),
            );
        }
        for (name, norm) in [
            ("ensemble.input", &self.input_norm),
            ("ensemble.output", &self.output_norm),
        ] {
            w.normalizers.insert(
                name.into(),
                NormalizerWeights {
                    mean: norm.mean.clone(),
                    std: norm.std.clone(),
                },
            );
        }
    }
}
