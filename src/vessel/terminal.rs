//! What closes the vessel's outlet, as an object (docs/model-card.md §6d): a given
//! pressure (a port: p_out, or in a network the pressure of the node the segment meets),
//! or a three-element Windkessel (ch. 2.3, eqs 2.71-2.73). The single vessel is one
//! segment between its inlet port (the given p_in) and this terminal. Each terminal
//! says which unknowns it adds to the segment's linear system and writes their rows,
//! which pressure the signalling sees at the outlet node, how a steady first guess
//! ends, and what flows on to the venous side; the numerics ask it and do not branch on
//! the kind.

use super::Inputs;
use crate::fluid::{Bdf, ElementFlow};
use crate::params::Windkessel;
use crate::windkessel::WkHistory;

/// The outlet's closure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Terminal {
    /// The outlet node's pressure is given: `p_out`.
    Pressure,
    /// A Windkessel as one of the n_parallel vessels sees it ([`Windkessel::per_vessel`]):
    /// Z_art from the outlet node to node Z, R_VB from Z to `p_venous`, C from Z to
    /// `p_ext`.
    Windkessel(Windkessel),
}

/// The rows of the tridiagonal system, written by the terminal at the outlet.
pub struct Rows<'a> {
    pub sub: &'a mut [f64],
    pub diag: &'a mut [f64],
    pub sup: &'a mut [f64],
    pub rhs: &'a mut [f64],
}

impl Terminal {
    /// The outlet of a vessel with `windkessel`, one of `n_parallel` in a bed.
    pub fn outlet(windkessel: &Windkessel, n_parallel: f64) -> Terminal {
        if windkessel.enabled {
            Terminal::Windkessel(windkessel.per_vessel(n_parallel))
        } else {
            Terminal::Pressure
        }
    }

    /// Whether the outlet node's pressure is given (then it is not an unknown).
    pub fn given(&self) -> bool {
        matches!(self, Terminal::Pressure)
    }

    /// Unknowns of the system for a segment of `n` elements with a given inlet
    /// pressure: its inner nodes, and the outlet node and node Z behind a Windkessel.
    pub fn unknowns(&self, n: usize) -> usize {
        match self {
            Terminal::Pressure => n - 1,
            Terminal::Windkessel(_) => n + 1,
        }
    }

    /// The outlet's given pressure (None when the terminal solves for it).
    pub fn pressure(&self, bc: &Inputs) -> Option<f64> {
        self.given().then_some(bc.p_out)
    }

    /// Rows n − 1 and n: the flow balance at the outlet node, Q2 of the last element
    /// `last` = the flow through Z_art (eq 2.71), and node Z's balance (eq 2.73), with
    /// the capacitor's history `hist`. Nothing for a given pressure (its value enters
    /// the last inner row).
    pub fn write_rows(
        &self,
        last: &ElementFlow,
        n: usize,
        bdf: &Bdf,
        hist: &WkHistory,
        bc: &Inputs,
        rows: Rows,
    ) {
        let Terminal::Windkessel(wk) = self else {
            return;
        };
        let i = n - 1;
        rows.diag[i] = last.a22 - 1.0 / wk.z_art;
        rows.sup[i] = 1.0 / wk.z_art;
        rows.rhs[i] = -last.g2;
        if n == 1 {
            rows.rhs[i] -= last.a21 * bc.p_in;
        } else {
            rows.sub[i] = last.a21;
        }
        let row = wk.z_row(bdf, hist, bc.p_venous, bc.p_ext);
        rows.sub[n] = row.c_out;
        rows.diag[n] = row.c_z;
        rows.rhs[n] = row.rhs;
    }

    /// The outlet pressure and P_Z from the solved unknowns `x` (or the given pressure).
    pub fn solved(&self, x: &[f64], n: usize, bc: &Inputs) -> (f64, f64) {
        match self {
            Terminal::Pressure => (bc.p_out, bc.p_out),
            Terminal::Windkessel(_) => (x[n - 1], x[n]),
        }
    }

    /// The transmural drive of the outlet node's signalling (node-wise tone): the given
    /// pressure, or the node's own from the state.
    pub fn drive(&self, bc: &Inputs, p_state: f64, p_ext_state: f64) -> f64 {
        match self.pressure(bc) {
            Some(p) => p - bc.p_ext,
            None => p_state - p_ext_state,
        }
    }

