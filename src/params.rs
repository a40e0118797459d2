//! Every model parameter in one struct (internal CGS units), with the defaults of
//! model card §0 (sections 3-6 of the model of record), JSON load/save and validation.

pub use crate::bounds::ParamError;
use crate::bounds::{check, Range};
use crate::chemomech::ChemoParams;
use crate::signalling::SignallingParams;
use crate::signals::co2::Co2Params;
use crate::signals::metabolic::{MetabolicParams, TissueParams};
use crate::signals::shear::ShearParams;
use crate::signals::sympathetic::SympatheticParams;
use crate::viscosity::{Viscosity, ViscosityLaw};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Vessel geometry (Table 4.1, ch. 5.2.1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Geometry {
    /// Load-free outer radius R_o' [cm].
    pub r_outer_lf: f64,
    /// Thickness-to-mid-radius ratio h_w = η / (R_o' − η/2) [-].
    pub thickness_ratio: f64,
    /// Opening-angle parameter κ = 2π/(2π − ω) [-].
    pub kappa: f64,
    /// Total axial stretch λz = λz,res · λz,ext [-].
    pub lambda_z: f64,
    /// Residual axial stretch λz,res (SF → LF) used by eq 2.78 [-].
    pub lambda_z_res: f64,
    /// Vessel length L [cm].
    pub length: f64,
}

impl Default for Geometry {
    fn default() -> Self {
        Geometry {
            r_outer_lf: 0.01,
            thickness_ratio: 0.299,
            kappa: 1.373,
            lambda_z: 1.179,
            lambda_z_res: 1.0,
            length: 0.1,
        }
    }
}

impl Geometry {
    /// Load-free wall thickness η [cm], from R_o' and h_w.
    pub fn thickness_lf(&self) -> f64 {
        self.thickness_ratio * self.r_outer_lf / (1.0 + 0.5 * self.thickness_ratio)
    }
    /// Load-free inner radius R_i' [cm].
    pub fn r_inner_lf(&self) -> f64 {
        self.r_outer_lf - self.thickness_lf()
    }
    /// Stress-free inner radius R_i (eq 2.78, with H = η).
    pub fn r_inner_sf(&self) -> f64 {
        let h = self.thickness_lf();
        0.5 * self.kappa * self.lambda_z_res * (h + 2.0 * self.r_inner_lf()) - 0.5 * h
    }
}

/// Passive HGO wall material (eq 2.47, Table 4.1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Material {
    /// Isotropic (neo-Hookean) modulus c [dyn/cm²].
    pub c: f64,
    /// Fibre modulus k1 [dyn/cm²].
    pub k1: f64,
    /// Fibre exponent k2 [-].
    pub k2: f64,
    /// Fibre interpolation α ∈ [0, 1] [-].
    pub alpha: f64,
    /// Fibre angle φ to the circumferential direction [rad].
    pub phi: f64,
}

impl Default for Material {
    fn default() -> Self {
        Material {
            c: 3.38e4,
            k1: 3.15e4,
            k2: 0.262,
            alpha: 0.0,
            phi: 0.0,
        }
    }
}

/// Blood properties (model card §3 decision).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Blood {
    /// Density ρ [g/cm³].
    pub rho: f64,
    /// Dynamic viscosity μ [P] (with the constant law).
    pub mu: f64,
    /// Viscosity law of the friction term (constant `mu`, the thesis, by default).
    pub viscosity_law: ViscosityLaw,
    /// Plasma viscosity [P] (Pries 1992 law).
    pub mu_plasma: f64,
    /// Discharge haematocrit [-] (Pries 1992 law).
    pub hematocrit: f64,
}

impl Default for Blood {
    fn default() -> Self {
        Blood {
            rho: 1.06,
            mu: 0.04,
            viscosity_law: ViscosityLaw::Constant,
            mu_plasma: crate::viscosity::MU_PLASMA,
            hematocrit: 0.45,
        }
    }
}

impl Blood {
    /// The viscosity of the friction term, as a function of the lumen area.
    pub fn viscosity(&self) -> Viscosity {
        match self.viscosity_law {
            ViscosityLaw::Constant => Viscosity::Constant(self.mu),
            ViscosityLaw::Pries1992 => Viscosity::Pries1992 {
                mu_plasma: self.mu_plasma,
                hematocrit: self.hematocrit,
            },
        }
    }
}

/// How the Poiseuille friction term of eq 2.56 enters the step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Friction {
    /// Linear in Q^{n+1} with A lagged: limited by accuracy only (model card §3).
    Implicit,
    /// In the explicit right-hand side h (eq 2.58), as the thesis: Δt < ρA/(2πμ).
    Explicit,
}

