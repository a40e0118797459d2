//! Error-controlled internal steps (issue 9). With a relative tolerance (the master's
//! fmi2SetupExperiment tolerance) the vessel chooses each internal step from a local error
//! estimate instead of taking every dt_max step; without one it keeps the fixed steps of
//! [`Vessel::step`] (the thesis's scheme), bit for bit.
//!
//! **Estimator.** After a step from t_n to t_n + Δt the new nodal areas, flows and the
//! Windkessel pressure are compared with their linear extrapolation from steps n − 1 and
//! n: d = y^{n+1} − y^n − ω (y^n − y^{n−1}), ω = Δt/Δt_prev (ω = 0 on the first step).
//! d ≈ (1 + ω) Δt² y''/2 is the local error of a first-order method, which bounds the
//! variable-step BDF2's own (O(Δt³)) from above: the control is conservative. The error
//! norm is max_i |d_i| / (rtol · scale_i), with scale the magnitude of the component
//! (areas each their own, flows the largest flow of the vessel, the Windkessel pressure at
//! least 1 mmHg). A step with norm ≤ 1 is accepted; the next is Δt · 0.9 norm^(−1/2),
//! at most twice the last (variable-step BDF2 is zero-stable for ratios below 1 + √2) and
//! at least a fifth; a rejected step is retried from the same state with that factor
//! (at most 0.9). At a jump of the inputs the estimate does not shrink with Δt: a step of
//! [`ACCEPT_DT`] or less is accepted whatever its estimate, and the next step is as long
//! (issue 18: shrinking on, as before, took steps down to 10⁻⁹ s and 10⁵ of them per
//! millisecond behind a master that holds its inputs). A step whose solve fails (a
//! wall that cannot carry the trial pressure) is retried at a quarter. Limits: at most
//! [`super::MAX_SUBSTEPS`] attempts per call (else `TooManyAttempts`), and a rejected step
//! may not shrink the controller's step below [`MIN_DT`] (else `StepCollapsed`, with the
//! last failure's reason); either way the call fails and the state is left as before it.
//! The call's end may cut a step shorter than [`MIN_DT`]: a master's step of 10⁻¹² s is
//! taken as one internal step of exactly that length, along the history when it is tiny
//! (`transient.rs`), and then leaves the controller's step as it was (issue 18). The tone's
//! slower states (signalling, sliding) enter only through the areas they move.

use super::{check_step, Before, Inputs, State, Vessel, VesselError, MAX_STEP_RATIO, MAX_SUBSTEPS};
use crate::units::MMHG;

/// Smallest internal step the controller shrinks to after rejections [s] (a call shorter
/// than it is one step of its own length).
pub const MIN_DT: f64 = 1e-9;

/// Steps this short are accepted whatever the estimate [s]: at a jump of the inputs (a
/// master's held values, a drug switched) the flow jumps with the pressure, d does not
/// shrink with Δt, and the jump is taken in one such step.
pub const ACCEPT_DT: f64 = 1e-6;

/// What one error-controlled step did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepStats {
    /// Internal steps accepted.
    pub accepted: u64,
    /// Internal steps rejected (error too large, or a failed solve) and retried.
    pub rejected: u64,
    /// Length of the last accepted internal step [s].
    pub last_dt: f64,
}

/// The error norm of the step from `before` to `after` (≤ 1: within the tolerance).
fn error_norm(before: &State, after: &State, dt: f64, rtol: f64) -> f64 {
    let omega = before.dt_prev.map_or(0.0, |p| dt / p);
    let d = |new: f64, now: f64, prev: f64| new - now - omega * (now - prev);
    let q_scale = after
        .q
        .iter()
        .chain(&before.q)
        .fold(f64::MIN_POSITIVE, |m, q| m.max(q.abs()));
    let mut norm: f64 = 0.0;
    for j in 0..after.a.len() {
        let ea = d(after.a[j], before.a[j], before.a_prev[j]) / (rtol * after.a[j].abs());
        let eq = d(after.q[j], before.q[j], before.q_prev[j]) / (rtol * q_scale);
        norm = norm.max(ea.abs()).max(eq.abs());
    }
    let x_scale = after.wk.x_now.abs().max(MMHG);
    let ex = d(after.wk.x_now, before.wk.x_now, before.wk.x_prev) / (rtol * x_scale);
    let norm = norm.max(ex.abs());
    if norm.is_nan() {
        f64::INFINITY
    } else {
        norm
    }
}

impl Vessel {
    /// Advance by `h` with inputs `start + rate·(t − t_start)`, in internal steps chosen
    /// to keep the local error within the relative tolerance `rtol` (module docs). On
    /// error the state is left as before the call.
    pub fn step_adaptive(
        &mut self,
        h: f64,
        start: &Inputs,
        rate: &Inputs,
        rtol: f64,
    ) -> Result<StepStats, VesselError> {
        check_step(h, start, rate)?;
        let backup = self.state.clone();
        let t0 = self.state.time;
        let mut stats = StepStats::default();
        // the controller's step; the call's own end may cut a step shorter, however short
        // (a master's 10⁻¹² s last step), without that counting as the controller's
        let mut dt = self.state.dt_next.unwrap_or(self.params.numerics.dt_max);
        let mut t = 0.0;
        while h - t > 1e-12 * h {
            let attempts = stats.accepted + stats.rejected;
            if attempts as f64 >= MAX_SUBSTEPS {
                self.state = backup;
                return Err(VesselError::TooManyAttempts {
                    h,
                    reached: t,
                    attempts,
                    rejected: stats.rejected,
                });
            }
            // the last step lands on h; a remainder under a tenth of a step is absorbed
            let this = if h - t < 1.1 * dt { h - t } else { dt };
            let bc = start.advanced(rate, t + this);
            // a remainder of the call much shorter than the last step is merged into the
            // history, along it when tiny (transient.rs); it tells the controller nothing
            // about its step
            let forced = this < dt;
            if forced && self.is_tiny(this) {
                self.tiny_step(this, &bc);
                t += this;
                stats.accepted += 1;
                stats.last_dt = this;
                continue;
            }
            let merge = forced && self.is_short(this);
            let before = self.state.clone();
            let failure = match self.substep(this, &bc, merge, Before::Recycle) {
                Ok(()) => {
                    let norm = error_norm(&before, &self.state, this, rtol);
                    let factor = (0.9 / norm.max(1e-12).sqrt()).clamp(0.2, MAX_STEP_RATIO);
                    if norm <= 1.0 || this <= ACCEPT_DT {
                        t += this;
                        stats.accepted += 1;
                        stats.last_dt = this;
                        // a step accepted over its estimate (a jump of the inputs, where
                        // the estimate does not shrink with Δt) keeps its length: shrinking
                        // on would only chase the jump down to nothing
                        if !merge {
                            dt = if norm <= 1.0 { this * factor } else { this };
                        }
                        continue;
                    }
                    dt = this * factor.min(0.9);
                    None
                }
                Err(e) => {
                    dt = 0.25 * this;
                    Some(e)
                }
            };
            self.state = before;
            stats.rejected += 1;
            if dt < MIN_DT {
                self.state = backup;
                return Err(VesselError::StepCollapsed {
                    h,
                    reached: t,
                    dt,
                    min: MIN_DT,
                    rejected: stats.rejected,
                    reason: failure.map_or("the local error estimate".into(), |e| e.to_string()),
                });
            }
        }
        self.state.time = t0 + h;
        self.state.dt_next = Some(dt);
        Ok(stats)
    }
}
