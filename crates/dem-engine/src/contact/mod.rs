//! The particle-pair contacts: one contact's kernel (`kernel.rs`), the
//! block-parallel pair pass that keeps the bits independent of the thread
//! count (`pass.rs`), its four-lane version for the standard law
//! (`x4.rs`), and the contacts with the mirror images of a symmetry plane
//! (`mirror.rs`). The particle-wall contacts are in [`crate::walls`].

pub(crate) mod kernel;
pub(crate) mod mirror;
pub(crate) mod pass;
#[cfg(target_arch = "x86_64")]
mod x4;

use dem_contact::ContactLaw;

/// Which kernel the pair loop uses for its blocks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PairKernel {
    /// Four contacts at a time where the law is the standard one in a
    /// configuration it supports ([`dem_contact::HertzMindlinJkr::supports_x4`])
    /// and the CPU has AVX2; one at a time otherwise. The same bits either
    /// way. The default.
    #[default]
    Auto,
    /// One contact at a time, always.
    Scalar,
}

impl PairKernel {
    /// The standard law the four-lane kernel would evaluate, when it is
    /// used for `law` on this CPU.
    pub(crate) fn four_lane<L: ContactLaw>(self, law: &L) -> Option<&dem_contact::HertzMindlinJkr> {
        if self == PairKernel::Scalar || !avx2() {
            return None;
        }
        law.as_standard().filter(|l| l.supports_x4())
    }
}

fn avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}
