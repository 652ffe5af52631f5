//! The context a contact law reads and writes: geometry, kinematics, history
//! and the forces it produces.
//!
//! Sign conventions, used by every law in this crate:
//!
//! * `normal` is the unit vector from partner j to particle i;
//! * `overlap` δ = r_i + r_j − |x_i − x_j| (a wall: r_i − distance), so a gap
//!   is a negative overlap;
//! * `v_rel` is the velocity of i relative to j *at the contact point*,
//!   including the rotational parts;
//! * the output normal force is a scalar along `normal` acting on i
//!   (positive repels), the tangential force and torques act on i; the
//!   engine applies the opposite to j.

use nalgebra::Vector3;

use crate::constants::PairConstants;

/// A 3-vector of `f64`.
pub type Vec3 = Vector3<f64>;

/// Bit of [`ContactHistory::flags`]: the JKR neck exists (formed at δ = 0 on
/// approach, kept until δ < δ_c on separation).
pub const FLAG_JKR_BONDED: u32 = 1;
/// Bit of [`ContactHistory::flags`]: a liquid bridge exists (formed at
/// contact, kept until the gap exceeds its rupture distance).
pub const FLAG_BRIDGE: u32 = 2;
/// First bit free for effects written outside this crate; bits below it are
/// reserved for this crate's laws.
pub const FLAG_USER_FIRST: u32 = 1 << 8;

/// State a contact carries from one step to the next.
///
/// The engine keeps one per interacting pair and drops it when no law marks
/// the pair as interacting ([`ContactForces::interacting`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactHistory {
    /// Elastic tangential spring force (N) on i, in the tangent plane
    /// (incremental Mindlin history, see [`crate::MindlinTangential`]).
    pub tangential: Vec3,
    /// Rolling spring (EPSD): the elastic rolling moment (N·m).
    pub rolling: Vec3,
    /// Contact radius a (m) at the previous step, for rescaling the
    /// tangential spring when the contact unloads.
    pub contact_radius: f64,
    /// Largest overlap (m) reached since the contact formed (plastic
    /// unloading, see [`crate::PlasticUnloading`]).
    pub max_overlap: f64,
    /// Bit flags ([`FLAG_JKR_BONDED`], [`FLAG_BRIDGE`], user bits from
    /// [`FLAG_USER_FIRST`]).
    pub flags: u32,
}

/// Which optional parts of a [`ContactHistory`] a law uses
/// ([`crate::ContactLaw::history_needs`]). The tangential spring, the
/// contact radius and the flags are always kept; these two are kept only
/// when some law in the stack says so, which keeps the engine's per-pair
/// state small (the rolling spring alone is 24 bytes a pair).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct HistoryNeeds {
    /// [`ContactHistory::rolling`] (an elastic rolling spring).
    pub rolling: bool,
    /// [`ContactHistory::max_overlap`] (plastic unloading).
    pub max_overlap: bool,
}

impl HistoryNeeds {
    /// Neither optional part.
    pub const NONE: Self = Self { rolling: false, max_overlap: false };
    /// Both optional parts.
    pub const ALL: Self = Self { rolling: true, max_overlap: true };

    /// What either needs.
    pub fn union(self, other: Self) -> Self {
        Self { rolling: self.rolling || other.rolling, max_overlap: self.max_overlap || other.max_overlap }
    }
}

/// The geometry and masses of a pair at this step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactGeometry {
    /// Overlap δ (m); negative is a gap.
    pub overlap: f64,
    /// Unit normal from j to i.
    pub normal: Vec3,
    /// Radius of i (m).
    pub radius_i: f64,
    /// Radius of j (m); `INFINITY` for a wall.
    pub radius_j: f64,
    /// Mass of i (kg).
    pub mass_i: f64,
    /// Mass of j (kg); `INFINITY` for a wall.
    pub mass_j: f64,
    /// Moment of inertia of i (kg·m²), `0.4·m·r²` for a solid sphere.
    pub inertia_i: f64,
    /// Moment of inertia of j (kg·m²); `INFINITY` for a wall.
    pub inertia_j: f64,
    /// Effective radius R* (m).
    pub r_eff: f64,
    /// Effective mass m* (kg).
    pub m_eff: f64,
}

