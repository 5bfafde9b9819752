//! [`MpiHalo`]: the core's [`Halo`] between MPI ranks (seed section 3.2.2).
//!
//! The box is split into a regular grid of sub-domains ([`split_domain`]). Every exchange runs axis
//! by axis: along axis d each rank sends to its lower and upper neighbour what lies within the
//! margin of that face, taking the ghosts received along earlier axes with it, so edge and corner
//! neighbours are reached in NDIM hops without ever being addressed. A face on the global box is
//! either periodic (the neighbour is across the box, with the periodic shift and DENS_DROP applied
//! on the way, or this rank itself when the axis is not split), a mirror wall (images made
//! locally), or closed. Sends are non-blocking, so no pairing order can deadlock; messages grow with
//! the halo (no fixed buffer, no abort on a busy face).

use crate::decomposition::split_domain;
use crate::wire;
use mpi::collective::SystemOperation;
use mpi::topology::SimpleCommunicator;
use mpi::traits::*;
use sphdem_core::error::SimError;
use sphdem_core::halo::{Boundaries, Halo, Transform};
use sphdem_core::particle::Particle;
use sphdem_core::vector::Vector;
use std::ops::Range;

/// MPI_COMM_WORLD. MPI is called only by the thread that owns the particle data (the rayon
/// workers never communicate), which MPI_THREAD_FUNNELED allows; hence Send and Sync.
struct World(SimpleCommunicator);
// SAFETY: see the type's comment: the handle is only used from the main thread.
unsafe impl Send for World {}
// SAFETY: as above.
unsafe impl Sync for World {}

/// What lies beyond one face of this rank's sub-domain.
#[derive(Copy, Clone, Debug)]
enum Face<V: Vector> {
    /// Another rank; particles crossing are mapped by the transform (a periodic shift across the
    /// global box, or the identity).
    Rank(i32, Transform<V>),
    /// This rank itself, across a periodic box that is not split along this axis.
    Wrap(Transform<V>),
    /// A mirror wall (GHOST 1 free-slip, 2 no-slip) at this position.
    Mirror { wall: f64, no_slip: bool },
    /// A closed face without ghosts.
    Closed,
}

impl<V: Vector> Face<V> {
    fn rank(&self) -> Option<i32> {
        match self {
            Face::Rank(r, _) => Some(*r),
            _ => None,
        }
    }
}

/// One transfer of ghosts: copies of `send` (owner index, map) go `to` a rank (or are appended
/// here when `local`), and the copies that `from` sends land in `recv`.
#[derive(Clone, Debug)]
struct Link<V: Vector> {
    send: Vec<(u32, Transform<V>)>,
    local: bool,
    to: Option<i32>,
    from: Option<i32>,
    tag: i32,
    recv: Range<usize>,
}

/// The halo of one MPI rank.
pub struct MpiHalo<V: Vector> {
    world: World,
    rank: usize,
    size: usize,
    lower: V,
    upper: V,
    global: Boundaries<V>,
    /// `faces[d][0]` below the lower face along axis d, `faces[d][1]` above the upper face.
    faces: Vec<[Face<V>; 2]>,
    links: Vec<Link<V>>,
    packed: Vec<Particle<V>>,
}

/// Message tags: ghosts along axis d towards side s use `2d + s`, migration `8 + 2d + s`.
const MIGRATION_TAG: i32 = 8;

