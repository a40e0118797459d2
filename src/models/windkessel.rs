//! A three-element Windkessel alone (thesis eqs 2.71-2.73: Z_art from the inlet to node
//! Z, R_VB from Z to the venous pressure, C at Z), the second [`Model`] of the FMI layer:
//! a lumped terminal for circulation models, and the proof that the layer serves more
//! than the vessel (docs/model-card.md §6c). It reuses the vessel's Windkessel row
//! ([`crate::windkessel`]) with the same variable-step BDF2 ([`Bdf`]).

use crate::bounds::short as num;
use crate::fluid::Bdf;
use crate::fmi::logger::Logger;
use crate::fmi::model::{self, Identity, Interface, Model, ModelState, StateFields, Var};
use crate::fmi::status::Api;
use crate::model_description;
use crate::models::lumped::{self, Role};
use crate::params::{Numerics, Windkessel};
use crate::units::{Unit, MMHG};
use crate::vessel::{tiny_after, Inputs, MAX_SUBSTEPS};
use crate::windkessel::WkHistory;
use serde::{Deserialize, Serialize};
use std::any::Any;
use std::sync::Arc;
use std::sync::OnceLock;

/// Parameters (internal CGS units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WkParams {
    pub z_art: f64,
    pub r_vb: f64,
    pub c_wk: f64,
    pub dt_max: f64,
}

impl Default for WkParams {
    /// A human systemic circulation: Z = 0.05, R = 1 mmHg·s/mL, C = 1.5 mL/mmHg
    /// (typical values of Westerhof, Lankhaar & Westerhof 2009, Med Biol Eng Comput
    /// 47:131, their Table 1), so τ = C·Z·R/(Z + R) ≈ 0.071 s.
    fn default() -> Self {
        let mmhg_s_per_ml = MMHG; // dyn·s/cm⁵
        WkParams {
            z_art: 0.05 * mmhg_s_per_ml,
            r_vb: 1.0 * mmhg_s_per_ml,
            c_wk: 1.5 / MMHG,
            dt_max: 1e-3,
        }
    }
}

impl WkParams {
    fn row(&self) -> Windkessel {
        Windkessel {
            enabled: true,
            z_art: self.z_art,
            r_vb: self.r_vb,
            c_wk: self.c_wk,
        }
    }
}

/// Inputs (and their rates): inlet and venous pressure.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WkInputs {
    pub p_in: f64,
    pub p_venous: f64,
}

impl WkInputs {
    /// No change (the input derivatives' rest).
    pub const ZERO: WkInputs = WkInputs {
        p_in: 0.0,
        p_venous: 0.0,
    };
}

impl Default for WkInputs {
    fn default() -> Self {
        WkInputs {
            p_in: 100.0 * MMHG,
            p_venous: 5.0 * MMHG,
        }
    }
}

impl WkInputs {
    fn advanced(&self, rate: &WkInputs, t: f64) -> WkInputs {
        WkInputs {
            p_in: self.p_in + rate.p_in * t,
            p_venous: self.p_venous + rate.p_venous * t,
        }
    }
}

/// The solution: time, the capacitor's pressure history (x = P_Z, the external
/// pressure being 0) and the last step length (None before the first: BDF1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WkSolution {
    pub time: f64,
    pub hist: WkHistory,
    pub dt_prev: Option<f64>,
}

/// The Windkessel's part of an FMU state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WkState {
    pub params: WkParams,
    pub inputs: WkInputs,
    pub rates: WkInputs,
    pub solution: Option<WkSolution>,
}

/// What the outputs are read from: the parameters, the current inputs and P_Z.
pub struct Now {
    p: WkParams,
    i: WkInputs,
    p_z: f64,
}

type Row = lumped::Row<WkParams, WkInputs, Now>;

