//! The f32 matrix product of the planning path, written so that its result does not depend on
//! the CPU.
//!
//! The planner's networks are small (200-wide layers) and its batches tiny (one state, or one
//! state with its tangent columns), where a general GEMM spends much of its time in blocking
//! and dispatch. This kernel computes `out[:, c] += W · x[:, c]` for column-major operands with
//! a fixed order of operations **per output element**: starting from the value already in
//! `out`, one fused multiply-add per inner index k = 0, 1, …, K−1, in that order. Vectorisation
//! and register blocking only change which elements are computed side by side, never the
//! arithmetic of one element, so the AVX-512, AVX2+FMA and portable versions (and every column
//! count, and one column against a batch of them) give the same bits. The portable version's
//! `f32::mul_add` is a correctly rounded fma in hardware or in libm, so it agrees too (slowly,
//! on x86 CPUs older than FMA).
//!
//! Blocking: RB rows (one or two vector registers) × CB columns of accumulators stay in
//! registers while W's column k is loaded once and multiplied by CB broadcast inputs.

use std::sync::atomic::{AtomicBool, Ordering};

static PORTABLE_ONLY: AtomicBool = AtomicBool::new(false);

/// Make the kernel, the activations (f32 and f64) and Adam take their portable code paths, process-wide:
/// how a test shows that the vector paths give the same bits (they are chosen per call, so
/// this takes effect at once).
pub fn use_portable_code(on: bool) {
    PORTABLE_ONLY.store(on, Ordering::Relaxed);
}

/// Whether the vector paths may be used (they are unless [`use_portable_code`] says not).
#[inline]
pub fn vector_paths() -> bool {
    !PORTABLE_ONLY.load(Ordering::Relaxed)
}

/// A column-major matrix inside a slice: element (i, j) at `data[i + j * ld]`.
#[derive(Debug, Clone, Copy)]
pub struct View<'a> {
    pub data: &'a [f32],
    pub rows: usize,
    pub cols: usize,
    pub ld: usize,
}

impl<'a> View<'a> {
    pub fn new(data: &'a [f32], rows: usize, cols: usize, ld: usize) -> Self {
        View {
            data,
            rows,
            cols,
            ld,
        }
    }
    /// A contiguous column-major matrix.
    pub fn dense(data: &'a [f32], rows: usize, cols: usize) -> Self {
        Self::new(data, rows, cols, rows)
    }
    fn check(&self, what: &str) {
        assert!(self.ld >= self.rows, "{what}: leading dimension below rows");
        if self.rows > 0 && self.cols > 0 {
            let last = (self.cols - 1) * self.ld + self.rows;
            assert!(self.data.len() >= last, "{what}: slice too short");
        }
    }
}

