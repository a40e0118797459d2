//! The network engine, first form (`docs/model-card-network.md` §4): every segment a
//! vessel, stepped in lockstep. In each internal step each segment reports its port
//! response, (q_in, q_out) = Y (p_in, p_out) + g (`Vessel::port_response`: its
//! tridiagonal system with one linearisation pass, the thesis's scheme); the node
//! pressures are then one linear solve (mass conserved at every junction, the pressure
//! continuous; a given flow at an inlet, a Windkessel's own affine flow at an outlet), and
//! each segment takes its step to the solved end pressures. No rollback, no outer
//! iteration: with one pass the step's end flows are exactly the response at those
//! pressures, so the junctions conserve mass to rounding.

use super::intracranial::Skull;
use super::node_solve::{Pattern, System};
use super::terminals::Outlet;
use super::topology::{Joints, Network, Node, Segment, Terminal};
use crate::fluid::Bdf;
use crate::params::Params;
use crate::units::Unit;
use crate::vessel::{Inputs, PortResponse, Signals, State, Vessel};
use std::collections::BTreeMap;

/// Most Newton iterations of the network a steady start takes in all, its outer
/// iterations (the tissues' PO₂, the ICP) included: the autoregulated circle of Willis,
/// the shipped file that takes most, takes 150 (its engine test); without a bound a start
/// that cannot converge would nest 41 × 41 × 40 of them.
pub const STEADY_BUDGET: usize = 500;

/// Segment `s`'s inputs at the node pressures `p`: its end pressures (its inlet's raised
/// by `joint`, the jump of static pressure across a joint into it), its signals and its
/// external pressure.
fn ends(s: &Segment, p: &BTreeMap<u32, f64>, joint: f64, signals: Signals, p_ext: f64) -> Inputs {
    Inputs {
        p_in: p[&s.from] + joint,
        p_out: p[&s.to],
        p_ext,
        signals,
        ..Inputs::default()
    }
}

/// Whether a node's pressure is given (a pressure end), not solved for.
fn given_pressure(node: &Node) -> bool {
    matches!(
        node,
        Node::End {
            terminal: Terminal::Pressure { .. },
            ..
        }
    )
}

/// The node pressures' unknowns: the nodes whose pressure is solved for, by node, their
/// indices, and the sparse pattern of their system (a segment joining two couples them).
#[derive(Debug, Clone)]
struct Unknowns {
    index: BTreeMap<u32, usize>,
    pattern: Pattern,
}

impl Unknowns {
    fn new(net: &Network) -> Unknowns {
        let index: BTreeMap<u32, usize> = net
            .nodes
            .iter()
            .filter(|(_, node)| !given_pressure(node))
            .enumerate()
            .map(|(i, (n, _))| (*n, i))
            .collect();
        let edges = net
            .segments
            .iter()
            .filter_map(|s| Some((*index.get(&s.from)?, *index.get(&s.to)?)));
        let pattern = Pattern::new(index.len(), edges);
        Unknowns { index, pattern }
    }
}

/// A vessel's mean nodal lumen area [cm²] (its `volume` output's, over its length).
fn mean_area(v: &Vessel) -> f64 {
    let a = &v.state().a;
    a.iter().sum::<f64>() / a.len() as f64
}

/// The residual g(engine, x, warm) of a steady state's outer unknowns x (the tissues'
/// PO₂, the ICP) whose fixed point x = x + g(x) [`Engine::secant`] finds.
type Residual<'a> = dyn FnMut(&mut Engine, &[f64], bool) -> Result<Vec<f64>, String> + 'a;

/// A network of vessels stepped as one.
#[derive(Debug, Clone)]
pub struct Engine {
    net: Network,
    vessels: Vec<Vessel>,
    /// Pressure of every node [dyn/cm²].
    p: BTreeMap<u32, f64>,
    /// The outlets, by node (built at rest).
    outlets: BTreeMap<u32, Outlet>,
    dt_prev: Option<f64>,
    time: f64,
    /// Each segment's PO₂ inputs (a bed's metabolic signal and tissue; unused elsewhere).
    signals: Vec<Signals>,
    /// Each segment's external pressure [dyn/cm²]: the file's `Pext`, or the ICP inside
    /// a skull.
    p_ext: Vec<f64>,
    /// Whether each segment lies in the skull ([`Network::in_skull`]).
    in_skull: Vec<bool>,
    /// The skull of a network with Starling outlets (its ICP; built at rest).
    skull: Option<Skull>,
    /// The network's tissues ([`Network::tissue`]), in its order.
    shared_tissue: Vec<SharedTissue>,
    /// The node pressures' unknowns and their sparse system's pattern.
    unknowns: Unknowns,
}

/// The state of a network's tissue (`Network::tissue`): its PO₂ and the arterial
/// PO₂ of the blood it receives [dyn/cm²].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SharedTissue {
    pub po2: f64,
    pub p_a: f64,
}

/// What an engine's state is beside its network: every vessel's state, the node
/// pressures, the outlets, the last step and the time (an FMU state of the network
/// model).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EngineState {
    pub vessels: Vec<State>,
    pub p: BTreeMap<u32, f64>,
    pub outlets: BTreeMap<u32, Outlet>,
    pub dt_prev: Option<f64>,
    pub time: f64,
    pub skull: Option<Skull>,
    pub tissue: Vec<SharedTissue>,
}

