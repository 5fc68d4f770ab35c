//! [`MpiEvaluator`]: an evaluator over the ranks of an MPI job.

use std::sync::Mutex;
use std::time::{Duration, Instant};

use ares_evo::{Evaluator, ParallelEvaluator};
use mpi::collective::SystemOperation;
use mpi::topology::SimpleCommunicator;
use mpi::traits::{Communicator, CommunicatorCollectives, Destination, Source};
use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::agreement::{VERSION_BYTES, version_of, version_record};
use crate::wire::{decode, encode};
use crate::{MpiError, Traffic, chunk};

/// Tag of a worker's message to the coordinator: the results of a chunk it computed.
const RESULTS: i32 = 1;
/// Tag of the coordinator's answer to a request: a chunk `[start, end)` of unit indices;
/// empty: no more.
const CHUNK: i32 = 2;
/// Tag of a worker's request for a chunk. A worker asks for its next chunk before it computes
/// the one it holds, so that the answer is there when it is done.
const REQUEST: i32 = 4;
/// Tag of the coordinator's last message of a map to each worker: every result, in order.
const ALL: i32 = 3;
/// How long a waiting rank sleeps between polls for a message: short beside a robot trial
/// (about a millisecond and more), long enough not to steal a core from evaluation threads
/// (MPI's blocking calls spin, which on a shared or oversubscribed node takes a core from
/// the ranks still computing).
const POLL: Duration = Duration::from_micros(50);

/// Spreads units of work over the ranks of `MPI_COMM_WORLD`, each rank on its own rayon
/// threads; results come back in order, bit for bit those of one process (see the crate
/// documentation for the protocol).
///
/// Every rank must call [`Evaluator::map`] with the same items in the same order (SPMD). MPI
/// must have been initialised by the caller; only the thread that calls `map` talks to MPI.
#[derive(Debug)]
pub struct MpiEvaluator {
    local: ParallelEvaluator,
    rank: usize,
    threads: Vec<usize>,
    traffic: Mutex<Traffic>,
}

/// The coordinator's book-keeping of one map: the next unit to hand out and the results in.
struct Book<R> {
    next: usize,
    results: Vec<Option<R>>,
}

/// What serving the workers of one map came to.
#[derive(Default)]
struct Serving {
    /// Workers told that no unit is left.
    done: usize,
    /// Units whose results came from workers.
    received: usize,
    messages: u64,
    bytes: u64,
}

impl MpiEvaluator {
    /// An evaluator on `threads` local threads on every rank (0: one per CPU), after checking
    /// that every rank runs ares `version`. Collective: every rank calls it.
    ///
    /// # Errors
    ///
    /// [`MpiError::Version`] on every rank if any rank runs another version;
    /// [`MpiError::Threads`] if the local pool cannot start.
    pub fn new(threads: usize, version: &str) -> Result<Self, MpiError> {
        let local =
            ParallelEvaluator::new(threads).map_err(|e| MpiError::Threads(e.to_string()))?;
        let world = SimpleCommunicator::world();
        let size = world.size() as usize;
        let mut mine = [0u8; VERSION_BYTES + 8];
        mine[..VERSION_BYTES].copy_from_slice(&version_record(version));
        mine[VERSION_BYTES..].copy_from_slice(&(local.workers() as u64).to_le_bytes());
        let mut all = vec![0u8; mine.len() * size];
        world.all_gather_into(&mine[..], &mut all[..]);
        let records: Vec<&[u8]> = all.chunks(mine.len()).collect();
        let coordinator = version_of(&records[0][..VERSION_BYTES]);
        let ranks: Vec<(usize, String)> = records
            .iter()
            .enumerate()
            .map(|(r, rec)| (r, version_of(&rec[..VERSION_BYTES])))
            .filter(|(_, v)| *v != coordinator)
            .collect();
        if !ranks.is_empty() {
            return Err(MpiError::Version { coordinator, ranks });
        }
        let threads = records
            .iter()
            .map(|rec| {
                let mut n = [0u8; 8];
                n.copy_from_slice(&rec[VERSION_BYTES..]);
                u64::from_le_bytes(n) as usize
            })
            .collect();
        Ok(Self {
            local,
            rank: world.rank() as usize,
            threads,
            traffic: Mutex::new(Traffic::default()),
        })
    }

    /// This process's rank (0: the coordinator).
    pub fn rank(&self) -> usize {
        self.rank
    }

    /// The number of ranks.
    pub fn ranks(&self) -> usize {
        self.threads.len()
    }