/// `out[:, c] += w · x[:, c]` for every column c; `out` is `w.rows × x.cols` with leading
/// dimension `ldo`. Each element: `o = fma(w[i,k], x[k,c], o)` for k ascending.
pub fn gemm_acc(out: &mut [f32], ldo: usize, w: View, x: View) {
    assert_eq!(w.cols, x.rows, "inner dimensions");
    w.check("weights");
    x.check("inputs");
    View::new(out, w.rows, x.cols, ldo).check("output");
    if w.rows == 0 || x.cols == 0 {
        return;
    }
    #[cfg(target_arch = "x86_64")]
    if vector_paths() {
        if std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: the CPU supports AVX-512F (checked above); bounds were checked above.
            return unsafe { gemm_avx512(out, ldo, w, x) };
        }
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
        {
            // SAFETY: the CPU supports AVX2 and FMA (checked above); bounds were checked above.
            return unsafe { gemm_avx2(out, ldo, w, x) };
        }
    }
    // SAFETY: bounds were checked above.
    unsafe { gemm_blocked::<8, 16, 32, 4>(out, ldo, w, x) }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn gemm_avx512(out: &mut [f32], ldo: usize, w: View, x: View) {
    // SAFETY: forwarded; the caller checked the bounds.
    unsafe { gemm_blocked::<32, 64, 128, 8>(out, ldo, w, x) }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn gemm_avx2(out: &mut [f32], ldo: usize, w: View, x: View) {
    // SAFETY: forwarded; the caller checked the bounds.
    unsafe { gemm_blocked::<16, 32, 64, 6>(out, ldo, w, x) }
}

/// Columns in blocks of up to CB; rows in blocks of RB (then 8, then one at a time). A block
/// of few columns has few independent accumulators, and each k step of one accumulator waits
/// for the previous fused multiply-add (4 cycles), so narrow column blocks take taller row
/// blocks (4·RB rows for one column, 2·RB for two or three): enough independent chains to keep
/// the FMA units busy without changing any element's order of operations.
///
/// # Safety
/// `w`, `x` and `out` (with `ldo`) must hold the elements their shapes address.
#[inline(always)]
unsafe fn gemm_blocked<const RB: usize, const RB2: usize, const RB4: usize, const CB: usize>(
    out: &mut [f32],
    ldo: usize,
    w: View,
    x: View,
) {
    debug_assert!(RB2 == 2 * RB && RB4 == 4 * RB);
    let cols = x.cols;
    let mut c0 = 0;
    while c0 < cols {
        let cb = CB.min(cols - c0);
        // SAFETY (all three): the column block c0..c0+cb is inside `x` and `out`.
        unsafe {
            match cb {
                1 => rows_loop::<RB, RB4, CB>(out, ldo, w, x, c0, cb),
                2 | 3 => rows_loop::<RB, RB2, CB>(out, ldo, w, x, c0, cb),
                _ => rows_loop::<RB, RB, CB>(out, ldo, w, x, c0, cb),
            }
        }
        c0 += cb;
    }
}

/// The rows of one column block: blocks of TALL rows, then RB, then 8, then the rest.
///
/// # Safety
/// As [`gemm_blocked`], with the column block c0..c0+cb inside the operands.
#[inline(always)]
unsafe fn rows_loop<const RB: usize, const TALL: usize, const CB: usize>(
    out: &mut [f32],
    ldo: usize,
    w: View,
    x: View,
    c0: usize,
    cb: usize,
) {
    let (rows, k) = (w.rows, w.cols);
    let o = out.as_mut_ptr();
    let (wp, xp) = (w.data.as_ptr(), x.data.as_ptr());
    let mut r0 = 0;
    // SAFETY (all calls below): row blocks stay below `rows`, so every address is inside the
    // checked shapes.
    if TALL > RB {
        while r0 + TALL <= rows {
            unsafe { block_dispatch::<TALL, CB>(cb, o, ldo, wp, w.ld, xp, x.ld, k, r0, c0) };
            r0 += TALL;
        }
    }
    while r0 + RB <= rows {
        unsafe { block_dispatch::<RB, CB>(cb, o, ldo, wp, w.ld, xp, x.ld, k, r0, c0) };
        r0 += RB;
    }
    while r0 + 8 <= rows {
        unsafe { block_dispatch::<8, CB>(cb, o, ldo, wp, w.ld, xp, x.ld, k, r0, c0) };
        r0 += 8;
    }
    // The last rows (fewer than 8) together, as independent chains.
    unsafe {
        match rows - r0 {
            0 => {}
            1 => block_dispatch::<1, CB>(cb, o, ldo, wp, w.ld, xp, x.ld, k, r0, c0),
            2 => block_dispatch::<2, CB>(cb, o, ldo, wp, w.ld, xp, x.ld, k, r0, c0),
            3 => block_dispatch::<3, CB>(cb, o, ldo, wp, w.ld, xp, x.ld, k, r0, c0),
            4 => block_dispatch::<4, CB>(cb, o, ldo, wp, w.ld, xp, x.ld, k, r0, c0),
            5 => block_dispatch::<5, CB>(cb, o, ldo, wp, w.ld, xp, x.ld, k, r0, c0),
            6 => block_dispatch::<6, CB>(cb, o, ldo, wp, w.ld, xp, x.ld, k, r0, c0),
            _ => block_dispatch::<7, CB>(cb, o, ldo, wp, w.ld, xp, x.ld, k, r0, c0),
        }
    }
}

/// Picks the column-block width `cb` ≤ CB at compile time, so that each block's accumulators
/// are a fixed-size array the compiler keeps in registers.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
unsafe fn block_dispatch<const RB: usize, const CB: usize>(
    cb: usize,
    o: *mut f32,
    ldo: usize,
    w: *const f32,
    ldw: usize,
    x: *const f32,
    ldx: usize,
    k: usize,
    r0: usize,
    c0: usize,
) {
    // SAFETY: forwarded; the caller keeps the block inside the shapes.
    unsafe {
        match cb {
            8 if CB >= 8 => block::<RB, 8>(o, ldo, w, ldw, x, ldx, k, r0, c0),
            7 if CB >= 7 => block::<RB, 7>(o, ldo, w, ldw, x, ldx, k, r0, c0),
            6 if CB >= 6 => block::<RB, 6>(o, ldo, w, ldw, x, ldx, k, r0, c0),
            5 if CB >= 5 => block::<RB, 5>(o, ldo, w, ldw, x, ldx, k, r0, c0),
            4 if CB >= 4 => block::<RB, 4>(o, ldo, w, ldw, x, ldx, k, r0, c0),
            3 => block::<RB, 3>(o, ldo, w, ldw, x, ldx, k, r0, c0),
            2 => block::<RB, 2>(o, ldo, w, ldw, x, ldx, k, r0, c0),
            _ => block::<RB, 1>(o, ldo, w, ldw, x, ldx, k, r0, c0),
        }
    }
}

/// One RB × CB block of the output: load it, run the k loop in registers, store it.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
unsafe fn block<const RB: usize, const CB: usize>(
    o: *mut f32,
    ldo: usize,
    w: *const f32,
    ldw: usize,
    x: *const f32,
    ldx: usize,
    k: usize,
    r0: usize,
    c0: usize,
) {
    let mut acc = [[0.0f32; RB]; CB];
    // SAFETY: the caller keeps rows r0..r0+RB and columns c0..c0+CB inside every operand.
    unsafe {
        for (c, col) in acc.iter_mut().enumerate() {
            let src = o.add(r0 + (c0 + c) * ldo);
            for (i, a) in col.iter_mut().enumerate() {
                *a = *src.add(i);
            }
        }
        for kk in 0..k {
            let wcol = w.add(r0 + kk * ldw);
            let mut wv = [0.0f32; RB];
            for (i, v) in wv.iter_mut().enumerate() {
                *v = *wcol.add(i);
            }
            for (c, col) in acc.iter_mut().enumerate() {
                let xv = *x.add(kk + (c0 + c) * ldx);
                for i in 0..RB {
                    col[i] = wv[i].mul_add(xv, col[i]);
                }
            }
        }
        for (c, col) in acc.iter().enumerate() {
            let dst = o.add(r0 + (c0 + c) * ldo);
            for (i, a) in col.iter().enumerate() {
                *dst.add(i) = *a;
            }
        }
    }
}

/// Floating-point operations of one [`gemm_acc`] call (2 per multiply-add).
pub fn flops(rows: usize, k: usize, cols: usize) -> f64 {
    2.0 * (rows * k * cols) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lcg(seed: &mut u64) -> f32 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*seed >> 40) as f32 / (1u64 << 24) as f32) * 2.0 - 1.0
    }

    /// The element-by-element definition, in f32 with the same fma order.
    fn reference(out: &mut [f32], ldo: usize, w: View, x: View) {
        for c in 0..x.cols {
            for i in 0..w.rows {
                let mut acc = out[i + c * ldo];
                for kk in 0..w.cols {
                    acc = w.data[i + kk * w.ld].mul_add(x.data[kk + c * x.ld], acc);
                }
                out[i + c * ldo] = acc;
            }
        }
    }

    #[test]
    fn every_shape_matches_the_element_definition_bit_for_bit() {
        let mut seed = 7;
        for &(rows, k, cols) in &[
            (1, 1, 1),
            (5, 1000, 7),
            (8, 3, 9),
            (33, 17, 13),
            (200, 200, 42),
            (64, 6, 1),
            (21, 200, 28),
        ] {
            let (ldw, ldx, ldo) = (rows + 3, k + 1, rows + 2);
            let wd: Vec<f32> = (0..ldw * k).map(|_| lcg(&mut seed)).collect();
            let xd: Vec<f32> = (0..ldx * cols).map(|_| lcg(&mut seed)).collect();
            let init: Vec<f32> = (0..ldo * cols).map(|_| lcg(&mut seed)).collect();
            let (w, x) = (View::new(&wd, rows, k, ldw), View::new(&xd, k, cols, ldx));
            let (mut fast, mut slow) = (init.clone(), init.clone());
            gemm_acc(&mut fast, ldo, w, x);
            reference(&mut slow, ldo, w, x);
            assert!(
                fast.iter()
                    .zip(&slow)
                    .all(|(a, b)| a.to_bits() == b.to_bits()),
                "{rows}x{k}x{cols}"
            );
            // One column at a time gives the same bits as the batch.
            let mut single = init.clone();
            for c in 0..cols {
                gemm_acc(
                    &mut single[c * ldo..],
                    ldo,
                    w,
                    View::new(&xd[c * ldx..], k, 1, ldx),
                );
            }
            assert!(fast
                .iter()
                .zip(&single)
                .all(|(a, b)| a.to_bits() == b.to_bits()));
            // And the portable blocking agrees with the vector ones.
            let mut portable = init.clone();
            unsafe { gemm_blocked::<8, 16, 32, 4>(&mut portable, ldo, w, x) };
            assert!(fast
                .iter()
                .zip(&portable)
                .all(|(a, b)| a.to_bits() == b.to_bits()));
        }
    }

    #[test]
    fn agrees_with_an_f64_product_to_f32_rounding() {
        let mut seed = 11;
        let (rows, k, cols) = (40, 200, 5);
        let wd: Vec<f32> = (0..rows * k).map(|_| lcg(&mut seed)).collect();
        let xd: Vec<f32> = (0..k * cols).map(|_| lcg(&mut seed)).collect();
        let mut out = vec![0.0f32; rows * cols];
        gemm_acc(
            &mut out,
            rows,
            View::dense(&wd, rows, k),
            View::dense(&xd, k, cols),
        );
        for c in 0..cols {
            for i in 0..rows {
                let exact: f64 = (0..k)
                    .map(|kk| wd[i + kk * rows] as f64 * xd[kk + c * k] as f64)
                    .sum();
                // k roundings of a sum of terms of size ≤ 1: |error| ≤ k · 2^-24 · Σ|terms|.
                assert!((out[i + c * rows] as f64 - exact).abs() < 200.0 * 6e-8 * 200.0);
            }
        }
    }

    #[test]
    #[should_panic(expected = "slice too short")]
    fn refuses_short_operands() {
        let w = vec![0.0f32; 10];
        let x = vec![0.0f32; 4];
        let mut out = vec![0.0f32; 5];
        gemm_acc(&mut out, 5, View::dense(&w, 5, 4), View::dense(&x, 4, 1));
    }
}
