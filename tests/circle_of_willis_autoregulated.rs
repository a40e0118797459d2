//! The circle of Willis with the human bed at its six cerebral outlets (issue 28 §4,
//! `networks/circle_of_willis_autoregulated.yaml`, docs/model-card-network.md §7k): the
//! shipped file is what its generator writes from the circle and the bed; the six beds lie
//! in one skull, each territory reads its own tissue; at the steady state of the mean
//! inflow, mass is conserved including the CSF, the skull's CSF balance and every
//! tissue's O₂ balance hold.

#[path = "../examples/circle_of_willis/human_beds.rs"]
mod human_beds;
#[path = "../examples/circle_of_willis/lines.rs"]
mod lines;

use self_regulated_vessel::network::engine::{Engine, STEADY_BUDGET};
use self_regulated_vessel::network::inlet::Inlet;
use self_regulated_vessel::network::{Network, Node, Terminal};
use self_regulated_vessel::params::Params;
use self_regulated_vessel::units::{Unit, MMHG};
use self_regulated_vessel::vessel::Signals;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn read(path: &str) -> String {
    std::fs::read_to_string(format!("{ROOT}/{path}")).unwrap()
}

/// The shipped file at `path` is the generator's `text` after its header (its comment
/// lines).
fn assert_is_written(text: &str, path: &str) {
    let body: String = read(path)
        .lines()
        .skip_while(|l| l.starts_with('#'))
        .map(|l| format!("{l}\n"))
        .collect();
    assert_eq!(
        text, body,
        "{path} is stale: run `cargo run --release --example circle_of_willis -- --write-autoregulated`"
    );
}

fn shipped() -> Network {
    Network::parse(&read("networks/circle_of_willis_autoregulated.yaml")).unwrap()
}

#[test]
fn the_shipped_file_is_the_circle_with_the_bed_grafted() {
    let text = human_beds::with_human_beds(
        &read("networks/circle_of_willis.yaml"),
        &read("networks/cerebral_bed.yaml"),
        "",
    )
    .unwrap();
    assert_is_written(&text, "networks/circle_of_willis_autoregulated.yaml");
}

#[test]
fn the_pressure_ported_file_is_the_head_of_the_autoregulated_circle() {
    let auto = read("networks/circle_of_willis_autoregulated.yaml");
    let text = human_beds::pressure_ported(&auto, "").unwrap();
    let file = read("networks/circle_of_willis_autoregulated_ports.yaml");
    assert_is_written(&text, "networks/circle_of_willis_autoregulated_ports.yaml");
    // four pressure inlets, the six beds and the two external carotids' Windkessels
    let net = Network::parse(&file).unwrap();
    let inlets = net
        .nodes
        .values()
        .filter(|n| {
            matches!(
                n,
                Node::End {
                    terminal: Terminal::Pressure { .. },
                    ..
                }
            )
        })
        .count();
    assert_eq!((inlets, net.outlets().count()), (4, 8));
    assert!(net.segments.iter().all(|s| s.label != "Ascendingaorta"));
}

#[test]
fn six_beds_lie_in_one_skull_and_each_territory_reads_its_own_tissue() {
    let net = shipped();
    let bed = Network::parse(&read("networks/cerebral_bed.yaml")).unwrap();
    let inside = net.in_skull();
    assert_eq!(net.starling_nodes().len(), 6);
    assert_eq!(net.tissue.len(), 6);
    let mut shares = 0.0;
    for (artery, share) in human_beds::SHARES {
        let k = |label: &str| net.segments.iter().position(|s| s.label == label).unwrap();
        let gens: Vec<usize> = ["pial", "precortical", "penetrating"]
            .iter()
            .map(|g| k(&format!("{artery}.{g}")))
            .collect();
        // the artery and its bed in the skull
        assert!(
            inside[k(artery)] && gens.iter().all(|&g| inside[g]),
            "{artery}"
        );
        // its tissue: the brain's × the share, read by its three generations
        let t = net.tissue.iter().find(|t| t.segment == gens[2]).unwrap();
        assert_eq!(t.readers, vec![gens[2], gens[1], gens[0]]);
        let brain = bed.tissue[0].params;
        assert!((t.params.cmro2 / brain.cmro2 - share).abs() < 1e-12);
        assert!((t.params.volume / brain.volume - share).abs() < 1e-12);
        // each generation: the bed's count × the share
        for (g, b) in gens.iter().zip(&bed.segments) {
            assert!((net.segments[*g].n_parallel / b.n_parallel - share).abs() < 1e-12);
            assert_eq!(
                net.segments[*g].elements, b.elements,
                "{artery}: the bed's grid"
            );
        }
        shares += share;
    }
    // the six territories are 82 % of the brain (Zarrinkoob et al. 2015)
    assert!((shares - 0.82).abs() < 1e-12);
    // the arteries outside the head are not in the skull
    for label in [
        "Ascendingaorta",
        "Thoracicaorta",
        "L-brachial",
        "L-commoncarotid",
    ] {
        let k = net.segments.iter().position(|s| s.label == label).unwrap();
        assert!(!inside[k], "{label} in the skull");
    }
}

