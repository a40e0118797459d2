//! The FMU Compliance Checker's checks that apply to an FMI 2.0 Co-Simulation FMU,
//! reproduced on the packed FMU: its `modelDescription.xml` parsed here with quick-xml,
//! independently of the generator (the FMI 2.0 rules of sections 2.2.1-2.2.8), and the
//! checker's simulation run (instantiate with the XML's GUID, setup, initialise, steps of
//! the default experiment reading every variable, terminate, free) through the `fmi`
//! importer on the packed binary.

mod support;

use fmi::fmi2::instance::{CoSimulation, Common};
use self_regulated_vessel::fmi::status::Api;
use std::collections::{BTreeMap, HashSet};
use std::path::Path;
use support::xml_tree::{
    assert_caught, boolean, check_default_experiment, check_log_categories, check_units,
    combination_allowed, initial_allowed, is_c_identifier, is_date_time, packed, parse, Element,
    Mutation,
};

// ---------------------------------------------------------------------------------
// the FMI 2.0 rules

/// One ScalarVariable as the checks need it.
#[derive(Debug)]
struct Var {
    index: usize,
    name: String,
    vr: u32,
    causality: String,
    variability: String,
    initial: Option<String>,
    kind: String,
    typed: BTreeMap<String, String>,
}

fn variables(md: &Element) -> Vec<Var> {
    let list = md.child("ModelVariables").expect("ModelVariables");
    let mut out = Vec::new();
    for (i, sv) in list.children.iter().enumerate() {
        assert_eq!(
            sv.name, "ScalarVariable",
            "only ScalarVariables in ModelVariables"
        );
        let name = sv.attr("name").expect("name").to_string();
        let vr = sv
            .attr("valueReference")
            .unwrap_or_else(|| panic!("{name}: valueReference"))
            .parse()
            .unwrap_or_else(|_| panic!("{name}: valueReference is an unsigned int"));
        assert_eq!(sv.children.len(), 1, "{name}: exactly one type element");
        let t = &sv.children[0];
        out.push(Var {
            index: i + 1,
            name,
            vr,
            causality: sv.attr("causality").unwrap_or("local").into(),
            variability: sv.attr("variability").unwrap_or("continuous").into(),
            initial: sv.attr("initial").map(String::from),
            kind: t.name.clone(),
            typed: t.attrs.clone(),
        });
    }
    out
}

fn indices(list: &str, what: &str) -> Vec<usize> {
    list.split_whitespace()
        .map(|s| {
            s.parse()
                .unwrap_or_else(|_| panic!("{what}: bad index {s:?}"))
        })
        .collect()
}

