//! Cross-species pair sums (DESIGN.md, "Species and stages"): each particle of species A sums
//! over the particles of species B (owned and ghosts) within a radius of its own, through the
//! same machinery as the sums within a species: a cell grid anchored at the origin, candidates in
//! the canonical order (by tag, then position) within each cell, lists built in parallel pieces,
//! and a gather that writes only to A's own output, so the result is bit-identical on any number
//! of threads and ranks. B's ghosts must reach as deep as the radius plus the lists' skin
//! ([`ParticleData::set_ghost_margin`]). Like the Verlet lists within a species, the lists keep
//! the candidates within the radius plus a skin ([`CROSS_SKIN`]) and are kept while neither
//! species has been rebuilt and the particles have moved less than the skin between them
//! ([`CrossLists::refresh`], decided on all ranks together). The porosity of the fluid from the DEM grains, the fluid
//! velocity at the grains and the drag reaction gathered back to the fluid are sums of this kind.

use crate::data::{canonical, ParticleData};
use crate::lanes::{F64x4, Lanes, PairVector};
use crate::neighbours::{in_quads, CellGrid, Located, VerletLists, BALANCE};
use crate::species::Species;
use crate::vector::Vector;
use glam::DVec3;
use rayon::prelude::*;

/// The largest distance between `then[i]` and `now(i)` over i (infinite if one is not finite).
fn moved_by<V: Vector>(then: &[V], now: impl Fn(usize) -> V + Sync) -> f64 {
    then.par_iter()
        .enumerate()
        .map(|(i, r0)| {
            let d2 = (now(i) - *r0).norm2();
            if d2.is_nan() {
                f64::INFINITY
            } else {
                d2
            }
        })
        .reduce(|| 0.0, f64::max)
        .sqrt()
}

/// A packed entry of a cross sum, in rows of four f64 whose first, [x, y, z, w], holds its
/// centre and one weight of the sum: four entries side by side are then one load and a
/// transpose per row ([`F64x4::columns`]).
pub trait Centred: Located<DVec3> {
    /// [x, y, z, w]: the centre and the sum's first weight.
    fn at(&self) -> &[f64; 4];
}

/// `Located` and [`Centred`] for a packed entry of a cross sum whose first row is `at` and that
/// has no reach of its own (the lists' radius is the sum's).
#[macro_export]
macro_rules! located_at_centre {
    ($($t:ty),*) => {$(
        impl $crate::neighbours::Located<glam::DVec3> for $t {
            #[inline(always)]
            fn position(&self) -> glam::DVec3 {
                glam::DVec3::new(self.at[0], self.at[1], self.at[2])
            }
            #[inline(always)]
            fn smoothing_length(&self) -> f64 {
                0.0
            }
        }
        impl $crate::cross::Centred for $t {
            #[inline(always)]
            fn at(&self) -> &[f64; 4] {
                &self.at
            }
        }
    )*};
}

/// The skin of the cross lists, as a fraction of their radius. The sums run through every
/// candidate, so the skin's shell is work: 1 − 1/(1 + s)³ of the candidates, 13.6 % at 5 %,
/// 3.0 % at 1 %. Grains and fluid move slowly against a coupling radius (a settling grain crosses 1 % of
/// it in some 70 fluid steps), so the more frequent rebuilds of 1 % cost less than they save:
/// the porous block ran 7 % faster, the Rayleigh–Taylor layer with every grain moving 4 %.
pub const CROSS_SKIN: f64 = 0.01;

/// The lists of A's local particles into B's particles (owned and ghosts) within one radius.
#[derive(Clone, Debug, Default)]
pub struct CrossLists<V: Vector> {
    grid: CellGrid<V>,
    lists: VerletLists,
    radius: f64,
    /// The positions of a's locals and b's particles, and the rebuild counts of both, when the
    /// lists were built.
    built_a: Vec<V>,
    built_b: Vec<V>,
    rebuilds: (u64, u64),
}

impl<V: Vector> CrossLists<V> {
    /// Build the lists of every local particle of `a` into the particles of `b` within
    /// `radius` and the skin, in the canonical order of b's particles within each cell.
    pub fn build<P: Species<V>, Q: Species<V>>(
        &mut self,
        a: &ParticleData<V, P>,
        b: &ParticleData<V, Q>,
        radius: f64,
    ) {
        let reach = radius * (1.0 + CROSS_SKIN);
        // the grid holds every local's reach, and a's locals may have drifted out of the
        // sub-domain since their species' last rebuild: a candidate clamped into an edge cell
        // would take another place in the list than on a rank where its own cell is inside
        let locals = a.locals();
        let (mut lower, mut upper) = a.halo().sub_domain();
        for p in locals {
            let r = p.position();
            for d in 0..V::NDIM {
                lower.set(d, lower.get(d).min(r.get(d)));
                upper.set(d, upper.get(d).max(r.get(d)));
            }
        }
        let pad = V::from_slice(&[reach; 3]);
        self.grid.reshape(lower - pad, upper + pad, reach);
        let bs = b.all();
        self.grid
            .fill(bs.len(), |i| (bs[i].position(), bs[i].smoothing_length()));
        self.grid.sort_within_cells(|i| canonical(&bs[i as usize]));
        self.lists
            .build_cross(&self.grid, locals.len(), |i| locals[i].position(), reach);
        self.radius = radius;
        self.built_a.clear();
        self.built_a.extend(locals.iter().map(|p| p.position()));
        self.built_b.clear();
        self.built_b.extend(bs.iter().map(|p| p.position()));
        self.rebuilds = (a.rebuilds(), b.rebuilds());
    }