const ROLES: &[Row] = &[
    Row {
        name: "p_in",
        unit: Some(Unit::Pressure),
        description: "Pressure at the inlet (the upstream end of Z_art)",
        range: Some(Inputs::PRESSURE),
        role: Role::Input(|i| i.p_in, |i, v| i.p_in = v),
    },
    Row {
        name: "p_venous",
        unit: Some(Unit::Pressure),
        description: "Venous pressure distal to R_VB",
        range: Some(Inputs::PRESSURE),
        role: Role::Input(|i| i.p_venous, |i, v| i.p_venous = v),
    },
    Row {
        name: "q_in",
        unit: Some(Unit::Flow),
        description: "Flow into the inlet, through Z_art (eq 2.71)",
        range: None,
        role: Role::Output(|n| n.p.row().q_art(n.i.p_in, n.p_z)),
    },
    Row {
        name: "q_venous",
        unit: Some(Unit::Flow),
        description: "Flow through R_VB into the venous side (eq 2.72)",
        range: None,
        role: Role::Output(|n| n.p.row().q_venous(n.p_z, n.i.p_venous)),
    },
    Row {
        name: "p_wk",
        unit: Some(Unit::Pressure),
        description: "Pressure at node Z, on the compliance",
        range: None,
        role: Role::Output(|n| n.p_z),
    },
    Row {
        name: "z_art",
        unit: Some(Unit::Resistance),
        description: "Characteristic resistance Z_art",
        range: Some(Windkessel::RESISTANCE),
        role: Role::Parameter(|p| p.z_art, |p, v| p.z_art = v),
    },
    Row {
        name: "r_vb",
        unit: Some(Unit::Resistance),
        description: "Peripheral resistance R_VB",
        range: Some(Windkessel::RESISTANCE),
        role: Role::Parameter(|p| p.r_vb, |p, v| p.r_vb = v),
    },
    Row {
        name: "c_wk",
        unit: Some(Unit::Compliance),
        description: "Compliance C",
        range: Some(Windkessel::COMPLIANCE),
        role: Role::Parameter(|p| p.c_wk, |p, v| p.c_wk = v),
    },
    Row {
        name: "dt_max",
        unit: Some(Unit::Time),
        description: "Largest internal time step (variable-step BDF2)",
        range: Some(Numerics::DT_MAX),
        role: Role::Parameter(|p| p.dt_max, |p, v| p.dt_max = v),
    },
];

/// The Windkessel's identity, variables and model descriptions.
pub fn interface() -> &'static Arc<Interface> {
    static IT: OnceLock<Arc<Interface>> = OnceLock::new();
    IT.get_or_init(|| {
        let identity = Identity {
            name: "Windkessel3".into(),
            description: "Three-element Windkessel (Z_art, R_VB, C; eqs 2.71-2.73 of the self-regulated vessel's thesis): a lumped terminal, served by the same FMI layer as SelfRegulatedVessel".into(),
            experiment: ["0".into(), "2".into(), "0.001".into()],
        };
        // the flows through Z_art and R_VB follow the port pressures at once
        let vars = lumped::variables(
            ROLES,
            &WkParams::default(),
            &WkInputs::default(),
            &["q_in", "q_venous"],
        );
        Arc::new(model_description::interface(identity, vars))
    })
}

/// Every variable (both interfaces).
pub fn all_variables() -> &'static [Var] {
    &interface().vars
}

/// The GUID (FMI 2.0) or instantiationToken (FMI 3.0).
pub fn token(api: Api) -> &'static str {
    interface().token(api)
}

/// The GUID of the FMI 2.0 interface.
pub fn guid() -> &'static str {
    token(Api::Fmi2)
}

/// The Windkessel behind the FMI layer.
pub struct WindkesselModel {
    params: WkParams,
    inputs: WkInputs,
    rates: WkInputs,
    solution: Option<WkSolution>,
}

impl Default for WindkesselModel {
    fn default() -> Self {
        WindkesselModel {
            params: WkParams::default(),
            inputs: WkInputs::default(),
            rates: WkInputs::ZERO,
            solution: None,
        }
    }
}

/// The steady P_Z: the resistive divider (the row with no time derivative).
fn steady_p_z(p: &WkParams, i: &WkInputs) -> f64 {
    let row = p
        .row()
        .z_row(&Bdf::steady(), &WkHistory::default(), i.p_venous, 0.0);
    (row.rhs - row.c_out * i.p_in) / row.c_z
}

/// One BDF step of length `dt` to the inputs `end` (eq 2.73 in the row of node Z).
fn bdf_step(p: &WkParams, s: &mut WkSolution, end: &WkInputs, dt: f64) {
    let bdf = Bdf::new(dt, s.dt_prev);
    let row = p.row().z_row(&bdf, &s.hist, end.p_venous, 0.0);
    let p_z = (row.rhs - row.c_out * end.p_in) / row.c_z;
    s.hist = WkHistory {
        x_now: p_z,
        x_prev: s.hist.x_now,
    };
    s.dt_prev = Some(dt);
    s.time += dt;
}

