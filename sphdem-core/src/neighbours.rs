//! Cell-grid neighbour search (original-behaviour.md section 3, "Cell grid"), generic over NDIM.
//!
//! Space is cut into cubic cells whose side is the list radius, anchored at the origin (so a
//! position is in the same cell on every rank). Every particle (local or ghost) gets an
//! [`Entry`] (position, h, index, cell) in one array sorted by cell with a counting sort, so the
//! candidates of a particle are the 3^d surrounding cells and, because cells are numbered with x
//! fastest, the three cells of each x-row are one contiguous slice: 1 slice in 1D, 3 in 2D, 9 in 3D.
//! From the grid, [`VerletLists`] keep for each particle the others within the kernel support plus
//! a skin, so the lists stay valid while no particle has moved more than half the skin and the
//! pair loops visit only ~1.5× the true neighbours. From the Verlet lists, [`NearLists`] keep
//! the candidates within a much thinner skin ([`NEAR_SKIN`] for the SPH sums), which the sums
//! run through while [`still_near`] says they hold. The grid knows nothing of SPH.

use crate::halo::Images;
use crate::lanes::{F64x4, Group, Lanes, PairVector, Real, Wide, GROUP};
use crate::vector::Vector;
use rayon::prelude::*;

/// What the grid stores for each particle: read sequentially in the pair loops.
#[derive(Copy, Clone, Debug, Default)]
pub struct Entry<V: Vector> {
    /// Position.
    pub r: V,
    /// Smoothing length.
    pub h: f64,
    /// Index of the particle in the particle array.
    pub index: u32,
    /// The linear index of its cell (in the padding after `index`).
    pub cell: u32,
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
    /// The entries in the order of the points, before the counting sort.
    unsorted: Vec<Entry<V>>,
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
    /// (stable: points in one cell keep their order): the points and their cells in parallel,
    /// then the count and the placement in one pass each. Allocates only when the number of
    /// points or cells grows.
    pub fn fill(&mut self, n: usize, point: impl Fn(usize) -> (V, f64) + Sync) {
        let ncell = self.num_cells();
        let mut unsorted = std::mem::take(&mut self.unsorted);
        unsorted.clear();
        unsorted.par_extend((0..n).into_par_iter().map(|i| {
            let (r, h) = point(i);
            let cell = self.cell_index(r) as u32;
            Entry {
                r,
                h,
                index: i as u32,
                cell,
            }
        }));
        self.cell_start.clear();
        self.cell_start.resize(ncell + 1, 0);
        for e in &unsorted {
            self.cell_start[e.cell as usize + 1] += 1;
        }
        for c in 0..ncell {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.entries.clear();
        self.entries.resize(n, Entry::default());
        // cell_start[c] is used as the write cursor of cell c, then restored.
        for e in &unsorted {
            let slot = &mut self.cell_start[e.cell as usize];
            self.entries[*slot as usize] = *e;
            *slot += 1;
        }
        for c in (1..=ncell).rev() {
            self.cell_start[c] = self.cell_start[c - 1];
        }
        self.cell_start[0] = 0;
        self.unsorted = unsorted;
    }

    /// The entries in cell order.
    pub fn entries(&self) -> &[Entry<V>] {
        &self.entries
    }

    /// Order the entries within each cell by `key(index)`, so the cell order no longer depends on
    /// the order the points were given in (the cells in parallel).
    pub fn sort_within_cells<K: Ord>(&mut self, key: impl Fn(u32) -> K + Sync) {
        self.entries
            .par_chunk_by_mut(|a, b| a.cell == b.cell)
            .filter(|cell| cell.len() > 1)
            .for_each(|cell| cell.sort_unstable_by_key(|e| key(e.index)));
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

impl RowRanges {
    /// The ranges [start, end) into [`CellGrid::entries`], in cell order.
    #[inline(always)]
    pub fn ranges(&self) -> &[(u32, u32)] {
        &self.ranges[..self.len]
    }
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
    /// The positions of `group` side by side, one per lane: [`Lanes::gather`] of each
    /// position, unless a type reads them faster (the packed pair states, from a transpose).
    #[inline(always)]
    fn positions<R: Wide, const N: usize>(group: [&Self; N]) -> Lanes<V, R>
    where
        Self: Sized,
    {
        Lanes::gather(group.map(|b| b.position()))
    }
}

/// Verlet lists: for each particle, the indices of its candidate neighbours (a superset of its
/// neighbours), all below `points`. They are kept in pieces of [`PIECE`] consecutive particles,
/// each built by one task: the list of particle i is `pieces[i / PIECE][s..e]` with
/// `[s, e] = spans[i]`, so a parallel build needs no join, and a lookup reads one span.
#[derive(Clone, Debug, Default)]
pub struct VerletLists {
    spans: Vec<[u32; 2]>,
    pieces: Vec<Vec<u32>>,
    /// The number of points the lists index: every index is below it.
    points: usize,
    /// How many times the lists have been built.
    builds: u64,
}

/// Call `f` with the items `N` at a time and how many of the `N` are items: ([w, x, …], N),
/// and for a count that is not a multiple of `N` a last group ([x, …], n), 0 < n < N, whose
/// lanes from n on repeat its last item and are to be replaced by the caller's pads.
#[inline(always)]
pub(crate) fn in_groups<T, const N: usize>(items: &[T], mut f: impl FnMut([&T; N], usize)) {
    let mut groups = items.chunks_exact(N);
    for g in groups.by_ref() {
        f(std::array::from_fn(|k| &g[k]), N);
    }
    let rest = groups.remainder();
    if let Some(last) = rest.last() {
        f(
            std::array::from_fn(|k| rest.get(k).unwrap_or(last)),
            rest.len(),
        );
    }
}

/// [`in_groups`] of four (for the four-lane tests and sums).
#[inline(always)]
pub(crate) fn in_quads<T>(items: &[T], f: impl FnMut([&T; 4], usize)) {
    in_groups::<T, 4>(items, f)
}

/// Append the kept ones of `n` items to `list`, in order, without a branch: `write(slots, kept)`
/// is called with n + 3 free slots (three more, for the ignored lanes of [`in_quads`]) and must
/// store every item it sees at `slots[*kept]`, advancing `kept` only for the kept ones.
#[inline(always)]
fn append_kept(list: &mut Vec<u32>, n: usize, write: impl FnOnce(&mut [u32], &mut usize)) {
    let base = list.len();
    list.resize(base + n + 3, 0);
    let mut kept = 0;
    write(&mut list[base..], &mut kept);
    list.truncate(base + kept);
}

/// Particles per parallel piece of [`VerletLists`].
pub const PIECE: usize = 512;

/// The most particles of one task of a sweep (`with_max_len`), whose cost per particle can vary
/// by orders of magnitude along the particles' order: grains in a bed under free-falling ones,
/// fluid inside a porous block beside clear fluid. Rayon's adaptive split leaves each thread a
/// few large pieces, and one thread then sums the dense part alone while the others wait;
/// pieces this small are stolen instead. (The result does not depend on the split.)
pub const BALANCE: usize = 256;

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
        let n = out.len();
        self.spans.clear();
        self.spans.resize(n, [0, 0]);
        self.pieces.resize_with(n.div_ceil(PIECE), Vec::new);
        out.par_chunks_mut(PIECE)
            .zip(self.spans.par_chunks_mut(PIECE))
            .zip(self.pieces.par_iter_mut())
            .enumerate()
            .for_each(|(c, ((out, spans), piece))| {
                piece.clear();
                for (k, (o, span)) in out.iter_mut().zip(spans.iter_mut()).enumerate() {
                    let start = piece.len() as u32;
                    *o = f(c * PIECE + k, piece);
                    *span = [start, piece.len() as u32];
                }
                // what `of` reads without a check: every span a range within its piece
                assert!(
                    spans
                        .iter()
                        .all(|&[s, e]| s <= e && e as usize <= piece.len()),
                    "a list builder removed entries of earlier lists"
                );
            });
        self.points = points;
        self.builds += 1;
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
        self.build_from::<V, true>(grid, n, point, radius);
    }

    /// Build the lists of `n` points of another set (another species) from the filled `grid`:
    /// all entries within `radius` of point i, in the grid's order.
    pub fn build_cross<V: Vector>(
        &mut self,
        grid: &CellGrid<V>,
        n: usize,
        point: impl Fn(usize) -> V + Sync,
        radius: f64,
    ) {
        self.build_from::<V, false>(grid, n, point, radius);
    }

    /// The lists of `n` points within `radius` among the entries of `grid`; with `SAME` the
    /// points are the grid's own, and entry i is not a candidate of point i.
    fn build_from<V: Vector, const SAME: bool>(
        &mut self,
        grid: &CellGrid<V>,
        n: usize,
        point: impl Fn(usize) -> V + Sync,
        radius: f64,
    ) {
        let r2max = F64x4::splat(radius * radius);
        self.fill(grid.entries.len(), &mut vec![(); n], |i, list| {
            let r = point(i);
            let rows = grid.rows(r);
            for &(a, b) in &rows.ranges[..rows.len] {
                let cells = &grid.entries[a as usize..b as usize];
                // entries are tested four at a time (four lanes)
                append_kept(list, cells.len(), |slots, kept| {
                    in_quads(cells, |e, count| {
                        let dr = Lanes::<V, F64x4>::splat(r) - Lanes::gather(e.map(|e| e.r));
                        let near = dr.dot(dr).lanes_below(r2max);
                        for k in 0..4 {
                            slots[*kept] = e[k].index;
                            let other = !SAME || e[k].index as usize != i;
                            *kept += usize::from(near[k] && other && k < count);
                        }
                    })
                });
            }
        });
    }

    /// The candidates of particle i.
    #[inline(always)]
    pub fn of(&self, i: usize) -> &[u32] {
        let [start, end] = self.spans[i];
        // SAFETY: `fill` made a piece for every PIECE spans and checked that each span is a
        // range within its piece; i is a span's index (checked above)
        unsafe {
            self.pieces
                .get_unchecked(i / PIECE)
                .get_unchecked(start as usize..end as usize)
        }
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
    /// `lists`, which index into `particles` (one particle's [`Sweep::neighbours`]).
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
        Sweep::new(lists, particles, support).neighbours(i, r, h)
    }
}

/// The neighbour lookup of one sweep: `lists` over `particles`, checked once for the sweep
/// (the particles hold every point the lists index), so that each particle's lookup reads its
/// candidates without a check of its own.
#[derive(Copy, Clone)]
pub struct Sweep<'a, P> {
    lists: &'a VerletLists,
    particles: &'a [P],
    support2: f64,
}

