//! Runs side by side: `jobs` threads of their own, each taking the next run when it finishes one, with results in the plan's order.

use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use crate::error::{CorralError, Result};

/// `run(item)` for every item on `jobs` threads (at least one, at most one
/// per item), each run on one thread; the results in the items' order
/// whatever `jobs` is. The first error stops the threads taking new items
/// and is returned.
///
/// The threads are the process's own, not a rayon pool's: with feature
/// `parallel` each run installs its step's work on its own pools, and an
/// install called from a worker of another rayon pool keeps that worker
/// busy with the other pool's jobs while it waits, so a run started inside
/// a run nests on one stack (`compare --trials 400` overflowed it). A plain
/// thread blocks until its install returns.
pub fn run_side_by_side<T: Sync, R: Send>(
    jobs: usize,
    items: &[T],
    run: impl Fn(&T) -> Result<R> + Sync,
) -> Result<Vec<R>> {
    let next = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    let results: Mutex<Vec<Option<Result<R>>>> =
        Mutex::new((0..items.len()).map(|_| None).collect());
    let worker = || {
        while !failed.load(Ordering::Relaxed) {
            let k = next.fetch_add(1, Ordering::Relaxed);
            let Some(item) = items.get(k) else { break };
            let result = run(item);
            failed.fetch_or(result.is_err(), Ordering::Relaxed);
            results.lock().expect("no run panicked holding it")[k] = Some(result);
        }
    };
    let threads = jobs.clamp(1, items.len().max(1));
    std::thread::scope(|scope| -> Result<()> {
        for k in 0..threads {
            std::thread::Builder::new()
                .name(format!("corral-run-{k}"))
                .spawn_scoped(scope, worker)
                .map_err(|e| CorralError::Argument {
                    what: "--jobs".to_owned(),
                    problem: format!("cannot start thread {} of {threads}: {e}", k + 1),
                })?;
        }
        Ok(())
    })?;
    let results = results.into_inner().expect("no run panicked holding it");
    let mut out = Vec::with_capacity(items.len());
    for result in results {
        match result {
            Some(Ok(r)) => out.push(r),
            Some(Err(e)) => return Err(e),
            // Not taken: a run before it failed, and its error is later on.
            None => continue,
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_come_in_the_items_order_whatever_the_threads() {
        let items: Vec<u64> = (0..50).collect();
        let slow_first = |&k: &u64| -> Result<u64> {
            std::thread::sleep(std::time::Duration::from_micros(50 * (50 - k)));
            Ok(k * k)
        };
        let expected: Vec<u64> = items.iter().map(|k| k * k).collect();
        for jobs in [1, 2, 7, 100] {
            assert_eq!(
                run_side_by_side(jobs, &items, slow_first).unwrap(),
                expected
            );
        }
        assert!(
            run_side_by_side(3, &[] as &[u64], slow_first)
                .unwrap()
                .is_empty()
        );
    }

    #[test]
    fn an_error_is_returned_and_stops_new_runs() {
        let items: Vec<u64> = (0..1000).collect();
        let taken = AtomicUsize::new(0);
        let result = run_side_by_side(2, &items, |&k| {
            taken.fetch_add(1, Ordering::Relaxed);
            if k == 3 {
                Err(CorralError::Argument {
                    what: "k".to_owned(),
                    problem: "three".to_owned(),
                })
            } else {
                Ok(k)
            }
        });
        assert!(
            matches!(result, Err(CorralError::Argument { ref problem, .. }) if problem == "three")
        );
        assert!(
            taken.load(Ordering::Relaxed) < 100,
            "{} runs",
            taken.load(Ordering::Relaxed)
        );
    }
}
