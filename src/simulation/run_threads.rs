//! Where a run's sensing and rapier step execute: on the caller's thread, or (feature `parallel`) on the run's own pools, through one code path either way.

/// The threads one run may use inside a step. Without feature `parallel`
/// both methods run on the caller's thread; with it, sensing spreads over
/// the run's own pool and rapier's step runs on the run's one physics
/// thread. The closures have the same bounds either way, so a serial build
/// checks what a parallel one needs.
pub(super) struct RunThreads {
    /// The run's own threads for sensing. A run does not share a pool with
    /// other runs: when rapier's step ran on the same pool, two runs
    /// sharing one (as `compare` runs them) could each hold a thread the
    /// other waited for.
    #[cfg(feature = "parallel")]
    sensing: rayon::ThreadPool,
    /// The one thread rapier's step runs on. On a pool of two or more,
    /// rapier 0.36 hands its deferred broad-phase tree optimization to
    /// `rayon::spawn` and later waits for it with a blocking `recv` on the
    /// worker running the step; 5 of 330 runs of the parallel golden tests
    /// hung there for good, with the pool's other worker asleep, and none
    /// of 382 with this pool. On one worker rapier runs that pass inline at
    /// the same point and leaves the same tree, which the golden references
    /// confirm.
    #[cfg(feature = "parallel")]
    physics: rayon::ThreadPool,
}

impl RunThreads {
    /// The run's threads (none of its own without feature `parallel`).
    pub(super) fn new() -> Self {
        Self {
            #[cfg(feature = "parallel")]
            sensing: rayon::ThreadPoolBuilder::new()
                .build()
                .expect("a thread pool for the run"),
            #[cfg(feature = "parallel")]
            physics: rayon::ThreadPoolBuilder::new()
                .num_threads(1)
                .build()
                .expect("a thread for the run's physics"),
        }
    }

    /// `f(index, item)` for every item: in index order on this thread, or
    /// spread over the sensing pool. `f` must not draw from the run's RNG:
    /// the order it runs in is not fixed.
    pub(super) fn for_each_indexed<T: Send>(
        &self,
        items: &mut [T],
        f: impl Fn(usize, &mut T) + Send + Sync,
    ) {
        #[cfg(feature = "parallel")]
        self.sensing.install(|| {
            use rayon::prelude::*;
            items
                .par_iter_mut()
                .enumerate()
                .for_each(|(i, item)| f(i, item));
        });
        #[cfg(not(feature = "parallel"))]
        items
            .iter_mut()
            .enumerate()
            .for_each(|(i, item)| f(i, item));
    }

    /// `f()` on the physics thread (this one without feature `parallel`).
    pub(super) fn physics<R: Send>(&self, f: impl FnOnce() -> R + Send) -> R {
        #[cfg(feature = "parallel")]
        return self.physics.install(f);
        #[cfg(not(feature = "parallel"))]
        f()
    }
}
