//! MPI ranks (the `mpi` feature, docs/distributed.md): one sample shared over the
//! ranks (`run`, the default run, `pack`, `bench`, `lattice`, and the preparations of
//! `triaxial`), the independent jobs of `reproduce` and `triaxial` spread over them.
//!
//! Every rank runs the same command on the same input. Rank 0 prints and writes the
//! output folder; the others print nothing and write into a scratch folder of their
//! own (removed at the end), except the folders of the jobs they ran, which they move
//! into rank 0's output folder. A command that runs no DEM runs on rank 0 only.

use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use mpi::Threading;
use mpi::datatype::PartitionMut;
use mpi::environment::Universe;
use mpi::topology::SimpleCommunicator;
use mpi::traits::*;

use crate::{Cli, Command, console};

/// The world communicator as the engine sees it.
struct World;

impl World {
    fn comm() -> SimpleCommunicator {
        SimpleCommunicator::world()
    }
}

impl dem::dist::Comm for World {
    fn rank(&self) -> usize {
        Self::comm().rank() as usize
    }

    fn size(&self) -> usize {
        Self::comm().size() as usize
    }

    fn all_gather_into(
        &self,
        mine: &[u8],
        lens: Option<&[usize]>,
        all: &mut Vec<u8>,
        at: &mut Vec<Range<usize>>,
    ) {
        let world = Self::comm();
        let size = world.size() as usize;
        let counted: Vec<usize>;
        let lens = match lens {
            Some(l) => l,
            None => {
                let len = mine.len() as u64;
                let mut lens = vec![0u64; size];
                world.all_gather_into(&len, &mut lens[..]);
                counted = lens.into_iter().map(|l| l as usize).collect();
                &counted[..]
            }
        };
        // Each rank sends at least one byte: the address of an empty slice of bytes is 1,
        // which MPI reads as MPI_IN_PLACE.
        let mine = if mine.is_empty() { &[0u8][..] } else { mine };
        let count = |l: usize| {
            i32::try_from(l.max(1)).expect("an exchange of more than 2 GiB from one rank")
        };
        let counts: Vec<i32> = lens.iter().map(|&l| count(l)).collect();
        let displs: Vec<i32> = counts
            .iter()
            .scan(0, |at, &c| {
                let d = *at;
                *at += c;
                Some(d)
            })
            .collect();
        // The buffer keeps its memory from call to call (no zeroing of what MPI writes).
        let total = counts.iter().map(|&c| c as usize).sum();
        if all.len() < total {
            all.resize(total, 0);
        }
        {
            let mut part = PartitionMut::new(&mut all[..total], &counts[..], &displs[..]);
            world.all_gather_varcount_into(mine, &mut part);
        }
        at.clear();
        at.extend(
            displs
                .iter()
                .zip(lens)
                .map(|(&d, &l)| d as usize..d as usize + l),
        );
    }

    /// A ring: in step k, each rank passes the part it got in step k − 1 (its own at
    /// first) to the next rank and gets the previous rank's, straight into `data`.
    fn all_gather_parts(&self, data: &mut [f64], parts: &[Range<usize>]) {
        let world = Self::comm();
        let (me, size) = (world.rank() as usize, world.size() as usize);
        let (next, prev) = (
            world.process_at_rank(((me + 1) % size) as i32),
            world.process_at_rank(((me + size - 1) % size) as i32),
        );
        for k in 1..size {
            let send = parts[(me + size + 1 - k) % size].clone();
            let recv = parts[(me + size - k) % size].clone();
            // The parts are disjoint: one lies wholly before the other.
            let (send, recv) = if send.end <= recv.start {
                let (head, tail) = data.split_at_mut(recv.start);
                (&head[send], &mut tail[..recv.len()])
            } else {
                let (head, tail) = data.split_at_mut(send.start);
                (&tail[..send.len()], &mut head[recv])
            };
            mpi::point_to_point::send_receive_into(send, &next, recv, &prev);
        }
    }

    fn send_receive(&self, to: usize, send: &[f64], from: usize, recv: &mut [f64]) {
        let world = Self::comm();
        let (to, from) = (
            world.process_at_rank(to as i32),
            world.process_at_rank(from as i32),
        );
        mpi::point_to_point::send_receive_into(send, &to, recv, &from);
    }
}

/// The tag of the messages the ranks post to the first while their jobs run.
const MAIL: i32 = 7;

impl sscc::experiment::jobs::Mail for World {
    fn post(&self, bytes: &[u8]) {
        Self::comm().process_at_rank(0).send_with_tag(bytes, MAIL);
    }

    fn take(&self) -> Option<(usize, Vec<u8>)> {
        let (bytes, status) = Self::comm()
            .any_process()
            .immediate_matched_probe_with_tag(MAIL)?
            .matched_receive_vec::<u8>();
        Some((status.source_rank() as usize, bytes))
    }
}

/// This process's place among the ranks, kept until the command ends.
pub struct Ranks {
    universe: Option<Universe>,
    rank: usize,
    size: usize,
    /// A rank but the first: its scratch folder.
    scratch: Option<PathBuf>,
    /// A resumed run: a rank could not copy the folder to resume (every rank knows).
    copy_failed: bool,
}

impl Ranks {
    /// The output folder of the default run on this rank.
    pub fn default_out(&self) -> PathBuf {
        let first = PathBuf::from(crate::commands::run::DEFAULT_OUT);
        self.scratch.clone().unwrap_or(first)
    }
}

