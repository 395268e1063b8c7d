//! One sample over several processes (MPI ranks): the contact pass split by pair
//! chunks, the integration by spheres, the rest of the step replicated
//! (docs/distributed.md, "How it works").
//!
//! Every rank holds every sphere and the pair list; the per-pair arrays it keeps are
//! those of the pairs it evaluates and of the pairs on its spheres. Each runs the
//! contact pass on its own contiguous range of pair chunks ([`owned_chunks`]) and
//! advances its own spheres (`Ownership`, which also places the per-pair entries a rank
//! keeps: loads, normals and distances). The ranks exchange what the later stages
//! read: every step the per-chunk sums and the bridges formed and broken
//! (`share_pass`), the loads of the pairs on another rank's spheres (`share_cross`)
//! and the halo, the advanced spheres that another rank's pairs read (`share_halo`);
//! every advanced sphere before a neighbour build and at `Simulation::complete`
//! (`share_motion`); the normals and distances of the pairs on another rank's spheres
//! only in the steps whose fusion count reads them (`share_cross_geometry`); the
//! springs and the capillary caches never: each rank keeps those of its own pairs, the
//! springs carried to its new pairs at each neighbour build (`carry_springs`: those of
//! pairs that change rank travel), the caches filled where another's are read. Each
//! rank then holds exactly the arrays one process would have computed wherever they
//! are read; what a whole sample is read for gathers the rest (snapshots the springs,
//! `gather_springs`; contact and bridge records the loads and the geometry,
//! `gather_loads`, `gather_geometry`). The per-chunk sums are added in chunk order as
//! in one process: the numbers are those of the one-process run, bit for bit, whatever
//! the rank count.
//!
//! The engine knows nothing of MPI: the command line installs a [`Comm`] (rsmpi's
//! world communicator, with the `mpi` feature of `sscc-cli`) with [`share_samples`].

use std::ops::Range;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex, RwLock};
use std::time::{Duration, Instant};

use glam::DVec3;

use crate::capillary::ChunkBridges;
use crate::contact::{PairLoad, Slots};
use crate::neighbours::{Adjacency, Fresh, OldSprings};
use crate::stress::PairSums;
use crate::wire::{Reader, Wire};

/// A group of processes that share one sample: each rank's bytes to every rank.
pub trait Comm: Send + Sync {
    /// This process's rank, 0-based.
    fn rank(&self) -> usize;
    /// Number of ranks.
    fn size(&self) -> usize;
    /// Every rank's `mine`, in rank order, into one buffer `all`: rank r's bytes are
    /// `all[at[r].clone()]` (a collective call: every rank makes it). With `lens`, every
    /// rank's byte count, known alike on every rank, no count is exchanged first. `all`
    /// and `at` are overwritten; their memory is kept from call to call.
    fn all_gather_into(
        &self,
        mine: &[u8],
        lens: Option<&[usize]>,
        all: &mut Vec<u8>,
        at: &mut Vec<Range<usize>>,
    );
    /// Every rank's part of `data` to every rank, in place (a collective call): rank r
    /// holds its own part `data[parts[r].clone()]` (the parts are disjoint and the same
    /// on every rank); on return every rank holds every rank's part, bit for bit, and
    /// the rest of `data` as it was.
    fn all_gather_parts(&self, data: &mut [f64], parts: &[Range<usize>]);
    /// Send `send` to rank `to` and receive what rank `from` sends into the start of
    /// `recv`, at least as long (a collective round: every rank calls it once, the `to`
    /// of each rank being a rank whose `from` it is); the rest of `recv` is left as is.
    fn send_receive(&self, to: usize, send: &[f64], from: usize, recv: &mut [f64]);
    /// Every rank's `mine`, in rank order (a collective call: every rank makes it).
    fn all_gather(&self, mine: &[u8]) -> Vec<Vec<u8>> {
        let (mut all, mut at) = (Vec::new(), Vec::new());
        self.all_gather_into(mine, None, &mut all, &mut at);
        at.into_iter().map(|r| all[r].to_vec()).collect()
    }
}

/// The communicator the simulations of this process share their samples over.
static SAMPLE: RwLock<Option<Arc<dyn Comm>>> = RwLock::new(None);

/// Share every simulation's contact pass over `comm` from now on (`None`: each
/// process runs its simulations alone, e.g. while the ranks run independent jobs).
pub fn share_samples(comm: Option<Arc<dyn Comm>>) {
    *SAMPLE.write().unwrap_or_else(|p| p.into_inner()) = comm;
}

/// Stop sharing samples, returning the communicator that was installed (to put back
/// with [`share_samples`]).
pub fn take_samples() -> Option<Arc<dyn Comm>> {
    SAMPLE.write().unwrap_or_else(|p| p.into_inner()).take()
}

/// Whether `flag` is set on any rank of the shared sample (the flag itself when no
/// sample is shared): a decision every rank must take alike, e.g. to stop on Ctrl-C.
pub fn any_rank(flag: bool) -> bool {
    match sample_comm() {
        Some(c) => c
            .all_gather(&[u8::from(flag)])
            .iter()
            .any(|b| b.first() == Some(&1)),
        None => flag,
    }
}

/// Every rank's `value`, in rank order (`[value]` when no sample is shared): a collective
/// call of the ranks of the shared sample, e.g. each rank's peak memory.
pub fn each_rank(value: u64) -> Vec<u64> {
    match sample_comm() {
        Some(c) => (c.all_gather(&value.to_le_bytes()).iter())
            .map(|b| u64::from_le_bytes(b[..8].try_into().expect("8 bytes")))
            .collect(),
        None => vec![value],
    }
}

/// The number of ranks the simulations of this process share their samples over (1:
/// none).
pub fn sample_ranks() -> usize {
    sample_comm().map_or(1, |c| c.size())
}

/// The communicator installed by [`share_samples`], when it has more than one rank.
pub(crate) fn sample_comm() -> Option<Arc<dyn Comm>> {
    let comm = SAMPLE.read().unwrap_or_else(|p| p.into_inner()).clone();
    comm.filter(|c| c.size() > 1)
}

/// The chunks of rank `rank` of `size`: a contiguous range holding about 1/size of the
/// pairs, from the first chunk starting at or after rank·pairs/size (the chunk bounds
/// `bounds` run from 0 to the pair count).
pub fn owned_chunks(bounds: &[u32], rank: usize, size: usize) -> Range<usize> {
    let chunks = bounds.len().saturating_sub(1);
    let pairs = *bounds.last().unwrap_or(&0) as u64;
    let cut = |r: usize| {
        if r >= size {
            return chunks;
        }
        let target = pairs * r as u64 / size as u64;
        bounds[..chunks].partition_point(|&b| (b as u64) < target)
    };
    cut(rank)..cut(rank + 1)
}

/// The pairs of this process's [`owned_chunks`] of the chunk bounds `bounds` (every
/// pair without `comm`).
pub(crate) fn owned_pairs(comm: Option<&dyn Comm>, bounds: &[u32]) -> Range<usize> {
    match comm {
        Some(c) if !bounds.is_empty() => rank_pairs(bounds, c.rank(), c.size()),
        _ => 0..bounds.last().map_or(0, |&b| b as usize),
    }
}

/// The pairs of rank `rank`'s [`owned_chunks`] of the (non-empty) chunk bounds `bounds`.
fn rank_pairs(bounds: &[u32], rank: usize, size: usize) -> Range<usize> {
    let c = owned_chunks(bounds, rank, size);
    bounds[c.start] as usize..bounds[c.end] as usize
}