impl Engine {
    /// The engine of `net` with internal steps of at most `dt_max` (each segment's), the
    /// numerics of `base`. A bed's segment stands for its `n_parallel` vessels: one
    /// vessel is stepped, its port response n_parallel times at the nodes.
    pub fn new(net: Network, base: &Params, dt_max: f64) -> Result<Engine, String> {
        let mut base = *base;
        base.numerics.dt_max = dt_max;
        base.numerics.picard_passes = 1;
        let vessels = net
            .segments
            .iter()
            .map(|s| {
                let p = s.vessel_params(&net, &base)?;
                Vessel::new(p).map_err(|e| format!("{}: {e}", s.label))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let p = net.nodes.keys().map(|n| (*n, 0.0)).collect();
        let signals = vec![Signals::default(); vessels.len()];
        let p_ext = net
            .segments
            .iter()
            .map(|s| Unit::Pressure.from_si(s.p_ext))
            .collect();
        Ok(Engine {
            vessels,
            signals,
            p_ext,
            in_skull: net.in_skull(),
            skull: None,
            // anoxic without flow, as a vessel's own tissue at rest
            shared_tissue: vec![
                SharedTissue {
                    po2: 0.0,
                    p_a: Signals::default().p_o2_arterial,
                };
                net.tissue.len()
            ],
            unknowns: Unknowns::new(&net),
            net,
            p,
            outlets: BTreeMap::new(),
            dt_prev: None,
            time: 0.0,
        })
    }

    /// Every segment at rest at the uniform pressure `p0` [dyn/cm²] (no flow), the
    /// Windkessels' capacitors too.
    pub fn at_rest(&mut self, p0: f64) -> Result<(), String> {
        for (k, (v, s)) in self.vessels.iter_mut().zip(&self.net.segments).enumerate() {
            let bc = Inputs {
                p_in: p0,
                p_out: p0,
                p_ext: self.p_ext[k],
                signals: self.signals[k],
                ..Inputs::default()
            };
            v.initialize(&bc).map_err(|e| format!("{}: {e}", s.label))?;
        }
        self.p.values_mut().for_each(|p| *p = p0);
        // each outlet with Z0 = ρc/A = √(ρ/(A C)) of its vessel's end at rest
        let rho = Unit::Density.from_si(self.net.rho);
        self.outlets.clear();
        let mut starlings = Vec::new();
        let mut icp0 = None;
        for (n, node) in &self.net.nodes {
            let Node::End { segment, terminal } = node else {
                continue;
            };
            let (st, seg) = (self.vessels[*segment].state(), &self.net.segments[*segment]);
            let j = if seg.to == *n { st.a.len() - 1 } else { 0 };
            // a bed of n vessels: Z0 / n
            let z0 = (rho / (st.a[j] * st.c[j])).sqrt() / seg.n_parallel;
            let label = &seg.label;
            if let Some(o) =
                Outlet::at_rest(terminal, z0, p0).map_err(|e| format!("{label}: {e}"))?
            {
                self.outlets.insert(*n, o);
            }
            if let Terminal::Starling { icp, csf, .. } = terminal {
                starlings.push((*n, csf.as_ref()));
                icp0.get_or_insert(Unit::Pressure.from_si(*icp));
            }
        }
        self.skull = icp0.map(|icp| Skull::new(&starlings, icp));
        self.apply_icp();
        self.dt_prev = None;
        self.time = 0.0;
        Ok(())
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    /// The time from now on (a caller's sum of steps, without their rounding).
    pub fn set_time(&mut self, t: f64) {
        self.time = t;
    }

    /// The last internal step's length (None at rest: the next step is BDF1).
    pub fn dt_prev(&self) -> Option<f64> {
        self.dt_prev
    }

    pub fn network(&self) -> &Network {
        &self.net
    }

    /// Segment `k`'s vessel.
    pub fn vessel(&self, k: usize) -> &Vessel {
        &self.vessels[k]
    }

    /// The pressure of node `n` [dyn/cm²].
    pub fn pressure(&self, n: u32) -> f64 {
        self.p[&n]
    }

    /// The pressure behind the Windkessel outlet at node `n` [dyn/cm²] from now on; false
    /// if `n` is not one (or the network is not at rest yet).
    pub fn set_venous(&mut self, n: u32, p: f64) -> bool {
        self.outlets.get_mut(&n).is_some_and(|o| o.set_venous(p))
    }

    /// Segment `k`'s PO₂ inputs from now on (its tissue's arterial PO₂, or the tissue PO₂
    /// its metabolic signal reads); checked by the caller ([`Signals::PO2`]).
    pub fn set_signals(&mut self, k: usize, signals: Signals) {
        self.signals[k] = signals;
        for (t, of) in self.shared_tissue.iter_mut().zip(&self.net.tissue) {
            if of.segment == k || of.readers.contains(&k) {
                t.p_a = signals.p_o2_arterial;
            }
        }
        self.apply_tissue();
    }

    /// The network's tissues (their PO₂), in its order.
    pub fn shared_tissue(&self) -> &[SharedTissue] {
        &self.shared_tissue
    }

    /// Every metabolic signal reads its tissue's PO₂ (nothing without tissues).
    fn apply_tissue(&mut self) {
        for (t, of) in self.shared_tissue.iter().zip(&self.net.tissue) {
            for &k in &of.readers {
                self.signals[k].p_o2_tissue = t.po2;
            }
        }
    }

    /// The state beside the network (an FMU state).
    pub fn state(&self) -> EngineState {
        EngineState {
            vessels: self.vessels.iter().map(|v| v.state().clone()).collect(),
            p: self.p.clone(),
            outlets: self.outlets.clone(),
            dt_prev: self.dt_prev,
            time: self.time,
            skull: self.skull.clone(),
            tissue: self.shared_tissue.clone(),
        }
    }

    /// Back to a state from [`Engine::state`] of this network; refused (the engine
    /// unchanged) if it does not fit the network: `check` says whether a vessel's state
    /// fits segment k's vessel.
    pub fn set_state(
        &mut self,
        s: &EngineState,
        check: &dyn Fn(&Vessel, &State) -> Result<(), String>,
    ) -> Result<(), String> {
        let kinds: Vec<(u32, bool)> = s
            .outlets
            .iter()
            .map(|(n, o)| (*n, matches!(o, Outlet::Windkessel { .. })))
            .collect();
        let outlets: Vec<(u32, bool)> = self
            .net
            .outlets()
            .map(|(n, _, t)| (n, !matches!(t, Terminal::Reflection { .. })))
            .collect();
        let fits = s.vessels.len() == self.vessels.len()
            && s.p.keys().eq(self.p.keys())
            && (s.outlets.is_empty() || kinds == outlets);
        if !fits {
            return Err("the FMU state does not fit this network".into());
        }
        let starlings = self.net.starling_nodes();
        let skull_fits = match &s.skull {
            None => starlings.is_empty(),
            Some(k) => k.nodes == starlings && k.admissible(),
        };
        if !skull_fits {
            return Err("the FMU state does not fit this network's skull".into());
        }
        let tissue_fits = s.tissue.len() == self.net.tissue.len()
            && s.tissue
                .iter()
                .all(|t| t.po2.is_finite() && t.p_a.is_finite() && t.po2 >= 0.0);
        if !tissue_fits {
            return Err("the FMU state does not fit this network's tissue".into());
        }
        let finite = s.p.values().all(|x| x.is_finite())
            && s.outlets.values().all(Outlet::admissible)
            && s.time.is_finite()
            && s.dt_prev.is_none_or(|d| d.is_finite() && d > 0.0);
        if !finite {
            return Err("the FMU state holds non-finite or inadmissible values".into());
        }
        for ((v, st), seg) in self.vessels.iter().zip(&s.vessels).zip(&self.net.segments) {
            check(v, st).map_err(|e| format!("{}: {e}", seg.label))?;
        }
        for (v, st) in self.vessels.iter_mut().zip(&s.vessels) {
            v.set_state(st.clone());
        }
        self.p = s.p.clone();
        self.outlets = s.outlets.clone();
        self.dt_prev = s.dt_prev;
        self.time = s.time;
        self.skull = s.skull.clone();
        self.shared_tissue = s.tissue.clone();
        // the skull's segments outside at its ICP; the outlets are restored as they were
        // saved (their collapse at the ICP their last step began with, which their
        // q_venous reads), so that the outputs read now are those read at the save
        self.apply_icp_to_segments();
        self.apply_tissue();
        Ok(())
    }

    /// One internal step of length `dt` (0 < dt ≤ dt_max) to the inlets' values at its
    /// end, `given(node)`: a flow [cm³/s] at a flow inlet, a pressure [dyn/cm²] at a
    /// pressure end. On error the engine is as before the step.
    pub fn step(&mut self, dt: f64, given: &dyn Fn(u32) -> f64) -> Result<(), String> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(format!("an internal step of {dt} s"));
        }
        self.apply_icp();
        self.join_convection(dt);
        let jumps = self.joint_jumps();
        let responses = self.responses(dt, &jumps)?;
        let p_new = self.node_pressures(&Bdf::new(dt, self.dt_prev), &responses, given)?;
        for (k, s) in self.net.segments.iter().enumerate() {
            let end = ends(s, &p_new, jumps[k], self.signals[k], self.p_ext[k]);
            if let Err(e) = self.vessels[k].step_exact(dt, &end) {
                // the failed vessel kept its state; the ones before take their steps back
                self.vessels[..k].iter_mut().for_each(Vessel::undo_step);
                return Err(format!("{} at t = {} s: {e}", s.label, self.time));
            }
        }
        let bdf = Bdf::new(dt, self.dt_prev);
        for (n, o) in self.outlets.iter_mut() {
            o.advance(p_new[n], &bdf);
        }
        self.p = p_new;
        self.dt_prev = Some(dt);
        self.time += dt;
        self.advance_skull(dt);
        for (k, of) in self.net.tissue.iter().enumerate() {
            // one backward-Euler step of its O₂ balance with the flow that perfuses it
            let q = self.flow(of.segment, self.vessels[of.segment].n_nodes() - 1);
            let t = &mut self.shared_tissue[k];
            t.po2 = of.params.step(t.po2, dt, q, t.p_a);
        }
        self.apply_tissue();
        Ok(())
    }

    /// Every segment in the skull at the ICP outside, and the Starling outlets' veins
    /// collapsing against it, forming CSF while the compartment is on (nothing without a
    /// skull).
    fn apply_icp(&mut self) {
        self.apply_icp_to_segments();
        let Some(skull) = &self.skull else { return };
        let icp = skull.icp;
        for (n, r_f) in skull.nodes.iter().zip(&skull.r_f) {
            if let Some(o) = self.outlets.get_mut(n) {
                o.set_skull(icp, skull.csf.map(|_| *r_f));
            }
        }
    }

    /// Every segment in the skull at the ICP outside.
    fn apply_icp_to_segments(&mut self) {
        let Some(icp) = self.skull.as_ref().map(|k| k.icp) else {
            return;
        };
        for (p, _) in self
            .p_ext
            .iter_mut()
            .zip(&self.in_skull)
            .filter(|(_, i)| **i)
        {
            *p = icp;
        }
    }

    /// The sinus pressure the skull's CSF is absorbed into: the first Starling outlet's.
    fn sinus_pressure(&self) -> f64 {
        self.skull
            .as_ref()
            .and_then(|s| self.outlets.get(s.nodes.first()?))
            .map_or(0.0, Outlet::venous_pressure)
    }

    /// The skull after a step of `dt`: the CSF formed at the step's end pressures and
    /// absorbed, the ICP of the new volumes.
    fn advance_skull(&mut self, dt: f64) {
        let Some(skull) = &self.skull else { return };
        let formed: f64 = skull
            .nodes
            .iter()
            .filter_map(|n| Some((self.outlets.get(n)?.csf_formation()?, self.p[n])))
            .map(|(f, p)| f.y * p + f.g)
            .sum();
        let (p_vs, v) = (self.sinus_pressure(), self.skull_blood());
        if let Some(s) = self.skull.as_mut() {
            s.advance(dt, formed, p_vs, v);
        }
    }

    /// The skull's pressure-volume law anchored at the state now (a steady state).
    fn anchor_skull(&mut self) {
        let (v, p_vs) = (self.skull_blood(), self.sinus_pressure());
        if let Some(s) = self.skull.as_mut() {
            s.anchor(v, p_vs);
        }
    }

    /// The blood in the network [cm³]: every segment's lumen (n_parallel vessels', as the
    /// vessel's `volume` output: the mean nodal area times the length), and
    /// every outlet's capacitor's charge Cc P.
    pub fn blood_volume(&self) -> f64 {
        self.lumen(|_| true)
            + self
                .outlets
                .values()
                .map(Outlet::stored_volume)
                .sum::<f64>()
    }

    /// The lumen of the segments k that `pick(k)` takes [cm³]: n_parallel vessels'
    /// each, as the vessel's `volume` output (the mean nodal area times the length).
    fn lumen(&self, pick: impl Fn(usize) -> bool) -> f64 {
        self.vessels
            .iter()
            .zip(&self.net.segments)
            .enumerate()
            .filter(|(k, _)| pick(*k))
            .map(|(_, (v, s))| mean_area(v) * v.params().geometry.length * s.n_parallel)
            .sum()
    }

    /// The blood in the skull [cm³]: the lumen of the segments in it and the Starling
    /// outlets' veins (all of a bed's network: [`Engine::blood_volume`]).
    pub fn skull_blood(&self) -> f64 {
        let Some(skull) = &self.skull else { return 0.0 };
        let veins: f64 = skull
            .nodes
            .iter()
            .filter_map(|n| self.outlets.get(n))
            .map(Outlet::stored_volume)
            .sum();
        self.lumen(|k| self.in_skull[k]) + veins
    }

    /// The skull (a network with a Starling outlet).
    pub fn skull(&self) -> Option<&Skull> {
        self.skull.as_ref()
    }

    /// The ICP fixed at `p` [dyn/cm²] from now on (the compartment off: no CSF formed or
    /// absorbed); false without a skull.
    pub fn fix_icp(&mut self, p: f64) -> bool {
        let Some(s) = self.skull.as_mut() else {
            return false;
        };
        s.csf = None;
        s.icp = p;
        s.p_ref = p;
        self.apply_icp();
        true
    }

    /// Let `dt` pass without a step (a step too short to solve: the network model's
    /// tiny steps, `models/network.rs`).
    pub fn hold(&mut self, dt: f64) {
        self.time += dt;
    }

    /// Across a joint of two vessels (one in, one out), each end's upwinded convection
    /// reaches into the other, as at an inner node of one vessel: a vessel split in
    /// series is the vessel. At a junction of three or more, or where a bed of many
    /// vessels begins, the ends stay one-sided.
    fn join_convection(&mut self, dt: f64) {
        let joint = |n: u32| self.joint(n);
        let ghosts: Vec<[Option<f64>; 2]> = self
            .net
            .segments
            .iter()
            .map(|s| {
                let before = joint(s.from).map(|(up, _)| {
                    let v = &self.vessels[up];
                    v.convective_flux(v.n_nodes() - 2, dt)
                });
                let after = joint(s.to).map(|(_, down)| self.vessels[down].convective_flux(1, dt));
                [before, after]
            })
            .collect();
        for (v, g) in self.vessels.iter_mut().zip(ghosts) {
            v.set_convection_ghosts(g);
        }
    }

    /// The node `n` if it is a joint of two vessels of as many in parallel: (the one
    /// arriving, the one leaving).
    fn joint(&self, n: u32) -> Option<(usize, usize)> {
        match self.net.nodes.get(&n) {
            Some(Node::Junction { incoming, outgoing })
                if incoming.len() == 1
                    && outgoing.len() == 1
                    && self.net.segments[incoming[0]].n_parallel
                        == self.net.segments[outgoing[0]].n_parallel =>
            {
                Some((incoming[0], outgoing[0]))
            }
            _ => None,
        }
    }

    /// Each segment's jump of static pressure from a joint's node to its inlet: with
    /// `joints: total`, ρ(u_a² − u_b²)/2 of the end velocities at the step's start (a the
    /// vessel arriving, b this one), so that P + ρu²/2 is continuous (to the step's lag);
    /// zero elsewhere. The joint's node pressure is the arriving vessel's.
    fn joint_jumps(&self) -> Vec<f64> {
        let n = self.net.segments.len();
        if self.net.joints == Joints::Static {
            return vec![0.0; n];
        }
        let rho = Unit::Density.from_si(self.net.rho);
        let speed = |k: usize, j: usize| {
            let st = self.vessels[k].state();
            st.q[j] / st.a[j]
        };
        self.net
            .segments
            .iter()
            .enumerate()
            .map(|(k, s)| match self.joint(s.from) {
                Some((up, _)) => {
                    let (u_a, u_b) = (speed(up, self.vessels[up].n_nodes() - 1), speed(k, 0));
                    0.5 * rho * (u_a * u_a - u_b * u_b)
                }
                None => 0.0,
            })
            .collect()
    }

    fn responses(&mut self, dt: f64, jumps: &[f64]) -> Result<Vec<PortResponse>, String> {
        let p = &self.p;
        self.vessels
            .iter_mut()
            .zip(&self.net.segments)
            .zip(self.signals.iter().zip(&self.p_ext))
            .zip(jumps)
            .map(|(((v, s), (signals, p_ext)), &jump)| {
                let bc = ends(s, p, jump, *signals, *p_ext);
                let mut r = v
                    .port_response(dt, &bc)
                    .map_err(|e| format!("{}: {e}", s.label))?;
                // n_parallel vessels: n times one's flows
                r.y.iter_mut().flatten().for_each(|y| *y *= s.n_parallel);
                r.g.iter_mut().for_each(|g| *g *= s.n_parallel);
                // its inlet at the node's pressure + the jump: the jump's flows are constant
                r.g[0] += r.y[0][0] * jump;
                r.g[1] += r.y[1][0] * jump;
                Ok(r)
            })
            .collect()
    }

    /// The node pressures at the step's end, from the responses `r` of the segments.
    fn node_pressures(
        &self,
        bdf: &Bdf,
        r: &[PortResponse],
        given: &dyn Fn(u32) -> f64,
    ) -> Result<BTreeMap<u32, f64>, String> {
        let x = self
            .node_system(bdf, r, given)
            .solve()?
            .ok_or_else(|| format!("the node pressures at t = {} s are singular", self.time))?;
        self.with_given(&x, given)
    }

    /// The node pressures' system: one row per node whose pressure is not given (a
    /// junction's mass balance, a flow inlet's flow, an outlet's terminal).
    fn node_system(&self, bdf: &Bdf, r: &[PortResponse], given: &dyn Fn(u32) -> f64) -> System<'_> {
        let index = &self.unknowns.index;
        let mut sys = self.unknowns.pattern.system();
        // a term c · p(node) of row `row`: into the matrix, or, given, into the rhs
        let add = |sys: &mut System, row: usize, node: u32, c: f64| match index.get(&node) {
            Some(&i) => sys.add(row, i, c),
            None => sys.add_rhs(row, -c * given(node)),
        };
        let segs = &self.net.segments;
        for (&n, node) in &self.net.nodes {
            let Some(&row) = index.get(&n) else { continue };
            match node {
                // Σ q_out of the vessels arriving − Σ q_in of those leaving = 0
                Node::Junction { incoming, outgoing } => {
                    for &k in incoming {
                        let ([_, [y10, y11]], g) = (r[k].y, r[k].g);
                        add(&mut sys, row, segs[k].from, y10);
                        add(&mut sys, row, segs[k].to, y11);
                        sys.add_rhs(row, -g[1]);
                    }
                    for &k in outgoing {
                        let ([[y00, y01], _], g) = (r[k].y, r[k].g);
                        add(&mut sys, row, segs[k].from, -y00);
                        add(&mut sys, row, segs[k].to, -y01);
                        sys.add_rhs(row, g[0]);
                    }
                }
                Node::End {
                    segment: k,
                    terminal: Terminal::Flow { .. },
                } => {
                    let ([[y00, y01], _], g) = (r[*k].y, r[*k].g);
                    add(&mut sys, row, segs[*k].from, y00);
                    add(&mut sys, row, segs[*k].to, y01);
                    sys.add_rhs(row, given(n) - g[0]);
                }
                Node::End { segment: k, .. } => {
                    let t = self.outlets[&n].response(bdf);
                    // q_out of the vessel = the terminal's flow y p + g
                    let ([_, [y10, y11]], g) = (r[*k].y, r[*k].g);
                    add(&mut sys, row, segs[*k].from, y10);
                    add(&mut sys, row, segs[*k].to, y11 - t.y);
                    sys.add_rhs(row, t.g - g[1]);
                }
            }
        }
        sys
    }

