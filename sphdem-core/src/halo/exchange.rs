//! [`FaceHalo`]: the halo of one sub-domain of a regular grid, over any [`Transport`] (one
//! process, or MPI between ranks in `sphdem-mpi`).
//!
//! Every exchange runs axis by axis: along axis d the particles within the margin of each face go
//! across it (to the rank beyond, or as images made here for a periodic wrap onto this rank or a
//! mirror wall), taking the ghosts made along earlier axes with them, so edge and corner
//! neighbours are reached in NDIM hops without ever being addressed. Ghost updates replay the same
//! lists in the same order; reverse sums replay them backwards.

use super::{Boundaries, Carried, Face, Halo, Images, Transform};
use crate::error::SimError;
use crate::fields::Fields;
use crate::particle::Particle;
use crate::species::Species;
use crate::vector::Vector;
use rayon::prelude::*;
use std::ops::Range;
use std::sync::OnceLock;

/// How particles and reductions travel between ranks.
pub trait Transport: Send + Sync {
    /// This process's rank.
    fn rank(&self) -> usize;
    /// Number of ranks.
    fn size(&self) -> usize;
    /// Send `send` to rank `to` and append to `out` what rank `from` sends with the same `tag`
    /// (either may be absent). Must not deadlock whatever order the ranks call it in.
    fn swap<V: Vector, P: Fields<V>>(
        &self,
        to: Option<usize>,
        from: Option<usize>,
        tag: i32,
        send: &[P],
        out: &mut Vec<P>,
    );
    /// Global minimum over ranks.
    fn min_all(&self, x: f64) -> f64;
    /// Global sums over ranks, element by element, in place.
    fn sum_all(&self, xs: &mut [f64]);
}

/// One transfer of ghosts: copies of `send` (owner index, map) go `to` a rank (or are appended
/// here when `local`), and the copies that `from` sends land in `recv`.
#[derive(Clone, Debug)]
struct Link<V: Vector> {
    send: Vec<(u32, Transform<V>)>,
    local: bool,
    to: Option<usize>,
    from: Option<usize>,
    tag: i32,
    recv: Range<usize>,
}

/// Message tags: ghosts along axis d towards side s use `2d + s`, migration `8 + 2d + s`.
const MIGRATION_TAG: i32 = 8;

/// One step of a ghost refresh. The images a run of consecutive links within this rank makes
/// are refreshed in one parallel pass: each ghost from its root (an owned particle, or a ghost
/// refreshed by an earlier step) through the composed map, so a ghost of a ghost (an edge or
/// corner image) needs no pass of its own. Composing is exact: the maps of one run act on
/// different axes, each component of a position or vector is flipped (×±1) and shifted by at
/// most one of them, and the density jumps of DENS_DROP are composed only where at most one is
/// not zero (else the run ends there). An exchange with other ranks is a step of its own.
#[derive(Clone, Debug)]
enum Refresh<V: Vector> {
    /// Ghosts `start..start + from.len()`, from their roots (all before `start`): (root, k),
    /// the ghost being the root mapped through `maps[k]` (a few distinct maps, so that a refresh
    /// streams 8 bytes per ghost besides the states).
    Images {
        start: usize,
        from: Vec<(u32, u32)>,
        maps: Vec<Transform<V>>,
    },
    /// Link `links[k]`, to or from other ranks.
    Exchange(usize),
}

/// A run of consecutive local links being merged into one [`Refresh::Images`]: its first ghost,
/// and each of its ghosts' root and composed map.
struct Run<V: Vector> {
    start: usize,
    roots: Vec<(u32, Transform<V>)>,
}

impl<V: Vector> Run<V> {
    /// The root and composed map of a ghost copying source `i` through `t` (a source within
    /// the run stands for its own root), or `None` if the two maps cannot be composed exactly
    /// (both jump the density).
    fn root(&self, i: u32, t: Transform<V>) -> Option<(u32, Transform<V>)> {
        match (i as usize).checked_sub(self.start) {
            Some(g) => {
                let (r, first) = self.roots[g];
                (first.dens_add == 0.0 || t.dens_add == 0.0).then(|| (r, first.then(t)))
            }
            None => Some((i, t)),
        }
    }

