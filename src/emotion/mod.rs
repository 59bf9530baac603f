//! Emotion processing (paper §IV-B): the amygdala network whose output e = x_CeM will set the
//! planning horizon.

pub mod amygdala;
pub mod deliberation;
pub mod errors;
pub mod fear_conditioning;
pub mod modulation;

pub use amygdala::{Amygdala, AmygdalaConfig};
pub use deliberation::{DeliberationMeasure, Probe};
pub use errors::Variant;
pub use modulation::{EmotionConfig, EmotionModulator, EmotionReading};
