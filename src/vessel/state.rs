//! What a vessel reads and keeps: its boundary inputs and its state between steps.

use super::*;

/// Boundary pressures [dyn/cm²] (absolute; the wall carries P − p_ext) and the
/// pharmacological conditions (switchable at any communication point).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Inputs {
    pub p_in: f64,
    pub p_out: f64,
    pub p_venous: f64,
    pub p_ext: f64,
    /// Calcium-free bath, H1152, GF109203X (ch. 4.3.1). Not a pressure: not in
    /// [`Inputs::NAMES`] / [`Inputs::values`], carried unchanged by [`Inputs::advanced`].
    #[serde(default)]
    pub interventions: Interventions,
    /// Tissue and arterial PO₂ for the metabolic signal, arterial PCO₂ for the CO₂ signal
    /// (issue 19). Not ramped: carried
    /// unchanged by [`Inputs::advanced`], like the interventions.
    #[serde(default)]
    pub signals: Signals,
}

/// The metabolic signal's inputs [dyn/cm²]: the tissue PO₂ it reads when the tissue
/// compartment is off, and the arterial PO₂ of the blood the bed receives when it is on;
/// the arterial PCO₂ the CO₂ signal reads; and the sympathetic nerves' activity
/// relative to a published surge ([`crate::signals::sympathetic`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Signals {
    pub p_o2_tissue: f64,
    pub p_o2_arterial: f64,
    pub p_co2_arterial: f64,
    pub sympathetic: f64,
}

impl Default for Signals {
    /// A brain tissue PO₂ of 30 mmHg, an arterial PO₂ of 95 mmHg
    /// (docs/model-card-metabolic.md §2), an arterial PCO₂ of 40 mmHg, no sympathetic
    /// activity.
    fn default() -> Self {
        Signals {
            p_o2_tissue: 30.0 * MMHG,
            p_o2_arterial: 95.0 * MMHG,
            p_co2_arterial: 40.0 * MMHG,
            sympathetic: 0.0,
        }
    }
}

impl Signals {
    /// Admissible partial pressures of O₂: 0 to 800 mmHg (hyperbaric breathing excluded).
    pub const PO2: Range = Range::new(0.0, 800.0 * MMHG, "0 to 800 mmHg");
    /// Admissible partial pressures of CO₂: 0 to 200 mmHg (far beyond the survivable).
    pub const PCO2: Range = Range::new(0.0, 200.0 * MMHG, "0 to 200 mmHg");

    fn validate(&self) -> Result<(), VesselError> {
        // one check per value, the error built only for a refused one (twice per step)
        let check = |name, v: f64, range: Range, reason| {
            if range.within(v) {
                Ok(())
            } else {
                Err(VesselError::Input {
                    name,
                    value: crate::units::PA_PER_DYN_CM2 * v,
                    reason,
                })
            }
        };
        let po2 = "outside the admissible range 0 to 800 mmHg";
        check("p_o2_tissue", self.p_o2_tissue, Self::PO2, po2)?;
        check("p_o2_arterial", self.p_o2_arterial, Self::PO2, po2)?;
        check(
            "p_co2_arterial",
            self.p_co2_arterial,
            Self::PCO2,
            "outside the admissible range 0 to 200 mmHg",
        )?;
        let s = self.sympathetic;
        if !s.is_finite() || !crate::signals::sympathetic::SympatheticParams::ACTIVITY.within(s) {
            return Err(VesselError::Input {
                name: "sympathetic",
                value: s,
                reason: "outside the admissible range 0 to 10 (1 = the published surge)",
            });
        }
        Ok(())
    }
}

impl Inputs {
    /// Admissible absolute pressure inputs [dyn/cm²]: −50 to 1000 mmHg.
    pub const PRESSURE: Range = Range::new(-50.0 * MMHG, 1000.0 * MMHG, "−50 to 1000 mmHg");