    /// Every node's pressure: the unknowns' `x`, the others given.
    fn with_given(
        &self,
        x: &[f64],
        given: &dyn Fn(u32) -> f64,
    ) -> Result<BTreeMap<u32, f64>, String> {
        let index = &self.unknowns.index;
        let mut p = BTreeMap::new();
        for &n in self.net.nodes.keys() {
            // an unknown solved for, or a pressure given
            let v = index.get(&n).map_or_else(|| given(n), |&i| x[i]);
            if !v.is_finite() {
                return Err(format!(
                    "node {n}: pressure not finite at t = {} s",
                    self.time
                ));
            }
            p.insert(n, v);
        }
        Ok(p)
    }

    /// From rest ([`Engine::at_rest`]) to the steady state of the inlets' values
    /// `given(node)` (as [`Engine::step`]'s) and the outlets' venous pressures: Newton's
    /// method on the node pressures, each segment at its own steady state between its end
    /// pressures (`Vessel::initialize`, the tone and tissue at theirs), its steady flow
    /// linearised in those pressures by differences; the junctions' rows are the step's,
    /// the outlets' their resistances. The iterations it took, or why it failed (the
    /// engine then part way: the caller builds it again, as the network model does).
    pub fn steady(&mut self, given: &dyn Fn(u32) -> f64) -> Result<usize, String> {
        if self.net.tissue.is_empty() {
            return self.steady_skull(given, false, STEADY_BUDGET);
        }
        // with tissues: the PO₂s at which each tissue is steady for its bed's flow at
        // those PO₂s (the secant method on each, side by side; each evaluation the
        // skull's steady state, warm)
        let p_a: Vec<f64> = self.shared_tissue.iter().map(|t| t.p_a).collect();
        let mut total = 0;
        let mut g = |e: &mut Engine, po2: &[f64], warm: bool| -> Result<Vec<f64>, String> {
            for (t, x) in e.shared_tissue.iter_mut().zip(po2) {
                t.po2 = *x;
            }
            e.apply_tissue();
            total += e.steady_skull(given, warm, STEADY_BUDGET.saturating_sub(total))?;
            Ok(e.net
                .tissue
                .iter()
                .zip(po2.iter().zip(&p_a))
                .map(|(of, (x, p_a))| {
                    let q = e.flow(of.segment, e.vessels[of.segment].n_nodes() - 1);
                    of.params.steady(q, *p_a) - x
                })
                .collect())
        };
        let tol = 1e-10
            * p_a
                .iter()
                .fold(Unit::Pressure.from_si(1e3), |m, x| m.max(*x));
        Engine::secant(self, &p_a, tol, false, "the tissue PO2", &mut g)?;
        Ok(total)
    }

