//! Nondimensional forms, in one place (the paper's Eqs. 13–14 and the Sommerfeld number).
//!
//! With `F₀` the static load, `c` the radial clearance and `ω` the spin speed:
//!
//! ```text
//! K = c k / F₀,       K_{ij…} (order n) = cⁿ k_{ij…} / F₀,
//! C = c ω c_ij / F₀,  C_{ij…} (order n) = cⁿ ωⁿ c_{ij…} / F₀,
//! S = (R/c)² μ N / P, N = ω/2π (rev/s), P = F₀ / (L D).
//! ```

use crate::bearing::{Bearing, Lubricant};

/// A 2×2 matrix, rows `[[a_xx, a_xy], [a_yx, a_yy]]`.
pub type Matrix2 = [[f64; 2]; 2];

/// Sommerfeld number `S = (R/c)² μ N / P`.
pub fn sommerfeld_number(bearing: &Bearing, lubricant: &Lubricant, load: f64, omega: f64) -> f64 {
    let n = omega / std::f64::consts::TAU;
    let p = load / bearing.projected_area();
    (bearing.radius / bearing.clearance).powi(2) * lubricant.viscosity * n / p
}

/// Nondimensional stiffness of order `n` (1 for the linear K): `cⁿ k / F₀`.
pub fn stiffness(value: f64, clearance: f64, load: f64, order: i32) -> f64 {
    clearance.powi(order) * value / load
}

/// Nondimensional damping of order `n` (1 for the linear C): `cⁿ ωⁿ c / F₀`.
pub fn damping(value: f64, clearance: f64, omega: f64, load: f64, order: i32) -> f64 {
    (clearance * omega).powi(order) * value / load
}

/// `c k / F₀` for every entry of a linear stiffness matrix.
pub fn stiffness_matrix(k: &Matrix2, clearance: f64, load: f64) -> Matrix2 {
    k.map(|row| row.map(|v| stiffness(v, clearance, load, 1)))
}

/// `c ω c_ij / F₀` for every entry of a linear damping matrix.
pub fn damping_matrix(c: &Matrix2, clearance: f64, omega: f64, load: f64) -> Matrix2 {
    c.map(|row| row.map(|v| damping(v, clearance, omega, load, 1)))
}

/// The rotation `T` whose rows are the load-frame axes: `x_L` along the load, `y_L` 90°
/// ahead of it in the direction of rotation (the frame of Lund, Someya and Raimondi–Boyd).
/// For whirl's default load `(0, −W)`: `x_L = −y`, `y_L = +x`.
pub fn load_frame(load_vector: [f64; 2]) -> Matrix2 {
    let w = load_vector[0].hypot(load_vector[1]);
    let u = [load_vector[0] / w, load_vector[1] / w];
    [[u[0], u[1]], [-u[1], u[0]]]
}

/// `T A Tᵀ`: a coefficient matrix of the fixed frame seen in the load frame.
pub fn to_load_frame(a: &Matrix2, load_vector: [f64; 2]) -> Matrix2 {
    let t = load_frame(load_vector);
    mul(&mul(&t, a), &transpose(&t))
}

/// `Tᵀ A T`: a load-frame coefficient matrix seen in the fixed frame.
pub fn from_load_frame(a: &Matrix2, load_vector: [f64; 2]) -> Matrix2 {
    let t = load_frame(load_vector);
    mul(&mul(&transpose(&t), a), &t)
}

pub(crate) fn mul(a: &Matrix2, b: &Matrix2) -> Matrix2 {
    let mut r = [[0.0; 2]; 2];
    for i in 0..2 {
        for j in 0..2 {
            r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j];
        }
    }
    r
}

pub(crate) fn transpose(a: &Matrix2) -> Matrix2 {
    [[a[0][0], a[1][0]], [a[0][1], a[1][1]]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn load_frame_of_the_default_load() {
        let t = load_frame([0.0, -3.0]);
        assert_eq!(t, [[0.0, -1.0], [1.0, 0.0]]);
        let a = [[1.0, 2.0], [3.0, 4.0]];
        let back = from_load_frame(&to_load_frame(&a, [0.0, -3.0]), [0.0, -3.0]);
        assert_eq!(back, a);
        // k_xx of the load frame is k_yy of the fixed frame.
        assert_eq!(to_load_frame(&a, [0.0, -1.0])[0][0], 4.0);
    }

    #[test]
    fn sommerfeld_number_by_hand() {
        let b = Bearing {
            radius: 0.05,
            length: 0.1,
            clearance: 5e-5,
        };
        let l = Lubricant {
            viscosity: 0.01,
            density: 870.0,
        };
        // (R/c)² = 1e6, N = 10 rev/s, P = 1000 / (0.1·0.1) = 1e5 Pa → S = 1e6·0.01·10/1e5 = 1.
        let s = sommerfeld_number(&b, &l, 1000.0, 10.0 * std::f64::consts::TAU);
        assert!((s - 1.0).abs() < 1e-12);
    }
}
