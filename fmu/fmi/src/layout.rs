//! What limbic's two FMUs (the controller and the cart-pole plant) lay out alike, so that a
//! master that knows one knows the other and neither FMU's model needs the other's crate.

/// The task file inside each FMU's `resources/` folder (both GUIDs are hashes of its text).
pub const TASK_FILE: &str = "task.json";

/// Where an FMU's own variables start: the task-sized blocks (observations, actions) lie below,
/// from reference 0; this is above the largest blocks a task may declare.
pub const FIXED_BASE: u32 = 10_000;