    /// The fixed point x = x + g(x) of `g(engine, x, warm)` by the secant method from
    /// `x0` (its first step the fixed-point step; x kept ≥ 0), each component by its own
    /// secant (the components weakly coupled: a network's tissues, each its bed's), to
    /// |g| ≤ `tol` in every one; the first evaluation warm if `warm`, the others warm.
    /// The engine is left at the last evaluation's state; `what` names x in the error.
    fn secant(
        &mut self,
        x0: &[f64],
        tol: f64,
        warm: bool,
        what: &str,
        g: &mut Residual<'_>,
    ) -> Result<Vec<f64>, String> {
        const MAX_ITER: usize = 40;
        let mut x0 = x0.to_vec();
        let mut g0 = g(self, &x0, warm)?;
        let mut x1: Vec<f64> = x0.iter().zip(&g0).map(|(x, g)| (x + g).max(0.0)).collect();
        for _ in 0..MAX_ITER {
            let g1 = g(self, &x1, true)?;
            if g1.iter().all(|g| g.abs() <= tol) {
                return Ok(x1);
            }
            let x2: Vec<f64> = (0..x1.len())
                .map(|i| {
                    let next = if g1[i] != g0[i] {
                        x1[i] - g1[i] * (x1[i] - x0[i]) / (g1[i] - g0[i])
                    } else {
                        x1[i] + g1[i]
                    };
                    next.max(0.0)
                })
                .collect();
            (x0, g0, x1) = (x1, g1, x2);
        }
        Err(format!(
            "no steady state of {what} within {MAX_ITER} secant steps"
        ))
    }

