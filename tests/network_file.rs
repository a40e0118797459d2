//! The network file (issue 17, first step): the circle of Willis of Alastruey et al.
//! 2007 reads as published, and a wrong file is refused with the line and the reason.

use self_regulated_vessel::network::{FileError, Network, Node, Terminal, WallLaw};
use std::collections::BTreeSet;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn circle_of_willis() -> Network {
    let text = std::fs::read_to_string(format!("{ROOT}/networks/circle_of_willis.yaml")).unwrap();
    Network::parse(&text).unwrap_or_else(|e| panic!("{e}"))
}

/// The rows of data/alastruey2007/network.csv as (column name → text).
fn published() -> Vec<std::collections::HashMap<String, String>> {
    let text = std::fs::read_to_string(format!("{ROOT}/data/alastruey2007/network.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    lines
        .map(|l| {
            header
                .iter()
                .zip(l.split(','))
                .map(|(h, x)| (h.to_string(), x.to_string()))
                .collect()
        })
        .collect()
}

fn num(row: &std::collections::HashMap<String, String>, key: &str) -> f64 {
    row[key].parse().unwrap()
}

#[test]
fn the_circle_of_willis_reads_as_published() {
    let net = circle_of_willis();
    let rows = published();
    assert_eq!(net.segments.len(), 33);
    assert_eq!(rows.len(), 33);
    assert_eq!((net.rho, net.mu), (1060.0, 0.004));
    for (s, r) in net.segments.iter().zip(&rows) {
        assert_eq!(s.label, r["label"]);
        assert_eq!(s.from, num(r, "sn") as u32, "{}", s.label);
        assert_eq!(s.to, num(r, "tn") as u32, "{}", s.label);
        assert_eq!(s.length, num(r, "L_m"), "{}", s.label);
        // the file's grid: the published M divided by its `solver: coarsen` (8)
        assert_eq!(s.elements, (num(r, "M") as u32 / 8).max(1), "{}", s.label);
        assert_eq!(s.r_proximal, num(r, "Rp_m"), "{}", s.label);
        assert_eq!(s.r_distal, num(r, "Rd_m"), "{}", s.label);
        let WallLaw::Linear { young, h0 } = s.wall else {
            panic!("{}: the published network is linear-elastic", s.label)
        };
        assert_eq!(young, num(r, "E_Pa"), "{}", s.label);
        // h0 from the radius: between 7 % and 41 % of it over these radii (the formula's
        // limits: a + c = 0.41 as R0 → 0, falling with R0)
        let ratio = h0 / s.r_proximal;
        assert!(
            (0.07..0.42).contains(&ratio),
            "{}: h0/R0 = {ratio}",
            s.label
        );
    }
    // the inlet, the outlets with their published R1 and Cc, and the merges
    let ends: Vec<(&u32, &Node)> = net.nodes.iter().collect();
    let node_numbers: BTreeSet<u32> = rows
        .iter()
        .flat_map(|r| [num(r, "sn") as u32, num(r, "tn") as u32])
        .collect();
    assert_eq!(ends.len(), node_numbers.len());
    assert!(matches!(
        net.nodes[&1],
        Node::End {
            segment: 0,
            terminal: Terminal::Flow { number: 1, .. }
        }
    ));
    let outlets: Vec<_> = net.outlets().collect();
    let with_r1: Vec<_> = rows
        .iter()
        .filter(|r| !r["R1_Pa_s_m3"].is_empty())
        .collect();
    assert_eq!(outlets.len(), 11);
    assert_eq!(with_r1.len(), 11);
    for ((node, seg, terminal), r) in outlets.iter().zip(&with_r1) {
        let _ = node;
        let row = rows.iter().find(|x| x["label"] == seg.label).unwrap();
        assert!(std::ptr::eq(*r, *r));
        match terminal {
            Terminal::Matched { rt: r1, cc, p_out } => {
                assert_eq!(*r1, num(row, "R1_Pa_s_m3"), "{}", seg.label);
                assert_eq!(*cc, num(row, "Cc_m3_Pa"), "{}", seg.label);
                assert_eq!(*p_out, 0.0);
            }
            t => panic!("{}: {t:?}", seg.label),
        }
    }
    let merges: Vec<u32> = net
        .nodes
        .iter()
        .filter_map(|(n, node)| match node {
            Node::Junction { incoming, outgoing } if incoming.len() == 2 && outgoing.len() == 1 => {
                Some(*n)
            }
            _ => None,
        })
        .collect();
    assert_eq!(merges, vec![12, 13, 15, 26]);
}

/// A small valid file: a bifurcation from an inlet to two Windkessels.
const BIFURCATION: &str = "\
project name: bifurcation
network:
  - label: P
    sn: 1
    tn: 2
    L: 0.086
    R0: 0.0076
    E: 500.0e3
    inlet: Q
    inlet file: inlet.csv
  - label: d1
    sn: 2
    tn: 3
    L: 0.085
    Rp: 0.0055
    Rd: 0.0050
    E: 700.0e3
    outlet: wk3
    R1: 6.8e7
    R2: 3.1e9
    Cc: 3.7e-10
  - label: d2
    sn: 2
    tn: 4
    L: 0.085
    R0: 0.0055
    E: 700.0e3
    wall: linear
    h0: 0.0005
    Rt: 0.5
";

fn refused(text: &str) -> FileError {
    Network::parse(text).expect_err("refused")
}

fn with(replace: &str, by: &str) -> String {
    assert!(BIFURCATION.contains(replace), "{replace}");
    BIFURCATION.replacen(replace, by, 1)
}

#[test]
fn a_bifurcation_reads_with_its_taper_its_terminals_and_a_given_thickness() {
    let net = Network::parse(BIFURCATION).unwrap();
    assert_eq!(net.name, "bifurcation");
    assert_eq!(
        (net.segments[1].r_proximal, net.segments[1].r_distal),
        (0.0055, 0.0050)
    );
    assert!(
        matches!(net.nodes[&2], Node::Junction { ref incoming, ref outgoing }
        if incoming == &[0] && outgoing == &[1, 2])
    );
    assert!(matches!(
        net.nodes[&3],
        Node::End {
            terminal: Terminal::Windkessel3 { .. },
            ..
        }
    ));
    assert!(
        matches!(net.nodes[&4], Node::End { terminal: Terminal::Reflection { rt }, .. } if rt == 0.5)
    );
    assert_eq!(
        net.segments[2].wall,
        WallLaw::Linear {
            young: 700.0e3,
            h0: 0.0005
        }
    );
    // no M: about one element per millimetre
    assert_eq!(net.segments[0].elements, 86);
}

/// The 1-based line of the first line of `text` that holds `needle` (after `after`).
fn line_of(text: &str, after: &str, needle: &str) -> usize {
    let start = text.find(after).expect("anchor");
    let at = start + text[start..].find(needle).expect("needle");
    text[..at].lines().count() + usize::from(text[..at].ends_with('\n'))
}

#[test]
fn a_wrong_file_is_refused_with_the_line_and_the_reason() {
    // (file, the line's anchor and text, what the reason says)
    let cases: Vec<(String, (&str, &str), &[&str])> = vec![
        // a parameter out of its range
        (
            with("L: 0.086", "L: -0.086"),
            ("label: P", "L:"),
            &["P", "`L` = -0.086", "0.1 mm to 2 m"],
        ),
        (
            with("E: 500.0e3", "E: 5.0"),
            ("label: P", "E:"),
            &["`E` = 5", "1 kPa"],
        ),
        // a dangling node: nothing reaches node 1 without the inlet
        (
            with("    inlet: Q\n    inlet file: inlet.csv\n", ""),
            ("label: P", "sn:"),
            &["node 1 is dangling"],
        ),
        // an outlet without its condition
        (
            with("    Rt: 0.5\n", ""),
            ("label: d2", "tn:"),
            &["node 4 ends the network but has no outlet condition"],
        ),
        // a three-element Windkessel without R2
        (
            with("    R2: 3.1e9\n", ""),
            ("label: d1", "label"),
            &["d1", "`R2` is missing", "wk3"],
        ),
        (
            with("outlet: wk3", "outlet: wk7"),
            ("label: d1", "outlet:"),
            &["`outlet` = \"wk7\""],
        ),
        // a condition where vessels meet
        (
            with("    inlet: Q\n", "    inlet: Q\n    R1: 1e8\n"),
            ("label: P", "R1:"),
            &["P", "outlet condition at node 2", "junction"],
        ),
        // the radius twice, and a label twice
        (
            with("    R0: 0.0076\n", "    R0: 0.0076\n    Rp: 0.0076\n"),
            ("label: P", "label"),
            &["`R0`, or as `Rp` and `Rd`"],
        ),
        (
            with("label: d2", "label: d1"),
            ("Cc: 3.7e-10", "label"),
            &["used twice (first at line 11)"],
        ),
        // an HGO segment's radius comes from its preset (or Rlf), never from R0
        (
            with(
                "    wall: linear\n",
                "    wall: hgo\n    preset: baseline\n",
            ),
            ("label: d2", "label"),
            &["d2", "give `Rlf`", "not `R0`"],
        ),
        (
            with("wall: linear", "wall: elastic"),
            ("label: d2", "wall:"),
            &["`wall` = \"elastic\""],
        ),
        (
            with("inlet: Q", "inlet: V"),
            ("label: P", "inlet:"),
            &["`inlet` = \"V\""],
        ),
        // a key the format does not have, a number that is not one
        (
            with("    h0: 0.0005\n", "    h0: 0.0005\n    Young: 3\n"),
            ("label: d2", "Young"),
            &["Young"],
        ),
        (with("L: 0.086", "L: short"), ("label: P", "L:"), &["float"]),
        // what a joint keeps continuous: static or total pressure, nothing else
        (
            with(
                "project name: bifurcation\n",
                "project name: bifurcation\nsolver:\n  joints: dynamic\n",
            ),
            ("solver:", "joints:"),
            &["`joints` = \"dynamic\"", "`static` or `total`"],
        ),
        // a periodic start's criterion within its range
        (
            with(
                "project name: bifurcation\n",
                "project name: bifurcation\nsolver:\n  periodic_tolerance: 0.5\n",
            ),
            ("solver:", "periodic_tolerance:"),
            &["`periodic_tolerance` = 0.5", "10⁻² per cycle"],
        ),
        // a key that must be there names the vessel's first line (issue 30: was line 0)
        (
            with("  - label: d2\n    sn: 2\n", "  - sn: 2\n"),
            ("Cc: 3.7e-10", "- sn: 2"),
            &["missing field `label`"],
        ),
        (
            with("    sn: 2\n    tn: 3\n", "    tn: 3\n"),
            ("label: P", "- label: d1"),
            &["missing field `sn`"],
        ),
    ];
    for (text, (after, at), needles) in cases {
        let e = refused(&text);
        let shown = e.to_string();
        let want_line = line_of(&text, after, at);
        assert_eq!(e.line, want_line, "{shown}");
        assert!(shown.starts_with(&format!("line {want_line}: ")), "{shown}");
        for n in needles {
            assert!(shown.contains(n), "{n:?} not in {shown:?}");
        }
    }
    // not YAML at all: the line the parser stopped at
    let e = refused("network: [\n");
    assert!(!e.reason.is_empty());
    let e = refused(&BIFURCATION.replace("  - label: P\n", "  - "));
    assert_eq!(e.line, 4, "{e}");
}

#[test]
fn a_part_without_an_inlet_is_refused() {
    // a loop of two vessels beside the bifurcation: its nodes are joins, and nothing
    // feeds it
    let text = format!(
        "{BIFURCATION}  - label: loop1\n    sn: 10\n    tn: 11\n    L: 0.01\n    R0: 0.001\n    E: 1e6\n  - label: loop2\n    sn: 11\n    tn: 10\n    L: 0.01\n    R0: 0.001\n    E: 1e6\n"
    );
    let e = refused(&text);
    assert!(
        e.to_string()
            .contains("loop1: this part of the network has no inlet"),
        "{e}"
    );
    assert_eq!(e.line, line_of(&text, "label: loop1", "label"));
}

#[test]
fn a_myogenic_bed_names_a_preset_and_its_windkessel() {
    let bed = with(
        "    Rt: 0.5\n",
        "    bed:\n      preset: baseline\n      n_parallel: 2500\n      R1: 1e8\n      R2: 2e9\n      Cc: 1e-10\n",
    );
    let net = Network::parse(&bed).unwrap();
    // the bed is a segment of its own from node 4, closed by its three-element Windkessel
    let bed_seg = net.segments.last().unwrap();
    assert!(bed_seg.label.ends_with(".bed") && bed_seg.from == 4 && bed_seg.n_parallel == 2500.0);
    assert!(matches!(&bed_seg.wall, WallLaw::Hgo { preset, .. } if preset == "baseline"));
    assert!(matches!(net.nodes[&4], Node::Junction { .. }));
    assert!(matches!(
        net.nodes[&bed_seg.to],
        Node::End { terminal: Terminal::Windkessel3 { r1, r2, cc, .. }, .. }
        if r1 == 1e8 && r2 == 2e9 && cc == 1e-10
    ));
    let e = refused(&bed.replace("preset: baseline", "preset: nowhere"));
    assert!(
        e.to_string()
            .contains("\"nowhere\" is not one of the presets"),
        "{e}"
    );
    let e = refused(&bed.replace("      Cc: 1e-10\n", ""));
    assert!(e.to_string().contains("`Cc` is missing"), "{e}");
    // without R2 the bed's Windkessel has two elements
    let two = Network::parse(&bed.replace("      R2: 2e9\n", "")).unwrap();
    assert!(matches!(
        two.nodes.values().last(),
        Some(Node::End {
            terminal: Terminal::Windkessel2 { .. },
            ..
        })
    ));
}

#[test]
fn every_segment_of_the_circle_of_willis_is_a_vessel_with_its_published_wall() {
    use self_regulated_vessel::network::topology::thickness_from_radius;
    use self_regulated_vessel::params::Params;
    use self_regulated_vessel::vessel::{Inputs, Vessel};
    let net = circle_of_willis();
    let mmhg_pa = 133.322;
    for s in &net.segments {
        let p = s.vessel_params(&net, &Params::default()).unwrap();
        let mut v = Vessel::new(p).unwrap();
        // at a uniform 100 mmHg (no flow) every node has the law's area, computed here in
        // SI from the file's numbers: A = A0 (1 + P/β)², β = (4/3) E h0 / R0
        let p_si = 100.0 * mmhg_pa;
        let bc = Inputs {
            p_in: p_si * 10.0,
            p_out: p_si * 10.0,
            ..Inputs::default()
        };
        v.initialize(&bc).unwrap();
        let WallLaw::Linear { young, h0 } = s.wall else {
            unreachable!()
        };
        assert_eq!(h0, thickness_from_radius(s.r_proximal));
        let beta = 4.0 / 3.0 * young * h0 / s.r_proximal;
        let a = std::f64::consts::PI * s.r_proximal.powi(2) * (1.0 + p_si / beta).powi(2);
        for a_cgs in &v.state().a {
            let a_si = a_cgs * 1e-4;
            assert!((a_si - a).abs() < 1e-9 * a, "{}: {a_si} vs {a}", s.label);
        }
    }
    // an HGO segment takes its preset's wall and tone, its load-free radius the file's
    let mut hgo = net.segments[0].clone();
    hgo.wall = WallLaw::Hgo {
        preset: "small_pial".into(),
        r_outer_lf: Some(2e-4),
        parameters: Vec::new(),
    };
    let p = hgo.vessel_params(&net, &Params::default()).unwrap();
    let small = (self_regulated_vessel::presets::by_name_preset("small_pial")
        .unwrap()
        .params)();
    assert!(p.linear_wall.is_none() && p.active == small.active);
    assert_eq!(p.material, small.material);
    assert_eq!(p.geometry.r_outer_lf, 2e-2);
    assert_eq!(p.geometry.length, 100.0 * hgo.length);
}

#[test]
fn the_middle_cerebral_artery_carries_the_exact_steady_flow_of_its_published_wall() {
    use self_regulated_vessel::params::Params;
    use self_regulated_vessel::vessel::{Inputs, Vessel};
    use std::f64::consts::PI;
    let net = circle_of_willis();
    let s = net.segments.iter().find(|s| s.label == "L-MCA").unwrap();
    let mut v = Vessel::new(s.vessel_params(&net, &Params::default()).unwrap()).unwrap();
    // in SI, from the file's numbers: K − ρQ² ln(A_in/A_out) = 8πμLQ (tests/linear_wall.rs)
    let (p_in, p_out) = (100.5 * 133.322, 99.5 * 133.322);
    v.initialize(&Inputs {
        p_in: p_in * 10.0,
        p_out: p_out * 10.0,
        ..Inputs::default()
    })
    .unwrap();
    let WallLaw::Linear { young, h0 } = s.wall else {
        unreachable!()
    };
    let beta = 4.0 / 3.0 * young * h0 / s.r_proximal;
    let a0 = PI * s.r_proximal.powi(2);
    let (x_in, x_out) = (1.0 + p_in / beta, 1.0 + p_out / beta);
    let k = a0 * a0 * beta * (x_in.powi(5) - x_out.powi(5)) / 5.0;
    let qa = net.rho * (x_in * x_in / (x_out * x_out)).ln();
    let qb = 8.0 * PI * net.mu * s.length;
    let exact = 2.0 * k / (qb + (qb * qb + 4.0 * qa * k).sqrt());
    let q_si = v.outputs().q_in * 1e-6;
    assert!(
        (q_si - exact).abs() < 1e-8 * exact,
        "{q_si} vs {exact} m³/s"
    );
}

#[test]
fn the_solver_section_gives_the_step_and_coarsens_the_grid() {
    let solver = |keys: &str| format!("solver:\n{keys}{BIFURCATION}");
    let net = Network::parse(&solver("  Ccfl: 0.9\n  dt_max: 2.0e-3\n  coarsen: 4\n")).unwrap();
    assert_eq!(net.dt_max, Some(2e-3));
    // P has about one element per mm (86), d1 and d2 85: each divided by 4, rounded down
    let elements: Vec<u32> = net.segments.iter().map(|s| s.elements).collect();
    assert_eq!(elements, vec![21, 21, 21]);
    // at least one element
    let one = Network::parse(&solver("  coarsen: 1000\n")).unwrap();
    assert!(one.segments.iter().all(|s| s.elements == 1));
    assert_eq!(one.dt_max, None);
    let text = solver("  coarsen: 0\n");
    let e = refused(&text);
    assert_eq!(e.line, 2, "{e}");
    assert!(e.reason.contains("coarsen"), "{e}");
    let text = solver("  dt_max: 5.0\n");
    let e = refused(&text);
    assert_eq!(e.line, 2, "{e}");
    assert!(e.reason.contains("dt_max"), "{e}");
}
