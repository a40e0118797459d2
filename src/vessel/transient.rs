//! One internal time step of the vessel (model card §5): the cell signalling, the fluid
//! linearised about the latest iterate with the tone's predicted area, the walls and the
//! filament sliding together per node, C_A at frozen sliding, repeated for the passes.
//!
//! **Short and tiny steps (issue 18).** A master's last step of a run may be
//! 10⁻¹² s (its time summed in floating point), a step to an event 10⁻⁹ s. Every such
//! step is taken, as one step of exactly its length. Two things go wrong if it is taken
//! like any other:
//! - The step after it sees a step ratio ω = Δt/Δt_prev of up to 10⁹. Variable-step BDF2
//!   is zero-stable only for ω < 1 + √2, and its weight ω²/(1 + ω) ≈ ω multiplies the
//!   error of U^n − U^{n−1}. Measured, after a step of 10⁻⁶ s between steps of 5·10⁻⁴ s
//!   (ω = 500): q_in off by 8·10⁻⁵ in the next millisecond.
//! - The implicit step weighs the history by 1/Δt: the rounding and the wall solve's
//!   tolerance in the areas, divided by Δt, become flows. Measured: over 10⁻¹² s, Δq_in
//!   of 5·10⁻⁸ q_in, 10⁵ times the true change.
//!
//! So a **short** step that the master's step forces (the whole of a short fixed step,
//! or the remainder of an error-controlled call), shorter than [`SHORT_RATIO`] = √2 − 1
//! times the regular step before it, is merged into the history: its values replace
//! step n's, step n − 1 is kept, and dt_prev grows by its length. The next step is
//! variable-step BDF2 over t_{n−1} and t_n + Δt, at a ratio within the bound (measured:
//! 3·10⁻⁷ after the 10⁻⁶ s step). A **tiny** one, shorter than [`TINY_RATIO`] = 10⁻³
//! times that step, is merged without a solve: the state moves along the line through
//! its last two steps ([`Vessel::tiny_step`]: first order, an error below
//! ½ · 10⁻³ Δt_prev² y'', with error control below 10⁻³ of the tolerance). The time merged
//! since the last regular step counts against both bounds, so that a run of short steps
//! does not stretch the history without limit: beyond them a step is a regular one.
//! Before the first step (a steady state, dt_prev = None, BDF1) a tiny step holds the
//! state and a short one is regular. A regular step after a short one may still have a
//! large ratio (after many short steps): [`Vessel::step`] then grows its sub-steps by at
//! most [`super::MAX_STEP_RATIO`] each.

use super::{Inputs, Pass, Vessel, VesselError};
use crate::chemomech::{self, ActiveInputs, BeActive, SlidingState, StepInputs};
use crate::fluid::{Bdf, NodeHist, NodeLin};
use crate::params::ToneMode;
use crate::signalling;
use crate::wall::WallState;
use crate::windkessel::WkHistory;

/// Per node, what one step's wall solves give ([`Vessel::step_walls`]).
#[derive(Debug, Clone, Default)]
struct NodeSteps {
    walls: Vec<WallState>,
    sliding: Vec<SlidingState>,
    /// The tone's area rates (0 for the passive wall, [`Vessel::step_node`]).
    rates: Vec<f64>,
}

/// The chemo-mechanical inputs of one node: the step's (of signalling state `xi`) and the
/// last step's.
#[derive(Debug, Clone, Copy)]
struct NodeInputs {
    xi: signalling::State,
    now: StepInputs,
    before: ActiveInputs,
}

impl Default for NodeInputs {
    /// Of no signalling state (NaN never equals one): [`Vessel::inputs_of`] computes both.
    fn default() -> Self {
        let none = ActiveInputs::passive();
        NodeInputs {
            xi: [f64::NAN; 7],
            now: StepInputs {
                inputs: none,
                relax: 0.0,
            },
            before: none,
        }
    }
}

