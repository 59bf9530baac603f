//! The FMI 2.0 functions at the path they had before the layer was split into its halves
//! ([`crate::fmi2::functions`]), for code written against it.

pub use crate::fmi2::functions::*;