    /// [`Engine::steady`] at the tissue PO₂ as it is: with the intracranial compartment,
    /// the ICP of the CSF balance too; from the node pressures now if `warm`; in at most
    /// `left` Newton iterations of the network.
    fn steady_skull(
        &mut self,
        given: &dyn Fn(u32) -> f64,
        warm: bool,
        left: usize,
    ) -> Result<usize, String> {
        let Some(nodes) = self
            .skull
            .as_ref()
            .filter(|s| s.csf.is_some())
            .map(|s| s.nodes.clone())
        else {
            let n = self.steady_network(given, warm, left)?;
            self.anchor_skull();
            return Ok(n);
        };
        // with the intracranial compartment: the ICP at which the CSF formed at the
        // capillaries' steady pressures is absorbed, by the secant method on f(ICP) =
        // steady ICP of the capillary pressures − ICP, each evaluation the network's
        // steady state from the last one's
        let mut total = 0;
        let mut f = |e: &mut Engine, icp: &[f64], warm: bool| -> Result<Vec<f64>, String> {
            e.skull.as_mut().expect("a skull").icp = icp[0];
            e.apply_icp();
            total += e.steady_network(given, warm, left.saturating_sub(total))?;
            let p_c: Vec<f64> = nodes.iter().map(|n| e.p[n]).collect();
            let p_vs = e.sinus_pressure();
            Ok(vec![
                e.skull.as_ref().expect("a skull").steady_icp(&p_c, p_vs) - icp[0],
            ])
        };
        let tol = 1e-11 * Unit::Pressure.from_si(1e4);
        let x0 = self.skull.as_ref().expect("a skull").icp;
        Engine::secant(self, &[x0], tol, warm, "the ICP (the CSF balance)", &mut f)?;
        self.anchor_skull();
        Ok(total)
    }