/// Every modelDescription check; panics naming the first violation.
fn check(md: &Element, files: &HashSet<String>) {
    // fmiModelDescription
    assert_eq!(md.name, "fmiModelDescription");
    assert_eq!(md.attr("fmiVersion"), Some("2.0"));
    assert!(md.attr("modelName").is_some_and(|n| !n.is_empty()));
    let guid = md.attr("guid").expect("guid");
    let model = self_regulated_vessel::models::by_token(Api::Fmi2, guid).expect(
        "the XML GUID is one of the binary's (stale FMU? run `cargo run --release -p fmu-build`)",
    );
    assert_eq!(
        md.attr("modelName"),
        Some(model.interface().identity.name.as_str())
    );
    assert!(matches!(
        md.attr("variableNamingConvention").unwrap_or("flat"),
        "flat" | "structured"
    ));
    if let Some(n) = md.attr("numberOfEventIndicators") {
        n.parse::<u32>()
            .expect("numberOfEventIndicators is an unsigned int");
    }
    if let Some(d) = md.attr("generationDateAndTime") {
        assert!(
            is_date_time(d),
            "generationDateAndTime {d:?} is not an xs:dateTime"
        );
    }
    assert!(md.child("ModelExchange").is_none(), "Co-Simulation only");

    // CoSimulation
    let cs = md.child("CoSimulation").expect("CoSimulation element");
    let id = cs.attr("modelIdentifier").expect("modelIdentifier");
    assert!(
        is_c_identifier(id),
        "modelIdentifier {id:?} is a C identifier"
    );
    assert!(
        files.contains(&format!("binaries/linux64/{id}.so")),
        "binaries/linux64/{id}.so in the archive: {files:?}"
    );
    for (k, v) in &cs.attrs {
        if k != "modelIdentifier" && k != "maxOutputDerivativeOrder" {
            assert!(boolean(v).is_some(), "CoSimulation {k}={v:?} is a boolean");
        }
    }
    if let Some(n) = cs.attr("maxOutputDerivativeOrder") {
        n.parse::<u32>().expect("maxOutputDerivativeOrder");
    }
    let flag = |k: &str| cs.attr(k).and_then(boolean).unwrap_or(false);
    assert!(!flag("needsExecutionTool"));
    assert!(flag("canGetAndSetFMUstate") || !flag("canSerializeFMUstate"));

    let units = check_units(md);
    let type_names: HashSet<String> = md
        .child("TypeDefinitions")
        .map(|t| {
            t.all("SimpleType")
                .map(|s| s.attr("name").expect("SimpleType name").to_string())
                .collect()
        })
        .unwrap_or_default();

    check_log_categories(md);
    check_default_experiment(md);

    // ModelVariables
    let vars = variables(md);
    assert!(!vars.is_empty());
    let mut names = HashSet::new();
    let mut vrs = HashSet::new();
    for v in &vars {
        let n = &v.name;
        assert!(
            !n.is_empty() && names.insert(n.clone()),
            "name {n:?} unique"
        );
        // no aliases in this FMU: every value reference is unique (stricter than the
        // standard's unique-per-type-unless-alias)
        assert!(vrs.insert(v.vr), "{n}: value reference {} unique", v.vr);
        assert!(
            combination_allowed(&v.causality, &v.variability),
            "{n}: causality {} with variability {} is not allowed",
            v.causality,
            v.variability
        );
        assert!(
            matches!(
                v.kind.as_str(),
                "Real" | "Integer" | "Boolean" | "String" | "Enumeration"
            ),
            "{n}: type {}",
            v.kind
        );
        if v.variability == "continuous" {
            assert_eq!(v.kind, "Real", "{n}: only Reals are continuous");
        }
        let allowed = initial_allowed(&v.causality, &v.variability);
        let initial = match &v.initial {
            Some(i) => {
                assert!(
                    allowed.contains(&i.as_str()),
                    "{n}: initial={i} not in {allowed:?}"
                );
                Some(i.as_str())
            }
            None => allowed.first().copied(),
        };
        let start = v.typed.get("start");
        let needs_start = matches!(initial, Some("exact" | "approx")) || v.causality == "input";
        if needs_start {
            assert!(start.is_some(), "{n}: start value required");
        }
        if initial == Some("calculated") || v.causality == "independent" {
            assert!(
                start.is_none(),
                "{n}: no start value with initial=calculated"
            );
        }
        // the type element's attributes
        let parse_num = |k: &str| -> Option<f64> {
            v.typed.get(k).map(|s| match v.kind.as_str() {
                "Integer" | "Enumeration" => {
                    s.parse::<i32>()
                        .unwrap_or_else(|_| panic!("{n}: {k}={s:?}")) as f64
                }
                _ => s
                    .parse::<f64>()
                    .unwrap_or_else(|_| panic!("{n}: {k}={s:?}")),
            })
        };
        match v.kind.as_str() {
            "Real" | "Integer" => {
                let (lo, hi, st) = (parse_num("min"), parse_num("max"), parse_num("start"));
                if let (Some(lo), Some(hi)) = (lo, hi) {
                    assert!(lo <= hi, "{n}: min {lo} <= max {hi}");
                }
                if let Some(s) = st {
                    assert!(s.is_finite(), "{n}: start {s}");
                    assert!(lo.is_none_or(|lo| s >= lo), "{n}: start {s} below min");
                    assert!(hi.is_none_or(|hi| s <= hi), "{n}: start {s} above max");
                }
                if v.kind == "Real" {
                    if let Some(x) = parse_num("nominal") {
                        assert!(x > 0.0, "{n}: nominal {x} > 0");
                    }
                }
            }
            "Boolean" => {
                if let Some(s) = start {
                    assert!(boolean(s).is_some(), "{n}: Boolean start {s:?}");
                }
            }
            _ => {}
        }
        if let Some(t) = v.typed.get("declaredType") {
            assert!(type_names.contains(t), "{n}: declaredType {t} undeclared");
        }
        // units and display units declared
        if let Some(u) = v.typed.get("unit") {
            assert_eq!(v.kind, "Real", "{n}: unit on a Real only");
            let shown = units
                .get(u)
                .unwrap_or_else(|| panic!("{n}: unit {u} not in UnitDefinitions"));
            if let Some(d) = v.typed.get("displayUnit") {
                assert!(
                    shown.contains(d),
                    "{n}: displayUnit {d} not declared under {u}"
                );
            }
        } else {
            assert!(
                !v.typed.contains_key("displayUnit"),
                "{n}: displayUnit without unit"
            );
        }
        for k in v.typed.keys() {
            let known: &[&str] = match v.kind.as_str() {
                "Real" => &[
                    "declaredType",
                    "quantity",
                    "unit",
                    "displayUnit",
                    "relativeQuantity",
                    "min",
                    "max",
                    "nominal",
                    "unbounded",
                    "start",
                    "derivative",
                    "reinit",
                ],
                "Integer" => &["declaredType", "quantity", "min", "max", "start"],
                "Boolean" | "String" => &["declaredType", "start"],
                _ => &["declaredType", "quantity", "min", "max", "start"],
            };
            assert!(
                known.contains(&k.as_str()),
                "{n}: unknown attribute {k} on {}",
                v.kind
            );
        }
    }

    // ModelStructure
    let ms = md.child("ModelStructure").expect("ModelStructure");
    let by_index = |i: usize| -> &Var {
        assert!(
            i >= 1 && i <= vars.len(),
            "index {i} out of 1..={}",
            vars.len()
        );
        &vars[i - 1]
    };
    for el in &ms.children {
        assert!(
            matches!(
                el.name.as_str(),
                "Outputs" | "Derivatives" | "InitialUnknowns"
            ),
            "ModelStructure/{}",
            el.name
        );
        assert!(
            !el.children.is_empty(),
            "no empty ModelStructure/{}",
            el.name
        );
        for u in &el.children {
            assert_eq!(u.name, "Unknown");
        }
    }
    let expected_outputs: Vec<usize> = vars
        .iter()
        .filter(|v| v.causality == "output")
        .map(|v| v.index)
        .collect();
    let listed: Vec<&Element> = ms
        .child("Outputs")
        .map(|o| o.children.iter().collect())
        .unwrap_or_default();
    let listed_indices: Vec<usize> = listed
        .iter()
        .map(|u| u.attr("index").expect("index").parse().expect("index"))
        .collect();
    assert_eq!(
        listed_indices, expected_outputs,
        "Outputs lists every output exactly once, in order"
    );
    for u in &listed {
        let o = by_index(u.attr("index").unwrap().parse().unwrap());
        let deps = u.attr("dependencies").map(|d| indices(d, &o.name));
        if let Some(deps) = &deps {
            let mut seen = HashSet::new();
            for d in deps {
                let dv = by_index(*d);
                assert!(seen.insert(*d), "{}: dependency {d} twice", o.name);
                assert_eq!(
                    dv.causality, "input",
                    "{} depends on {} which is not an input",
                    o.name, dv.name
                );
            }
        }
        if let Some(kinds) = u.attr("dependenciesKind") {
            let deps = deps.as_ref().expect("dependenciesKind needs dependencies");
            let kinds: Vec<&str> = kinds.split_whitespace().collect();
            assert_eq!(
                kinds.len(),
                deps.len(),
                "{}: one kind per dependency",
                o.name
            );
            for k in kinds {
                assert!(
                    matches!(
                        k,
                        "dependent" | "constant" | "fixed" | "tunable" | "discrete"
                    ),
                    "{}: dependenciesKind {k}",
                    o.name
                );
            }
        }
    }
    // InitialUnknowns: the outputs with initial calculated or approx (and calculated
    // parameters; no continuous states in a CS FMU without derivatives)
    let expected_initial: Vec<usize> = vars
        .iter()
        .filter(|v| {
            let init = v
                .initial
                .as_deref()
                .or(initial_allowed(&v.causality, &v.variability)
                    .first()
                    .copied());
            (v.causality == "output" && matches!(init, Some("calculated" | "approx")))
                || v.causality == "calculatedParameter"
        })
        .map(|v| v.index)
        .collect();
    let initial_listed: Vec<usize> = ms
        .child("InitialUnknowns")
        .map(|iu| {
            iu.children
                .iter()
                .map(|u| u.attr("index").expect("index").parse().expect("index"))
                .collect()
        })
        .unwrap_or_default();
    assert_eq!(initial_listed, expected_initial, "InitialUnknowns");
    if let Some(iu) = ms.child("InitialUnknowns") {
        for u in &iu.children {
            if let Some(d) = u.attr("dependencies") {
                for i in indices(d, "InitialUnknowns") {
                    let dv = by_index(i);
                    assert!(
                        dv.causality == "input"
                            || (dv.causality == "parameter"
                                && dv.initial.as_deref() != Some("calculated")),
                        "InitialUnknown depends on {}",
                        dv.name
                    );
                }
            }
        }
    }
}