impl Ranks {
    /// Whether a rank could not copy the run to resume (every rank stops, exit 1, before
    /// any work).
    pub fn copy_failed(&self) -> bool {
        self.copy_failed
    }

    /// Whether this process runs `command` (a command without DEM runs on rank 0 only).
    pub fn runs(&self, command: &Option<Command>) -> bool {
        self.rank == 0 || shares(command)
    }

    /// End MPI after the command ended with exit code `code`, and remove this rank's
    /// scratch folder. Success, bad input (found by every rank alike, before any work),
    /// an agreed Ctrl-C and a failed copy of a run to resume end MPI on every rank; any
    /// other failure may be this rank's alone, while the others wait for it: it aborts
    /// the whole job.
    pub fn finish(mut self, code: i32) {
        if let Some(dir) = &self.scratch {
            let _ = std::fs::remove_dir_all(dir);
        }
        if self.size > 1 && !self.copy_failed && ![0, 2, 130].contains(&code) {
            World::comm().abort(code);
        }
        drop(self.universe.take());
    }
}

/// Whether `command` runs the DEM, and so runs on every rank.
fn shares(command: &Option<Command>) -> bool {
    matches!(
        command,
        None | Some(
            Command::Run(_)
                | Command::Pack(_)
                | Command::Bench(_)
                | Command::Lattice(_)
                | Command::Triaxial(_)
                | Command::Reproduce(_)
        )
    )
}

/// Start MPI (one process without `mpirun` is one rank) and set this rank up for
/// `cli`: the sample and the jobs shared over the ranks, and on a rank but the first,
/// a silent console and output paths moved into its scratch folder.
pub fn start(cli: &mut Cli) -> Ranks {
    let universe = mpi::initialize_with_threading(Threading::Serialized).map(|(u, _)| u);
    let (rank, size) = match &universe {
        Some(u) => (u.world().rank() as usize, u.world().size() as usize),
        None => (0, 1),
    };
    let mut ranks = Ranks {
        universe,
        rank,
        size,
        scratch: None,
        copy_failed: false,
    };
    if ranks.size < 2 || !shares(&cli.command) {
        return ranks;
    }
    // A panic (a bug) on one rank would leave the others waiting for it in their next
    // exchange, and its own MPI_Finalize waiting for them: once it is reported, the
    // whole job stops.
    let report = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        report(info);
        World::comm().abort(101);
    }));
    // The ranks on this machine share its cores: each defaults to its share as threads.
    let here = World::comm().split_shared(rank as i32).size();
    sscc::limits::share_cores(here as usize);
    let comm: Arc<dyn dem::dist::Comm> = Arc::new(World);
    dem::dist::share_samples(Some(comm.clone()));
    let resuming = matches!(&cli.command, Some(Command::Run(a)) if a.resume.is_some());
    if rank == 0 {
        sscc::experiment::jobs::spread_over(Some((comm, Arc::new(World))), None);
        if resuming {
            // Rank 0 rewrites the folder as it resumes: not before the others copied it.
            ranks.copy_failed = dem::dist::any_rank(false);
            if ranks.copy_failed {
                console::error(
                    "error: another rank could not copy the run to resume (its error above); nothing was changed",
                );
            }
        }
        return ranks;
    }
    console::silence(rank);
    let scratch = std::env::temp_dir().join(format!("sscc-rank-{rank}-{}", std::process::id()));
    let (out, copied) = relocate(&mut cli.command, &scratch);
    if let Err(e) = &copied {
        console::error_anywhere(&format!(
            "error: copying the run to resume into {}: {e}",
            scratch.display()
        ));
    }
    if resuming {
        ranks.copy_failed = dem::dist::any_rank(copied.is_err());
    }
    if let Some(first) = out {
        sscc::experiment::jobs::spread_over(
            Some((comm, Arc::new(World))),
            Some((scratch.clone(), first)),
        );
    }
    ranks.scratch = Some(scratch);
    ranks
}

/// Point the output of `command` into `scratch` (a resumed run's folder copied there
/// first); returns the output folder it had, and whether the copy, if any, was made.
fn relocate(
    command: &mut Option<Command>,
    scratch: &Path,
) -> (Option<PathBuf>, std::io::Result<()>) {
    let moved = |out: &mut PathBuf| {
        let first = std::mem::replace(out, scratch.to_path_buf());
        Some(first)
    };
    let mut copied = Ok(());
    let out = match command {
        None => Some(PathBuf::from(crate::commands::run::DEFAULT_OUT)),
        Some(Command::Run(a)) => match &mut a.resume {
            Some(dir) => {
                let first = dir.clone();
                // The checkpoint and the finished states are read from a copy (this
                // rank never writes into rank 0's folder).
                copied = sscc::experiment::jobs::copy_tree(&first, scratch);
                *dir = scratch.to_path_buf();
                Some(first)
            }
            None => moved(&mut a.out),
        },
        Some(Command::Pack(a)) => {
            let name = a.out.file_name().map(PathBuf::from).unwrap_or_default();
            let first = std::mem::replace(&mut a.out, scratch.join(name));
            let _ = std::fs::create_dir_all(scratch);
            Some(first)
        }
        Some(Command::Lattice(a)) => moved(&mut a.out),
        Some(Command::Triaxial(a)) => moved(&mut a.out),
        Some(Command::Reproduce(a)) => moved(&mut a.out),
        Some(_) => None,
    };
    (out, copied)
}