impl Vessel {
    /// One backward-Euler step of node `node`: the wall area and ū solved together for
    /// transmural pressure `p` (the wall's Newton on r_i with ū = ū_BE(λθ) at each trial
    /// and the consistent tangent), then C_A at frozen ū. Returns the wall state (dP/dr_i at
    /// frozen ū), the new sliding state and the rate at which the step's change of the
    /// active state moved the area at fixed pressure.
    fn step_node(
        &self,
        node: usize,
        p: f64,
        guess: f64,
        inputs: &NodeInputs,
        old: &SlidingState,
        dt: f64,
    ) -> Result<(WallState, SlidingState, f64), VesselError> {
        let chemo = &self.params.chemo;
        let be = BeActive::new(chemo, inputs.now, *old, dt);
        let w = self
            .wall
            .solve(p, guess, &be)
            .map_err(|source| VesselError::Wall { node, source })?;
        let solution = be
            .solution(w.lambda_mid)
            .map_err(|reason| VesselError::Active {
                node,
                reason: format!("sliding update failed at λθ = {}: {reason}", w.lambda_mid),
            })?;
        // C_A at frozen ū: same σθ,a (same ū), the frozen slope instead of the consistent
        // tangent of the backward-Euler solve
        let log = w.log_ratio();
        let d_dsigma = -solution.tangent_change(chemo);
        let ws = self.wall.with_active_slope_changed(&w, d_dsigma, log);
        let sigma = solution.stress(chemo).0;
        // σθ,a of the last step's state at the new stretch, its L̄0 kept by that step
        let before = chemomech::ActivePoint::with_overlap(
            chemo,
            ws.lambda_mid,
            old.u,
            old.overlap(chemo),
            &inputs.before,
        )
        .sigma(chemo);
        let sliding = SlidingState {
            u: solution.u,
            lambda: ws.lambda_mid,
            rate: (solution.u - old.u) / dt,
            overlap: Some((solution.u, solution.overlap(chemo))),
        };
        Ok((
            ws,
            sliding,
            Self::active_area_rate(&ws, log, sigma - before, dt),
        ))
    }

    /// The rate at which the step's change of the active state (ū and the signalling
    /// inputs n_AMp, k_pSE) moved the area at fixed pressure: from
    /// P = P_pass(r_i) + σθ,a ln(r_o/r_i) (eq 4.14, uniform σθ,a), at fixed P
    /// dA = −C_A ln(r_o/r_i) Δσθ,a|λθ, with C_A at frozen ū (`w`, `log` its ln(r_o/r_i)).
    /// Without it the fluid's first linearisation A^n + C_A ΔP misses the tone's own
    /// volume change, and BDF2 then sees −½ of that rate instead of all of it (a mass
    /// defect that does not vanish with Δt; `tests/pulsatile.rs`).
    fn active_area_rate(w: &WallState, log: f64, d_sigma: f64, dt: f64) -> f64 {
        let rate = -w.compliance() * log * d_sigma / dt;
        if rate.is_finite() {
            rate
        } else {
            0.0
        }
    }

    /// Signalling advanced by `dt` from the state's into `xi` (step 1 of model card §5).
    fn advance_signalling(&mut self, dt: f64, bc: &Inputs, xi: &mut Vec<signalling::State>) {
        if self.decays.dt() != dt {
            self.decays = self.net.decays(dt);
        }
        let gain = self.modulation(bc, false);
        let (st, net, decays) = (&self.state, &self.net, &self.decays);
        let iv = bc.interventions;
        // the shear signal reads each node's wall shear at the step's start, as the
        // pressure drive does (inlet tone mode: the inlet's)
        let at = |j: usize| self.shear_modulation(gain, st.a[j], st.q[j]);
        xi.clone_from(&st.xi);
        match self.params.tone_mode {
            ToneMode::Inlet => net.step_with(&mut xi[0], bc.p_in - bc.p_ext, at(0), decays, iv),
            ToneMode::Nodewise => {
                let n = self.seg.n_elements;
                for (j, x) in xi.iter_mut().enumerate() {
                    let drive = if j == 0 {
                        bc.p_in - bc.p_ext
                    } else if j == n {
                        self.outlet.drive(bc, st.p[j], st.p_ext)
                    } else {
                        st.p[j] - st.p_ext
                    };
                    net.step_with(x, drive, at(j), decays, iv);
                }
            }
        }
    }

