//! Independent jobs of one experiment run on worker threads, their results returned in
//! the jobs' order: each job is single-threaded on the CPU (one simulator, small nets),
//! so `threads` jobs at a time use `threads` cores. Progress lines from the workers are
//! forwarded to the caller's `progress` on the calling thread.
//!
//! It does not split one job across threads, and it does not make results depend on the
//! thread count: every job carries its own seed, and network initialisation is
//! serialised by `closedloop_nets::seeded`.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;

/// Runs `job` on every item, `threads` (at least 1) at a time, and returns the results in
/// the items' order, or the first item's error. A panicking job panics the caller.
pub(crate) fn map_in_threads<T, R, E>(
    items: &[T],
    threads: usize,
    progress: &dyn Fn(&str),
    job: impl Fn(&T, &dyn Fn(&str)) -> Result<R, E> + Sync,
) -> Result<Vec<R>, E>
where
    T: Sync,
    R: Send,
    E: Send,
{
    let next = AtomicUsize::new(0);
    let (tx, rx) = mpsc::channel::<String>();
    let mut done = std::thread::scope(|s| {
        let workers: Vec<_> = (0..threads.clamp(1, items.len().max(1)))
            .map(|_| {
                let tx = tx.clone();
                let (next, job) = (&next, &job);
                s.spawn(move || {
                    let say = |m: &str| {
                        let _ = tx.send(m.to_string());
                    };
                    let mut out = Vec::new();
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        let Some(item) = items.get(i) else { break };
                        out.push((i, job(item, &say)));
                    }
                    out
                })
            })
            .collect();
        drop(tx);
        for msg in rx {
            progress(&msg);
        }
        workers
            .into_iter()
            .flat_map(|w| w.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect::<Vec<_>>()
    });
    done.sort_by_key(|(i, _)| *i);
    done.into_iter().map(|(_, r)| r).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::RefCell;

    #[test]
    fn results_keep_the_items_order_at_any_thread_count() {
        let items: Vec<u64> = (0..9).collect();
        for threads in [0, 1, 2, 4, 20] {
            let lines = RefCell::new(0);
            let out = map_in_threads(&items, threads, &|_| *lines.borrow_mut() += 1, |&x, say| {
                // Uneven job lengths, so that finishing order differs from item order.
                std::thread::sleep(std::time::Duration::from_millis((9 - x) * 2));
                say(&format!("job {x}"));
                Ok::<_, String>(x * x)
            })
            .expect("no job fails");
            assert_eq!(out, items.iter().map(|x| x * x).collect::<Vec<_>>());
            assert_eq!(
                *lines.borrow(),
                items.len(),
                "every progress line reaches the caller"
            );
        }
    }

    #[test]
    fn the_first_items_error_is_returned() {
        let items = [1, 2, 3, 4];
        let r = map_in_threads(
            &items,
            2,
            &|_| {},
            |&x, _| {
                if x % 2 == 0 { Err(x) } else { Ok(x) }
            },
        );
        assert_eq!(r, Err(2));
        let empty: [u8; 0] = [];
        assert_eq!(
            map_in_threads(&empty, 2, &|_| {}, |&x, _| Ok::<_, ()>(x)),
            Ok(vec![])
        );
    }
}