    /// [`Engine::steady`] at the ICP as it is, from the node pressures now if `warm`
    /// (a steady state nearby), else from rest; in at most `left` Newton iterations.
    fn steady_network(
        &mut self,
        given: &dyn Fn(u32) -> f64,
        warm: bool,
        left: usize,
    ) -> Result<usize, String> {
        let scale = self
            .net
            .nodes
            .iter()
            .map(|(n, node)| match node {
                Node::End {
                    terminal: Terminal::Pressure { .. },
                    ..
                } => given(*n).abs(),
                Node::End { .. } => self.outlets.get(n).map_or(0.0, |o| o.back_pressure().abs()),
                Node::Junction { .. } => 0.0,
            })
            .fold(Unit::Pressure.from_si(1e3), f64::max);
        let mut p = if warm {
            self.p.clone()
        } else {
            // the first guess: every segment a Poiseuille resistance at its rest area
            let first: Vec<PortResponse> = self
                .vessels
                .iter()
                .zip(&self.net.segments)
                .map(|(v, s)| {
                    let (a, mu) = (mean_area(v), v.params().blood.mu);
                    // R = 8 μ L π / A² for one vessel, n in parallel
                    let g = s.n_parallel * a * a
                        / (8.0 * std::f64::consts::PI * mu * v.params().geometry.length);
                    PortResponse {
                        y: [[g, -g], [g, -g]],
                        g: [0.0, 0.0],
                    }
                })
                .collect();
            self.node_pressures(&Bdf::steady(), &first, given)?
        };
        const MAX_ITER: usize = 40;
        // the most a Newton step may move a node: a tenth of the scale, doubled after each
        // step that made progress (the next step shorter), halved back after one that did
        // not, so that a long way (an outer iteration's new ICP or tissue) is walked in a
        // few steps, not in steps of a tenth
        let mut reach = 0.1 * scale;
        let mut last_step = 0.0;
        for iter in 1..=MAX_ITER {
            if iter > left {
                return Err(format!(
                    "no steady state within {STEADY_BUDGET} Newton iterations of the network in all (with the tissues' and the ICP's outer iterations)"
                ));
            }
            let r = self.steady_responses(&p, 1e-6 * scale)?;
            let next = self.node_pressures(&Bdf::steady(), &r, given)?;
            let step = next
                .iter()
                .map(|(n, x)| (x - p[n]).abs())
                .fold(0.0, f64::max);
            if iter > 1 {
                reach = if step < last_step {
                    (2.0 * reach).min(10.0 * scale)
                } else {
                    (0.5 * reach).max(0.1 * scale)
                };
            }
            last_step = step;
            let damp = (reach / step).min(1.0);
            for (n, x) in next {
                let old = p[&n];
                p.insert(n, old + damp * (x - old));
            }
            if step <= 1e-10 * scale {
                self.settle(&p)?;
                return Ok(iter);
            }
        }
        Err(format!(
            "no steady state of the network within {MAX_ITER} Newton iterations"
        ))
    }

