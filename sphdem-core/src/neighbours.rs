//! Cell-grid neighbour search (original-behaviour.md section 3, "Cell grid"), generic over NDIM.
//!
//! Space is cut into cubic cells whose side is the list radius, anchored at the origin (so a
//! position is in the same cell on every rank). Every particle (local or ghost) gets an
//! [`Entry`] (position, h, index) in one array sorted by cell with a counting sort, so the
//! candidates of a particle are the 3^d surrounding cells and, because cells are numbered with x
//! fastest, the three cells of each x-row are one contiguous slice: 1 slice in 1D, 3 in 2D, 9 in 3D.
//! From the grid, [`VerletLists`] keep for each particle the others within the kernel support plus
//! a skin, so the lists stay valid while no particle has moved more than half the skin and the
//! pair loops visit only ~1.5× the true neighbours. A sweep over the Verlet lists can also write
//! near lists (the candidates within a much thinner skin, [`NEAR_SKIN`]), which a later sweep
//! runs through unfiltered while [`still_near`] holds. The grid knows nothing of SPH.

use crate::lanes::{F64x2, Lanes, PairVector, Real};
use crate::vector::Vector;
use std::marker::PhantomData;

/// What the grid stores for each particle: read sequentially in the pair loops.
#[derive(Copy, Clone, Debug, Default)]
pub struct Entry<V: Vector> {
    /// Position.
    pub r: V,
    /// Smoothing length.
    pub h: f64,
    /// Index of the particle in the particle array.
    pub index: u32,
}

/// A regular grid of cells over a box, with entries sorted by cell. Cells are anchored at the
/// origin (cell k of axis d spans [k·side, (k+1)·side)), so a position falls in the same global
/// cell whatever box the grid covers: the cell order is the same on every rank.
#[derive(Clone, Debug, Default)]
pub struct CellGrid<V: Vector> {
    inv_cell: f64,
    /// Global index of the first cell along each axis.
    offset: [i64; 3],
    dims: [usize; 3],
    cell_start: Vec<u32>,
    entries: Vec<Entry<V>>,
    cell_of: Vec<u32>,
}

impl<V: Vector> CellGrid<V> {
    /// Lay out the cells of side `cell_size` (anchored at the origin) that cover the box
    /// [lower, upper].
    pub fn reshape(&mut self, lower: V, upper: V, cell_size: f64) {
        self.inv_cell = 1.0 / cell_size;
        self.offset = [0; 3];
        self.dims = [1; 3];
        for d in 0..V::NDIM {
            let first = (lower.get(d) * self.inv_cell).floor() as i64;
            let last = (upper.get(d) * self.inv_cell).floor() as i64;
            self.offset[d] = first;
            self.dims[d] = (last - first + 1).max(1) as usize;
        }
    }

    /// Integer cell coordinates of a position, clamped into the grid.
    #[inline(always)]
    fn coords(&self, r: V) -> [usize; 3] {
        let mut c = [0usize; 3];
        for (d, cd) in c.iter_mut().enumerate().take(V::NDIM) {
            let k = (r.get(d) * self.inv_cell).floor() as i64 - self.offset[d];
            *cd = k.clamp(0, self.dims[d] as i64 - 1) as usize;
        }
        c
    }

    #[inline(always)]
    fn linear(&self, c: [usize; 3]) -> usize {
        c[0] + self.dims[0] * (c[1] + self.dims[1] * c[2])
    }

    /// The linear cell index of a position (used to sort particles by cell).
    #[inline(always)]
    pub fn cell_index(&self, r: V) -> usize {
        self.linear(self.coords(r))
    }

    /// Total number of cells.
    pub fn num_cells(&self) -> usize {
        self.dims[0] * self.dims[1] * self.dims[2]
    }

