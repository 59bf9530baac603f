//! What both standards' `modelDescription.xml` are made of: the same variable table the FMI
//! layer checks calls against (so the file and the binary cannot disagree about a value
//! reference), the GUID, the checks and the blocks they share. Each standard writes its own
//! file ([`crate::fmi2::description`], [`crate::fmi3::description`]).

use super::logger::CATEGORIES;
use super::model::{Causality, Variability, Variable};
use std::fmt::Write;

/// A GUID for an FMU of kind `salt` made from `text` (its configuration): FNV-1a (128 bit) of
/// the salt, the library's version and the text, written as a UUID. The same text always
/// gives the same GUID, so an FMU can check at instantiation that its description and its
/// resources belong together.
pub fn guid(salt: &str, text: &str) -> String {
    const PRIME: u128 = 0x0000_0000_0100_0000_0000_0000_0000_013B;
    let mut h: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
    let version = env!("CARGO_PKG_VERSION");
    for &b in salt
        .as_bytes()
        .iter()
        .chain(b" ")
        .chain(version.as_bytes())
        .chain(b"\0")
        .chain(text.as_bytes())
    {
        h ^= b as u128;
        h = h.wrapping_mul(PRIME);
    }
    let s = format!("{h:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &s[0..8],
        &s[8..12],
        &s[12..16],
        &s[16..20],
        &s[20..32]
    )
}

/// What the description says besides the variables.
pub struct Description<'a> {
    pub model_name: &'a str,
    pub model_identifier: &'a str,
    pub guid: &'a str,
    pub description: &'a str,
    pub step_size: f64,
    /// The DefaultExperiment's stopTime: one episode.
    pub stop_time: f64,
    /// `canHandleVariableCommunicationStepSize`: whether DoStep accepts steps other than
    /// `step_size`. limbic's FMUs sample and hold with the control period `step_size`
    /// (`sample_hold`): they accept every step that divides it, of varying sizes, and say so;
    /// FMI 3.0's `fixedInternalStepSize` is the period.
    pub variable_step: bool,
    pub variables: &'a [Variable],
    /// `canGetAndSetFMUstate` and `canSerializeFMUstate`.
    pub has_state: bool,
}

/// Every value reference names one variable per type (two variables of one type sharing a
/// value reference would be the same variable to a master), and every name is unique.
pub fn check_variables(variables: &[Variable]) -> Result<(), String> {
    let mut seen = std::collections::BTreeMap::new();
    let mut names = std::collections::BTreeSet::new();
    for v in variables {
        if let Some(other) = seen.insert((v.ty as u8, v.value_reference), &v.name) {
            return Err(format!(
                "{} and {other} share the {:?} value reference {}",
                v.name, v.ty, v.value_reference
            ));
        }
        if !names.insert(&v.name) {
            return Err(format!("two variables are named {}", v.name));
        }
    }
    Ok(())
}

/// Escape text for an XML attribute value.
pub fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for ch in s.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

pub(crate) fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::Input => "input",
        Causality::Output => "output",
    }
}

pub(crate) fn variability(v: Variability) -> &'static str {
    match v {
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

/// The blocks both standards' descriptions share: the units the variables use (and `extra`),
/// the log categories, the default experiment (one episode in control periods).
pub(crate) fn write_units_categories_experiment(
    x: &mut String,
    d: &Description,
    extra: Option<&str>,
) {
    let e = xml_escape;
    let mut units: Vec<&str> = d
        .variables
        .iter()
        .filter_map(|v| v.unit.as_deref())
        .chain(extra)
        .collect();
    units.sort_unstable();
    units.dedup();
    if !units.is_empty() {
        let _ = writeln!(x, "  <UnitDefinitions>");
        for u in units {
            let _ = writeln!(x, r#"    <Unit name="{}"/>"#, e(u));
        }
        let _ = writeln!(x, "  </UnitDefinitions>");
    }
    let _ = writeln!(x, "  <LogCategories>");
    for (name, description) in CATEGORIES {
        let _ = writeln!(
            x,
            r#"    <Category name="{name}" description="{}"/>"#,
            e(description)
        );
    }
    let _ = writeln!(x, "  </LogCategories>");
    let _ = writeln!(
        x,
        r#"  <DefaultExperiment startTime="0" stopTime="{:?}" stepSize="{:?}"/>"#,
        d.stop_time, d.step_size
    );
}
