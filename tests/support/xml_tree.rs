//! A small element tree of a modelDescription.xml (quick-xml), independent of the
//! generator, for the compliance checks of both FMUs (tests/compliance.rs: FMI 2.0,
//! tests/compliance3.rs: FMI 3.0).
#![allow(dead_code)]

use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;
use std::collections::{BTreeMap, HashMap, HashSet};
use std::io::Read;
use std::path::Path;

#[derive(Debug, Default)]
pub struct Element {
    pub name: String,
    pub attrs: BTreeMap<String, String>,
    pub children: Vec<Element>,
}

impl Element {
    pub fn attr(&self, key: &str) -> Option<&str> {
        self.attrs.get(key).map(String::as_str)
    }

    pub fn child(&self, name: &str) -> Option<&Element> {
        self.children.iter().find(|c| c.name == name)
    }

    pub fn all<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Element> + 'a {
        self.children.iter().filter(move |c| c.name == name)
    }
}

pub fn element(e: &BytesStart) -> Element {
    let mut attrs = BTreeMap::new();
    for a in e.attributes() {
        let a = a.expect("well-formed attribute");
        let key = String::from_utf8(a.key.as_ref().to_vec()).expect("UTF-8 name");
        let value = a.unescape_value().expect("valid escapes").into_owned();
        assert!(
            attrs.insert(key.clone(), value).is_none(),
            "duplicate attribute {key}"
        );
    }
    Element {
        name: String::from_utf8(e.name().as_ref().to_vec()).expect("UTF-8 name"),
        attrs,
        children: Vec::new(),
    }
}

/// The document's root element (XML well-formedness is checked on the way).
pub fn parse(xml: &str) -> Element {
    let mut reader = Reader::from_str(xml);
    reader.config_mut().trim_text(true);
    let mut stack: Vec<Element> = vec![Element::default()];
    let mut declared_utf8 = false;
    loop {
        match reader.read_event().expect("well-formed XML") {
            Event::Decl(d) => {
                let enc = d.encoding().map(|e| e.expect("encoding").into_owned());
                declared_utf8 = enc
                    .as_deref()
                    .is_none_or(|e| e.eq_ignore_ascii_case(b"UTF-8"));
            }
            Event::Start(e) => stack.push(element(&e)),
            Event::Empty(e) => {
                let el = element(&e);
                stack.last_mut().unwrap().children.push(el);
            }
            Event::End(e) => {
                let el = stack.pop().unwrap();
                assert_eq!(e.name().as_ref(), el.name.as_bytes(), "mismatched end tag");
                stack.last_mut().unwrap().children.push(el);
            }
            Event::Text(t) => {
                let t = t.unescape().expect("text");
                assert!(t.trim().is_empty(), "unexpected text {t:?}");
            }
            Event::Eof => break,
            _ => {}
        }
    }
    assert!(declared_utf8, "modelDescription.xml must be UTF-8");
    assert_eq!(stack.len(), 1, "unclosed elements");
    let mut doc = stack.pop().unwrap();
    assert_eq!(doc.children.len(), 1, "one root element");
    doc.children.pop().unwrap()
}

/// modelDescription.xml of the FMU at `fmu`, and the names of the files in it.
pub fn packed(fmu: &Path) -> (String, HashSet<String>) {
    let file = std::fs::File::open(fmu).expect("open the FMU");
    let mut zip = zip::ZipArchive::new(file).expect("the FMU is a zip archive");
    let names: HashSet<String> = zip.file_names().map(String::from).collect();
    let mut xml = String::new();
    zip.by_name("modelDescription.xml")
        .expect("modelDescription.xml at the archive root")
        .read_to_string(&mut xml)
        .expect("UTF-8 text");
    (xml, names)
}

pub fn boolean(v: &str) -> Option<bool> {
    match v {
        "true" | "1" => Some(true),
        "false" | "0" => Some(false),
        _ => None,
    }
}

pub fn is_c_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// xs:dateTime, as fmiModelDescription's generationDateAndTime: YYYY-MM-DDThh:mm:ss with
/// optional fraction and zone.
pub fn is_date_time(s: &str) -> bool {
    let b = s.as_bytes();
    let digits =
        |r: std::ops::Range<usize>| r.clone().all(|i| b.get(i).is_some_and(u8::is_ascii_digit));
    if b.len() < 19
        || !(digits(0..4) && digits(5..7) && digits(8..10) && digits(11..13))
        || !(digits(14..16) && digits(17..19))
        || b[4] != b'-'
        || b[7] != b'-'
        || b[10] != b'T'
        || b[13] != b':'
        || b[16] != b':'
    {
        return false;
    }
    let mut rest = &s[19..];
    if let Some(frac) = rest.strip_prefix('.') {
        let n = frac.chars().take_while(char::is_ascii_digit).count();
        if n == 0 {
            return false;
        }
        rest = &frac[n..];
    }
    matches!(rest, "" | "Z")
        || (rest.len() == 6
            && (rest.starts_with('+') || rest.starts_with('-'))
            && rest.as_bytes()[3] == b':')
}

