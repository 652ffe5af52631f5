//! The particle-wall contacts of a step (chunk-parallel: each chunk of
//! particles owns its rows), fused with the velocity Verlet's second half
//! kick and the next step's first pass on each chunk once its forces are
//! complete ([`crate::integrate`]).

use dem_contact::{evaluate, ContactGeometry, ContactHistory, ContactKinematics, ContactLaw, Vec3};
use rayon::prelude::*;

use super::contacts::{MeshCandidates, PlaneCandidates, WallContacts, WallEntry, WALL_CHUNK};
use super::mesh::{select_features, MeshHit};
use super::{closest_point_on_triangle, Feature, Wall, WallLoad, WallShape};
use crate::contact::kernel::Shared;
use crate::integrate::{finite, half_kick, start_chunk, ChunkState, PassSummary, StartStep};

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
