//! The threads of a rank: rayon's global pool, with the rank's own thread in it.

use super::DriverError;

/// Build rayon's global pool with `threads` threads (`None`: `RAYON_NUM_THREADS`, else one per
/// core), the calling thread being thread 0 of it. A parallel loop started by a pool thread runs
/// on it directly, with the other threads stealing work, instead of being handed to the pool while
/// the caller sleeps until it is done; on one thread no loop involves a second thread at all. The
/// rank's thread stays the one that calls MPI (`MPI_THREAD_FUNNELED`).
///
/// Call it on a thread that lives as long as the process (the main thread): the pool keeps it as
/// thread 0. Fails if the global pool already exists (it is built once per process, on the first
/// parallel loop if not before).
pub fn join_thread_pool(threads: Option<usize>) -> Result<(), DriverError> {
    let builder = rayon::ThreadPoolBuilder::new().use_current_thread();
    let builder = match threads {
        Some(n) => builder.num_threads(n),
        None => builder,
    };
    builder.build_global().map_err(|e| {
        let pool = threads.map_or("the thread pool".into(), |n| format!("{n} threads"));
        DriverError::Usage(format!("cannot start {pool}: {e}"))
    })
}
