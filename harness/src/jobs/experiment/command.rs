//! `limbic experiment`: one of the task's figures (or the fear-conditioning experiment), its
//! plan, and the table it prints.

use super::super::JobError;
use limbic::task::TaskConfig;
use std::path::{Path, PathBuf};

/// What `limbic experiment` was given besides the loaded task.
#[derive(Debug, Clone)]
pub struct ExperimentArgs {
    /// The task as named on the command line (for the runs' own command lines in a plan).
    pub task: String,
    /// The `--set` overrides, likewise.
    pub set: Vec<String>,
    pub name: Option<String>,
    pub figure: Option<String>,
    pub seeds: usize,
    pub episodes: usize,
    pub threads: usize,
    pub out: PathBuf,
    /// Only list the runs (done or to run).
    pub plan: bool,
    /// The plan as JSON.
    pub json: bool,
    /// Of a variants figure, only these variants (empty: all).
    pub variants: Vec<String>,
}

/// `task` with its variants figure `key` reduced to the variants named (in the file's order).
pub fn only_variants(
    task: &TaskConfig,
    key: &str,
    names: &[String],
) -> Result<TaskConfig, JobError> {
    let usage = |m: String| JobError::Usage(m);
    let mut task = task.clone();
    let list = task
        .experiments
        .get_mut("figures")
        .and_then(|f| f.get_mut(key))
        .filter(|f| f.get("kind").and_then(|k| k.as_str()) == Some("variants"))
        .and_then(|f| f.get_mut("variants"))
        .and_then(|v| v.as_array_mut())
        .ok_or_else(|| {
            usage(format!(
                "--variant needs a variants figure; {key} is not one"
            ))
        })?;
    let name_of = |v: &serde_json::Value| v.get("name").and_then(|n| n.as_str()).map(String::from);
    let known: Vec<String> = list.iter().filter_map(name_of).collect();
    if let Some(unknown) = names.iter().find(|n| !known.contains(n)) {
        return Err(usage(format!(
            "figure {key} has no variant {unknown:?} (it has: {})",
            known.join(", ")
        )));
    }
    list.retain(|v| name_of(v).is_some_and(|n| names.contains(&n)));
    Ok(task)
}

/// `--summarise FILE...`: the tables of figures' data files, recomputed and printed; with
/// `check`, also an error naming every file whose table `check` (e.g. docs/results.md) does
/// not hold verbatim.
pub fn summarise(files: &[PathBuf], check: Option<&Path>) -> Result<(), JobError> {
    let doc = match check {
        Some(path) => Some(std::fs::read_to_string(path).map_err(super::super::io_error(path))?),
        None => None,
    };
    let mut differing = Vec::new();
    for file in files {
        let d = super::data::read(file)?;
        let table = super::recompute::table(&super::recompute::summarise(&d)?);
        if files.len() > 1 {
            println!("{}:\n", file.display());
        }
        println!("{table}");
        if doc
            .as_deref()
            .is_some_and(|doc| !super::recompute::holds_table(doc, &table))
        {
            differing.push(file.display().to_string());
        }
    }
    match (check, differing.is_empty()) {
        (Some(doc), false) => Err(JobError::Mismatch(format!(
            "{} does not hold the tables recomputed from {}",
            doc.display(),
            differing.join(", ")
        ))),
        (Some(doc), true) => {
            println!("{} holds all {} tables", doc.display(), files.len());
            Ok(())
        }
        (None, _) => Ok(()),
    }
}

/// Run (or plan) the experiment and print its table.
pub fn run(task: &TaskConfig, a: &ExperimentArgs) -> Result<(), JobError> {
    let number = match (a.name.as_deref(), a.figure.as_deref()) {
        (Some("fear-conditioning"), None) | (None, Some("5")) => {
            super::run_fear_conditioning(&a.out)?;
            println!(
                "wrote {}/fear_conditioning.svg and fear_conditioning.json",
                a.out.display()
            );
            return Ok(());
        }
        (None, Some(n)) => n.to_string(),
        _ => {
            let known = super::figure_keys(task);
            return Err(JobError::Usage(format!(
                "choose `limbic experiment fear-conditioning` or `limbic experiment --task {} --figure N` with N one of {known:?}",
                task.name
            )));
        }
    };
    if a.seeds == 0 || a.episodes == 0 {
        return Err(JobError::Usage(
            "--seeds and --episodes must be positive".into(),
        ));
    }
    let filtered;
    let task = if a.variants.is_empty() {
        task
    } else {
        filtered = only_variants(task, &number, &a.variants)?;
        &filtered
    };
    if a.plan {
        let runs = super::plan(task, &number, a.seeds, a.episodes, &a.out)?;
        let runs: Vec<_> = runs
            .into_iter()
            .map(|r| r.with_command(&a.task, &a.set))
            .collect();
        if a.json {
            println!(
                "{}",
                serde_json::to_string_pretty(&runs).expect("plan serialises")
            );
        } else {
            for r in &runs {
                println!(
                    "{:<8} H {:>2} seed {} {:>3} episodes  {}  {}",
                    r.method,
                    r.horizon,
                    r.seed,
                    r.episodes,
                    r.dir.display(),
                    if r.done { "done" } else { "to run" }
                );
            }
        }
        return Ok(());
    }
    use super::{file_stem, run_figure, table, FigureOutcome};
    let stem = file_stem(&number);
    match run_figure(task, &number, a.seeds, a.episodes, a.threads, &a.out)? {
        FigureOutcome::Returns(r) => {
            print!("{}", table(&r));
            println!(
                "wrote {0}/{stem}.svg, {stem}.json, {stem}.md and one folder per run",
                a.out.display()
            );
        }
        FigureOutcome::Change(r) => {
            print!("{}", super::change::table(&r));
            println!(
                "wrote {0}/{stem}.svg, {stem}.json, {stem}.md and one folder per run",
                a.out.display()
            );
        }
        FigureOutcome::Variants(r) => {
            print!("{}", super::variants::table(&r));
            println!(
                "wrote {0}/{stem}.svg, {stem}.json, {stem}.md and one folder per variant",
                a.out.display()
            );
        }
        FigureOutcome::Traces(r) => {
            print!("{}", super::trace_table::table(&r));
            println!(
                "wrote {0}/{stem}.svg, {stem}.md and {stem}.data.json (of the seed-{1} emotion run)",
                a.out.display(),
                r.seed
            );
        }
        FigureOutcome::Trajectories(table) => {
            print!("{table}");
            println!(
                "wrote {0}/{stem}.svg, {stem}.json, {stem}.md and {stem}.data.json",
                a.out.display()
            );
        }
    }
    Ok(())
}
