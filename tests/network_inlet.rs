//! A network FMU plays its own inlet file (issue 28 §1, `docs/model-card-network.md` §5):
//! `fmu-build` packs every `inlet file` a network names, the model plays it periodically
//! from the start time by default, `{label}.inlet_from_file` switches to the input, and a
//! missing or malformed file is refused with the reason.

use self_regulated_vessel::fmi::logger::{Logger, Sink};
use self_regulated_vessel::fmi::model::{Kind, Model};
use self_regulated_vessel::models::network::NetworkModel;
use self_regulated_vessel::network::inlet::Inlet;
use std::collections::BTreeMap;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn circle() -> (String, String) {
    let text = std::fs::read_to_string(format!("{ROOT}/networks/circle_of_willis.yaml")).unwrap();
    let inlet = std::fs::read_to_string(format!("{ROOT}/data/alastruey2007/inlet.csv")).unwrap();
    (text, inlet)
}

/// The circle's model with `inlet` as its node 1's file.
fn model(inlet: &str) -> Result<NetworkModel, String> {
    let (text, _) = circle();
    NetworkModel::from_parts(&text, &BTreeMap::from([(1, inlet.to_string())]))
}

/// The aortic inflow [m³/s] after each of `steps` steps of `h` from rest, with `values`.
fn run(m: &mut NetworkModel, values: &[(&str, f64)], h: f64, steps: usize) -> Vec<f64> {
    let iface = m.interface();
    let var = |name: &str| iface.vars.iter().find(|v| v.name == name).unwrap();
    let writes: Vec<_> = values
        .iter()
        .map(|&(n, x)| (var(n), x / var(n).si_per_cgs()))
        .collect();
    m.set(&writes, false).unwrap();
    m.build(0.0).unwrap();
    let logger = Logger::new(Sink::None, "circle", false);
    let q = var("Ascendingaorta.q_in");
    (0..steps)
        .map(|_| {
            m.step(h, None, &logger, "").unwrap();
            let mut out = Vec::new();
            m.get(&[q], &mut out);
            out[0] * q.si_per_cgs()
        })
        .collect()
}

#[test]
fn the_circle_plays_its_inflow_by_default_and_its_input_when_switched() {
    let (_, text) = circle();
    let inlet = Inlet::parse(&text).unwrap();
    let mut m = model(&text).unwrap();
    let switch = m
        .interface()
        .vars
        .iter()
        .find(|v| v.name == "Ascendingaorta.inlet_from_file")
        .cloned()
        .expect("the switch");
    assert_eq!((switch.kind, switch.start), (Kind::Boolean, Some(1.0)));
    // a flow inlet's vessel takes the given flow: the file's, at each step's end
    let h = 0.01;
    let q = run(&mut m, &[], h, 30);
    for (i, q) in q.iter().enumerate() {
        let want = inlet.at((i + 1) as f64 * h);
        assert!(
            (q - want).abs() <= 1e-9 * 5e-4,
            "t = {}: {q} against {want}",
            (i + 1) as f64 * h
        );
    }
    assert!(
        q.iter().cloned().fold(0.0, f64::max) > 4e-4,
        "the systolic peak, about 480 mL/s"
    );
    // switched off: the input, as before
    let mut m = model(&text).unwrap();
    let given = [
        ("Ascendingaorta.inlet_from_file", 0.0),
        ("Ascendingaorta.q_inlet", 1e-4),
    ];
    let q = run(&mut m, &given, h, 5);
    assert!(q.iter().all(|q| (q - 1e-4).abs() < 1e-12), "{q:?}");
}

#[test]
fn a_missing_or_malformed_inlet_file_is_refused_with_the_reason() {
    let (text, _) = circle();
    let e = NetworkModel::from_text(&text).err().expect("refused");
    assert!(
        e.contains("Ascendingaorta") && e.contains("inlet.csv") && e.contains("not in the FMU"),
        "{e}"
    );
    let e = model("time,flow\n0.0,1e-4\n0.5,x\n")
        .err()
        .expect("refused");
    assert!(e.contains("line 3") && e.contains("inlet.csv"), "{e}");
    let e = model("time,flow\n0.0,1e-4\n").err().expect("refused");
    assert!(e.contains("two or more samples"), "{e}");
}

/// The six cerebral outlets' mean flows over each of the first 20 cycles of the shipped
/// `file` (playing the published aortic inflow), from its start.
fn twenty_cycles(file: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let (_, inlet) = circle();
    let period = Inlet::parse(&inlet).unwrap().period();
    let text = std::fs::read_to_string(format!("{ROOT}/networks/{file}")).unwrap();
    let mut m = NetworkModel::from_parts(&text, &BTreeMap::from([(1, inlet)])).unwrap();
    m.build(0.0).unwrap();
    println!("{file}: {}", m.initialised_note());
    let iface = m.interface();
    let outs: Vec<_> = [
        "L-MCA", "R-MCA", "L-ACA-A2", "R-ACA-A2", "L-PCA-P2", "R-PCA-P2",
    ]
    .iter()
    .filter_map(|l| iface.vars.iter().find(|v| v.name == format!("{l}.q_out")))
    .collect();
    assert_eq!(outs.len(), 6, "the six cerebral outlets");
    let logger = Logger::new(Sink::None, "circle", false);
    let h = 1e-3;
    let per_cycle = (period / h).round() as usize;
    let mut means = Vec::new();
    for _ in 0..20 {
        let mut sum = vec![0.0; outs.len()];
        for _ in 0..per_cycle {
            m.step(h, None, &logger, "").unwrap();
            let mut out = Vec::new();
            m.get(&outs, &mut out);
            sum.iter_mut()
                .zip(&out)
                .for_each(|(s, q)| *s += q / per_cycle as f64);
        }
        means.push(sum);
    }
    (outs.iter().map(|v| v.name.clone()).collect(), means)
}

/// Issue 28 §2: the first cycle's mean efferent flows are the 20th's within 1 %.
fn assert_first_cycle_periodic(file: &str) {
    let (names, means) = twenty_cycles(file);
    for (k, (first, last)) in means[0].iter().zip(&means[19]).enumerate() {
        let off = first / last - 1.0;
        println!("{file}: {} first / 20th − 1 = {off:.2e}", names[k]);
        assert!(off.abs() < 0.01, "{}: {first} against {last}", names[k]);
    }
}

#[test]
fn the_circle_starts_in_its_periodic_state() {
    assert_first_cycle_periodic("circle_of_willis.yaml");
}

#[test]
fn the_autoregulated_circle_starts_in_its_periodic_state() {
    // its beds' slow signals drift by 3e-5 a cycle: periodic to its file's 10⁻⁴
    assert_first_cycle_periodic("circle_of_willis_autoregulated.yaml");
}
