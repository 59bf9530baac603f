//! # limbic — the controller core
//!
//! Plain Rust: the paper's concepts as modules. The controller knows nothing of FFI or FMI (this
//! crate has neither): the FMI layer (`limbic-fmi`, in `fmu/fmi/`) and the controller's FMU model
//! (`limbic-controller-fmu`, in `fmu/controller/`) sit beside it, and Cargo keeps them apart.
//!
//! * [`dynamics`] — the probabilistic ensemble dynamics model (eqs 1–2) and its replay buffer.
//! * [`nn`] — the networks everything is built from, with exact input derivatives.
//! * [`task`] — a task configuration: variables, reward (eq 12), episode length, model sizes.
//! * [`reward`] — the quadratic reward of eq (12), with the sign of READING-NOTES §1.
//! * [`rng`] — the one seeded random generator, part of every saved state (from
//!   `limbic-conventions`, which the plants share).
//! * [`persist`] — versioned, checksummed binary format and atomic file writes; [`persist::Snapshot`]
//!   saves and restores what each part has learned.
//! * [`actor_critic`] — the model-free learner: critic and DPG actor (eqs 4–10).
//! * [`gac`] — the guide actor-critic: the KL- and entropy-constrained guide policy around the
//!   actor (eqs 14–16, 48–61) and the critic's terminal value for the planner (eqs 17–19).
//! * [`control`] — H-step model-based control (Algorithm 1): box-constrained iLQR.
//! * [`emotion`] — the amygdala network (eqs 38–44, Table I), the prediction errors it reads
//!   (eqs 45–46) and the horizon it sets (eq 47).
//! * [`config`] — strict loading of JSON configuration, with the file and field path in every
//!   error (from `limbic-conventions`).
//! * [`error`] — the core's error enums.
//! * [`controller`] — the `controller` section of a task file (method, exploration, learning).
//! * [`agent`] — the learning controller the fronts drive: observe, decide, learn (blocking or
//!   in the background).

pub mod actor_critic;
pub mod agent;
pub mod control;
pub mod controller;
pub mod dynamics;
pub mod emotion;
pub mod error;
pub mod gac;
pub mod nn;
pub mod persist;
pub mod reward;
pub mod task;

// Shared with the plants (crate `limbic-conventions`), so that a plant needs no controller.
pub use limbic_conventions::{config, rng};

pub use error::{ConfigError, DataError, PersistError};
pub use rng::Rng;

/// The version of the numbers this code computes: what a seeded run gives for a configuration.
///
/// Raised by every change that alters any seeded result (an equation, a default, the order of a
/// sum, which stream a draw comes from). Run reports carry it, and `limbic experiment` reruns a
/// stored run made under another version instead of reusing it, so a figure never mixes
/// numerics. The harness's `numerics_version` test holds short seeded runs of MF, MB and the
/// emotion-modulated controller to recorded fingerprints, so that a change which alters them
/// fails until the version is raised (iLQR's baseline is not among them).
///
/// History: 1 — the first stamped version (the amygdala's initial weights from a stream of their
/// own, so that every method starts from the same networks and warm-up for a seed). 2 — the DPG
/// step's ∂Q/∂u in f64 by reverse mode (one backward pass instead of n + m forward tangents:
/// the same values to rounding, other bits).
pub const NUMERICS_VERSION: u32 = 2;

/// The class of machine whose bits a seeded run has: the f64 matrix products run through faer,
/// whose kernels (and so the order of a sum's terms) follow the CPU's vector extensions, so the
/// same configuration and seed give the same bits on one class and other bits on another.
/// (The planner's and the f32 training's own kernel gives the same bits on every class.)
pub fn numerics_class() -> String {
    #[cfg(target_arch = "x86_64")]
    {
        let avx2 = std::arch::is_x86_feature_detected!("avx2")
            && std::arch::is_x86_feature_detected!("fma");
        let avx512 = std::arch::is_x86_feature_detected!("avx512f");
        format!(
            "x86_64 {}, {}",
            if avx2 { "avx2+fma" } else { "no avx2+fma" },
            if avx512 { "avx512f" } else { "no avx512f" }
        )
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        std::env::consts::ARCH.to_string()
    }
}
