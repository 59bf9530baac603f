//! `limbic fmu build`: package a task's controller as `limbic_<task>.fmu` — the generated
//! `modelDescription.xml` (FMI 2.0, or FMI 3.0 with `--fmi 3`), the shared library as
//! `binaries/linux64/limbic_<task>.so` (FMI 3.0: `binaries/x86_64-linux/`), the task
//! configuration (and optionally a starting state) in `resources/`, and an HTML page of the
//! variables in `documentation/`.

use limbic::nn::interchange::WeightFile;
use limbic::task::TaskConfig;
use limbic_controller_fmu::{ControllerFmu, INITIAL_STATE_FILE, TASK_FILE};
use limbic_fmi::description::{check_variables, xml_escape, Description};
use limbic_fmi::description3::check_variables3;
use limbic_fmi::standard::{binaries_dir, describe};
use limbic_fmi::{Causality, Variable, Version};
use std::io::Write;
use std::path::{Path, PathBuf};
use thiserror::Error;
use zip::write::SimpleFileOptions;

#[derive(Debug, Error)]
pub enum BuildError {
    #[error("I/O error on {path}: {source}")]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
    #[error("writing {path}: {message}")]
    Zip { path: String, message: String },
    #[error(
        "cannot find the controller library {name} next to {exe} or in its parent folder; \
         build it (`cargo build --release -p limbic-fmu`) or pass --library"
    )]
    NoLibrary { name: &'static str, exe: String },
    #[error("weights: {0}")]
    Weights(String),
    #[error("the variable table of {fmu}: {message}")]
    Variables { fmu: String, message: String },
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> BuildError {
    let path = path.display().to_string();
    move |source| BuildError::Io { path, source }
}

/// The controller library's file name as cargo builds it.
pub const CONTROLLER_LIBRARY: &str = "liblimbic_fmu.so";
/// The cart-pole plant library's file name as cargo builds it.
pub const PLANT_LIBRARY: &str = "liblimbic_plant_fmu.so";

/// Where `scripts/portable.sh` builds the libraries against glibc 2.17 (cargo-zigbuild), beside
/// the native build: `target/<this>/release/` next to `target/release/`.
pub const PORTABLE_TARGET: &str = "x86_64-unknown-linux-gnu";

/// Find `name` next to the running executable, or one folder up (tests run from `deps/`). The
/// portable build of the same profile is preferred when it is at least as new as the native one
/// (so an FMU is portable after `scripts/portable.sh`, and a later native rebuild of changed
/// code is never shadowed by a stale portable library).
pub fn locate_library(name: &'static str) -> Result<PathBuf, BuildError> {
    let exe = std::env::current_exe().unwrap_or_default();
    let mut dir = exe.parent().map(Path::to_path_buf);
    for _ in 0..2 {
        let Some(d) = dir else { break };
        let candidate = d.join(name);
        if candidate.is_file() {
            let portable = portable_sibling(&d, name);
            return Ok(match portable {
                Some(p) if modified(&p) >= modified(&candidate) => p,
                _ => candidate,
            });
        }
        dir = d.parent().map(Path::to_path_buf);
    }
    Err(BuildError::NoLibrary {
        name,
        exe: exe.display().to_string(),
    })
}

/// `target/release/` (or its `deps/`, where tests run) →
/// `target/x86_64-unknown-linux-gnu/release/<name>`, when it exists.
fn portable_sibling(dir: &Path, name: &str) -> Option<PathBuf> {
    let profile_dir = if dir.file_name()? == "deps" {
        dir.parent()?
    } else {
        dir
    };
    let p = profile_dir
        .parent()?
        .join(PORTABLE_TARGET)
        .join(profile_dir.file_name()?)
        .join(name);
    p.is_file().then_some(p)
}

fn modified(p: &Path) -> Option<std::time::SystemTime> {
    std::fs::metadata(p).and_then(|m| m.modified()).ok()
}

/// `limbic_<task>`.
pub fn controller_identifier(task: &TaskConfig) -> String {
    format!("limbic_{}", task.name)
}

pub use limbic_controller_fmu::task_text;

/// The variable table's checks for `version` (FMI 3.0 also wants references unique across types).
fn check_version(version: Version, variables: &[Variable]) -> Result<(), String> {
    match version {
        Version::Fmi2 => check_variables(variables),
        Version::Fmi3 => check_variables3(variables),
    }
}

/// The entries of one FMU archive.
struct Entries(Vec<(String, Vec<u8>, u32)>);

impl Entries {
    fn add(&mut self, name: &str, bytes: Vec<u8>, mode: u32) {
        self.0.push((name.to_string(), bytes, mode));
    }

    /// Write the archive atomically (a temporary file renamed into place).
    fn write(self, path: &Path) -> Result<(), BuildError> {
        let tmp = path.with_extension("fmu.partial");
        let file = std::fs::File::create(&tmp).map_err(io(&tmp))?;
        let mut zip = zip::ZipWriter::new(file);
        let zerr = |e: zip::result::ZipError| BuildError::Zip {
            path: path.display().to_string(),
            message: e.to_string(),
        };
        for (name, bytes, mode) in self.0 {
            let options = SimpleFileOptions::default()
                .compression_method(zip::CompressionMethod::Deflated)
                .unix_permissions(mode);
            zip.start_file(name, options).map_err(zerr)?;
            zip.write_all(&bytes).map_err(io(path))?;
        }
        let file = zip.finish().map_err(zerr)?;
        file.sync_all().map_err(io(&tmp))?;
        std::fs::rename(&tmp, path).map_err(io(path))
    }
}

/// The variable table of an FMU's documentation page.
fn variable_rows(variables: &[Variable]) -> String {
    let mut rows = String::new();
    for v in variables {
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{:?}</td><td>{:?}</td><td>{:?}</td>\
             <td>{}</td><td>{}</td><td>{}</td></tr>\n",
            xml_escape(&v.name),
            v.value_reference,
            v.ty,
            v.causality,
            v.variability,
            if v.calculated {
                "(calculated)".to_string()
            } else {
                xml_escape(&v.start)
            },
            xml_escape(v.unit.as_deref().unwrap_or("")),
            xml_escape(&v.description)
        ));
    }
    rows
}