    /// Each segment's steady flow at the node pressures `p`, linearised in its end
    /// pressures by differences of `dp` (n_parallel vessels' flows).
    fn steady_responses(
        &mut self,
        p: &BTreeMap<u32, f64>,
        dp: f64,
    ) -> Result<Vec<PortResponse>, String> {
        let mut out = Vec::with_capacity(self.vessels.len());
        for ((v, s), (signals, p_ext)) in self
            .vessels
            .iter_mut()
            .zip(&self.net.segments)
            .zip(self.signals.iter().zip(&self.p_ext))
        {
            let mut q = |p_in: f64, p_out: f64| -> Result<f64, String> {
                let bc = Inputs {
                    p_in,
                    p_out,
                    p_ext: *p_ext,
                    signals: *signals,
                    ..Inputs::default()
                };
                v.initialize(&bc).map_err(|e| format!("{}: {e}", s.label))?;
                Ok(v.state().q[0] * s.n_parallel)
            };
            let (a, b) = (p[&s.from], p[&s.to]);
            let q0 = q(a, b)?;
            let dq_in = (q(a + dp, b)? - q0) / dp;
            let dq_out = (q(a, b + dp)? - q0) / dp;
            let y = [[dq_in, dq_out], [dq_in, dq_out]];
            let g = q0 - dq_in * a - dq_out * b;
            out.push(PortResponse { y, g: [g, g] });
        }
        Ok(out)
    }

