//! The vessel: cell signalling + chemo-mechanics + wall + 1D flow (+ Windkessel) coupled
//! as model card §5.
//!
//! Per time step: (1) advance the cell signalling with the driving pressure (exact
//! exponential update, [`signalling::step`]); (2) assemble and solve the fluid with A, C_A
//! linearised about the latest iterate (step n for the first pass); (3) at every node solve
//! the wall area and the filament sliding ū together for the new pressure (backward Euler,
//! β kept: the wall's Newton on r_i with [`BeActive`]); (4) C_A = dA/dP at frozen ū
//! ([`FrozenActive`]). Steps (2)-(4) are repeated for `picard_passes` passes.
//!
//! **Driving pressure (decision):** the tone sees the *transmural* pressure P − p_ext (the
//! pressure the wall carries and the SMCs sense through stretch); with p_ext = 0, as in every
//! thesis run, this is the absolute pressure. [`ToneMode::Inlet`] (default, ch. 5.1): one
//! signalling state driven by p_in − p_ext (the step-end boundary value).
//! [`ToneMode::Nodewise`]: one per node, driven by the node's pressure of the previous step
//! (the Dirichlet end values at the ends), a lag of one step against τ = 1 s.
//!
//! With `active = false` the wall is exactly the passive one (the signalling still runs and
//! is reported; n_AMp, k_pSE and the active stress are 0). The steady state
//! ([`Vessel::initialize`]) takes the signalling steady state and, at every node, the stable
//! steady root of the coupled wall + sliding problem (`docs/model-card-active.md` §4a).

use crate::bounds::Range;
use crate::chemomech::{self, ActiveInputs, SlidingState};
use crate::fluid::{Bdf, ElementFlow, NodalTerms, NodeHist, NodeLin, Segment};
use crate::params::{ParamError, Params, ToneMode};
use crate::signalling::{self, Interventions};
use crate::tridiag;
use crate::units::MMHG;
use crate::wall::{LinearWall, Passive, Wall, WallError, WallState};
use crate::windkessel::WkHistory;
use terminal::{Rows, Terminal};

mod adaptive;
mod outputs;
mod port;
mod state;
mod steady;
pub mod terminal;
mod transient;

pub use adaptive::{StepStats, MIN_DT};
pub use outputs::Outputs;
pub use port::PortResponse;
pub use state::{Inputs, Signals, State};
use transient::Before;
pub use transient::{tiny_after, SHORT_RATIO, TINY_RATIO};

pub use steady::{MAX_CONTINUATION_SUBSTEPS, MAX_STEADY_ITERATIONS, STEADY_EVALUATIONS_PER_NODE};

