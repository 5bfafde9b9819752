//! The particle container (the seed's `CdataLL`): particles kept sorted by cell, their ghosts,
//! the cell grid, the halo, and the loops of the user API, `traverse` and `neighbours_group`
//! (seed section 4). Loops run on rayon threads and gather: each particle sums over its
//! neighbours and writes only to itself, so threads never share a write.

use crate::error::SimError;
use crate::globals::Globals;
use crate::halo::Halo;
use crate::neighbours::{CellGrid, Located, Neighbours, Sweep, VerletLists, BALANCE};
use crate::particle::Particle;
use crate::species::Species;
use crate::vector::Vector;
use rayon::prelude::*;
use std::time::Instant;

/// All particles of one species on this rank (the fluid by default), their neighbour structure
/// and the global variables.
pub struct ParticleData<V: Vector, P: Species<V> = Particle<V>> {
    particles: Vec<P>,
    n_local: usize,
    grid: CellGrid<V>,
    lists: VerletLists,
    r_build: Vec<V>,
    skin: f64,
    /// The largest h over all ranks at the last rebuild.
    h_build: f64,
    /// Whether h may change between rebuilds ([`ParticleData::set_variable_h`]).
    variable_h: bool,
    scratch: Vec<P>,
    support: f64,
    ghost_margin: f64,
    /// Rebuilds so far (each re-sorts the particles and remakes the ghosts).
    rebuilds: u64,
    halo: Box<dyn Halo<V, P>>,
    /// Tags of the particles this rank removed at open faces, not yet taken by
    /// [`ParticleData::take_removed`].
    removed: Vec<u64>,
    /// The global variables (time, step, dt, ...), passed to every user closure.
    pub globals: Globals,
}

impl<V: Vector, P: Species<V>> ParticleData<V, P> {
    /// A container for `particles` (all local), a kernel support radius (in units of h) and a halo.
    pub fn new(
        particles: Vec<P>,
        support: f64,
        halo: Box<dyn Halo<V, P>>,
        globals: Globals,
    ) -> Self {
        let n_local = particles.len();
        ParticleData {
            particles,
            n_local,
            grid: CellGrid::default(),
            lists: VerletLists::default(),
            r_build: Vec::new(),
            skin: 0.0,
            h_build: 0.0,
            variable_h: false,
            scratch: Vec::new(),
            support,
            ghost_margin: 0.0,
            rebuilds: 0,
            halo,
            removed: Vec::new(),
            globals,
        }
    }

    /// Make ghosts at least `margin` deep (plus the Verlet skin, so that they hold while the lists
    /// do) from the next rebuild on (the lists keep their own radius): what a cross-species sum over these particles with a larger radius than their
    /// own cutoff needs, e.g. the DEM grains seen by the fluid within the coupling radius.
    pub fn set_ghost_margin(&mut self, margin: f64) {
        self.ghost_margin = margin;
    }

    /// Let the smoothing lengths change between rebuilds (`VAR_H`): then the lists also count as
    /// stale once a growing h could bring a pair into range, when 2·(largest displacement) +
    /// support·(h_max − h_max at the rebuild) reaches the Verlet skin. A pair within
    /// support·max(h_a, h_b) now was within that plus 2·(displacement) at the rebuild, so inside
    /// the lists' radius support·h_max + skin.
    pub fn set_variable_h(&mut self, variable: bool) {
        self.variable_h = variable;
    }

    /// The particles this rank owns.
    pub fn locals(&self) -> &[P] {
        &self.particles[..self.n_local]
    }

    /// The particles this rank owns, mutably. Ghosts are refreshed at the next rebuild or
    /// [`ParticleData::sync_ghosts`].
    pub fn locals_mut(&mut self) -> &mut [P] {
        &mut self.particles[..self.n_local]
    }

    /// Owned particles followed by ghosts (what neighbour indices refer to).
    pub fn all(&self) -> &[P] {
        &self.particles
    }

    /// Owned particles followed by ghosts, mutably: for scatter-style loops that leave
    /// contributions in ghosts, to be summed back with [`ParticleData::reverse_sum`].
    pub fn all_mut(&mut self) -> &mut [P] {
        &mut self.particles
    }

