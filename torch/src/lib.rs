//! limbic's libtorch backend, through tch. It gives limbic what the native code cannot:
//!
//! * **An autograd oracle** ([`graph`]): the functions whose derivatives the planner relies on
//!   — an MLP, the ensemble mean, the critic through its normalisation, the GAC dual of eq (58)
//!   — written as tch graphs, so that libtorch's reverse-mode autograd checks the native
//!   closed-form derivatives (`tests/autograd_oracle.rs`).
//! * **A second implementation of the network interface** ([`TorchMlp`], the core's
//!   `limbic::nn::Network` trait) on CPU or CUDA tensors.
//!
//! Everything is f64, as in the native backend. This crate is a workspace member that the
//! controller FMU never links (`ldd` on the FMU shows the C runtime only).

pub mod export;
pub mod graph;
pub mod mlp;
pub mod trainer;

pub use mlp::TorchMlp;
pub use trainer::TorchTraining;

use thiserror::Error;

#[derive(Debug, Error)]
pub enum TorchError {
    #[error("libtorch: {0}")]
    Torch(#[from] tch::TchError),
    #[error("CUDA requested but libtorch sees no CUDA device")]
    NoCuda,
}

/// `cpu`, `cuda` or `cuda:N`.
pub fn device(name: &str) -> Result<tch::Device, TorchError> {
    match name {
        "cpu" => Ok(tch::Device::Cpu),
        "cuda" if tch::Cuda::is_available() => Ok(tch::Device::Cuda(0)),
        n => match n.strip_prefix("cuda:").and_then(|i| i.parse().ok()) {
            Some(i) if tch::Cuda::is_available() && (i as i64) < tch::Cuda::device_count() => {
                Ok(tch::Device::Cuda(i))
            }
            _ => Err(TorchError::NoCuda),
        },
    }
}

/// A host slice as a 1-D f64 tensor on `device`.
pub fn tensor(values: &[f64], device: tch::Device) -> tch::Tensor {
    tch::Tensor::from_slice(values).to_device(device)
}

/// A tensor's values on the host, flattened in row-major order.
pub fn values(t: &tch::Tensor) -> Vec<f64> {
    let flat = t
        .to_device(tch::Device::Cpu)
        .to_kind(tch::Kind::Double)
        .contiguous()
        .view(-1);
    Vec::<f64>::try_from(&flat).expect("a contiguous f64 tensor converts")
}
