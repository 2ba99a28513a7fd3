//! glibc's vector sine and cosine (libmvec's `_ZGVbN2v_sin`, `_ZGVbN2v_cos`: two doubles in
//! one SSE register), which evalglare 3.06's binary calls where its compiler vectorised a
//! pair of scalar calls. They are not bit-identical to scalar sin/cos (libmvec allows 4 ulp;
//! sin(pi/2) is 0.9999999999999999 there), so Radiance's `setview` in that binary sizes a
//! -vth view with 2 sin(90 deg) = 1.9999999999999998, and every pixel direction and solid
//! angle of a hemispherical picture follows from that.
//!
//! Where build.rs could not link libmvec.so.1 (cfg `libmvec` unset), scalar sin/cos stand in.

/// sin of both lanes, as `_ZGVbN2v_sin` computes it.
#[inline]
pub fn sin2(x: [f64; 2]) -> [f64; 2] {
    lanes(x, Lanes::Sin)
}

/// cos of both lanes, as `_ZGVbN2v_cos` computes it.
#[inline]
pub fn cos2(x: [f64; 2]) -> [f64; 2] {
    lanes(x, Lanes::Cos)
}

/// Whether the calls go to libmvec (false: the scalar stand-ins).
pub const LINKED: bool = cfg!(libmvec);

/// Whether these calls give libmvec's SSE4.1 results, those of the machine the goldens of
/// 3.06 were made on. glibc picks the implementation when the program starts: on a CPU
/// without SSE4.1 its `_ZGVbN2v_sin` calls scalar sin per lane (and so would 3.06 there),
/// as do the stand-ins; sin(pi/2) tells them apart (1 there, 1 - 2^-53 here).
pub fn vector_results() -> bool {
    sin2([std::f64::consts::FRAC_PI_2; 2])[0] != 1.0
}

#[derive(Clone, Copy)]
enum Lanes {
    Sin,
    Cos,
}

#[cfg(libmvec)]
fn lanes(x: [f64; 2], f: Lanes) -> [f64; 2] {
    use std::arch::asm;
    use std::arch::x86_64::{__m128d, _mm_loadu_pd, _mm_storeu_pd};

    // Declared without a signature: Rust cannot pass SIMD types through `extern "C"` on
    // stable (simd_ffi), so the call is made in inline assembly.
    extern "C" {
        fn _ZGVbN2v_sin();
        fn _ZGVbN2v_cos();
    }
    let target: unsafe extern "C" fn() = match f {
        Lanes::Sin => _ZGVbN2v_sin,
        Lanes::Cos => _ZGVbN2v_cos,
    };
    let mut out = [0.0; 2];
    // SAFETY: both are glibc's x86_64 vector-ABI functions of two doubles in xmm0, returned
    // in xmm0, clobbering only what the C convention allows (clobber_abi("C")). Rust gives
    // an asm block without `nostack` a call-aligned stack.
    unsafe {
        let v = _mm_loadu_pd(x.as_ptr());
        let r: __m128d;
        asm!(
            "call {target}",
            target = in(reg) target,
            inout("xmm0") v => r,
            clobber_abi("C"),
        );
        _mm_storeu_pd(out.as_mut_ptr(), r);
    }
    out
}

#[cfg(not(libmvec))]
fn lanes(x: [f64; 2], f: Lanes) -> [f64; 2] {
    match f {
        Lanes::Sin => [x[0].sin(), x[1].sin()],
        Lanes::Cos => [x[0].cos(), x[1].cos()],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vector_sine_of_a_right_angle_is_libmvecs() {
        let q = [std::f64::consts::FRAC_PI_2, 45f64.to_radians()];
        let s = sin2(q);
        let c = cos2(q);
        if vector_results() {
            // libmvec's SSE4.1 result (Debian 12 glibc, where the reference binary runs):
            // one ulp below 1 at pi/2, where scalar sin is exactly 1.
            assert_eq!(s[0], 0.9999999999999999);
        } else {
            assert_eq!(s[0], 1.0);
        }
        // Whatever the implementation: within libmvec's documented 4 ulp of the true values.
        assert!((s[1] - std::f64::consts::FRAC_1_SQRT_2).abs() <= 4.0 * f64::EPSILON);
        assert!((c[1] - std::f64::consts::FRAC_1_SQRT_2).abs() <= 4.0 * f64::EPSILON);
        assert!(c[0].abs() < 1e-15);
    }
}
