//! tch modules to limbic's weight format (`limbic::nn::interchange`), as
//! `examples/export_torch_weights.py` does for PyTorch's `nn.Module`s: an MLP is a list of
//! `nn::Linear` layers (weight `[n_out, n_in]`, bias `[n_out]`) with one hidden activation.

use limbic::nn::interchange::{LayerWeights, NetworkWeights};
use limbic::nn::Activation;

/// The layers of one MLP, in order.
pub fn network_weights(layers: &[&tch::nn::Linear], activation: Activation) -> NetworkWeights {
    let mut sizes = Vec::new();
    let mut out = Vec::new();
    for (k, l) in layers.iter().enumerate() {
        let shape = l.ws.size();
        let (n_out, n_in) = (shape[0] as usize, shape[1] as usize);
        if k == 0 {
            sizes.push(n_in);
        }
        sizes.push(n_out);
        let w = crate::values(&l.ws);
        let bias = l.bs.as_ref().map_or(vec![0.0; n_out], crate::values);
        out.push(LayerWeights {
            weight: w.chunks(n_in).map(|r| r.to_vec()).collect(),
            bias,
        });
    }
    NetworkWeights {
        sizes,
        activation,
        layers: out,
    }
}