/// Bytes sent, messages and nanoseconds spent in the exchanges of this process: in
/// all, encoding, in the collectives (waiting for slower ranks included), decoding.
static SENT: AtomicU64 = AtomicU64::new(0);
static EXCHANGES: AtomicU64 = AtomicU64::new(0);
static NANOS: AtomicU64 = AtomicU64::new(0);
static ENCODE: AtomicU64 = AtomicU64::new(0);
static GATHER: AtomicU64 = AtomicU64::new(0);
static DECODE: AtomicU64 = AtomicU64::new(0);
static HALO: AtomicU64 = AtomicU64::new(0);
static LOADS: AtomicU64 = AtomicU64::new(0);

/// What the exchanges of this process have cost so far.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Traffic {
    /// Bytes this rank contributed to the exchanges.
    pub bytes_sent: u64,
    /// Exchanges made (collectives and send-receive rounds).
    pub exchanges: u64,
    /// Wall time inside them (s), waiting for slower ranks included: the sum of the
    /// three parts below.
    pub seconds: f64,
    /// Of which writing this rank's bytes (s).
    pub encode_seconds: f64,
    /// Of which in the collectives (s), waiting for slower ranks included.
    pub gather_seconds: f64,
    /// Of which reading the other ranks' bytes into the arrays (s).
    pub decode_seconds: f64,
    /// Other ranks' spheres received in halo exchanges (each counted once per step).
    pub halo_spheres: u64,
    /// Pair loads received from the ranks that evaluated them.
    pub loads_received: u64,
}

/// The traffic of this process since it started.
pub fn traffic() -> Traffic {
    let s = |a: &AtomicU64| a.load(Ordering::Relaxed) as f64 * 1e-9;
    Traffic {
        bytes_sent: SENT.load(Ordering::Relaxed),
        exchanges: EXCHANGES.load(Ordering::Relaxed),
        seconds: s(&NANOS),
        encode_seconds: s(&ENCODE),
        gather_seconds: s(&GATHER),
        decode_seconds: s(&DECODE),
        halo_spheres: HALO.load(Ordering::Relaxed),
        loads_received: LOADS.load(Ordering::Relaxed),
    }
}

/// The buffers of the exchanges, kept from step to step (one sample is shared at a
/// time: the exchanges are collective calls of every rank).
#[derive(Debug, Default)]
struct Scratch {
    out: Wire,
    all: Vec<u8>,
    at: Vec<Range<usize>>,
    /// The values a send-receive round sends and receives (allocated once: a fresh
    /// buffer of this size would be mapped and faulted in at every step).
    send: Vec<f64>,
    recv: Vec<f64>,
}

static SCRATCH: Mutex<Scratch> = Mutex::new(Scratch {
    out: Wire(Vec::new()),
    all: Vec::new(),
    at: Vec::new(),
    send: Vec::new(),
    recv: Vec::new(),
});

/// Bytes a [`Wire`] takes for one [`PairSums`].
const SUMS_BYTES: usize = 13 * 8;

/// A view of a slice of values as their f64, in place.
type AsF64s<T> = fn(&mut [T]) -> &mut [f64];

/// A slice of pair loads as the six f64 of each, in place.
fn load_f64s(v: &mut [PairLoad]) -> &mut [f64] {
    const _: () = assert!(size_of::<PairLoad>() == 6 * 8 && align_of::<PairLoad>() == 8);
    // SAFETY: `PairLoad` is `repr(C)` of two `DVec3`, each `repr(C)` of three f64 (the
    // assertion above: no padding), and every bit pattern is a valid f64.
    unsafe { std::slice::from_raw_parts_mut(v.as_mut_ptr().cast::<f64>(), v.len() * 6) }
}

/// A slice of vectors as the three f64 of each, in place.
fn vec3_f64s(v: &mut [DVec3]) -> &mut [f64] {
    const _: () = assert!(size_of::<DVec3>() == 3 * 8 && align_of::<DVec3>() == 8);
    // SAFETY: `DVec3` is `repr(C)` of three f64 (the assertion above: no padding), and
    // every bit pattern is a valid f64.
    unsafe { std::slice::from_raw_parts_mut(v.as_mut_ptr().cast::<f64>(), v.len() * 3) }
}

/// The pair ranges of every rank's [`owned_chunks`] of the chunk bounds `bounds`.
fn pair_parts(bounds: &[u32], size: usize) -> Vec<Range<usize>> {
    (0..size).map(|r| rank_pairs(bounds, r, size)).collect()
}

/// Give every rank every rank's `items` part (pairs or spheres) of `data`, `width` f64
/// per item, in place ([`Comm::all_gather_parts`]), counted in [`traffic`].
fn share_parts(comm: &dyn Comm, data: &mut [f64], items: &[Range<usize>], width: usize) {
    let t = Instant::now();
    let parts: Vec<Range<usize>> = items
        .iter()
        .map(|p| p.start * width..p.end * width)
        .collect();
    comm.all_gather_parts(data, &parts);
    let t2 = Instant::now();
    count(parts[comm.rank()].len() * 8, (t, t, t2, t2));
}

/// The capillary part of a shared contact pass: each chunk's bridges (formed and
/// broken, sums) and the pairs' bridge flags.
pub(crate) struct WetShare<'a> {
    pub(crate) parts: &'a mut [ChunkBridges],
    pub(crate) bridge: &'a mut [bool],
}

/// After a contact pass in which each rank evaluated its [`owned_chunks`], give every
/// rank what every later stage reads of every chunk: its sums and, given `load`, the
/// loads of the other ranks' pairs on this rank's spheres ([`share_cross`]; a step that
/// applies the bridge forces after the pass shares them after that), and with `wet`,
/// its bridges formed and broken (each rank sets the bridge flags of the others' pairs
/// from them: a flag changes exactly when its pair's bridge forms or breaks). Every
/// rank then holds the arrays of a one-process pass that it reads; the springs never
/// travel here (each rank keeps those of its pairs, [`carry_springs`]), nor the
/// capillary caches. The per-chunk parts travel as bytes in one all-gather.
pub(crate) fn share_pass(
    comm: &dyn Comm,
    (bounds, own): (&[u32], &Ownership),
    sums: &mut [PairSums],
    load: Option<&mut [PairLoad]>,
    mut wet: Option<WetShare>,
) {
    if bounds.is_empty() {
        return;
    }
    share_sums(comm, bounds, sums, wet.as_mut());
    if let Some(load) = load {
        share_cross(comm, own, load);
    }
}

/// Every pair's load, in order, from the loads `load` this rank keeps ([`Ownership`]:
/// each rank's own pairs' travel, one all-gather), counted in [`traffic`]: what
/// contact records read, or a sample going on alone.
pub(crate) fn gather_loads(comm: &dyn Comm, own: &Ownership, load: &[PairLoad]) -> Vec<PairLoad> {
    let mine = own.own_pairs(comm, load);
    gather_whole(comm, &own.pairs, (mine, PairLoad::default()), load_f64s, 6)
}

/// Every pair's normal and distance, in order, from those this rank keeps (as
/// [`gather_loads`]): what bridge records read, or a sample going on alone.
pub(crate) fn gather_geometry(
    comm: &dyn Comm,
    own: &Ownership,
    (normal, dist): (&[DVec3], &[f64]),
) -> (Vec<DVec3>, Vec<f64>) {
    let normal = (own.own_pairs(comm, normal), DVec3::ZERO);
    let dist = (own.own_pairs(comm, dist), 0.0);
    let normal = gather_whole(comm, &own.pairs, normal, vec3_f64s, 3);
    (normal, gather_whole(comm, &own.pairs, dist, |v| v, 1))
}

/// Every item's value (a pair's or a sphere's) in order, from this rank's `mine` (its
/// part of `items`, each rank's; `empty` until filled), `width` f64 each (`f64s`): each
/// rank's part travels, one all-gather, counted in [`traffic`].
fn gather_whole<T: Copy>(
    comm: &dyn Comm,
    items: &[Range<usize>],
    (mine, empty): (&[T], T),
    f64s: AsF64s<T>,
    width: usize,
) -> Vec<T> {
    let mut every = vec![empty; items.last().map_or(0, |r| r.end)];
    every[items[comm.rank()].clone()].copy_from_slice(mine);
    share_parts(comm, f64s(&mut every), items, width);
    every
}

