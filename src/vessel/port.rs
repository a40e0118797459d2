//! A segment's port response (issue 20, item 3: the building block of a network solve,
//! issue 17). Within a pass of an internal step the flow system is linear: the element
//! relations (eqs 2.68-2.70) and the nodal continuity give a tridiagonal system in the
//! interior pressures whose right-hand side is affine in the end pressures (eq 5.1-5.4).
//! So the end flows are
//!
//! ```text
//! (q_in, q_out) = Y (p_in, p_out) + g
//! ```
//!
//! for the first pass's linearisation (step n's state with the tone's predicted area).
//! Y and g come from the same tridiagonal system by superposition: one solve at zero end
//! pressures (g) and, with the matrix it factored, one substitution per unit end pressure
//! (the columns of Y), each an exact linear solve, not a perturbation of the nonlinear
//! step. Once a network has solved its junction
//! pressures, the step at those end pressures recovers the interior. With one Picard pass
//! (the default) the step's end flows are exactly Y p + g; with more passes the later ones
//! relinearise (a network then iterates on Y, as a Newton step).

use super::{Inputs, Vessel, VesselError};
use crate::fluid::Bdf;
use crate::tridiag;

/// The end flows' affine response to the end pressures over one internal step [cm³/s,
/// dyn/cm²]: `q = y · p + g`, row 0 the inlet flow, row 1 the outlet flow (both along
/// the vessel), column 0 the inlet pressure, column 1 the outlet pressure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PortResponse {
    pub y: [[f64; 2]; 2],
    pub g: [f64; 2],
}

impl PortResponse {
    /// The end flows at end pressures `p_in`, `p_out`.
    pub fn flows(&self, p_in: f64, p_out: f64) -> [f64; 2] {
        let [[a, b], [c, d]] = self.y;
        [
            a * p_in + b * p_out + self.g[0],
            c * p_in + d * p_out + self.g[1],
        ]
    }
}

impl Vessel {
    /// The port response of the next internal step of length `dt` to the inputs `bc`
    /// (their external and venous pressures; the end pressures are the response's
    /// variables). A vessel with its Windkessel has one port and is refused.
    pub fn port_response(&mut self, dt: f64, bc: &Inputs) -> Result<PortResponse, VesselError> {
        if !self.outlet.given() {
            return Err(VesselError::Ports(
                "the vessel ends in its Windkessel: its outlet is not a port",
            ));
        }
        if !dt.is_finite() || dt <= 0.0 {
            return Err(VesselError::Step(dt));
        }
        // in the vessel's own workspace (the step after it overwrites it): no allocation
        let mut work = self.take_work();
        let r = self.port_response_in(dt, bc, &mut work);
        self.work = Some(work);
        r
    }

