//! The contact loops: particle pairs (block-parallel, deterministic) and
//! particle-wall contacts (chunk-parallel).
//!
//! # Determinism
//!
//! Particle i's force is a sum of pair forces; floating-point sums depend on
//! their order, so the order must not depend on the thread count. The pair
//! loop splits particles into blocks of `B` consecutive indices and a near
//! pair (i, j) has `i < j ≤ i + R·B` (`B` and the reach `R` are set at
//! neighbour-list builds from the data, never from the thread count), so
//! the task of block k writes only into blocks k ..= k + R. Blocks are
//! coloured k mod (R + 1); a task runs after every task of a lower colour
//! that writes into one of its blocks ([`block_order`]). No two running
//! tasks write the same particle, and every particle receives its
//! contributions in the order of the colours of the tasks that write it,
//! whatever the number of threads and the schedule. Far pairs follow
//! serially. Newton's third law holds exactly: j receives the negation of
//! the very number i receives.

use std::sync::{Mutex, MutexGuard};

use dem_contact::{evaluate, ContactGeometry, ContactHistory, ContactKinematics, ContactLaw, Vec3};
use rayon::prelude::*;

use crate::domain::Domain;
use crate::integrate::{finite, half_kick, start_chunk, ChunkState, PassSummary, StartStep};
use crate::materials::PairMatrix;
use crate::neighbor::{BlockRows, HistorySlot, NeighborList};
use crate::wall_contacts::{MeshCandidates, PlaneCandidates, WallContacts, WallEntry, WALL_CHUNK};
use crate::walls::mesh::{select_features, MeshHit};
use crate::walls::{closest_point_on_triangle, Feature, Wall, WallLoad, WallShape};

/// Read-only inputs of the contact loops.
pub(crate) struct Shared<'a> {
    pub pos: &'a [Vec3],
    /// Velocities (read by the pair loop; the wall pass reads its own,
    /// see [`wall_forces`]).
    pub vel: &'a [Vec3],
    /// Angular velocities (as `vel`).
    pub omega: &'a [Vec3],
    pub radius: &'a [f64],
    pub mass: &'a [f64],
    pub material: &'a [u16],
    pub matrix: &'a PairMatrix,
    pub domain: &'a Domain,
    pub dt: f64,
}

/// Result of one interacting pair: force on i, torques on i and j.
pub(crate) struct PairOut {
    pub f: Vec3,
    pub ti: Vec3,
    pub tj: Vec3,
}

/// The partner of particle i in a contact: a particle, or a particle's
/// mirror image ([`crate::symmetry`]).
pub(crate) struct Other {
    /// `x_i − x_partner` (nearest periodic image).
    pub d: Vec3,
    pub radius: f64,
    pub mass: f64,
    pub material: u16,
}

#[inline(always)]
fn pair_kernel<L: ContactLaw, H: HistorySlot>(
    law: &L,
    s: &Shared<'_>,
    i: usize,
    j: usize,
    slot: &mut H,
) -> Option<PairOut> {
    let other = Other {
        d: s.domain.delta(&s.pos[i], &s.pos[j]),
        radius: s.radius[j],
        mass: s.mass[j],
        material: s.material[j],
    };
    contact_kernel(law, s, i, other, || (s.vel[j], s.omega[j]), slot)
}

/// Whether partners of these radii and materials at squared distance
/// `dist2` interact: within their radii and the law's gap, and apart.
#[inline(always)]
pub(crate) fn in_reach(s: &Shared<'_>, (ri, mi): (f64, u16), (rj, mj): (f64, u16), dist2: f64) -> bool {
    let cut = ri + rj + s.matrix.gap(mi, mj);
    // Written as the complement so that a NaN distance counts as in reach
    // (and fails the finiteness checks downstream), as it always did.
    !(dist2 >= cut * cut || dist2 == 0.0)
}

