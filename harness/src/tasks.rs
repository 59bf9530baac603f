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

/// [`load`] with `sets` applied: each `dotted.path=value` replaces one field of the task file
/// before it is read (the value is JSON — a number, `true`, `[1, 2]`, `"text"` — or else a
/// bare string). A path must name an existing field, or a new key of an existing object; the
/// fields of the `controller` section may leave out `controller.` (`emotion.k=40`). The task
/// file's own checks then apply to the result.
pub fn load_with(name_or_path: &str, sets: &[String]) -> Result<TaskConfig, ConfigError> {
    if sets.is_empty() {
        return load(name_or_path);
    }
    let (text, file) = source(name_or_path)?;
    let mut value: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| ConfigError::Parse {
            file: file.clone(),
            field: String::new(),
            message: e.to_string(),
        })?;
    for set in sets {
        apply_set(&mut value, set, &file)?;
    }
    let label = format!("{file} with --set {}", sets.join(" --set "));
    TaskConfig::from_json(&value.to_string(), &label)
}

fn bad_set(file: &str, set: &str, message: impl Into<String>) -> ConfigError {
    ConfigError::Invalid {
        file: file.to_string(),
        field: format!("--set {set}"),
        message: message.into(),
    }
}

/// `path=value` into `root` (see [`load_with`]).
pub fn apply_set(root: &mut serde_json::Value, set: &str, file: &str) -> Result<(), ConfigError> {
    let (path, raw) = set
        .split_once('=')
        .ok_or_else(|| bad_set(file, set, "expected PATH=VALUE"))?;
    let value: serde_json::Value =
        serde_json::from_str(raw).unwrap_or_else(|_| serde_json::Value::String(raw.to_string()));
    let mut keys: Vec<&str> = path.split('.').collect();
    if keys.iter().any(|k| k.is_empty()) {
        return Err(bad_set(file, set, "empty path segment"));
    }
    // The controller section's fields may leave out `controller.` (`emotion.k`).
    let at_root = root.get(keys[0]).is_some();
    if !at_root
        && root
            .get("controller")
            .and_then(|c| c.get(keys[0]))
            .is_some()
    {
        keys.insert(0, "controller");
    }
    let mut node = root;
    for (i, key) in keys.iter().enumerate() {
        let last = i + 1 == keys.len();
        node = match node {
            serde_json::Value::Object(map) => {
                if last {
                    map.insert(key.to_string(), value);
                    return Ok(());
                }
                map.get_mut(*key).ok_or_else(|| {
                    bad_set(file, set, format!("no field `{}`", keys[..=i].join(".")))
                })?
            }
            serde_json::Value::Array(items) => {
                let index: usize = key.parse().map_err(|_| {
                    bad_set(
                        file,
                        set,
                        format!("`{}` is a list: index it by number", keys[..i].join(".")),
                    )
                })?;
                let len = items.len();
                let slot = items.get_mut(index).ok_or_else(|| {
                    bad_set(file, set, format!("index {index} beyond the {len} entries"))
                })?;
                if last {
                    *slot = value;
                    return Ok(());
                }
                slot
            }
            _ => {
                return Err(bad_set(
                    file,
                    set,
                    format!("`{}` is not an object or a list", keys[..i].join(".")),
                ))
            }
        };
    }
    Ok(())
}

/// The text of a task and the name to report it by.
fn source(name_or_path: &str) -> Result<(String, String), ConfigError> {
    if let Some((name, text)) = EMBEDDED.iter().find(|(n, _)| *n == name_or_path) {
        return Ok((text.to_string(), format!("models/{name}.json (embedded)")));
    }
    let path = Path::new(name_or_path);
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Io {
        file: file.clone(),
        source,
    })?;
    Ok((text, file))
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

/// The task file's `experiments.<name>` section, parsed strictly (errors name the file and the
/// field; a missing section reads as null).
pub(crate) fn experiment_settings<T: serde::de::DeserializeOwned>(
    task: &limbic::task::TaskConfig,
    name: &str,
) -> Result<T, limbic::ConfigError> {
    let value = task
        .experiments
        .get(name)
        .cloned()
        .unwrap_or(serde_json::Value::Null);
    limbic::config::parse_value(&value, &task.source, &format!("experiments.{name}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sets_reach_nested_fields_lists_and_the_controller_section() {
        let t = load_with(
            "cartpole",
            &[
                "emotion.k=40".into(),
                "controller.ilqr.max_iterations=3".into(),
                "plant.initial_std.1=0.5".into(),
                "emotion.variant=paper".into(),
                "controller.decision_budget_us=1000".into(),
            ],
        )
        .unwrap();
        assert_eq!(t.controller.emotion.k, 40.0);
        assert_eq!(t.controller.ilqr.max_iterations, 3);
        assert_eq!(t.plant["initial_std"][1], 0.5);
        assert_eq!(
            t.controller.emotion.variant,
            limbic::emotion::Variant::Paper
        );
        assert_eq!(t.controller.decision_budget_us, Some(1000.0));
        assert!(t.source.contains("--set emotion.k=40"));
    }

    #[test]
    fn bad_sets_name_what_is_wrong() {
        let err = |set: &str| {
            load_with("cartpole", &[set.to_string()])
                .unwrap_err()
                .to_string()
        };
        assert!(err("emotion.k").contains("PATH=VALUE"));
        assert!(err("nothing.here=1").contains("no field `nothing`"));
        assert!(err("plant.initial_std.x=1").contains("index it by number"));
        assert!(err("plant.initial_std.9=1").contains("beyond"));
        assert!(err("emotion.k.deeper=1").contains("not an object"));
        // A new key is caught by the task file's own checks.
        assert!(err("emotion.kk=1").contains("kk"));
        // A value of the wrong type, likewise.
        assert!(err("emotion.k=fast").contains("emotion.k") || err("emotion.k=fast").contains("k"));
    }
}