    /// A steady first guess behind a vessel of Poiseuille resistance `r_v` with inlet
    /// pressure `bc.p_in`: the outlet pressure and P_Z (series resistances).
    pub fn first_guess(&self, bc: &Inputs, r_v: f64) -> (f64, f64) {
        match self {
            Terminal::Pressure => (bc.p_out, bc.p_out),
            Terminal::Windkessel(wk) => {
                let q = (bc.p_in - bc.p_venous) / (r_v + wk.z_art + wk.r_vb);
                (bc.p_in - r_v * q, bc.p_venous + wk.r_vb * q)
            }
        }
    }

    /// The distal pressure a vessel rests at with no flow (the continuation's start).
    pub fn rest_pressure(&self, bc: &Inputs) -> f64 {
        match self {
            Terminal::Pressure => bc.p_out,
            Terminal::Windkessel(_) => bc.p_venous,
        }
    }

    /// The flow on to the venous side (one vessel's): through R_VB (eq 2.72), or the
    /// outlet flow `q_out` itself.
    pub fn q_venous(&self, q_out: f64, p_z: f64, p_venous: f64) -> f64 {
        match self {
            Terminal::Pressure => q_out,
            Terminal::Windkessel(wk) => wk.q_venous(p_z, p_venous),
        }
    }

    /// The pressure behind the outlet: P_Z, or the outlet's own.
    pub fn p_behind(&self, p_outlet: f64, p_z: f64) -> f64 {
        match self {
            Terminal::Pressure => p_outlet,
            Terminal::Windkessel(_) => p_z,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::MMHG;

    fn bc() -> Inputs {
        Inputs {
            p_in: 100.0 * MMHG,
            p_out: 90.0 * MMHG,
            p_venous: 10.0 * MMHG,
            ..Inputs::default()
        }
    }

    #[test]
    fn the_outlet_follows_the_parameters_and_shares_a_bed_per_vessel() {
        let mut wk = Windkessel::default();
        assert_eq!(Terminal::outlet(&wk, 4.0), Terminal::Pressure);
        wk.enabled = true;
        assert_eq!(
            Terminal::outlet(&wk, 4.0),
            Terminal::Windkessel(wk.per_vessel(4.0))
        );
    }

    #[test]
    fn a_given_pressure_is_not_an_unknown_and_a_windkessel_adds_two() {
        let wk = Terminal::Windkessel(Windkessel {
            enabled: true,
            ..Windkessel::default()
        });
        assert_eq!(Terminal::Pressure.unknowns(10), 9);
        assert_eq!(wk.unknowns(10), 11);
        assert_eq!(Terminal::Pressure.pressure(&bc()), Some(90.0 * MMHG));
        assert_eq!(wk.pressure(&bc()), None);
        // the outlet node's drive: the given pressure, or the node's own
        assert_eq!(Terminal::Pressure.drive(&bc(), 1.0, 0.0), 90.0 * MMHG);
        assert_eq!(wk.drive(&bc(), 7.0, 2.0), 5.0);
    }

    #[test]
    fn the_first_guess_divides_the_pressure_over_series_resistances() {
        let w = Windkessel {
            enabled: true,
            z_art: 3.0,
            r_vb: 5.0,
            c_wk: 1.0,
        };
        let (b, r_v) = (bc(), 2.0);
        let (p_end, p_z) = Terminal::Windkessel(w).first_guess(&b, r_v);
        let q = (b.p_in - b.p_venous) / 10.0;
        assert!((p_end - (b.p_in - 2.0 * q)).abs() < 1e-9);
        assert!((p_z - (b.p_venous + 5.0 * q)).abs() < 1e-9);
        // the same flow through Z_art and through R_VB
        assert!(((p_end - p_z) / 3.0 - (p_z - b.p_venous) / 5.0).abs() < 1e-9);
        assert_eq!(Terminal::Pressure.first_guess(&b, r_v), (b.p_out, b.p_out));
        assert_eq!(Terminal::Windkessel(w).rest_pressure(&b), b.p_venous);
    }
}
