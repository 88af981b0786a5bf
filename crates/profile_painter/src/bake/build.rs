//! Which build of a hot loop runs: the bake's few loops that gain from wider vectors are
//! compiled twice, for any CPU and for AVX2, and pick one at run time.

/// A build of a hot loop. [`Build::Avx2`] must only be chosen where the CPU has AVX2 (the
/// loops' AVX2 builds are called on that promise): take [`Build::for_this_cpu`], or check
/// first as the tests do.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Build {
    /// Compiled for any CPU of the target.
    Portable,
    /// Compiled for x86-64 with AVX2.
    #[cfg(target_arch = "x86_64")]
    Avx2,
}

impl Build {
    /// The widest build this CPU runs.
    pub fn for_this_cpu() -> Self {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            return Self::Avx2;
        }
        Self::Portable
    }
}

/// Runs `$portable` (a call of a loop's build for any CPU) or `$avx2` (the same call of its
/// `#[target_feature(enable = "avx2")]` twin), as `$build` picks: the one place the AVX2 builds
/// are entered.
macro_rules! in_build {
    ($build:expr, $portable:expr, $avx2:expr $(,)?) => {
        match $build {
            $crate::bake::build::Build::Portable => $portable,
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `Build::Avx2` is chosen only where the CPU has AVX2 (`Build::for_this_cpu`,
            // or a test that checked `avx2_here` first).
            #[allow(unsafe_code)]
            $crate::bake::build::Build::Avx2 => unsafe { $avx2 },
        }
    };
}
pub(super) use in_build;

/// Whether this CPU runs the AVX2 builds, for a test comparing them with the builds for any
/// CPU; where it does not, says loudly that `comparison` is not tested here.
#[cfg(all(test, target_arch = "x86_64"))]
pub(super) fn avx2_here(comparison: &str) -> bool {
    let here = std::arch::is_x86_feature_detected!("avx2");
    if !here {
        eprintln!("!!! {comparison}: NOT TESTED, this CPU has no AVX2 (only the build for any CPU runs)");
    }
    here
}
