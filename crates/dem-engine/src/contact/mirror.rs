//! A plane of mirror symmetry: the simulated particles are one half of a
//! system symmetric about a coordinate plane, and each interacts with the
//! mirror images of the particles near the plane as with real neighbours.
//!
//! # Physics
//!
//! The reflection M flips the coordinate along the plane's axis. The image
//! of particle j sits at M x_j and moves with M v_j; its angular velocity,
//! a pseudo-vector, is −M ω_j (the components in the plane flip, the one
//! along the axis stays). A particle i near the plane touches images j'
//! exactly as it would touch the real particles of the other half. By the
//! symmetry the force on j from i' is the mirror of the force on j' from
//! i: with f and τ_i, τ_j the force on i and the torques on i and j' of
//! one evaluation of the pair (i, j'), j receives −M f and −M τ_j. So each
//! unordered pair {i, j} is evaluated once (i ≤ j); i = j is a particle
//! and its own image, whose contact carries no tangential force (the
//! contact points move together) but does resist rolling (the two spheres
//! counter-rotate).
//!
//! A frictionless wall in the plane stands for the self-image contacts
//! only (the normal Hertz force of a sphere on its image equals that on a
//! rigid plane); it loses every contact between a particle and another
//! particle's image: their friction, rolling resistance and cohesion
//! across the plane.
//!
//! # Invariants
//!
//! * Particles stay on the lower side (coordinate below the plane); one
//!   that is found beyond it at a neighbour-list build stops the run with
//!   [`EngineError::BeyondSymmetryPlane`]. The self-image repels a
//!   particle whose centre comes within a radius of the plane, so only a
//!   run that is already failing gets there.
//! * Walls are the user's to make symmetric: the engine computes the
//!   contacts of real particles with real walls only, and the images'
//!   wall contacts are their mirrors. A wall normal to the plane (a floor)
//!   or on the particles' side only is fine; one that crosses the plane
//!   must be its own mirror image.
//! * The pairs are listed at every neighbour-list build from the grid
//!   (the image of j is never nearer to i than j itself, so j lies in i's
//!   neighbour cells), sorted by (i, j), with their histories carried over
//!   through re-sorts and removals. They are evaluated in parallel, each
//!   writing only its own history, and their forces are added serially in
//!   list order: the same bits on any number of threads.

use dem_contact::{ContactHistory, ContactLaw, Vec3};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::kernel::{contact_kernel, Other, PairOut, Shared};
use crate::broad_phase::neighbor::BuildInput;
use crate::domain::Domain;
use crate::error::EngineError;

/// A plane of mirror symmetry normal to a coordinate axis; the particles
/// live below it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SymmetryPlane {
    /// The axis normal to the plane (0: x, 1: y, 2: z).
    pub axis: usize,
    /// The plane's coordinate along `axis` (m).
    pub position: f64,
}

impl SymmetryPlane {
    /// Checks the plane against the domain: a valid axis that is not
    /// periodic, and a position within the domain's extent along it.
    pub fn validate(&self, domain: &Domain) -> Result<(), EngineError> {
        let a = self.axis;
        if a > 2 {
            return Err(EngineError::config("symmetry.axis", format!("{a} must be 0, 1 or 2")));
        }
        if domain.periodic[a] {
            return Err(EngineError::config(
                "symmetry.axis",
                format!("axis {a} is periodic: a plane of symmetry needs a bounded axis"),
            ));
        }
        let p = self.position;
        if !(p.is_finite() && p > domain.min[a] && p <= domain.max[a]) {
            return Err(EngineError::config(
                "symmetry.position",
                format!(
                    "{p} must lie in (domain.min[{a}], domain.max[{a}]] = ({}, {}]",
                    domain.min[a], domain.max[a]
                ),
            ));
        }
        Ok(())
    }

    /// The image of a point.
    #[inline]
    pub fn point(&self, x: &Vec3) -> Vec3 {
        let mut y = *x;
        y[self.axis] = 2.0 * self.position - x[self.axis];
        y
    }

    /// The image of a polar vector (a velocity, a force): M v.
    #[inline]
    pub fn vector(&self, v: &Vec3) -> Vec3 {
        let mut w = *v;
        w[self.axis] = -v[self.axis];
        w
    }

    /// The image of a pseudo-vector (an angular velocity, a torque): −M ω.
    #[inline]
    pub fn pseudo(&self, w: &Vec3) -> Vec3 {
        -self.vector(w)
    }

    /// Distance of `x` below the plane (negative beyond it).
    #[inline]
    pub fn depth(&self, x: &Vec3) -> f64 {
        self.position - x[self.axis]
    }

