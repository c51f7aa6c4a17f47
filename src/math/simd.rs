//! The SIMD level the packet kernel runs at, chosen at run time so that one
//! build runs on any CPU of its architecture.
//!
//! The build itself targets the architecture's baseline (SSE2 on x86-64,
//! NEON on aarch64). [`Level::run`] compiles a closure a second and third
//! time for AVX2 and AVX-512 (the `pulp` crate does the dispatch), and the
//! packets ([`super::F32x8`]) are plain arrays that the compiler
//! vectorizes at the width the level allows. Every level computes the same
//! IEEE 754 operations in the same order, so a frame has the same bytes at
//! every level (`tests/simd_levels.rs` renders at each and compares).
//!
//! `HILIGHT_SIMD` forces a level: `sse2`, `avx2` or `avx512` on x86-64,
//! `neon` on aarch64 (`scalar` on other architectures). Unset, AVX2 is used
//! where the CPU has it ([`Level::preferred`]). The manifest records the
//! level a render used.

use std::sync::OnceLock;

/// The environment variable that forces a level.
pub const ENV_VAR: &str = "HILIGHT_SIMD";

/// An instruction-set level the packet kernel can run at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Level {
    /// The build's baseline: SSE2 on x86-64, NEON on aarch64.
    Baseline,
    /// x86-64-v3: AVX2 (256-bit lanes).
    #[cfg(target_arch = "x86_64")]
    Avx2,
    /// x86-64-v4: AVX-512.
    #[cfg(target_arch = "x86_64")]
    Avx512,
}

impl Level {
    /// Every level of this architecture, lowest first.
    pub const ALL: &[Level] = &[
        Level::Baseline,
        #[cfg(target_arch = "x86_64")]
        Level::Avx2,
        #[cfg(target_arch = "x86_64")]
        Level::Avx512,
    ];

    /// The name `HILIGHT_SIMD` and the manifest use.
    pub fn name(self) -> &'static str {
        match self {
            Level::Baseline if cfg!(target_arch = "x86_64") => "sse2",
            Level::Baseline if cfg!(target_arch = "aarch64") => "neon",
            Level::Baseline => "scalar",
            #[cfg(target_arch = "x86_64")]
            Level::Avx2 => "avx2",
            #[cfg(target_arch = "x86_64")]
            Level::Avx512 => "avx512",
        }
    }

    /// This CPU can run the level.
    pub fn is_available(self) -> bool {
        match self {
            Level::Baseline => true,
            #[cfg(target_arch = "x86_64")]
            Level::Avx2 => pulp::x86::V3::is_available(),
            #[cfg(target_arch = "x86_64")]
            Level::Avx512 => pulp::x86::V4::is_available(),
        }
    }

    /// The levels this CPU can run, lowest first.
    pub fn available() -> Vec<Level> {
        Level::ALL
            .iter()
            .copied()
            .filter(|level| level.is_available())
            .collect()
    }

    /// The level used when `HILIGHT_SIMD` is unset: AVX2 where the CPU has
    /// it, else the baseline. AVX-512 only when asked for: on this
    /// project's Xeon it ran the bench orbit no faster than AVX2, and
    /// slower in most runs (docs/speed.md).
    pub fn preferred() -> Level {
        #[cfg(target_arch = "x86_64")]
        if Level::Avx2.is_available() {
            return Level::Avx2;
        }
        Level::Baseline
    }

    /// The level `HILIGHT_SIMD` names, or [`Level::preferred`] when it is unset; an
    /// unknown name, or a level this CPU lacks, is bad input (the message
    /// says which).
    pub fn from_env() -> Result<Level, String> {
        let Some(name) = std::env::var_os(ENV_VAR) else {
            return Ok(Level::preferred());
        };
        let known = || {
            Level::ALL
                .iter()
                .map(|l| l.name())
                .collect::<Vec<_>>()
                .join(", ")
        };
        let level = (name.to_str())
            .and_then(|name| Level::ALL.iter().copied().find(|l| l.name() == name))
            .ok_or_else(|| {
                format!(
                    "{ENV_VAR}={}: not a SIMD level (one of: {})",
                    name.to_string_lossy(),
                    known()
                )
            })?;
        if !level.is_available() {
            return Err(format!(
                "{ENV_VAR}={}: this CPU lacks it (it has: {})",
                level.name(),
                (Level::available().iter().map(|l| l.name()))
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
        }
        Ok(level)
    }

    /// The level of this process: [`Level::from_env`], read once. The CLI
    /// checks `HILIGHT_SIMD` before it renders (exit 2 when invalid); a
    /// library caller with an invalid one gets [`Level::preferred`].
    pub fn current() -> Level {
        static CURRENT: OnceLock<Level> = OnceLock::new();
        *CURRENT.get_or_init(|| Level::from_env().unwrap_or_else(|_| Level::preferred()))
    }

    /// `f.call()` compiled for this level. Only what is inlined into the
    /// level's clone is compiled for it: `f`'s `call` must be
    /// `#[inline(always)]` (which a closure's cannot be), and so must what
    /// it calls, down to the lanes ([`super::F32x8`]).
    #[inline(always)]
    pub fn run<F: pulp::NullaryFnOnce>(self, f: F) -> F::Output {
        match self {
            Level::Baseline => f.call(),
            #[cfg(target_arch = "x86_64")]
            Level::Avx2 => match pulp::x86::V3::try_new() {
                Some(simd) => simd.vectorize(f),
                None => f.call(),
            },
            #[cfg(target_arch = "x86_64")]
            Level::Avx512 => match pulp::x86::V4::try_new() {
                Some(simd) => simd.vectorize(f),
                None => f.call(),
            },
        }
    }
}