    /// Names in the order of [`Inputs::values`].
    pub const NAMES: [&'static str; 4] = ["p_in", "p_out", "p_venous", "p_ext"];

    pub fn values(&self) -> [f64; 4] {
        [self.p_in, self.p_out, self.p_venous, self.p_ext]
    }

    /// The constant rate that takes the pressures from `self` to `end` in time `h`
    /// (first-order input interpolation over a step); the interventions of `self` are kept.
    pub fn rate_towards(&self, end: &Inputs, h: f64) -> Inputs {
        Inputs {
            p_in: (end.p_in - self.p_in) / h,
            p_out: (end.p_out - self.p_out) / h,
            p_venous: (end.p_venous - self.p_venous) / h,
            p_ext: (end.p_ext - self.p_ext) / h,
            interventions: self.interventions,
            signals: self.signals,
        }
    }

    /// Inputs + rate · t, per pressure; the interventions of `self` are kept.
    pub fn advanced(&self, rate: &Inputs, t: f64) -> Inputs {
        Inputs {
            p_in: self.p_in + rate.p_in * t,
            p_out: self.p_out + rate.p_out * t,
            p_venous: self.p_venous + rate.p_venous * t,
            p_ext: self.p_ext + rate.p_ext * t,
            interventions: self.interventions,
            signals: self.signals,
        }
    }

    /// Every pressure finite and within [`Inputs::PRESSURE`].
    pub fn validate(&self) -> Result<(), VesselError> {
        for (name, v) in Self::NAMES.iter().zip(self.values()) {
            if !v.is_finite() {
                return Err(VesselError::Input {
                    name,
                    value: crate::units::PA_PER_DYN_CM2 * v,
                    reason: "not a finite number",
                });
            }
            if !Self::PRESSURE.within(v) {
                return Err(VesselError::Input {
                    name,
                    value: crate::units::PA_PER_DYN_CM2 * v,
                    reason: "outside the admissible range −50 to 1000 mmHg",
                });
            }
        }
        self.signals.validate()
    }
}

impl Default for Inputs {
    /// The thesis's transient start: 60 mmHg in, 59 mmHg out (ΔP = 1 mmHg), Windkessel
    /// distal pressures 10 mmHg venous and 0 external (ch. 5.3-5.4); control (no
    /// intervention).
    fn default() -> Self {
        Inputs {
            p_in: 60.0 * MMHG,
            p_out: 59.0 * MMHG,
            p_venous: 10.0 * MMHG,
            p_ext: 0.0,
            interventions: Interventions::default(),
            signals: Signals::default(),
        }
    }
}

/// The instance state: everything a step reads and writes (cheap to clone, so a failed
/// step can be undone and an FMU state saved).
#[derive(Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct State {
    pub time: f64,
    pub p: Vec<f64>,
    pub q: Vec<f64>,
    pub a: Vec<f64>,
    pub c: Vec<f64>,
    pub r_inner: Vec<f64>,
    pub r_outer: Vec<f64>,
    /// External pressure at which `a` was solved.
    pub p_ext: f64,
    pub a_prev: Vec<f64>,
    pub q_prev: Vec<f64>,
    /// Previous step length (None: the next step is BDF1).
    pub dt_prev: Option<f64>,
    /// The error-controlled steps' next internal step (None: start from dt_max).
    #[serde(default)]
    pub dt_next: Option<f64>,
    pub p_z: f64,
    /// The perfused tissue's PO₂ [dyn/cm²] (its compartment on; else unused).
    #[serde(default)]
    pub po2: f64,
    /// The metabolic signal's lagged activation (its τ > 0; else unused).
    #[serde(default)]
    pub met_a: f64,
    pub wk: WkHistory,
    /// Boundary pressures the state was last solved for.
    pub inputs: Inputs,
    /// Signalling states: one entry ([`ToneMode::Inlet`]) or one per node (node-wise).
    #[serde(default)]
    pub xi: Vec<signalling::State>,
    /// Filament sliding ū and the mid-wall stretch it was solved with, per node.
    #[serde(default)]
    pub sliding: Vec<SlidingState>,
    /// Rate of area change at fixed pressure from the active state (sliding and
    /// signalling) over the last step, per node [cm²/s]; 0 at a steady state and for the
    /// passive wall. The next step's first linearisation predicts A^n + this · Δt.
    #[serde(default)]
    pub a_rate: Vec<f64>,
    /// Time merged into the history by short and tiny steps since the last regular step
    /// [s] (`transient.rs`); 0 after every regular step.
    #[serde(default)]
    pub merged: f64,
}

// Clone by hand for `clone_from`, which reuses the vectors' memory (the backup of every
// step, [`Vessel::step`], allocates nothing). The pattern names every field without `..`,
// so a new field does not compile until it is copied here too.
impl State {
    /// From `old`, what an internal step's in-place update keeps of the state before it:
    /// every scalar, and A, Q (a regular step moves them to step n − 1) or, for a `merge`
    /// (a short step), A and Q of step n − 1. Everything else the update overwrites.
    pub(super) fn keep_from(&mut self, old: &State, merge: bool) {
        self.scalars_from(old);
        if merge {
            self.a_prev.clone_from(&old.a_prev);
            self.q_prev.clone_from(&old.q_prev);
        } else {
            self.a.clone_from(&old.a);
            self.q.clone_from(&old.q);
        }
    }

    /// Every field of `old` but the per-node vectors (the destructuring names them all,
    /// so a new field is a compile error here; a new vector goes to `clone_from` too).
    fn scalars_from(&mut self, old: &State) {
        let State {
            time,
            p: _,
            q: _,
            a: _,
            c: _,
            r_inner: _,
            r_outer: _,
            p_ext,
            a_prev: _,
            q_prev: _,
            dt_prev,
            dt_next,
            p_z,
            po2,
            met_a,
            wk,
            inputs,
            xi: _,
            sliding: _,
            a_rate: _,
            merged,
        } = old;
        self.time = *time;
        self.p_ext = *p_ext;
        self.dt_prev = *dt_prev;
        self.dt_next = *dt_next;
        self.p_z = *p_z;
        self.po2 = *po2;
        self.met_a = *met_a;
        self.wk = *wk;
        self.inputs = *inputs;
        self.merged = *merged;
    }
}

impl Clone for State {
    fn clone(&self) -> Self {
        let mut s = State::default();
        s.clone_from(self);
        s
    }

    fn clone_from(&mut self, source: &Self) {
        self.scalars_from(source);
        self.p.clone_from(&source.p);
        self.q.clone_from(&source.q);
        self.a.clone_from(&source.a);
        self.c.clone_from(&source.c);
        self.r_inner.clone_from(&source.r_inner);
        self.r_outer.clone_from(&source.r_outer);
        self.a_prev.clone_from(&source.a_prev);
        self.q_prev.clone_from(&source.q_prev);
        self.xi.clone_from(&source.xi);
        self.sliding.clone_from(&source.sliding);
        self.a_rate.clone_from(&source.a_rate);
    }
}