    /// The refresh step of the run: its maps listed once each.
    fn images(self) -> Refresh<V> {
        let mut maps: Vec<Transform<V>> = Vec::new();
        let from = self
            .roots
            .into_iter()
            .map(|(i, t)| {
                let k = maps.iter().position(|m| *m == t).unwrap_or_else(|| {
                    maps.push(t);
                    maps.len() - 1
                });
                (i, k as u32)
            })
            .collect();
        Refresh::Images {
            start: self.start,
            from,
            maps,
        }
    }
}

/// The refresh steps of `links` (in order, as `make_ghosts` made them).
fn refresh_plan<V: Vector>(links: &[Link<V>]) -> Vec<Refresh<V>> {
    let mut plan = Vec::new();
    let mut run: Option<Run<V>> = None;
    for (k, link) in links.iter().enumerate() {
        if !link.local {
            plan.extend(run.take().map(Run::images));
            plan.push(Refresh::Exchange(k));
            continue;
        }
        let merged = run.as_ref().and_then(|r| {
            link.send
                .iter()
                .map(|&(i, t)| r.root(i, t))
                .collect::<Option<Vec<_>>>()
        });
        match (merged, run.as_mut()) {
            (Some(roots), Some(r)) => r.roots.extend(roots),
            _ => {
                plan.extend(run.take().map(Run::images));
                run = Some(Run {
                    start: link.recv.start,
                    roots: link.send.clone(),
                });
            }
        }
    }
    plan.extend(run.take().map(Run::images));
    plan
}

/// The ghosts of the refresh `plan` as [`Images`] of the first `owners` particles (the owned
/// ones), if its only step is a pass of images made here whose first ghost follows the owners
/// (then every root is an owner), or there are no ghosts.
fn local_images<V: Vector>(plan: &[Refresh<V>], owners: usize) -> Option<Images<V>> {
    match plan {
        [] => Some(Images::by_owner(owners, &[], Vec::new())),
        [Refresh::Images { start, from, maps }] if *start == owners => {
            Some(Images::by_owner(owners, from, maps.clone()))
        }
        _ => None,
    }
}

/// The halo of the sub-domain [lower, upper] of the global box, with the given faces, for the
/// particles of species `P`.
pub struct FaceHalo<V: Vector, T: Transport, P: Species<V> = Particle<V>> {
    transport: T,
    lower: V,
    upper: V,
    global: Boundaries<V>,
    /// `faces[d][0]` beyond the lower face along axis d, `faces[d][1]` beyond the upper face.
    faces: Vec<[Face<V>; 2]>,
    links: Vec<Link<V>>,
    /// The ghost refresh of the last `make_ghosts`, in the order it runs.
    refresh: Vec<Refresh<V>>,
    /// The number of owned particles at the last `make_ghosts`.
    owners: usize,
    /// Its ghosts by owner, when all are images made here ([`Halo::images`]), listed at the
    /// first call (a species whose stage never asks pays nothing).
    images: OnceLock<Option<Images<V>>>,
    packed: Vec<P>,
    ghost_send: Vec<P::Ghost>,
    ghost_recv: Vec<P::Ghost>,
    carried_send: Vec<Carried<V>>,
    carried_recv: Vec<Carried<V>>,
}

impl<V: Vector, T: Transport, P: Species<V>> FaceHalo<V, T, P> {
    /// The halo of sub-domain [`lower`, `upper`] of `global`, whose faces are `faces` (NDIM pairs).
    pub fn with_faces(
        transport: T,
        global: Boundaries<V>,
        lower: V,
        upper: V,
        faces: Vec<[Face<V>; 2]>,
    ) -> Self {
        assert_eq!(faces.len(), V::NDIM, "one pair of faces per axis");
        FaceHalo {
            transport,
            lower,
            upper,
            global,
            faces,
            links: Vec::new(),
            refresh: Vec::new(),
            owners: 0,
            images: OnceLock::new(),
            packed: Vec::new(),
            ghost_send: Vec::new(),
            ghost_recv: Vec::new(),
            carried_send: Vec::new(),
            carried_recv: Vec::new(),
        }
    }

    /// Number of ghosts currently held.
    pub fn num_ghosts(&self) -> usize {
        self.links.iter().map(|l| l.recv.len()).sum()
    }

    /// The number of steps of a ghost refresh (each a pass, or an exchange with other ranks).
    #[cfg(test)]
    pub(crate) fn refresh_steps(&self) -> usize {
        self.refresh.len()
    }

