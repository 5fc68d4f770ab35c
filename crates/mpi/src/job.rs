//! [`Job`]: this process's membership of an MPI job, from `MPI_Init` to `MPI_Finalize`.

use mpi::topology::SimpleCommunicator;
use mpi::traits::Communicator;

/// MPI, initialised once per process; dropping it finalises MPI (after which no MPI call may
/// be made). A process started without `mpirun` is a job of one rank.
pub struct Job {
    _universe: mpi::environment::Universe,
    rank: usize,
    size: usize,
}

impl std::fmt::Debug for Job {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Job")
            .field("rank", &self.rank)
            .field("size", &self.size)
            .finish()
    }
}

impl Job {
    /// Initialises MPI with `Threading::Serialized` (only the thread that calls `map` talks to
    /// MPI; the level leaves room for rayon threads beside it); None if MPI was already
    /// initialised.
    pub fn start() -> Option<Self> {
        let (universe, _) = mpi::initialize_with_threading(mpi::Threading::Serialized)?;
        let world = universe.world();
        Some(Self {
            rank: world.rank() as usize,
            size: world.size() as usize,
            _universe: universe,
        })
    }

    /// This process's rank (0: the coordinator).
    pub fn rank(&self) -> usize {
        self.rank
    }

    /// The number of ranks.
    pub fn size(&self) -> usize {
        self.size
    }

    /// Ends every rank of the job with exit code `code` (`MPI_Abort`): what a rank must do when
    /// it fails alone, so that the others do not wait for it for ever.
    pub fn abort(&self, code: i32) -> ! {
        SimpleCommunicator::world().abort(code)
    }
}