/// One episode in seconds: the DefaultExperiment's stopTime.
pub fn episode_seconds(task: &TaskConfig) -> f64 {
    task.episode_steps as f64 * task.control_dt
}

fn standard_name(version: Version) -> &'static str {
    match version {
        Version::Fmi2 => "FMI 2.0",
        Version::Fmi3 => "FMI 3.0",
    }
}

/// The plant FMU's `documentation/index.html`.
fn plant_documentation(
    version: Version,
    task: &TaskConfig,
    id: &str,
    guid: &str,
    variables: &[Variable],
) -> String {
    format!(
        r#"<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>{id}</title></head><body>
<h1>{id}: limbic's rapier cart-pole plant for the {name} task</h1>
<p>{desc}</p>
<p>GUID <code>{guid}</code>. {standard} Co-Simulation, sampled with the control period T = {dt} s:
a communication step h must divide it (h = T/n, n &ge; 1, sizes may vary between steps) and not
cross a control instant; other steps are refused, and each step must start where the last one
ended. The step that starts at a control instant samples the <code>action.*</code> inputs (clamped
into their range) and <code>reset</code>; the step that ends the period integrates it with the
sampled action and outputs the new observation, which holds in between (at h = T each
<code>{prefix}DoStep(t, h)</code> applies the action over [t, t + h]). At initialisation the plant draws the
first episode's initial state from its <code>seed</code> (the observation outputs are
<code>calculated</code>); a step with <code>reset</code> set starts the next episode instead of
integrating (a reset before the first integration step keeps the state drawn at
initialisation). The plant offers no FMU state (rapier's solver state is not captured).</p>
<table border="1" cellspacing="0" cellpadding="3">
<tr><th>name</th><th>vr</th><th>type</th><th>causality</th><th>variability</th><th>start</th><th>unit</th><th>description</th></tr>
{rows}</table>
</body></html>
"#,
        name = xml_escape(&task.name),
        desc = xml_escape(&task.description),
        dt = task.control_dt,
        rows = variable_rows(variables),
        standard = standard_name(version),
        prefix = version.prefix(),
    )
}