impl Model for WindkesselModel {
    fn interface(&self) -> Arc<Interface> {
        interface().clone()
    }

    fn len(&self, _: &Var) -> usize {
        1
    }

    fn built(&self) -> bool {
        self.solution.is_some()
    }

    fn build(&mut self, start_time: f64) -> Result<(), String> {
        let p_z = steady_p_z(&self.params, &self.inputs);
        self.solution = Some(WkSolution {
            time: start_time,
            hist: WkHistory {
                x_now: p_z,
                x_prev: p_z,
            },
            dt_prev: None,
        });
        Ok(())
    }

    fn initialised_note(&self) -> String {
        "initialised: steady state for the initial inputs".into()
    }

    fn get(&self, vars: &[&Var], out: &mut Vec<f64>) {
        let now = self.solution.map(|s| Now {
            p: self.params,
            i: self.inputs,
            p_z: s.hist.x_now,
        });
        for v in vars {
            out.push(lumped::read(
                &ROLES[v.key],
                &self.params,
                &self.inputs,
                now.as_ref(),
            ));
        }
    }

    fn set(&mut self, writes: &[(&Var, f64)], stepping: bool) -> Result<(), String> {
        let (params, inputs, changed) = lumped::written(ROLES, &self.params, &self.inputs, writes);
        if !stepping && changed {
            self.solution = None;
        }
        self.params = params;
        self.inputs = inputs;
        Ok(())
    }

    fn set_rates(&mut self, writes: &[(&Var, f64)]) {
        lumped::write_rates(ROLES, &mut self.rates, writes);
    }

    fn time(&self) -> Option<f64> {
        self.solution.map(|s| s.time)
    }

    /// Equal internal steps of at most dt_max, the inputs ramped by their rates. The
    /// tolerance changes nothing: the steps are BDF2 at dt_max (model card §6c).
    fn step(&mut self, h: f64, _: Option<f64>, _: &Logger, _: &str) -> Result<(), String> {
        let n = (h / self.params.dt_max).ceil().max(1.0);
        if n > MAX_SUBSTEPS {
            return Err(format!(
                "{} internal steps of at most dt_max = {} s, more than {}: retry with a smaller communicationStepSize",
                num(n),
                num(self.params.dt_max),
                num(MAX_SUBSTEPS)
            ));
        }
        let end = self.inputs.advanced(&self.rates, h);
        let limit = Inputs::PRESSURE;
        if !(limit.within(end.p_in) && limit.within(end.p_venous)) {
            return Err(format!(
                "the inputs leave the admissible range −50 to 1000 mmHg by the step's end (p_in = {} Pa, p_venous = {} Pa)",
                num(end.p_in * Unit::Pressure.si_per_cgs()),
                num(end.p_venous * Unit::Pressure.si_per_cgs())
            ));
        }
        let s = self
            .solution
            .as_mut()
            .expect("the layer steps a built model");
        // a master's floating-point remainder: P_Z held and the time passed, as the
        // vessel and the network do (BDF2 would weigh the history by 1/h, and overflow)
        if tiny_after(h, s.dt_prev, self.params.dt_max) {
            s.time += h;
            self.inputs = end;
            self.rates = WkInputs::ZERO;
            return Ok(());
        }
        let (t0, dt) = (s.time, h / n);
        for k in 1..=n as usize {
            let at = self.inputs.advanced(&self.rates, k as f64 * dt);
            bdf_step(&self.params, s, &at, dt);
        }
        s.time = t0 + h;
        self.inputs = end;
        self.rates = WkInputs::ZERO;
        Ok(())
    }

    fn reset(&mut self) {
        *self = WindkesselModel::default();
    }

    fn save(&self) -> ModelState {
        Box::new(WkState {
            params: self.params,
            inputs: self.inputs,
            rates: self.rates,
            solution: self.solution,
        })
    }

    fn restore(&mut self, state: &dyn Any) -> Result<(), String> {
        let s: &WkState = model::downcast(state, "Windkessel3")?;
        self.params = s.params;
        self.inputs = s.inputs;
        self.rates = s.rates;
        self.solution = s.solution;
        Ok(())
    }

