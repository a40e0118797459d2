//! A network segment as the vessel the engine steps: its length, elements and wall law,
//! and the network's blood, from the file's SI units into the vessel's CGS parameters
//! (`docs/model-card-network.md` §3).

use super::topology::{Network, Segment, WallLaw};
use crate::params::{LinearWallParams, Params};
use crate::units::Unit;
use crate::viscosity::ViscosityLaw;

impl Segment {
    /// The load-free outer radius of `preset` [m] (an `hgo` segment's radius where the
    /// file gives no `Rlf`); None if there is no such preset.
    pub fn preset_radius(preset: &str) -> Option<f64> {
        let p = (crate::presets::by_name_preset(preset)?.params)();
        Some(Unit::Length.si_per_cgs() * p.geometry.r_outer_lf)
    }

    /// A bed's segment: `n_parallel` vessels of `preset` with the preset's length,
    /// load-free outer radius and elements, from node 0 to 1 at no external pressure
    /// (the caller places it); None if there is no such preset.
    pub fn bed(label: String, preset: &str, n_parallel: f64) -> Option<Segment> {
        let p = (crate::presets::by_name_preset(preset)?.params)();
        let r = Segment::preset_radius(preset)?;
        Some(Segment {
            label,
            line: 0,
            from: 0,
            to: 1,
            length: Unit::Length.si_per_cgs() * p.geometry.length,
            r_proximal: r,
            r_distal: r,
            elements: p.numerics.n_elements,
            p_ext: 0.0,
            wall: WallLaw::Hgo {
                preset: preset.to_string(),
                r_outer_lf: None,
                parameters: Vec::new(),
            },
            n_parallel,
            signals: Default::default(),
        })
    }

    /// The vessel's parameters of this segment in `network`, from `base` (numerics such
    /// as dt_max): a passive vessel with the linear-elastic wall, or the thesis's HGO
    /// wall of a preset with its tone (its load-free outer radius the file's `Rlf` where
    /// given). One vessel (n_parallel 1) without its own Windkessel either way: the
    /// network closes its ends.
    pub fn vessel_params(&self, network: &Network, base: &Params) -> Result<Params, String> {
        let mut p = match &self.wall {
            WallLaw::Linear { young, h0 } => {
                let mut p = *base;
                p.active = false;
                p.linear_wall = Some(LinearWallParams {
                    young: Unit::Pressure.from_si(*young),
                    h0: Unit::Length.from_si(*h0),
                    r_proximal: Unit::Length.from_si(self.r_proximal),
                    r_distal: Unit::Length.from_si(self.r_distal),
                });
                p
            }
            WallLaw::Hgo {
                preset,
                r_outer_lf,
                parameters,
            } => {
                let found = crate::presets::by_name_preset(preset)
                    .ok_or_else(|| format!("{}: no preset {preset:?}", self.label))?;
                let mut p = (found.params)();
                p.numerics = base.numerics;
                for (name, x) in parameters {
                    let (set, _) = parameter(name)?;
                    set(&mut p, x / si_per_cgs(name));
                }
                if let Some(r) = r_outer_lf {
                    p.geometry.r_outer_lf = Unit::Length.from_si(*r);
                }
                p
            }
        };
        p.windkessel.enabled = false;
        p.n_parallel = 1.0;
        p.geometry.length = Unit::Length.from_si(self.length);
        p.numerics.n_elements = self.elements;
        p.blood.rho = Unit::Density.from_si(network.rho);
        p.blood.mu = Unit::Viscosity.from_si(network.mu);
        p.blood.viscosity_law = ViscosityLaw::Constant;
        self.signals.apply(&mut p, self.n_parallel);
        // a parameter the network sets itself (the segment's length, elements, blood,
        // count, Windkessel, signals, numerics) is refused, never silently replaced
        if let WallLaw::Hgo { parameters, .. } = &self.wall {
            for (name, x) in parameters {
                let (_, get) = parameter(name)?;
                let x = x / si_per_cgs(name);
                if get(&p) != x && !(get(&p) - x).abs().le(&(1e-12 * x.abs())) {
                    return Err(format!(
                        "{} (line {}): parameter `{name}` is set by the network (use the file's own key: `L`, `M`, `n_parallel`, `blood`, `shear`, `metabolic`, `tissue`, `co2`, `solver`)",
                        self.label, self.line
                    ));
                }
            }
        }
        p.validate()
            .map_err(|e| format!("{} (line {}): {e}", self.label, self.line))?;
        Ok(p)
    }
}