/// Give every rank every rank's sums of its [`owned_chunks`] and, with `wet`, their
/// bridges formed and broken in the same message (each rank sets the bridge flags of
/// the others' pairs from them). Dry, every rank's byte count is known: one
/// collective; wet, two (the sizes, then the bytes).
pub(crate) fn share_sums(
    comm: &dyn Comm,
    bounds: &[u32],
    sums: &mut [PairSums],
    mut wet: Option<&mut WetShare>,
) {
    let (me, size) = (comm.rank(), comm.size());
    let chunks: Vec<Range<usize>> = (0..size).map(|r| owned_chunks(bounds, r, size)).collect();
    let lens: Option<Vec<usize>> = wet
        .is_none()
        .then(|| chunks.iter().map(|c| c.len() * SUMS_BYTES).collect());
    let mut scratch = SCRATCH.lock().unwrap_or_else(|p| p.into_inner());
    let Scratch { out, all, at, .. } = &mut *scratch;
    let t0 = Instant::now();
    out.0.clear();
    for c in chunks[me].clone() {
        out.sums(&sums[c]);
        if let Some(w) = &wet {
            w.parts[c].put(out);
        }
    }
    let t1 = Instant::now();
    comm.all_gather_into(&out.0, lens.as_deref(), all, at);
    let t2 = Instant::now();
    for (rank, range) in at.iter().enumerate().filter(|(r, _)| *r != me) {
        let mut r = Reader(&all[range.clone()]);
        for c in chunks[rank].clone() {
            sums[c] = r.sums();
            if let Some(w) = &mut wet {
                let part = ChunkBridges::get(&mut r);
                for &p in part.formed() {
                    w.bridge[p as usize] = true;
                }
                for &p in part.broken() {
                    w.bridge[p as usize] = false;
                }
                w.parts[c] = part;
            }
        }
        debug_assert!(r.0.is_empty(), "rank {rank} sent more than was read");
    }
    count(out.0.len(), (t0, t1, t2, Instant::now()));
}

/// The springs of this rank's pairs of a new list with chunk bounds `bounds`, and those
/// pairs: carried from the old list's (`old`), `origin` giving each new pair's old
/// index (`u32::MAX`: a new pair, no spring). Each rank holds the old springs of its
/// own old pairs (or every pair's, after a restore): [`carry`].
pub(crate) fn carry_springs(
    comm: &dyn Comm,
    mut old: OldSprings,
    origin: &[u32],
    bounds: &[u32],
) -> (Vec<DVec3>, Range<usize>) {
    let size = comm.size();
    let held = match &old.window {
        Some(_) if !old.bounds.is_empty() => pair_parts(&old.bounds, size),
        Some(_) => vec![0..0; size],
        None => vec![0..old.shear.len(); size],
    };
    let old = (&mut old.shear[..], DVec3::ZERO);
    carry(comm, (old, vec3_f64s, 3), &held, origin, bounds)
}

/// The fusion numbers and force factors of this rank's pairs of a new list with chunk
/// bounds `bounds` ([`carry`]), from those of the old pairs `window` it holds.
pub(crate) fn carry_fusion(
    comm: &dyn Comm,
    (fusion, factor, window): (&[u32], &[f64], Range<usize>),
    origin: &[u32],
    bounds: &[u32],
) -> (Vec<u32>, Vec<f64>) {
    // Every rank's window: who holds which old pairs' values.
    let t0 = Instant::now();
    let mine = [window.start as u64, window.end as u64]
        .map(u64::to_le_bytes)
        .concat();
    let word = |b: &[u8]| u64::from_le_bytes(b.try_into().expect("8 bytes")) as usize;
    let held: Vec<Range<usize>> = (comm.all_gather(&mine).iter())
        .map(|b| word(&b[..8])..word(&b[8..]))
        .collect();
    let t1 = Instant::now();
    count(mine.len(), (t0, t0, t1, t1));
    let mut old = fused(fusion, factor);
    let old = (&mut old[..], UNFUSED);
    let (new, _) = carry(comm, (old, fused_f64s, 2), &held, origin, bounds);
    unfused(&new)
}

/// A pair's fusion number and force factor as two f64 (exact for any u32), to travel.
type Fused = [f64; 2];

/// A new pair's: m = 0, factor 1.
const UNFUSED: Fused = [0.0, 1.0];

/// Fusion numbers and force factors side by side, to travel.
fn fused(fusion: &[u32], factor: &[f64]) -> Vec<Fused> {
    (fusion.iter().zip(factor))
        .map(|(&m, &f)| [f64::from(m), f])
        .collect()
}

/// [`fused`] read back.
fn unfused(v: &[Fused]) -> (Vec<u32>, Vec<f64>) {
    (
        v.iter().map(|&[m, _]| m as u32).collect(),
        v.iter().map(|&[_, f]| f).collect(),
    )
}

/// Fused values as their f64, in place.
fn fused_f64s(v: &mut [Fused]) -> &mut [f64] {
    v.as_flattened_mut()
}

/// The values of this rank's pairs of a new list with chunk bounds `bounds`, and those
/// pairs, carried from the old list's: `origin` gives each new pair's old index
/// (`u32::MAX`: a new pair, `empty`); this rank holds `old` of the old pairs
/// `held[rank]`, every rank's known alike. A value this rank holds is copied, another
/// comes from the first rank that holds it, one send-receive round per other rank
/// (`width` f64 per value, `f64s`), counted in [`traffic`].
fn carry<T: Copy>(
    comm: &dyn Comm,
    ((old, empty), f64s, width): ((&mut [T], T), AsF64s<T>, usize),
    held: &[Range<usize>],
    origin: &[u32],
    bounds: &[u32],
) -> (Vec<T>, Range<usize>) {
    let (me, size) = (comm.rank(), comm.size());
    let new = match bounds.is_empty() {
        true => vec![0..0; size],
        false => pair_parts(bounds, size),
    };
    let mine = new[me].clone();
    let here = held[me].clone();
    let at = |o: u32| o as usize - here.start;
    let mut values: Vec<T> = origin[mine.clone()]
        .iter()
        .map(|&o| match here.contains(&(o as usize)) {
            true => old[at(o)],
            false => empty,
        })
        .collect();
    // The rank that sends old pair o to a rank that does not hold it: the first that
    // does (ranges ascending and apart: found by bisection).
    let apart = held.windows(2).all(|w| w[0].end <= w[1].start);
    let holder = |o: u32| -> Option<usize> {
        let o = o as usize;
        let r = match apart {
            true => held.partition_point(|h| h.end <= o),
            false => held.iter().position(|h| h.contains(&o))?,
        };
        held.get(r).filter(|h| h.contains(&o)).map(|_| r)
    };
    // Buffers of its own (once per neighbour build; the step's exchanges share theirs).
    let (mut send, mut recv) = (Vec::new(), Vec::new());
    let mut clock = Phases::start();
    let mut sent = 0;
    for k in 1..size {
        let (to, from) = ((me + k) % size, (me + size - k) % size);
        send.clear();
        for &o in &origin[new[to].clone()] {
            if !held[to].contains(&(o as usize)) && holder(o) == Some(me) {
                send.extend_from_slice(f64s(&mut old[at(o)..at(o) + 1]));
            }
        }
        // One value more than the pairs': no message is empty.
        send.push(0.0);
        let theirs = |o: &u32| !here.contains(&(*o as usize)) && holder(*o) == Some(from);
        let coming = origin[mine.clone()].iter().filter(|o| theirs(o)).count();
        recv.resize(coming * width + 1, 0.0);
        clock.lap(0);
        comm.send_receive(to, &send, from, &mut recv);
        clock.lap(1);
        let mut v = recv.chunks_exact(width);
        for (value, o) in values.iter_mut().zip(&origin[mine.clone()]) {
            if theirs(o) {
                let x = v.next().expect("a value for each pair counted");
                f64s(std::slice::from_mut(value)).copy_from_slice(x);
            }
        }
        sent += send.len() * 8;
        clock.lap(2);
    }
    count_parts(sent, clock.parts);
    (values, mine)
}

