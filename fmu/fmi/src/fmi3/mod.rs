//! FMI 3.0 Co-Simulation: its C [`types`], every function ([`functions`]), its
//! `modelDescription.xml` ([`description`]) and the [`export_fmi3!`](crate::export_fmi3) macro
//! ([`export`]). The half of the layer that mirrors [`crate::fmi2`], over the shared parts.

pub mod description;
pub mod export;
pub mod functions;
pub mod types;