    /// The network at the steady node pressures `p`: each segment at its steady state
    /// between them, each outlet's capacitor at its steady pressure.
    fn settle(&mut self, p: &BTreeMap<u32, f64>) -> Result<(), String> {
        for ((v, s), (signals, p_ext)) in self
            .vessels
            .iter_mut()
            .zip(&self.net.segments)
            .zip(self.signals.iter().zip(&self.p_ext))
        {
            // the steady state keeps the static pressure at joints (model card §4)
            let bc = ends(s, p, 0.0, *signals, *p_ext);
            v.initialize(&bc).map_err(|e| format!("{}: {e}", s.label))?;
        }
        let steady = Bdf::steady();
        for (n, o) in self.outlets.iter_mut() {
            // twice: both of the capacitor's history values at its steady pressure
            o.advance(p[n], &steady);
            o.advance(p[n], &steady);
        }
        self.p = p.clone();
        self.dt_prev = None;
        Ok(())
    }

    /// The outlet at node `n` ([`Outlet`]), if there is one (and the network is at rest
    /// or further).
    pub fn outlet(&self, n: u32) -> Option<&Outlet> {
        self.outlets.get(&n)
    }

    /// The flow of segment `k` at its node `j` [cm³/s]: all n_parallel vessels'.
    pub fn flow(&self, k: usize, j: usize) -> f64 {
        self.vessels[k].state().q[j] * self.net.segments[k].n_parallel
    }

    /// The node pressures' system's stored entries (fill included): the memory its
    /// solve takes, as many as the network's nodes and joints in a tree.
    pub fn node_system_entries(&self) -> usize {
        self.unknowns.pattern.entries()
    }

    /// The largest mass imbalance of a junction after the last step [cm³/s]:
    /// |Σ q_out of the vessels arriving − Σ q_in of those leaving|.
    pub fn junction_imbalance(&self) -> f64 {
        let q_in = |k: usize| self.flow(k, 0);
        let q_out = |k: usize| self.flow(k, self.vessels[k].n_nodes() - 1);
        self.net
            .nodes
            .values()
            .filter_map(|node| match node {
                Node::Junction { incoming, outgoing } => {
                    let arriving: f64 = incoming.iter().map(|&k| q_out(k)).sum();
                    let leaving: f64 = outgoing.iter().map(|&k| q_in(k)).sum();
                    Some((arriving - leaving).abs())
                }
                Node::End { .. } => None,
            })
            .fold(0.0, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sparse node solve gives the dense LU's pressures at every step of the circle of
    /// Willis (a network with loops, so with fill) pulsing from rest.
    #[test]
    fn the_sparse_node_solve_is_the_dense_lu_on_the_circle_of_willis() {
        let text = include_str!("../../networks/circle_of_willis.yaml");
        let net = Network::parse(text).unwrap();
        let dt = 1e-4;
        let mut e = Engine::new(net, &Params::default(), dt).unwrap();
        e.at_rest(Unit::Pressure.from_si(10_666.0)).unwrap();
        let mut worst = 0.0f64;
        for k in 0..300 {
            let t = (k + 1) as f64 * dt;
            let given = |_| 5.0 * (1.0 + (std::f64::consts::TAU * t).sin());
            e.apply_icp();
            e.join_convection(dt);
            let r = e.responses(dt, &e.joint_jumps()).unwrap();
            let bdf = Bdf::new(dt, e.dt_prev);
            let sparse = e.node_system(&bdf, &r, &given).solve().unwrap().unwrap();
            let dense = e.node_system(&bdf, &r, &given).solve_dense().unwrap();
            let scale = dense.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for (a, b) in sparse.iter().zip(&dense) {
                worst = worst.max((a - b).abs() / scale);
            }
            // the step as the engine takes it (the responses again, in the vessels' own
            // workspaces: they leave the states as they were)
            e.step(dt, &given).unwrap();
        }
        // a few rounding errors of the largest pressure (5·10⁻¹⁶ measured)
        assert!(
            worst <= 1e-14,
            "largest difference {worst:e} of the largest pressure"
        );
    }
}