    /// Carry out `link`: the images of its send list, made from `particles` as they are now,
    /// appended to `arrived`.
    fn transfer(&mut self, link: &Link<V>, particles: &[P], arrived: &mut Vec<P>) {
        let mut packed = std::mem::take(&mut self.packed);
        packed.clear();
        packed.par_extend(
            link.send
                .par_iter()
                .map(|(i, t)| particles[*i as usize].transformed(t)),
        );
        if link.local {
            arrived.extend_from_slice(&packed);
        } else {
            self.transport
                .swap(link.to, link.from, link.tag, &packed, arrived);
        }
        self.packed = packed;
    }
}

/// Where a ghost refresh reads each owner's ghost state and writes each ghost's: an array of
/// slots in the particles' order, each holding a ghost state `G` (a particle, or the state
/// alone).
trait GhostSlots<G: Send + Sync>: Sync {
    type Slot: Send + Sync;
    fn slots(&self) -> &[Self::Slot];
    fn slots_mut(&mut self) -> &mut [Self::Slot];
    /// The ghost state a slot holds.
    fn get(slot: &Self::Slot) -> G;
    /// Set the ghost state of a slot.
    fn set(slot: &mut Self::Slot, g: &G);

    #[inline(always)]
    fn state(&self, i: usize) -> G {
        Self::get(&self.slots()[i])
    }
    /// Set the ghost states of `range` to `states`, in parallel.
    fn set_states(&mut self, range: Range<usize>, states: &[G]) {
        self.slots_mut()[range]
            .par_iter_mut()
            .zip(states.par_iter())
            .for_each(|(p, g)| Self::set(p, g));
    }
    /// Set the ghost states of `range` to those of their roots `from` (each before `range`:
    /// owned, or a ghost of an earlier step) mapped through their `maps`, in parallel: images
    /// made within this rank, in one pass and without a buffer.
    fn map_states<V: Vector>(
        &mut self,
        from: &[(u32, u32)],
        maps: &[Transform<V>],
        range: Range<usize>,
    ) where
        G: Fields<V>,
    {
        let (owners, ghosts) = self.slots_mut().split_at_mut(range.start);
        ghosts[..range.len()]
            .par_iter_mut()
            .zip(from.par_iter())
            .for_each(|(g, &(i, k))| {
                Self::set(
                    g,
                    &Self::get(&owners[i as usize]).transformed(&maps[k as usize]),
                )
            });
    }
}

/// The particles themselves.
struct Whole<'a, V, P>(&'a mut [P], std::marker::PhantomData<V>);

impl<V: Vector, P: Species<V>> GhostSlots<P::Ghost> for Whole<'_, V, P> {
    type Slot = P;
    fn slots(&self) -> &[P] {
        self.0
    }
    fn slots_mut(&mut self) -> &mut [P] {
        self.0
    }
    #[inline(always)]
    fn get(p: &P) -> P::Ghost {
        p.ghost()
    }
    #[inline(always)]
    fn set(p: &mut P, g: &P::Ghost) {
        p.set_ghost(g)
    }
}

/// An array of ghost states in the particles' order.
struct States<'a, G>(&'a mut [G]);

impl<G: Copy + Send + Sync> GhostSlots<G> for States<'_, G> {
    type Slot = G;
    fn slots(&self) -> &[G] {
        self.0
    }
    fn slots_mut(&mut self) -> &mut [G] {
        self.0
    }
    #[inline(always)]
    fn get(g: &G) -> G {
        *g
    }
    #[inline(always)]
    fn set(slot: &mut G, g: &G) {
        *slot = *g
    }
}

/// Replay the ghost refresh `plan` of the last `make_ghosts` of `links`, step by step in order:
/// each ghost slot takes its owner's state mapped through the face (ghosts of ghosts after the
/// ghosts they copy, or from their roots in one pass, see [`Refresh`]), with `send` and
/// `arrived` as the buffers of the links to other ranks.
fn replay<V: Vector, T: Transport, G: Fields<V>>(
    transport: &T,
    links: &[Link<V>],
    plan: &[Refresh<V>],
    slots: &mut impl GhostSlots<G>,
    send: &mut Vec<G>,
    arrived: &mut Vec<G>,
) {
    for step in plan {
        let link = match step {
            Refresh::Images { start, from, maps } => {
                slots.map_states(from, maps, *start..*start + from.len());
                continue;
            }
            Refresh::Exchange(k) => &links[*k],
        };
        send.clear();
        let owners = &*slots;
        send.par_extend(
            link.send
                .par_iter()
                .map(|(i, t)| owners.state(*i as usize).transformed(t)),
        );
        arrived.clear();
        transport.swap(link.to, link.from, link.tag, send, arrived);
        let states = &*arrived;
        assert_eq!(
            states.len(),
            link.recv.len(),
            "a neighbour's ghost list changed between rebuilds"
        );
        slots.set_states(link.recv.clone(), states);
    }
}