    /// Wall (and, when active, sliding) step at every node for pressures `p`, from the
    /// inner radii `guess`, with the chemo-mechanical inputs `inputs` (one per signalling
    /// state: one in inlet tone mode), into `out`: the walls, the sliding states and the
    /// tone's area rates.
    fn step_walls(
        &self,
        p: &[f64],
        p_ext: f64,
        guess: &[f64],
        inputs: &[NodeInputs],
        dt: f64,
        out: &mut NodeSteps,
    ) -> Result<(), VesselError> {
        let st = &self.state;
        let NodeSteps {
            walls,
            sliding,
            rates,
        } = out;
        walls.clear();
        sliding.clear();
        rates.clear();
        for (j, (&pj, &g)) in p.iter().zip(guess).enumerate() {
            if self.params.active {
                let inp = Self::xi_at(inputs, j);
                let (w, sl, rate) = self.step_node(j, pj - p_ext, g, inp, &st.sliding[j], dt)?;
                walls.push(w);
                sliding.push(sl);
                rates.push(rate);
            } else {
                let w = self.solve_wall(j, pj - p_ext, g)?;
                walls.push(w);
                sliding.push(SlidingState::at_rest(st.sliding[j].u, w.lambda_mid));
                rates.push(0.0);
            }
        }
        Ok(())
    }

    /// The chemo-mechanical inputs of each signalling state into `out`, the step's (`xi`)
    /// and the last step's: the last step's `now` where `out` holds them for the state's
    /// signalling (after a step; not after a restore or a rejected step).
    fn inputs_of(&self, xi: &[signalling::State], dt: f64, out: &mut Vec<NodeInputs>) {
        out.resize(xi.len(), NodeInputs::default());
        for ((o, now), before) in out.iter_mut().zip(xi).zip(&self.state.xi) {
            let before = if o.xi == *before {
                o.now.inputs
            } else {
                self.active_inputs(before)
            };
            *o = NodeInputs {
                xi: *now,
                now: StepInputs::new(&self.params.chemo, self.active_inputs(now), dt),
                before,
            };
        }
    }

    /// One internal step of length `dt` to boundary pressures `bc` (at the step's end), in
    /// the vessel's workspace; a regular step, or with `merge` a short one, merged into
    /// the history (module docs). `before` says what becomes of the state before it. On
    /// error the state (and the backup) are as before the call.
    pub(super) fn substep(
        &mut self,
        dt: f64,
        bc: &Inputs,
        merge: bool,
        before: Before,
    ) -> Result<(), VesselError> {
        let mut work = self.take_work();
        let result = self.substep_in(dt, bc, merge, before, &mut work);
        self.work = Some(work);
        result
    }

    /// The vessel's workspace, taken out for a step (put it back after): its own, or new
    /// before the first step.
    pub(super) fn take_work(&mut self) -> Box<Workspace> {
        self.work.take().unwrap_or_default()
    }

    fn substep_in(
        &mut self,
        dt: f64,
        bc: &Inputs,
        merge: bool,
        before: Before,
        work: &mut Workspace,
    ) -> Result<(), VesselError> {
        let bdf = Bdf::new(dt, self.state.dt_prev);
        // (1) cell signalling with the driving pressure
        self.advance_signalling(dt, bc, &mut work.xi);
        self.first_linearisation(dt, bc, work);
        self.inputs_of(&work.xi, dt, &mut work.inputs);
        let mut p_z = f64::NAN;
        for _ in 0..self.params.numerics.picard_passes.max(1) {
            // (2) fluid with A, C_A of the latest iterate; (3) wall + sliding from the
            // area the fluid's linearisation predicts, A + C_A ΔP; (4) C_A
            p_z = self.solve_pass(&bdf, &work.lin, &work.hist, bc, &mut work.pass)?;
            let (p, q) = (&work.pass.p, &work.pass.q);
            work.guess.clear();
            work.guess.extend(
                work.lin
                    .iter()
                    .zip(p)
                    .map(|(l, &pj)| ((l.a + l.c * (pj - l.p)) / std::f64::consts::PI).sqrt()),
            );
            self.step_walls(p, bc.p_ext, &work.guess, &work.inputs, dt, &mut work.nodes)?;
            Self::linearisation_into(p, q, &work.nodes.walls, &mut work.lin);
        }
        let walls = &work.nodes.walls;
        self.check_subcritical_of(
            walls
                .iter()
                .zip(&work.pass.q)
                .map(|(w, &q)| (w.area(), w.compliance(), q)),
        )?;
        // nothing fails from here on
        if before == Before::Keep {
            // the state before goes to the backup whole; the new one is built in the
            // backup's old memory from what the in-place update below keeps of it
            std::mem::swap(&mut self.state, &mut self.backup);
            self.state.keep_from(&self.backup, merge);
        }
        let st = &mut self.state;
        // in place, into the vectors' memory (the workspace takes the old ones)
        let fill = |v: &mut Vec<f64>, f: fn(&WallState) -> f64| {
            v.clear();
            v.extend(walls.iter().map(f));
        };
        if merge {
            // a short step (module docs): its values replace step n's, step n − 1 stays
            fill(&mut st.a, WallState::area);
            std::mem::swap(&mut st.q, &mut work.pass.q);
            st.dt_prev = st.dt_prev.map(|prev| prev + dt);
            st.merged += dt;
            st.wk.x_now = p_z - bc.p_ext;
        } else {
            std::mem::swap(&mut st.a_prev, &mut st.a);
            fill(&mut st.a, WallState::area);
            std::mem::swap(&mut st.q_prev, &mut st.q);
            std::mem::swap(&mut st.q, &mut work.pass.q);
            st.dt_prev = Some(dt);
            st.merged = 0.0;
            st.wk = WkHistory {
                x_now: p_z - bc.p_ext,
                x_prev: st.wk.x_now,
            };
        }
        fill(&mut st.c, WallState::compliance);
        fill(&mut st.r_inner, |w| w.r_inner);
        fill(&mut st.r_outer, |w| w.r_outer);
        std::mem::swap(&mut st.p, &mut work.pass.p);
        st.p_ext = bc.p_ext;
        st.p_z = p_z;
        st.inputs = *bc;
        st.time += dt;
        std::mem::swap(&mut st.xi, &mut work.xi);
        std::mem::swap(&mut st.sliding, &mut work.nodes.sliding);
        std::mem::swap(&mut st.a_rate, &mut work.nodes.rates);
        self.advance_tissue(dt, bc);
        Ok(())
    }

