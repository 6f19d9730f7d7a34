//! Dense least squares by the singular value decomposition (one-sided Jacobi).
//!
//! For the tall design matrices of identification (N ≈ 10³ rows, p ≤ 70 columns): the
//! columns are first scaled to unit norm (so the condition number means something), then
//! orthogonalised in place by Hestenes' one-sided Jacobi rotations, `A V = U Σ`. This is
//! slow next to a QR for large p but accurate to the last bits in every singular value,
//! which is what the rank decision and the standard errors need. The tests hold it to the
//! defining identities (AV = UΣ, VᵀV = I) and to a known solution.

/// The thin SVD `A = U Σ Vᵀ` of an `m × n` matrix (m ≥ n), column-major `a[j * m + i]`.
#[derive(Debug, Clone)]
pub struct Svd {
    pub m: usize,
    pub n: usize,
    /// U, column-major m × n (columns with σ = 0 are zero).
    pub u: Vec<f64>,
    /// Singular values, descending.
    pub sigma: Vec<f64>,
    /// V, column-major n × n.
    pub v: Vec<f64>,
}

/// One-sided Jacobi SVD of a column-major m × n matrix.
pub fn svd(mut a: Vec<f64>, m: usize, n: usize) -> Svd {
    assert!(
        m >= n && a.len() == m * n,
        "svd needs a tall column-major matrix"
    );
    let mut v = vec![0.0; n * n];
    for j in 0..n {
        v[j * n + j] = 1.0;
    }
    for _sweep in 0..60 {
        let mut off = 0.0f64;
        for p in 0..n {
            for q in p + 1..n {
                let (cp, cq) = (&a[p * m..(p + 1) * m], &a[q * m..(q + 1) * m]);
                let (mut alpha, mut beta, mut gamma) = (0.0, 0.0, 0.0);
                for i in 0..m {
                    alpha += cp[i] * cp[i];
                    beta += cq[i] * cq[i];
                    gamma += cp[i] * cq[i];
                }
                if gamma == 0.0 || gamma.abs() <= 1e-15 * (alpha * beta).sqrt() {
                    continue;
                }
                off = off.max(gamma.abs() / (alpha * beta).sqrt());
                let zeta = (beta - alpha) / (2.0 * gamma);
                let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                let c = 1.0 / (1.0 + t * t).sqrt();
                let s = c * t;
                for i in 0..m {
                    let (x, y) = (a[p * m + i], a[q * m + i]);
                    a[p * m + i] = c * x - s * y;
                    a[q * m + i] = s * x + c * y;
                }
                for i in 0..n {
                    let (x, y) = (v[p * n + i], v[q * n + i]);
                    v[p * n + i] = c * x - s * y;
                    v[q * n + i] = s * x + c * y;
                }
            }
        }
        if off < 1e-15 {
            break;
        }
    }
    let mut sigma: Vec<f64> = (0..n)
        .map(|j| {
            a[j * m..(j + 1) * m]
                .iter()
                .map(|x| x * x)
                .sum::<f64>()
                .sqrt()
        })
        .collect();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| sigma[j].total_cmp(&sigma[i]));
    let mut u = vec![0.0; m * n];
    let mut vv = vec![0.0; n * n];
    for (k, &j) in order.iter().enumerate() {
        let s = sigma[j];
        for i in 0..m {
            u[k * m + i] = if s > 0.0 { a[j * m + i] / s } else { 0.0 };
        }
        vv[k * n..(k + 1) * n].copy_from_slice(&v[j * n..(j + 1) * n]);
    }
    sigma = order.iter().map(|&j| sigma[j]).collect();
    Svd {
        m,
        n,
        u,
        sigma,
        v: vv,
    }
}

impl Svd {
    /// Numerical rank: singular values above `rtol · σ_max`.
    pub fn rank(&self, rtol: f64) -> usize {
        let top = self.sigma.first().copied().unwrap_or(0.0);
        self.sigma.iter().filter(|&&s| s > rtol * top).count()
    }

    /// 2-norm condition number σ_max / σ_min (infinite when σ_min = 0).
    pub fn condition(&self) -> f64 {
        let top = self.sigma.first().copied().unwrap_or(0.0);
        let bottom = self.sigma.last().copied().unwrap_or(0.0);
        if bottom > 0.0 {
            top / bottom
        } else {
            f64::INFINITY
        }
    }

    /// The least-squares solution `x = V Σ⁻¹ Uᵀ b` (full rank assumed).
    pub fn solve(&self, b: &[f64]) -> Vec<f64> {
        let (m, n) = (self.m, self.n);
        let mut x = vec![0.0; n];
        for k in 0..n {
            if self.sigma[k] == 0.0 {
                continue;
            }
            let ub: f64 = (0..m).map(|i| self.u[k * m + i] * b[i]).sum();
            let coef = ub / self.sigma[k];
            for j in 0..n {
                x[j] += coef * self.v[k * n + j];
            }
        }
        x
    }

    /// Diagonal of `(AᵀA)⁻¹ = V Σ⁻² Vᵀ`.
    pub fn inverse_gram_diagonal(&self) -> Vec<f64> {
        let n = self.n;
        (0..n)
            .map(|j| {
                (0..n)
                    .map(|k| (self.v[k * n + j] / self.sigma[k]).powi(2))
                    .sum()
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn matrix(m: usize, n: usize) -> Vec<f64> {
        (0..m * n)
            .map(|k| {
                ((k * 7919 % 101) as f64 / 50.0 - 1.0) + if k % (m + 1) == 0 { 2.0 } else { 0.0 }
            })
            .collect()
    }

    #[test]
    fn decomposition_identities() {
        let (m, n) = (30, 7);
        let a = matrix(m, n);
        let s = svd(a.clone(), m, n);
        // A v_k = σ_k u_k and VᵀV = I.
        for k in 0..n {
            for i in 0..m {
                let av: f64 = (0..n).map(|j| a[j * m + i] * s.v[k * n + j]).sum();
                assert!((av - s.sigma[k] * s.u[k * m + i]).abs() < 1e-12);
            }
            for l in 0..n {
                let d: f64 = (0..n).map(|j| s.v[k * n + j] * s.v[l * n + j]).sum();
                assert!((d - if k == l { 1.0 } else { 0.0 }).abs() < 1e-13);
            }
        }
        assert!(s.sigma.windows(2).all(|w| w[0] >= w[1]));
    }

    #[test]
    fn least_squares_recovers_a_known_solution() {
        let (m, n) = (40, 5);
        let a = matrix(m, n);
        let x: Vec<f64> = (0..n).map(|j| j as f64 - 1.5).collect();
        let b: Vec<f64> = (0..m)
            .map(|i| (0..n).map(|j| a[j * m + i] * x[j]).sum())
            .collect();
        let s = svd(a, m, n);
        for (got, want) in s.solve(&b).iter().zip(&x) {
            assert!((got - want).abs() < 1e-12);
        }
        assert_eq!(s.rank(1e-12), n);
    }

    #[test]
    fn rank_of_a_deficient_matrix() {
        let (m, n) = (20, 3);
        let mut a = matrix(m, n);
        for i in 0..m {
            a[2 * m + i] = a[i] + 2.0 * a[m + i];
        }
        let s = svd(a, m, n);
        assert_eq!(s.rank(1e-10), 2);
        assert!(s.condition() > 1e12);
    }
}