    /// Fill the grid with `n` points, `point(i) = (r, h)`, by counting sort on the cell index
    /// (stable: points in one cell keep their order). Allocates only when the number of points or
    /// cells grows.
    pub fn fill(&mut self, n: usize, point: impl Fn(usize) -> (V, f64)) {
        let ncell = self.num_cells();
        self.cell_start.clear();
        self.cell_start.resize(ncell + 1, 0);
        self.cell_of.clear();
        for i in 0..n {
            let c = self.cell_index(point(i).0);
            self.cell_of.push(c as u32);
            self.cell_start[c + 1] += 1;
        }
        for c in 0..ncell {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.entries.clear();
        self.entries.resize(self.cell_of.len(), Entry::default());
        // cell_start[c] is used as the write cursor of cell c, then restored.
        for i in 0..n {
            let (r, h) = point(i);
            let c = self.cell_of[i] as usize;
            let slot = self.cell_start[c] as usize;
            self.entries[slot] = Entry {
                r,
                h,
                index: i as u32,
            };
            self.cell_start[c] += 1;
        }
        for c in (1..=ncell).rev() {
            self.cell_start[c] = self.cell_start[c - 1];
        }
        self.cell_start[0] = 0;
    }

    /// The entries in cell order.
    pub fn entries(&self) -> &[Entry<V>] {
        &self.entries
    }

    /// Order the entries within each cell by `key(index)`, so the cell order no longer depends on
    /// the order the points were given in.
    pub fn sort_within_cells<K: Ord>(&mut self, key: impl Fn(u32) -> K) {
        for c in 0..self.num_cells() {
            let (a, b) = (self.cell_start[c] as usize, self.cell_start[c + 1] as usize);
            if b - a > 1 {
                self.entries[a..b].sort_unstable_by_key(|e| key(e.index));
            }
        }
    }

    /// The (at most 9) contiguous slices of `entries` covering the 3^d cells around `r`.
    #[inline(always)]
    pub fn rows(&self, r: V) -> RowRanges {
        let c = self.coords(r);
        let mut out = RowRanges {
            ranges: [(0, 0); 9],
            len: 0,
        };
        let span = |cd: usize, n: usize| (cd.saturating_sub(1), (cd + 1).min(n - 1));
        let (x0, x1) = span(c[0], self.dims[0]);
        let (y0, y1) = if V::NDIM >= 2 {
            span(c[1], self.dims[1])
        } else {
            (0, 0)
        };
        let (z0, z1) = if V::NDIM >= 3 {
            span(c[2], self.dims[2])
        } else {
            (0, 0)
        };
        for z in z0..=z1 {
            for y in y0..=y1 {
                let a = self.cell_start[self.linear([x0, y, z])];
                let b = self.cell_start[self.linear([x1, y, z]) + 1];
                out.ranges[out.len] = (a, b);
                out.len += 1;
            }
        }
        out
    }
}

/// Up to 9 half-open ranges [start, end) into the entry array.
#[derive(Copy, Clone, Debug)]
pub struct RowRanges {
    ranges: [(u32, u32); 9],
    len: usize,
}

/// One neighbour b of a particle a: the particle, r_ab = r_a − r_b and |r_ab|.
#[derive(Copy, Clone, Debug)]
pub struct Neighbour<'a, P, V: Vector> {
    /// The neighbouring particle.
    pub p: &'a P,
    /// Its index in the particle array.
    pub index: usize,
    /// r_ab = r_a − r_b.
    pub dr: V,
    /// |r_ab|.
    pub r: f64,
}

/// Something with a position and a smoothing length (what the neighbour test needs).
pub trait Located<V: Vector> {
    /// Position.
    fn position(&self) -> V;
    /// Smoothing length.
    fn smoothing_length(&self) -> f64;
}

/// Verlet lists: for each particle, the indices of its candidate neighbours (a superset of its
/// neighbours), all below `points`. They are kept in pieces of [`PIECE`] consecutive particles,
/// each built by one task: the list of particle i is `pieces[i / PIECE][s..ends[i]]`, s being the
/// end of the previous particle of the same piece (0 for the first), so a parallel build needs no
/// join.
#[derive(Clone, Debug, Default)]
pub struct VerletLists {
    ends: Vec<u32>,
    pieces: Vec<Vec<u32>>,
    /// The number of points the lists index: every index is below it.
    points: usize,
}

