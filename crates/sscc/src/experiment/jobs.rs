//! Independent jobs run side by side: the runs of `sscc reproduce`, the shears of
//! `sscc triaxial`.
//!
//! With `T` worker threads and `J` jobs, up to `L = min(T, J)` jobs run at once, each
//! inside its own rayon pool of `T / L` threads, the longest expected first (so the
//! last to finish is a short one). One run's parallel step loop does not scale
//! perfectly, so two one-thread runs side by side finish sooner than the same two runs
//! one after the other on two threads (docs/performance.md, "Concurrent runs"). A run's
//! numbers do not depend on its thread count, so the results are those of the
//! sequential run; they come back in the jobs' order. With `L = 1` the jobs run one
//! after the other, in their order, on the global pool (the process's `T` threads).
//!
//! The jobs run on worker threads; the calling thread handles their messages (log
//! lines, progress) in the order they were sent, so an observer that is not `Send`
//! (progress bars) stays on it. A job waits for the answer to each message, so a
//! handler that stops the batch stops the job at that very message, as the observer of
//! a sequential run would.
//!
//! Over MPI ranks ([`spread_over`]), the jobs are dealt to the ranks longest first, each
//! to the rank with the least expected work so far; each rank runs its own as above,
//! alone (a sample shared over the ranks, `dem::dist`, is unshared meanwhile), and
//! the ranks then exchange their jobs' messages and results: every rank handles every
//! message and returns every result, as one process would. The first rank (the one
//! that prints) handles the other ranks' messages as they come ([`Mail`]: its progress
//! bars move with every job); the other ranks handle them after the batch, in job order.

use std::collections::VecDeque;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, RwLock, mpsc};

use anyhow::Result;
use dem::dist::Comm;
use serde::Serialize;
use serde::de::DeserializeOwned;

use super::Interrupted;

/// The work of a job: it reports through its [`Reporter`] and returns its result.
type Work<'a, T, M> = Box<dyn FnOnce(&Reporter<M>) -> Result<T> + Send + 'a>;

/// One independent job: its expected cost (any unit, only compared with the other
/// jobs' to start the longest first) and its work.
pub struct Job<'a, T, M> {
    cost: f64,
    work: Work<'a, T, M>,
    /// The folder it writes into, if any: over ranks, moved into the output folder of
    /// rank 0 once the job is done on another rank.
    folder: Option<PathBuf>,
}

impl<'a, T, M> Job<'a, T, M> {
    /// A job of expected cost `cost` doing `work`.
    pub fn new(cost: f64, work: impl FnOnce(&Reporter<M>) -> Result<T> + Send + 'a) -> Self {
        Job {
            cost,
            work: Box::new(work),
            folder: None,
        }
    }

    /// The job writes its files into `folder` (see [`spread_over`]).
    pub fn writing_into(mut self, folder: &Path) -> Self {
        self.folder = Some(folder.to_path_buf());
        self
    }
}

/// Messages from the other ranks to the first, while the jobs run: posted without
/// waiting for an answer, taken without waiting for one to come.
pub trait Mail: Send + Sync {
    /// Send `bytes` to the first rank.
    fn post(&self, bytes: &[u8]);
    /// On the first rank: a message posted to it (the sender's rank and the bytes), if
    /// one has arrived. Messages of one sender arrive in the order they were posted.
    fn take(&self) -> Option<(usize, Vec<u8>)>;
}

/// What a rank posts to the first while its jobs run: a message of job `.0`, or (with
/// `None`) that its jobs of this batch are done.
#[derive(serde::Serialize, serde::Deserialize)]
struct Live(usize, Option<Vec<u8>>);

/// Ranks that share the jobs of every batch, and where each rank writes.
struct Ranks {
    comm: Arc<dyn Comm>,
    mail: Arc<dyn Mail>,
    /// On a rank but the first: its own output folder and the first rank's, which
    /// the folders of its finished jobs are moved into.
    moves: Option<(PathBuf, PathBuf)>,
}

static RANKS: RwLock<Option<Ranks>> = RwLock::new(None);

/// Spread the jobs of every batch over the ranks of `comm` from now on, their messages
/// reaching the first rank by `mail` (`None`: run them all here). On every rank but the
/// first, `moves` is (its output folder, the first rank's): a job's folder under the
/// former is moved to the same place under the latter when the job is done.
pub fn spread_over(
    ranks: Option<(Arc<dyn Comm>, Arc<dyn Mail>)>,
    moves: Option<(PathBuf, PathBuf)>,
) {
    *RANKS.write().unwrap_or_else(|p| p.into_inner()) =
        ranks.map(|(comm, mail)| Ranks { comm, mail, moves });
}

