//! Banded Cholesky factorization `A = L Lᵀ` of a symmetric positive definite matrix.
//!
//! Storage is by rows of the lower band: row `k` holds columns `k − b ..= k` in
//! `data[k (b+1) ..][..b+1]`, entries left of column 0 being zero. The factorization is done
//! in place; row `k` of `L` is
//!
//! ```text
//! L_kj = (A_kj − Σ_{i<j} L_ki L_ji) / L_jj,     L_kk = √(A_kk − Σ_{i<k} L_ki²),
//! ```
//!
//! with every sum running over the band only, so the cost is `n b²/2` and the inner sums are
//! contiguous dot products.

use super::FilmError;

#[derive(Debug, Clone)]
pub(crate) struct BandedCholesky {
    n: usize,
    b: usize,
    data: Vec<f64>,
}

impl BandedCholesky {
    /// A zero matrix of order `n` and half-bandwidth `b`.
    pub(crate) fn new(n: usize, b: usize) -> Self {
        Self {
            n,
            b,
            data: vec![0.0; n * (b + 1)],
        }
    }

    pub(crate) fn clear(&mut self) {
        self.data.fill(0.0);
    }

    /// Adds `v` to A\[row]\[col] for `col ≤ row` within the band.
    #[inline]
    pub(crate) fn add(&mut self, row: usize, col: usize, v: f64) {
        debug_assert!(col <= row && row - col <= self.b);
        self.data[row * (self.b + 1) + self.b - (row - col)] += v;
    }

    /// Factorizes in place.
    pub(crate) fn factorize(&mut self) -> Result<(), FilmError> {
        let (n, b, w) = (self.n, self.b, self.b + 1);
        for k in 0..n {
            let j0 = k.saturating_sub(b);
            for j in j0..k {
                // Σ_{i = max(j0, j−b)}^{j−1} L_ki L_ji
                let i0 = j0.max(j.saturating_sub(b));
                let len = j - i0;
                let rk = k * w + b - (k - i0);
                let rj = j * w + b - (j - i0);
                let mut s = 0.0;
                for t in 0..len {
                    s += self.data[rk + t] * self.data[rj + t];
                }
                let ljj = self.data[j * w + b];
                let idx = k * w + b - (k - j);
                self.data[idx] = (self.data[idx] - s) / ljj;
            }
            let row = &self.data[k * w + b - (k - j0)..k * w + b];
            let s: f64 = row.iter().map(|v| v * v).sum();
            let d = self.data[k * w + b] - s;
            if d.is_nan() || d <= 0.0 {
                return Err(FilmError::NotPositiveDefinite { row: k, pivot: d });
            }
            self.data[k * w + b] = d.sqrt();
        }
        Ok(())
    }

    /// Solves `L Lᵀ x = r` in place.
    pub(crate) fn solve(&self, r: &mut [f64]) {
        let (n, b, w) = (self.n, self.b, self.b + 1);
        for k in 0..n {
            let j0 = k.saturating_sub(b);
            let mut s = r[k];
            let base = k * w + b - (k - j0);
            for (t, j) in (j0..k).enumerate() {
                s -= self.data[base + t] * r[j];
            }
            r[k] = s / self.data[k * w + b];
        }
        for k in (0..n).rev() {
            r[k] /= self.data[k * w + b];
            let xk = r[k];
            let j0 = k.saturating_sub(b);
            let base = k * w + b - (k - j0);
            for (t, j) in (j0..k).enumerate() {
                r[j] -= self.data[base + t] * xk;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_banded_spd_system() {
        let (n, b) = (12, 3);
        let mut dense = vec![vec![0.0; n]; n];
        let mut m = BandedCholesky::new(n, b);
        for i in 0..n {
            for d in 0..=b.min(i) {
                let j = i - d;
                let v = if d == 0 {
                    10.0 + i as f64
                } else {
                    -1.0 / (1.0 + d as f64 + 0.1 * i as f64)
                };
                dense[i][j] = v;
                dense[j][i] = v;
                m.add(i, j, v);
            }
        }
        m.factorize().unwrap();
        let x_true: Vec<f64> = (0..n).map(|i| (i as f64).sin() + 0.5).collect();
        let mut r: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| dense[i][j] * x_true[j]).sum())
            .collect();
        m.solve(&mut r);
        for i in 0..n {
            assert!((r[i] - x_true[i]).abs() < 1e-13);
        }
    }

    #[test]
    fn reports_a_non_positive_pivot() {
        let mut m = BandedCholesky::new(2, 1);
        m.add(0, 0, 1.0);
        m.add(1, 0, 2.0);
        m.add(1, 1, 1.0);
        assert!(matches!(
            m.factorize(),
            Err(FilmError::NotPositiveDefinite { row: 1, .. })
        ));
    }
}
