//! The committed modelDescription.xml is the generated one, and it parses.

use self_regulated_vessel::models::vessel::{guid, instantiation_token, xml, xml3};
use self_regulated_vessel::variables::{fmi3 as extras, TABLE};

#[test]
fn committed_copy_equals_the_generated_one() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/modelDescription/modelDescription.xml"
    );
    let committed = std::fs::read_to_string(path).expect("committed modelDescription.xml");
    assert!(
        committed == xml(),
        "modelDescription/modelDescription.xml is stale: run `cargo run -p fmu-build -- --write-xml`"
    );
}

#[test]
fn parses_with_fmi_schema_and_matches_the_table() {
    let md: fmi_schema::fmi2::Fmi2ModelDescription =
        fmi_schema::deserialize(xml()).expect("fmi-schema parses the model description");
    assert_eq!(md.guid, guid());
    assert_eq!(md.fmi_version, "2.0");
    let vars = &md.model_variables.variables;
    assert_eq!(vars.len(), TABLE.len());
    for (i, (sv, v)) in vars.iter().zip(TABLE).enumerate() {
        assert_eq!(sv.name, v.name);
        assert_eq!(sv.value_reference as usize, i);
    }
}

#[test]
fn readme_variables_table_is_the_generated_one() {
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let expected = format!(
        "<!-- variables:begin -->\n{}<!-- variables:end -->",
        self_regulated_vessel::variables::markdown_table()
    );
    assert!(
        readme.contains(&expected),
        "README.md's variables table is stale: run `cargo run -p fmu-build -- --write-xml`"
    );
}

#[test]
fn the_fmi3_committed_copy_equals_the_generated_one() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/modelDescription/fmi3/modelDescription.xml"
    );
    let committed = std::fs::read_to_string(path).expect("committed FMI 3.0 modelDescription.xml");
    assert!(
        committed == xml3(),
        "modelDescription/fmi3/modelDescription.xml is stale: run `cargo run -p fmu-build -- --write-xml`"
    );
}

#[test]
fn the_fmi3_description_parses_with_fmi_schema_and_matches_the_table() {
    let md: fmi_schema::fmi3::Fmi3ModelDescription =
        fmi_schema::deserialize(xml3()).expect("fmi-schema parses the FMI 3.0 model description");
    assert_eq!(md.fmi_version, "3.0");
    assert_eq!(md.instantiation_token, instantiation_token());
    // every FMI 2.0 variable with its value reference, then the FMI 3.0-only ones
    for (vr, v) in TABLE.iter().enumerate() {
        assert!(
            xml3().contains(&format!("name=\"{}\" valueReference=\"{vr}\"", v.name)),
            "{}",
            v.name
        );
    }
    let n_nodes = extras::n_nodes_vr();
    for (i, a) in extras::NODE_ARRAYS.iter().enumerate() {
        let vr = extras::array_vr(i);
        assert!(xml3().contains(&format!("name=\"{}\" valueReference=\"{vr}\"", a.name)));
    }
    assert!(xml3().contains(&format!("<Dimension valueReference=\"{n_nodes}\"/>")));
    assert!(xml3().contains("causality=\"structuralParameter\""));
}
