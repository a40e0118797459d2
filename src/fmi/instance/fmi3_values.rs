//! What only the FMI 3.0 layer asks of an instance: Configuration Mode, the variables
//! beyond the shared table (`time`, the structural parameter `n_nodes`, the per-node
//! arrays), values of several variables in one flat array, and the FMI 3.0 rule that
//! structural parameters change only before initialisation.

use super::{allowed, Instance, Phase};
use crate::fmi::status::{Status, OK};
use crate::variables::fmi3::{self as extras, Extra};
use crate::variables::{self, Kind};

pub fn name(e: Extra) -> &'static str {
    match e {
        Extra::Time => extras::TIME,
        Extra::NNodes => extras::N_NODES,
        Extra::Array(a) => a.name,
    }
}

/// The FMI 3.0 type of an FMI 3.0-only variable.
pub fn type_name(e: Extra) -> &'static str {
    match e {
        Extra::NNodes => "UInt64",
        Extra::Time | Extra::Array(_) => "Float64",
    }
}

/// The phases in which FMI 3.0 lets structural parameters change.
const STRUCTURAL: &[Phase] = &[Phase::Instantiated, Phase::ConfigurationMode];

impl Instance {
    /// fmi3EnterConfigurationMode (from Instantiated: the structural parameters are
    /// fixed, so there is no Reconfiguration Mode).
    pub fn enter_configuration(&mut self) -> Status {
        let call = self.api.call("EnterConfigurationMode");
        if let Err(s) = self.check(&call, allowed::ENTER_CONFIGURATION) {
            return s;
        }
        self.phase = Phase::ConfigurationMode;
        self.log.event("entered configuration mode");
        OK
    }

    pub fn exit_configuration(&mut self) -> Status {
        let call = self.api.call("ExitConfigurationMode");
        if let Err(s) = self.check(&call, allowed::EXIT_CONFIGURATION) {
            return s;
        }
        self.phase = Phase::Instantiated;
        self.log.event("left configuration mode");
        OK
    }

    fn unknown_vr(&self, call: &str, vr: u32) -> Status {
        self.fail(
            call,
            &format!(
                "value reference {vr} does not exist (valid: {})",
                extras::valid_range()
            ),
        )
    }

    fn wrong_type(&self, call: &str, vr: u32, e: Extra, kind: &str) -> Status {
        self.fail(
            call,
            &format!("`{}` (vr {vr}) is {}, not {kind}", name(e), type_name(e)),
        )
    }

    /// fmi3Get{Float64,Int32,Boolean}: the values of `vrs` appended to `out` in order,
    /// an array variable contributing one value per node.
    pub fn get_flat(&mut self, call: &str, kind: Kind, vrs: &[u32], out: &mut Vec<f64>) -> Status {
        if let Err(s) = self.check(call, allowed::GET) {
            return s;
        }
        let mut batch_start = 0;
        for (i, &vr) in vrs.iter().enumerate() {
            if !extras::exists(vr) {
                return self.unknown_vr(call, vr);
            }
            let Some(e) = extras::extra(vr) else { continue };
            // the table's variables before this one, in one call (one outputs evaluation)
            let s = self.get_table(call, kind, &vrs[batch_start..i], out);
            if s != OK {
                return s;
            }
            batch_start = i + 1;
            if kind != Kind::Real {
                return self.wrong_type(call, vr, e, self.api.type_name(kind));
            }
            match e {
                Extra::Time => out.push(self.last_successful_time()),
                Extra::NNodes => return self.wrong_type(call, vr, e, "Float64"),
                Extra::Array(a) => {
                    let params = self.params;
                    let vessel = match self.built_vessel(call) {
                        Ok(v) => v,
                        Err(s) => return s,
                    };
                    let si = a.unit.map_or(1.0, |u| u.si_per_cgs());
                    out.extend((a.get)(vessel.state(), &params).iter().map(|x| x * si));
                }
            }
        }
        self.get_table(call, kind, &vrs[batch_start..], out)
    }