/// Discretisation settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Numerics {
    /// Number of 1D elements along the vessel.
    pub n_elements: u32,
    /// Largest internal time step [s]; a communication step is cut into sub-steps.
    pub dt_max: f64,
    /// Composite Simpson segments across the wall (even, ≥ 4), used when gauss_points = 0.
    pub simpson_segments: u32,
    /// Gauss-Legendre points across the wall; 0 = composite Simpson (the thesis's rule).
    pub gauss_points: u32,
    /// Linearisation (Picard) passes per time step; 1 is the thesis's scheme.
    pub picard_passes: u32,
    /// Friction treatment.
    pub friction: Friction,
}

impl Default for Numerics {
    fn default() -> Self {
        Numerics {
            n_elements: 10,
            dt_max: 5e-4,
            simpson_segments: 8,
            gauss_points: 4,
            picard_passes: 1,
            friction: Friction::Implicit,
        }
    }
}

/// Three-element Windkessel downstream of the vessel (ch. 2.3, 2.4.3, 5.4).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Windkessel {
    /// Attach the Windkessel (then `p_out` is unused and `p_venous`, `p_ext` drive it).
    pub enabled: bool,
    /// Characteristic (arterial) resistance Z_art [dyn·s/cm⁵].
    pub z_art: f64,
    /// Peripheral (venous-bed) resistance R_VB [dyn·s/cm⁵].
    pub r_vb: f64,
    /// Compliance C [cm⁵/dyn].
    pub c_wk: f64,
}

impl Default for Windkessel {
    /// Sized from ch. 5.4.2's steady state (model card §3 decision). C is not given
    /// in the thesis: 1e-6 cm⁵/dyn gives a time constant C·(Z_art ∥ R_VB) ≈ 0.11 s; it does
    /// not change steady states (tested).
    fn default() -> Self {
        Windkessel {
            enabled: false,
            z_art: 5.4e8,
            r_vb: 1.1e5,
            c_wk: 1e-6,
        }
    }
}

/// Which pressure drives the cell signalling (model-card-active §9 decision).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ToneMode {
    /// One signalling state for the whole vessel, driven by the inlet transmural pressure
    /// p_in − p_ext (thesis ch. 5.1: "the active tone is evaluated at vessel level ... by
    /// considering the pressure at the inlet"). Every node sees the same ξ5, ξ6.
    #[default]
    Inlet,
    /// One signalling state per node, each driven by its own transmural pressure
    /// (the thesis's proposed extension, ch. 6.2).
    Nodewise,
}

/// A segment's thin linear-elastic wall (internal CGS units; `wall::LinearWall`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinearWallParams {
    /// Young's modulus E [dyn/cm²].
    pub young: f64,
    /// Wall thickness h0 [cm].
    pub h0: f64,
    /// Lumen radius at zero transmural pressure, at the inlet and at the outlet [cm]
    /// (linear in between).
    pub r_proximal: f64,
    pub r_distal: f64,
}

impl LinearWallParams {
    /// 1 kPa to 1 GPa.
    pub const YOUNG: Range = Range::new(1e4, 1e10, "Young's moduli of 1 kPa to 1 GPa");
    /// 1 µm to 2 cm.
    pub const H0: Range = Range::new(1e-4, 2.0, "walls of 1 µm to 2 cm");
    /// 10 µm to 5 cm.
    pub const RADIUS: Range = Range::new(1e-3, 5.0, "lumen radii of 10 µm to 5 cm");

    pub fn validate(&self) -> Result<(), ParamError> {
        Self::YOUNG.check("young", self.young)?;
        Self::H0.check("h0", self.h0)?;
        Self::RADIUS.check("r_proximal", self.r_proximal)?;
        Self::RADIUS.check("r_distal", self.r_distal)?;
        Ok(())
    }
}