    /// Sum what a scatter-style loop left in the ghosts back into their owners, with
    /// `add(owner, ghost)` for every ghost (across ranks under MPI; a ghost of a ghost reaches the
    /// owner through it), then refresh the ghosts from their owners.
    ///
    /// ```
    /// use glam::DVec2;
    /// use sphdem_core::prelude::*;
    /// use sphdem_core::kernel::{Normalised, Wendland};
    ///
    /// // the density of a periodic lattice, scattered: each particle adds m W(r) to its neighbours,
    /// // ghosts included; the ghosts' sums then go back to their owners
    /// let bounds = Boundaries { lower: DVec2::ZERO, upper: DVec2::ONE, periodic: [true, true, false],
    ///                           ghost: [0; 6], dens_drop: [0.0; 3], walls: [false; 6] };
    /// let lattice = (0..100).map(|i| {
    ///     let r = DVec2::new((i % 10) as f64 + 0.5, (i / 10) as f64 + 0.5) * 0.1;
    ///     Particle::sph(i as u64, r, DVec2::ZERO, 1.0, 10.0, 0.15)
    /// }).collect();
    /// let mut data = ParticleData::new(lattice, 2.0, Box::new(SerialHalo::new(bounds)), Globals::default());
    /// data.rebuild().unwrap();
    /// let w = |r: f64| <Wendland as Normalised<DVec2>>::w(r, 0.15);
    /// let mut sums = vec![0.0; data.all().len()];
    /// for i in 0..data.locals().len() {
    ///     sums[i] += data.all()[i].mass * w(0.0);
    ///     for n in data.neighbours(i) {
    ///         sums[n.index] += data.all()[i].mass * w(n.r);
    ///     }
    /// }
    /// for (p, s) in data.all_mut().iter_mut().zip(&sums) {
    ///     p.dens = *s;
    /// }
    /// data.reverse_sum(|owner, ghost| owner.dens += ghost.dens);
    /// for p in data.locals() {
    ///     assert!((p.dens - 1000.0).abs() < 10.0, "{}", p.dens); // the gathered value, to 1 %
    /// }
    /// ```
    pub fn reverse_sum(&mut self, add: impl Fn(&mut P, &P) + Sync) {
        let t0 = Instant::now();
        self.halo.reverse_sum(&mut self.particles, &add);
        self.halo.sync_ghosts(&mut self.particles);
        self.globals.timers.halo += t0.elapsed().as_secs_f64();
    }

    /// The halo.
    pub fn halo(&self) -> &dyn Halo<V, P> {
        self.halo.as_ref()
    }

    /// The Verlet lists of the local particles: their candidates (indices into
    /// [`ParticleData::all`]) within the kernel support plus the skin, as of the last rebuild.
    pub fn lists(&self) -> &VerletLists {
        &self.lists
    }

