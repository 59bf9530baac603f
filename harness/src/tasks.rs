//! Task configurations: the embedded defaults from `models/`, or a file given by path.

use limbic::task::TaskConfig;
use limbic::ConfigError;
use std::path::Path;

/// Built-in task files, embedded at compile time.
const EMBEDDED: &[(&str, &str)] = &[
    ("cartpole", include_str!("../../models/cartpole.json")),
    ("jaco", include_str!("../../models/jaco.json")),
];

pub fn embedded_names() -> Vec<&'static str> {
    EMBEDDED.iter().map(|(n, _)| *n).collect()
}

/// `name_or_path` is an embedded task name (`cartpole`) or the path of a task file.
pub fn load(name_or_path: &str) -> Result<TaskConfig, ConfigError> {
    if let Some((name, text)) = EMBEDDED.iter().find(|(n, _)| *n == name_or_path) {
        return TaskConfig::from_json(text, &format!("models/{name}.json (embedded)"));
    }
    let path = Path::new(name_or_path);
    if path.exists() {
        return TaskConfig::from_path(path);
    }
    Err(ConfigError::Invalid {
        file: name_or_path.to_string(),
        field: "--task".to_string(),
        message: format!(
            "neither a built-in task ({}) nor an existing file",
            embedded_names().join(", ")
        ),
    })
}