/// A message of job `.0` and where its answer goes.
type Envelope<M> = (usize, M, mpsc::Sender<ControlFlow<()>>);

/// A job's line to the calling thread.
pub struct Reporter<'s, M> {
    job: usize,
    tx: mpsc::Sender<Envelope<M>>,
    answers: (
        mpsc::Sender<ControlFlow<()>>,
        mpsc::Receiver<ControlFlow<()>>,
    ),
    stop: &'s AtomicBool,
}

impl<M> Reporter<'_, M> {
    /// Send `message` to the calling thread's handler and wait for its answer: `Break`
    /// when it stops the batch, or once the batch is stopped (the job should then end,
    /// e.g. with [`super::Interrupted`]).
    pub fn send(&self, message: M) -> ControlFlow<()> {
        // The calling thread receives and answers until every worker has ended.
        if self
            .tx
            .send((self.job, message, self.answers.0.clone()))
            .is_err()
        {
            return ControlFlow::Break(());
        }
        match self.answers.1.recv() {
            Ok(ControlFlow::Continue(())) => self.check(),
            _ => ControlFlow::Break(()),
        }
    }

    /// `Break` once the batch is stopped (by the handler, or by a failed job).
    pub fn check(&self) -> ControlFlow<()> {
        if self.stop.load(Ordering::SeqCst) {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    }
}

/// Run `jobs` on `threads` worker threads (see the module). `handle` receives every
/// message with its job's index, on the calling thread; when it returns `Break`, or a
/// job fails, no further job starts and the running ones see `Break` from their
/// reporter. Returns each job's result in the jobs' order, `None` for a job that never
/// started.
pub fn run<T, M>(
    threads: usize,
    jobs: Vec<Job<'_, T, M>>,
    handle: &mut dyn FnMut(usize, M) -> ControlFlow<()>,
) -> Vec<Option<Result<T>>>
where
    T: Send + Serialize + DeserializeOwned,
    M: Send + Serialize + DeserializeOwned,
{
    let ranks = RANKS.read().unwrap_or_else(|p| p.into_inner());
    match ranks.as_ref().filter(|r| r.comm.size() > 1) {
        Some(ranks) => spread(ranks, threads, jobs, handle),
        None => run_here(threads, jobs, handle, &mut || {}),
    }
}

/// The ranks each job goes to: longest first, each to the rank with the least
/// expected work so far (the lowest such rank on a tie).
fn deal(costs: &[f64], size: usize) -> Vec<usize> {
    let mut order: Vec<usize> = (0..costs.len()).collect();
    order.sort_by(|&a, &b| costs[b].total_cmp(&costs[a]));
    let mut work = vec![0.0; size];
    let mut owner = vec![0; costs.len()];
    for k in order {
        let r = (0..size).fold(0, |best, r| if work[r] < work[best] { r } else { best });
        work[r] += costs[k].max(0.0);
        owner[k] = r;
    }
    owner
}

/// What a rank sends of one job: its index, its messages and its result.
#[derive(serde::Serialize, serde::Deserialize)]
struct Sent {
    job: usize,
    messages: Vec<Vec<u8>>,
    result: Option<Outcome>,
}

/// A job's result as it travels: its value, or its error as text (an interruption
/// kept as such).
#[derive(serde::Serialize, serde::Deserialize)]
enum Outcome {
    Done(Vec<u8>),
    Interrupted(usize, usize),
    Failed(String),
}

fn cbor(value: &impl Serialize) -> Vec<u8> {
    let mut out = Vec::new();
    ciborium::into_writer(value, &mut out).expect("writing CBOR to memory cannot fail");
    out
}

fn uncbor<T: DeserializeOwned>(bytes: &[u8]) -> Result<T> {
    ciborium::from_reader(bytes).map_err(|e| anyhow::anyhow!("a rank sent a malformed job: {e}"))
}

