//! The rules of the FMI 3.0 standard that apply to this Co-Simulation FMU, checked on the
//! packed FMI 3.0 FMU: its `modelDescription.xml` parsed here with quick-xml,
//! independently of the generator (fmiModelDescription, CoSimulation, units, type
//! definitions, the causality/variability/initial table, start values, arrays and their
//! dimensions, ModelStructure), a check that the checks catch known violations, and a
//! checker-style run (instantiate with the XML's token, initialise, the default
//! experiment's steps reading every variable, terminate) through the `fmi` importer.

mod support;

use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{CoSimulation, Common, Fmi3Model, GetSet};
use self_regulated_vessel::fmi::status::Api;
use std::collections::{HashMap, HashSet};
use support::xml_tree::{
    assert_caught, boolean, check_default_experiment, check_log_categories, check_units,
    combination_allowed, initial_allowed, is_c_identifier, is_date_time, packed, parse, Element,
    Mutation,
};

const TYPES: [&str; 13] = [
    "Float32", "Float64", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64", "UInt64",
    "Boolean", "String", "Binary",
];
const UNSIGNED: [&str; 4] = ["UInt8", "UInt16", "UInt32", "UInt64"];

/// FMI 3.0's causality in the FMI 2.0 tables: a structural parameter is a parameter there.
fn as_fmi2(causality: &str) -> &str {
    if causality == "structuralParameter" {
        "parameter"
    } else {
        causality
    }
}

fn model_variables(md: &Element) -> &[Element] {
    &md.child("ModelVariables").expect("ModelVariables").children
}

