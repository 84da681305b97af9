//! The one parallel map of the studies: jobs on a pool of `threads` workers, the results in
//! the jobs' order, so a study's numbers do not depend on the thread count. (The Monte Carlo
//! grids run on `harness_core::campaign::Workers`, which shares a crossing cache.)

use harness_core::engine::{Engine, HarnessError, Runner};
use rayon::prelude::*;

/// `f(state, job)` for every job of `jobs` on `threads` workers (at least one), each worker
/// with its own `state` from `init`: the results in the order of `jobs`, or an error.
pub fn parallel_map<J, S, T>(
    threads: usize,
    jobs: &[J],
    init: impl Fn() -> S + Sync + Send,
    f: impl Fn(&mut S, &J) -> Result<T, HarnessError> + Sync + Send,
) -> Result<Vec<T>, HarnessError>
where
    J: Sync,
    T: Send,
{
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads.max(1))
        .build()
        .map_err(|e| HarnessError::Runtime(e.to_string()))?
        .install(|| jobs.par_iter().map_init(init, f).collect())
}

/// [`parallel_map`] with one engine runner per worker (`name`: its FMU instance name).
pub fn on_runners<J, T>(
    engine: &Engine,
    name: &str,
    threads: usize,
    jobs: &[J],
    f: impl Fn(&mut Runner<'_>, &J) -> Result<T, HarnessError> + Sync + Send,
) -> Result<Vec<T>, HarnessError>
where
    J: Sync,
    T: Send,
{
    parallel_map(
        threads,
        jobs,
        || engine.runner(name),
        |runner, job| {
            let runner = runner
                .as_mut()
                .map_err(|e| HarnessError::Runtime(e.to_string()))?;
            f(runner, job)
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_keep_the_jobs_order_whatever_the_threads() {
        let jobs: Vec<u64> = (0..200).collect();
        for threads in [0, 1, 2, 7] {
            let out = parallel_map(
                threads,
                &jobs,
                || 0u64,
                |n, &j| {
                    *n += 1;
                    Ok(j * j)
                },
            )
            .unwrap();
            assert_eq!(out, jobs.iter().map(|j| j * j).collect::<Vec<_>>());
        }
        let err = parallel_map(
            2,
            &jobs,
            || (),
            |_, &j| {
                if j == 50 {
                    Err(HarnessError::Runtime("job 50".into()))
                } else {
                    Ok(j)
                }
            },
        );
        assert!(err.unwrap_err().to_string().contains("job 50"));
    }
}