/// The contact of particle i with `o`, whose velocity and angular
/// velocity `motion` gives (read only when they touch).
#[inline(always)]
pub(crate) fn contact_kernel<L: ContactLaw, H: HistorySlot>(
    law: &L,
    s: &Shared<'_>,
    i: usize,
    o: Other,
    motion: impl FnOnce() -> (Vec3, Vec3),
    slot: &mut H,
) -> Option<PairOut> {
    let d = o.d;
    let (ri, rj) = (s.radius[i], o.radius);
    let (mi, mj) = (s.material[i], o.material);
    let dist2 = d.norm_squared();
    if !in_reach(s, (ri, mi), (rj, mj), dist2) {
        // Most neighbours are not in contact: write only when there is
        // history to forget (saves dirtying a cache line per pair).
        if !slot.is_clear() {
            slot.clear();
        }
        return None;
    }
    let (vel_j, omega_j) = motion();
    let dist = dist2.sqrt();
    let n = d / dist;
    let delta = ri + rj - dist;
    let (ai, aj) = (ri - 0.5 * delta, rj - 0.5 * delta);
    let v_rel = s.vel[i] - vel_j - (s.omega[i] * ai + omega_j * aj).cross(&n);
    let g = ContactGeometry::new(delta, n, ri, rj, s.mass[i], o.mass);
    let k = ContactKinematics { v_rel, omega_rel: s.omega[i] - omega_j };
    let mut h = slot.load();
    let out = evaluate(law, s.matrix.get(mi, mj), g, k, s.dt, &mut h);
    if !out.interacting {
        slot.clear();
        return None;
    }
    slot.store(&h);
    let f = out.force(&n);
    let c = n.cross(&f);
    Some(PairOut { f, ti: out.torque_i - c * ai, tj: out.torque_j - c * aj })
}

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

/// Adds all pair forces and torques into `force` and `torque`.
/// `contacts[k]` holds block k's interacting pairs of the previous call
/// (the schedule's estimate of its work) and is updated with this call's.
pub(crate) fn pair_forces<L: ContactLaw>(
    law: &L,
    kernel: PairKernel,
    s: &Shared<'_>,
    nl: &mut NeighborList,
    force: &mut [Vec3],
    torque: &mut [Vec3],
    contacts: &mut Vec<u32>,
) {
    let n = force.len();
    if n == 0 {
        return;
    }
    let b = nl.block;
    let nb = nl.blocks.len();
    debug_assert_eq!(nb, n.div_ceil(b));
    // Block k writes into windows k ..= k + reach (`ws`, fewer at the end):
    // partner j of row r lies in window (j − base) / b.
    let reach = nl.reach;
    let shift = b.trailing_zeros();
    let run_block = |k: usize, blk: &mut BlockRows, ws: &mut [MutexGuard<'_, Window<'_>>]| -> u32 {
        let base = k * b;
        let rows = blk.start.len() - 1;
        let mut touching = 0u32;
        for r in 0..rows {
            let i = base + r;
            for e in blk.start[r] as usize..blk.start[r + 1] as usize {
                let j = blk.partner(i, e);
                if let Some(o) = pair_kernel(law, s, i, j, &mut blk.slot(e)) {
                    ws[0].force[r] += o.f;
                    ws[0].torque[r] += o.ti;
                    let jr = j - base;
                    let w = &mut ws[jr >> shift];
                    w.force[jr & (b - 1)] -= o.f;
                    w.torque[jr & (b - 1)] += o.tj;
                    touching += 1;
                }
            }
        }
        touching
    };
    contacts.resize(nb, 0);
    let priority: Vec<u64> = nl
        .blocks
        .iter()
        .zip(contacts.iter())
        .map(|(rows, &c)| rows.offset.len() as u64 + CONTACT_WEIGHT * u64::from(c))
        .collect();
    let windows: Vec<Mutex<Window<'_>>> = force
        .chunks_mut(b)
        .zip(torque.chunks_mut(b))
        .map(|(force, torque)| Mutex::new(Window { force, torque }))
        .collect();
    let tasks: Vec<(usize, &mut BlockRows)> = nl.blocks.iter_mut().enumerate().collect();
    let workers = rayon::current_num_threads();
    let x4 = kernel.four_lane(law);
    let counted = work_queue::run_graph(tasks, &priority, &block_order(nb, reach), workers, |(k, rows)| {
        // Never contended: the order of `block_order` keeps tasks that
        // share a window apart; the locks only prove it to the compiler.
        let mut ws: Vec<_> =
            windows[k..(k + reach + 1).min(nb)].iter().map(|w| w.lock().expect("pair-loop window")).collect();
        match x4 {
            #[cfg(target_arch = "x86_64")]
            #[allow(unsafe_code)]
            // SAFETY: `four_lane` returns a law only where the CPU has
            // AVX2, the one requirement of `run_block_avx2`.
            Some(law) => {
                let inputs = crate::pair_x4::BlockInputs { law, s, base: k * b, shift };
                unsafe { crate::pair_x4::run_block_avx2(&inputs, rows, &mut ws) }
            }
            _ => run_block(k, rows, &mut ws),
        }
    });
    drop(windows);
    contacts.copy_from_slice(&counted);
    for fp in nl.far.iter_mut() {
        let (i, j) = (fp.i as usize, fp.j as usize);
        if let Some(o) = pair_kernel(law, s, i, j, &mut fp.hist) {
            force[i] += o.f;
            force[j] -= o.f;
            torque[i] += o.ti;
            torque[j] += o.tj;
        }
    }
}