impl<V: Vector> MpiHalo<V> {
    /// The halo of this rank of `world` in the split `split` (ranks numbered as in
    /// [`split_domain`]) of the global box `bounds`.
    pub fn new(world: SimpleCommunicator, bounds: Boundaries<V>, split: &[usize]) -> Self {
        let nd = V::NDIM;
        let rank = world.rank() as usize;
        let size = world.size() as usize;
        assert_eq!(
            split.iter().product::<usize>(),
            size,
            "split covers every rank"
        );
        let lo: Vec<f64> = (0..nd).map(|d| bounds.lower.get(d)).collect();
        let hi: Vec<f64> = (0..nd).map(|d| bounds.upper.get(d)).collect();
        let subs = split_domain(
            &lo,
            &hi,
            &bounds.periodic[..nd],
            &bounds.ghost[..2 * nd],
            split,
        );
        let me = &subs[rank];
        // the rank one step along axis d (numbering with axis 0 fastest)
        let mut coords = vec![0usize; nd];
        let mut rem = rank;
        for d in 0..nd {
            coords[d] = rem % split[d];
            rem /= split[d];
        }
        let rank_at = |c: &[usize]| c.iter().zip(split).rev().fold(0, |a, (&ci, &n)| a * n + ci);
        let faces = (0..nd)
            .map(|d| {
                let len = hi[d] - lo[d];
                let face = |side: usize| -> Face<V> {
                    let at_edge = if side == 0 {
                        coords[d] == 0
                    } else {
                        coords[d] + 1 == split[d]
                    };
                    if at_edge && !bounds.periodic[d] {
                        let g = bounds.ghost[2 * d + side];
                        return if g > 0 {
                            let wall = if side == 0 { lo[d] } else { hi[d] };
                            Face::Mirror {
                                wall,
                                no_slip: g == 2,
                            }
                        } else {
                            Face::Closed
                        };
                    }
                    // leaving through the lower face of the box arrives at the top: +L, −DENS_DROP
                    let t = match (at_edge, side) {
                        (false, _) => Transform::identity(),
                        (true, 0) => Transform::periodic(d, len, -bounds.dens_drop[d]),
                        (true, _) => Transform::periodic(d, -len, bounds.dens_drop[d]),
                    };
                    if split[d] == 1 {
                        return Face::Wrap(t);
                    }
                    let mut c = coords.clone();
                    c[d] = if side == 0 {
                        (c[d] + split[d] - 1) % split[d]
                    } else {
                        (c[d] + 1) % split[d]
                    };
                    Face::Rank(rank_at(&c) as i32, t)
                };
                [face(0), face(1)]
            })
            .collect();
        MpiHalo {
            world: World(world),
            rank,
            size,
            lower: V::from_slice(&me.lower),
            upper: V::from_slice(&me.upper),
            global: bounds,
            faces,
            links: Vec::new(),
            packed: Vec::new(),
        }
    }

    /// Send `send` to `to` and receive from `from` with `tag`, appending what arrives to `out`.
    fn swap(
        &self,
        to: Option<i32>,
        from: Option<i32>,
        tag: i32,
        send: &[Particle<V>],
        out: &mut Vec<Particle<V>>,
    ) {
        let world = &self.world.0;
        let bytes = wire::as_bytes(send);
        mpi::request::scope(|scope| {
            let request = to.map(|r| {
                world
                    .process_at_rank(r)
                    .immediate_send_with_tag(scope, bytes, tag)
            });
            if let Some(r) = from {
                let (got, _) = world.process_at_rank(r).receive_vec_with_tag::<u8>(tag);
                wire::extend_from_bytes(out, &got);
            }
            if let Some(request) = request {
                request.wait();
            }
        });
    }

    /// Carry out `link`: the images of its send list, made from `particles` as they are now,
    /// appended to `arrived`.
    fn transfer(
        &mut self,
        link: &Link<V>,
        particles: &[Particle<V>],
        arrived: &mut Vec<Particle<V>>,
    ) {
        let mut packed = std::mem::take(&mut self.packed);
        packed.clear();
        packed.extend(
            link.send
                .iter()
                .map(|(i, t)| t.apply(&particles[*i as usize])),
        );
        if link.local {
            arrived.extend_from_slice(&packed);
        } else {
            self.swap(link.to, link.from, link.tag, &packed, arrived);
        }
        self.packed = packed;
    }

    fn blow_up(step: u64, time: f64, p: &Particle<V>, what: String) -> SimError {
        SimError::BlowUp {
            step,
            time,
            tag: p.tag,
            what,
        }
    }
}

impl<V: Vector> Halo<V> for MpiHalo<V> {
    fn rank(&self) -> usize {
        self.rank
    }
    fn size(&self) -> usize {
        self.size
    }
    fn sub_domain(&self) -> (V, V) {
        (self.lower, self.upper)
    }

