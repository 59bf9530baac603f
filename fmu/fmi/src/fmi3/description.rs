//! The FMI 3.0 `modelDescription.xml` from the same variable table as FMI 2.0's
//! ([`crate::fmi2::description`]): typed elements (`Float64`, `Int32`, `Boolean`) in place of
//! `ScalarVariable`, value references in the model structure in place of indices, the
//! independent variable `time` the standard requires, and the `instantiationToken` (the FMI 2.0
//! GUID: the same task gives the same token).

use super::types::TIME_VALUE_REFERENCE;
use crate::description::{
    causality, variability, write_units_categories_experiment, xml_escape as e, Description,
};
use crate::model::{Causality, VarType, Variable};
use std::fmt::Write;

/// Value references are unique across all types in FMI 3.0 (FMI 2.0 only asks it per type),
/// and `time` has its own.
pub fn check_variables3(variables: &[Variable]) -> Result<(), String> {
    crate::description::check_variables(variables)?;
    let mut seen = std::collections::BTreeMap::new();
    for v in variables {
        if v.value_reference == TIME_VALUE_REFERENCE {
            return Err(format!(
                "{} uses the value reference {TIME_VALUE_REFERENCE} of FMI 3.0's time",
                v.name
            ));
        }
        if let Some(other) = seen.insert(v.value_reference, &v.name) {
            return Err(format!(
                "{} and {other} share the value reference {}",
                v.name, v.value_reference
            ));
        }
    }
    Ok(())
}

fn element(t: VarType) -> &'static str {
    match t {
        VarType::Real => "Float64",
        VarType::Integer => "Int32",
        VarType::Boolean => "Boolean",
        VarType::String => "String",
    }
}

fn variable(x: &mut String, v: &Variable) {
    let initial = match v.causality {
        Causality::Input => "",
        Causality::Output if v.calculated => r#" initial="calculated""#,
        _ => r#" initial="exact""#,
    };
    let mut attrs = String::new();
    if !v.calculated {
        let _ = write!(attrs, r#" start="{}""#, e(&v.start));
    }
    if let Some(u) = &v.unit {
        let _ = write!(attrs, r#" unit="{}""#, e(u));
    }
    let bound = |b: f64| match v.ty {
        VarType::Integer => format!("{}", b as i64),
        _ => format!("{b:?}"),
    };
    if let Some(lo) = v.min {
        let _ = write!(attrs, r#" min="{}""#, bound(lo));
    }
    if let Some(hi) = v.max {
        let _ = write!(attrs, r#" max="{}""#, bound(hi));
    }
    let _ = writeln!(
        x,
        r#"    <{tag} name="{}" valueReference="{}" causality="{}" variability="{}"{initial}{attrs} description="{}"/>"#,
        e(&v.name),
        v.value_reference,
        causality(v.causality),
        variability(v.variability),
        e(&v.description),
        tag = element(v.ty),
    );
}

/// The whole file. As in FMI 2.0, outputs have no direct feed-through (`dependencies=""`).
pub fn model_description3(d: &Description) -> String {
    let mut x = String::new();
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="3.0" modelName="{}" instantiationToken="{}" description="{}" generationTool="limbic {}" variableNamingConvention="structured">"#,
        e(d.model_name),
        e(d.guid),
        e(d.description),
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{}" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="{state}" canSerializeFMUState="{state}" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="{}" fixedInternalStepSize="{:?}" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>"#,
        e(d.model_identifier),
        d.variable_step,
        d.step_size,
        state = d.has_state
    );
    write_units_categories_experiment(&mut x, d, Some("s"));
    let _ = writeln!(x, "  <ModelVariables>");
    let _ = writeln!(
        x,
        r#"    <Float64 name="time" valueReference="{TIME_VALUE_REFERENCE}" causality="independent" variability="continuous" unit="s" description="Simulation time"/>"#
    );
    for v in d.variables {
        variable(&mut x, v);
    }
    let _ = writeln!(x, "  </ModelVariables>");
    let _ = writeln!(x, "  <ModelStructure>");
    for v in d
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
    {
        let _ = writeln!(
            x,
            r#"    <Output valueReference="{}" dependencies=""/>"#,
            v.value_reference
        );
    }
    for v in d
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output && v.calculated)
    {
        let _ = writeln!(
            x,
            r#"    <InitialUnknown valueReference="{}" dependencies=""/>"#,
            v.value_reference
        );
    }
    let _ = writeln!(x, "  </ModelStructure>");
    let _ = writeln!(x, "</fmiModelDescription>");
    x
}
