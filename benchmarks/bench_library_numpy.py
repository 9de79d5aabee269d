"""Subset matching and plan queries: becca_cpp's SequenceLibrary against the same work in NumPy.

Prints, for library sizes 10^3 .. 10^6, the median time of
  - NumPy: the match "first element is a subset of the state" vectorised over packed uint64
    words, ((first & ~state) == 0).all(axis=1), then np.flatnonzero for the ids;
  - becca_cpp: SequenceLibrary.matching(state) (the same answer, checked), and
    SequenceLibrary.plan_table(state, goal) (matching plus the goal scan),
and the ratio NumPy / becca (target: >= 10 at 10^4).

States imitate the arm world's: 246 bits in the 15 groups of the paper's Table I, one bit set
per group (15 bits per state). A stored sequence starts either at a full state or, like an
intersection sequence, at a subset of one (each bit kept with probability 1/2). Starts are
drawn from a pool of visited states so that queries match a realistic handful of sequences.

Run:  python3 benchmarks/bench_library_numpy.py [--sizes 1000,10000,100000,1000000] [--repeats 21]
"""

import argparse
import os
import platform
import statistics
import sys
import time

import numpy as np

import becca_cpp as bc

# Table I of the paper: sizes of the 15 groups of the 246-bit state, in order.
GROUP_SIZES = [4, 4, 4, 4, 10, 10, 10, 8, 36, 11, 13, 55, 65, 6, 6]
N_BITS = sum(GROUP_SIZES)  # 246
GROUP_STARTS = np.cumsum([0] + GROUP_SIZES[:-1])
RADIAL_ERROR_GROUP = 6  # "vision: target radial error"; its bin 0 is the goal "hand within 4 cm"
GOAL_BIT = int(GROUP_STARTS[RADIAL_ERROR_GROUP])
POOL_SIZE = 5000  # distinct visited states that sequences start from
WORDS = 4  # 256-bit states as 4 little-endian uint64 words


def random_states(rng, count):
    """`count` full states: one bit set in each of the 15 groups."""
    states = np.zeros((count, N_BITS), dtype=bool)
    for start, size in zip(GROUP_STARTS, GROUP_SIZES):
        states[np.arange(count), start + rng.integers(0, size, count)] = True
    return states


def make_library_rows(rng, size, pool):
    """First elements, the remaining elements, and lengths of `size` random sequences."""
    lengths = rng.integers(2, 6, size)
    first = pool[rng.integers(0, len(pool), size)].copy()
    thin = rng.random(size) < 0.5  # intersection-like starts with about half the bits
    first[thin] &= rng.random((int(thin.sum()), N_BITS)) < 0.5
    return first, lengths


def pack(states):
    """(n, 246) bool -> (n, 4) uint64, bit i in word i // 64 at position i % 64."""
    padded = np.zeros((states.shape[0], WORDS * 64), dtype=bool)
    padded[:, :N_BITS] = states
    return np.packbits(padded, axis=1, bitorder="little").view("<u8")


def median_seconds(fn, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def build(size, rng, pool, chunk=10000):
    """A library of `size` random sequences (~1/3 reaching the goal); returns it, the first
    elements as rows and the Python-side add rate's elapsed time."""
    first, lengths = make_library_rows(rng, size, pool)
    lib = bc.SequenceLibrary(N_BITS)
    elapsed = 0.0
    for lo in range(0, size, chunk):
        hi = min(size, lo + chunk)
        rest = random_states(rng, 4 * (hi - lo)).reshape(hi - lo, 4, N_BITS)
        rest[rng.random(hi - lo) < 0.3, :, GOAL_BIT] = True
        t0 = time.perf_counter()
        for i in range(lo, hi):
            lib.add(np.vstack([first[i:i + 1], rest[i - lo, :lengths[i] - 1]]))
        elapsed += time.perf_counter() - t0
    return lib, first, elapsed


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="1000,10000,100000,1000000")
    parser.add_argument("--repeats", type=int, default=21)
    parser.add_argument("--queries", type=int, default=16, help="distinct query states per size")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    sizes = [int(s) for s in args.sizes.split(",")]

    print("command: " + " ".join([os.path.basename(sys.executable)] + sys.argv))
    print(f"numpy {np.__version__}, becca_cpp {bc.__version__}, python {platform.python_version()}, "
          f"OPENBLAS_CORETYPE={os.environ.get('OPENBLAS_CORETYPE', '(unset)')} (irrelevant: integer work)")
    print(f"states: {N_BITS} bits, 15 one-hot groups (15 bits set); pool of {POOL_SIZE} visited "
          f"states; half the first elements thinned to ~half their bits; median of "
          f"{args.repeats} repeats, each over {args.queries} query states")
    rng = np.random.default_rng(args.seed)
    pool = random_states(rng, POOL_SIZE)
    goal = bc.Goal([np.eye(1, N_BITS, GOAL_BIT, dtype=bool)[0]])
    header = (f"{'size':>8} {'matches':>8} {'numpy match':>12} {'becca match':>12} {'ratio':>7} "
              f"{'becca plans':>12} {'adds/s (py)':>12}")
    print(header)
    for size in sizes:
        lib, first, build_time = build(size, rng, pool)
        packed = pack(first)
        queries = pool[rng.integers(0, POOL_SIZE, args.queries)]
        packed_queries = pack(queries)

        # Same answer from both: compare the sets of matching first elements (rows that were
        # exact duplicates were merged into one sequence by add()).
        total_matches = 0
        for q, pq in zip(queries, packed_queries):
            rows = np.flatnonzero(((packed & ~pq) == 0).all(axis=1))
            got = lib.matching(q)
            expected = {tuple(np.flatnonzero(first[r])) for r in rows}
            seen = {tuple(np.flatnonzero(lib.sequence(int(i))[0])) for i in got}
            assert seen == expected, "becca and numpy disagree"
            total_matches += len(got)

        def numpy_match(packed=packed, packed_queries=packed_queries):
            for pq in packed_queries:
                np.flatnonzero(((packed & ~pq) == 0).all(axis=1))

        def becca_match(lib=lib, queries=queries):
            for q in queries:
                lib.matching(q)

        def becca_plans(lib=lib, queries=queries):
            for q in queries:
                lib.plan_table(q, goal)

        t_numpy = median_seconds(numpy_match, args.repeats) / args.queries
        t_becca = median_seconds(becca_match, args.repeats) / args.queries
        t_plans = median_seconds(becca_plans, args.repeats) / args.queries
        print(f"{size:>8} {total_matches / args.queries:>8.1f} {t_numpy * 1e6:>10.1f}us "
              f"{t_becca * 1e6:>10.1f}us {t_numpy / t_becca:>6.1f}x {t_plans * 1e6:>10.1f}us "
              f"{size / build_time:>12.0f}")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