    fn migrate(
        &mut self,
        particles: &mut Vec<Particle<V>>,
        step: u64,
        time: f64,
    ) -> Result<(), SimError> {
        self.links.clear();
        let mut error = None;
        let mut leaving: [Vec<Particle<V>>; 2] = [Vec::new(), Vec::new()];
        for d in 0..V::NDIM {
            let (lo, hi) = (self.lower.get(d), self.upper.get(d));
            let (glo, ghi) = (self.global.lower.get(d), self.global.upper.get(d));
            let glen = ghi - glo;
            let mut i = 0;
            while i < particles.len() {
                let x = particles[i].r.get(d);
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
                        leaving[side].push(t.apply(&particles.swap_remove(i)));
                        continue;
                    }
                    Face::Wrap(t) => particles[i] = t.apply(&particles[i]),
                    // reflected in the wall (a particle exactly on it stays as it is)
                    Face::Mirror { wall, .. } if x != wall => {
                        particles[i] = Transform::mirror(d, wall, false).apply(&particles[i]);
                    }
                    Face::Mirror { .. } => {}
                    Face::Closed => {
                        if x < glo - 0.25 * glen || x > ghi + 0.25 * glen {
                            error.get_or_insert(Self::blow_up(
                                step,
                                time,
                                &particles[i],
                                format!("left the domain (r[{d}] = {x:.6e}, box [{glo}, {ghi}])"),
                            ));
                        }
                    }
                }
                let x = particles[i].r.get(d);
                if matches!(self.faces[d][side], Face::Wrap(_) | Face::Mirror { .. })
                    && !(lo..=hi).contains(&x)
                {
                    error.get_or_insert(Self::blow_up(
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
                let first = particles.len();
                let tag = MIGRATION_TAG + 2 * d as i32 + side as i32;
                self.swap(to, from, tag, out, particles);
                out.clear();
                if let Some(p) = particles[first..]
                    .iter()
                    .find(|p| !(lo..=hi).contains(&p.r.get(d)))
                {
                    error.get_or_insert(Self::blow_up(
                        step,
                        time,
                        p,
                        format!(
                            "moved more than one sub-domain in a step (r[{d}] = {:.6e}, sub-domain [{lo}, {hi}])",
                            p.r.get(d)
                        ),
                    ));
                }
            }
        }
        self.agree(error.map_or(Ok(()), Err))
    }

    fn make_ghosts(&mut self, particles: &mut Vec<Particle<V>>, margin: f64) {
        self.links.clear();
        let mut arrived = Vec::new();
        for d in 0..V::NDIM {
            let (lo, hi) = (self.lower.get(d), self.upper.get(d));
            // send lists from the locals and the ghosts of earlier axes only
            let count = particles.len();
            let mut axis_links = Vec::with_capacity(2);
            for side in 0..2 {
                let near = |x: f64| {
                    if side == 0 {
                        x < lo + margin
                    } else {
                        x > hi - margin
                    }
                };
                let face = self.faces[d][side];
                let list = |t: Transform<V>| -> Vec<(u32, Transform<V>)> {
                    (0..count)
                        .filter(|&i| near(particles[i].r.get(d)))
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
                // images made here: a periodic wrap onto this rank itself, or a mirror wall
                match face {
                    Face::Wrap(t) => axis_links.push(link(list(t), true, None, None)),
                    Face::Mirror { wall, no_slip } => axis_links.push(link(
                        list(Transform::mirror(d, wall, no_slip)),
                        true,
                        None,
                        None,
                    )),
                    Face::Rank(..) | Face::Closed => {}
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
    }

    fn sync_ghosts(&mut self, particles: &mut [Particle<V>]) {
        let links = std::mem::take(&mut self.links);
        let mut arrived = Vec::new();
        for link in &links {
            arrived.clear();
            self.transfer(link, particles, &mut arrived);
            assert_eq!(
                arrived.len(),
                link.recv.len(),
                "a neighbour's ghost list changed between rebuilds"
            );
            particles[link.recv.clone()].copy_from_slice(&arrived);
        }
        self.links = links;
    }

    fn reverse_sum(
        &mut self,
        particles: &mut [Particle<V>],
        add: &(dyn Fn(&mut Particle<V>, &Particle<V>) + Sync),
    ) {
        let links = std::mem::take(&mut self.links);
        let mut back = Vec::new();
        for link in links.iter().rev() {
            back.clear();
            if link.local {
                back.extend_from_slice(&particles[link.recv.clone()]);
            } else {
                // the ghosts go back the way they came
                let ghosts = particles[link.recv.clone()].to_vec();
                self.swap(link.from, link.to, link.tag, &ghosts, &mut back);
            }
            for ((owner, _), ghost) in link.send.iter().zip(&back) {
                add(&mut particles[*owner as usize], ghost);
            }
        }
        self.links = links;
    }

    fn min_all(&self, x: f64) -> f64 {
        let mut out = x;
        self.world
            .0
            .all_reduce_into(&x, &mut out, SystemOperation::min());
        out
    }

    fn sum_all(&self, xs: &mut [f64]) {
        let local = xs.to_vec();
        self.world
            .0
            .all_reduce_into(&local[..], xs, SystemOperation::sum());
    }
}