fn blow_up<V: Vector, P: Species<V>>(step: u64, time: f64, p: &P, what: String) -> SimError {
    SimError::BlowUp {
        step,
        time,
        tag: p.tag(),
        what,
    }
}

impl<V: Vector, T: Transport, P: Species<V>> Halo<V, P> for FaceHalo<V, T, P> {
    fn rank(&self) -> usize {
        self.transport.rank()
    }
    fn size(&self) -> usize {
        self.transport.size()
    }
    fn sub_domain(&self) -> (V, V) {
        (self.lower, self.upper)
    }

    fn migrate(
        &mut self,
        particles: &mut Vec<P>,
        step: u64,
        time: f64,
    ) -> Result<Vec<u64>, SimError> {
        self.links.clear();
        self.refresh.clear();
        (self.owners, self.images) = (0, OnceLock::new());
        let mut error = None;
        let mut removed = Vec::new();
        let mut leaving: [Vec<P>; 2] = [Vec::new(), Vec::new()];
        for d in 0..V::NDIM {
            let (lo, hi) = (self.lower.get(d), self.upper.get(d));
            let (glo, ghi) = (self.global.lower.get(d), self.global.upper.get(d));
            let glen = ghi - glo;
            let mut i = 0;
            while i < particles.len() {
                let x = particles[i].position().get(d);
                let side = if x < lo {
                    0
                } else if x >= hi {
                    1
                } else {
                    i += 1;
                    continue;
                };
                match self.faces[d][side] {
                    Face::Rank(_, t) => {
                        leaving[side].push(particles.swap_remove(i).transformed(&t));
                        continue;
                    }
                    Face::Wrap(t) => particles[i] = particles[i].transformed(&t),
                    // reflected in the wall (a particle exactly on it stays as it is)
                    Face::Mirror { wall, .. } if x != wall => {
                        particles[i] = particles[i].transformed(&Transform::mirror(d, wall, false));
                    }
                    Face::Mirror { .. } => {}
                    Face::Open => {
                        removed.push(particles.swap_remove(i).tag());
                        continue;
                    }
                    Face::Closed => {
                        if x < glo - 0.25 * glen || x > ghi + 0.25 * glen {
                            error.get_or_insert(blow_up(
                                step,
                                time,
                                &particles[i],
                                format!("left the domain (r[{d}] = {x:.6e}, box [{glo}, {ghi}])"),
                            ));
                        }
                    }
                }
                let x = particles[i].position().get(d);
                if matches!(self.faces[d][side], Face::Wrap(_) | Face::Mirror { .. })
                    && !(lo..=hi).contains(&x)
                {
                    error.get_or_insert(blow_up(
                        step,
                        time,
                        &particles[i],
                        format!("moved more than one box length in a step (r[{d}] = {x:.6e})"),
                    ));
                }
                i += 1;
            }
            for (side, out) in leaving.iter_mut().enumerate() {
                let to = self.faces[d][side].rank();
                let from = self.faces[d][1 - side].rank();
                if to.is_none() && from.is_none() {
                    continue;
                }
                let first = particles.len();
                let tag = MIGRATION_TAG + 2 * d as i32 + side as i32;
                self.transport.swap(to, from, tag, out, particles);
                out.clear();
                if let Some(p) = particles[first..]
                    .iter()
                    .find(|p| !(lo..=hi).contains(&p.position().get(d)))
                {
                    error.get_or_insert(blow_up(
                        step,
                        time,
                        p,
                        format!(
                            "moved more than one sub-domain in a step (r[{d}] = {:.6e}, \
                             sub-domain [{lo}, {hi}])",
                            p.position().get(d)
                        ),
                    ));
                }
            }
        }
        self.agree(error.map_or(Ok(()), Err)).map(|()| removed)
    }