/// Every pair's springs from the springs `shear` of this rank's pairs (its
/// [`owned_chunks`] of the chunk bounds `bounds`), in pair order, counted in
/// [`traffic`]: a snapshot's.
pub(crate) fn gather_springs(comm: &dyn Comm, bounds: &[u32], shear: &[DVec3]) -> Vec<DVec3> {
    if bounds.is_empty() {
        return shear.to_vec();
    }
    let parts = pair_parts(bounds, comm.size());
    gather_whole(comm, &parts, (shear, DVec3::ZERO), vec3_f64s, 3)
}

/// Every pair's fusion number and force factor, in pair order, from those this rank
/// keeps (of the pairs `window`, which holds its [`owned_chunks`] of the chunk bounds
/// `bounds`), counted in [`traffic`]: what snapshots and bridge records read.
pub(crate) fn gather_fusion(
    comm: &dyn Comm,
    bounds: &[u32],
    (fusion, factor, window): (&[u32], &[f64], Range<usize>),
) -> (Vec<u32>, Vec<f64>) {
    if bounds.is_empty() {
        return (fusion.to_vec(), factor.to_vec());
    }
    let parts = pair_parts(bounds, comm.size());
    let mine = &parts[comm.rank()];
    let kept = mine.start - window.start..mine.end - window.start;
    let mine = fused(&fusion[kept.clone()], &factor[kept]);
    unfused(&gather_whole(comm, &parts, (&mine, UNFUSED), fused_f64s, 2))
}

/// Give every rank every rank's pairs of a shared neighbour search (`mine`, this
/// rank's), in rank order, counted in [`traffic`].
pub(crate) fn share_search(comm: &dyn Comm, mine: Fresh) -> Fresh {
    let (mut all, mut at) = (Vec::new(), Vec::new());
    let t0 = Instant::now();
    let bytes = mine.bytes();
    let t1 = Instant::now();
    comm.all_gather_into(&bytes, None, &mut all, &mut at);
    let t2 = Instant::now();
    let fresh = Fresh::from_bytes(at.iter().map(|r| &all[r.clone()]), mine.trimmed());
    count(bytes.len(), (t0, t1, t2, Instant::now()));
    fresh
}

/// Add every rank's `counts` (the same length on every rank) in place, counted in
/// [`traffic`]: the parts of the fusion numbers each rank counted on its spheres.
pub(crate) fn sum_counts(comm: &dyn Comm, counts: &mut [u32]) {
    let t0 = Instant::now();
    let mine: Vec<u8> = counts.iter().flat_map(|c| c.to_le_bytes()).collect();
    let (mut all, mut at) = (Vec::new(), Vec::new());
    let lens = vec![mine.len(); comm.size()];
    let t1 = Instant::now();
    comm.all_gather_into(&mine, Some(&lens), &mut all, &mut at);
    let t2 = Instant::now();
    let me = comm.rank();
    for (rank, range) in at.iter().enumerate().filter(|(r, _)| *r != me) {
        for (c, b) in counts.iter_mut().zip(all[range.clone()].chunks_exact(4)) {
            *c += u32::from_le_bytes([b[0], b[1], b[2], b[3]]);
        }
        debug_assert_eq!(range.len(), mine.len(), "rank {rank} counted other bridges");
    }
    count(mine.len(), (t0, t1, t2, Instant::now()));
}

/// Count an exchange of `bytes` from this rank, timed at the start, after encoding,
/// after the collectives and after decoding, in [`traffic`].
fn count(bytes: usize, (t0, t1, t2, t3): (Instant, Instant, Instant, Instant)) {
    count_parts(bytes, [t1 - t0, t2 - t1, t3 - t2]);
}

/// Count an exchange of `bytes` from this rank that took `[encode, transfer, decode]`
/// (the transfer with the wait for the other ranks), in [`traffic`].
fn count_parts(bytes: usize, parts: [Duration; 3]) {
    let ns = |d: Duration| d.as_nanos() as u64;
    SENT.fetch_add(bytes as u64, Ordering::Relaxed);
    EXCHANGES.fetch_add(1, Ordering::Relaxed);
    NANOS.fetch_add(parts.iter().copied().map(ns).sum(), Ordering::Relaxed);
    ENCODE.fetch_add(ns(parts[0]), Ordering::Relaxed);
    GATHER.fetch_add(ns(parts[1]), Ordering::Relaxed);
    DECODE.fetch_add(ns(parts[2]), Ordering::Relaxed);
}

/// The encode, transfer and decode times of a round of point-to-point messages,
/// added message by message ([`count_parts`]).
struct Phases {
    last: Instant,
    parts: [Duration; 3],
}

impl Phases {
    fn start() -> Phases {
        Phases {
            last: Instant::now(),
            parts: [Duration::ZERO; 3],
        }
    }

    /// Add the time since the last call to phase `k` (0 encode, 1 transfer, 2 decode).
    fn lap(&mut self, k: usize) {
        let now = Instant::now();
        self.parts[k] += now - self.last;
        self.last = now;
    }
}

/// Who advances which spheres in a sample shared over ranks, and which pair loads
/// must travel for it: each rank integrates a contiguous range of spheres, from the
/// first sphere i of its [`owned_chunks`] of pairs (the pairs are sorted by i, so it
/// evaluates every pair (i, j) of its spheres i itself, but a few of its first sphere's)
/// and receives the loads of the other pairs of its spheres from the ranks that
/// evaluated them. Fixed between neighbour builds.
#[derive(Debug, Clone, Default)]
pub(crate) struct Ownership {
    /// The neighbour build, pair count and rank count it was made for.
    key: (u64, usize, usize),
    /// Each rank's spheres.
    spheres: Vec<Range<usize>>,
    /// Each rank's pairs ([`owned_chunks`]).
    pairs: Vec<Range<usize>>,
    /// The pairs this rank evaluates whose loads each rank needs (ascending).
    send: Vec<Vec<u32>>,
    /// The pairs each rank evaluates whose loads this rank needs (ascending).
    recv: Vec<Vec<u32>>,
    /// This rank's spheres that each rank's pairs read (ascending): its halo there.
    halo_out: Vec<Vec<u32>>,
    /// Each rank's spheres that this rank's pairs read (ascending): its halo here.
    halo_in: Vec<Vec<u32>>,
    /// Whether the other ranks' spheres are current here only in this rank's halo
    /// (after [`share_halo`]; all of them after [`share_motion`]).
    partial: bool,
    /// The pairs whose loads this rank keeps, in order: `loads.start..` those of its
    /// own spheres as i (its first sphere's from the previous rank among them) and its
    /// own pairs, then `others` (the pairs of its spheres as j before them, ascending).
    loads: Range<usize>,
    others: Vec<u32>,
    /// Where the loads of `send` and `recv` are here.
    send_at: Vec<Vec<u32>>,
    recv_at: Vec<Vec<u32>>,
    /// The adjacency of this rank's spheres, from its first, into its loads.
    adjacency: Adjacency,
}