    fn get_table(&mut self, call: &str, kind: Kind, vrs: &[u32], out: &mut Vec<f64>) -> Status {
        if vrs.is_empty() {
            return OK;
        }
        let mut values = vec![0.0; vrs.len()];
        let s = self.get(call, kind, vrs, &mut values);
        if s == OK {
            out.extend(values);
        }
        s
    }

    /// fmi3Set{Float64,Int32,Boolean}: one value per value reference (the arrays are
    /// outputs); structural parameters only in Instantiated and Configuration Mode.
    pub fn set_flat(&mut self, call: &str, kind: Kind, vrs: &[u32], values: &[f64]) -> Status {
        if let Err(s) = self.check(call, allowed::SET) {
            return s;
        }
        for &vr in vrs {
            if !extras::exists(vr) {
                return self.unknown_vr(call, vr);
            }
            match extras::extra(vr) {
                Some(Extra::Time) => {
                    return self.fail(call, "`time` is the independent variable and cannot be set")
                }
                Some(Extra::Array(a)) => {
                    return self.fail(
                        call,
                        &format!("`{}` is an output and cannot be set", a.name),
                    )
                }
                Some(e @ Extra::NNodes) => {
                    return self.wrong_type(call, vr, e, self.api.type_name(kind))
                }
                None => {}
            }
            let v = &variables::TABLE[vr as usize];
            if extras::is_structural(v.name) && !STRUCTURAL.contains(&self.phase) {
                return self.structural_fixed(call, v.name);
            }
        }
        self.set(call, kind, vrs, values)
    }

    fn structural_fixed(&self, call: &str, name: &str) -> Status {
        self.fail(
            call,
            &format!(
                "`{name}` is a structural parameter: it can only be set in the Instantiated state or Configuration Mode (state is {:?})",
                self.phase
            ),
        )
    }

    /// fmi3GetUInt64: only `n_nodes`.
    pub fn get_n_nodes(&self, call: &str, vrs: &[u32], out: &mut [u64]) -> Status {
        if let Err(s) = self.check(call, allowed::GET) {
            return s;
        }
        for (&vr, slot) in vrs.iter().zip(out.iter_mut()) {
            if vr != extras::n_nodes_vr() {
                return self.absent_type(call, "UInt64", &[vr]);
            }
            *slot = self.params.numerics.n_elements as u64 + 1;
        }
        OK
    }

    /// fmi3SetUInt64: only `n_nodes`, which sets n_elements = n_nodes - 1.
    pub fn set_n_nodes(&mut self, call: &str, vrs: &[u32], values: &[u64]) -> Status {
        if let Err(s) = self.check(call, allowed::SET) {
            return s;
        }
        let mut elements = Vec::with_capacity(vrs.len());
        for (&vr, &n) in vrs.iter().zip(values) {
            if vr != extras::n_nodes_vr() {
                return self.absent_type(call, "UInt64", &[vr]);
            }
            if !STRUCTURAL.contains(&self.phase) {
                return self.structural_fixed(call, extras::N_NODES);
            }
            let (_, v) = variables::by_name("n_elements").expect("n_elements in the table");
            let ok = n >= 1 && v.admissible((n - 1) as f64).is_ok();
            if !ok {
                let (lo, hi) = v.si_range().expect("n_elements has a range");
                return self.fail(
                    call,
                    &format!(
                        "`n_nodes` = {n} is invalid: must be in [{}, {}] (n_elements + 1); nothing was changed",
                        lo + 1.0,
                        hi + 1.0
                    ),
                );
            }
            elements.push((n - 1) as f64);
        }
        let vr = variables::by_name("n_elements").expect("n_elements").0;
        let vrs = vec![vr; elements.len()];
        self.set(call, Kind::Integer, &vrs, &elements)
    }
}