    /// Whether this rank is the coordinator, the one that writes files and reports.
    pub fn is_coordinator(&self) -> bool {
        self.rank == 0
    }

    /// Checks that every rank holds the same inputs, by their [`digest`](crate::digest)s.
    /// Collective: every rank calls it, and every rank gets the same verdict.
    ///
    /// # Errors
    ///
    /// [`MpiError::Inputs`] naming `what` and the ranks whose digest differs from rank 0's.
    pub fn agree(&self, what: &str, digest: u64) -> Result<(), MpiError> {
        let world = SimpleCommunicator::world();
        let mut all = vec![0u64; self.ranks()];
        world.all_gather_into(&digest, &mut all[..]);
        let ranks: Vec<usize> = (1..all.len()).filter(|&r| all[r] != all[0]).collect();
        if ranks.is_empty() {
            Ok(())
        } else {
            Err(MpiError::Inputs {
                what: what.into(),
                ranks,
            })
        }
    }

    /// This rank's traffic so far.
    pub fn traffic(&self) -> Traffic {
        self.lock_traffic().clone()
    }

    fn lock_traffic(&self) -> std::sync::MutexGuard<'_, Traffic> {
        self.traffic.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// The coordinator's part of a map, on one thread: answer every waiting worker, compute a
    /// chunk of one unit per own thread, and again, until no unit is left; then wait for the
    /// workers' last results and broadcast them all. Serving between small chunks of its own
    /// keeps a worker's wait for its next chunk under one unit's time, with no serving thread
    /// that wakes on a timer beside the evaluation threads (on a rank bound to a core, such a
    /// thread's tens of thousands of wake-ups a second cost the computing ones their core).
    fn coordinate<T, R>(&self, items: &[T], f: &(dyn Fn(usize, &T) -> R + Sync)) -> Vec<R>
    where
        T: Sync,
        R: Send + Serialize + DeserializeOwned,
    {
        let n = items.len();
        let mut book = Book {
            next: 0,
            results: (0..n).map(|_| None).collect(),
        };
        let total: usize = self.threads.iter().sum();
        let own = self.threads[0].max(1);
        let mut serving = Serving::default();
        let mut computing = Duration::ZERO;
        let mut own_units = 0;
        loop {
            self.answer_waiting(&mut book, total, &mut serving);
            let (start, end) = (book.next, (book.next + own).min(n));
            if start == end {
                break;
            }
            book.next = end;
            let clock = Instant::now();
            let values = self.local.map(&items[start..end], &|j, t| f(start + j, t));
            computing += clock.elapsed();
            for (k, v) in values.into_iter().enumerate() {
                book.results[start + k] = Some(v);
            }
            own_units += end - start;
        }
        // Every worker told that no unit is left, and every unit's result in.
        while serving.done < self.ranks() - 1 || own_units + serving.received < n {
            if !self.answer_waiting(&mut book, total, &mut serving) {
                std::thread::sleep(POLL);
            }
        }
        let results: Vec<R> = book
            .results
            .into_iter()
            .map(|r| r.unwrap_or_else(|| crate::wire::die("a unit's result went missing")))
            .collect();
        let all = encode(&results);
        let world = SimpleCommunicator::world();
        for r in 1..self.ranks() {
            world.process_at_rank(r as i32).send_with_tag(&all[..], ALL);
        }
        let mut t = self.lock_traffic();
        t.messages += serving.messages;
        t.bytes += serving.bytes;
        t.broadcast_bytes += all.len() as u64 * (self.ranks() as u64 - 1);
        t.computing += computing;
        results
    }

    /// Takes in every worker's waiting results and answers every waiting request with the
    /// worker's next chunk (an empty one when no unit is left). Whether anything was waiting.
    fn answer_waiting<R>(&self, book: &mut Book<R>, total: usize, serving: &mut Serving) -> bool
    where
        R: Send + Serialize + DeserializeOwned,
    {
        let world = SimpleCommunicator::world();
        let mut answered = false;
        while let Some(status) = world.any_process().immediate_probe_with_tag(RESULTS) {
            answered = true;
            let from = status.source_rank();
            let (message, _) = world
                .process_at_rank(from)
                .receive_vec_with_tag::<u8>(RESULTS);
            let (start, values): (u64, Vec<R>) = decode(&message);
            for (k, v) in values.into_iter().enumerate() {
                if book.results[start as usize + k].replace(v).is_none() {
                    serving.received += 1;
                }
            }
            serving.messages += 1;
            serving.bytes += message.len() as u64;
        }
        while let Some(status) = world.any_process().immediate_probe_with_tag(REQUEST) {
            answered = true;
            let from = status.source_rank();
            let mut nothing = [0u8; 1];
            world
                .process_at_rank(from)
                .receive_into_with_tag(&mut nothing[..], REQUEST);
            let n = book.results.len();
            let c = chunk(n - book.next, self.threads[from as usize], total);
            let chunk_of = [book.next as u64, (book.next + c) as u64];
            book.next += c;
            if c == 0 {
                serving.done += 1;
            }
            world
                .process_at_rank(from)
                .send_with_tag(&chunk_of[..], CHUNK);
            serving.messages += 2;
            serving.bytes += 17;
        }
        answered
    }