/// All parameters of the vessel model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    pub geometry: Geometry,
    pub material: Material,
    pub blood: Blood,
    pub numerics: Numerics,
    pub windkessel: Windkessel,
    /// Active (myogenic) tone on. false: the chapter 5 "passive vessel" (pLC20 = 0: no
    /// active stress at all; the flow and wall are then exactly the passive model).
    pub active: bool,
    /// Which pressure drives the cell signalling.
    pub tone_mode: ToneMode,
    /// Identical vessels in parallel that the FMU stands for (a vascular bed): port flows,
    /// volume and compliance are n times one vessel's, resistance 1/n of it.
    pub n_parallel: f64,
    /// Cell signalling (Table 3.3; τ = `signalling.tau`).
    pub signalling: SignallingParams,
    /// Chemo-mechanics (Table 4.1 and the reconstruction; β = `chemo.beta`).
    pub chemo: ChemoParams,
    /// A thin linear-elastic wall in place of the HGO wall (a network's large arteries,
    /// `docs/model-card-network.md` §3): passive only, not an FMI parameter of the
    /// single vessel.
    pub linear_wall: Option<LinearWallParams>,
    /// The metabolic signal on LC20 phosphorylation (issue 19, [`crate::signals::metabolic`]; off).
    pub metabolic: MetabolicParams,
    /// The perfused tissue's O₂ balance, which gives that signal its PO₂ (off).
    pub tissue: TissueParams,
    /// The wall shear stress's constricting signal (issue 19, [`crate::signals::shear`]; off).
    pub shear: ShearParams,
    /// The arterial PCO₂'s signal (issue 19, [`crate::signals::co2`]; off).
    pub co2: Co2Params,
    /// The sympathetic nerves' constricting signal (issue 27 §4,
    /// [`crate::signals::sympathetic`]; off).
    pub sympathetic: SympatheticParams,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            geometry: Geometry::default(),
            material: Material::default(),
            blood: Blood::default(),
            numerics: Numerics::default(),
            windkessel: Windkessel::default(),
            active: true,
            tone_mode: ToneMode::default(),
            n_parallel: 1.0,
            signalling: SignallingParams::default(),
            chemo: ChemoParams::default(),
            linear_wall: None,
            metabolic: MetabolicParams::default(),
            tissue: TissueParams::default(),
            shear: ShearParams::default(),
            co2: Co2Params::default(),
            sympathetic: SympatheticParams::default(),
        }
    }
}

impl Geometry {
    /// Load-free outer radius [cm]: the vessels of the thesis, small pial arteries
    /// (R_o' ≈ 0.01 cm) to the basilar and middle cerebral arteries, with margin.
    pub const R_OUTER_LF: Range = Range::new(5e-4, 0.5, "vessels of 10 µm to 10 mm outer diameter");
    pub const THICKNESS_RATIO: Range = Range::new(
        0.01,
        1.0,
        "wall thickness 1% to 100% of the mid-wall radius (the thesis's vessels: 0.19 to 0.36)",
    );
    pub const KAPPA: Range = Range::new(1.0, 10.0, "opening angle 0° to 324°");
    pub const LAMBDA_Z: Range = Range::new(
        0.8,
        2.5,
        "axial stretches of vessels in vivo and in test rigs",
    );
    pub const LAMBDA_Z_RES: Range = Range::new(0.8, 2.0, "residual axial stretches");
    /// Vessel length [cm].
    pub const LENGTH: Range = Range::new(1e-3, 50.0, "segments of 10 µm to 50 cm");
}

impl Material {
    /// c [dyn/cm²]: the fits of ch. 2.5 have geometric means of 12.5 to 3084 dyn/cm².
    pub const C: Range = Range::new(1.0, 1e8, "0.1 Pa to 10 MPa");
    /// k1 [dyn/cm²]: 3.15·10⁴ (baseline) to 2.5·10⁵ (ch. 2.5 fits); 0 is a wall without
    /// fibres (a neo-Hookean tube).
    pub const K1: Range = Range::new(0.0, 1e8, "0 (no fibres) to 10 MPa");
    /// k2 [-]: 0.26 (baseline) to 46 (A2, small pial artery means).
    pub const K2: Range = Range::new(0.0, 200.0, "fibre stiffening exponents of arteries");
    pub const ALPHA: Range = Range::FRACTION;
    pub const PHI: Range = Range::new(
        -std::f64::consts::FRAC_PI_2,
        std::f64::consts::FRAC_PI_2,
        "−90° to 90°",
    );
}

impl Blood {
    /// ρ [g/cm³].
    pub const RHO: Range = Range::new(0.5, 2.0, "blood and blood substitutes");
    /// μ [P]: water (0.007 P at 37 °C) to blood of very high haematocrit.
    pub const MU: Range = Range::new(1e-3, 1.0, "0.1 to 100 mPa·s");
}

impl Numerics {
    pub const N_ELEMENTS: Range = Range::new(1.0, 10_000.0, "1D elements");
    /// dt_max [s].
    pub const DT_MAX: Range = Range::new(1e-7, 1.0, "internal steps of 0.1 µs to 1 s");
    pub const SIMPSON_SEGMENTS: Range = Range::new(2.0, 1000.0, "even number of segments");
    pub const PICARD_PASSES: Range = Range::new(1.0, 100.0, "passes per step");
    pub const GAUSS_POINTS: Range = Range::new(0.0, 64.0, "0 = Simpson; 1 to 64 points");

