//! A network segment as the vessel the engine steps: its length, elements and wall law,
//! and the network's blood, from the file's SI units into the vessel's CGS parameters
//! (`docs/model-card-network.md` §3).

use super::topology::{Network, Segment, WallLaw};
use crate::params::{LinearWallParams, Params};
use crate::units::Unit;
use crate::viscosity::ViscosityLaw;

/// Internal (CGS) value of an SI value in `unit`.
fn cgs(si: f64, unit: Unit) -> f64 {
    si / unit.si_per_cgs()
}

impl Segment {
    /// The vessel's parameters of this segment in `network`, from `base` (numerics such
    /// as dt_max): a passive vessel with the linear-elastic wall. An HGO segment takes
    /// its wall from a preset, which the file does not give it yet (issue 17).
    pub fn vessel_params(&self, network: &Network, base: &Params) -> Result<Params, String> {
        let WallLaw::Linear { young, h0 } = self.wall else {
            return Err(format!(
                "{} (line {}): an HGO segment needs its wall from a preset, which network files do not give yet: use `wall: linear`",
                self.label, self.line
            ));
        };
        let mut p = *base;
        p.active = false;
        p.windkessel.enabled = false;
        p.n_parallel = 1.0;
        p.geometry.length = cgs(self.length, Unit::Length);
        p.numerics.n_elements = self.elements;
        p.blood.rho = cgs(network.rho, Unit::Density);
        p.blood.mu = cgs(network.mu, Unit::Viscosity);
        p.blood.viscosity_law = ViscosityLaw::Constant;
        p.linear_wall = Some(LinearWallParams {
            young: cgs(young, Unit::Pressure),
            h0: cgs(h0, Unit::Length),
            r_proximal: cgs(self.r_proximal, Unit::Length),
            r_distal: cgs(self.r_distal, Unit::Length),
        });
        p.validate()
            .map_err(|e| format!("{} (line {}): {e}", self.label, self.line))?;
        Ok(p)
    }
}
