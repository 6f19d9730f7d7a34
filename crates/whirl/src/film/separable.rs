//! The full-film Reynolds operator of an aligned journal, solved by separation of variables.
//!
//! For an aligned journal `H` depends on θ alone, so the discrete operator of
//! [`super::reynolds`] is `T_θ ⊗ I + diag(H³) ⊗ D_z`, with `T_θ` the periodic flux-form
//! second difference in θ and `D_z` the Dirichlet second difference in Z. `D_z` has the
//! discrete sine vectors `s_k(j) = sin(kπj/(m+1))` (j = 1..m) as eigenvectors with
//! eigenvalues `μ_k = −(4/ΔZ²) sin²(kπ/(2(m+1)))`. The right-hand side is uniform in Z,
//! `f ⊗ 1`, and `1 = Σ_k β_k s_k` with `β_k = 2/(m+1) Σ_j s_k(j)`, which is zero for even k.
//! So `P = Σ_{k odd} P̂_k ⊗ s_k` with one cyclic tridiagonal system per odd mode:
//!
//! ```text
//! (T_θ + μ_k diag(H³)) P̂_k = β_k f.
//! ```
//!
//! Each is strictly diagonally dominant and solved by the Thomas algorithm with a
//! Sherman–Morrison correction for the periodic corners. This is exact (the same discrete
//! solution as a sparse direct solve of the whole grid, to round-off) and O(N).

/// A plan for one grid size: the sine tables and workspaces.
#[derive(Debug, Clone)]
pub(crate) struct SeparablePlan {
    n: usize,
    m: usize,
    /// Odd mode numbers k, their eigenvalues μ_k, expansion coefficients β_k of the ones
    /// vector and column sums σ_k = Σ_j s_k(j).
    modes: Vec<Mode>,
    /// Mode amplitudes P̂_k(θ_i), one row of n per mode.
    amplitudes: Vec<f64>,
    // Thomas workspaces.
    diag: Vec<f64>,
    cprime: Vec<f64>,
    x: Vec<f64>,
    u: Vec<f64>,
}

#[derive(Debug, Clone)]
struct Mode {
    k: usize,
    eigenvalue: f64,
    beta: f64,
    sigma: f64,
}

impl SeparablePlan {
    /// A plan for `n` nodes around and `m` interior nodes along, axial spacing `dz`.
    pub(crate) fn new(n: usize, m: usize, dz: f64) -> Self {
        let modes: Vec<Mode> = (1..=m)
            .step_by(2)
            .map(|k| {
                let arg = k as f64 * std::f64::consts::PI / (m + 1) as f64;
                let sigma: f64 = (1..=m).map(|j| (arg * j as f64).sin()).sum();
                Mode {
                    k,
                    eigenvalue: -(4.0 / (dz * dz)) * (0.5 * arg).sin().powi(2),
                    beta: 2.0 / (m + 1) as f64 * sigma,
                    sigma,
                }
            })
            .collect();
        let count = modes.len();
        Self {
            n,
            m,
            modes,
            amplitudes: vec![0.0; count * n],
            diag: vec![0.0; n],
            cprime: vec![0.0; n],
            x: vec![0.0; n],
            u: vec![0.0; n],
        }
    }

    /// Solves for every mode. `face[i]` is the θ-flux coefficient between nodes i and i+1
    /// (H³ at θ_{i+½} over Δθ²), `h3[i]` is H³ at node i, `rhs[i]` the right-hand side.
    pub(crate) fn solve(&mut self, face: &[f64], h3: &[f64], rhs: &[f64]) {
        let n = self.n;
        for (idx, mode) in self.modes.iter().enumerate() {
            for i in 0..n {
                let left = face[(i + n - 1) % n];
                self.diag[i] = -(left + face[i]) + mode.eigenvalue * h3[i];
            }
            let out = &mut self.amplitudes[idx * n..(idx + 1) * n];
            cyclic_symmetric(
                face,
                &self.diag,
                rhs,
                mode.beta,
                out,
                &mut self.cprime,
                &mut self.x,
                &mut self.u,
            );
        }
    }

    /// Σ_j P_ij at each θ_i — the axial sum that the force needs — is Σ_k σ_k P̂_k(θ_i);
    /// returns Σ_i w_i Σ_j P_ij for two weight vectors (cos θ and sin θ).
    pub(crate) fn weighted_sums(&self, wa: &[f64], wb: &[f64]) -> (f64, f64) {
        let n = self.n;
        let (mut a, mut b) = (0.0, 0.0);
        for (idx, mode) in self.modes.iter().enumerate() {
            let row = &self.amplitudes[idx * n..(idx + 1) * n];
            let (mut sa, mut sb) = (0.0, 0.0);
            for i in 0..n {
                sa += row[i] * wa[i];
                sb += row[i] * wb[i];
            }
            a += mode.sigma * sa;
            b += mode.sigma * sb;
        }
        (a, b)
    }