/// Every modelDescription check; panics naming the first violation.
fn check(md: &Element, files: &HashSet<String>) {
    assert_eq!(md.name, "fmiModelDescription");
    let version = md.attr("fmiVersion").expect("fmiVersion");
    assert!(version.starts_with("3."), "fmiVersion {version}");
    assert!(md.attr("modelName").is_some_and(|n| !n.is_empty()));
    let token = md.attr("instantiationToken").expect("instantiationToken");
    let model = self_regulated_vessel::models::by_token(Api::Fmi3, token)
        .expect("the XML's instantiationToken is one of the binary's (stale FMU?)");
    assert_eq!(
        md.attr("modelName"),
        Some(model.interface().identity.name.as_str())
    );
    assert!(matches!(
        md.attr("variableNamingConvention").unwrap_or("flat"),
        "flat" | "structured"
    ));
    if let Some(d) = md.attr("generationDateAndTime") {
        assert!(is_date_time(d), "generationDateAndTime {d:?}");
    }
    for other in ["ModelExchange", "ScheduledExecution"] {
        assert!(md.child(other).is_none(), "Co-Simulation only: {other}");
    }

    // CoSimulation
    let cs = md.child("CoSimulation").expect("CoSimulation element");
    let id = cs.attr("modelIdentifier").expect("modelIdentifier");
    assert!(is_c_identifier(id), "modelIdentifier {id:?}");
    assert!(
        files.contains(&format!("binaries/x86_64-linux/{id}.so")),
        "binaries/x86_64-linux/{id}.so in the archive"
    );
    for f in files.iter().filter(|f| f.starts_with("binaries/")) {
        let platform = f.split('/').nth(1).unwrap_or("");
        assert!(
            [
                "x86_64-linux",
                "x86_64-windows",
                "x86_64-darwin",
                "aarch64-darwin"
            ]
            .contains(&platform),
            "{f}: not an FMI 3.0 platform folder"
        );
    }
    let numeric = [
        "modelIdentifier",
        "maxOutputDerivativeOrder",
        "fixedInternalStepSize",
        "recommendedIntermediateInputSmoothness",
    ];
    for (k, v) in &cs.attrs {
        if !numeric.contains(&k.as_str()) {
            assert!(boolean(v).is_some(), "CoSimulation {k}={v:?} is a boolean");
        }
    }
    let flag = |k: &str| cs.attr(k).and_then(boolean).unwrap_or(false);
    assert!(flag("canGetAndSetFMUState") || !flag("canSerializeFMUState"));
    assert!(!flag("canReturnEarlyAfterIntermediateUpdate") || flag("providesIntermediateUpdate"));
    assert!(!flag("needsExecutionTool"));

    // units, type definitions, log categories, default experiment
    let units = check_units(md);
    let mut declared: HashMap<String, String> = HashMap::new();
    if let Some(defs) = md.child("TypeDefinitions") {
        for t in &defs.children {
            let name = t.attr("name").expect("type name").to_string();
            let base = t
                .name
                .strip_suffix("Type")
                .expect("a <...Type> element")
                .to_string();
            if let Some(u) = t.attr("unit") {
                assert!(units.contains_key(u), "{name}: unit {u} is not defined");
                if let Some(d) = t.attr("displayUnit") {
                    assert!(
                        units[u].contains(d),
                        "{name}: {d} is not a display unit of {u}"
                    );
                }
            }
            assert!(
                declared.insert(name.clone(), base).is_none(),
                "type {name} twice"
            );
        }
    }
    check_log_categories(md);
    check_default_experiment(md);

    // ModelVariables
    let vars = model_variables(md);
    let by_vr: HashMap<u32, &Element> = vars
        .iter()
        .map(|v| {
            (
                v.attr("valueReference")
                    .expect("valueReference")
                    .parse()
                    .expect("vr"),
                v,
            )
        })
        .collect();
    assert_eq!(
        by_vr.len(),
        vars.len(),
        "every value reference unique (no aliases)"
    );
    let mut names = HashSet::new();
    let mut independent = 0;
    for v in vars {
        let n = v.attr("name").expect("name");
        assert!(!n.is_empty() && names.insert(n), "name {n:?} unique");
        assert!(TYPES.contains(&v.name.as_str()), "{n}: element {}", v.name);
        let causality = v.attr("causality").unwrap_or("local");
        let float = v.name.starts_with("Float");
        let variability =
            v.attr("variability")
                .unwrap_or(if float { "continuous" } else { "discrete" });
        assert!(
            combination_allowed(as_fmi2(causality), variability),
            "{n}: {causality} x {variability}"
        );
        assert!(
            float || variability != "continuous",
            "{n}: only floats are continuous"
        );
        let allowed = initial_allowed(as_fmi2(causality), variability);
        let initial = v.attr("initial").or(allowed.first().copied());
        if let Some(i) = v.attr("initial") {
            assert!(
                allowed.contains(&i),
                "{n}: initial={i} with {causality} x {variability}"
            );
        }
        let start = v.attr("start");
        let needs_start = matches!(initial, Some("exact" | "approx"))
            || matches!(causality, "input" | "parameter" | "structuralParameter");
        if causality == "independent" {
            independent += 1;
            assert!(
                float && start.is_none() && v.attr("initial").is_none(),
                "{n}: independent"
            );
        } else if needs_start {
            assert!(start.is_some(), "{n}: start required");
        } else {
            assert!(start.is_none(), "{n}: no start with initial={initial:?}");
        }
        if let Some(t) = v.attr("declaredType") {
            assert_eq!(
                declared.get(t).map(String::as_str),
                Some(v.name.as_str()),
                "{n}: declaredType {t}"
            );
        }
        if let Some(u) = v.attr("unit") {
            assert!(units.contains_key(u), "{n}: unit {u}");
        }
        // arrays: every dimension a positive start or an unsigned structural parameter
        let dims: Vec<&Element> = v.all("Dimension").collect();
        for d in &dims {
            match (d.attr("start"), d.attr("valueReference")) {
                (Some(s), None) => assert!(
                    s.parse::<u64>().is_ok_and(|s| s > 0),
                    "{n}: Dimension start"
                ),
                (None, Some(r)) => {
                    let size = r
                        .parse::<u32>()
                        .ok()
                        .and_then(|r| by_vr.get(&r))
                        .unwrap_or_else(|| panic!("{n}: Dimension valueReference {r}"));
                    let sn = size.attr("name").unwrap_or("?");
                    assert!(
                        UNSIGNED.contains(&size.name.as_str()),
                        "{n}: dimension {sn} is {}",
                        size.name
                    );
                    let structural = size.attr("causality") == Some("structuralParameter")
                        || size.attr("variability") == Some("constant");
                    assert!(
                        structural,
                        "{n}: dimension {sn} is not a structural parameter or constant"
                    );
                }
                _ => panic!("{n}: a Dimension has a start or a valueReference"),
            }
        }
        // scalar bounds
        let num = |k: &str| {
            v.attr(k)
                .map(|x| x.parse::<f64>().unwrap_or_else(|_| panic!("{n}: {k}={x}")))
        };
        if let (Some(s), true) = (
            start.filter(|_| v.name != "Boolean" && dims.is_empty()),
            true,
        ) {
            let s: f64 = s.parse().unwrap_or_else(|_| panic!("{n}: start={s}"));
            assert!(
                num("min").is_none_or(|m| s >= m) && num("max").is_none_or(|m| s <= m),
                "{n}: start in [min, max]"
            );
        }
    }
    assert_eq!(independent, 1, "exactly one independent variable");

    // ModelStructure: every output listed in order; initial unknowns; dependencies
    let ms = md.child("ModelStructure").expect("ModelStructure");
    let outputs: Vec<&str> = vars
        .iter()
        .filter(|v| v.attr("causality") == Some("output"))
        .map(|v| v.attr("valueReference").unwrap())
        .collect();
    let listed: Vec<&str> = ms
        .all("Output")
        .map(|o| o.attr("valueReference").expect("vr"))
        .collect();
    assert_eq!(
        listed, outputs,
        "ModelStructure lists every output, in order"
    );
    let unknowns: HashSet<&str> = ms
        .all("InitialUnknown")
        .map(|o| o.attr("valueReference").expect("vr"))
        .collect();
    for v in vars {
        let calculated = v.attr("causality") == Some("output")
            && matches!(v.attr("initial"), Some("calculated" | "approx"));
        if calculated || v.attr("causality") == Some("calculatedParameter") {
            let vr = v.attr("valueReference").unwrap();
            assert!(
                unknowns.contains(vr),
                "{}: an InitialUnknown",
                v.attr("name").unwrap()
            );
        }
    }
    for u in &ms.children {
        let deps: Vec<&str> = u
            .attr("dependencies")
            .map_or(vec![], |d| d.split_whitespace().collect());
        for d in &deps {
            let known = d
                .parse::<u32>()
                .ok()
                .and_then(|r| by_vr.get(&r))
                .unwrap_or_else(|| panic!("dependency {d}"));
            let c = known.attr("causality").unwrap_or("local");
            assert!(
                matches!(
                    c,
                    "input" | "independent" | "parameter" | "structuralParameter" | "local"
                ),
                "dependency {d} is a {c}"
            );
        }
        if let Some(kinds) = u.attr("dependenciesKind") {
            let kinds: Vec<&str> = kinds.split_whitespace().collect();
            assert_eq!(
                kinds.len(),
                deps.len(),
                "one dependenciesKind per dependency"
            );
            for k in kinds {
                assert!(
                    ["dependent", "constant", "fixed", "tunable", "discrete"].contains(&k),
                    "dependenciesKind {k}"
                );
            }
        }
    }
}