    /// Keep the lists if they still hold every pair within `radius` (neither species rebuilt
    /// since, the same radius, and the largest displacements of an a and a b since add up to
    /// less than the skin; agreed over the ranks), else rebuild them. Returns true if rebuilt.
    pub fn refresh<P: Species<V>, Q: Species<V>>(
        &mut self,
        a: &ParticleData<V, P>,
        b: &ParticleData<V, Q>,
        radius: f64,
    ) -> bool {
        self.keep_or_build(a, b, radius, true)
    }

    /// Keep the lists unless either species has been rebuilt since they were built or the
    /// radius differs (agreed over the ranks), else rebuild them: [`CrossLists::refresh`] for
    /// a caller whose particles have not moved since the lists last held, which need not
    /// measure the displacements again. Returns true if rebuilt.
    pub fn follow_rebuilds<P: Species<V>, Q: Species<V>>(
        &mut self,
        a: &ParticleData<V, P>,
        b: &ParticleData<V, Q>,
        radius: f64,
    ) -> bool {
        self.keep_or_build(a, b, radius, false)
    }

    /// [`CrossLists::refresh`], measuring the displacements if `moved`, else taking them as
    /// zero ([`CrossLists::follow_rebuilds`]).
    fn keep_or_build<P: Species<V>, Q: Species<V>>(
        &mut self,
        a: &ParticleData<V, P>,
        b: &ParticleData<V, Q>,
        radius: f64,
        moved: bool,
    ) -> bool {
        let (locals, bs) = (a.locals(), b.all());
        let same = self.radius == radius
            && self.rebuilds == (a.rebuilds(), b.rebuilds())
            && self.built_a.len() == locals.len()
            && self.built_b.len() == bs.len();
        let holds = same
            && (!moved || {
                let da = moved_by(&self.built_a, |i| locals[i].position());
                let db = moved_by(&self.built_b, |i| bs[i].position());
                da + db < CROSS_SKIN * radius
            });
        if a.halo().min_all(if holds { 1.0 } else { 0.0 }) == 1.0 {
            return false;
        }
        self.build(a, b, radius);
        true
    }

    /// The candidates of A's local particle `i`: indices of B's particles ([`ParticleData::all`]),
    /// in the order the sums take them.
    pub fn of(&self, i: usize) -> &[u32] {
        self.lists.of(i)
    }

    /// The lists' radius (the sum's; the candidates reach the skin beyond it).
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// The candidates of A's local particle `i` at `r` among the entries `b`.
    #[inline(always)]
    pub fn candidates<'a, Q: Located<V>>(
        &'a self,
        i: usize,
        r: V,
        b: &'a [Q],
    ) -> CrossPairs<'a, Q, V> {
        CrossPairs {
            r,
            list: self.lists.of(i),
            b,
        }
    }
}

/// The candidates of one particle of A among the entries of B: every entry within the lists'
/// radius, and some within its skin beyond. A sum over them must be one whose terms vanish
/// beyond the radius (a kernel of that support), as every coupling sum is: it then runs
/// through them unfiltered, four at a time, without a branch.
pub struct CrossPairs<'a, Q, V: Vector> {
    r: V,
    list: &'a [u32],
    b: &'a [Q],
}

impl<'a, Q: Centred> CrossPairs<'a, Q, DVec3> {
    /// `f([b₀, b₁, b₂, b₃], w, r_ab, r²)` for the candidates four at a time (four lanes), in list
    /// order, with w the weights of their first rows ([`Centred::at`]); a last group of one to
    /// three is completed by `pad`, which must add nothing wherever it lies (a weightless
    /// entry). Sums kept on two lanes (`F64x2 += F64x4`) are then those of the candidates two
    /// at a time, an odd count completed by `pad`, bit for bit (as
    /// [`crate::neighbours::Neighbours::candidate_quads`]).
    #[inline(always)]
    pub fn for_quads(
        self,
        pad: &'a Q,
        mut f: impl FnMut([&'a Q; 4], F64x4, Lanes<DVec3, F64x4>, F64x4),
    ) {
        let centre = Lanes::<DVec3, F64x4>::splat(self.r);
        in_quads(self.list, |j, count| {
            let b = [0, 1, 2, 3].map(|k| {
                if k < count {
                    &self.b[*j[k] as usize]
                } else {
                    pad
                }
            });
            let [x, y, z, w] = F64x4::columns(b.map(|b| b.at()));
            let dr = centre - Lanes::from_components([x, y, z]);
            f(b, w, dr, dr.dot(dr));
        });
    }
}

impl<V: Vector, P: Species<V>> ParticleData<V, P> {
    /// `out[i] = f(i, a, the candidates of a among `b`)` for every local particle a of this
    /// species, in parallel, over lists built by [`CrossLists::build`] for these particles and
    /// a species B as they are now; `b` holds one entry per particle of B (a packed copy of what
    /// the sum reads, in the order of B's [`ParticleData::all`]). Reads everything, writes only
    /// `out`.
    pub fn gather_cross<'b, Q, T, F>(
        &self,
        b: &'b [Q],
        lists: &'b CrossLists<V>,
        out: &mut Vec<T>,
        f: F,
    ) where
        Q: Located<V> + Sync,
        T: Send,
        F: Fn(usize, &P, CrossPairs<'b, Q, V>) -> T + Sync,
    {
        assert_eq!(b.len(), lists.built_b.len(), "one entry per particle of B");
        out.clear();
        out.par_extend(
            self.locals()
                .par_iter()
                .enumerate()
                .with_max_len(BALANCE)
                .map(|(i, a)| f(i, a, lists.candidates(i, a.position(), b))),
        );
    }
}