impl Ownership {
    /// The ownership of a list of pairs `(i, j)` with chunk bounds `bounds` over `n`
    /// spheres, for this rank of `comm`, at neighbour build `build`; `None` to keep
    /// `old` when it was made for the same build.
    pub(crate) fn of(
        old: Option<Ownership>,
        comm: &dyn Comm,
        (i, j, bounds): (&[u32], &[u32], &[u32]),
        (n, adjacency): (usize, &Adjacency),
        build: u64,
    ) -> Ownership {
        let (me, size) = (comm.rank(), comm.size());
        let key = (build, i.len(), size);
        if let Some(o) = old.filter(|o| o.key == key) {
            return o;
        }
        let pairs = if bounds.is_empty() {
            vec![0..0; size]
        } else {
            pair_parts(bounds, size)
        };
        // Rank r's spheres start at the first i of its pairs (the pairs are sorted by i).
        let cut = |r: usize| match r {
            0 => 0,
            r if r >= size => n,
            r => i.get(pairs[r].start).map_or(n, |&s| s as usize).min(n),
        };
        let spheres: Vec<Range<usize>> =
            (0..size).map(|r| cut(r)..cut(r + 1).max(cut(r))).collect();
        let owner = |s: u32| {
            let s = s as usize;
            spheres.partition_point(|r| r.end <= s).min(size - 1)
        };
        let mut send = vec![Vec::new(); size];
        let mut recv = vec![Vec::new(); size];
        let mut halo_out = vec![Vec::new(); size];
        let mut halo_in = vec![Vec::new(); size];
        // This rank's pairs: what it sends and the halo it reads.
        for p in pairs[me].clone() {
            for (q, s) in [(owner(i[p]), i[p]), (owner(j[p]), j[p])] {
                if q != me {
                    if send[q].last() != Some(&(p as u32)) {
                        send[q].push(p as u32);
                    }
                    halo_in[q].push(s);
                }
            }
        }
        // The other ranks' pairs on this rank's spheres, found through their rows of
        // the adjacency (every pair of the others is not read: the build's cost per
        // rank falls with the rank count): what it receives and the halo it sends.
        let (first, end) = (spheres[me].start, spheres[me].end);
        let as_i = (adjacency.as_i_start[first] as usize..adjacency.as_i_start[end] as usize)
            .map(|p| (p, i[p]));
        let rows = adjacency.as_j_start[first] as usize..adjacency.as_j_start[end] as usize;
        let as_j = adjacency.as_j[rows]
            .iter()
            .map(|&p| (p as usize, j[p as usize]));
        for (p, s) in as_i.chain(as_j).filter(|(p, _)| !pairs[me].contains(p)) {
            let rank = pairs.partition_point(|r| r.end <= p);
            recv[rank].push(p as u32);
            halo_out[rank].push(s);
        }
        for list in (halo_out.iter_mut().chain(&mut halo_in)).chain(&mut recv) {
            list.sort_unstable();
            list.dedup();
        }
        // The loads kept here: from the first pair of the first own sphere as i to the
        // end of the own pairs, then the own spheres' pairs as j before that.
        let start = if first < n {
            adjacency.as_i_start[first] as usize
        } else {
            pairs[me].end
        };
        let loads = start.min(pairs[me].start)..pairs[me].end;
        let rows = adjacency.as_j_start[first] as usize..adjacency.as_j_start[end] as usize;
        let mut others: Vec<u32> = (adjacency.as_j[rows.clone()].iter())
            .copied()
            .filter(|&p| (p as usize) < loads.start)
            .collect();
        // Each pair is in one row (its j's): ascending across the rows, not repeated.
        others.sort_unstable();
        let slots = Slots {
            from: loads.start,
            run: loads.len(),
            others: &others,
        };
        let at = |p: u32| slots.at(p as usize) as u32;
        let send_at = send
            .iter()
            .map(|l| l.iter().map(|&p| at(p)).collect())
            .collect();
        let recv_at = recv
            .iter()
            .map(|l| l.iter().map(|&p| at(p)).collect())
            .collect();
        let base = adjacency.as_j_start[first];
        let own = Adjacency {
            as_i_start: (adjacency.as_i_start[first..=end].iter())
                .map(|&s| s - loads.start as u32)
                .collect(),
            as_j_start: (adjacency.as_j_start[first..=end].iter())
                .map(|&s| s - base)
                .collect(),
            as_j: adjacency.as_j[rows].iter().map(|&p| at(p)).collect(),
        };
        Ownership {
            key,
            spheres,
            pairs,
            send,
            recv,
            halo_out,
            halo_in,
            partial: false,
            loads,
            others,
            send_at,
            recv_at,
            adjacency: own,
        }
    }

    /// How many per-pair entries (loads, normals, distances) this rank keeps and the
    /// pair of the first ([`PairBuffers`]'s
    /// layout, `crate::contact`).
    pub(crate) fn load_layout(&self) -> (usize, usize) {
        (self.loads.len() + self.others.len(), self.loads.start)
    }

    /// The entries of this rank's own pairs ([`owned_chunks`]) in `kept`, a per-pair
    /// array in [`PairBuffers`]'s layout.
    fn own_pairs<'a, T>(&self, comm: &dyn Comm, kept: &'a [T]) -> &'a [T] {
        let mine = &self.pairs[comm.rank()];
        &kept[mine.start - self.loads.start..mine.end - self.loads.start]
    }

    /// Where the entries of the pairs this rank keeps are ([`PairBuffers`]'s layout).
    pub(crate) fn slots(&self) -> Slots<'_> {
        Slots {
            from: self.loads.start,
            run: self.loads.len(),
            others: &self.others,
        }
    }

    /// The adjacency of this rank's spheres (from its first) into its loads.
    pub(crate) fn adjacency(&self) -> &Adjacency {
        &self.adjacency
    }

    /// Whether spheres outside this rank's halo are out of date here ([`share_halo`]
    /// since the last [`share_motion`]).
    pub(crate) fn partial(&self) -> bool {
        self.partial
    }

    /// The spheres this rank integrates, `(first, end)`.
    pub(crate) fn own_spheres(&self, comm: &dyn Comm) -> (usize, usize) {
        let s = &self.spheres[comm.rank()];
        (s.start, s.end)
    }
}

/// Give this rank the loads of the other ranks' pairs that touch its spheres
/// ([`Ownership`]), one send-receive round per other rank, counted in [`traffic`].
pub(crate) fn share_cross(comm: &dyn Comm, own: &Ownership, load: &mut [PairLoad]) {
    let put = |load: &&mut [PairLoad], p: usize, out: &mut Vec<f64>| {
        out.extend(load[p].force.to_array());
        out.extend(load[p].moment.to_array());
    };
    let get = |load: &mut &mut [PairLoad], p: usize, v: &[f64]| {
        load[p] = PairLoad {
            force: DVec3::new(v[0], v[1], v[2]),
            moment: DVec3::new(v[3], v[4], v[5]),
        };
    };
    let lists = (&own.send_at[..], &own.recv_at[..]);
    let received = cross_values(comm, lists, 6, (load, put, get));
    LOADS.fetch_add(received as u64, Ordering::Relaxed);
}

/// Give this rank the normals and distances of the other ranks' pairs that touch its
/// spheres ([`Ownership`]) for which `wanted` holds (the same on every rank): the
/// bridges a fusion count on its spheres reads (every one in a recount, those near new
/// bridges in a formation step), one send-receive round per other rank.
pub(crate) fn share_cross_geometry(
    comm: &dyn Comm,
    own: &Ownership,
    wanted: Option<&dyn Fn(u32) -> bool>,
    geometry: (&mut [DVec3], &mut [f64]),
) {
    type Geometry<'a> = (&'a mut [DVec3], &'a mut [f64]);
    let put = |(normal, dist): &Geometry, p: usize, out: &mut Vec<f64>| {
        out.extend(normal[p].to_array());
        out.push(dist[p]);
    };
    let get = |(normal, dist): &mut Geometry, p: usize, v: &[f64]| {
        (normal[p], dist[p]) = (DVec3::new(v[0], v[1], v[2]), v[3]);
    };
    let data = (geometry, put, get);
    let Some(wanted) = wanted else {
        cross_values(comm, (&own.send_at, &own.recv_at), 4, data);
        return;
    };
    let pick = |pairs: &[Vec<u32>], at: &[Vec<u32>]| -> Vec<Vec<u32>> {
        let each = pairs.iter().zip(at);
        each.map(|(pairs, at)| {
            let both = pairs.iter().zip(at);
            both.filter(|&(&p, _)| wanted(p)).map(|(_, &a)| a).collect()
        })
        .collect()
    };
    let send = pick(&own.send, &own.send_at);
    let recv = pick(&own.recv, &own.recv_at);
    cross_values(comm, (&send, &recv), 4, data);
}