    /// [`Vessel::port_response`] in `work`: g from the system at zero end pressures; the
    /// columns of Y from the same (factored) matrix with a unit end pressure's
    /// right-hand side, the first inner row's −a21 of the first element or the last
    /// one's a12 of the last element (eq 5.1-5.4 with p_in or p_out = 1), and the end
    /// elements' flows q1 = a11 p_in + a12 p_1 + g1, q2 = a21 p_(n−1) + a22 p_out + g2.
    fn port_response_in(
        &self,
        dt: f64,
        bc: &Inputs,
        work: &mut super::transient::Workspace,
    ) -> Result<PortResponse, VesselError> {
        self.first_linearisation(dt, bc, work);
        let bdf = Bdf::new(dt, self.state.dt_prev);
        let n = self.seg.n_elements;
        let zero = Inputs {
            p_in: 0.0,
            p_out: 0.0,
            ..*bc
        };
        let pass = &mut work.pass;
        self.solve_pass(&bdf, &work.lin, &work.hist, &zero, pass)?;
        let g = [pass.q[0], pass.q[n]];
        let (first, last) = (pass.flows[0], pass.flows[n - 1]);
        if n == 1 {
            return Ok(PortResponse {
                y: [[first.a11, first.a12], [first.a21, first.a22]],
                g,
            });
        }
        let m = n - 1;
        let (unit_in, unit_out) = (&mut pass.unit_in, &mut pass.unit_out);
        for (v, row, c) in [
            (&mut *unit_in, 0, -first.a21),
            (&mut *unit_out, m - 1, last.a12),
        ] {
            v.clear();
            v.resize(m, 0.0);
            v[row] = c;
            tridiag::solve_factored(&pass.sub, &pass.diag, &pass.sup, v)
                .ok_or(VesselError::Singular { dt })?;
        }
        let y = [
            [first.a11 + first.a12 * unit_in[0], first.a12 * unit_out[0]],
            [
                last.a21 * unit_in[m - 1],
                last.a22 + last.a21 * unit_out[m - 1],
            ],
        ];
        if y.iter().flatten().any(|v| !v.is_finite()) {
            return Err(VesselError::Singular { dt });
        }
        Ok(PortResponse { y, g })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Params;
    use crate::scenario;
    use crate::units::mmhg;

    /// A vessel 20 ms into the thesis's ramp (a moving state), and the inputs of its next
    /// internal step.
    fn moving(active: bool) -> (Vessel, Inputs, f64) {
        let mut v = Vessel::new(Params {
            active,
            ..Params::default()
        })
        .unwrap();
        v.initialize(&scenario::inputs(0.0)).unwrap();
        for k in 0..40 {
            let (a, r) = scenario::start_and_rate(k as f64 * scenario::DT, scenario::DT);
            v.step(scenario::DT, &a, &r).unwrap();
        }
        let t = 40.0 * scenario::DT;
        (v, scenario::inputs(t + scenario::DT), scenario::DT)
    }

    /// The end flows after one full internal step to `bc`.
    fn stepped(v: &Vessel, dt: f64, bc: &Inputs) -> [f64; 2] {
        let mut w = v.clone();
        w.substep(dt, bc, false, crate::vessel::Before::Recycle)
            .unwrap();
        let n = w.state.q.len() - 1;
        [w.state.q[0], w.state.q[n]]
    }

    #[test]
    fn the_response_is_the_steps_own_end_flows_and_its_finite_differences() {
        for active in [false, true] {
            let (mut v, bc, dt) = moving(active);
            let r = v.port_response(dt, &bc).unwrap();
            // at the step's own end pressures: the step's end flows (one pass: the same
            // linear system), to rounding
            let q = stepped(&v, dt, &bc);
            let at = r.flows(bc.p_in, bc.p_out);
            for i in 0..2 {
                assert!(
                    (at[i] / q[i] - 1.0).abs() < 1e-9,
                    "{active}: {at:?} vs {q:?}"
                );
            }
            // against central differences of the full step (walls, sliding, signalling
            // included: they act after the pass and do not move its flows)
            let d = mmhg(0.5);
            for (col, (din, dout)) in [(d, 0.0), (0.0, d)].into_iter().enumerate() {
                let plus = Inputs {
                    p_in: bc.p_in + din,
                    p_out: bc.p_out + dout,
                    ..bc
                };
                let minus = Inputs {
                    p_in: bc.p_in - din,
                    p_out: bc.p_out - dout,
                    ..bc
                };
                let (qp, qm) = (stepped(&v, dt, &plus), stepped(&v, dt, &minus));
                for row in 0..2 {
                    let fd = (qp[row] - qm[row]) / (2.0 * d);
                    let y = r.y[row][col];
                    assert!(
                        (fd / y - 1.0).abs() < 1e-6,
                        "{active} y[{row}][{col}] {y:e} vs {fd:e}"
                    );
                }
            }
            // physics: more inlet pressure, more flow in; more outlet pressure, less out
            assert!(r.y[0][0] > 0.0 && r.y[1][1] < 0.0, "{:?}", r.y);
        }
    }

    #[test]
    fn a_vessel_ending_in_its_windkessel_has_no_outlet_port() {
        let mut p = Params::default();
        p.windkessel.enabled = true;
        let mut v = Vessel::new(p).unwrap();
        v.initialize(&Inputs::default()).unwrap();
        assert!(matches!(
            v.port_response(1e-3, &Inputs::default()),
            Err(VesselError::Ports(_))
        ));
        let mut w = Vessel::new(Params::default()).unwrap();
        assert!(matches!(
            w.port_response(0.0, &Inputs::default()),
            Err(VesselError::Step(_))
        ));
    }
}
