//! [`chunk`]: how many units the coordinator hands out at a time.

/// The size of the next chunk for a rank of `threads` threads, when `remaining` units are left
/// and the job has `total_threads` threads in all: guided self-scheduling, a share of what is
/// left proportional to the rank's threads, halved so that the last chunks are small and
/// uneven units balance; never less than one unit per thread, never more than is left.
pub fn chunk(remaining: usize, threads: usize, total_threads: usize) -> usize {
    let threads = threads.max(1);
    let share = (remaining * threads).div_ceil(2 * total_threads.max(threads));
    share.max(threads).min(remaining)
}

#[cfg(test)]
mod tests {
    use super::chunk;

    #[test]
    fn chunks_shrink_to_one_per_thread_and_cover_everything() {
        assert_eq!(chunk(80, 1, 2), 20);
        assert_eq!(chunk(3, 1, 2), 1);
        assert_eq!(chunk(1, 4, 8), 1);
        assert_eq!(chunk(0, 1, 2), 0);
        let (mut left, mut handed) = (1000, 0);
        while left > 0 {
            let c = chunk(left, 2, 6);
            assert!(c >= 1 && c <= left);
            left -= c;
            handed += c;
        }
        assert_eq!(handed, 1000);
    }
}