/// One send-receive round per other rank: the `width` values `put` writes from `data`
/// for each pair this rank evaluates that the other's spheres need, read back into
/// `data` by `get` for each pair it receives ([`Ownership`]'s lists `send`, `recv`, as
/// the places in `data` of those pairs), counted in [`traffic`]; returns the pairs
/// received. A pair whose values are all zero bits (a
/// listed pair carrying no force) does not travel: each run of 64 pairs is preceded by
/// a mask of those that do, and `get` reads zeros for the others (the same bits).
fn cross_values<T>(
    comm: &dyn Comm,
    (send_at, recv_at): (&[Vec<u32>], &[Vec<u32>]),
    width: usize,
    (mut data, put, get): (
        T,
        impl Fn(&T, usize, &mut Vec<f64>),
        impl Fn(&mut T, usize, &[f64]),
    ),
) -> usize {
    let (me, size) = (comm.rank(), comm.size());
    let mut scratch = SCRATCH.lock().unwrap_or_else(|p| p.into_inner());
    let Scratch { send, recv, .. } = &mut *scratch;
    let zeros = vec![0.0; width];
    let mut clock = Phases::start();
    let (mut sent, mut received) = (0, 0);
    for k in 1..size {
        let (to, from) = ((me + k) % size, (me + size - k) % size);
        send.clear();
        for run in send_at[to].chunks(64) {
            let at = send.len();
            send.push(0.0);
            let mut mask = 0u64;
            for (b, &p) in run.iter().enumerate() {
                let start = send.len();
                put(&data, p as usize, send);
                if send[start..].iter().all(|v| v.to_bits() == 0) {
                    send.truncate(start);
                } else {
                    mask |= 1 << b;
                }
            }
            send[at] = f64::from_bits(mask);
        }
        // One value more than the pairs': no message is empty.
        send.push(0.0);
        let list = &recv_at[from];
        recv.resize(list.len().div_ceil(64) + list.len() * width + 1, 0.0);
        clock.lap(0);
        comm.send_receive(to, send, from, recv);
        clock.lap(1);
        let mut at = 0;
        for run in list.chunks(64) {
            let mask = recv[at].to_bits();
            at += 1;
            for (b, &p) in run.iter().enumerate() {
                if mask & (1 << b) != 0 {
                    get(&mut data, p as usize, &recv[at..at + width]);
                    at += width;
                } else {
                    get(&mut data, p as usize, &zeros);
                }
            }
        }
        sent += send.len() * 8;
        received += list.len();
        clock.lap(2);
    }
    count_parts(sent, clock.parts);
    received
}

/// Give every rank every rank's integrated spheres ([`Ownership`]) in place: each of
/// `motion` (positions, velocities, angular velocities; the resultant forces, read
/// whole only between calls). Needed before anything reads the spheres outside
/// the halo: a neighbour rebuild, `Simulation::complete`.
pub(crate) fn share_motion(comm: &dyn Comm, own: &mut Ownership, motion: Vec<&mut [DVec3]>) {
    for v in motion {
        share_parts(comm, vec3_f64s(v), &own.spheres, 3);
    }
    own.partial = false;
}

/// Every sphere's vector from `mine`, this rank's spheres' ([`Ownership`]), in sphere
/// order: the reference positions of the last neighbour build, for a snapshot or a
/// sample going on alone.
pub(crate) fn gather_spheres(comm: &dyn Comm, own: &Ownership, mine: &[DVec3]) -> Vec<DVec3> {
    gather_whole(comm, &own.spheres, (mine, DVec3::ZERO), vec3_f64s, 3)
}

/// Give each rank the integrated positions, velocities and angular velocities
/// (`motion`) of the other ranks' spheres that its pairs read ([`Ownership`]'s halo),
/// one send-receive round per other rank, with the two largest squared displacements
/// `top` of each; returns the two largest over all ranks. The spheres outside the halo
/// are left as they were (stale until the next [`share_motion`]).
pub(crate) fn share_halo(
    comm: &dyn Comm,
    own: &mut Ownership,
    [pos, vel, angvel]: [&mut [DVec3]; 3],
    top: [f64; 2],
) -> [f64; 2] {
    let (me, size) = (comm.rank(), comm.size());
    let mut scratch = SCRATCH.lock().unwrap_or_else(|p| p.into_inner());
    let Scratch {
        send: out,
        recv: back,
        ..
    } = &mut *scratch;
    let mut clock = Phases::start();
    let (mut sent, mut largest) = (0, top);
    for k in 1..size {
        let (to, from) = ((me + k) % size, (me + size - k) % size);
        out.clear();
        for &s in &own.halo_out[to] {
            let s = s as usize;
            for v in [pos[s], vel[s], angvel[s]] {
                out.extend(v.to_array());
            }
        }
        out.extend(top);
        back.resize(own.halo_in[from].len() * 9 + 2, 0.0);
        clock.lap(0);
        comm.send_receive(to, out, from, back);
        clock.lap(1);
        let (spheres, theirs) = back.split_at(back.len() - 2);
        for (&s, v) in own.halo_in[from].iter().zip(spheres.chunks_exact(9)) {
            let s = s as usize;
            pos[s] = DVec3::new(v[0], v[1], v[2]);
            vel[s] = DVec3::new(v[3], v[4], v[5]);
            angvel[s] = DVec3::new(v[6], v[7], v[8]);
        }
        for &d in theirs {
            largest = crate::integrator::largest_two(largest, d);
        }
        sent += out.len() * 8;
        HALO.fetch_add(own.halo_in[from].len() as u64, Ordering::Relaxed);
        clock.lap(2);
    }
    own.partial = true;
    count_parts(sent, clock.parts);
    largest
}

/// Every rank's lengths `(spheres, pairs)` (of its own spheres' resultants and its own
/// pairs' forces) in one buffer, counted in [`traffic`]: [`Lengths`] reads each kind
/// in rank order, one process's order, as the ranks' spheres and pairs are contiguous
/// and ascending.
pub(crate) fn gather_lengths(
    comm: &dyn Comm,
    spheres: impl Iterator<Item = f64>,
    pairs: impl Iterator<Item = f64>,
) -> Lengths {
    let t0 = Instant::now();
    let mut out = Wire(vec![0; 8]);
    for v in spheres {
        out.f64(v);
    }
    let k = (out.0.len() / 8 - 1) as u64;
    out.0[..8].copy_from_slice(&k.to_le_bytes());
    for v in pairs {
        out.f64(v);
    }
    let t1 = Instant::now();
    let mut lengths = Lengths::default();
    comm.all_gather_into(&out.0, None, &mut lengths.all, &mut lengths.at);
    let t2 = Instant::now();
    count(out.0.len(), (t0, t1, t2, t2));
    lengths
}

/// Every rank's lengths as [`gather_lengths`] gathered them: each rank's sphere count
/// (u64), its spheres' lengths, then its pairs' (f64).
#[derive(Default)]
pub(crate) struct Lengths {
    all: Vec<u8>,
    at: Vec<Range<usize>>,
}