    /// The tissue compartment's PO₂ by one backward-Euler step of `dt` with the bed's
    /// inflow at the step's end ([`crate::signals::metabolic::TissueParams::step`]), then the
    /// metabolic signal's lagged activation; nothing without them.
    fn advance_tissue(&mut self, dt: f64, bc: &Inputs) {
        let t = &self.params.tissue;
        if t.enabled {
            let st = &mut self.state;
            let q = st.q[0] * self.params.n_parallel;
            st.po2 = t.step(st.po2, dt, q, bc.signals.p_o2_arterial);
        }
        // the metabolic signal's lag follows the PO2 at the step's end
        let m = self.params.metabolic;
        if m.enabled && m.tau > 0.0 {
            let po2 = self.po2_tissue(bc);
            self.state.met_a = m.relax(self.state.met_a, po2, dt);
        }
    }

    /// The first pass's history and linearisation into `work` (`hist`, `lin`): step n's
    /// state, with the tone's predicted area, for a step of `dt` to `bc`.
    /// The area of node `j` a step of `dt` is linearised about: A^n moved by the active
    /// state's rate over the last step (an extrapolation; as a safeguard it may not halve
    /// or double A^n in one step, which no test scenario reaches, e.g. 1 s steps through a
    /// washout).
    pub(super) fn predicted_area(&self, j: usize, dt: f64) -> f64 {
        let st = &self.state;
        let a = st.a[j] + st.a_rate.get(j).copied().unwrap_or(0.0) * dt;
        a.clamp(0.5 * st.a[j], 2.0 * st.a[j])
    }

    pub(super) fn first_linearisation(&self, dt: f64, bc: &Inputs, work: &mut Workspace) {
        let st = &self.state;
        work.hist.clear();
        work.hist.extend((0..st.a.len()).map(|j| NodeHist {
            a_now: st.a[j],
            a_prev: st.a_prev[j],
            q_now: st.q[j],
            q_prev: st.q_prev[j],
        }));
        // linearise about step n; A^n was solved under st.p_ext, so shift its pressure;
        // the active state moves A at fixed pressure: predict it from the last step's rate
        let shift = bc.p_ext - st.p_ext;
        work.lin.clear();
        work.lin.extend((0..st.a.len()).map(|j| NodeLin {
            a: self.predicted_area(j, dt),
            c: st.c[j],
            q: st.q[j],
            p: st.p[j] + shift,
        }));
    }