/// Call `f` with the items two at a time, for a test on two lanes: ([x, y], [true, true]), and
/// for an odd count a last ([z, z], [true, false]), whose second lane is to be ignored.
#[inline(always)]
fn in_pairs<T>(items: &[T], mut f: impl FnMut([&T; 2], [bool; 2])) {
    let mut pairs = items.chunks_exact(2);
    for two in pairs.by_ref() {
        f([&two[0], &two[1]], [true, true]);
    }
    if let [last] = pairs.remainder() {
        f([last, last], [true, false]);
    }
}

/// Append `items[k]` to `list` for each k where `keep(k)` holds, in order, without a branch:
/// `write(slots, kept)` is called with the next free slots (one more than the items, for the
/// ignored lane of [`in_pairs`]) and must store every item it sees at `slots[*kept]`, advancing
/// `kept` only for the kept ones.
#[inline(always)]
fn append_kept(list: &mut Vec<u32>, n: usize, write: impl FnOnce(&mut [u32], &mut usize)) {
    let base = list.len();
    list.resize(base + n + 1, 0);
    let mut kept = 0;
    write(&mut list[base..], &mut kept);
    list.truncate(base + kept);
}

/// Particles per parallel piece of [`VerletLists`].
pub const PIECE: usize = 512;

impl VerletLists {
    /// Fill the lists of `out.len()` particles in parallel, one piece of [`PIECE`] particles per
    /// task: `out[i] = f(i, piece)`, where `f` appends the list of particle i to `piece`.
    ///
    /// Every index `f` appends must be below `points`: the sweeps read the candidates without a
    /// bounds check on that promise, so only this crate fills lists.
    pub(crate) fn fill<T: Send>(
        &mut self,
        points: usize,
        out: &mut [T],
        f: impl Fn(usize, &mut Vec<u32>) -> T + Sync,
    ) {
        use rayon::prelude::*;
        let n = out.len();
        self.ends.clear();
        self.ends.resize(n, 0);
        self.pieces.resize_with(n.div_ceil(PIECE), Vec::new);
        out.par_chunks_mut(PIECE)
            .zip(self.ends.par_chunks_mut(PIECE))
            .zip(self.pieces.par_iter_mut())
            .enumerate()
            .for_each(|(c, ((out, ends), piece))| {
                piece.clear();
                for (k, (o, end)) in out.iter_mut().zip(ends).enumerate() {
                    *o = f(c * PIECE + k, piece);
                    *end = piece.len() as u32;
                }
            });
        self.points = points;
    }

    /// Build the lists of the first `n` points from the filled `grid`: all entries within
    /// `radius` of point i (itself excluded), in the grid's order (cells row by row, then the
    /// order within each cell).
    pub fn build<V: Vector>(
        &mut self,
        grid: &CellGrid<V>,
        n: usize,
        point: impl Fn(usize) -> V + Sync,
        radius: f64,
    ) {
        let r2max = F64x2::splat(radius * radius);
        self.fill(grid.entries.len(), &mut vec![(); n], |i, list| {
            let r = point(i);
            let rows = grid.rows(r);
            for &(a, b) in &rows.ranges[..rows.len] {
                let cells = &grid.entries[a as usize..b as usize];
                // entries are tested two at a time (two lanes)
                append_kept(list, cells.len(), |slots, kept| {
                    in_pairs(cells, |e, keep| {
                        let dr = Lanes::splat(r) - Lanes::new(e[0].r, e[1].r);
                        let near = dr.dot(dr).lanes_below(r2max);
                        for k in 0..2 {
                            slots[*kept] = e[k].index;
                            let other = e[k].index as usize != i;
                            *kept += usize::from(near[k] && other && keep[k]);
                        }
                    })
                });
            }
        });
    }

    /// The number of points the lists index.
    pub(crate) fn points(&self) -> usize {
        self.points
    }

    /// The candidates of particle i.
    #[inline(always)]
    pub fn of(&self, i: usize) -> &[u32] {
        let (piece, k) = (i / PIECE, i % PIECE);
        let start = if k == 0 { 0 } else { self.ends[i - 1] };
        &self.pieces[piece][start as usize..self.ends[i] as usize]
    }
}

/// Iterator over the neighbours of one particle: every candidate b with
/// |r_ab| < `support`·max(h_a, h_b) (the original's neighbour test, section 2.1).
pub struct Neighbours<'a, P, V: Vector> {
    candidates: std::slice::Iter<'a, u32>,
    particles: &'a [P],
    r: V,
    h: f64,
    support2: f64,
}

