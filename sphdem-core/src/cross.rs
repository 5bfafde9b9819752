//! Cross-species pair sums (DESIGN.md, "Species and stages"): each particle of species A sums
//! over the particles of species B (owned and ghosts) within a radius of its own, through the
//! same machinery as the sums within a species: a cell grid anchored at the origin, candidates in
//! the canonical order (by tag, then position) within each cell, lists built in parallel pieces,
//! and a gather that writes only to A's own output, so the result is bit-identical on any number
//! of threads and ranks. B's ghosts must reach as deep as the radius
//! ([`ParticleData::set_ghost_margin`]). The porosity of the fluid from the DEM grains, the fluid
//! velocity at the grains and the drag reaction gathered back to the fluid are sums of this kind.

use crate::data::{canonical, ParticleData};
use crate::neighbours::{CellGrid, Neighbour, VerletLists};
use crate::species::Species;
use crate::vector::Vector;
use rayon::prelude::*;

/// The lists of A's local particles into B's particles (owned and ghosts) within one radius.
#[derive(Clone, Debug, Default)]
pub struct CrossLists<V: Vector> {
    grid: CellGrid<V>,
    lists: VerletLists,
    radius: f64,
}

impl<V: Vector> CrossLists<V> {
    /// Build the lists of every local particle of `a` into the particles of `b` within
    /// `radius`, in the canonical order of b's particles within each cell.
    pub fn build<P: Species<V>, Q: Species<V>>(
        &mut self,
        a: &ParticleData<V, P>,
        b: &ParticleData<V, Q>,
        radius: f64,
    ) {
        let (lower, upper) = a.halo().sub_domain();
        let pad = V::from_slice(&[radius; 3]);
        self.grid.reshape(lower - pad, upper + pad, radius);
        let bs = b.all();
        self.grid
            .fill(bs.len(), |i| (bs[i].position(), bs[i].smoothing_length()));
        self.grid.sort_within_cells(|i| canonical(&bs[i as usize]));
        let locals = a.locals();
        self.lists
            .build_cross(&self.grid, locals.len(), |i| locals[i].position(), radius);
        self.radius = radius;
    }

    /// The particles of `b` within the radius of A's local particle at `r` (candidate list
    /// `i`), in the canonical order, with r_ab = r − r_b.
    #[inline(always)]
    pub fn neighbours<'a, Q: Species<V>>(
        &'a self,
        i: usize,
        r: V,
        b: &'a [Q],
    ) -> impl Iterator<Item = Neighbour<'a, Q, V>> + 'a {
        let r2 = self.radius * self.radius;
        self.lists.of(i).iter().filter_map(move |&k| {
            let p = &b[k as usize];
            let dr = r - p.position();
            let d2 = dr.norm2();
            (d2 < r2).then(|| Neighbour {
                p,
                index: k as usize,
                dr,
                r: d2.sqrt(),
            })
        })
    }
}

impl<V: Vector, P: Species<V>> ParticleData<V, P> {
    /// `out[i] = f(i, a, the particles of b within the radius of `lists`)` for every local
    /// particle a of this species, in parallel, over lists built by [`CrossLists::build`] for
    /// these particles and `b` as they are now. Reads everything, writes only `out`.
    pub fn gather_cross<'b, Q, T, F>(
        &self,
        b: &'b ParticleData<V, Q>,
        lists: &'b CrossLists<V>,
        out: &mut Vec<T>,
        f: F,
    ) where
        Q: Species<V>,
        T: Send,
        F: Fn(usize, &P, &mut dyn Iterator<Item = Neighbour<'b, Q, V>>) -> T + Sync,
    {
        let bs = b.all();
        out.clear();
        out.par_extend(self.locals().par_iter().enumerate().map(|(i, a)| {
            let mut near = lists.neighbours(i, a.position(), bs);
            f(i, a, &mut near)
        }));
    }
}
