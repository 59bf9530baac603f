//! Small dense linear algebra on column-major slices (state and control sizes of a few to a few
//! dozen): Cholesky factorisation and solves, products for the Riccati-like backward pass.
//! Everything works in caller-provided buffers, so the planner's loops allocate nothing.

/// In-place Cholesky A = L Lᵀ of the symmetric n × n matrix `a` (lower triangle used and
/// overwritten; the strict upper triangle is zeroed). Returns false if A is not positive
/// definite.
pub fn cholesky(a: &mut [f64], n: usize) -> bool {
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= a[k * n + j] * a[k * n + j];
        }
        if d <= 0.0 || !d.is_finite() {
            return false;
        }
        let d = d.sqrt();
        a[j * n + j] = d;
        for i in j + 1..n {
            let mut s = a[j * n + i];
            for k in 0..j {
                s -= a[k * n + i] * a[k * n + j];
            }
            a[j * n + i] = s / d;
        }
        for i in 0..j {
            a[j * n + i] = 0.0;
        }
    }
    true
}

/// Solve L Lᵀ x = b in place, with L from [`cholesky`].
pub fn cholesky_solve(l: &[f64], n: usize, b: &mut [f64]) {
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[k * n + i] * b[k];
        }
        b[i] = s / l[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= l[i * n + k] * b[k];
        }
        b[i] = s / l[i * n + i];
    }
}

/// log det A from its Cholesky factor.
pub fn cholesky_log_det(l: &[f64], n: usize) -> f64 {
    (0..n).map(|i| 2.0 * l[i * n + i].ln()).sum()
}

/// C (r × c) = Aᵀ B with A (k × r) and B (k × c), all column-major; `beta` scales the old C.
pub fn at_b(a: &[f64], b: &[f64], k: usize, r: usize, c: usize, beta: f64, out: &mut [f64]) {
    for j in 0..c {
        for i in 0..r {
            let mut s = 0.0;
            for p in 0..k {
                s += a[i * k + p] * b[j * k + p];
            }
            out[j * r + i] = beta * out[j * r + i] + s;
        }
    }
}

/// C (r × c) = A B with A (r × k) and B (k × c), all column-major; `beta` scales the old C.
pub fn a_b(a: &[f64], b: &[f64], r: usize, k: usize, c: usize, beta: f64, out: &mut [f64]) {
    for j in 0..c {
        for i in 0..r {
            let mut s = 0.0;
            for p in 0..k {
                s += a[p * r + i] * b[j * k + p];
            }
            out[j * r + i] = beta * out[j * r + i] + s;
        }
    }
}

/// y = Aᵀ x (A is k × r) plus `beta` · y.
pub fn at_x(a: &[f64], x: &[f64], k: usize, r: usize, beta: f64, y: &mut [f64]) {
    for i in 0..r {
        let mut s = 0.0;
        for p in 0..k {
            s += a[i * k + p] * x[p];
        }
        y[i] = beta * y[i] + s;
    }
}

/// Make the n × n matrix exactly symmetric: (A + Aᵀ)/2.
pub fn symmetrize(a: &mut [f64], n: usize) {
    for j in 0..n {
        for i in j + 1..n {
            let m = 0.5 * (a[j * n + i] + a[i * n + j]);
            a[j * n + i] = m;
            a[i * n + j] = m;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cholesky_solves_and_detects_indefinite_matrices() {
        // A = M Mᵀ + I for a fixed M.
        let n = 4;
        let m: Vec<f64> = (0..16).map(|i| ((i * 7 % 11) as f64 - 5.0) * 0.3).collect();
        let mut a = vec![0.0; 16];
        for j in 0..n {
            for i in 0..n {
                a[j * n + i] = (0..n).map(|k| m[k * n + i] * m[k * n + j]).sum::<f64>()
                    + if i == j { 1.0 } else { 0.0 };
            }
        }
        let x_true = [1.0, -2.0, 0.5, 3.0];
        let mut b = vec![0.0; 4];
        a_b(&a, &x_true, 4, 4, 1, 0.0, &mut b);
        let mut l = a.clone();
        assert!(cholesky(&mut l, n));
        cholesky_solve(&l, n, &mut b);
        for i in 0..4 {
            assert!((b[i] - x_true[i]).abs() < 1e-12);
        }
        let mut indefinite = vec![1.0, 2.0, 2.0, 1.0];
        assert!(!cholesky(&mut indefinite, 2));
    }
}