#[test]
fn model_description_passes_the_compliance_checks() {
    for fmu in [support::fmu_path(), support::windkessel_path()] {
        let (xml, files) = packed(&fmu);
        check(&parse(&xml), &files);
    }
}

fn scalar_variables(md: &mut Element) -> &mut Vec<Element> {
    let i = md
        .children
        .iter()
        .position(|c| c.name == "ModelVariables")
        .unwrap();
    &mut md.children[i].children
}

/// The first ScalarVariable of `causality` (its index in ModelVariables).
fn first_of(md: &mut Element, causality: &str) -> usize {
    scalar_variables(md)
        .iter()
        .position(|v| v.attr("causality") == Some(causality))
        .unwrap_or_else(|| panic!("no {causality}"))
}

fn structure<'a>(md: &'a mut Element, name: &str) -> &'a mut Vec<Element> {
    let ms = md
        .children
        .iter_mut()
        .find(|c| c.name == "ModelStructure")
        .unwrap();
    &mut ms
        .children
        .iter_mut()
        .find(|c| c.name == name)
        .unwrap()
        .children
}

#[test]
fn the_checks_catch_known_violations() {
    let (xml, files) = packed(&support::fmu_path());
    let mutations: Vec<(&str, Mutation)> = vec![
        ("duplicate name", |md, _| {
            let vars = scalar_variables(md);
            let n = vars[0].attrs["name"].clone();
            vars[1].attrs.insert("name".into(), n);
        }),
        ("duplicate value reference", |md, _| {
            let vars = scalar_variables(md);
            let n = vars[0].attrs["valueReference"].clone();
            vars[2].attrs.insert("valueReference".into(), n);
        }),
        ("continuous parameter", |md, _| {
            let i = first_of(md, "parameter");
            let v = &mut scalar_variables(md)[i];
            v.attrs.insert("variability".into(), "continuous".into());
        }),
        ("input with initial", |md, _| {
            let i = first_of(md, "input");
            let v = &mut scalar_variables(md)[i];
            v.attrs.insert("initial".into(), "exact".into());
        }),
        ("input without start", |md, _| {
            let i = first_of(md, "input");
            scalar_variables(md)[i].children[0].attrs.remove("start");
        }),
        ("parameter without start", |md, _| {
            let i = first_of(md, "parameter");
            scalar_variables(md)[i].children[0].attrs.remove("start");
        }),
        ("calculated output with start", |md, _| {
            let i = first_of(md, "output");
            let t = &mut scalar_variables(md)[i].children[0];
            t.attrs.insert("start".into(), "1".into());
        }),
        ("undeclared unit", |md, _| {
            let i = first_of(md, "output");
            let t = &mut scalar_variables(md)[i].children[0];
            t.attrs.insert("unit".into(), "furlong".into());
        }),
        ("undeclared display unit", |md, _| {
            let i = first_of(md, "input");
            let t = &mut scalar_variables(md)[i].children[0];
            t.attrs.insert("displayUnit".into(), "furlong".into());
        }),
        ("start below min", |md, _| {
            let i = first_of(md, "input");
            let t = &mut scalar_variables(md)[i].children[0];
            t.attrs.insert("min".into(), "1e300".into());
        }),
        ("output missing from Outputs", |md, _| {
            structure(md, "Outputs").pop();
        }),
        ("Outputs out of order", |md, _| {
            structure(md, "Outputs").swap(0, 1);
        }),
        ("output listed twice", |md, _| {
            let o = structure(md, "Outputs");
            let first = Element {
                name: o[0].name.clone(),
                attrs: o[0].attrs.clone(),
                children: vec![],
            };
            o.insert(1, first);
        }),
        ("dependency on an output", |md, _| {
            let i = first_of(md, "output") + 1;
            let u = &mut structure(md, "Outputs")[0];
            u.attrs.insert("dependencies".into(), i.to_string());
            u.attrs
                .insert("dependenciesKind".into(), "dependent".into());
        }),
        ("dependency index out of range", |md, _| {
            let u = &mut structure(md, "Outputs")[0];
            u.attrs.insert("dependencies".into(), "100000".into());
            u.attrs.remove("dependenciesKind");
        }),
        ("InitialUnknowns incomplete", |md, _| {
            structure(md, "InitialUnknowns").pop();
        }),
        ("empty InitialUnknowns", |md, _| {
            structure(md, "InitialUnknowns").clear();
        }),
        ("other GUID", |md, _| {
            md.attrs.insert("guid".into(), "{0}".into());
        }),
        ("binary missing", |_, files| {
            files.retain(|f| !f.starts_with("binaries/"));
        }),
        ("bad generationDateAndTime", |md, _| {
            let d = "13 December 2026".to_string();
            md.attrs.insert("generationDateAndTime".into(), d);
        }),
    ];
    assert_caught(&xml, &files, check, mutations);
}