impl Lengths {
    /// The spheres' lengths, in rank order.
    pub(crate) fn spheres(&self) -> impl Iterator<Item = f64> + '_ {
        self.parts()
            .flat_map(|(s, _)| s.chunks_exact(8).map(f64_of))
    }

    /// The pairs' lengths, in rank order.
    pub(crate) fn pairs(&self) -> impl Iterator<Item = f64> + '_ {
        self.parts()
            .flat_map(|(_, p)| p.chunks_exact(8).map(f64_of))
    }

    /// Each rank's bytes of sphere lengths and of pair lengths.
    fn parts(&self) -> impl Iterator<Item = (&[u8], &[u8])> + '_ {
        self.at.iter().map(|r| {
            let (k, rest) = self.all[r.clone()].split_at(8);
            let k = u64::from_le_bytes(k.try_into().expect("8 bytes")) as usize;
            rest.split_at(8 * k)
        })
    }
}

/// The f64 of 8 little-endian bytes.
fn f64_of(b: &[u8]) -> f64 {
    f64::from_le_bytes(b.try_into().expect("8 bytes"))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A rank of `size` that only says who it is (no exchange).
    struct Place(usize, usize);

    impl Comm for Place {
        fn rank(&self) -> usize {
            self.0
        }
        fn size(&self) -> usize {
            self.1
        }
        fn all_gather_into(
            &self,
            _: &[u8],
            _: Option<&[usize]>,
            _: &mut Vec<u8>,
            _: &mut Vec<Range<usize>>,
        ) {
            unreachable!("Ownership::of exchanges nothing")
        }
        fn all_gather_parts(&self, _: &mut [f64], _: &[Range<usize>]) {
            unreachable!("Ownership::of exchanges nothing")
        }
        fn send_receive(&self, _: usize, _: &[f64], _: usize, _: &mut [f64]) {
            unreachable!("Ownership::of exchanges nothing")
        }
    }

    #[test]
    fn each_rank_gets_every_load_of_its_spheres_and_every_sphere_of_its_pairs() {
        // 5,000 spheres, each paired with a few later ones (i < j, sorted by i), in
        // chunks of 1,024 pairs.
        let n = 5000u32;
        let (mut i, mut j) = (Vec::new(), Vec::new());
        for a in 0..n {
            for d in [1, 7, 1500] {
                if a + d < n && (a * 31 + d) % 3 != 0 {
                    i.push(a);
                    j.push(a + d);
                }
            }
        }
        let bounds = crate::par::fixed_bounds(i.len());
        let list = crate::neighbours::Pairs {
            i: i.clone(),
            j: j.clone(),
            ..Default::default()
        };
        let adjacency = Adjacency::build(n as usize, &list);
        for size in 1..=4 {
            let spheres = (n as usize, &adjacency);
            let own: Vec<Ownership> = (0..size)
                .map(|r| Ownership::of(None, &Place(r, size), (&i, &j, &bounds), spheres, 1))
                .collect();
            // The spheres are cut once, in order, where each rank's pairs start.
            let spheres = &own[0].spheres;
            assert_eq!(spheres[0].start, 0);
            assert_eq!(spheres[size - 1].end, n as usize);
            assert!(spheres.windows(2).all(|w| w[0].end == w[1].start));
            let pairs = pair_parts(&bounds, size);
            for r in 1..size {
                assert_eq!(spheres[r].start, i[pairs[r].start] as usize);
            }
            for r in 0..size {
                // r evaluates the pairs (i, j) of its spheres i, but a few of its first's.
                for p in (0..i.len()).filter(|&p| spheres[r].contains(&(i[p] as usize))) {
                    let first = i[p] as usize == spheres[r].start;
                    assert!(pairs[r].contains(&p) || first && r > 0 && pairs[r - 1].contains(&p));
                }
                // What r receives from q is what q sends to r.
                for q in (0..size).filter(|&q| q != r) {
                    assert_eq!(own[r].recv[q], own[q].send[r], "size {size}, {q} → {r}");
                    assert_eq!(
                        own[r].halo_in[q], own[q].halo_out[r],
                        "size {size}, {q} → {r}"
                    );
                    assert!(
                        own[r].halo_in[q]
                            .iter()
                            .all(|&s| spheres[q].contains(&(s as usize)))
                    );
                }
                // Every sphere the pairs of r read is r's own or in its halo.
                for p in pairs[r].clone() {
                    for s in [i[p], j[p]] {
                        let q = spheres
                            .iter()
                            .position(|x| x.contains(&(s as usize)))
                            .unwrap();
                        let seen = q == r || own[r].halo_in[q].binary_search(&s).is_ok();
                        assert!(
                            seen,
                            "size {size}: sphere {s} of pair {p} missing on rank {r}"
                        );
                    }
                }
                // Every pair on a sphere of r is evaluated by r or received by it.
                for p in 0..i.len() {
                    let mine = |s: u32| spheres[r].contains(&(s as usize));
                    if mine(i[p]) || mine(j[p]) {
                        let here = pairs[r].contains(&p)
                            || own[r]
                                .recv
                                .iter()
                                .any(|l| l.binary_search(&(p as u32)).is_ok());
                        assert!(here, "size {size}: pair {p} missing on rank {r}");
                    }
                }
                // The loads r keeps: its own pairs' where the contact pass writes them,
                // and its spheres' adjacency into them lists the same pairs in order.
                let o = &own[r];
                let pair_at = |k: u32| match (k as usize).checked_sub(o.loads.len()) {
                    None => o.loads.start + k as usize,
                    Some(x) => o.others[x] as usize,
                };
                assert!(o.loads.start <= pairs[r].start && o.loads.end == pairs[r].end);
                // Every pair it evaluates or on its spheres has an entry here (`slots`).
                for p in 0..i.len() {
                    let mine = |s: u32| spheres[r].contains(&(s as usize));
                    if mine(i[p]) || mine(j[p]) || pairs[r].contains(&p) {
                        let back = pair_at(o.slots().at(p) as u32);
                        assert_eq!(back, p, "size {size}: entry of pair {p} on rank {r}");
                    }
                }
                for (q, list) in o.recv.iter().enumerate() {
                    let back: Vec<usize> = o.recv_at[q].iter().map(|&k| pair_at(k)).collect();
                    let want: Vec<usize> = list.iter().map(|&p| p as usize).collect();
                    assert_eq!(back, want, "size {size}: loads {q} → {r}");
                }
                for (q, list) in o.send.iter().enumerate() {
                    let back: Vec<usize> = o.send_at[q].iter().map(|&k| pair_at(k)).collect();
                    let want: Vec<usize> = list.iter().map(|&p| p as usize).collect();
                    assert_eq!(back, want, "size {size}: loads {r} → {q}");
                }
                let first = spheres[r].start;
                for s in spheres[r].clone() {
                    let (a, k) = (&adjacency, s - first);
                    let rows = |st: &[u32], x: usize| st[x] as usize..st[x + 1] as usize;
                    let as_j: Vec<usize> = o.adjacency.as_j[rows(&o.adjacency.as_j_start, k)]
                        .iter()
                        .map(|&q| pair_at(q))
                        .collect();
                    let want: Vec<usize> = a.as_j[rows(&a.as_j_start, s)]
                        .iter()
                        .map(|&p| p as usize)
                        .collect();
                    assert_eq!(as_j, want, "size {size}: sphere {s} as j on rank {r}");
                    let as_i = rows(&o.adjacency.as_i_start, k);
                    let want = rows(&a.as_i_start, s);
                    assert_eq!(
                        (as_i.start + o.loads.start)..(as_i.end + o.loads.start),
                        want,
                        "size {size}: sphere {s} as i on rank {r}"
                    );
                }
            }
        }
    }

    #[test]
    fn owned_chunks_cover_the_chunks_once_in_order_by_pairs() {
        // Chunks of 0, 1000, 10, 1000 and 990 pairs.
        let bounds = [0, 0, 1000, 1010, 2010, 3000];
        for size in 1..=7 {
            let ranges: Vec<_> = (0..size).map(|r| owned_chunks(&bounds, r, size)).collect();
            assert_eq!(ranges[0].start, 0);
            assert_eq!(ranges[size - 1].end, 5);
            assert!(ranges.windows(2).all(|w| w[0].end == w[1].start));
        }
        // Two ranks: rank 1 starts at the first chunk starting at or after 1,500 pairs.
        assert_eq!(owned_chunks(&bounds, 0, 2), 0..4);
        assert_eq!(owned_chunks(&bounds, 1, 2), 4..5);
        // Three ranks: cuts at 1,000 and 2,000 pairs.
        assert_eq!(owned_chunks(&bounds, 1, 3), 2..4);
        // No pairs: rank 0 owns every (empty) chunk.
        assert_eq!(owned_chunks(&[0], 0, 3), 0..0);
    }

    /// Messages in flight between threads, in order, by (from, to).
    type Mailboxes = std::collections::HashMap<(usize, usize), Vec<Vec<f64>>>;

    /// `size` ranks as threads of this process, exchanging through shared memory.
    struct Threads {
        size: usize,
        barrier: std::sync::Barrier,
        posted: Mutex<Vec<Vec<u8>>>,
        /// Messages in flight, by (from, to).
        mail: Mutex<Mailboxes>,
        arrived: std::sync::Condvar,
    }

    /// One rank of [`Threads`].
    struct Thread<'a>(usize, &'a Threads);

    impl Comm for Thread<'_> {
        fn rank(&self) -> usize {
            self.0
        }
        fn size(&self) -> usize {
            self.1.size
        }
        fn all_gather_into(
            &self,
            mine: &[u8],
            _: Option<&[usize]>,
            all: &mut Vec<u8>,
            at: &mut Vec<Range<usize>>,
        ) {
            let hub = self.1;
            hub.posted.lock().unwrap()[self.0] = mine.to_vec();
            hub.barrier.wait();
            all.clear();
            at.clear();
            for v in hub.posted.lock().unwrap().iter() {
                at.push(all.len()..all.len() + v.len());
                all.extend_from_slice(v);
            }
            hub.barrier.wait();
        }
        fn all_gather_parts(&self, data: &mut [f64], parts: &[Range<usize>]) {
            let mine: Vec<u8> = (data[parts[self.0].clone()].iter())
                .flat_map(|v| v.to_le_bytes())
                .collect();
            let (mut all, mut at) = (Vec::new(), Vec::new());
            self.all_gather_into(&mine, None, &mut all, &mut at);
            for (part, r) in parts.iter().zip(at) {
                let values = all[r].chunks_exact(8).map(f64_of);
                data[part.clone()]
                    .iter_mut()
                    .zip(values)
                    .for_each(|(d, v)| *d = v);
            }
        }
        fn send_receive(&self, to: usize, send: &[f64], from: usize, recv: &mut [f64]) {
            let hub = self.1;
            let mut mail = hub.mail.lock().unwrap();
            mail.entry((self.0, to)).or_default().push(send.to_vec());
            hub.arrived.notify_all();
            let got = loop {
                match mail.get_mut(&(from, self.0)).filter(|q| !q.is_empty()) {
                    Some(q) => break q.remove(0),
                    None => mail = hub.arrived.wait(mail).unwrap(),
                }
            };
            recv[..got.len()].copy_from_slice(&got);
        }
    }

    /// What `f` returns on each of `size` ranks run as threads, in rank order.
    fn on_ranks<T: Send>(size: usize, f: impl Fn(&dyn Comm) -> T + Sync) -> Vec<T> {
        let hub = Threads {
            size,
            barrier: std::sync::Barrier::new(size),
            posted: Mutex::new(vec![Vec::new(); size]),
            mail: Mutex::new(Default::default()),
            arrived: std::sync::Condvar::new(),
        };
        std::thread::scope(|s| {
            let ranks: Vec<_> = (0..size)
                .map(|r| {
                    let (hub, f) = (&hub, &f);
                    s.spawn(move || f(&Thread(r, hub)))
                })
                .collect();
            ranks.into_iter().map(|h| h.join().unwrap()).collect()
        })
    }

    #[test]
    fn fusion_numbers_follow_their_pairs_to_any_rank_and_gather_whole() {
        // An old list of 3,000 pairs in chunks of 100 and a new one of 3,500 in chunks
        // of 250: each new pair is an old one (in another place) or new (u32::MAX).
        let old_bounds: Vec<u32> = (0..=30).map(|c| c * 100).collect();
        let new_bounds: Vec<u32> = (0..=14).map(|c| c * 250).collect();
        let origin: Vec<u32> = (0..3500u32)
            .map(|p| {
                if p % 7 == 3 {
                    u32::MAX
                } else {
                    (p * 1031) % 3000
                }
            })
            .collect();
        let fusion: Vec<u32> = (0..3000).map(|p| p % 5).collect();
        let factor: Vec<f64> = fusion.iter().map(|&m| 1.0 / (1.0 + f64::from(m))).collect();
        let want = |o: u32| match o {
            u32::MAX => (0, 1.0),
            o => (fusion[o as usize], factor[o as usize]),
        };
        let want: Vec<(u32, f64)> = origin.iter().map(|&o| want(o)).collect();
        for size in 1..=4 {
            // Each rank holds its own old pairs (a run), or every one (a restore).
            for whole in [false, true] {
                let parts = on_ranks(size, |c| {
                    let held = match whole {
                        true => 0..3000,
                        false => owned_pairs(Some(c), &old_bounds),
                    };
                    let kept = (&fusion[held.clone()], &factor[held.clone()], held);
                    let (m, f) = carry_fusion(c, kept, &origin, &new_bounds);
                    let mine = owned_pairs(Some(c), &new_bounds);
                    assert_eq!((m.len(), f.len()), (mine.len(), mine.len()));
                    // Gathered back whole from every rank's new pairs.
                    let every = gather_fusion(c, &new_bounds, (&m, &f, mine));
                    (m.into_iter().zip(f).collect::<Vec<_>>(), every)
                });
                let carried: Vec<(u32, f64)> = parts.iter().flat_map(|p| p.0.clone()).collect();
                assert_eq!(carried, want, "{size} ranks, whole {whole}");
                for (_, (m, f)) in &parts {
                    let every: Vec<(u32, f64)> = m.iter().copied().zip(f.iter().copied()).collect();
                    assert_eq!(every, want, "gathered on {size} ranks");
                }
            }
        }
        // More ranks than chunks: some hold nothing, some get nothing.
        let few = [0, 2000, 3000];
        let carried = on_ranks(4, |c| {
            let held = owned_pairs(Some(c), &few);
            let kept = (&fusion[held.clone()], &factor[held.clone()], held);
            carry_fusion(c, kept, &origin[..2000], &few[..2])
        });
        let m: Vec<u32> = carried.iter().flat_map(|(m, _)| m.clone()).collect();
        assert_eq!(m, want[..2000].iter().map(|w| w.0).collect::<Vec<_>>());
    }

    #[test]
    fn loads_and_vectors_are_shared_as_their_f64_in_order() {
        let mut loads = [PairLoad {
            force: DVec3::new(-0.0, 1e-310, 3.0),
            moment: DVec3::new(f64::INFINITY, 5.0, -6.0),
        }; 2];
        loads[1].moment.z = 7.0;
        let bits: Vec<u64> = load_f64s(&mut loads).iter().map(|x| x.to_bits()).collect();
        let want = [
            -0.0,
            1e-310,
            3.0,
            f64::INFINITY,
            5.0,
            -6.0,
            -0.0,
            1e-310,
            3.0,
            f64::INFINITY,
            5.0,
            7.0,
        ];
        assert_eq!(bits, want.map(f64::to_bits));
        let mut v = [DVec3::new(1.0, 2.0, 3.0), DVec3::new(4.0, 5.0, 6.0)];
        vec3_f64s(&mut v)[4] = -5.0;
        assert_eq!(v[1], DVec3::new(4.0, -5.0, 6.0));
    }
}