/// Why a vessel could not be built, initialised or stepped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VesselError {
    #[error(transparent)]
    Param(#[from] ParamError),
    #[error("input `{name}` = {value:.6e} Pa is invalid: {reason}")]
    Input {
        name: &'static str,
        value: f64,
        reason: &'static str,
    },
    #[error("wall at node {node}: {source}")]
    Wall { node: usize, source: WallError },
    #[error("the flow system is singular or not finite ({})", if dt.is_finite() { format!("time step {dt} s") } else { "steady solve".to_string() })]
    Singular { dt: f64 },
    #[error("steady state did not converge in {0} iterations")]
    SteadyState(usize),
    #[error("steady state did not converge within its work budget ({evaluations} wall evaluations in {iterations} iterations)")]
    SteadyWork { evaluations: u64, iterations: usize },
    #[error("the steady state by continuation in time would need more than {max} internal steps of dt_max = {dt_max} s: use a larger dt_max")]
    ContinuationBudget { dt_max: f64, max: u64 },
    #[error("flow limitation at node {node}: the flow speed is {index:.3} times the wave speed; the 1D model holds for subcritical flow only (reduce the pressure drop)")]
    Supercritical { node: usize, index: f64 },
    #[error("no steady state found for the initial inputs (direct solve: {direct}; continuation in time: {continuation})")]
    Initialisation {
        direct: String,
        continuation: String,
    },
    #[error("time step {0} s is invalid: must be finite and > 0")]
    Step(f64),
    #[error("a step of {h} s needs {substeps:e} internal steps of dt_max = {dt_max} s, more than the {max:e} one call may take: use shorter steps or a larger dt_max")]
    TooManySubsteps {
        h: f64,
        dt_max: f64,
        substeps: f64,
        max: f64,
    },
    #[error("the error-controlled steps reached t + {reached:e} s of the step of {h:e} s in {attempts} internal steps ({rejected} of them rejected), the most one call may take: use shorter steps or a looser tolerance")]
    TooManyAttempts {
        h: f64,
        reached: f64,
        attempts: u64,
        rejected: u64,
    },
    #[error("the error-controlled internal step shrank to {dt:e} s, below the smallest of {min:e} s, at t + {reached:e} s of the step of {h:e} s, after {rejected} rejected steps; the last failed with: {reason}")]
    StepCollapsed {
        h: f64,
        reached: f64,
        dt: f64,
        min: f64,
        rejected: u64,
        reason: String,
    },
    #[error("no port response: {0}")]
    Ports(&'static str),
    #[error("active wall at node {node}: {reason}")]
    Active { node: usize, reason: String },
}

/// Most internal steps one [`Vessel::step`] may take (h / dt_max): the bound of a step's
/// work. 10⁶ steps are 500 s of model time at the default dt_max, about 16 s of CPU for
/// the default active vessel.
pub const MAX_SUBSTEPS: f64 = 1e6;

/// Initial sliding ū of the steady-state solve and of nodes without active stress
/// (ch. 4.2.2: ū = 10⁻³), the rest sliding of the relaxed lattice.
pub const U_INITIAL: f64 = crate::chemomech::U_REST;

/// The buffers of one linear solve ([`Vessel::solve_pass`]): the nodal terms and element
/// relations, the tridiagonal system, and the nodal P and Q it gives (kept between steps,
/// so that a step allocates nothing once they have grown).
#[derive(Debug, Clone, Default)]
struct Pass {
    nodal: Vec<NodalTerms>,
    flows: Vec<ElementFlow>,
    sub: Vec<f64>,
    diag: Vec<f64>,
    sup: Vec<f64>,
    rhs: Vec<f64>,
    p: Vec<f64>,
    q: Vec<f64>,
    /// The interior's response to a unit inlet or outlet pressure (a port response).
    unit_in: Vec<f64>,
    unit_out: Vec<f64>,
}

/// One self-regulated vessel.
#[derive(Debug, Clone)]
pub struct Vessel {
    params: Params,
    /// What closes the outlet: its given pressure, or the Windkessel as one of the
    /// n_parallel vessels sees it.
    outlet: Terminal,
    wall: Wall,
    /// A linear-elastic wall in place of the HGO one (passive: network segments).
    linear: Option<LinearWall>,
    seg: Segment,
    state: State,
    /// The state before the current step (restored if it fails); kept to reuse its memory.
    backup: State,
    /// The signalling network with its constants, and its decays over the last step length.
    net: signalling::Network,
    decays: signalling::Decays,
    /// The buffers of the internal steps, boxed so that a step takes them out of the
    /// vessel by moving a pointer ([`Vessel::take_work`]; None before the first).
    work: Option<Box<transient::Workspace>>,
}

/// A step of length `h` (finite, > 0) whose inputs are admissible at both ends (the
/// arguments of [`Vessel::step`] and [`Vessel::step_adaptive`]).
fn check_step(h: f64, start: &Inputs, rate: &Inputs) -> Result<(), VesselError> {
    if !h.is_finite() || h <= 0.0 {
        return Err(VesselError::Step(h));
    }
    start.validate()?;
    start.advanced(rate, h).validate()
}

impl Vessel {
    /// A vessel with validated `params`, at rest (zero pressure) until initialised.
    pub fn new(params: Params) -> Result<Vessel, VesselError> {
        params.validate()?;
        let n = params.numerics.n_elements as usize;
        // a linear-elastic segment's wall is its `linear` law: the HGO wall untabulated
        let wall = match params.linear_wall {
            Some(_) => {
                Wall::untabulated(&params.geometry, &params.material, params.numerics.rule())
            }
            None => Wall::new(&params.geometry, &params.material, params.numerics.rule()),
        };
        let seg = Segment {
            n_elements: n,
            dz: params.geometry.length / n as f64,
            rho: params.blood.rho,
            viscosity: params.blood.viscosity(),
            friction: params.numerics.friction,
            ghosts: [None, None],
        };
        let net = signalling::Network::new(&params.signalling);
        let linear = params.linear_wall.map(|l| LinearWall::new(&l, n));
        // every node's wall at zero transmural pressure
        let rests: Vec<WallState> = match &linear {
            Some(l) => (0..=n)
                .map(|j| {
                    l.state(j, 0.0)
                        .map_err(|source| VesselError::Wall { node: j, source })
                })
                .collect::<Result<_, _>>()?,
            None => {
                let rest = wall
                    .solve(0.0, params.geometry.r_inner_lf(), &Passive)
                    .map_err(|source| VesselError::Wall { node: 0, source })?;
                vec![rest; n + 1]
            }
        };
        let nodes = |v: f64| vec![v; n + 1];
        let of = |f: fn(&WallState) -> f64| rests.iter().map(f).collect::<Vec<f64>>();
        let state = State {
            time: 0.0,
            p: nodes(0.0),
            q: nodes(0.0),
            a: of(WallState::area),
            c: of(WallState::compliance),
            r_inner: of(|w| w.r_inner),
            r_outer: of(|w| w.r_outer),
            p_ext: 0.0,
            a_prev: of(WallState::area),
            q_prev: nodes(0.0),
            dt_prev: None,
            dt_next: None,
            p_z: 0.0,
            wk: WkHistory::default(),
            inputs: Inputs {
                p_in: 0.0,
                p_out: 0.0,
                p_venous: 0.0,
                p_ext: 0.0,
                interventions: Interventions::default(),
                signals: Signals::default(),
            },
            po2: 0.0,
            met_a: 0.0,
            xi: vec![
                net.steady_state(0.0, Interventions::default());
                match params.tone_mode {
                    ToneMode::Inlet => 1,
                    ToneMode::Nodewise => n + 1,
                }
            ],
            sliding: rests
                .iter()
                .map(|w| SlidingState::at_rest(U_INITIAL, w.lambda_mid))
                .collect(),
            a_rate: nodes(0.0),
            merged: 0.0,
        };
        Ok(Vessel {
            params,
            outlet: Terminal::outlet(&params.windkessel, params.n_parallel),
            wall,
            linear,
            seg,
            backup: state.clone(),
            state,
            decays: net.decays(params.numerics.dt_max),
            net,
            work: None,
        })
    }

    pub fn params(&self) -> &Params {
        &self.params
    }

    pub fn state(&self) -> &State {
        &self.state
    }

    /// Replace the state (FMU state restore). The caller guarantees it came from a vessel
    /// with the same parameters.
    pub fn set_state(&mut self, state: State) {
        self.state = state;
    }

    pub fn time(&self) -> f64 {
        self.state.time
    }

    /// Number of nodes (elements + 1).
    pub fn n_nodes(&self) -> usize {
        self.seg.n_elements + 1
    }

    /// Q²/A at node `node` in the next step's first linearisation (of length `dt`): what
    /// a segment joined to this one in a network sees across the joint.
    pub fn convective_flux(&self, node: usize, dt: f64) -> f64 {
        let q = self.state.q[node];
        q * q / self.predicted_area(node, dt)
    }

    /// The convective fluxes just beyond the inlet and the outlet when the vessel
    /// continues others across joints of a network (None: a boundary, as for the single
    /// vessel).
    pub fn set_convection_ghosts(&mut self, ghosts: [Option<f64>; 2]) {
        self.seg.ghosts = ghosts;
    }

    /// Wall state at one node for transmural pressure `p` (warm-started at `guess`).
    fn solve_wall(&self, node: usize, p: f64, guess: f64) -> Result<WallState, VesselError> {
        match &self.linear {
            Some(l) => l.state(node, p),
            None => self.wall.solve(p, guess, &Passive),
        }
        .map_err(|source| VesselError::Wall { node, source })
    }

    /// Chemo-mechanical inputs of a signalling state (none with `active = false`).
    fn active_inputs(&self, xi: &signalling::State) -> ActiveInputs {
        if self.params.active {
            ActiveInputs::from_signalling(
                &self.params.chemo,
                xi[signalling::PLC20],
                xi[signalling::GACTIN],
            )
        } else {
            ActiveInputs::passive()
        }
    }

    /// Entry of node `j` in a per-signalling-state list (the only one in inlet mode).
    fn xi_at<T>(xi: &[T], j: usize) -> &T {
        if xi.len() == 1 {
            &xi[0]
        } else {
            &xi[j]
        }
    }

    /// Solve the linear pressure system for one pass into `pass` (nodal P, Q); returns P_Z.
    fn solve_pass(
        &self,
        bdf: &Bdf,
        lin: &[NodeLin],
        hist: &[NodeHist],
        bc: &Inputs,
        pass: &mut Pass,
    ) -> Result<f64, VesselError> {
        let n = self.seg.n_elements;
        let Pass {
            nodal,
            flows,
            sub,
            diag,
            sup,
            rhs,
            p,
            q,
            ..
        } = pass;
        self.seg.element_flows(bdf, lin, hist, nodal, flows);
        let outlet = self.outlet;
        let nu = outlet.unknowns(n);
        for v in [&mut *sub, &mut *diag, &mut *sup, &mut *rhs] {
            v.clear();
            v.resize(nu, 0.0);
        }
        // internal nodes j = 1..n−1: Q2 of element j−1 arriving = Q1 of element j leaving
        for j in 1..n {
            let (l, r) = (&flows[j - 1], &flows[j]);
            let i = j - 1;
            diag[i] = l.a22 - r.a11;
            rhs[i] = r.g1 - l.g2;
            if j == 1 {
                rhs[i] -= l.a21 * bc.p_in;
            } else {
                sub[i] = l.a21;
            }
            match outlet.pressure(bc).filter(|_| j + 1 == n) {
                Some(p_out) => rhs[i] += r.a12 * p_out,
                None => sup[i] = -r.a12,
            }
        }
        let rows = Rows {
            sub,
            diag,
            sup,
            rhs,
        };
        outlet.write_rows(&flows[n - 1], n, bdf, &self.state.wk, bc, rows);
        if nu > 0 {
            tridiag::solve(sub, diag, sup, rhs).ok_or(VesselError::Singular {
                dt: 1.0 / bdf.inv_dt,
            })?;
        }
        p.clear();
        p.push(bc.p_in);
        p.extend_from_slice(&rhs[..n - 1]);
        let (p_outlet, p_z) = outlet.solved(rhs, n, bc);
        p.push(p_outlet);
        q.clear();
        q.resize(n + 1, 0.0);
        q[0] = flows[0].q1(p[0], p[1]);
        for j in 1..n {
            q[j] = 0.5 * (flows[j - 1].q2(p[j - 1], p[j]) + flows[j].q1(p[j], p[j + 1]));
        }
        q[n] = flows[n - 1].q2(p[n - 1], p[n]);
        if p.iter().chain(q.iter()).any(|v| !v.is_finite()) || !p_z.is_finite() {
            return Err(VesselError::Singular {
                dt: 1.0 / bdf.inv_dt,
            });
        }
        Ok(p_z)
    }

    /// Wall solves at every node for pressures `p` under external pressure `p_ext`.
    fn solve_walls(
        &self,
        p: &[f64],
        p_ext: f64,
        guess: &[f64],
    ) -> Result<Vec<WallState>, VesselError> {
        p.iter()
            .zip(guess)
            .enumerate()
            .map(|(j, (&pj, &g))| self.solve_wall(j, pj - p_ext, g))
            .collect()
    }

    /// Coefficients for the next pass: A, C_A of the walls at pressures `p`, flows `q`.
    fn linearisation(p: &[f64], q: &[f64], walls: &[WallState]) -> Vec<NodeLin> {
        let mut lin = Vec::with_capacity(walls.len());
        Self::linearisation_into(p, q, walls, &mut lin);
        lin
    }

    /// [`Vessel::linearisation`] into `lin`.
    fn linearisation_into(p: &[f64], q: &[f64], walls: &[WallState], lin: &mut Vec<NodeLin>) {
        lin.clear();
        lin.extend(
            walls
                .iter()
                .zip(p.iter().zip(q))
                .map(|(w, (&p, &q))| NodeLin {
                    a: w.area(),
                    c: w.compliance(),
                    q,
                    p,
                }),
        );
    }

    /// The 1D model holds for subcritical flow only: the speed index u/c, with the wave
    /// speed c = √(A/(ρ C_A)), must stay below 1 at every node. Beyond it a compliant tube
    /// chokes (flow limitation), which the model cannot represent.
    fn check_subcritical(&self) -> Result<(), VesselError> {
        let st = &self.state;
        self.check_subcritical_of((0..st.a.len()).map(|j| (st.a[j], st.c[j], st.q[j])))
    }

    /// [`Vessel::check_subcritical`] of the nodes' (A, C_A, Q).
    fn check_subcritical_of(
        &self,
        nodes: impl Iterator<Item = (f64, f64, f64)>,
    ) -> Result<(), VesselError> {
        for (node, (a, c_a, q)) in nodes.enumerate() {
            let c = (a / (self.params.blood.rho * c_a)).sqrt();
            let index = (q / a).abs() / c;
            if index.is_nan() || index >= 1.0 {
                return Err(VesselError::Supercritical { node, index });
            }
        }
        Ok(())
    }

    /// Number of internal steps of a step of length `h` (> 0): ⌈h / dt_max⌉, at most
    /// [`MAX_SUBSTEPS`].
    pub fn substeps(&self, h: f64) -> Result<f64, VesselError> {
        let dt_max = self.params.numerics.dt_max;
        let k = (h / dt_max * (1.0 - 1e-12)).ceil().max(1.0);
        if k.is_finite() && k <= MAX_SUBSTEPS {
            Ok(k)
        } else {
            Err(VesselError::TooManySubsteps {
                h,
                dt_max,
                substeps: k,
                max: MAX_SUBSTEPS,
            })
        }
    }

    /// Advance by `h`, in equal sub-steps of at most dt_max, with boundary pressures
    /// `start + rate·(t − t_start)` (first-order input interpolation). A step much shorter
    /// than the last (a master's step to an event, or its last one) is short or tiny and
    /// merged into the history (`transient.rs`); after a regular short step the sub-steps
    /// first grow by at most [`MAX_STEP_RATIO`] each, so that variable-step BDF2 stays
    /// zero-stable. On error the state is left as before the call.
    /// Take back the last successful [`Vessel::step`] (its state from before it, which the
    /// step kept): a network undoes its vessels' steps when a later one fails.
    pub fn undo_step(&mut self) {
        std::mem::swap(&mut self.state, &mut self.backup);
    }

    /// One regular internal step of length `dt` (never merged, whatever the step before
    /// it) to the boundary pressures `end`: a network's step, whose end flows its port
    /// response predicted ([`Vessel::port_response`]). On error the state is as before;
    /// [`Vessel::undo_step`] takes a successful one back.
    pub fn step_exact(&mut self, dt: f64, end: &Inputs) -> Result<(), VesselError> {
        check_step(dt, end, &end.rate_towards(end, 1.0))?;
        self.substep(dt, end, false, Before::Keep)
    }

    pub fn step(&mut self, h: f64, start: &Inputs, rate: &Inputs) -> Result<(), VesselError> {
        check_step(h, start, rate)?;
        self.substeps(h)?;
        let t0 = self.state.time;
        // the first internal step keeps the state before it in the backup (a failed one
        // changes nothing); after it, a failure takes the backup back
        let mut kept = false;
        if let Err(e) = self.ramped_substeps(h, start, rate, &mut kept) {
            if kept {
                std::mem::swap(&mut self.state, &mut self.backup);
            }
            return Err(e);
        }
        self.state.time = t0 + h;
        Ok(())
    }

    /// One internal step of [`Vessel::step`]: the first keeps the state before it
    /// (`kept` then turns true).
    fn step_part(
        &mut self,
        dt: f64,
        bc: &Inputs,
        merge: bool,
        kept: &mut bool,
    ) -> Result<(), VesselError> {
        let before = if *kept { Before::Recycle } else { Before::Keep };
        self.substep(dt, bc, merge, before)?;
        *kept = true;
        Ok(())
    }

    /// The internal steps of [`Vessel::step`]: the rest of the step in ⌈rest/dt_max⌉ equal
    /// sub-steps as soon as they are at most [`MAX_STEP_RATIO`] times the last step (at
    /// once, unless the last step was short: the thesis's equal steps, bit for bit),
    /// until then sub-steps of that ratio; a step of one sub-step may be tiny or short.
    fn ramped_substeps(
        &mut self,
        h: f64,
        start: &Inputs,
        rate: &Inputs,
        kept: &mut bool,
    ) -> Result<(), VesselError> {
        let mut t = 0.0;
        loop {
            let rest = h - t;
            let k = self.substeps(rest)?;
            let even = rest / k;
            if k == 1.0 && self.is_tiny(rest) {
                // in place: the backup needs the state before, if no step kept it
                if !*kept {
                    self.backup.clone_from(&self.state);
                    *kept = true;
                }
                self.tiny_step(rest, &start.advanced(rate, h));
                return Ok(());
            }
            if k == 1.0 && self.is_short(rest) {
                return self.step_part(rest, &start.advanced(rate, h), true, kept);
            }
            let limit = self
                .state
                .dt_prev
                .map_or(f64::INFINITY, |p| MAX_STEP_RATIO * p);
            if even <= limit {
                for i in 1..=k as u64 {
                    let bc = start.advanced(rate, t + i as f64 * even);
                    self.step_part(even, &bc, false, kept)?;
                }
                return Ok(());
            }
            t += limit;
            self.step_part(limit, &start.advanced(rate, t), false, kept)?;
        }
    }
}

/// Largest ratio of one internal step to the one before it that [`Vessel::step`] takes
/// (variable-step BDF2 is zero-stable for ratios below 1 + √2; the error-controlled
/// steps keep the same bound).
pub const MAX_STEP_RATIO: f64 = 2.0;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::mmhg;

    fn bc(p_in: f64, p_out: f64, iv: Interventions) -> Inputs {
        Inputs {
            p_in: mmhg(p_in),
            p_out: mmhg(p_out),
            p_venous: 0.0,
            p_ext: 0.0,
            interventions: iv,
            signals: Default::default(),
        }
    }

    /// A vessel 20 internal steps into the thesis's ramp (a moving state).
    fn moving() -> Vessel {
        let mut v = Vessel::new(Params::default()).unwrap();
        v.initialize(&crate::scenario::inputs(0.0)).unwrap();
        for k in 0..20 {
            let (a, r) = crate::scenario::start_and_rate(
                k as f64 * crate::scenario::DT,
                crate::scenario::DT,
            );
            v.step(crate::scenario::DT, &a, &r).unwrap();
        }
        v
    }

    #[test]
    fn a_failed_step_changes_nothing_and_a_step_is_undone_to_the_bit() {
        // the first internal step keeps the state before it in the backup, without a
        // copy: undoing a step of one and of several internal steps restores it exactly
        for substeps in [1.0, 3.0] {
            let mut v = moving();
            let before = v.state().clone();
            let h = substeps * v.params.numerics.dt_max;
            let (a, r) = crate::scenario::start_and_rate(before.time, h);
            v.step(h, &a, &r).unwrap();
            assert_ne!(*v.state(), before);
            v.undo_step();
            assert_eq!(*v.state(), before, "{substeps} internal steps");
        }
        // a step that fails in its first internal step (choked flow: 1000 mmHg across
        // the vessel at once) or in its third (the first of four, to 295 mmHg, flows)
        // leaves the state as it was, and the vessel steps on
        for substeps in [1.0, 4.0] {
            let mut v = moving();
            let before = v.state().clone();
            let h = substeps * v.params.numerics.dt_max;
            let start = bc(60.0, 59.0, Interventions::default());
            let end = bc(1000.0, -50.0, Interventions::default());
            let failed = v.step(h, &start, &start.rate_towards(&end, h));
            assert!(failed.is_err(), "{substeps}: {failed:?}");
            assert_eq!(*v.state(), before, "{substeps} internal steps");
            let (a, r) = crate::scenario::start_and_rate(before.time, h);
            v.step(h, &a, &r).unwrap();
        }
    }

    #[test]
    fn inputs_carry_interventions_and_default_to_control() {
        let d = Inputs::default();
        assert_eq!(d.interventions, Interventions::default());
        assert!(!d.interventions.calcium_free && !d.interventions.h1152);
        assert_eq!(Inputs::NAMES.len(), d.values().len());
        let iv = Interventions {
            h1152: true,
            ..Default::default()
        };
        let a = bc(60.0, 59.0, iv);
        let rate = bc(10.0, 10.0, Interventions::default());
        let b = a.advanced(&rate, 0.5);
        assert_eq!(b.interventions, iv);
        assert_eq!(b.p_in, a.p_in + 0.5 * rate.p_in);
        // serde: a state without interventions reads as control
        let json = r#"{"p_in": 1.0, "p_out": 0.0, "p_venous": 0.0, "p_ext": 0.0}"#;
        let i: Inputs = serde_json::from_str(json).unwrap();
        assert_eq!(i.interventions, Interventions::default());
    }

    #[test]
    fn a_rate_towards_an_end_reaches_it() {
        let iv = Interventions {
            h1152: true,
            ..Default::default()
        };
        let (a, b) = (bc(60.0, 59.0, iv), bc(80.0, 75.0, Interventions::default()));
        let end = a.advanced(&a.rate_towards(&b, 0.25), 0.25);
        for (x, y) in end.values().iter().zip(b.values()) {
            assert!((x - y).abs() <= 1e-12 * y.abs().max(1.0));
        }
        assert_eq!(end.interventions, iv);
    }

    #[test]
    fn state_layout_follows_the_tone_mode() {
        for (mode, n_xi) in [(ToneMode::Inlet, 1), (ToneMode::Nodewise, 11)] {
            let p = Params {
                tone_mode: mode,
                ..Params::default()
            };
            let mut v = Vessel::new(p).unwrap();
            v.initialize(&bc(60.0, 59.9, Interventions::default()))
                .unwrap();
            assert_eq!(v.state().xi.len(), n_xi);
            assert_eq!(v.state().sliding.len(), 11);
            let before = v.outputs();
            v.step(
                0.01,
                &bc(60.0, 59.9, Interventions::default()),
                &bc(0.0, 0.0, Interventions::default()),
            )
            .unwrap();
            let after = v.outputs();
            // steady state is a fixed point of the step
            assert!((after.q_in / before.q_in - 1.0).abs() < 1e-10, "{mode:?}");
            assert!((after.u_fs - before.u_fs).abs() < 1e-12, "{mode:?}");
        }
    }

    #[test]
    fn calcium_free_and_passive_have_no_active_stress() {
        let ca = Interventions {
            calcium_free: true,
            ..Default::default()
        };
        let mut v = Vessel::new(Params::default()).unwrap();
        v.initialize(&bc(80.0, 79.9, ca)).unwrap();
        let o = v.outputs();
        assert_eq!((o.xi[5], o.n_amp, o.active_stress), (0.0, 0.0, 0.0));
        let p = Params {
            active: false,
            ..Params::default()
        };
        let mut w = Vessel::new(p).unwrap();
        w.initialize(&bc(80.0, 79.9, Interventions::default()))
            .unwrap();
        let q = w.outputs();
        assert_eq!((q.n_amp, q.k_pse, q.active_stress), (0.0, 0.0, 0.0));
        assert!(q.xi[5] > 0.5, "signalling still reported");
        assert_eq!(o.d_inner_mean, q.d_inner_mean);
    }

    #[test]
    fn one_second_steps_through_a_washout_end_at_the_passive_vessel() {
        // dt_max = 1 s: the tone's area rate is extrapolated over whole seconds while the
        // vessel dilates from the toned to the passive radius (area ×3); a short step
        // between the long ones (a master's step to an event) makes the extrapolated rate
        // an instantaneous one
        let mut p = Params::default();
        p.numerics.dt_max = 1.0;
        let ca = Interventions {
            calcium_free: true,
            ..Default::default()
        };
        let zero = bc(0.0, 0.0, ca);
        let b = bc(100.0, 99.0, ca);
        let mut v = Vessel::new(p).unwrap();
        v.initialize(&bc(100.0, 99.0, Interventions::default()))
            .unwrap();
        let a0 = v.state().a[0];
        for _ in 0..15 {
            v.step(1.0, &b, &zero).unwrap();
            v.step(1e-4, &b, &zero).unwrap();
            assert!(v.state().a.iter().all(|a| a.is_finite() && *a > 0.0));
        }
        let mut passive = Vessel::new(p).unwrap();
        passive.initialize(&b).unwrap();
        let (d, d_pas) = (v.outputs().d_inner_mean, passive.outputs().d_inner_mean);
        assert!(v.state().a[0] > 2.0 * a0, "the vessel dilated");
        assert!((d / d_pas - 1.0).abs() < 1e-3, "{d} vs passive {d_pas}");
    }

    #[test]
    fn failed_step_leaves_the_state_unchanged() {
        let mut v = Vessel::new(Params::default()).unwrap();
        v.initialize(&bc(60.0, 59.0, Interventions::default()))
            .unwrap();
        let s0 = v.state().clone();
        let bad = Inputs {
            p_in: f64::NAN,
            ..bc(60.0, 59.0, Interventions::default())
        };
        assert!(v
            .step(0.01, &bad, &bc(0.0, 0.0, Interventions::default()))
            .is_err());
        assert_eq!(v.state(), &s0);
    }
}