    fn make_ghosts(&mut self, particles: &mut Vec<P>, margin: f64) {
        self.links.clear();
        let owners = particles.len();
        let mut arrived = Vec::new();
        for d in 0..V::NDIM {
            let (lo, hi) = (self.lower.get(d), self.upper.get(d));
            // send lists from the locals and the ghosts of earlier axes only
            let count = particles.len();
            let mut axis_links = Vec::with_capacity(4);
            for side in 0..2 {
                let near = |x: f64| {
                    if side == 0 {
                        x < lo + margin
                    } else {
                        x > hi - margin
                    }
                };
                let list = |t: Transform<V>| -> Vec<(u32, Transform<V>)> {
                    (0..count)
                        .into_par_iter()
                        .filter(|&i| near(particles[i].position().get(d)))
                        .map(|i| (i as u32, t))
                        .collect()
                };
                let link = |send, local, to, from| Link {
                    send,
                    local,
                    to,
                    from,
                    tag: 2 * d as i32 + side as i32,
                    recv: 0..0,
                };
                let face = self.faces[d][side];
                // images made here: a periodic wrap onto this rank itself, or a mirror wall
                match face {
                    Face::Wrap(t) => axis_links.push(link(list(t), true, None, None)),
                    Face::Mirror { wall, no_slip } => {
                        let t = Transform::mirror(d, wall, no_slip);
                        axis_links.push(link(list(t), true, None, None));
                    }
                    Face::Rank(..) | Face::Closed | Face::Open => {}
                }
                // the exchange with the ranks: send across this face, receive what the rank
                // across the opposite face sends this way (either may be absent)
                let to = face.rank();
                let from = self.faces[d][1 - side].rank();
                if to.is_some() || from.is_some() {
                    let send = match face {
                        Face::Rank(_, t) => list(t),
                        _ => Vec::new(),
                    };
                    axis_links.push(link(send, false, to, from));
                }
            }
            for mut link in axis_links {
                arrived.clear();
                self.transfer(&link, &particles[..count], &mut arrived);
                link.recv = particles.len()..particles.len() + arrived.len();
                particles.extend_from_slice(&arrived);
                self.links.push(link);
            }
        }
        self.refresh = refresh_plan(&self.links);
        (self.owners, self.images) = (owners, OnceLock::new());
    }

    fn sync_ghosts(&mut self, particles: &mut [P]) {
        let slots = &mut Whole(particles, std::marker::PhantomData);
        let (send, recv) = (&mut self.ghost_send, &mut self.ghost_recv);
        replay(
            &self.transport,
            &self.links,
            &self.refresh,
            slots,
            send,
            recv,
        );
    }

    fn sync_states(&mut self, states: &mut [P::Ghost]) {
        let (send, recv) = (&mut self.ghost_send, &mut self.ghost_recv);
        replay(
            &self.transport,
            &self.links,
            &self.refresh,
            &mut States(states),
            send,
            recv,
        );
    }

    fn images(&self) -> Option<&Images<V>> {
        self.images
            .get_or_init(|| local_images(&self.refresh, self.owners))
            .as_ref()
    }

    fn sync_carried(&mut self, values: &mut [Carried<V>]) {
        let (send, recv) = (&mut self.carried_send, &mut self.carried_recv);
        replay(
            &self.transport,
            &self.links,
            &self.refresh,
            &mut States(values),
            send,
            recv,
        );
    }

    fn reverse_sum(&mut self, particles: &mut [P], add: &(dyn Fn(&mut P, &P) + Sync)) {
        let links = std::mem::take(&mut self.links);
        let mut back = Vec::new();
        for link in links.iter().rev() {
            back.clear();
            if link.local {
                back.extend_from_slice(&particles[link.recv.clone()]);
            } else {
                // the ghosts go back the way they came
                let ghosts = particles[link.recv.clone()].to_vec();
                self.transport
                    .swap(link.from, link.to, link.tag, &ghosts, &mut back);
            }
            for ((owner, _), ghost) in link.send.iter().zip(&back) {
                add(&mut particles[*owner as usize], ghost);
            }
        }
        self.links = links;
    }

    fn min_all(&self, x: f64) -> f64 {
        self.transport.min_all(x)
    }

    fn sum_all(&self, xs: &mut [f64]) {
        self.transport.sum_all(xs)
    }
}