impl<'a, P: Located<V>, V: Vector> Neighbours<'a, P, V> {
    /// The neighbours of particle `i`, at `r` with smoothing length `h`, among its candidates in
    /// `lists`, which index into `particles`.
    ///
    /// Panics unless `particles` holds every point the lists were built from, which is what lets
    /// the sweeps read candidates without a bounds check.
    #[inline(always)]
    pub fn new(
        lists: &'a VerletLists,
        i: usize,
        particles: &'a [P],
        r: V,
        h: f64,
        support: f64,
    ) -> Self {
        assert!(
            particles.len() >= lists.points,
            "the neighbour lists index {} points, but only {} are given",
            lists.points,
            particles.len()
        );
        Neighbours {
            candidates: lists.of(i).iter(),
            particles,
            r,
            h,
            support2: support * support,
        }
    }
}

impl<'a, P: Located<V>, V: Vector> Iterator for Neighbours<'a, P, V> {
    type Item = Neighbour<'a, P, V>;
    #[inline(always)]
    fn next(&mut self) -> Option<Self::Item> {
        for &j in self.candidates.by_ref() {
            let index = j as usize;
            let p = &self.particles[index];
            let dr = self.r - p.position();
            let r2 = dr.norm2();
            let hb = p.smoothing_length();
            // max(h_a, h_b) without f64::max's NaN handling (h is finite and positive)
            let h = if hb > self.h { hb } else { self.h };
            if r2 < self.support2 * h * h {
                return Some(Neighbour {
                    p,
                    index,
                    dr,
                    r: r2.sqrt(),
                });
            }
        }
        None
    }
}

/// How many candidates [`Neighbours::blocks`] examines at a time.
pub const BLOCK: usize = 32;

/// The neighbours found among up to [`BLOCK`] consecutive candidates of one particle, packed at
/// the front in candidate order: the neighbour, r_ab (component by component, so that two
/// neighbours' components load as one pair of lanes) and |r_ab|². An odd number of neighbours is
/// followed by the pad that [`Neighbours::blocks`] was given, so they can be read in pairs.
#[derive(Copy, Clone, Debug)]
pub struct NeighbourBlock<'a, P, V: Vector> {
    p: [&'a P; BLOCK],
    dr: [[f64; BLOCK]; 3],
    r2: [f64; BLOCK],
    len: usize,
    _dim: PhantomData<V>,
}

impl<'a, P, V: Vector> NeighbourBlock<'a, P, V> {
    /// Slot `k` (< BLOCK) holds b with r_ab given by component (`dr`) and |r_ab|².
    #[inline(always)]
    fn set(&mut self, k: usize, b: &'a P, dr: [f64; 3], r2: f64) {
        let k = k % BLOCK;
        self.p[k] = b;
        for (d, x) in dr.iter().enumerate().take(V::NDIM) {
            self.dr[d][k] = *x;
        }
        self.r2[k] = r2;
    }

