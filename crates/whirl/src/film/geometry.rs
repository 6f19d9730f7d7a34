//! The journal seen from the line of centres.
//!
//! A journal at `(x, y) = e (cos ψ, sin ψ)` gives `H = h/c = 1 − ε cos φ` with `φ = θ − ψ`,
//! so the thinnest film lies on the line of centres at `φ = 0`. Velocities enter the
//! closed-form films through `ε̇` and `ε ψ̇`:
//!
//! ```text
//! ε̇  = (x ẋ + y ẏ) / (c e),      ε ψ̇ = (x ẏ − y ẋ) / (c e).
//! ```
//!
//! At the bearing centre (`e = 0`) the direction ψ is taken along the velocity, so that a
//! journal leaving the centre squeezes the film ahead of it.

use crate::bearing::JournalState;

/// Polar description of a journal state, in the nondimensional form the films use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineOfCentres {
    /// Eccentricity ratio ε = e/c.
    pub eccentricity: f64,
    /// Angle ψ of the line of centres from +x, rad.
    pub angle: f64,
    /// ε̇ = dε/dt, s⁻¹.
    pub eccentricity_rate: f64,
    /// ε ψ̇, s⁻¹ (finite at the centre, unlike ψ̇).
    pub eccentricity_times_whirl: f64,
}

impl LineOfCentres {
    /// The line of centres of a journal state in a bearing of clearance `c`.
    pub fn from_state(state: &JournalState, clearance: f64) -> Self {
        let e = state.eccentricity();
        if e > 1e-14 * clearance {
            LineOfCentres {
                eccentricity: e / clearance,
                angle: state.y.atan2(state.x),
                eccentricity_rate: (state.x * state.vx + state.y * state.vy) / (clearance * e),
                eccentricity_times_whirl: (state.x * state.vy - state.y * state.vx)
                    / (clearance * e),
            }
        } else {
            let v = state.vx.hypot(state.vy);
            LineOfCentres {
                eccentricity: e / clearance,
                angle: if v > 0.0 {
                    state.vy.atan2(state.vx)
                } else {
                    0.0
                },
                eccentricity_rate: v / clearance,
                eccentricity_times_whirl: 0.0,
            }
        }
    }

    /// Unit vector along the line of centres, (cos ψ, sin ψ).
    pub fn radial(&self) -> [f64; 2] {
        [self.angle.cos(), self.angle.sin()]
    }

    /// Unit vector perpendicular to it, 90° ahead in the direction of rotation.
    pub fn tangential(&self) -> [f64; 2] {
        [-self.angle.sin(), self.angle.cos()]
    }
}

/// Film thickness ratio `H(θ) = 1 − X cos θ − Y sin θ` for `X = x/c`, `Y = y/c`.
#[inline]
pub fn film_thickness_ratio(x_over_c: f64, y_over_c: f64, cos: f64, sin: f64) -> f64 {
    1.0 - x_over_c * cos - y_over_c * sin
}
