//! The weight format limbic shares with PyTorch (and with its own tch backend): one JSON file
//! holding named networks and normalisers.
//!
//! ```json
//! { "format": "limbic-weights", "version": 1,
//!   "networks": { "actor": { "sizes": [5, 128, 128, 1], "activation": "silu",
//!                            "layers": [ { "weight": [[...], ...], "bias": [...] }, ... ] },
//!                 "critic": {...}, "ensemble.0": {...}, ... },
//!   "normalizers": { "state": { "mean": [...], "std": [...] },
//!                    "ensemble.input": {...}, "ensemble.output": {...} } }
//! ```
//!
//! A layer's `weight` is PyTorch's `nn.Linear.weight`: `n_out` rows of `n_in` numbers (so
//! `y = W x + b`), and `bias` its bias. Hidden layers are followed by `activation` (`tanh`,
//! `silu` or `softplus`), the last layer is linear — `nn.Sequential(Linear, SiLU, …, Linear)`.
//! Numbers are f64 written with enough digits to round-trip (Python's `json` and serde_json
//! both do), so a file moves weights between the backends exactly.
//!
//! The names: `actor` (input: the normalised state; output a, the action being
//! u = centre + half · tanh(a) of the action box), `critic` (input: normalised state and box-scaled action),
//! `ensemble.<n>` (input: normalised (x, u); output: normalised Δx mean, then raw
//! log-variance); normalisers `state` (the actor's and critic's), `ensemble.input` and
//! `ensemble.output` (of Δx). A file may hold any subset: what it omits keeps its value.

use super::activation::Activation;
use super::mlp::MlpSpec;
use crate::error::ConfigError;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

pub const FORMAT: &str = "limbic-weights";
pub const VERSION: u32 = 1;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LayerWeights {
    /// `[n_out][n_in]`, PyTorch's `nn.Linear.weight`.
    pub weight: Vec<Vec<f64>>,
    pub bias: Vec<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NetworkWeights {
    pub sizes: Vec<usize>,
    pub activation: Activation,
    pub layers: Vec<LayerWeights>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NormalizerWeights {
    pub mean: Vec<f64>,
    pub std: Vec<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WeightFile {
    pub format: String,
    pub version: u32,
    #[serde(default)]
    pub networks: BTreeMap<String, NetworkWeights>,
    #[serde(default)]
    pub normalizers: BTreeMap<String, NormalizerWeights>,
}

impl Default for WeightFile {
    fn default() -> Self {
        WeightFile {
            format: FORMAT.into(),
            version: VERSION,
            networks: BTreeMap::new(),
            normalizers: BTreeMap::new(),
        }
    }
}

fn invalid(file: &str, field: &str, message: impl Into<String>) -> ConfigError {
    ConfigError::Invalid {
        file: file.into(),
        field: field.into(),
        message: message.into(),
    }
}

impl NetworkWeights {
    /// From limbic's parameter layout (per layer W `[n_out, n_in]` column-major, then b).
    pub fn from_params(spec: &MlpSpec, params: &[f64]) -> Self {
        let mut layers = Vec::new();
        let mut at = 0;
        for w in spec.sizes.windows(2) {
            let (n_in, n_out) = (w[0], w[1]);
            let weight = (0..n_out)
                .map(|i| (0..n_in).map(|j| params[at + j * n_out + i]).collect())
                .collect();
            at += n_in * n_out;
            layers.push(LayerWeights {
                weight,
                bias: params[at..at + n_out].to_vec(),
            });
            at += n_out;
        }
        NetworkWeights {
            sizes: spec.sizes.clone(),
            activation: spec.activation,
            layers,
        }
    }

    /// limbic's parameter layout for `spec`, checking that the file's network is that one.
    pub fn to_params(
        &self,
        spec: &MlpSpec,
        file: &str,
        name: &str,
    ) -> Result<Vec<f64>, ConfigError> {
        let field = format!("networks.{name}");
        if self.sizes != spec.sizes {
            return Err(invalid(
                file,
                &field,
                format!(
                    "layer sizes {:?}, the controller's are {:?}",
                    self.sizes, spec.sizes
                ),
            ));
        }
        if self.activation != spec.activation {
            return Err(invalid(
                file,
                &field,
                format!(
                    "activation {:?}, the controller's is {:?}",
                    self.activation, spec.activation
                ),
            ));
        }
        if self.layers.len() + 1 != spec.sizes.len() {
            return Err(invalid(
                file,
                &field,
                format!("{} layers for sizes {:?}", self.layers.len(), spec.sizes),
            ));
        }
        let mut params = Vec::with_capacity(spec.n_params());
        for (l, (layer, w)) in self.layers.iter().zip(spec.sizes.windows(2)).enumerate() {
            let (n_in, n_out) = (w[0], w[1]);
            let lf = format!("{field}.layers[{l}]");
            if layer.weight.len() != n_out || layer.weight.iter().any(|r| r.len() != n_in) {
                return Err(invalid(
                    file,
                    &lf,
                    format!("weight must be {n_out} rows of {n_in}"),
                ));
            }
            if layer.bias.len() != n_out {
                return Err(invalid(file, &lf, format!("bias must have {n_out} values")));
            }
            for j in 0..n_in {
                for i in 0..n_out {
                    params.push(layer.weight[i][j]);
                }
            }
            params.extend_from_slice(&layer.bias);
        }
        if let Some(k) = params.iter().position(|v| !v.is_finite()) {
            return Err(invalid(
                file,
                &field,
                format!("non-finite parameter at index {k}"),
            ));
        }
        Ok(params)
    }
}

impl WeightFile {
    pub fn from_json(text: &str, file: &str) -> Result<Self, ConfigError> {
        let w: WeightFile = crate::config::parse_json(text, file)?;
        if w.format != FORMAT {
            return Err(invalid(
                file,
                "format",
                format!("{:?} is not {FORMAT:?}", w.format),
            ));
        }
        if w.version != VERSION {
            return Err(invalid(
                file,
                "version",
                format!("{} (this build reads {VERSION})", w.version),
            ));
        }
        for (name, n) in &w.normalizers {
            if n.mean.len() != n.std.len() {
                return Err(invalid(
                    file,
                    &format!("normalizers.{name}"),
                    "mean and std differ in length",
                ));
            }
            if n.mean.iter().chain(&n.std).any(|v| !v.is_finite())
                || n.std.iter().any(|&s| s <= 0.0)
            {
                return Err(invalid(
                    file,
                    &format!("normalizers.{name}"),
                    "values must be finite, std positive",
                ));
            }
        }
        Ok(w)
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("weights serialise")
    }
}
