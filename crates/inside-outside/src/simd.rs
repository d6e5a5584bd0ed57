//! Which vector extensions the kernels may use: what the CPU reports, capped by the
//! `MERIDIAN_SIMD` environment variable, read once per process.
//!
//! `MERIDIAN_SIMD=avx2` leaves AVX-512 unused on a CPU that has it, and `MERIDIAN_SIMD=scalar`
//! leaves AVX2 unused too: a way to measure the paths that AVX2-only and older machines take,
//! on any machine. Any other value (or none) uses everything the CPU has. Every path gives the
//! same bits (the kernels never fuse a multiply and an add), so the variable changes speed only.

/// The widest extension a kernel may use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Level {
    /// Portable code.
    Scalar,
    /// AVX2 (256-bit vectors).
    Avx2,
    /// AVX-512F (512-bit vectors).
    Avx512,
}

/// The level of this process: detected once, capped by `MERIDIAN_SIMD`.
#[inline]
pub(crate) fn level() -> Level {
    static LEVEL: std::sync::OnceLock<Level> = std::sync::OnceLock::new();
    *LEVEL.get_or_init(|| {
        let cap = match std::env::var("MERIDIAN_SIMD").as_deref() {
            Ok("scalar") => Level::Scalar,
            Ok("avx2") => Level::Avx2,
            _ => Level::Avx512,
        };
        detected().min(cap)
    })
}

/// What the CPU has.
fn detected() -> Level {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f") {
            return Level::Avx512;
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            return Level::Avx2;
        }
    }
    Level::Scalar
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_level_never_exceeds_the_cpu() {
        assert!(level() <= detected());
        #[cfg(target_arch = "x86_64")]
        if level() >= Level::Avx2 {
            assert!(std::arch::is_x86_feature_detected!("avx2"));
        }
    }
}