#[test]
fn at_its_steady_state_mass_the_csf_and_every_tissue_balance() {
    let net = shipped();
    let inlet = Inlet::parse(&read("data/alastruey2007/inlet.csv")).unwrap();
    let q_mean = inlet.mean() / Unit::Flow.si_per_cgs();
    let (node, starlings) = (1, net.starling_nodes());
    let mut e = Engine::new(net.clone(), &Params::default(), 5e-4).unwrap();
    e.at_rest(0.0).unwrap();
    let iterations = e.steady(&|n| if n == node { q_mean } else { 0.0 }).unwrap();
    println!("the steady start: {iterations} Newton iterations");
    // the steady start's bound leaves a sweep's harder points 3 times the room (150 here)
    assert!(
        iterations <= STEADY_BUDGET / 3,
        "{iterations} Newton iterations"
    );
    let skull = e.skull().unwrap().clone();
    // everything that flows in leaves through the outlets, or as CSF absorbed
    let outflow: f64 = net
        .nodes
        .iter()
        .filter_map(|(n, node)| match node {
            Node::End {
                terminal: Terminal::Flow { .. },
                ..
            } => None,
            Node::End { .. } => Some(e.outlet(*n).unwrap().venous_flow()),
            Node::Junction { .. } => None,
        })
        .sum::<f64>()
        + skull.absorbed;
    assert!(
        (outflow / q_mean - 1.0).abs() < 1e-8,
        "in {q_mean}, out {outflow} cm3/s"
    );
    // the CSF formed at the six capillary nodes is absorbed
    let formed: f64 = starlings
        .iter()
        .zip(&skull.r_f)
        .map(|(n, r_f)| (e.pressure(*n) - skull.icp) / r_f)
        .sum();
    assert!(
        (formed / skull.absorbed - 1.0).abs() < 1e-8,
        "formed {formed}, absorbed {}",
        skull.absorbed
    );
    // every territory's tissue: O₂ delivered = consumed at its bed's flow
    for (t, of) in e.shared_tissue().iter().zip(&e.network().tissue) {
        let q = e.flow(of.segment, e.vessel(of.segment).n_nodes() - 1);
        let balance = of.params.balance(t.po2, q, t.p_a);
        assert!(
            balance.abs() < 1e-8 * of.params.consumption(t.po2),
            "{}: {balance}",
            e.network().segments[of.segment].label
        );
    }
}

/// The sweep of 2026-12-24 (model card §1d) found the start refused at PCO₂ 33.4-33.8 mmHg
/// with the sympathetic input 0.035-0.045: an outer iteration's new ICP and tissues put
/// the node pressures four pressure scales away, and Newton steps of a tenth of the scale
/// took 37 of its 40 iterations to walk there. Its steps now grow while they make
/// progress.
#[test]
fn the_start_converges_where_the_sweep_found_it_refused() {
    let net = shipped();
    let inlet = Inlet::parse(&read("data/alastruey2007/inlet.csv")).unwrap();
    let q_mean = inlet.mean() / Unit::Flow.si_per_cgs();
    for (pco2, sympathetic) in [(33.6, 0.04)] {
        let mut e = Engine::new(net.clone(), &Params::default(), 5e-4).unwrap();
        for k in 0..net.segments.len() {
            let s = Signals {
                p_co2_arterial: pco2 * MMHG,
                sympathetic,
                ..Signals::default()
            };
            e.set_signals(k, s);
        }
        e.at_rest(0.0).unwrap();
        let iterations = e
            .steady(&|n| if n == 1 { q_mean } else { 0.0 })
            .unwrap_or_else(|why| panic!("PCO₂ {pco2} mmHg, sympathetic {sympathetic}: {why}"));
        // within the start's bound (steady() refuses beyond it): measured 198
        println!("PCO₂ {pco2} mmHg, sympathetic {sympathetic}: {iterations} iterations");
    }
}
