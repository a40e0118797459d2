//! The FMI 3.0 `modelDescription.xml`, from the same variable table as the FMI 2.0 one
//! (same names, value references, units, ranges and start values; Real → Float64,
//! Integer → Int32), plus the FMI 3.0-only variables of [`crate::variables::fmi3`]: the
//! independent `time`, the structural parameter `n_nodes` and the per-node arrays whose
//! `<Dimension>` refers to it. `n_elements` is a structural parameter here too (it sets
//! n_nodes). Units reach the variables through one `<Float64Type>` per unit
//! (`declaredType`), which carries the unit and its display unit. The instantiationToken
//! is a hash of the rest of the document, like the GUID.

use super::{
    empty, end, guid_of, log_categories_and_experiment, start, start_text, type_attributes,
    units_used, write_units, writer, DESCRIPTION, GENERATION_TOOL, GUID_PLACEHOLDER,
    MODEL_IDENTIFIER, W,
};
use crate::units::Unit;
use crate::variables::fmi3::{self as extras, NODE_ARRAYS};
use crate::variables::{Kind, Role, Variable, TABLE};
use std::sync::OnceLock;

fn causality(v: &Variable) -> &'static str {
    if extras::is_structural(v.name) {
        "structuralParameter"
    } else {
        v.causality()
    }
}

fn table_variable(w: &mut W, vr: usize, v: &Variable) {
    let vr = vr.to_string();
    let mut attrs = vec![
        ("name", v.name),
        ("valueReference", vr.as_str()),
        ("description", v.description),
        ("causality", causality(v)),
        ("variability", v.variability()),
    ];
    match v.role {
        Role::Parameter { .. } => attrs.push(("initial", "exact")),
        Role::Output { .. } => attrs.push(("initial", "calculated")),
        Role::Input { .. } => {}
    }
    let start = start_text(v);
    let typed = type_attributes(v, &start);
    let declared = v.unit.map(type_name);
    if let Some(t) = &declared {
        attrs.push(("declaredType", t));
    }
    // the unit and display unit come with the declared type
    attrs.extend(
        typed
            .iter()
            .filter(|(k, _)| !["unit", "displayUnit"].contains(k))
            .map(|(k, x)| (*k, x.as_str())),
    );
    let element = match v.kind {
        Kind::Real => "Float64",
        Kind::Integer => "Int32",
        Kind::Boolean => "Boolean",
    };
    empty(w, element, &attrs);
}

fn extra_variables(w: &mut W) {
    let time_vr = extras::time_vr().to_string();
    empty(
        w,
        "Float64",
        &[
            ("name", extras::TIME),
            ("valueReference", &time_vr),
            ("description", "Simulation time"),
            ("causality", "independent"),
            ("variability", "continuous"),
            ("declaredType", &type_name(Unit::Time)),
        ],
    );
    let (_, n_elements) = crate::variables::by_name("n_elements").expect("n_elements");
    let (lo, hi) = n_elements.si_range().expect("n_elements has a range");
    let n = n_elements.start().expect("a parameter has a start") as u64 + 1;
    let (n, lo, hi) = (
        n.to_string(),
        (lo as u64 + 1).to_string(),
        (hi as u64 + 1).to_string(),
    );
    let n_vr = extras::n_nodes_vr().to_string();
    empty(
        w,
        "UInt64",
        &[
            ("name", extras::N_NODES),
            ("valueReference", &n_vr),
            ("description", extras::N_NODES_DESCRIPTION),
            ("causality", "structuralParameter"),
            ("variability", "fixed"),
            ("initial", "exact"),
            ("min", &lo),
            ("max", &hi),
            ("start", &n),
        ],
    );
    for (i, a) in NODE_ARRAYS.iter().enumerate() {
        let vr = extras::array_vr(i).to_string();
        let declared = a.unit.map(type_name);
        let mut attrs = vec![
            ("name", a.name),
            ("valueReference", vr.as_str()),
            ("description", a.description),
            ("causality", "output"),
            ("variability", "continuous"),
            ("initial", "calculated"),
        ];
        if let Some(t) = &declared {
            attrs.push(("declaredType", t));
        }
        start(w, "Float64", &attrs);
        empty(w, "Dimension", &[("valueReference", &n_vr)]);
        end(w, "Float64");
    }
}

/// The declared type of the Float64 variables in `unit`.
fn type_name(unit: Unit) -> String {
    format!("{unit:?}")
}