#[test]
fn model_description_passes_the_fmi3_checks() {
    for fmu in [support::fmu3_path(), support::windkessel3_path()] {
        let (xml, files) = packed(&fmu);
        check(&parse(&xml), &files);
    }
}

fn variable<'a>(md: &'a mut Element, name: &str) -> &'a mut Element {
    md.children
        .iter_mut()
        .find(|c| c.name == "ModelVariables")
        .unwrap()
        .children
        .iter_mut()
        .find(|v| v.attrs.get("name").map(String::as_str) == Some(name))
        .unwrap_or_else(|| panic!("no {name}"))
}

fn structure(md: &mut Element) -> &mut Vec<Element> {
    &mut md
        .children
        .iter_mut()
        .find(|c| c.name == "ModelStructure")
        .unwrap()
        .children
}

#[test]
fn the_fmi3_checks_catch_known_violations() {
    let (xml, files) = packed(&support::fmu3_path());
    let mutations: Vec<(&str, Mutation)> = vec![
        ("duplicate value reference", |md, _| {
            let vr = variable(md, "p_in").attrs["valueReference"].clone();
            variable(md, "p_out")
                .attrs
                .insert("valueReference".into(), vr);
        }),
        ("continuous Int32", |md, _| {
            variable(md, "n_elements")
                .attrs
                .insert("variability".into(), "continuous".into());
        }),
        ("parameter without start", |md, _| {
            variable(md, "length").attrs.remove("start");
        }),
        ("calculated output with start", |md, _| {
            variable(md, "q_in")
                .attrs
                .insert("start".into(), "1".into());
        }),
        ("dimension from a parameter", |md, _| {
            variable(md, "n_nodes")
                .attrs
                .insert("causality".into(), "parameter".into());
        }),
        ("dimension from a Float64", |md, _| {
            let vr = variable(md, "length").attrs["valueReference"].clone();
            variable(md, "p_nodes").children[0]
                .attrs
                .insert("valueReference".into(), vr);
        }),
        ("no independent variable", |md, _| {
            variable(md, "time")
                .attrs
                .insert("causality".into(), "local".into());
        }),
        ("undeclared type", |md, _| {
            variable(md, "q_in")
                .attrs
                .insert("declaredType".into(), "Furlong".into());
        }),
        ("type of another base type", |md, _| {
            variable(md, "n_elements")
                .attrs
                .insert("declaredType".into(), "Pressure".into());
        }),
        ("output missing from ModelStructure", |md, _| {
            let i = structure(md)
                .iter()
                .position(|e| e.name == "Output")
                .unwrap();
            structure(md).remove(i);
        }),
        ("initial unknown missing", |md, _| {
            let i = structure(md)
                .iter()
                .rposition(|e| e.name == "InitialUnknown")
                .unwrap();
            structure(md).remove(i);
        }),
        ("dependency on an output", |md, _| {
            let vr = variable(md, "q_out").attrs["valueReference"].clone();
            let o = structure(md)
                .iter_mut()
                .find(|e| e.name == "Output")
                .unwrap();
            o.attrs.insert("dependencies".into(), vr);
            o.attrs
                .insert("dependenciesKind".into(), "dependent".into());
        }),
        ("other token", |md, _| {
            md.attrs.insert("instantiationToken".into(), "{0}".into());
        }),
        ("FMI 2.0 platform folder", |_, files| {
            files.insert("binaries/linux64/SelfRegulatedVessel.so".into());
        }),
        ("binary missing", |_, files| {
            files.retain(|f| !f.starts_with("binaries/x86_64-linux/"));
        }),
    ];
    assert_caught(&xml, &files, check, mutations);
}

