//! The FMI 2.0 `modelDescription.xml` from the variable table: `ScalarVariable` elements, indices
//! in the model structure, the GUID ([`crate::description::guid`]).

use crate::description::{
    causality, variability, write_units_categories_experiment, xml_escape, Description,
};
use crate::model::{Causality, VarType};
use std::fmt::Write;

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
