//! Runtime CPU-feature dispatch for the model's vectorised kernels (issue 14: a portable
//! binary, no `-C target-cpu=native`, wider vectors where the CPU has them).
//!
//! The shipped library is compiled for its target's baseline (x86_64: SSE2, two f64 lanes).
//! A kernel of `model` that pays from wider vectors (plain safe Rust: `model` forbids
//! `unsafe`) is written once as an `#[inline(always)]` function and called through
//! [`dispatch`], which runs it compiled for AVX2 (four f64 lanes) where the CPU has AVX2,
//! and compiled for the baseline elsewhere (other CPUs, other architectures: the plain code).
//! Both instances are out of line, so each is compiled (and vectorised) on its own.
//!
//! The two paths give the same results to the bit: element-wise IEEE 754 arithmetic (+, -,
//! *, /, sqrt, min, max, compares and selects) rounds each lane as a scalar instruction
//! would, whatever the vector width; `fma` is not enabled (a fused multiply-add rounds once
//! where a * b + c rounds twice), Rust never contracts a * b + c on its own, and no sum is
//! reordered (no fast-math). Tests: `simd::tests`, and the model's bit-for-bit tests run on
//! both paths (`contact::strips::tests::dispatched_kernels_are_the_baseline_kernels_bit_for_bit`).
//!
//! `RAILWAGON_SIMD=baseline` in the environment (read once, at the first dispatch) keeps a
//! process on the baseline path: to compare the paths, or to rule the dispatch out.

use std::sync::atomic::{AtomicU8, Ordering};

/// The instruction set the dispatched kernels run with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Level {
    /// The target's baseline (x86_64: SSE2), what the library is compiled for.
    Baseline,
    /// x86_64 with AVX2 (and AVX), detected at run time.
    Avx2,
}

/// 0 until [`level`] first runs, then 1 + the detected [`Level`].
static DETECTED: AtomicU8 = AtomicU8::new(0);

/// The level of this process: detected once (`is_x86_feature_detected!`, the environment)
/// and cached; the same for every instance and thread.
#[inline(always)]
pub fn level() -> Level {
    let l = match DETECTED.load(Ordering::Relaxed) {
        0 => detect(),
        1 => Level::Baseline,
        _ => Level::Avx2,
    };
    #[cfg(test)]
    let l = l.min(tests::FORCED.with(|f| f.get()));
    l
}

/// Whether dispatched kernels run wider than the baseline (AVX2): for a kernel that pays
/// only there, its caller keeps the baseline's own code elsewhere (the same bits).
#[inline(always)]
pub fn wide() -> bool {
    level() > Level::Baseline
}

/// The level this CPU supports, less what `RAILWAGON_SIMD=baseline` rules out; cached.
#[cold]
#[inline(never)]
fn detect() -> Level {
    let baseline_asked = std::env::var_os("RAILWAGON_SIMD").is_some_and(|v| v == "baseline");
    #[cfg(target_arch = "x86_64")]
    let l = if !baseline_asked && std::arch::is_x86_feature_detected!("avx2") {
        Level::Avx2
    } else {
        Level::Baseline
    };
    #[cfg(not(target_arch = "x86_64"))]
    let l = {
        let _ = baseline_asked;
        Level::Baseline
    };
    DETECTED.store(1 + l as u8, Ordering::Relaxed);
    l
}

/// Runs `kernel` compiled for the best [`level`] of this CPU. Call it as
/// `dispatch(#[inline(always)] || f(..))` with `f` itself `#[inline(always)]`, so that the
/// kernel's body is compiled into each instance (without the closure's attribute LLVM kept
/// the closure out of line, and both instances called the same baseline code).
#[inline(always)]
pub fn dispatch<R>(kernel: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    if level() == Level::Avx2 {
        // SAFETY: `level()` is `Avx2` only where `detect` found
        // `is_x86_feature_detected!("avx2")` true, so this CPU executes AVX2 instructions.
        return unsafe { avx2(kernel) };
    }
    baseline(kernel)
}

/// `kernel` compiled for the baseline, whatever the CPU (the reference the tests compare
/// the dispatched path with).
#[inline(never)]
pub fn baseline<R>(kernel: impl FnOnce() -> R) -> R {
    kernel()
}

/// `kernel` compiled with AVX2 (and AVX) enabled; not `fma`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline(never)]
fn avx2<R>(kernel: impl FnOnce() -> R) -> R {
    kernel()
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use std::cell::Cell;

    thread_local! {
        /// The highest level this test thread's dispatches may use ([`with_level`]).
        pub(super) static FORCED: Cell<Level> = const { Cell::new(Level::Avx2) };
    }

    /// Runs `f` with this thread's dispatches at most at `l` (tests only: the other test
    /// threads are not affected; never above what the CPU has).
    pub(crate) fn with_level<R>(l: Level, f: impl FnOnce() -> R) -> R {
        let old = FORCED.with(|c| c.replace(l));
        let r = f();
        FORCED.with(|c| c.set(old));
        r
    }

    /// Whether this machine runs the AVX2 path (else both paths are the baseline).
    pub(crate) fn avx2_available() -> bool {
        level() == Level::Avx2
    }

    #[inline(always)]
    fn kernel(a: &[f64; 16], b: &[f64; 16]) -> [f64; 16] {
        let mut out = [0.0; 16];
        for j in 0..16 {
            out[j] = (a[j] * b[j] - a[j] / b[j]).sqrt().max(-b[j]) + (a[j] + b[j]).min(1.0);
        }
        out
    }

    #[test]
    fn a_forced_baseline_runs_the_baseline_and_the_paths_agree_bit_for_bit() {
        // Element-wise IEEE arithmetic rounds each lane alike at any vector width: the
        // dispatched and the baseline instance of one kernel give the same bits, over
        // normal, subnormal, signed-zero, infinite and NaN inputs.
        let specials = [
            0.0,
            -0.0,
            1.0,
            -3.5,
            1e-310,
            -2.2e-308,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            f64::MAX,
            0.1,
            7.25e3,
            -1e-300,
            2.0,
            1.0 / 3.0,
            -0.75,
        ];
        for s in 0..16 {
            let a: [f64; 16] = std::array::from_fn(|j| specials[(j + s) % 16]);
            let b: [f64; 16] = std::array::from_fn(|j| specials[(3 * j + 5 * s + 1) % 16]);
            let d = dispatch(|| kernel(&a, &b));
            let r = baseline(|| kernel(&a, &b));
            let forced = with_level(Level::Baseline, || {
                assert_eq!(level(), Level::Baseline);
                dispatch(|| kernel(&a, &b))
            });
            for j in 0..16 {
                assert_eq!(
                    d[j].to_bits(),
                    r[j].to_bits(),
                    "lane {j}: {} {}",
                    a[j],
                    b[j]
                );
                assert_eq!(forced[j].to_bits(), r[j].to_bits());
            }
        }
        // Detected once: the same answer afterwards (AVX2 only on x86_64).
        assert_eq!(level(), level());
        if !cfg!(target_arch = "x86_64") {
            assert_eq!(level(), Level::Baseline);
        }
    }
}