impl ContactGeometry {
    /// Builds the geometry of solid sphere i against solid sphere j (or a
    /// wall when `radius_j`/`mass_j` are infinite), deriving R*, m* and the
    /// moments of inertia.
    #[inline]
    pub fn new(overlap: f64, normal: Vec3, radius_i: f64, radius_j: f64, mass_i: f64, mass_j: f64) -> Self {
        Self {
            overlap,
            normal,
            radius_i,
            radius_j,
            mass_i,
            mass_j,
            inertia_i: 0.4 * mass_i * radius_i * radius_i,
            inertia_j: if mass_j.is_finite() { 0.4 * mass_j * radius_j * radius_j } else { f64::INFINITY },
            r_eff: crate::mixing::harmonic(radius_i, radius_j),
            m_eff: crate::mixing::harmonic(mass_i, mass_j),
        }
    }
}

/// The relative motion of the pair at this step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactKinematics {
    /// Velocity of i relative to j at the contact point (m/s).
    pub v_rel: Vec3,
    /// Angular velocity of i minus that of j (rad/s).
    pub omega_rel: Vec3,
}

/// What the laws produce. Start from [`ContactForces::default`] (all zero).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactForces {
    /// Elastic (conservative) part of the normal force on i (N), along
    /// `normal`, positive repulsive; cohesion makes it negative.
    pub normal_elastic: f64,
    /// Dissipative part of the normal force on i (N), along `normal`.
    pub normal_damping: f64,
    /// Normal load that limits sliding and rolling friction (N, ≥ 0).
    pub friction_load: f64,
    /// Current normal contact stiffness S_n (N/m).
    pub normal_stiffness: f64,
    /// Contact radius a (m).
    pub contact_radius: f64,
    /// Tangential force on i (N).
    pub tangential: Vec3,
    /// Any further force on i (N), for effects that are neither normal nor
    /// tangential contact forces (a user's field force, for instance).
    pub extra: Vec3,
    /// Torque on i (N·m) beyond the moment of the tangential force
    /// (rolling resistance).
    pub torque_i: Vec3,
    /// Torque on j (N·m) beyond the moment of the tangential force. Not
    /// always `-torque_i`: EDEM's constant-torque rolling model uses each
    /// particle's own radius as the lever arm.
    pub torque_j: Vec3,
    /// Whether the pair interacts at all this step; when no law sets it the
    /// engine drops the pair's history.
    pub interacting: bool,
}

impl ContactForces {
    /// Total normal force on i (N) along `normal`.
    #[inline]
    pub fn normal_total(&self) -> f64 {
        self.normal_elastic + self.normal_damping
    }

    /// Total force on i (N).
    #[inline]
    pub fn force(&self, normal: &Vec3) -> Vec3 {
        normal * self.normal_total() + self.tangential + self.extra
    }
}

/// Everything a contact law may read and change, bundled so that a law's
/// signature stays one argument.
#[derive(Debug)]
pub struct ContactContext<'a> {
    /// Material-pair constants.
    pub pair: &'a PairConstants,
    /// Geometry of the pair.
    pub geometry: ContactGeometry,
    /// Relative motion.
    pub kinematics: ContactKinematics,
    /// Time step (s).
    pub dt: f64,
    /// History carried across steps.
    pub history: &'a mut ContactHistory,
    /// Forces accumulated by the laws evaluated so far.
    pub forces: ContactForces,
}

impl ContactContext<'_> {
    /// Normal component of the relative velocity (m/s), negative approaching.
    #[inline]
    pub fn normal_velocity(&self) -> f64 {
        self.kinematics.v_rel.dot(&self.geometry.normal)
    }

    /// Tangential part of the relative velocity (m/s).
    #[inline]
    pub fn tangential_velocity(&self) -> Vec3 {
        let n = self.geometry.normal;
        self.kinematics.v_rel - n * self.kinematics.v_rel.dot(&n)
    }
}