/// The vessel FMU's parameters of each signal a segment's vessels may carry, which a
/// network FMU publishes per segment (the tissue's are the network's or the bed's whole
/// tissue, not one vessel's, and stay the file's).
const SIGNAL_PARAMETERS: [(&str, &[&str]); 4] = [
    ("shear", &["k_shear", "n_shear", "gain_shear"]),
    (
        "metabolic",
        &["k_po2_met", "n_po2_met", "gain_met", "tau_met"],
    ),
    ("co2", &["k_co2", "n_co2", "gain_co2"]),
    ("sympathetic", &["gain_sympathetic"]),
];

impl Segment {
    /// What a network FMU lets a user set in this segment (docs/model-card-network.md §5):
    /// an `hgo` segment's file `parameters`, then the constants of the signals it carries,
    /// each the vessel FMU's variable with its value [internal units], in a fixed order.
    pub fn tunables(&self) -> Vec<(&'static crate::variables::Variable, f64)> {
        let WallLaw::Hgo { parameters, .. } = &self.wall else {
            return Vec::new();
        };
        let mut out: Vec<_> = parameters
            .iter()
            .filter_map(|(name, x)| {
                let (_, v) = crate::variables::by_name(name)?;
                Some((v, x / v.si_per_cgs()))
            })
            .collect();
        let mut p = Params::default();
        self.signals.apply(&mut p, 1.0);
        let on = [
            p.shear.enabled,
            p.metabolic.enabled,
            p.co2.enabled,
            p.sympathetic.enabled,
        ];
        for ((_, names), on) in SIGNAL_PARAMETERS.iter().zip(on) {
            for name in names.iter().filter(|_| on) {
                if let Some((
                    _,
                    v @ crate::variables::Variable {
                        role: crate::variables::Role::Parameter { get, .. },
                        ..
                    },
                )) = crate::variables::by_name(name)
                {
                    out.push((v, get(&p)));
                }
            }
        }
        out
    }

    /// Set this segment's tunable `j` (of [`Segment::tunables`]) to `x` [internal units].
    pub fn tune(&mut self, j: usize, x: f64) -> Result<(), String> {
        let Some(&(v, _)) = self.tunables().get(j) else {
            return Err(format!("{}: no tunable parameter {j}", self.label));
        };
        let crate::variables::Role::Parameter { set, .. } = v.role else {
            return Err(format!("`{}` is not a parameter of the vessel FMU", v.name));
        };
        if let WallLaw::Hgo { parameters, .. } = &mut self.wall {
            if let Some(entry) = parameters.iter_mut().find(|(n, _)| n == v.name) {
                entry.1 = x * v.si_per_cgs();
                return Ok(());
            }
        }
        // a signal's constant: through the vessel's parameters and back into the signals
        let s = &mut self.signals;
        let mut p = Params {
            shear: s.shear,
            metabolic: s.metabolic,
            co2: s.co2,
            sympathetic: s.sympathetic,
            ..Params::default()
        };
        set(&mut p, x);
        (s.shear, s.metabolic, s.co2, s.sympathetic) = (p.shear, p.metabolic, p.co2, p.sympathetic);
        Ok(())
    }
}

/// The setter and getter of the vessel FMU's parameter `name` (checked when read).
#[allow(clippy::type_complexity)]
fn parameter(name: &str) -> Result<(fn(&mut Params, f64), fn(&Params) -> f64), String> {
    match crate::variables::by_name(name).map(|(_, v)| v.role) {
        Some(crate::variables::Role::Parameter { get, set }) => Ok((set, get)),
        _ => Err(format!("`{name}` is not a parameter of the vessel FMU")),
    }
}

/// SI per internal unit of the vessel FMU's variable `name` (1 if unknown).
fn si_per_cgs(name: &str) -> f64 {
    crate::variables::by_name(name).map_or(1.0, |(_, v)| v.si_per_cgs())
}