/// The controller FMU's `documentation/index.html`.
fn documentation(
    version: Version,
    task: &TaskConfig,
    id: &str,
    guid: &str,
    variables: &[Variable],
) -> String {
    let rows = variable_rows(variables);
    format!(
        r#"<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>{id}</title></head><body>
<h1>{id}: the limbic controller for the {name} task</h1>
<p>{desc}</p>
<p>GUID <code>{guid}</code>. {standard} Co-Simulation, a sampled controller with the control
period T = {dt} s: a communication step h must divide it (h = T/n, n &ge; 1, sizes may vary
between steps) and not cross a control instant; other steps are refused, and each step must
start where the last one ended. Each <code>{prefix}DoStep(t, h)</code> that starts at a control
instant reads the observation set for time t, records the transition from the previous
decision, and outputs the action to apply over [t, t + T]; the steps in between hold it. An
observation outside its declared range is taken with a warning and clamped
(<code>input_policy</code> = 0, the default) or refused (1). A master that steps
the controller before the plant and hands the plant the fresh output (Gauss-Seidel) uses
<code>action_delay</code> = 0; one that steps every FMU from the previous values (Jacobi:
libcosim, ecos, OMSimulator) sets <code>action_delay</code> = 1. Set <code>episode_end</code> in the step whose
observation ends an episode: the FMU learns there (this step can take seconds) and outputs no
action. The FMU state (<code>{get_state}</code>, <code>{serialize_state}</code>) holds
everything learned.</p>
<table border="1" cellspacing="0" cellpadding="3">
<tr><th>name</th><th>vr</th><th>type</th><th>causality</th><th>variability</th><th>start</th><th>unit</th><th>description</th></tr>
{rows}</table>
<p>Log categories: {cats}.</p>
</body></html>
"#,
        name = xml_escape(&task.name),
        desc = xml_escape(&task.description),
        dt = task.control_dt,
        standard = standard_name(version),
        prefix = version.prefix(),
        get_state = version.fmu_state_function("Get"),
        serialize_state = version.fmu_state_function("Serialize"),
        cats = limbic_fmi::logger::CATEGORIES
            .iter()
            .map(|(n, _)| format!("<code>{n}</code>"))
            .collect::<Vec<_>>()
            .join(", ")
    )
}

/// Write `DIR/limbic_<task>.fmu` around the controller library `library`; `initial_state`
/// (serialised FMU state bytes) makes instances start from it, `weights` (checked against the
/// task's controller first) makes every new controller start from those networks.
pub fn build_controller_fmu(
    task: &TaskConfig,
    library: &Path,
    out_dir: &Path,
    initial_state: Option<&[u8]>,
    weights: Option<&WeightFile>,
) -> Result<PathBuf, BuildError> {
    build_controller_fmu_for(
        Version::Fmi2,
        task,
        library,
        out_dir,
        initial_state,
        weights,
    )
}