    /// A contact history seen from the other particle of a mirror pair:
    /// the history of (j, i') from that of (i, j'). The tangential spring
    /// (a force on i) becomes −M t, the rolling spring (a moment) M r.
    fn swapped(&self, mut h: ContactHistory) -> ContactHistory {
        h.tangential = -self.vector(&h.tangential);
        h.rolling = self.vector(&h.rolling);
        h
    }
}

/// A particle i and the image of particle j (i ≤ j), with the history of
/// the contact as seen from i.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MirrorPair {
    /// The particle that the force is computed on.
    pub i: u32,
    /// The particle whose image it touches (`j ≥ i`).
    pub j: u32,
    /// History of the contact (i, j').
    #[serde(with = "crate::history_serde")]
    pub hist: ContactHistory,
}

/// Every pair of a particle and an image within the list's cut-off,
/// sorted by (i, j).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct MirrorPairs {
    /// The pairs.
    pub pairs: Vec<MirrorPair>,
}

impl MirrorPairs {
    /// Number of listed pairs.
    pub fn len(&self) -> usize {
        self.pairs.len()
    }

    /// Whether none are listed.
    pub fn is_empty(&self) -> bool {
        self.pairs.is_empty()
    }

    /// Lists the pairs anew from the grid of `inp` (`reach`: the grid's
    /// cell size, no cut-off being larger), carrying over the states of
    /// pairs listed before. `new_of_old` maps the previous indices to the
    /// current ones (`u32::MAX`: removed) after a re-sort or removal.
    pub(crate) fn rebuild(
        &mut self,
        plane: &SymmetryPlane,
        inp: &BuildInput<'_>,
        reach: f64,
        new_of_old: Option<&[u32]>,
    ) -> Result<(), EngineError> {
        let p = inp.particles;
        if let Some(i) = (0..p.len()).find(|&i| plane.depth(&p.position[i]) < 0.0) {
            return Err(EngineError::BeyondSymmetryPlane {
                id: p.id[i],
                coordinate: p.position[i][plane.axis],
                plane: plane.position,
            });
        }
        // The old states keyed by current indices, sorted.
        let mut old: Vec<((u32, u32), ContactHistory)> = std::mem::take(&mut self.pairs)
            .into_iter()
            .filter(|m| m.hist != ContactHistory::default())
            .filter_map(|m| {
                let map = |o: u32| match new_of_old {
                    Some(t) => t.get(o as usize).copied().filter(|&x| x != u32::MAX),
                    None => Some(o),
                };
                let (a, b) = (map(m.i)?, map(m.j)?);
                Some(if a <= b { ((a, b), m.hist) } else { ((b, a), plane.swapped(m.hist)) })
            })
            .collect();
        old.sort_unstable_by_key(|e| e.0);
        let listed: Vec<Vec<u32>> = (0..p.len())
            .into_par_iter()
            .map(|i| {
                let xi = p.position[i];
                let mut out = Vec::new();
                if plane.depth(&xi) >= reach {
                    return out;
                }
                let (ri, mi) = (p.radius[i], p.material[i]);
                inp.grid.for_each_neighbour_cell(inp.grid.coords(&xi), |cell| {
                    for &j in inp.grid.cell(cell) {
                        let ju = j as usize;
                        if ju < i {
                            continue;
                        }
                        let cut = ri + p.radius[ju] + inp.matrix.gap(mi, p.material[ju]) + inp.skin;
                        let image = plane.point(&p.position[ju]);
                        if inp.domain.delta(&xi, &image).norm_squared() < cut * cut {
                            out.push(j);
                        }
                    }
                });
                out.sort_unstable();
                out
            })
            .collect();
        self.pairs = listed
            .into_iter()
            .enumerate()
            .flat_map(|(i, js)| js.into_iter().map(move |j| (i as u32, j)))
            .map(|(i, j)| {
                let hist = old.binary_search_by_key(&(i, j), |e| e.0).map(|k| old[k].1).unwrap_or_default();
                MirrorPair { i, j, hist }
            })
            .collect();
        Ok(())
    }