    fn state_fields(&self, state: &dyn Any) -> Result<StateFields, String> {
        model::to_fields(model::downcast::<WkState>(state, "Windkessel3")?)
    }

    fn state_from_fields(&self, fields: StateFields) -> Result<ModelState, String> {
        let s: WkState = model::from_fields(fields)?;
        let finite = [
            s.params.z_art,
            s.params.r_vb,
            s.params.c_wk,
            s.params.dt_max,
            s.inputs.p_in,
            s.inputs.p_venous,
            s.rates.p_in,
            s.rates.p_venous,
        ]
        .into_iter()
        .chain(
            s.solution
                .iter()
                .flat_map(|x| [x.time, x.hist.x_now, x.hist.x_prev]),
        )
        .all(f64::is_finite);
        let ranged = lumped::parameters_in_range(ROLES, &s.params);
        if !finite
            || !ranged
            || s.solution
                .is_some_and(|x| x.dt_prev.is_some_and(|d| d <= 0.0))
        {
            return Err("FMU state holds non-finite or inadmissible values".into());
        }
        Ok(Box::new(s))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// P_Z after `t` of a constant inlet step from the steady state at `p0`: the exact
    /// solution of C dP_Z/dt = (p_in − P_Z)/Z − (P_Z − p_v)/R.
    fn exact(p: &WkParams, p0: &WkInputs, i: &WkInputs, t: f64) -> f64 {
        let tau = p.c_wk * p.z_art * p.r_vb / (p.z_art + p.r_vb);
        let (from, to) = (steady_p_z(p, p0), steady_p_z(p, i));
        to + (from - to) * (-t / tau).exp()
    }

    fn run(dt_max: f64) -> f64 {
        let mut m = WindkesselModel {
            params: WkParams {
                dt_max,
                ..WkParams::default()
            },
            ..WindkesselModel::default()
        };
        m.build(0.0).unwrap();
        let p0 = m.inputs;
        m.inputs.p_in = 140.0 * MMHG;
        for _ in 0..10 {
            m.step(
                0.01,
                None,
                &Logger::new(crate::fmi::logger::Sink::None, "", false),
                "",
            )
            .unwrap();
        }
        let want = exact(&m.params, &p0, &m.inputs, 0.1);
        (m.solution.unwrap().hist.x_now - want) / (want - steady_p_z(&m.params, &p0))
    }

    #[test]
    fn a_tiny_last_step_holds_p_z_and_lets_the_time_pass() {
        // found by the model_calls fuzz target: a step of 1.5e-291 s after 6 ms ones
        // gave P_Z = -inf (1/h in the BDF2 history)
        let log = Logger::new(crate::fmi::logger::Sink::None, "", false);
        let mut m = WindkesselModel::default();
        m.build(0.0).unwrap();
        m.inputs.p_in = 140.0 * MMHG;
        m.step(0.006, None, &log, "").unwrap();
        let held = m.solution.unwrap().hist.x_now;
        m.inputs.p_in = 560.0 * MMHG;
        m.step(1.5e-291, None, &log, "").unwrap();
        let s = m.solution.unwrap();
        assert_eq!((s.hist.x_now, s.time), (held, 0.006 + 1.5e-291));
        // and the next regular step is BDF2 over the last regular one, finite
        m.step(0.006, None, &log, "").unwrap();
        assert!(m.solution.unwrap().hist.x_now.is_finite());
    }

    #[test]
    fn the_steady_state_is_the_resistive_divider() {
        let (p, i) = (WkParams::default(), WkInputs::default());
        let want = i.p_venous + (i.p_in - i.p_venous) * p.r_vb / (p.z_art + p.r_vb);
        assert!((steady_p_z(&p, &i) - want).abs() < 1e-9 * want);
    }

    #[test]
    fn a_pressure_step_relaxes_as_the_exact_exponential_at_second_order() {
        // error relative to the jump: BDF2 (one BDF1 start) at dt = τ/71 and τ/142
        let (coarse, fine) = (run(1e-3), run(5e-4));
        assert!(coarse.abs() < 1e-3, "{coarse}");
        let order = (coarse / fine).abs().log2();
        assert!(
            (1.8..2.3).contains(&order),
            "order {order} ({coarse}, {fine})"
        );
    }
}