#[test]
fn the_checkers_simulation_runs_from_instantiate_to_terminate() {
    // the vessel, and the second model behind the same layer
    checkers_run(&support::fmu_path());
    checkers_run(&support::windkessel_path());
}

fn checkers_run(fmu: &Path) {
    let (xml, _) = packed(fmu);
    let md = parse(&xml);
    let vars = variables(&md);
    let of = |kind: &str| -> Vec<u32> {
        vars.iter()
            .filter(|v| v.kind == kind)
            .map(|v| v.vr)
            .collect()
    };
    let (reals, integers, booleans) = (of("Real"), of("Integer"), of("Boolean"));
    let de = md.child("DefaultExperiment").expect("DefaultExperiment");
    let num = |k: &str, d: f64| de.attr(k).map_or(d, |v| v.parse().unwrap());
    let (start, stop) = (num("startTime", 0.0), num("stopTime", 1.0));
    let h = num("stepSize", (stop - start) / 500.0);

    let import: fmi::fmi2::import::Fmi2Import = fmi::import::from_path(fmu).expect("the FMU loads");
    let mut inst = import
        .instantiate_cs("compliance", false, false)
        .expect("instantiated with the XML's GUID");
    assert_eq!(inst.get_version(), "2.0");
    assert_eq!(inst.get_types_platform(), "default");
    let categories: Vec<&str> = md
        .child("LogCategories")
        .map(|lc| lc.all("Category").filter_map(|c| c.attr("name")).collect())
        .unwrap_or_default();
    inst.set_debug_logging(false, &categories)
        .expect("declared categories accepted");
    inst.setup_experiment(None, start, Some(stop)).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    // every variable read, as the checker writes them all to its result file
    let read_all = |inst: &mut fmi::fmi2::instance::InstanceCS, t: f64| -> Vec<f64> {
        let mut r = vec![0.0; reals.len()];
        let mut i = vec![0; integers.len()];
        let mut b = vec![0; booleans.len()];
        inst.get_real(&reals, &mut r).unwrap();
        inst.get_integer(&integers, &mut i).unwrap();
        inst.get_boolean(&booleans, &mut b).unwrap();
        assert!(r.iter().all(|x| x.is_finite()), "t = {t}: {r:?}");
        assert!(b.iter().all(|x| *x == 0 || *x == 1), "t = {t}: {b:?}");
        r
    };
    let r = read_all(&mut inst, start);
    // the start values of the XML are the FMU's values after initialisation
    for v in vars.iter().filter(|v| v.kind == "Real") {
        if let Some(s) = v.typed.get("start") {
            let s: f64 = s.parse().unwrap();
            let k = reals.iter().position(|x| *x == v.vr).unwrap();
            assert_eq!(r[k], s, "{}: start {s} vs value {}", v.name, r[k]);
        }
    }
    let n = ((stop - start) / h).round() as usize;
    let mut t = start;
    for k in 0..n {
        // the checker's communication points: start + k h (no drift of t += h)
        let next = start + (k + 1) as f64 * h;
        inst.do_step(t, next - t, true)
            .unwrap_or_else(|e| panic!("step at t = {t}: {e:?}"));
        t = next;
        read_all(&mut inst, t);
    }
    assert!((t - stop).abs() < 1e-9);
    assert!((inst.last_successful_time().unwrap() - stop).abs() < 1e-9);
    inst.terminate().unwrap();
    read_all(&mut inst, t);
    // dropping the instance calls fmi2FreeInstance
}