    /// The neighbours of local particle `i`: every particle (ghosts included) within the kernel
    /// support, `SUPPORT`·max(h_a, h_b).
    #[inline(always)]
    pub fn neighbours(&self, i: usize) -> Neighbours<'_, P, V> {
        let p = &self.particles[i];
        Neighbours::new(
            &self.lists,
            i,
            &self.particles,
            p.position(),
            p.smoothing_length(),
            self.support,
        )
    }

    /// Replace the local particles (e.g. to insert or delete some in a hook); takes effect at once
    /// and the neighbour structure is rebuilt.
    pub fn set_locals(&mut self, particles: Vec<P>) -> Result<(), SimError> {
        self.particles = particles;
        self.n_local = self.particles.len();
        self.rebuild()
    }

    /// Apply `f` to every local particle accepted by `filter` (the seed's `traverse<F, If>`).
    ///
    /// ```
    /// use glam::DVec3;
    /// use sphdem_core::prelude::*;
    ///
    /// // the seed's addGravity (section 4)
    /// fn add_gravity(p: &mut Particle<DVec3>, _g: &Globals) {
    ///     p.ff.z -= 9.81;
    ///     p.f.z -= 9.81;
    /// }
    ///
    /// let p = Particle::sph(1, DVec3::splat(0.5), DVec3::ZERO, 1000.0, 1.0, 0.1);
    /// let mut data = ParticleData::new(vec![p], 2.0, Box::new(SerialHalo::new(unit_box())), Globals::default());
    /// data.traverse(add_gravity, if_sph);
    /// assert_eq!(data.locals()[0].f.z, -9.81);
    /// # fn unit_box() -> Boundaries<DVec3> {
    /// #     Boundaries { lower: DVec3::ZERO, upper: DVec3::ONE, periodic: [false; 3], ghost: [0; 6], dens_drop: [0.0; 3], walls: [false; 6] }
    /// # }
    /// ```
    pub fn traverse<F, If>(&mut self, f: F, filter: If)
    where
        F: Fn(&mut P, &Globals) + Sync,
        If: Fn(&P) -> bool + Sync,
    {
        let g = &self.globals;
        self.particles[..self.n_local]
            .par_iter_mut()
            .filter(|p| filter(p))
            .for_each(|p| f(p, g));
        self.timed_sync();
    }

    /// Apply `f` to every local particle accepted by `filter`, with an iterator over its
    /// neighbours (the seed's `neighboursGroup<F, If>`). Neighbours are read as they were before the
    /// call, so the result does not depend on the order particles are visited.
    ///
    /// ```
    /// use glam::DVec2;
    /// use sphdem_core::prelude::*;
    /// use sphdem_core::kernel::{Normalised, Wendland};
    ///
    /// // the seed's calcDensity (section 4)
    /// fn w(r: f64, h: f64) -> f64 { <Wendland as Normalised<DVec2>>::w(r, h) }
    /// fn calc_density(p: &mut Particle<DVec2>, neighbours: Neighbours<'_, Particle<DVec2>, DVec2>, _g: &Globals) {
    ///     p.dens = p.mass * w(0.0, p.h);
    ///     for n in neighbours {
    ///         if !if_sph_or_sph_boundary(n.p) { continue; }
    ///         p.dens += n.p.mass * w(n.r, p.h);
    ///     }
    /// }
    ///
    /// // a periodic lattice of spacing 0.1 with mass ρ0·0.1², so the summed density is ρ0 to 1 %
    /// let bounds = Boundaries { lower: DVec2::ZERO, upper: DVec2::ONE, periodic: [true, true, false],
    ///                           ghost: [0; 6], dens_drop: [0.0; 3], walls: [false; 6] };
    /// let lattice = (0..100).map(|i| {
    ///     let r = DVec2::new((i % 10) as f64 + 0.5, (i / 10) as f64 + 0.5) * 0.1;
    ///     Particle::sph(i as u64, r, DVec2::ZERO, 1.0, 10.0, 0.15)
    /// }).collect();
    /// let mut data = ParticleData::new(lattice, 2.0, Box::new(SerialHalo::new(bounds)), Globals::default());
    /// data.rebuild().unwrap();
    /// data.neighbours_group(calc_density, if_sph_or_sph_boundary);
    /// for p in data.locals() {
    ///     assert!((p.dens - 1000.0).abs() < 10.0, "{}", p.dens); // within 1 %
    /// }
    /// ```
    pub fn neighbours_group<F, If>(&mut self, f: F, filter: If)
    where
        F: Fn(&mut P, Neighbours<'_, P, V>, &Globals) + Sync,
        If: Fn(&P) -> bool + Sync,
    {
        let mut out = std::mem::take(&mut self.scratch);
        out.clear();
        out.extend_from_slice(&self.particles[..self.n_local]);
        let this = &*self;
        out.par_iter_mut().enumerate().for_each(|(i, p)| {
            if filter(p) {
                f(p, this.neighbours(i), &this.globals);
            }
        });
        self.particles[..self.n_local].swap_with_slice(&mut out);
        self.scratch = out;
        self.timed_sync();
    }

    /// Fill `packed` with `pack(p)` for every particle, ghosts included, in the order neighbour
    /// indices refer to: the compact neighbour state a pair sweep over [`ParticleData::gather`]
    /// reads (see [`crate::sph::pair_state`]). Allocates only when the number of particles grows.
    pub fn pack<Q, F>(&self, packed: &mut Vec<Q>, pack: F)
    where
        Q: Send,
        F: Fn(&P) -> Q + Sync + Send,
    {
        packed.clear();
        packed.par_extend(self.particles.par_iter().map(pack));
    }

    /// Compute `out[i] = f(i, a, the neighbours of a)` for every local particle i in parallel,
    /// where a = `packed[i]` and the neighbours are entries of `packed`: either [`ParticleData::all`]
    /// or an array filled by [`ParticleData::pack`]. The building block of the SPH sums: reads
    /// everything, writes only `out`.
    pub fn gather<Q, T, F>(&self, packed: &[Q], out: &mut Vec<T>, f: F)
    where
        Q: Located<V> + Sync,
        T: Send,
        F: Fn(usize, &Q, Neighbours<'_, Q, V>) -> T + Sync,
    {
        self.gather_in(&self.lists, packed, out, f);
    }

    /// [`ParticleData::gather`] over the candidates of `lists` (built over the same points).
    pub(crate) fn gather_in<Q, T, F>(
        &self,
        lists: &VerletLists,
        packed: &[Q],
        out: &mut Vec<T>,
        f: F,
    ) where
        Q: Located<V> + Sync,
        T: Send,
        F: Fn(usize, &Q, Neighbours<'_, Q, V>) -> T + Sync,
    {
        out.clear();
        let sweep = self.packed_sweep(lists, packed);
        out.par_extend(
            packed[..self.n_local]
                .par_iter()
                .enumerate()
                .with_max_len(BALANCE)
                .map(|(i, a)| {
                    f(
                        i,
                        a,
                        sweep.neighbours(i, a.position(), a.smoothing_length()),
                    )
                }),
        );
    }

    /// The neighbour lookup of a sweep over `packed`, an array with one entry per particle in
    /// the order of [`ParticleData::all`] (e.g. filled by [`ParticleData::pack`]), through
    /// `lists` (the Verlet lists, or near lists built from them over `packed`): for sweeps that
    /// write their own arrays rather than an output per particle. Panics unless `packed` has
    /// one entry per particle.
    pub fn packed_sweep<'a, Q>(&self, lists: &'a VerletLists, packed: &'a [Q]) -> Sweep<'a, Q> {
        assert_eq!(
            packed.len(),
            self.particles.len(),
            "one packed entry per particle"
        );
        Sweep::new(lists, packed, self.support)
    }

    /// The kernel support radius in units of the reach length h: a pair are neighbours within
    /// support·max(h_a, h_b).
    pub fn support(&self) -> f64 {
        self.support
    }

    /// Refresh the ghost entries of `states` (one ghost state per particle, in the order of
    /// [`ParticleData::all`]) from their owners' entries through the halo: what a stage that
    /// steps a compact copy of the particles' motion calls instead of
    /// [`ParticleData::sync_ghosts`].
    pub fn sync_ghost_states(&mut self, states: &mut [P::Ghost]) {
        assert_eq!(states.len(), self.particles.len(), "one state per particle");
        let t0 = Instant::now();
        self.halo.sync_states(states);
        self.globals.timers.halo += t0.elapsed().as_secs_f64();
    }

    /// Refresh the ghost entries of `values` (one per particle, in the order of
    /// [`ParticleData::all`]) from their owners' entries through the halo: for a value a stage
    /// keeps beside the particles.
    pub fn sync_carried(&mut self, values: &mut [crate::halo::Carried<V>]) {
        assert_eq!(values.len(), self.particles.len(), "one value per particle");
        let t0 = Instant::now();
        self.halo.sync_carried(values);
        self.globals.timers.halo += t0.elapsed().as_secs_f64();
    }

    /// The positions of the local particles at the last rebuild.
    pub fn built_positions(&self) -> &[V] {
        &self.r_build
    }

    /// The Verlet skin of the lists: they hold while no particle has moved more than half of it.
    pub fn skin(&self) -> f64 {
        self.skin
    }

    /// True if the lists built at the last rebuild still hold when no particle has moved more
    /// than `moved` since (agreed over the ranks by the caller): 2·moved below the Verlet skin.
    pub fn lists_hold(&self, moved: f64) -> bool {
        self.r_build.len() == self.n_local && 2.0 * moved < self.skin
    }

    /// Apply `update` to every particle, ghosts included (a purely local update such as the
    /// equation of state, which then needs no ghost synchronisation), and fill `packed` with
    /// `pack(p)` of each updated particle, as [`ParticleData::pack`] does, in the same pass.
    pub fn update_and_pack<Q, U, F>(&mut self, packed: &mut Vec<Q>, update: U, pack: F)
    where
        Q: Send,
        U: Fn(&mut P) + Sync + Send,
        F: Fn(&P) -> Q + Sync + Send,
    {
        packed.clear();
        packed.par_extend(self.particles.par_iter_mut().map(|p| {
            update(p);
            pack(p)
        }));
    }

    /// Refresh every ghost from its owner (positions included).
    pub fn sync_ghosts(&mut self) {
        self.timed_sync();
    }

    /// The first local particle whose state is NaN or infinite, as a blow-up error. Collective:
    /// when another rank found one, this rank stops too, with [`SimError::OtherRank`].
    pub fn check_finite(&self) -> Result<(), SimError> {
        let bad = self.particles[..self.n_local]
            .par_iter()
            .find_map_first(|p| p.unsound().map(|what| (p.tag(), what)));
        let local = match bad {
            None => Ok(()),
            Some((tag, what)) => Err(SimError::BlowUp {
                step: self.globals.step,
                time: self.globals.time,
                tag,
                what,
            }),
        };
        self.halo.agree(local)
    }

    /// Refresh the ghosts from their owners through the halo, timed.
    fn timed_sync(&mut self) {
        let t0 = Instant::now();
        self.halo.sync_ghosts(&mut self.particles);
        self.globals.timers.halo += t0.elapsed().as_secs_f64();
    }

    /// Bring the neighbour structure up to date with the particles' positions: if no particle
    /// has moved more than half the Verlet skin since the last [`ParticleData::rebuild`], only the
    /// ghosts are refreshed from their owners; otherwise everything is rebuilt. A position that
    /// is not finite stops it with the blow-up error of [`ParticleData::check_finite`] (the other
    /// fields are checked once per step, by the integrator).
    pub fn refresh(&mut self) -> Result<(), SimError> {
        // the largest displacement, infinite if any position is not finite (f64::max would
        // drop a NaN), agreed over all ranks, so all of them check together
        let moved = self.particles[..self.n_local]
            .par_iter()
            .zip(self.r_build.par_iter())
            .map(|(p, r0)| {
                let d2 = (p.position() - *r0).norm2();
                if d2.is_nan() {
                    f64::INFINITY
                } else {
                    d2
                }
            })
            .reduce(|| 0.0, f64::max)
            .sqrt();
        let moved = -self.halo.min_all(-moved);
        if !moved.is_finite() {
            self.check_finite()?;
        }
        let grown = if self.variable_h {
            let local = self.particles[..self.n_local]
                .par_iter()
                .map(|p| p.smoothing_length())
                .reduce(|| f64::MIN_POSITIVE, f64::max);
            (-self.halo.min_all(-local) - self.h_build).max(0.0)
        } else {
            0.0
        };
        if self.lists_hold(moved + 0.5 * self.support * grown) {
            self.timed_sync();
            Ok(())
        } else {
            self.rebuild_checked()
        }
    }

    /// Rebuild the neighbour structure: migrate particles through the halo, sort the local
    /// particles by cell and, within a cell, by tag (so pair loops touch memory in order and the
    /// order depends on the positions only), make ghosts within the kernel support plus a skin of
    /// the faces, and build the Verlet lists with radius support·h_max·1.2.
    pub fn rebuild(&mut self) -> Result<(), SimError> {
        self.check_finite()?;
        self.rebuild_checked()
    }

    /// The tags of the particles this rank removed at open faces since the last call (the
    /// driver names them; `globals.removed` counts them over all ranks).
    pub fn take_removed(&mut self) -> Vec<u64> {
        std::mem::take(&mut self.removed)
    }

    /// The number of rebuilds so far: the particles' order and their ghosts are those of the
    /// last one, so an index into [`ParticleData::all`] stays valid while it is unchanged.
    pub fn rebuilds(&self) -> u64 {
        self.rebuilds
    }

    /// [`ParticleData::rebuild`] once the particles are known to be finite.
    fn rebuild_checked(&mut self) -> Result<(), SimError> {
        self.rebuilds += 1;
        let (step, time) = (self.globals.step, self.globals.time);
        self.particles.truncate(self.n_local);
        let t0 = Instant::now();
        let migrated = self.halo.migrate(&mut self.particles, step, time);
        self.globals.timers.halo += t0.elapsed().as_secs_f64();
        let removed = migrated?;
        // the count over all ranks (collective, as every rebuild is)
        let mut count = [removed.len() as f64];
        self.halo.sum_all(&mut count);
        self.globals.removed += count[0] as u64;
        self.removed.extend(removed);
        self.n_local = self.particles.len();
        let hmax_local = self
            .particles
            .par_iter()
            .map(|p| p.smoothing_length())
            .reduce(|| f64::MIN_POSITIVE, f64::max);
        let hmax = -self.halo.min_all(-hmax_local);
        self.h_build = hmax;
        self.skin = 0.2 * self.support * hmax;
        let reach = self.support * hmax + self.skin;
        let (lower, upper) = self.halo.sub_domain();
        // Ghosts come from the face neighbours only, so a sub-domain must be wider than the reach.
        // the ghosts of a deeper margin get the same skin, so they hold until the next rebuild
        let margin = reach.max(self.ghost_margin + self.skin);
        let narrow = (0..V::NDIM).find(|&d| margin >= upper.get(d) - lower.get(d));
        let fits = match narrow {
            None => Ok(()),
            Some(d) => {
                let width = upper.get(d) - lower.get(d);
                let hint = if self.halo.size() > 1 {
                    "use fewer ranks along that axis (--split), more particles or a smaller HFAC"
                } else {
                    "use more particles or a smaller HFAC"
                };
                Err(SimError::Config(format!(
                    "the kernel support plus skin, or the ghost margin ({margin:.4e}), is not smaller than the sub-domain \
                     along axis {d} ({width:.4e}); {hint}"
                )))
            }
        };
        self.halo.agree(fits)?;
        let pad = V::from_slice(&[margin; 3]);
        self.grid.reshape(lower - pad, upper + pad, reach);

        // sort the locals by cell, then by tag
        let ps = &self.particles;
        self.grid
            .fill(ps.len(), |i| (ps[i].position(), ps[i].smoothing_length()));
        self.grid.sort_within_cells(|i| ps[i as usize].tag());
        self.scratch.clear();
        let ps = &self.particles;
        self.scratch
            .par_extend(self.grid.entries().par_iter().map(|e| ps[e.index as usize]));
        std::mem::swap(&mut self.particles, &mut self.scratch);

        let t0 = Instant::now();
        self.halo.make_ghosts(&mut self.particles, margin);
        self.globals.timers.halo += t0.elapsed().as_secs_f64();
        let ps = &self.particles;
        self.grid
            .fill(ps.len(), |i| (ps[i].position(), ps[i].smoothing_length()));
        // the grid's cells are global, so with a canonical order within each cell every
        // neighbour list, and every sum over it, runs in the same order on any decomposition
        self.grid.sort_within_cells(|i| canonical(&ps[i as usize]));
        self.lists
            .build(&self.grid, self.n_local, |i| ps[i].position(), reach);
        self.r_build.clear();
        self.r_build
            .par_extend(ps[..self.n_local].par_iter().map(|p| p.position()));
        Ok(())
    }
}

/// The order of a particle's neighbours in every sum: by tag, and for images of one particle
/// (periodic or mirror ghosts) by position. It depends on nothing but the particles' state, so
/// every sum adds the same terms in the same order on any number of threads and ranks, and the
/// results are bit-identical whatever the decomposition.
#[inline(always)]
pub(crate) fn canonical<V: Vector, P: Species<V>>(p: &P) -> (u64, [u64; 3]) {
    (p.tag(), p.position().to_xyz().map(f64::to_bits))
}