#[test]
fn the_checkers_run_reads_every_variable_at_every_step() {
    // the vessel, and the second model behind the same layer
    checkers_run(&support::fmu3_path());
    checkers_run(&support::windkessel3_path());
}

fn checkers_run(fmu: &std::path::Path) {
    let (xml, _) = packed(fmu);
    let md = parse(&xml);
    let import: Fmi3Import = fmi::import::from_path(fmu).expect("loads");
    let mut inst = import
        .instantiate_cs("checker", false, false, false, false, &[])
        .expect("instance");
    let de = md.child("DefaultExperiment").expect("DefaultExperiment");
    let stop: f64 = de.attr("stopTime").unwrap().parse().unwrap();
    let h: f64 = de.attr("stepSize").unwrap().parse().unwrap();
    inst.enter_initialization_mode(None, 0.0, Some(stop))
        .unwrap();
    inst.exit_initialization_mode().unwrap();
    let of = |kind: &str| -> Vec<u32> {
        model_variables(&md)
            .iter()
            .filter(|v| v.name == kind)
            .map(|v| v.attr("valueReference").unwrap().parse().unwrap())
            .collect()
    };
    let (floats, ints, bools, sizes) = (of("Float64"), of("Int32"), of("Boolean"), of("UInt64"));
    let mut n = vec![0u64; sizes.len()];
    inst.get_uint64(&sizes, &mut n).unwrap();
    let arrays = model_variables(&md)
        .iter()
        .filter(|v| v.child("Dimension").is_some())
        .count();
    // one dimension (the vessel's n_nodes) or none (the Windkessel)
    let n_values = floats.len() - arrays + arrays * n.first().copied().unwrap_or(0) as usize;
    // the first 0.1 s of the default experiment at its step size (all 12.5 s are run by
    // python/test_fmi3.py through fmpy)
    let steps = (0.1 / h).round() as usize;
    let mut t = 0.0;
    for _ in 0..steps {
        let mut x = vec![f64::NAN; n_values];
        inst.get_float64(&floats, &mut x).unwrap();
        assert!(x.iter().all(|v| v.is_finite()));
        let mut i = vec![0; ints.len()];
        inst.get_int32(&ints, &mut i).unwrap();
        let mut b = vec![false; bools.len()];
        inst.get_boolean(&bools, &mut b).unwrap();
        let (mut e, mut term, mut early, mut last) = (false, false, false, 0.0);
        inst.do_step(t, h, true, &mut e, &mut term, &mut early, &mut last)
            .unwrap();
        t = last;
    }
    assert!((t - 0.1).abs() < 1e-9, "{t}");
    inst.terminate().unwrap();
}