/// How many neighbour entries a contact is worth in the schedule's
/// estimate of a block's work (a contact is evaluated by the law; a
/// neighbour out of reach costs a distance check): 8.
const CONTACT_WEIGHT: u64 = 8;

/// The force and torque rows of one block, written by the pair loop's
/// tasks of that block and of the `reach` blocks before it.
pub(crate) struct Window<'a> {
    pub force: &'a mut [Vec3],
    pub torque: &'a mut [Vec3],
}

/// The pair loop's order of blocks, as the tasks each one unlocks: block
/// k (colour k mod (R + 1)) writes into blocks k ..= k + R, so it shares
/// particles with the blocks within R of it, and of any two such tasks the
/// one of lower colour runs first. With R = 1 that is the even-then-odd
/// order of a two-phase loop; without its barrier an odd block starts as
/// soon as its two even neighbours are done, and the threads take ready
/// blocks heaviest first ([`work_queue::run_graph`]). Blocks differ in
/// work: on the 8 000 bed the bottom block took 1.8 times as long as the
/// top full one while their neighbour entries were within 4 % of each
/// other. Traced there (2 threads, share of the pair loop's
/// time the threads were busy): two phases with a barrier, 8 blocks, 86 %;
/// this order, 8 blocks (R = 1) 90-92 %, 16 blocks (R = 2) 94-97 %, 32 blocks
/// (R = 4) 96 %.
fn block_order(nb: usize, reach: usize) -> Vec<Vec<usize>> {
    let c = reach + 1;
    (0..nb)
        .map(|k| {
            (k.saturating_sub(reach)..(k + reach + 1).min(nb))
                .filter(|&d| d % c > k % c && d.abs_diff(k) <= reach)
                .collect()
        })
        .collect()
}

/// A wall's state at this step.
pub(crate) struct WallNow<'a> {
    pub wall: &'a Wall,
    pub active: bool,
    pub offset: Vec3,
    pub velocity: Vec3,
    pub reference: Vec3,
}

/// The particle state that the wall pass reads and, once a chunk's forces
/// are complete, advances: the velocity Verlet's second half kick
/// (`v += f·(½dt/m)`, `ω += τ·(½dt/I)`, fused into the wall loop: one
/// parallel loop a step fewer) and, with `next`, the first pass of the
/// next step ([`start_chunk`]). Each is evaluated exactly as a separate
/// loop would, so the fusion changes no bit.
pub(crate) struct Motion<'a> {
    pub pos: &'a mut [Vec3],
    pub vel: &'a mut [Vec3],
    pub omega: &'a mut [Vec3],
    /// Kick by half of `dt` after the forces (false: forces only).
    pub kick: bool,
    /// After the kick, start the next step on the chunk (only with `kick`).
    pub next: Option<&'a StartStep<'a>>,
}

/// What the wall pass gives back.
pub(crate) struct WallPass {
    /// The load on each wall.
    pub loads: Vec<WallLoad>,
    /// Some kicked velocity is not finite (a chunk where one is does not
    /// start the next step).
    pub bad: bool,
    /// With [`Motion::next`] and no bad kick, the next step's first pass
    /// summary.
    pub next: Option<PassSummary>,
}

