//! One internal time step of the vessel (MODEL.md §7): the cell signalling, the fluid
//! linearised about the latest iterate with the tone's predicted area, the walls and the
//! filament sliding together per node, C_A at frozen sliding, repeated for the passes.

use super::{Inputs, Vessel, VesselError};
use crate::chemomech::{self, ActiveInputs, BeActive, SlidingState};
use crate::fluid::{Bdf, NodeHist, NodeLin};
use crate::params::ToneMode;
use crate::signalling;
use crate::wall::WallState;
use crate::windkessel::WkHistory;

/// Per node: the wall states, the sliding states and the active stresses σθ,a (empty for
/// the passive wall) of one step.
type NodeSteps = (Vec<WallState>, Vec<SlidingState>, Vec<f64>);

impl Vessel {
    /// One backward-Euler step of node `node`: the wall area and ū solved together for
    /// transmural pressure `p` (the wall's Newton on r_i with ū = ū_BE(λθ) at each trial
    /// and the consistent tangent), then C_A at frozen ū. Returns the wall state (dP/dr_i at
    /// frozen ū), the new sliding state and its active stress σθ,a.
    fn step_node(
        &self,
        node: usize,
        p: f64,
        guess: f64,
        inputs: ActiveInputs,
        old: &SlidingState,
        dt: f64,
    ) -> Result<(WallState, SlidingState, f64), VesselError> {
        let be = BeActive::new(self.params.chemo, inputs, *old, dt);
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
        let u = solution.u;
        // C_A at frozen ū: same σθ,a (same ū), the frozen slope instead of the consistent
        // tangent of the backward-Euler solve
        let d_dsigma = -solution.tangent_change(&self.params.chemo);
        let ws = self.wall.with_active_slope_changed(&w, d_dsigma);
        Ok((
            ws,
            SlidingState {
                u,
                lambda: ws.lambda_mid,
            },
            solution.stress(&self.params.chemo).0,
        ))
    }

    /// Signalling advanced by `dt` from the state's (step 1 of MODEL.md section 7).
    fn advance_signalling(&self, dt: f64, bc: &Inputs) -> Vec<signalling::State> {
        let st = &self.state;
        let sig = &self.params.signalling;
        let iv = bc.interventions;
        let mut xi = st.xi.clone();
        match self.params.tone_mode {
            ToneMode::Inlet => signalling::step(sig, &mut xi[0], bc.p_in - bc.p_ext, dt, iv),
            ToneMode::Nodewise => {
                let n = self.seg.n_elements;
                let wk = self.params.windkessel.enabled;
                for (j, x) in xi.iter_mut().enumerate() {
                    let drive = if j == 0 {
                        bc.p_in - bc.p_ext
                    } else if j == n && !wk {
                        bc.p_out - bc.p_ext
                    } else {
                        st.p[j] - st.p_ext
                    };
                    signalling::step(sig, x, drive, dt, iv);
                }
            }
        }
        xi
    }

    /// Wall (and, when active, sliding) step at every node for pressures `p`, from the
    /// inner radii `guess`, with the chemo-mechanical inputs `inputs` (one per signalling
    /// state: one in inlet tone mode). Returns the walls, the sliding states and the
    /// active stresses (none for the passive wall).
    fn step_walls(
        &self,
        p: &[f64],
        p_ext: f64,
        guess: &[f64],
        inputs: &[ActiveInputs],
        dt: f64,
    ) -> Result<NodeSteps, VesselError> {
        let st = &self.state;
        if !self.params.active {
            let walls = self.solve_walls(p, p_ext, guess)?;
            let sliding = walls
                .iter()
                .zip(&st.sliding)
                .map(|(w, old)| SlidingState {
                    u: old.u,
                    lambda: w.lambda_mid,
                })
                .collect();
            return Ok((walls, sliding, Vec::new()));
        }
        let mut walls = Vec::with_capacity(p.len());
        let mut sliding = Vec::with_capacity(p.len());
        let mut sigma = Vec::with_capacity(p.len());
        for (j, (&pj, &g)) in p.iter().zip(guess).enumerate() {
            let inp = *Self::xi_at(inputs, j);
            let (w, sl, s) = self.step_node(j, pj - p_ext, g, inp, &st.sliding[j], dt)?;
            walls.push(w);
            sliding.push(sl);
            sigma.push(s);
        }
        Ok((walls, sliding, sigma))
    }

    /// The chemo-mechanical inputs of each signalling state.
    fn inputs_of(&self, xi: &[signalling::State]) -> Vec<ActiveInputs> {
        xi.iter().map(|x| self.active_inputs(x)).collect()
    }

