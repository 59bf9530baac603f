//! Neural networks, natively: MLPs with smooth activations, batched through faer, with exact
//! input derivatives, trained by Adam.

pub mod activation;
pub mod activation32;
pub mod adam;
mod derivatives;
pub mod fastexp;
pub mod interchange;
pub mod kernel;
pub mod mlp;
pub mod mlp32;
pub mod network;
mod precision;
pub mod train32;
pub mod transpose;
pub mod workspace32;

pub use activation::Activation;
pub use adam::{Adam, AdamConfig};
pub use mlp::{Mlp, MlpSpec, MlpWorkspace};
pub use mlp32::Mlp32;
pub use network::{NativeNetwork, Network};
pub use precision::Precision;
pub use train32::Trainer32;