    /// The rule of the wall's thickness integral (eq 2.45).
    pub fn rule(&self) -> crate::quadrature::Rule {
        use crate::quadrature::Rule;
        match self.gauss_points {
            0 => Rule::Simpson(self.simpson_segments),
            n => Rule::GaussLegendre(n),
        }
    }
}

impl Windkessel {
    /// Z_art, R_VB [dyn·s/cm⁵]: a whole body (≈ 10³) to one arteriole (≈ 10¹⁰), with margin.
    pub const RESISTANCE: Range = Range::new(1.0, 1e16, "10⁵ to 10²¹ Pa·s/m³");
    /// C [cm⁵/dyn]: one arteriole's bed to a whole body's arteries (≈ 10⁻³).
    pub const COMPLIANCE: Range = Range::new(1e-18, 1.0, "10⁻²³ to 10⁻⁵ m³/Pa");
}

impl Params {
    /// n_parallel: one vessel to a bed of 10¹⁰ (the human brain has about 10⁹ capillaries).
    pub const N_PARALLEL: Range = Range::new(1.0, 1e10, "one vessel to a bed of 10¹⁰");

    /// Check every parameter; the error names the first offending one and its bound.
    pub fn validate(&self) -> Result<(), ParamError> {
        let g = &self.geometry;
        Geometry::R_OUTER_LF.check("r_outer_lf", g.r_outer_lf)?;
        Geometry::THICKNESS_RATIO.check("thickness_ratio", g.thickness_ratio)?;
        Geometry::KAPPA.check("kappa", g.kappa)?;
        Geometry::LAMBDA_Z.check("lambda_z", g.lambda_z)?;
        Geometry::LAMBDA_Z_RES.check("lambda_z_res", g.lambda_z_res)?;
        Geometry::LENGTH.check("length", g.length)?;
        let m = &self.material;
        Material::C.check("c", m.c)?;
        Material::K1.check("k1", m.k1)?;
        Material::K2.check("k2", m.k2)?;
        Material::ALPHA.check("alpha", m.alpha)?;
        Material::PHI.check("phi", m.phi)?;
        Blood::RHO.check("rho", self.blood.rho)?;
        Blood::MU.check("mu", self.blood.mu)?;
        crate::viscosity::MU_PLASMA_RANGE.check("mu_plasma", self.blood.mu_plasma)?;
        crate::viscosity::HEMATOCRIT_RANGE.check("hematocrit", self.blood.hematocrit)?;
        let n = &self.numerics;
        Numerics::N_ELEMENTS.check("n_elements", n.n_elements as f64)?;
        Numerics::DT_MAX.check("dt_max", n.dt_max)?;
        Numerics::SIMPSON_SEGMENTS.check("simpson_segments", n.simpson_segments as f64)?;
        check(
            "simpson_segments",
            n.simpson_segments as f64,
            n.simpson_segments.is_multiple_of(2),
            "must be even (composite Simpson)",
        )?;
        Numerics::PICARD_PASSES.check("picard_passes", n.picard_passes as f64)?;
        Numerics::GAUSS_POINTS.check("gauss_points", n.gauss_points as f64)?;
        let w = &self.windkessel;
        Windkessel::RESISTANCE.check("z_art", w.z_art)?;
        Windkessel::RESISTANCE.check("r_vb", w.r_vb)?;
        Windkessel::COMPLIANCE.check("c_wk", w.c_wk)?;
        Self::N_PARALLEL.check("n_parallel", self.n_parallel)?;
        self.signalling.validate()?;
        self.chemo.validate()?;
        self.metabolic.validate()?;
        self.tissue.validate()?;
        self.shear.validate()?;
        self.co2.validate()?;
        self.sympathetic.validate()?;
        if let Some(l) = &self.linear_wall {
            l.validate()?;
            check(
                "active",
                self.active as u8 as f64,
                !self.active,
                "a linear-elastic wall carries no tone: set active = false",
            )?;
        }
        Ok(())
    }