/// Evaluates the particle-wall contacts, adding forces to particles, and
/// with `motion.kick` applies the second half kick to each chunk once its
/// forces are complete (pair forces must be in `force` and `torque`
/// already), then with `motion.next` the next step's first pass.
///
/// `s.pos`, `s.vel` and `s.omega` are not read (they may be empty): a
/// chunk reads its own particles' state from `motion`, the slices it then
/// advances.
#[allow(clippy::too_many_arguments)]
pub(crate) fn wall_forces<L: ContactLaw>(
    law: &L,
    s: &Shared<'_>,
    walls: &[WallNow<'_>],
    cand: &MeshCandidates,
    planes: &PlaneCandidates,
    hist: &mut WallContacts,
    force: &mut [Vec3],
    torque: &mut [Vec3],
    motion: Motion<'_>,
) -> WallPass {
    let n = force.len();
    hist.fit(n);
    let next = motion.next.filter(|_| motion.kick);
    if n == 0 {
        return WallPass {
            loads: vec![WallLoad::default(); walls.len()],
            bad: false,
            next: next.map(|_| PassSummary::default()),
        };
    }
    let planes = PlaneLists { lists: planes, valid: planes.valid_for(walls.len(), |w| walls[w].wall, n) };
    let half_dt = 0.5 * s.dt;
    let partial: Vec<(Vec<WallLoad>, bool, PassSummary)> = hist
        .chunks
        .par_iter_mut()
        .zip(force.par_chunks_mut(WALL_CHUNK))
        .zip(torque.par_chunks_mut(WALL_CHUNK))
        .zip(motion.vel.par_chunks_mut(WALL_CHUNK))
        .zip(motion.omega.par_chunks_mut(WALL_CHUNK))
        .zip(motion.pos.par_chunks_mut(WALL_CHUNK))
        .enumerate()
        .map(|(c, (((((old, f), t), v), w), x))| {
            let base = c * WALL_CHUNK;
            let mut loads = vec![WallLoad::default(); walls.len()];
            if !walls.is_empty() {
                let new = wall_chunk(law, s, walls, cand, &planes, base, old, (x, v, w), f, t, &mut loads);
                *old = new;
            }
            let mut bad = false;
            let mut summary = PassSummary::default();
            if motion.kick {
                let (m, r) = (&s.mass[base..base + v.len()], &s.radius[base..base + v.len()]);
                for k in 0..v.len() {
                    half_kick(&mut v[k], &mut w[k], &f[k], &t[k], m[k], r[k], half_dt);
                    bad |= !(finite(&v[k]) && finite(&w[k]));
                }
                if let (Some(start), false) = (next, bad) {
                    let state =
                        ChunkState { vel: v, omega: w, pos: x, force: f, torque: t, mass: m, radius: r };
                    summary = start_chunk(start, base, state);
                }
            }
            (loads, bad, summary)
        })
        .collect();
    let mut total = vec![WallLoad::default(); walls.len()];
    let mut any_bad = false;
    let mut summary = PassSummary::default();
    for (p, bad, s) in partial {
        any_bad |= bad;
        summary = PassSummary::merge(summary, s);
        for (t, l) in total.iter_mut().zip(p) {
            t.force += l.force;
            t.torque += l.torque;
        }
    }
    WallPass { loads: total, bad: any_bad, next: next.filter(|_| !any_bad).map(|_| summary) }
}

/// The plane candidate lists and whether they hold this step.
struct PlaneLists<'a> {
    lists: &'a PlaneCandidates,
    valid: bool,
}