impl<'a, P> Sweep<'a, P> {
    /// The lookup of `lists` over `particles` with the support radius `support` (in units of
    /// the reach length h). Panics unless `particles` holds every point the lists were built
    /// from.
    pub fn new(lists: &'a VerletLists, particles: &'a [P], support: f64) -> Self {
        assert!(
            particles.len() >= lists.points,
            "the neighbour lists index {} points, but only {} are given",
            lists.points,
            particles.len()
        );
        Sweep {
            lists,
            particles,
            support2: support * support,
        }
    }

    /// Whether particle `i` has any candidate (without reading the particle).
    #[inline(always)]
    pub fn has_candidates(&self, i: usize) -> bool {
        !self.lists.of(i).is_empty()
    }

    /// The neighbours of particle `i`, at `r` with smoothing length `h`, among its candidates:
    /// every candidate b with |r_ab| < support·max(h, h_b).
    #[inline(always)]
    pub fn neighbours<V: Vector>(&self, i: usize, r: V, h: f64) -> Neighbours<'a, P, V>
    where
        P: Located<V>,
    {
        Neighbours {
            candidates: self.lists.of(i).iter(),
            particles: self.particles,
            r,
            h,
            support2: self.support2,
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

/// The SPH sums' near skin, a fraction of the support radius: their [`NearLists`] hold the
/// candidates within (1 + NEAR_SKIN)·support·max(h_a, h_b), hence every neighbour as long as no
/// particle has moved more than NEAR_SKIN·support·h/2 (see [`still_near`]).
pub const NEAR_SKIN: f64 = 0.05;

impl<'a, P: Located<V>, V: Vector> Neighbours<'a, P, V> {
    /// Candidate `j` of the lists.
    #[inline(always)]
    fn candidate(&self, j: u32) -> &'a P {
        // SAFETY: the candidates come from `VerletLists`, whose indices are all below `points`,
        // and `new` checked that `particles` holds that many.
        unsafe { self.particles.get_unchecked(j as usize) }
    }

    /// Append to `list` the candidates within (1 + `skin`)·support·max(h_a, h_b), in candidate
    /// order, testing four at a time (four lanes), without a branch. With `EQUAL_H` every
    /// candidate that can pass has h_b = h_a (see [`equal_smoothing_lengths`]), so h_b is not
    /// read. Returns, with `GAPS`, min (|r_ab|/max(h_a, h_b))² over the candidates left out
    /// (infinite if none is; [`NearLists::widened`]), else infinity.
    #[inline(always)]
    fn list_near<const EQUAL_H: bool, const GAPS: bool>(
        self,
        skin: f64,
        list: &mut Vec<u32>,
    ) -> f64 {
        let (ra, ha) = (Lanes::<V, F64x4>::splat(self.r), F64x4::splat(self.h));
        let near2 = F64x4::splat(self.support2 * (1.0 + skin) * (1.0 + skin));
        let candidates = self.candidates.as_slice();
        let far = F64x4::splat(f64::INFINITY);
        let mut nearest_out = far;
        append_kept(list, candidates.len(), |slots, kept| {
            in_quads(candidates, |j, count| {
                let b = j.map(|j| self.candidate(*j));
                let dr = ra - Lanes::gather(b.map(|b| b.position()));
                let h = if EQUAL_H {
                    ha
                } else {
                    F64x4::from_fn(|k| b[k].smoothing_length()).larger(ha)
                };
                let (r2, limit) = (dr.dot(dr), near2 * h * h);
                let close = r2.lanes_below(limit);
                for k in 0..4 {
                    slots[*kept] = *j[k];
                    *kept += usize::from(close[k] && k < count);
                }
                if GAPS {
                    // (lanes beyond `count` repeat the last candidate, which is one of them)
                    // (a point at infinity, never a neighbour, has r² infinite or NaN: far)
                    let q2 = if EQUAL_H { r2 } else { r2 / (h * h) };
                    let out = r2.select_below(limit, far, q2);
                    nearest_out = nearest_out.smaller(out.select_below(far, out, far));
                }
            })
        });
        let nearest = nearest_out.smallest();
        if EQUAL_H {
            nearest / (self.h * self.h)
        } else {
            nearest
        }
    }

    /// Call `f` with every candidate, unfiltered, [`GROUP`] (four, or eight with AVX-512) at a
    /// time side by side: ([b₀, b₁, …], r_ab in lanes, |r_ab|² in lanes), in candidate order.
    /// For lists whose candidates beyond the support add exactly nothing: the [`NearLists`], in
    /// sums of terms proportional to ∇W, which vanishes there. No test, so no branch and no
    /// misprediction in the pair loops.
    ///
    /// The sums are kept on the group's lanes, lane k summing candidates k, k + [`GROUP`], …
    /// in list order, and the lanes are added at the end ([`Wide::sum`]): an order that depends
    /// on the lists only, so the sums are the same on any number of threads and ranks. A last
    /// group of n < [`GROUP`] candidates is completed by `pad` (a weightless copy of the
    /// particle say) beyond the support, at r_ab = (2·support·h_a, 0, 0): its terms are exact
    /// zeros (added to a sum that starts at +0, they change no bit), and no test over the
    /// neighbours (|r_ab| < support·h) accepts it.
    #[inline(always)]
    pub fn candidate_groups<'b>(
        self,
        pad: &'b P,
        mut f: impl FnMut([&'b P; GROUP], Lanes<V, Group>, Group),
    ) where
        'a: 'b,
    {
        let beyond = V::from_slice(&[2.0 * self.support2.sqrt() * self.h, 0.0, 0.0]);
        // (inlined: an outlined group would keep the caller's sums in memory)
        in_groups(
            self.candidates.as_slice(),
            #[inline(always)]
            |j: [&u32; GROUP], count| {
                let b: [&P; GROUP] = std::array::from_fn(|k| {
                    if k < count {
                        self.candidate(*j[k])
                    } else {
                        pad
                    }
                });
                let dr = if count == GROUP {
                    Lanes::splat(self.r) - P::positions(b)
                } else {
                    Lanes::gather::<GROUP>(std::array::from_fn(|k| {
                        if k < count {
                            self.r - b[k].position()
                        } else {
                            beyond
                        }
                    }))
                };
                f(b, dr, dr.dot(dr));
            },
        );
    }
}

/// A point the near lists were built from: its position, smoothing length and budget, the
/// distance it may move before they may miss a neighbour.
#[derive(Copy, Clone, Debug, Default)]
struct Point<V> {
    r: V,
    h: f64,
    budget: f64,
}

impl<V: Vector> Located<V> for Point<V> {
    #[inline(always)]
    fn position(&self) -> V {
        self.r
    }
    #[inline(always)]
    fn smoothing_length(&self) -> f64 {
        self.h
    }
}

/// Near lists, a second, thin level of Verlet lists: for each particle, its candidates in the
/// [`VerletLists`] within (1 + skin)·support·max(h_a, h_b), in candidate order, and the points
/// they were built from. With the SPH sums' skin [`NEAR_SKIN`] (the default), about 1.1
/// candidates per neighbour instead of the Verlet lists' 1.5, so the pair sums run through them
/// unfiltered ([`Neighbours::candidate_groups`]) while they [`hold`](NearLists::hold), and they
/// are rebuilt, from the Verlet lists, when they do not.
///
/// Each point has a budget, the distance it may move while the lists hold: half the skin,
/// skin·support·h/2 ([`still_near`]), or with [`NearLists::widened`] half its gap to the
/// nearest candidate the lists leave out.
#[derive(Clone, Debug)]
pub struct NearLists<V: Vector> {
    lists: VerletLists,
    built_from: Vec<Point<V>>,
    /// The build of the Verlet lists they come from.
    verlet_build: u64,
    /// The skin, a fraction of the support radius.
    skin: f64,
    /// Whether each point's budget is its own gap ([`NearLists::widened`]).
    widened: bool,
    /// The listed points' budgets of the last build, kept so that a build allocates nothing.
    budgets: Vec<f64>,
}

impl<V: Vector> Default for NearLists<V> {
    /// Near lists with the SPH sums' skin, [`NEAR_SKIN`].
    fn default() -> Self {
        Self::with_skin(NEAR_SKIN)
    }
}

impl<V: Vector> NearLists<V> {
    /// Empty near lists whose skin is the fraction `skin` of the support radius: a thinner skin
    /// keeps fewer candidates and is rebuilt more often.
    pub fn with_skin(skin: f64) -> Self {
        NearLists {
            lists: VerletLists::default(),
            built_from: Vec::new(),
            verlet_build: 0,
            skin,
            widened: false,
            budgets: Vec::new(),
        }
    }

    /// These lists, with each listed point's budget widened to half its gap to the nearest
    /// candidate they leave out: g_a/2 with g_a = h_a·(min_b |r_ab|/max(h_a, h_b) − support)
    /// over the candidates b left out (infinite if none is), which is at least the skin's
    /// budget (to rounding), every left-out b being beyond (1 + skin)·support·max(h_a, h_b).
    /// The lists still hold every neighbour: a pair left out came closer by at most
    /// δ_a + δ_b < g_a/2 + g_b/2 ≤ |r_ab| − support·max(h_a, h_b) (b's gap counts a among its
    /// own candidates, the Verlet lists being symmetric). Points without lists of their own
    /// (ghosts) keep the skin's budget, unless [`NearLists::share_budgets`] gives them their
    /// owners'. For points that stay at about the same distance from their neighbours while
    /// they move (grains falling together, a lattice), which then keep their lists for longer.
    /// The lists are the same; only the test of whether they hold changes.
    pub fn widened(self) -> Self {
        NearLists {
            widened: true,
            ..self
        }
    }

    /// Build the near lists of the first `n` of `points` from `verlet`, lists over `points`
    /// that hold every neighbour within `support`·max(h_a, h_b) plus the near skin.
    pub fn build<P: Located<V> + Sync>(
        &mut self,
        verlet: &VerletLists,
        points: &[P],
        n: usize,
        support: f64,
    ) {
        let equal_h = equal_smoothing_lengths(points);
        let mut budgets = std::mem::take(&mut self.budgets);
        budgets.clear();
        budgets.resize(n, f64::INFINITY);
        self.lists.fill(verlet.points, &mut budgets, |i, list| {
            let a = &points[i];
            let (r, h) = (a.position(), a.smoothing_length());
            let neighbours = Neighbours::new(verlet, i, points, r, h, support);
            match (equal_h, self.widened) {
                (true, false) => neighbours.list_near::<true, false>(self.skin, list),
                (false, false) => neighbours.list_near::<false, false>(self.skin, list),
                (true, true) => neighbours.list_near::<true, true>(self.skin, list),
                (false, true) => neighbours.list_near::<false, true>(self.skin, list),
            }
        });
        self.verlet_build = verlet.builds;
        let half_skin = 0.5 * self.skin * support;
        self.built_from.clear();
        self.built_from
            .extend(points.iter().enumerate().map(|(i, p)| {
                let h = p.smoothing_length();
                let budget = match budgets.get(i) {
                    Some(&q2) if self.widened => 0.5 * h * (q2.sqrt() - support),
                    _ => half_skin * h,
                };
                Point {
                    r: p.position(),
                    h,
                    budget,
                }
            }));
        self.budgets = budgets;
    }

    /// Give each ghost that is an image of an owned point (`images`, made on this rank) its
    /// owner's budget ([`NearLists::widened`]): the owner's gap counts the owned points' images
    /// about it, at the distances the ghost has from them.
    pub fn share_budgets(&mut self, images: &Images<V>) {
        let owners = images.owners();
        if self.widened && self.built_from.len() == owners + images.len() {
            for (ghost, owner) in images.pairs() {
                self.built_from[owners + ghost].budget = self.built_from[owner].budget;
            }
        }
    }

    /// Whether the lists still hold every neighbour of `points` (no point moved beyond its
    /// budget, [`still_near`]) and come from this build of `verlet`. Lists built before a
    /// rebuild of the Verlet lists are not reused even where they would hold, so that the
    /// lists, and every sum over them, depend only on the positions at the last rebuild and
    /// since: a run restarted from a file continues bit for bit.
    pub fn hold<P: Located<V> + Sync>(
        &self,
        verlet: &VerletLists,
        points: &[P],
        support: f64,
    ) -> bool {
        self.hold_from(verlet, points, 0, support)
    }

    /// [`NearLists::hold`] testing only the points from index `from` on: for a caller that has
    /// tested the ones before with [`NearLists::holds_point`] (in a pass over them it makes
    /// anyway).
    pub fn hold_from<P: Located<V> + Sync>(
        &self,
        verlet: &VerletLists,
        points: &[P],
        from: usize,
        support: f64,
    ) -> bool {
        let held = |(then, now): (&Point<V>, &P)| point_still_near(then, then.budget, now, support);
        self.verlet_build == verlet.builds
            && self.built_from.len() == points.len()
            && all_in_pieces(&self.built_from[from..], &points[from..], held)
    }

    /// Prefetch what [`NearLists::holds_point`] reads of point `i` ([`crate::prefetch`]).
    #[inline(always)]
    pub fn prefetch_point(&self, i: usize) {
        crate::prefetch::prefetch(&self.built_from, i);
    }

    /// Whether point `i`, now at `now`, keeps the lists holding (it has not moved beyond its
    /// budget; false for a point they were not built over).
    #[inline(always)]
    pub fn holds_point<P: Located<V>>(&self, i: usize, now: &P, support: f64) -> bool {
        self.built_from
            .get(i)
            .is_some_and(|then| point_still_near(then, then.budget, now, support))
    }

    /// The lists.
    pub fn lists(&self) -> &VerletLists {
        &self.lists
    }
}

/// Whether near lists of skin `skin` built over the points `then` still hold every neighbour of
/// the points `now`: the same number of points, none of which moved by δ with
/// δ + `support`·max(0, h_now − h_then) ≥ skin·`support`·h_then/2 (then no pair came closer, or
/// into range by a growing h, by more than the near skin, which is at least
/// skin·support·(h_a + h_b)/2). With h unchanged that is δ < skin·support·h/2. Points at
/// infinity in both (outside the sums) count as unmoved.
pub fn still_near<P, Q, V>(then: &[P], now: &[Q], support: f64, skin: f64) -> bool
where
    P: Located<V> + Sync,
    Q: Located<V> + Sync,
    V: Vector,
{
    let half_skin = 0.5 * skin * support;
    let held = |(a, b): (&P, &Q)| point_still_near(a, half_skin * a.smoothing_length(), b, support);
    then.len() == now.len() && all_in_pieces(then, now, held)
}

/// Whether `held` is true of every pair of `a` and `b` (of one length), in pieces, each tested
/// in a plain loop: rayon's `all` over single items checks a shared stop flag at every item,
/// which cost more than the near test itself.
fn all_in_pieces<A: Sync, B: Sync>(
    a: &[A],
    b: &[B],
    held: impl Fn((&A, &B)) -> bool + Sync,
) -> bool {
    a.par_chunks(PIECE)
        .zip(b.par_chunks(PIECE))
        .all(|(a, b)| a.iter().zip(b).all(&held))
}

/// Whether one point, at `then` when near lists were built and at `now`, keeps them holding: it
/// moved by δ with δ + `support`·max(0, h_now − h_then) < `budget` ([`still_near`],
/// [`NearLists::widened`]). A point at infinity in both counts as unmoved.
#[inline(always)]
fn point_still_near<P: Located<V>, Q: Located<V>, V: Vector>(
    then: &P,
    budget: f64,
    now: &Q,
    support: f64,
) -> bool {
    let (h, moved2) = (
        then.smoothing_length(),
        (then.position() - now.position()).norm2(),
    );
    let grown = now.smoothing_length() - h;
    let budget = if grown > 0.0 {
        budget - support * grown
    } else {
        budget
    };
    // (a point at infinity has a NaN displacement, so only such a point is tested for it)
    (budget > 0.0 && moved2 < budget * budget)
        || !(then.position().is_finite() || now.position().is_finite())
}

/// Whether every point with a finite position has the same smoothing length, so that a pair sum
/// may skip reading h_b (`EQUAL_H`). Points at infinity (those packed out of a sum) are never
/// neighbours nor in the near lists, so their h does not count.
pub fn equal_smoothing_lengths<P: Located<V> + Sync, V: Vector>(points: &[P]) -> bool {
    let finite_h = |p: &P| p.position().is_finite().then(|| p.smoothing_length());
    let Some(h0) = points.iter().find_map(finite_h) else {
        return true;
    };
    points
        .par_iter()
        .all(|p| finite_h(p).is_none_or(|h| h == h0))
}