    /// Read parameters from a JSON file (missing fields take their defaults) and validate.
    pub fn load_json(path: &Path) -> Result<Self, ParamError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| ParamError::File(format!("{}: {e}", path.display())))?;
        Self::from_json(&text)
    }

    /// Parse parameters from JSON text and validate.
    pub fn from_json(text: &str) -> Result<Self, ParamError> {
        let p: Params = serde_json::from_str(text).map_err(|e| ParamError::File(e.to_string()))?;
        p.validate()?;
        Ok(p)
    }

    /// Pretty JSON of every parameter.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("parameters serialize")
    }

    /// Write parameters as JSON.
    pub fn save_json(&self, path: &Path) -> Result<(), ParamError> {
        std::fs::write(path, self.to_json())
            .map_err(|e| ParamError::File(format!("{}: {e}", path.display())))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_give_the_baseline_geometry() {
        let p = Params::default();
        p.validate().unwrap();
        // η = 0.0026 cm, R_i' = 0.0074 cm (ch. 5.2.1), R_i ≈ 0.010645 cm (model card §2)
        assert!((p.geometry.thickness_lf() - 0.0026).abs() < 2e-6);
        assert!((p.geometry.r_inner_lf() - 0.0074).abs() < 2e-6);
        assert!((p.geometry.r_inner_sf() - 0.010645).abs() < 2e-6);
    }

    #[test]
    fn json_round_trip_and_partial_files() {
        let mut p = Params::default();
        p.geometry.length = 0.2;
        p.numerics.friction = Friction::Explicit;
        assert_eq!(Params::from_json(&p.to_json()).unwrap(), p);
        let partial = Params::from_json(r#"{"blood": {"mu": 0.035}}"#).unwrap();
        assert_eq!(partial.blood.mu, 0.035);
        assert_eq!(partial.blood.rho, 1.06);
        assert!(Params::from_json(r#"{"blood": {"viscosity": 1}}"#).is_err());
    }

    #[test]
    fn invalid_values_name_the_parameter() {
        let mut p = Params::default();
        p.geometry.length = -1.0;
        let e = p.validate().unwrap_err().to_string();
        assert!(e.contains("`length`") && e.contains("[0.001, 50]"), "{e}");
        let mut p = Params::default();
        p.material.k2 = f64::NAN;
        assert!(p.validate().unwrap_err().to_string().contains("`k2`"));
        let mut p = Params::default();
        p.numerics.simpson_segments = 5;
        assert!(p.validate().unwrap_err().to_string().contains("even"));
        let mut p = Params::default();
        p.signalling.tau = -1.0;
        let e = p.validate().unwrap_err().to_string();
        assert!(
            e.contains("`signalling.tau`") && e.contains("[0.001, 1000]"),
            "{e}"
        );
        let mut p = Params::default();
        p.chemo.beta = f64::INFINITY;
        let e = p.validate().unwrap_err().to_string();
        assert!(e.contains("`chemo.beta`") && e.contains("finite"), "{e}");
    }

    #[test]
    fn the_geometry_ranges_imply_a_positive_stress_free_lumen() {
        // no corner of the ranges of R_o', h_w, κ, λz,res gives R_i ≤ 0 (eq 2.78), so that
        // combination needs no check of its own
        let g = Geometry::default();
        let ends = |r: Range| [r.min, r.max];
        for r_outer_lf in ends(Geometry::R_OUTER_LF) {
            for thickness_ratio in ends(Geometry::THICKNESS_RATIO) {
                for kappa in ends(Geometry::KAPPA) {
                    for lambda_z_res in ends(Geometry::LAMBDA_Z_RES) {
                        let c = Geometry {
                            r_outer_lf,
                            thickness_ratio,
                            kappa,
                            lambda_z_res,
                            ..g
                        };
                        // R_i ≥ 0.8 R_o' − 0.9 η ≥ 0.2 R_o' (η ≤ 2 R_o'/3)
                        assert!(c.r_inner_sf() >= 0.2 * r_outer_lf * (1.0 - 1e-12), "{c:?}");
                    }
                }
            }
        }
    }

    #[test]
    fn active_parameters_default_and_load() {
        let p = Params::default();
        assert!(p.active);
        assert_eq!(p.tone_mode, ToneMode::Inlet);
        assert_eq!(p.signalling.tau, 1.0);
        assert_eq!(p.chemo.beta, 1.616e4);
        let q = Params::from_json(
            r#"{"active": false, "tone_mode": "nodewise",
                "signalling": {"tau": 2.0}, "chemo": {"beta": 1000.0}}"#,
        )
        .unwrap();
        assert!(!q.active);
        assert_eq!(q.tone_mode, ToneMode::Nodewise);
        assert_eq!(q.signalling.tau, 2.0);
        assert_eq!(q.signalling.chi, p.signalling.chi);
        assert_eq!(q.chemo.beta, 1000.0);
        assert_eq!(q.chemo.s_f0, p.chemo.s_f0);
        assert!(Params::from_json(r#"{"chemo": {"bta": 1.0}}"#).is_err());
        let e = Params::from_json(r#"{"chemo": {"n_cu": 0}}"#).unwrap_err();
        assert!(e.to_string().contains("`chemo.n_cu`"), "{e}");
    }
}
