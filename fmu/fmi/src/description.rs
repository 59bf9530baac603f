//! `modelDescription.xml` from a variable table: the same table the FMI layer checks calls
//! against, so the file and the binary cannot disagree about a value reference.

use super::logger::CATEGORIES;
use super::model::{Causality, VarType, Variability, Variable};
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

/// The whole file. Outputs have no direct feed-through (`dependencies=""`): what a step outputs
/// was computed from the inputs set before it, so a master calls the controller first and the
/// plant second in each communication step.
pub fn model_description(d: &Description) -> String {
    let mut x = String::new();
    let e = xml_escape;
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{}" guid="{}" description="{}" generationTool="limbic {}" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
        e(d.model_name),
        e(d.guid),
        e(d.description),
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="{}" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="{state}" canSerializeFMUstate="{state}" providesDirectionalDerivative="false"/>"#,
        e(d.model_identifier),
        d.variable_step,
        state = d.has_state
    );
    write_units_categories_experiment(&mut x, d, None);
    let _ = writeln!(x, "  <ModelVariables>");
    for (i, v) in d.variables.iter().enumerate() {
        let initial = match v.causality {
            Causality::Input => "",
            Causality::Output if v.calculated => r#" initial="calculated""#,
            _ => r#" initial="exact""#,
        };
        let _ = writeln!(
            x,
            r#"    <!-- {} --><ScalarVariable name="{}" valueReference="{}" causality="{}" variability="{}"{initial} description="{}">"#,
            i + 1,
            e(&v.name),
            v.value_reference,
            causality(v.causality),
            variability(v.variability),
            e(&v.description)
        );
        let mut attrs = if v.calculated {
            String::new()
        } else {
            format!(r#" start="{}""#, e(&v.start))
        };
        if let Some(u) = &v.unit {
            let _ = write!(attrs, r#" unit="{}""#, e(u));
        }
        let fmt_bound = |b: f64| match v.ty {
            VarType::Integer => format!("{}", b as i64),
            _ => format!("{b:?}"),
        };
        if let Some(lo) = v.min {
            let _ = write!(attrs, r#" min="{}""#, fmt_bound(lo));
        }
        if let Some(hi) = v.max {
            let _ = write!(attrs, r#" max="{}""#, fmt_bound(hi));
        }
        let tag = match v.ty {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
        };
        let _ = writeln!(x, "      <{tag}{attrs}/>");
        let _ = writeln!(x, "    </ScalarVariable>");
    }
    let _ = writeln!(x, "  </ModelVariables>");
    let _ = writeln!(x, "  <ModelStructure>");
    let _ = writeln!(x, "    <Outputs>");
    for (i, v) in d.variables.iter().enumerate() {
        if v.causality == Causality::Output {
            let _ = writeln!(x, r#"      <Unknown index="{}" dependencies=""/>"#, i + 1);
        }
    }
    let _ = writeln!(x, "    </Outputs>");
    let calculated: Vec<usize> = (0..d.variables.len())
        .filter(|&i| d.variables[i].causality == Causality::Output && d.variables[i].calculated)
        .collect();
    if !calculated.is_empty() {
        let _ = writeln!(x, "    <InitialUnknowns>");
        for i in calculated {
            let _ = writeln!(x, r#"      <Unknown index="{}"/>"#, i + 1);
        }
        let _ = writeln!(x, "    </InitialUnknowns>");
    }
    let _ = writeln!(x, "  </ModelStructure>");
    let _ = writeln!(x, "</fmiModelDescription>");
    x
}