/// One Float64Type per unit: its quantity, unit and display unit.
fn type_definitions(w: &mut W) {
    start(w, "TypeDefinitions", &[]);
    for u in units_used() {
        let name = type_name(u);
        let mut attrs = vec![
            ("name", name.as_str()),
            ("quantity", name.as_str()),
            ("unit", u.si_name()),
        ];
        if let Some(d) = u.display_unit() {
            attrs.push(("displayUnit", d));
        }
        empty(w, "Float64Type", &attrs);
    }
    end(w, "TypeDefinitions");
}

/// Value references of every output, the table's then the arrays.
fn outputs() -> Vec<String> {
    let table = TABLE
        .iter()
        .enumerate()
        .filter(|(_, v)| matches!(v.role, Role::Output { .. }))
        .map(|(i, _)| i as u32);
    let arrays = (0..NODE_ARRAYS.len()).map(extras::array_vr);
    table.chain(arrays).map(|vr| vr.to_string()).collect()
}

fn model_structure(w: &mut W) {
    let inputs: Vec<String> = TABLE
        .iter()
        .enumerate()
        .filter(|(_, v)| matches!(v.role, Role::Input { .. }))
        .map(|(i, _)| i.to_string())
        .collect();
    let kinds = vec!["dependent"; inputs.len()].join(" ");
    let inputs = inputs.join(" ");
    start(w, "ModelStructure", &[]);
    let outputs = outputs();
    for o in &outputs {
        empty(
            w,
            "Output",
            &[
                ("valueReference", o),
                ("dependencies", &inputs),
                ("dependenciesKind", &kinds),
            ],
        );
    }
    for o in &outputs {
        empty(w, "InitialUnknown", &[("valueReference", o)]);
    }
    end(w, "ModelStructure");
}

fn document(token: &str) -> String {
    let mut w = writer();
    start(
        &mut w,
        "fmiModelDescription",
        &[
            ("fmiVersion", "3.0"),
            ("modelName", MODEL_IDENTIFIER),
            ("instantiationToken", token),
            ("description", DESCRIPTION),
            ("generationTool", GENERATION_TOOL),
            ("variableNamingConvention", "flat"),
        ],
    );
    empty(
        &mut w,
        "CoSimulation",
        &[
            ("modelIdentifier", MODEL_IDENTIFIER),
            ("needsExecutionTool", "false"),
            ("canBeInstantiatedOnlyOncePerProcess", "false"),
            ("canGetAndSetFMUState", "true"),
            ("canSerializeFMUState", "true"),
            ("providesDirectionalDerivatives", "false"),
            ("providesAdjointDerivatives", "false"),
            ("providesPerElementDependencies", "false"),
            ("canHandleVariableCommunicationStepSize", "true"),
            ("maxOutputDerivativeOrder", "0"),
            ("providesIntermediateUpdate", "false"),
            ("mightReturnEarlyFromDoStep", "false"),
            ("canReturnEarlyAfterIntermediateUpdate", "false"),
            ("hasEventMode", "false"),
            ("providesEvaluateDiscreteStates", "false"),
        ],
    );
    start(&mut w, "UnitDefinitions", &[]);
    write_units(&mut w, &units_used(), "Unit", "BaseUnit", true);
    end(&mut w, "UnitDefinitions");
    type_definitions(&mut w);
    log_categories_and_experiment(&mut w);
    start(&mut w, "ModelVariables", &[]);
    for (vr, v) in TABLE.iter().enumerate() {
        table_variable(&mut w, vr, v);
    }
    extra_variables(&mut w);
    end(&mut w, "ModelVariables");
    model_structure(&mut w);
    end(&mut w, "fmiModelDescription");
    let mut text = String::from_utf8(w.into_inner()).expect("UTF-8");
    text.push('\n');
    text
}

fn generated() -> &'static (String, String) {
    static DOC: OnceLock<(String, String)> = OnceLock::new();
    DOC.get_or_init(|| {
        let token = guid_of(&document(GUID_PLACEHOLDER));
        (document(&token), token)
    })
}

/// The instantiationToken of this build's FMI 3.0 interface.
pub fn instantiation_token() -> &'static str {
    &generated().1
}

/// The complete FMI 3.0 `modelDescription.xml`.
pub fn xml() -> &'static str {
    &generated().0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn token_is_content_sensitive_and_differs_from_the_guid() {
        assert_eq!(instantiation_token(), guid_of(&document(GUID_PLACEHOLDER)));
        assert_ne!(instantiation_token(), super::super::guid());
        assert!(xml().contains(instantiation_token()));
    }
}
