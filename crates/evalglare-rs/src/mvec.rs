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
    #[cfg(libmvec)]
    {
        // SAFETY: the symbol is glibc's, taking and returning two doubles in xmm0 and
        // clobbering only what the C calling convention allows (x86_64 vector function ABI).
        unsafe { linked::call(x, linked::Fn::Sin) }
    }
    #[cfg(not(libmvec))]
    {
        [x[0].sin(), x[1].sin()]
    }
}

/// cos of both lanes, as `_ZGVbN2v_cos` computes it.
#[inline]
pub fn cos2(x: [f64; 2]) -> [f64; 2] {
    #[cfg(libmvec)]
    {
        // SAFETY: as in sin2.
        unsafe { linked::call(x, linked::Fn::Cos) }
    }
    #[cfg(not(libmvec))]
    {
        [x[0].cos(), x[1].cos()]
    }
}

/// Whether the calls go to libmvec (false: the scalar stand-ins).
pub const LINKED: bool = cfg!(libmvec);

#[cfg(libmvec)]
mod linked {
    use std::arch::asm;
    use std::arch::x86_64::{__m128d, _mm_loadu_pd, _mm_storeu_pd};

    // Declared without a signature: Rust cannot pass SIMD types through `extern "C"` on
    // stable (simd_ffi), so the calls below are made in inline assembly.
    extern "C" {
        fn _ZGVbN2v_sin();
        fn _ZGVbN2v_cos();
    }

    pub enum Fn {
        Sin,
        Cos,
    }

    pub unsafe fn call(x: [f64; 2], f: Fn) -> [f64; 2] {
        let v = _mm_loadu_pd(x.as_ptr());
        let r: __m128d;
        // Rust guarantees a call-aligned stack on entry to an asm block (no `nostack`);
        // clobber_abi("C") marks every caller-saved register as clobbered.
        match f {
            Fn::Sin => asm!(
                "call {f}@PLT",
                f = sym _ZGVbN2v_sin,
                inout("xmm0") v => r,
                clobber_abi("C"),
            ),
            Fn::Cos => asm!(
                "call {f}@PLT",
                f = sym _ZGVbN2v_cos,
                inout("xmm0") v => r,
                clobber_abi("C"),
            ),
        }
        let mut out = [0.0; 2];
        _mm_storeu_pd(out.as_mut_ptr(), r);
        out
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
        if LINKED {
            // libmvec's result (Debian 12 glibc, as the reference binary runs): one ulp below 1 at pi/2,
            // where scalar sin is exactly 1.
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