/// [`build_controller_fmu`] for either standard (the library carries both).
pub fn build_controller_fmu_for(
    version: Version,
    task: &TaskConfig,
    library: &Path,
    out_dir: &Path,
    initial_state: Option<&[u8]>,
    weights: Option<&WeightFile>,
) -> Result<PathBuf, BuildError> {
    let id = controller_identifier(task);
    let text = task_text(task);
    let model = ControllerFmu::new(task.clone(), &text);
    let variables = limbic_fmi::FmuModel::variables(&model).to_vec();
    check_version(version, &variables).map_err(|message| BuildError::Variables {
        fmu: id.clone(),
        message,
    })?;
    let xml = describe(
        version,
        &Description {
            model_name: &id,
            model_identifier: &id,
            guid: model.guid(),
            description: &format!(
                "limbic: emotion-modulated model-based / model-free learning controller for {}",
                task.description
            ),
            step_size: task.control_dt,
            stop_time: episode_seconds(task),
            variable_step: true,
            variables: &variables,
            has_state: true,
        },
    );
    let so = std::fs::read(library).map_err(io(library))?;
    let mut e = Entries(Vec::new());
    e.add("modelDescription.xml", xml.into_bytes(), 0o644);
    e.add(&format!("{}/{id}.so", binaries_dir(version)), so, 0o755);
    e.add(&format!("resources/{TASK_FILE}"), text.into_bytes(), 0o644);
    if let Some(state) = initial_state {
        e.add(
            &format!("resources/{INITIAL_STATE_FILE}"),
            state.to_vec(),
            0o644,
        );
    }
    if let Some(w) = weights {
        let method = task.controller.method;
        let mut agent = limbic::agent::Agent::new(task, method, 0)
            .map_err(|e| BuildError::Weights(e.to_string()))?;
        agent
            .import_weights(w, "--weights")
            .map_err(|e| BuildError::Weights(e.to_string()))?;
        e.add(
            &format!("resources/{}", limbic_controller_fmu::WEIGHTS_FILE),
            w.to_json().into_bytes(),
            0o644,
        );
    }
    e.add(
        "documentation/index.html",
        documentation(version, task, &id, model.guid(), &variables).into_bytes(),
        0o644,
    );
    std::fs::create_dir_all(out_dir).map_err(io(out_dir))?;
    let path = out_dir.join(format!("{id}.fmu"));
    e.write(&path)?;
    Ok(path)
}

/// The value references of a controller FMU's observation inputs and action outputs, by the
/// task's variable names (what a master connects).
pub fn controller_ports(task: &TaskConfig) -> (Vec<u32>, Vec<u32>) {
    let vars = limbic_controller_fmu::variables::controller_variables(task);
    let pick = |prefix: &str, c: Causality| {
        vars.iter()
            .filter(|v| v.causality == c && v.name.starts_with(prefix))
            .map(|v| v.value_reference)
            .collect::<Vec<_>>()
    };
    (
        pick("observation.", Causality::Input),
        pick("action.", Causality::Output),
    )
}

/// `<task>_plant`'s identifier: `limbic_<task>_plant`.
pub fn plant_identifier(task: &TaskConfig) -> String {
    format!("limbic_{}_plant", task.name)
}

/// Write `DIR/limbic_<task>_plant.fmu` (the rapier cart-pole) around the plant library.
pub fn build_plant_fmu(
    task: &TaskConfig,
    library: &Path,
    out_dir: &Path,
) -> Result<PathBuf, BuildError> {
    build_plant_fmu_for(Version::Fmi2, task, library, out_dir)
}

/// [`build_plant_fmu`] for either standard (the library carries both).
pub fn build_plant_fmu_for(
    version: Version,
    task: &TaskConfig,
    library: &Path,
    out_dir: &Path,
) -> Result<PathBuf, BuildError> {
    let id = plant_identifier(task);
    let text = task_text(task);
    let guid = crate::plant_fmu::plant_guid(&text);
    let variables = crate::plant_fmu::plant_variables(task);
    check_version(version, &variables).map_err(|message| BuildError::Variables {
        fmu: id.clone(),
        message,
    })?;
    let xml = describe(
        version,
        &Description {
            model_name: &id,
            model_identifier: &id,
            guid: &guid,
            description: &format!("limbic's rapier plant for {}", task.description),
            step_size: task.control_dt,
            stop_time: episode_seconds(task),
            variable_step: true,
            variables: &variables,
            has_state: false,
        },
    );
    let so = std::fs::read(library).map_err(io(library))?;
    let mut e = Entries(Vec::new());
    e.add("modelDescription.xml", xml.into_bytes(), 0o644);
    e.add(&format!("{}/{id}.so", binaries_dir(version)), so, 0o755);
    e.add(&format!("resources/{TASK_FILE}"), text.into_bytes(), 0o644);
    e.add(
        "documentation/index.html",
        plant_documentation(version, task, &id, &guid, &variables).into_bytes(),
        0o644,
    );
    std::fs::create_dir_all(out_dir).map_err(io(out_dir))?;
    let path = out_dir.join(format!("{id}.fmu"));
    e.write(&path)?;
    Ok(path)
}