    /// Adds the forces and torques of every pair with an image into
    /// `force` and `torque` (`s` with the particles' state).
    pub(crate) fn forces<L: ContactLaw>(
        &mut self,
        law: &L,
        plane: &SymmetryPlane,
        s: &Shared<'_>,
        force: &mut [Vec3],
        torque: &mut [Vec3],
    ) {
        let out: Vec<Option<PairOut>> = self
            .pairs
            .par_iter_mut()
            .map(|m| image_contact(law, plane, s, m.i as usize, m.j as usize, &mut m.hist))
            .collect();
        for (m, o) in self.pairs.iter().zip(out) {
            let Some(PairOut { f, ti, tj }) = o else { continue };
            let (i, j) = (m.i as usize, m.j as usize);
            force[i] += f;
            torque[i] += ti;
            if j != i {
                force[j] -= plane.vector(&f);
                torque[j] += plane.pseudo(&tj);
            }
        }
    }
}

/// The contact of particle i with the image of particle j: the force on
/// i and the torques on i and on the image.
fn image_contact<L: ContactLaw>(
    law: &L,
    plane: &SymmetryPlane,
    s: &Shared<'_>,
    i: usize,
    j: usize,
    hist: &mut ContactHistory,
) -> Option<PairOut> {
    let other = Other {
        d: s.domain.delta(&s.pos[i], &plane.point(&s.pos[j])),
        radius: s.radius[j],
        mass: s.mass[j],
        material: s.material[j],
    };
    contact_kernel(law, s, i, other, || (plane.vector(&s.vel[j]), plane.pseudo(&s.omega[j])), hist)
}

#[cfg(test)]
mod tests {
    use dem_contact::{EpsdParams, HertzMindlinJkr, Material, PairCoefficients, RollingResistance};

    use super::*;
    use crate::materials::MaterialTable;

    /// The history carried to the other particle of a mirror pair
    /// ([`SymmetryPlane::swapped`]) gives that particle the mirror of the
    /// force and torque the first one's image feels: the pair evaluated
    /// from j with it equals the pair from i, mirrored and reversed.
    #[test]
    fn a_swapped_history_evaluates_to_the_mirrored_reaction() {
        let c = PairCoefficients {
            restitution: 0.3,
            static_friction: 0.5,
            rolling_friction: 0.2,
            surface_energy: 0.5,
        };
        let law =
            HertzMindlinJkr { rolling: RollingResistance::Epsd(EpsdParams::default()), ..Default::default() };
        let mut matrix = MaterialTable::single(Material::default(), c).build().unwrap();
        matrix.set_gaps(&law, 2e-3);
        let plane = SymmetryPlane { axis: 1, position: 0.0 };
        let pos = [Vec3::new(0.0, -1.8e-3, 0.0), Vec3::new(1.0e-3, -1.7e-3, 0.4e-3)];
        let vel = [Vec3::new(0.05, 0.02, -0.03), Vec3::new(-0.04, 0.01, 0.02)];
        let omega = [Vec3::new(30.0, -10.0, 20.0), Vec3::new(-10.0, 25.0, 5.0)];
        let (radius, mass) = ([2e-3, 1.8e-3], [8e-5, 6e-5]);
        let domain = Domain::default();
        let s = Shared {
            pos: &pos,
            vel: &vel,
            omega: &omega,
            radius: &radius,
            mass: &mass,
            material: &[0, 0],
            matrix: &matrix,
            domain: &domain,
            dt: 1e-6,
        };
        let eval = |i: usize, j: usize, h: &mut ContactHistory| {
            image_contact(&law, &plane, &s, i, j, h).expect("in contact")
        };
        let mut h = ContactHistory {
            tangential: Vec3::new(1e-3, 2e-4, -5e-4),
            rolling: Vec3::new(2e-7, -1e-7, 3e-7),
            contact_radius: 3e-4,
            ..Default::default()
        };
        let mut h_j = plane.swapped(h);
        let from_i = eval(0, 1, &mut h);
        let from_j = eval(1, 0, &mut h_j);
        let close = |a: Vec3, b: Vec3| (a - b).norm() <= 1e-12 * b.norm().max(1e-12);
        assert!(close(from_j.f, -plane.vector(&from_i.f)), "{:?} against {:?}", from_j.f, from_i.f);
        assert!(close(from_j.ti, plane.pseudo(&from_i.tj)), "{:?} against {:?}", from_j.ti, from_i.tj);
        assert!(close(from_j.tj, plane.pseudo(&from_i.ti)), "{:?} against {:?}", from_j.tj, from_i.ti);
        // And the springs the step leaves stay each other's swap.
        let back = plane.swapped(h_j);
        assert!(close(back.tangential, h.tangential) && close(back.rolling, h.rolling));
        // A plain (unmirrored) copy of the history is not the same contact.
        let mut plain = h;
        let wrong = eval(1, 0, &mut plain);
        assert!(!close(wrong.f, -plane.vector(&from_i.f)));
    }
}