#[allow(clippy::too_many_arguments)]
fn wall_chunk<L: ContactLaw>(
    law: &L,
    s: &Shared<'_>,
    walls: &[WallNow<'_>],
    cand: &MeshCandidates,
    planes: &PlaneLists<'_>,
    base: usize,
    old: &[WallEntry],
    (pos, vel, omega): (&[Vec3], &[Vec3], &[Vec3]),
    f: &mut [Vec3],
    t: &mut [Vec3],
    loads: &mut [WallLoad],
) -> Vec<WallEntry> {
    let mut new = Vec::with_capacity(old.len() + 4);
    let mut cursor = 0usize;
    let mut hits: Vec<MeshHit> = Vec::new();
    // This chunk's (particle, plane) candidates, or none: every plane.
    let plane_list = planes.valid.then(|| planes.lists.range(base, base + f.len()));
    let mut pcur = 0usize;
    for li in 0..f.len() {
        let i = base + li;
        while cursor < old.len() && (old[cursor].particle as usize) < i {
            cursor += 1;
        }
        let o0 = cursor;
        while cursor < old.len() && old[cursor].particle as usize == i {
            cursor += 1;
        }
        let mine = &old[o0..cursor];
        // Planes, in wall order: the listed ones, or all.
        let listed = plane_list.map(|list| {
            let lo = pcur;
            while pcur < list.len() && list[pcur].0 as usize == i {
                pcur += 1;
            }
            &list[lo..pcur]
        });
        let cands = cand.of(i);
        if listed.is_some_and(<[_]>::is_empty) && cands.is_empty() {
            // Near no wall (most particles): nothing to evaluate, and its
            // old contacts, if any, are gone.
            continue;
        }
        let mut matched: u64 = 0;
        let x = pos[li];
        let r = s.radius[i];
        let mi = s.material[i];
        let mut contact = |w: usize,
                           key: u32,
                           n: Vec3,
                           delta: f64,
                           point: Vec3,
                           inherit: bool,
                           f: &mut [Vec3],
                           t: &mut [Vec3]| {
            let wn = &walls[w];
            let mut h = ContactHistory::default();
            let mut found = false;
            for (k, e) in mine.iter().enumerate() {
                if e.wall as usize == w && e.key == key {
                    h = e.hist;
                    matched |= 1u64 << k.min(63);
                    found = true;
                    break;
                }
            }
            if !found && inherit {
                for (k, e) in mine.iter().enumerate() {
                    if e.wall as usize == w && matched & (1u64 << k.min(63)) == 0 {
                        h = e.hist;
                        matched |= 1u64 << k.min(63);
                        break;
                    }
                }
            }
            let a = r - 0.5 * delta;
            let v_rel = vel[li] - (omega[li] * a).cross(&n) - wn.velocity;
            let g = ContactGeometry::new(delta, n, r, f64::INFINITY, s.mass[i], f64::INFINITY);
            let k = ContactKinematics { v_rel, omega_rel: omega[li] };
            let out = evaluate(law, s.matrix.get(mi, wn.wall.material), g, k, s.dt, &mut h);
            if !out.interacting {
                return;
            }
            let force = out.force(&n);
            let ti = out.torque_i - n.cross(&force) * a;
            f[li] += force;
            t[li] += ti;
            let load = &mut loads[w];
            load.force -= force;
            load.torque += (point - wn.reference).cross(&(-force)) + out.torque_j;
            new.push(WallEntry { particle: i as u32, wall: w as u16, key, hist: h });
        };
        for k in 0..listed.map_or(walls.len(), <[_]>::len) {
            let w = listed.map_or(k, |l| l[k].1 as usize);
            let wn = &walls[w];
            if !wn.active {
                continue;
            }
            if let WallShape::Plane(p) = &wn.wall.shape {
                let d = p.distance(&x, &wn.offset);
                let gap = s.matrix.gap(mi, wn.wall.material);
                if d > 0.0 && r - d > -gap {
                    contact(w, 0, p.normal, r - d, x - p.normal * d, false, f, t);
                }
            }
        }
        // Meshes, one wall at a time (candidates are sorted by wall).
        let mut c0 = 0;
        while c0 < cands.len() {
            let w = cands[c0].0 as usize;
            let mut c1 = c0;
            while c1 < cands.len() && cands[c1].0 as usize == w {
                c1 += 1;
            }
            let wn = &walls[w];
            if wn.active {
                if let WallShape::Mesh(mesh) = &wn.wall.shape {
                    let local = x - wn.offset;
                    let reach = r + s.matrix.gap(mi, wn.wall.material);
                    hits.clear();
                    for &(_, tri) in &cands[c0..c1] {
                        let [a, b, c] = mesh.corners(tri as usize);
                        let (p, feat) = closest_point_on_triangle(&local, &a, &b, &c);
                        let dist = (local - p).norm();
                        if dist < reach && dist > 0.0 {
                            let kind = match feat {
                                Feature::Face => 0,
                                Feature::Edge(_) => 1,
                                Feature::Vertex(_) => 2,
                            };
                            hits.push(MeshHit {
                                tri,
                                key: mesh.feature_key(tri as usize, feat),
                                kind,
                                point: p,
                                dist,
                            });
                        }
                    }
                    select_features(mesh, &mut hits, r);
                    for hh in &hits {
                        let n = (local - hh.point) / hh.dist;
                        contact(w, hh.key, n, r - hh.dist, hh.point + wn.offset, true, f, t);
                    }
                }
            }
            c0 = c1;
        }
    }
    new
}