/// UnitDefinitions (the same in FMI 2.0 and 3.0): unique units, each with unique display
/// units of finite non-zero factors; the display unit names of each unit.
pub fn check_units(md: &Element) -> HashMap<String, HashSet<String>> {
    let mut units: HashMap<String, HashSet<String>> = HashMap::new();
    if let Some(defs) = md.child("UnitDefinitions") {
        assert!(!defs.children.is_empty(), "no empty UnitDefinitions");
        for u in defs.all("Unit") {
            let name = u.attr("name").expect("Unit name").to_string();
            let mut shown = HashSet::new();
            for d in u.all("DisplayUnit") {
                let dn = d.attr("name").expect("DisplayUnit name");
                let factor: f64 = d.attr("factor").unwrap_or("1").parse().expect("factor");
                assert!(factor != 0.0 && factor.is_finite(), "{name}/{dn} factor");
                if let Some(o) = d.attr("offset") {
                    o.parse::<f64>().expect("offset");
                }
                assert!(
                    shown.insert(dn.to_string()),
                    "{name}: display unit {dn} twice"
                );
            }
            assert!(u.all("BaseUnit").count() <= 1, "{name}: one BaseUnit");
            assert!(
                units.insert(name.clone(), shown).is_none(),
                "unit {name} twice"
            );
        }
    }
    units
}

/// LogCategories: unique non-empty names.
pub fn check_log_categories(md: &Element) -> HashSet<String> {
    let mut categories = HashSet::new();
    if let Some(lc) = md.child("LogCategories") {
        for c in lc.all("Category") {
            let n = c.attr("name").expect("Category name");
            assert!(
                !n.is_empty() && categories.insert(n.to_string()),
                "category {n}"
            );
        }
    }
    categories
}

/// DefaultExperiment: stop after start, positive step size and tolerance.
pub fn check_default_experiment(md: &Element) {
    if let Some(de) = md.child("DefaultExperiment") {
        let num = |k: &str| de.attr(k).map(|v| v.parse::<f64>().expect(k));
        let (start, stop) = (num("startTime").unwrap_or(0.0), num("stopTime"));
        if let Some(stop) = stop {
            assert!(stop > start, "stopTime {stop} > startTime {start}");
        }
        assert!(num("stepSize").is_none_or(|h| h > 0.0));
        assert!(num("tolerance").is_none_or(|t| t > 0.0));
    }
}

/// A change to a parsed model description and the archive's file names.
pub type Mutation = fn(&mut Element, &mut HashSet<String>);

/// Each mutation of the packed `xml` and `files` must make `check` fail (panic).
pub fn assert_caught(
    xml: &str,
    files: &HashSet<String>,
    check: fn(&Element, &HashSet<String>),
    mutations: Vec<(&str, Mutation)>,
) {
    for (what, mutate) in mutations {
        let mut md = parse(xml);
        let mut f = files.clone();
        mutate(&mut md, &mut f);
        let caught = std::panic::catch_unwind(|| check(&md, &f)).is_err();
        assert!(caught, "the checks missed: {what}");
    }
}

/// Causality x variability combinations FMI 2.0 allows (section 2.2.7 table); FMI 3.0
/// allows the same, a structuralParameter as a parameter.
pub fn combination_allowed(causality: &str, variability: &str) -> bool {
    matches!(
        (causality, variability),
        ("parameter", "fixed" | "tunable")
            | ("calculatedParameter", "fixed" | "tunable")
            | ("input", "discrete" | "continuous")
            | ("output", "constant" | "discrete" | "continuous")
            | ("local", _)
            | ("independent", "continuous")
    )
}

/// The `initial` values allowed for a combination, the default first (FMI 2.0 section
/// 2.2.7, the same in FMI 3.0 with a structuralParameter as a parameter);
/// empty: `initial` must not be given.
pub fn initial_allowed(causality: &str, variability: &str) -> &'static [&'static str] {
    match (causality, variability) {
        ("output" | "local", "constant") => &["exact"],
        ("parameter", "fixed" | "tunable") => &["exact"],
        ("calculatedParameter" | "local", "fixed" | "tunable") => &["calculated", "approx"],
        ("output" | "local", "discrete" | "continuous") => &["calculated", "exact", "approx"],
        _ => &[],
    }
}
