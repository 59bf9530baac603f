//! Transposes of f32 matrices for training on the kernel ([`super::train32`]), which needs
//! Wᵀ for the backward pass and a layer's input transposed for its weight gradient. A
//! transpose only moves values, so every code path gives the same bits.

/// `dst` (cols × rows, column-major) = `src` (rows × cols, column-major)ᵀ. Only moves values,
/// so every path gives the same bits; 8 × 8 blocks in AVX2 registers where the CPU has it.
pub fn transpose(src: &[f32], rows: usize, cols: usize, dst: &mut [f32]) {
    assert!(
        src.len() >= rows * cols && dst.len() >= rows * cols,
        "transpose buffers"
    );
    #[cfg(target_arch = "x86_64")]
    if super::kernel::vector_paths() && std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2 (checked above); both buffers hold rows × cols values.
        return unsafe { transpose_avx2(src, rows, cols, dst) };
    }
    transpose_tiles(src, rows, cols, dst, 0, 0);
}

/// The scalar transpose of the elements from row `r0` and column `c0` on (the remainders of
/// the vector path, or everything).
fn transpose_tiles(src: &[f32], rows: usize, cols: usize, dst: &mut [f32], r0: usize, c0: usize) {
    const TILE: usize = 16;
    for j0 in (0..cols).step_by(TILE) {
        for i0 in (0..rows).step_by(TILE) {
            for j in j0..(j0 + TILE).min(cols) {
                for i in i0..(i0 + TILE).min(rows) {
                    if i >= r0 || j >= c0 {
                        dst[i * cols + j] = src[j * rows + i];
                    }
                }
            }
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn transpose_avx2(src: &[f32], rows: usize, cols: usize, dst: &mut [f32]) {
    use std::arch::x86_64::*;
    let (r8, c8) = (rows / 8 * 8, cols / 8 * 8);
    let (s, d) = (src.as_ptr(), dst.as_mut_ptr());
    for j in (0..c8).step_by(8) {
        for i in (0..r8).step_by(8) {
            // SAFETY: the 8 × 8 block at (i, j) lies inside both matrices (i + 8 ≤ rows,
            // j + 8 ≤ cols); unaligned loads and stores.
            unsafe {
                let mut v = [_mm256_setzero_ps(); 8];
                for (k, v) in v.iter_mut().enumerate() {
                    *v = _mm256_loadu_ps(s.add((j + k) * rows + i));
                }
                // Rows k of the block are source columns j + k; transpose in registers.
                let t0 = _mm256_unpacklo_ps(v[0], v[1]);
                let t1 = _mm256_unpackhi_ps(v[0], v[1]);
                let t2 = _mm256_unpacklo_ps(v[2], v[3]);
                let t3 = _mm256_unpackhi_ps(v[2], v[3]);
                let t4 = _mm256_unpacklo_ps(v[4], v[5]);
                let t5 = _mm256_unpackhi_ps(v[4], v[5]);
                let t6 = _mm256_unpacklo_ps(v[6], v[7]);
                let t7 = _mm256_unpackhi_ps(v[6], v[7]);
                let u0 = _mm256_shuffle_ps::<0x44>(t0, t2);
                let u1 = _mm256_shuffle_ps::<0xEE>(t0, t2);
                let u2 = _mm256_shuffle_ps::<0x44>(t1, t3);
                let u3 = _mm256_shuffle_ps::<0xEE>(t1, t3);
                let u4 = _mm256_shuffle_ps::<0x44>(t4, t6);
                let u5 = _mm256_shuffle_ps::<0xEE>(t4, t6);
                let u6 = _mm256_shuffle_ps::<0x44>(t5, t7);
                let u7 = _mm256_shuffle_ps::<0xEE>(t5, t7);
                let out = [
                    _mm256_permute2f128_ps::<0x20>(u0, u4),
                    _mm256_permute2f128_ps::<0x20>(u1, u5),
                    _mm256_permute2f128_ps::<0x20>(u2, u6),
                    _mm256_permute2f128_ps::<0x20>(u3, u7),
                    _mm256_permute2f128_ps::<0x31>(u0, u4),
                    _mm256_permute2f128_ps::<0x31>(u1, u5),
                    _mm256_permute2f128_ps::<0x31>(u2, u6),
                    _mm256_permute2f128_ps::<0x31>(u3, u7),
                ];
                for (k, o) in out.iter().enumerate() {
                    _mm256_storeu_ps(d.add((i + k) * cols + j), *o);
                }
            }
        }
    }
    if r8 < rows || c8 < cols {
        transpose_tiles(src, rows, cols, dst, r8, c8);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_transposes_agree() {
        for (rows, cols) in [(200, 200), (6, 200), (200, 10), (13, 29), (64, 8), (1, 1)] {
            let src: Vec<f32> = (0..rows * cols).map(|i| i as f32).collect();
            let mut fast = vec![0.0; rows * cols];
            transpose(&src, rows, cols, &mut fast);
            for j in 0..cols {
                for i in 0..rows {
                    assert_eq!(
                        fast[i * cols + j],
                        src[j * rows + i],
                        "{rows}x{cols} ({i}, {j})"
                    );
                }
            }
        }
    }
}