    /// The neighbours of the block: (b, r_ab, |r_ab|²).
    #[inline(always)]
    pub fn iter(&self) -> impl Iterator<Item = (&'a P, V, f64)> + '_ {
        (0..self.len).map(|k| {
            let dr = V::from_slice(&[0, 1, 2].map(|d| self.dr[d][k]));
            (self.p[k], dr, self.r2[k])
        })
    }

    /// The neighbours two at a time, side by side: ([b, b'], r_ab in lanes, |r_ab|² in lanes).
    /// With an odd number the last pair ends with the pad.
    #[inline(always)]
    pub fn pairs(&self) -> impl Iterator<Item = ([&'a P; 2], Lanes<V>, F64x2)> + '_ {
        (0..self.len.div_ceil(2)).map(|k| {
            // 2k + 1 ≤ len ≤ BLOCK, and len < BLOCK when odd: `% BLOCK` only drops bounds checks
            let (i, j) = ((2 * k) % BLOCK, (2 * k + 1) % BLOCK);
            let two = |x: &[f64; BLOCK]| F64x2::new(x[i], x[j]);
            (
                [self.p[i], self.p[j]],
                Lanes::from_components(self.dr.each_ref().map(two)),
                two(&self.r2),
            )
        })
    }
}

/// The near lists' skin, a fraction of the support radius: [`Neighbours::blocks_listing`] lists
/// the candidates within (1 + NEAR_SKIN)·support·max(h_a, h_b), which hold every neighbour as
/// long as no particle has moved more than NEAR_SKIN·support·h/2 (see [`still_near`]).
pub const NEAR_SKIN: f64 = 0.05;

impl<'a, P: Located<V>, V: Vector> Neighbours<'a, P, V> {
    /// Candidate `j` of the lists.
    #[inline(always)]
    fn candidate(&self, j: u32) -> &'a P {
        // SAFETY: the candidates come from `VerletLists`, whose indices are all below `points`,
        // and `new` checked that `particles` holds that many.
        unsafe { self.particles.get_unchecked(j as usize) }
    }

    /// Call `f` with the neighbours of each run of [`BLOCK`] candidates, in candidate order (the
    /// same neighbours, test and order as the iterator). Candidates are tested two at a time
    /// (two lanes); each is written to the block and the write position advances only for a
    /// neighbour, so the test is not a branch: the pair sums run over the block without the
    /// mispredictions of a filtered loop.
    ///
    /// With `EQUAL_H` the caller promises that every candidate that can pass the test has the
    /// smoothing length of this particle (see [`equal_smoothing_lengths`]), so the test is
    /// |r_ab|² < (support·h_a)², the same result without reading h_b.
    ///
    /// An odd number of neighbours in a block is followed by `pad` at r_ab = (h_a, 0, 0), for
    /// [`NeighbourBlock::pairs`]: a pad that adds nothing to the sums (a weightless copy of the
    /// particle, say) leaves them unchanged.
    #[inline(always)]
    pub fn blocks<'b, const EQUAL_H: bool>(
        self,
        pad: &'b P,
        f: impl FnMut(&NeighbourBlock<'b, P, V>),
    ) where
        'a: 'b,
    {
        self.sweep::<EQUAL_H, false>(pad, &mut Vec::new(), f);
    }

    /// [`Neighbours::blocks`], and on the way the near list of the particle appended to `near`:
    /// its candidates within (1 + [`NEAR_SKIN`])·support·max(h_a, h_b), in candidate order.
    #[inline(always)]
    pub fn blocks_listing<'b, const EQUAL_H: bool>(
        self,
        pad: &'b P,
        near: &mut Vec<u32>,
        f: impl FnMut(&NeighbourBlock<'b, P, V>),
    ) where
        'a: 'b,
    {
        self.sweep::<EQUAL_H, true>(pad, near, f);
    }

    /// The blocks, and with `LIST` the near list appended to `near`.
    #[inline(always)]
    fn sweep<'b, const EQUAL_H: bool, const LIST: bool>(
        self,
        pad: &'b P,
        near: &mut Vec<u32>,
        mut f: impl FnMut(&NeighbourBlock<'b, P, V>),
    ) where
        'a: 'b,
    {
        let mut block = NeighbourBlock {
            p: [pad; BLOCK],
            dr: [[0.0; BLOCK]; 3],
            r2: [0.0; BLOCK],
            len: 0,
            _dim: PhantomData,
        };
        let (ra, ha) = (Lanes::splat(self.r), F64x2::splat(self.h));
        let (support2, reach2_a) = (
            F64x2::splat(self.support2),
            F64x2::splat(self.support2 * self.h * self.h),
        );
        let near_factor = F64x2::splat((1.0 + NEAR_SKIN) * (1.0 + NEAR_SKIN));
        let pad_dr = [self.h, 0.0, 0.0];
        let candidates = self.candidates.as_slice();
        let mut runs = |slots: &mut [u32], listed: &mut usize| {
            for run in candidates.chunks(BLOCK) {
                // Candidates j[0], j[1] (lane k kept only where `keep[k]`) are written to the
                // next free slots, and a slot is kept only for a neighbour. `len` ≤ candidates
                // seen < BLOCK, so the `% BLOCK` of `set` changes nothing but lets the compiler
                // drop the bounds checks.
                let mut len = 0;
                in_pairs(run, |j, keep| {
                    let b = j.map(|j| self.candidate(*j));
                    let dr = ra - Lanes::new(b[0].position(), b[1].position());
                    let r2 = dr.dot(dr);
                    let reach2 = if EQUAL_H {
                        reach2_a
                    } else {
                        let hb = F64x2::new(b[0].smoothing_length(), b[1].smoothing_length());
                        let h = hb.larger(ha);
                        support2 * h * h
                    };
                    if LIST {
                        let close = r2.lanes_below(reach2 * near_factor);
                        for k in 0..2 {
                            slots[*listed] = *j[k];
                            *listed += usize::from(close[k] && keep[k]);
                        }
                    }
                    let neighbour = r2.lanes_below(reach2);
                    let (x, r2) = ([0, 1, 2].map(|d| dr.component(d).lanes()), r2.lanes());
                    for k in 0..2 {
                        block.set(len, b[k], x.map(|x| x[k]), r2[k]);
                        len += usize::from(neighbour[k] && keep[k]);
                    }
                });
                if len % 2 == 1 {
                    block.set(len, pad, pad_dr, self.h * self.h);
                }
                block.len = len;
                f(&block);
            }
        };
        if LIST {
            append_kept(near, candidates.len(), runs);
        } else {
            runs(&mut [], &mut 0);
        }
    }

    /// Call `f` with every candidate, unfiltered, two at a time side by side: ([b, b'], r_ab in
    /// lanes, |r_ab|² in lanes), in candidate order, an odd count completed by `pad` at
    /// r_ab = (h_a, 0, 0). For lists whose candidates beyond the support add exactly nothing
    /// (the near lists, in sums of terms proportional to ∇W).
    #[inline(always)]
    pub fn candidate_pairs<'b>(self, pad: &'b P, mut f: impl FnMut([&'b P; 2], Lanes<V>, F64x2))
    where
        'a: 'b,
    {
        let pad_dr = V::from_slice(&[self.h, 0.0, 0.0]);
        in_pairs(self.candidates.as_slice(), |j, keep| {
            let b0 = self.candidate(*j[0]);
            let (b1, dr1) = if keep[1] {
                let b1 = self.candidate(*j[1]);
                (b1, self.r - b1.position())
            } else {
                (pad, pad_dr)
            };
            let dr = Lanes::new(self.r - b0.position(), dr1);
            f([b0, b1], dr, dr.dot(dr));
        });
    }
}

/// Whether near lists built (by [`Neighbours::blocks_listing`]) over the points `then` still hold
/// every neighbour of the points `now`: the same number of points, each with the same h, and
/// none that moved further than NEAR_SKIN·`support`·h/2 (then no pair came closer by more than
/// the near skin, which is at least NEAR_SKIN·support·(h_a + h_b)/2). Points at infinity in both
/// (outside the sums) count as unmoved.
pub fn still_near<P, Q, V>(then: &[P], now: &[Q], support: f64) -> bool
where
    P: Located<V> + Sync,
    Q: Located<V> + Sync,
    V: Vector,
{
    use rayon::prelude::*;
    let half_skin = 0.5 * NEAR_SKIN * support;
    then.len() == now.len()
        && then.par_iter().zip(now).all(|(a, b)| {
            let (h, moved2) = (a.smoothing_length(), (a.position() - b.position()).norm2());
            let outside = !(a.position().is_finite() || b.position().is_finite());
            h == b.smoothing_length() && (moved2 < (half_skin * h).powi(2) || outside)
        })
}

/// Whether every point with a finite position has the same smoothing length, so that
/// [`Neighbours::blocks`] may skip reading h_b (`EQUAL_H`). Points at infinity (those packed out of
/// a sum) never pass the neighbour test, so their h does not count.
pub fn equal_smoothing_lengths<P: Located<V> + Sync, V: Vector>(points: &[P]) -> bool {
    use rayon::prelude::*;
    let finite_h = |p: &P| p.position().is_finite().then(|| p.smoothing_length());
    let Some(h0) = points.iter().find_map(finite_h) else {
        return true;
    };
    points
        .par_iter()
        .all(|p| finite_h(p).is_none_or(|h| h == h0))
}
