//! The processes of a run: MPI_COMM_WORLD in a build with the `mpi` feature, one process
//! otherwise. Chooses the split of the box over the ranks and makes each rank's halo.

use super::DriverError;
use crate::decomposition::choose_split;
use sphdem_core::error::SimError;
use sphdem_core::halo::{Boundaries, Halo, SerialHalo};
use sphdem_core::species::Species;
use sphdem_core::vector::Vector;

/// How many ranks the launcher (mpirun, srun, …) started, from its environment.
fn launched_ranks() -> usize {
    ["OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "MPI_LOCALNRANKS"]
        .iter()
        .find_map(|k| std::env::var(k).ok())
        .and_then(|s| s.parse::<usize>().ok())
        .unwrap_or(1)
}

/// Stop at once, with one line saying what to do, when `program` was started on several ranks but
/// cannot use them (rather than run P copies that write the same files).
pub(crate) fn refuse_multiple_ranks(program: &str, fix: &str) -> Result<(), DriverError> {
    match launched_ranks() {
        1 => Ok(()),
        n => Err(DriverError::Usage(format!(
            "started on {n} MPI ranks, but {program}; {fix}"
        ))),
    }
}

/// The ranks of this run.
pub(crate) struct Processes {
    rank: usize,
    size: usize,
    #[cfg(feature = "mpi")]
    universe: mpi::environment::Universe,
}

impl Processes {
    /// Join the run: initialise MPI (in an `mpi` build), or check that this is the only process.
    pub fn start() -> Result<Self, DriverError> {
        #[cfg(feature = "mpi")]
        {
            use mpi::traits::Communicator;
            let (universe, _) = mpi::initialize_with_threading(mpi::Threading::Funneled)
                .ok_or_else(|| {
                    DriverError::Usage(
                        "MPI is already initialised in this process; run() starts and finishes \
                         MPI itself, so call it once per process"
                            .into(),
                    )
                })?;
            let world = universe.world();
            Ok(Processes {
                rank: world.rank() as usize,
                size: world.size() as usize,
                universe,
            })
        }
        #[cfg(not(feature = "mpi"))]
        {
            refuse_multiple_ranks(
                "this build has no MPI support",
                "run on one process, or rebuild with `cargo build --features mpi` (needs \
                 libopenmpi-dev libclang-dev)",
            )?;
            Ok(Processes { rank: 0, size: 1 })
        }
    }

    /// The lowest rank for which `failed` is true, if any (collective: every rank must call it).
    pub fn first_failure(&self, failed: bool) -> Option<usize> {
        let mine = if failed { self.rank } else { self.size };
        #[cfg(feature = "mpi")]
        let first = {
            use mpi::traits::CommunicatorCollectives;
            let mut first = mine as u64;
            self.universe.world().all_reduce_into(
                &(mine as u64),
                &mut first,
                mpi::collective::SystemOperation::min(),
            );
            first as usize
        };
        #[cfg(not(feature = "mpi"))]
        let first = mine;
        (first < self.size).then_some(first)
    }

    /// The result of a collective run: on several ranks an error is printed here, once, by the
    /// lowest rank that found it (rank 0 for errors every rank found), before any rank exits,
    /// and returned as [`DriverError::Reported`].
    pub fn report<T>(
        &self,
        program: &str,
        result: Result<T, DriverError>,
    ) -> Result<T, DriverError> {
        match result {
            Err(e) if self.size() > 1 => {
                // every rank gets here (all failures are agreed); of those that failed on their
                // own account the lowest reports (rank 0 when every rank found the same error)
                let own = !matches!(
                    e,
                    DriverError::Reported | DriverError::Sim(SimError::OtherRank)
                );
                if self.first_failure(own) == Some(self.rank()) {
                    eprintln!("{program}: error: {e}");
                }
                // no rank exits before the message is out: mpirun stops the job at the first
                // rank that exits with an error
                self.barrier();
                Err(DriverError::Reported)
            }
            other => other,
        }
    }

    /// Wait until every rank gets here.
    pub fn barrier(&self) {
        #[cfg(feature = "mpi")]
        {
            use mpi::traits::CommunicatorCollectives;
            self.universe.world().barrier();
        }
    }

    /// This process's rank.
    pub fn rank(&self) -> usize {
        self.rank
    }

    /// Number of ranks.
    pub fn size(&self) -> usize {
        self.size
    }

    /// The split of `bounds` over the ranks: `forced` (from `--split`) if given, checked against the
    /// number of ranks and NDIM, else the one that cuts the least area ([`choose_split`]).
    pub fn split<V: Vector>(
        &self,
        bounds: &Boundaries<V>,
        forced: Option<&[usize]>,
    ) -> Result<Vec<usize>, DriverError> {
        let nd = V::NDIM;
        match forced {
            Some(s) if s.len() != nd || s.iter().product::<usize>() != self.size => {
                Err(DriverError::Usage(format!(
                    "--split {} needs {nd} numbers whose product is the number of ranks ({})",
                    s.iter().map(usize::to_string).collect::<Vec<_>>().join(","),
                    self.size
                )))
            }
            Some(s) => Ok(s.to_vec()),
            None => {
                let lengths: Vec<f64> = (0..nd)
                    .map(|d| bounds.upper.get(d) - bounds.lower.get(d))
                    .collect();
                Ok(choose_split(self.size, &lengths, &bounds.periodic[..nd]))
            }
        }
    }

    /// This rank's halo for the particles of species `P` in the split `split` of `bounds` (on one
    /// process, the serial halo). Each species' halo talks over its own duplicate of the world.
    pub fn halo<V: Vector, P: Species<V>>(
        &self,
        bounds: Boundaries<V>,
        split: &[usize],
    ) -> Box<dyn Halo<V, P>> {
        if self.size == 1 {
            return Box::new(SerialHalo::new(bounds));
        }
        #[cfg(feature = "mpi")]
        {
            use mpi::topology::Communicator;
            Box::new(crate::mpi_halo::mpi_halo(
                self.universe.world().duplicate(),
                bounds,
                split,
            ))
        }
        #[cfg(not(feature = "mpi"))]
        unreachable!("a build without MPI has one process (split {split:?})")
    }
}