/// [`run`] over ranks (see the module).
fn spread<T, M>(
    ranks: &Ranks,
    threads: usize,
    jobs: Vec<Job<'_, T, M>>,
    handle: &mut dyn FnMut(usize, M) -> ControlFlow<()>,
) -> Vec<Option<Result<T>>>
where
    T: Send + Serialize + DeserializeOwned,
    M: Send + Serialize + DeserializeOwned,
{
    let comm = &*ranks.comm;
    let (me, n) = (comm.rank(), jobs.len());
    let costs: Vec<f64> = jobs.iter().map(|j| j.cost).collect();
    let owner = deal(&costs, comm.size());
    let (mine, folders): (Vec<_>, Vec<_>) = jobs
        .into_iter()
        .enumerate()
        .filter(|(k, _)| owner[*k] == me)
        .map(|(k, job)| {
            let folder = job.folder.clone();
            ((k, job), folder)
        })
        .unzip();
    let (index, mine): (Vec<usize>, Vec<_>) = mine.into_iter().unzip();
    // The ranks start together (a first rank clearing its output folder is done).
    let _ = comm.all_gather(&[]);
    // The samples of the jobs are each run on one rank.
    let sample = dem::dist::take_samples();
    let mut sent: Vec<Sent> = index
        .iter()
        .map(|&job| Sent {
            job,
            messages: Vec::new(),
            result: None,
        })
        .collect();
    let mail = &*ranks.mail;
    let first = me == 0;
    // On the first rank: how many messages of each job arrived live, and the ranks done.
    let mut live = vec![0usize; n];
    let mut done = vec![false; comm.size()];
    done[0] = true;
    let handle = std::cell::RefCell::new(handle);
    let take_mail = |live: &mut [usize], done: &mut [bool]| {
        while let Some((rank, bytes)) = mail.take() {
            match uncbor::<Live>(&bytes) {
                Ok(Live(job, Some(m))) if job < n => {
                    live[job] += 1;
                    if let Ok(m) = uncbor::<M>(&m) {
                        let _ = (handle.borrow_mut())(job, m);
                    }
                }
                _ => {
                    if let Some(d) = done.get_mut(rank) {
                        *d = true;
                    }
                }
            }
        }
    };
    let local = run_here(
        threads,
        mine,
        &mut |k, m: M| {
            let bytes = cbor(&m);
            if !first {
                mail.post(&cbor(&Live(index[k], Some(bytes.clone()))));
            }
            sent[k].messages.push(bytes);
            (handle.borrow_mut())(index[k], m)
        },
        &mut || {
            if first {
                take_mail(&mut live, &mut done);
            }
        },
    );
    if first {
        // The other ranks' messages until each says its jobs are done.
        while !done.iter().all(|&d| d) {
            take_mail(&mut live, &mut done);
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
    } else {
        mail.post(&cbor(&Live(usize::MAX, None)));
    }
    let handle = handle.into_inner();
    dem::dist::share_samples(sample);
    let mut results: Vec<Option<Result<T>>> = (0..n).map(|_| None).collect();
    for ((s, result), folder) in sent.iter_mut().zip(local).zip(&folders) {
        // A finished job's folder goes to rank 0's output folder (a failed move fails it).
        let result = match (&ranks.moves, folder, result) {
            (Some((here, first)), Some(folder), Some(Ok(v))) => {
                Some(move_folder(folder, here, first).map(|()| v))
            }
            (.., result) => result,
        };
        s.result = result.as_ref().map(|r| match r {
            Ok(v) => Outcome::Done(cbor(v)),
            Err(e) => match e.downcast_ref::<Interrupted>() {
                Some(i) => Outcome::Interrupted(i.finished, i.planned),
                None => Outcome::Failed(format!("{e:#}")),
            },
        });
        results[s.job] = result;
    }
    let all = comm.all_gather(&cbor(&sent));
    for (rank, bytes) in all.iter().enumerate().filter(|(r, _)| *r != me) {
        let theirs: Vec<Sent> = match uncbor(bytes) {
            Ok(t) => t,
            Err(e) => {
                results[0] = Some(Err(e.context(format!("rank {rank}"))));
                continue;
            }
        };
        for s in theirs {
            // The first rank has handled the messages that came live already.
            let handled = if first { live[s.job] } else { 0 };
            for m in s.messages.iter().skip(handled) {
                if let Ok(m) = uncbor::<M>(m) {
                    let _ = handle(s.job, m);
                }
            }
            results[s.job] = s.result.map(|o| match o {
                Outcome::Done(v) => uncbor(&v),
                Outcome::Interrupted(finished, planned) => {
                    Err(Interrupted { finished, planned }.into())
                }
                Outcome::Failed(e) => Err(anyhow::anyhow!("{e} (on rank {rank})")),
            });
        }
    }
    results
}

/// Where the folder `dir` of a finished job is: on a rank but the first, under the
/// first rank's output folder (where [`spread_over`]'s moves put it); `dir` elsewhere.
pub fn folder_of(dir: &Path) -> PathBuf {
    let ranks = RANKS.read().unwrap_or_else(|p| p.into_inner());
    match ranks.as_ref().and_then(|r| r.moves.as_ref()) {
        Some((here, first)) => match dir.strip_prefix(here) {
            Ok(rel) => first.join(rel),
            Err(_) => dir.to_path_buf(),
        },
        None => dir.to_path_buf(),
    }
}

/// Move `folder` (under `here`) to the same place under `first`, replacing what is
/// there: a rename, or a copy where the two are on different file systems.
fn move_folder(folder: &Path, here: &Path, first: &Path) -> Result<()> {
    let rel = folder.strip_prefix(here).unwrap_or(folder);
    let to = first.join(rel);
    if let Some(parent) = to.parent() {
        std::fs::create_dir_all(parent)?;
    }
    if to.exists() {
        std::fs::remove_dir_all(&to)?;
    }
    if std::fs::rename(folder, &to).is_err() {
        copy_tree(folder, &to)?;
        std::fs::remove_dir_all(folder)?;
    }
    Ok(())
}

/// Copy the folder `from` and everything in it to `to`; an error names the file.
pub fn copy_tree(from: &Path, to: &Path) -> std::io::Result<()> {
    let named = |path: &Path| {
        let path = path.display().to_string();
        move |e: std::io::Error| std::io::Error::new(e.kind(), format!("{path}: {e}"))
    };
    std::fs::create_dir_all(to).map_err(named(to))?;
    for entry in std::fs::read_dir(from).map_err(named(from))? {
        let entry = entry.map_err(named(from))?;
        let (source, target) = (entry.path(), to.join(entry.file_name()));
        if entry.file_type().map_err(named(&source))?.is_dir() {
            copy_tree(&source, &target)?;
        } else {
            std::fs::copy(&source, target).map_err(named(&source))?;
        }
    }
    Ok(())
}

/// [`run`] in this process; `idle` is called on the calling thread while it waits for
/// the jobs' messages, at least every 20 ms.
fn run_here<T: Send, M: Send>(
    threads: usize,
    jobs: Vec<Job<'_, T, M>>,
    handle: &mut dyn FnMut(usize, M) -> ControlFlow<()>,
    idle: &mut dyn FnMut(),
) -> Vec<Option<Result<T>>> {
    let n = jobs.len();
    let lanes = threads.max(1).min(n.max(1));
    let per_lane = (threads.max(1) / lanes).max(1);
    let mut queue: Vec<(usize, Job<T, M>)> = jobs.into_iter().enumerate().collect();
    if lanes > 1 {
        // Longest first; a stable sort keeps the jobs' order between equal costs.
        queue.sort_by(|a, b| b.1.cost.total_cmp(&a.1.cost));
    }
    let queue = Mutex::new(VecDeque::from(queue));
    let results: Mutex<Vec<Option<Result<T>>>> = Mutex::new((0..n).map(|_| None).collect());
    let stop = AtomicBool::new(false);
    let (tx, rx) = mpsc::channel::<Envelope<M>>();
    std::thread::scope(|s| {
        for _ in 0..lanes {
            let (tx, queue, results, stop) = (tx.clone(), &queue, &results, &stop);
            s.spawn(move || {
                // A lane whose pool cannot be built (no thread left to spawn) runs its
                // jobs on the global pool: slower, same results.
                let pool = (lanes > 1)
                    .then(|| {
                        rayon::ThreadPoolBuilder::new()
                            .num_threads(per_lane)
                            .build()
                            .ok()
                    })
                    .flatten();
                loop {
                    if stop.load(Ordering::SeqCst) {
                        return;
                    }
                    let next = queue.lock().unwrap_or_else(|p| p.into_inner()).pop_front();
                    let Some((k, job)) = next else { return };
                    let reporter = Reporter {
                        job: k,
                        tx: tx.clone(),
                        answers: mpsc::channel(),
                        stop,
                    };
                    let work = job.work;
                    let result = match &pool {
                        Some(pool) => pool.install(move || work(&reporter)),
                        None => work(&reporter),
                    };
                    if result.is_err() {
                        stop.store(true, Ordering::SeqCst);
                    }
                    results.lock().unwrap_or_else(|p| p.into_inner())[k] = Some(result);
                }
            });
        }
        drop(tx);
        loop {
            match rx.recv_timeout(std::time::Duration::from_millis(20)) {
                Ok((k, message, answer)) => {
                    let flow = handle(k, message);
                    if flow.is_break() {
                        stop.store(true, Ordering::SeqCst);
                    }
                    // The job waits for it (a job cannot end before its answer arrives).
                    let _ = answer.send(flow);
                }
                Err(mpsc::RecvTimeoutError::Timeout) => {}
                Err(mpsc::RecvTimeoutError::Disconnected) => break,
            }
            idle();
        }
    });
    results.into_inner().unwrap_or_else(|p| p.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::AtomicUsize;

    /// Jobs that record how many run at once and on how many threads.
    fn probe_jobs<'a>(
        costs: &[f64],
        running: &'a AtomicUsize,
        most: &'a AtomicUsize,
        started: &'a Mutex<Vec<usize>>,
    ) -> Vec<Job<'a, (usize, usize), String>> {
        costs
            .iter()
            .enumerate()
            .map(|(k, &c)| {
                Job::new(c, move |r: &Reporter<String>| {
                    started.lock().unwrap().push(k);
                    let now = running.fetch_add(1, Ordering::SeqCst) + 1;
                    most.fetch_max(now, Ordering::SeqCst);
                    let _ = r.send(format!("job {k}"));
                    std::thread::sleep(std::time::Duration::from_millis(200));
                    running.fetch_sub(1, Ordering::SeqCst);
                    Ok((k, rayon::current_num_threads()))
                })
            })
            .collect()
    }

    #[test]
    fn two_lanes_run_two_jobs_at_once_on_one_thread_each_longest_first() {
        let (running, most, started) = (AtomicUsize::new(0), AtomicUsize::new(0), Mutex::default());
        let jobs = probe_jobs(&[1.0, 5.0, 2.0, 4.0, 3.0], &running, &most, &started);
        let mut messages = Vec::new();
        let out = run(2, jobs, &mut |k, m| {
            messages.push((k, m));
            ControlFlow::Continue(())
        });
        let out: Vec<(usize, usize)> = out.into_iter().map(|r| r.unwrap().unwrap()).collect();
        // Results in the jobs' order, each on a one-thread pool.
        assert_eq!(out, vec![(0, 1), (1, 1), (2, 1), (3, 1), (4, 1)]);
        assert_eq!(most.load(Ordering::SeqCst), 2);
        // The two most expensive start first (in either order), the cheapest last.
        let started = started.into_inner().unwrap();
        let mut first: Vec<usize> = started[..2].to_vec();
        first.sort();
        assert_eq!(first, vec![1, 3]);
        assert_eq!(*started.last().unwrap(), 0);
        messages.sort();
        assert_eq!(messages.len(), 5);
        assert!(messages.iter().all(|(k, m)| *m == format!("job {k}")));
    }

    #[test]
    fn one_lane_runs_the_jobs_in_order_one_at_a_time() {
        let (running, most, started) = (AtomicUsize::new(0), AtomicUsize::new(0), Mutex::default());
        let jobs = probe_jobs(&[1.0, 5.0, 2.0], &running, &most, &started);
        let out = run(1, jobs, &mut |_, _| ControlFlow::Continue(()));
        assert!(out.iter().all(|r| matches!(r, Some(Ok(_)))));
        assert_eq!(most.load(Ordering::SeqCst), 1);
        assert_eq!(started.into_inner().unwrap(), vec![0, 1, 2]);
    }

    #[test]
    fn a_stop_from_the_handler_or_a_failed_job_starts_no_further_job() {
        // The first job's message stops the batch: the job sees it at once.
        let jobs: Vec<Job<bool, ()>> = (0..3)
            .map(|_| Job::new(1.0, |r: &Reporter<()>| Ok(r.send(()).is_break())))
            .collect();
        let out = run(1, jobs, &mut |_, _| ControlFlow::Break(()));
        assert!(matches!(out[0], Some(Ok(true))));
        assert!(out[1].is_none() && out[2].is_none());

        let jobs: Vec<Job<(), ()>> = vec![
            Job::new(1.0, |_: &Reporter<()>| anyhow::bail!("broken")),
            Job::new(1.0, |_: &Reporter<()>| Ok(())),
        ];
        let out = run(1, jobs, &mut |_, _| ControlFlow::Continue(()));
        assert_eq!(
            out[0].as_ref().unwrap().as_ref().unwrap_err().to_string(),
            "broken"
        );
        assert!(out[1].is_none());
    }
}
