//! FMI 2.0 Co-Simulation: its C [`types`], every function ([`functions`]), its
//! `modelDescription.xml` ([`description`]) and the [`export_fmi2!`](crate::export_fmi2) macro
//! ([`export`]). The half of the layer that mirrors [`crate::fmi3`], over the shared parts.

pub mod description;
pub mod export;
pub mod functions;
pub mod types;