    /// A worker's part of a map: ask, compute, send back, until told to stop; then receive
    /// every result from the coordinator.
    fn work<T, R>(&self, items: &[T], f: &(dyn Fn(usize, &T) -> R + Sync)) -> Vec<R>
    where
        T: Sync,
        R: Send + Serialize + DeserializeOwned,
    {
        let world = SimpleCommunicator::world();
        let coordinator = world.process_at_rank(0);
        let (mut messages, mut bytes) = (0u64, 0u64);
        let mut computing = Duration::ZERO;
        let ask = |messages: &mut u64| {
            coordinator.send_with_tag(&[0u8][..], REQUEST);
            *messages += 1;
        };
        let answer = |messages: &mut u64| {
            wait_for(&coordinator, CHUNK);
            let mut range = [0u64; 2];
            coordinator.receive_into_with_tag(&mut range[..], CHUNK);
            *messages += 1;
            range.map(|x| x as usize)
        };
        ask(&mut messages);
        let mut held = answer(&mut messages);
        while held[0] < held[1] {
            // Ask for the next chunk first: its answer comes while this one is computed.
            ask(&mut messages);
            let [start, end] = held;
            let clock = Instant::now();
            let values = self.local.map(&items[start..end], &|j, t| f(start + j, t));
            computing += clock.elapsed();
            let message = encode(&(start as u64, values));
            coordinator.send_with_tag(&message[..], RESULTS);
            messages += 1;
            bytes += message.len() as u64 + 17;
            held = answer(&mut messages);
        }
        wait_for(&coordinator, ALL);
        let (received, _) = coordinator.receive_vec_with_tag::<u8>(ALL);
        let results: Vec<R> = decode(&received);
        if results.len() != items.len() {
            crate::wire::die("the coordinator's results do not match this rank's work");
        }
        let mut t = self.lock_traffic();
        t.messages += messages;
        t.bytes += bytes;
        t.broadcast_bytes += received.len() as u64;
        t.computing += computing;
        results
    }
}

/// How long a waiting worker keeps polling without sleeping: a chunk's reply comes within
/// microseconds, and sleeping through it (a sleep lasts 60 us or more) left the worker idle
/// between chunks; a longer wait (the coordinator's serial part) sleeps.
const SPIN: Duration = Duration::from_micros(500);

/// Waits until a message tagged `tag` from `source` is there: polling at first, then sleeping
/// between polls (instead of MPI's spinning wait, which would keep a core busy throughout).
fn wait_for(source: &mpi::topology::Process<'_>, tag: i32) {
    let start = Instant::now();
    while source.immediate_probe_with_tag(tag).is_none() {
        if start.elapsed() < SPIN {
            std::hint::spin_loop();
        } else {
            std::thread::sleep(POLL);
        }
    }
}

impl Evaluator for MpiEvaluator {
    fn map<T, R>(&self, items: &[T], f: &(dyn Fn(usize, &T) -> R + Sync)) -> Vec<R>
    where
        T: Sync,
        R: Send + Serialize + DeserializeOwned,
    {
        if self.ranks() == 1 || items.is_empty() {
            return self.local.map(items, f);
        }
        let clock = Instant::now();
        let results = if self.is_coordinator() {
            self.coordinate(items, f)
        } else {
            self.work(items, f)
        };
        let mut t = self.lock_traffic();
        t.maps += 1;
        t.in_map += clock.elapsed();
        results
    }

    fn workers(&self) -> usize {
        self.threads.iter().sum()
    }

    fn total(&self, local: u64) -> u64 {
        let mut total = 0u64;
        SimpleCommunicator::world().all_reduce_into(&local, &mut total, SystemOperation::sum());
        total
    }
}