    /// A tiny step of length `dt` (module docs): the state moves along the line through
    /// its last two steps, y^{n+1} = y^n + dt (y^n − y^{n−1})/dt_prev (held before the
    /// first step); the signalling by its exact update to the drive of `bc`. The history
    /// keeps step n − 1, dt_prev grows by dt. Pressures, compliances and the inputs the
    /// state was solved for are kept (they change by O(dt) and are only the next step's
    /// first linearisation); the lumen follows the area, the outer radius the wall's
    /// constant cross-section (incompressible, fixed axial stretch).
    pub(super) fn tiny_step(&mut self, dt: f64, bc: &Inputs) {
        let mut work = self.take_work();
        self.advance_signalling(dt, bc, &mut work.xi);
        std::mem::swap(&mut self.state.xi, &mut work.xi);
        self.work = Some(work);
        let st = &mut self.state;
        let w = st.dt_prev.map_or(0.0, |prev| dt / prev);
        for j in 0..st.a.len() {
            st.a[j] += w * (st.a[j] - st.a_prev[j]);
            st.q[j] += w * (st.q[j] - st.q_prev[j]);
            let r_inner = (st.a[j] / std::f64::consts::PI).sqrt();
            let wall = st.r_outer[j] * st.r_outer[j] - st.r_inner[j] * st.r_inner[j];
            st.r_outer[j] = (wall + r_inner * r_inner).sqrt();
            st.r_inner[j] = r_inner;
            st.sliding[j].u += dt * st.sliding[j].rate;
        }
        st.wk.x_now += w * (st.wk.x_now - st.wk.x_prev);
        st.p_z = st.wk.x_now + st.p_ext;
        st.dt_prev = st.dt_prev.map(|prev| prev + dt);
        st.merged += dt;
        st.time += dt;
        self.advance_tissue(dt, bc);
    }

    /// The regular step before the merged ones (dt_max before the first step) and the
    /// time merged since: a step of `dt` is short or tiny when merged + dt is below a
    /// fraction of that step (module docs).
    fn merge_fraction(&self, dt: f64) -> f64 {
        let st = &self.state;
        let regular = st
            .dt_prev
            .map_or(self.params.numerics.dt_max, |prev| prev - st.merged);
        (st.merged + dt) / regular
    }

    /// Whether a step of length `dt` that the master's step forces is tiny (module docs).
    pub(super) fn is_tiny(&self, dt: f64) -> bool {
        self.merge_fraction(dt) < TINY_RATIO
    }

    /// Whether a step of length `dt` that the master's step forces is short (module
    /// docs); never before the first step.
    pub(super) fn is_short(&self, dt: f64) -> bool {
        self.state.dt_prev.is_some() && self.merge_fraction(dt) < SHORT_RATIO
    }
}

/// What an internal step does with the state before it ([`Vessel::substep`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Before {
    /// Keep it in the vessel's backup (the first internal step of a step, which a failure
    /// or [`Vessel::undo_step`] takes back): the new state is built in the backup's
    /// memory, and only what the update keeps of the old one is copied.
    Keep,
    /// Reuse its memory (the backup already holds the step's start, or the caller keeps
    /// its own copy).
    Recycle,
}

/// Tiny steps, with the time merged before them since the last regular step, are shorter
/// than this fraction of that step ([`Vessel::is_tiny`]).
pub const TINY_RATIO: f64 = 1e-3;

/// Whether a step of `h` is tiny for a model that keeps no merged time (the network, the
/// Windkessel): shorter than [`TINY_RATIO`] of its last step (of `dt_max` before the
/// first). Such a step holds the state and lets the time pass.
pub fn tiny_after(h: f64, dt_prev: Option<f64>, dt_max: f64) -> bool {
    h < TINY_RATIO * dt_prev.unwrap_or(dt_max)
}

/// Short steps, likewise, are shorter than this fraction ([`Vessel::is_short`]): the
/// regular step after one as long as the one before would have a ratio above 1 + √2.
pub const SHORT_RATIO: f64 = std::f64::consts::SQRT_2 - 1.0;

/// The buffers one internal step works in, kept by the vessel between steps: a step
/// allocates nothing once they have grown to the vessel's size.
#[derive(Debug, Clone, Default)]
pub(super) struct Workspace {
    xi: Vec<signalling::State>,
    pub(super) hist: Vec<NodeHist>,
    pub(super) lin: Vec<NodeLin>,
    inputs: Vec<NodeInputs>,
    pub(super) pass: Pass,
    guess: Vec<f64>,
    nodes: NodeSteps,
}