    /// One internal step of length `dt` to boundary pressures `bc` (at the step's end).
    pub(super) fn substep(&mut self, dt: f64, bc: &Inputs) -> Result<(), VesselError> {
        let bdf = Bdf::new(dt, self.state.dt_prev);
        // (1) cell signalling with the driving pressure
        let xi = self.advance_signalling(dt, bc);
        let st = &self.state;
        let hist: Vec<NodeHist> = (0..st.a.len())
            .map(|j| NodeHist {
                a_now: st.a[j],
                a_prev: st.a_prev[j],
                q_now: st.q[j],
                q_prev: st.q_prev[j],
            })
            .collect();
        // linearise about step n; A^n was solved under st.p_ext, so shift its pressure;
        // the active state moves A at fixed pressure: predict it from the last step's rate
        // (an extrapolation; as a safeguard it may not halve or double A^n in one step,
        // which no test scenario reaches, e.g. 1 s steps through a washout)
        let shift = bc.p_ext - st.p_ext;
        let predicted = |j: usize| {
            let a = st.a[j] + st.a_rate.get(j).copied().unwrap_or(0.0) * dt;
            a.clamp(0.5 * st.a[j], 2.0 * st.a[j])
        };
        let mut lin: Vec<NodeLin> = (0..st.a.len())
            .map(|j| NodeLin {
                a: predicted(j),
                c: st.c[j],
                q: st.q[j],
                p: st.p[j] + shift,
            })
            .collect();
        let inputs = self.inputs_of(&xi);
        let mut result = None;
        for _ in 0..self.params.numerics.picard_passes {
            // (2) fluid with A, C_A of the latest iterate; (3) wall + sliding from the
            // area the fluid's linearisation predicts, A + C_A ΔP; (4) C_A
            let (p, q, p_z) = self.solve_pass(&bdf, &lin, &hist, bc)?;
            let guess: Vec<f64> = lin
                .iter()
                .zip(&p)
                .map(|(l, &pj)| ((l.a + l.c * (pj - l.p)) / std::f64::consts::PI).sqrt())
                .collect();
            let (walls, sliding, sigma) = self.step_walls(&p, bc.p_ext, &guess, &inputs, dt)?;
            lin = Self::linearisation(&p, &q, &walls);
            result = Some((p, q, p_z, walls, sliding, sigma));
        }
        let (p, q, p_z, walls, sliding, sigma) = result.expect("at least one pass");
        let a_rate = self.active_area_rate(&walls, &sigma, dt);
        let st = &mut self.state;
        // in place, into the vectors' memory
        let fill = |v: &mut Vec<f64>, f: fn(&WallState) -> f64| {
            v.clear();
            v.extend(walls.iter().map(f));
        };
        std::mem::swap(&mut st.a_prev, &mut st.a);
        fill(&mut st.a, WallState::area);
        st.q_prev = std::mem::replace(&mut st.q, q);
        fill(&mut st.c, WallState::compliance);
        fill(&mut st.r_inner, |w| w.r_inner);
        fill(&mut st.r_outer, |w| w.r_outer);
        st.p = p;
        st.p_ext = bc.p_ext;
        st.dt_prev = Some(dt);
        st.wk = WkHistory {
            x_now: p_z - bc.p_ext,
            x_prev: st.wk.x_now,
        };
        st.p_z = p_z;
        st.inputs = *bc;
        st.time += dt;
        st.xi = xi;
        st.sliding = sliding;
        st.a_rate = a_rate;
        self.check_subcritical()
    }

    /// Per node, the rate at which the step's change of the active state (ū and the
    /// signalling inputs n_AMp, k_pSE) moved the area at fixed pressure: from
    /// P = P_pass(r_i) + σθ,a ln(r_o/r_i) (eq 4.14, uniform σθ,a), at fixed P
    /// dA = −C_A ln(r_o/r_i) Δσθ,a|λθ, with C_A at frozen ū. Without it the fluid's first
    /// linearisation A^n + C_A ΔP misses the tone's own volume change, and BDF2 then
    /// sees −½ of that rate instead of all of it (a mass defect that does not vanish
    /// with Δt; `tests/pulsatile.rs`).
    /// `sigma`: the step's new σθ,a per node (at the walls' stretch); the old one at that
    /// stretch is the last step's ū and inputs.
    fn active_area_rate(&self, walls: &[WallState], sigma: &[f64], dt: f64) -> Vec<f64> {
        let st = &self.state;
        if !self.params.active || st.sliding.len() != walls.len() || sigma.len() != walls.len() {
            return vec![0.0; walls.len()];
        }
        // one set of chemo-mechanical inputs per signalling state (one in inlet mode)
        let old = self.inputs_of(&st.xi);
        walls
            .iter()
            .enumerate()
            .map(|(j, w)| {
                let lambda = w.lambda_mid;
                let before = chemomech::active_cauchy(
                    &self.params.chemo,
                    lambda,
                    st.sliding[j].u,
                    Self::xi_at(&old, j),
                );
                let d_sigma = sigma[j] - before;
                let rate = -w.compliance() * (w.r_outer / w.r_inner).ln() * d_sigma / dt;
                if rate.is_finite() {
                    rate
                } else {
                    0.0
                }
            })
            .collect()
    }
}