    /// Writes P_ij on the interior nodes, row-major `out[i * m + (j − 1)]`.
    pub(crate) fn reconstruct(&self, out: &mut [f64]) {
        let (n, m) = (self.n, self.m);
        out[..n * m].fill(0.0);
        for (idx, mode) in self.modes.iter().enumerate() {
            let arg = mode.k as f64 * std::f64::consts::PI / (m + 1) as f64;
            let row = &self.amplitudes[idx * n..(idx + 1) * n];
            for j in 1..=m {
                let s = (arg * j as f64).sin();
                for i in 0..n {
                    out[i * m + j - 1] += row[i] * s;
                }
            }
        }
    }
}

/// Solves the symmetric cyclic tridiagonal system
/// `face[i−1] x_{i−1} + diag[i] x_i + face[i] x_{i+1} = scale · rhs[i]` (indices mod n)
/// by Thomas with a Sherman–Morrison correction (Numerical Recipes' `cyclic`).
#[allow(clippy::too_many_arguments)]
fn cyclic_symmetric(
    face: &[f64],
    diag: &[f64],
    rhs: &[f64],
    scale: f64,
    out: &mut [f64],
    cprime: &mut [f64],
    x: &mut [f64],
    u: &mut [f64],
) {
    let n = diag.len();
    let corner = face[n - 1]; // A[0][n−1] = A[n−1][0]
    let gamma = -diag[0];
    // Modified diagonal: b0 − γ, b_{n−1} − corner²/γ.
    let b = |i: usize| {
        if i == 0 {
            diag[0] - gamma
        } else if i == n - 1 {
            diag[n - 1] - corner * corner / gamma
        } else {
            diag[i]
        }
    };
    // Forward elimination, shared by both right-hand sides.
    let mut denom = b(0);
    cprime[0] = face[0] / denom;
    x[0] = scale * rhs[0] / denom;
    u[0] = gamma / denom;
    for i in 1..n {
        let sub = face[i - 1];
        denom = b(i) - sub * cprime[i - 1];
        cprime[i] = if i < n - 1 { face[i] / denom } else { 0.0 };
        let ui = if i == n - 1 { corner } else { 0.0 };
        x[i] = (scale * rhs[i] - sub * x[i - 1]) / denom;
        u[i] = (ui - sub * u[i - 1]) / denom;
    }
    for i in (0..n - 1).rev() {
        x[i] -= cprime[i] * x[i + 1];
        u[i] -= cprime[i] * u[i + 1];
    }
    let fact = (x[0] + corner * x[n - 1] / gamma) / (1.0 + u[0] + corner * u[n - 1] / gamma);
    for i in 0..n {
        out[i] = x[i] - fact * u[i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cyclic solver against a dense Gaussian elimination of the same matrix.
    #[test]
    fn cyclic_matches_dense_solve() {
        let n = 9;
        let face: Vec<f64> = (0..n).map(|i| 1.0 + 0.3 * (i as f64).sin()).collect();
        let diag: Vec<f64> = (0..n)
            .map(|i| -(face[i] + face[(i + n - 1) % n]) - 0.5 - 0.1 * i as f64)
            .collect();
        let rhs: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).cos()).collect();
        let mut a = vec![vec![0.0; n + 1]; n];
        for i in 0..n {
            a[i][i] = diag[i];
            a[i][(i + 1) % n] += face[i];
            a[i][(i + n - 1) % n] += face[(i + n - 1) % n];
            a[i][n] = 2.0 * rhs[i];
        }
        for c in 0..n {
            let p = (c..n)
                .max_by(|&x, &y| a[x][c].abs().partial_cmp(&a[y][c].abs()).unwrap())
                .unwrap();
            a.swap(c, p);
            for r in 0..n {
                if r != c {
                    let f = a[r][c] / a[c][c];
                    for k in c..=n {
                        a[r][k] -= f * a[c][k];
                    }
                }
            }
        }
        let mut out = vec![0.0; n];
        let (mut cp, mut x, mut u) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        cyclic_symmetric(&face, &diag, &rhs, 2.0, &mut out, &mut cp, &mut x, &mut u);
        for i in 0..n {
            assert!((out[i] - a[i][n] / a[i][i]).abs() < 1e-12, "row {i}");
        }
    }
}
