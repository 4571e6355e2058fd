#!/usr/bin/python3
"""Generates the reference values the dispersions tests compare against.

Run from the repository root with Debian's Python (numpy and scipy):

    /usr/bin/python3 scripts/dispersions/generate_reference.py

It rewrites the CSV files in tests/dispersions/data/. Every value comes from
an implementation independent of Corridor's:

- philox4x64_kat.csv: Philox4x64-10 blocks from numpy.random.Philox. numpy
  increments its counter before producing a block, so to obtain the block of
  counter c the generator is started at c - 1 (mod 2^256).
- normal_quantile.csv: scipy.stats.norm.ppf.
- truncated_normal.csv: scipy.stats.truncnorm quantiles, means and variances.
- sobol_unscrambled.csv: the first 64 points of dimensions 1 and 2 of
  scipy.stats.qmc.Sobol without scrambling (Joe-Kuo direction numbers;
  dimensions 1 and 2 are the same in every Sobol implementation).
"""

import os

import numpy as np
import scipy
from scipy import stats
from scipy.stats import qmc

OUT = os.path.join("tests", "dispersions", "data")
MASK64 = (1 << 64) - 1


def words_to_int(words):
    return sum(int(w) << (64 * i) for i, w in enumerate(words))


def int_to_words(value, count):
    return [(value >> (64 * i)) & MASK64 for i in range(count)]


def philox_block(key, counter):
    start = (words_to_int(counter) - 1) % (1 << 256)
    gen = np.random.Philox(key=np.array(key, dtype=np.uint64),
                           counter=np.array(int_to_words(start, 4), dtype=np.uint64))
    return [int(x) for x in gen.random_raw(4)]


def write_philox():
    cases = [
        ([0, 0], [0, 0, 0, 0]),
        ([0, 0], [1, 0, 0, 0]),
        ([MASK64, MASK64], [MASK64, MASK64, MASK64, MASK64]),
        ([0x243F6A8885A308D3, 0x13198A2E03707344],
         [0xA4093822299F31D0, 0x082EFA98EC4E6C89, 0x452821E638D01377, 0xBE5466CF34E90C6C]),
        ([20260101, 1], [0, 17, 3, 0]),
        ([20260101, 1], [5, 17, 3, 0]),
        ([12345, 7], [123456789, 4000, 2, 0]),
    ]
    with open(os.path.join(OUT, "philox4x64_kat.csv"), "w") as f:
        f.write("# numpy %s numpy.random.Philox; key0,key1,ctr0..ctr3,out0..out3 (hex)\n"
                % np.__version__)
        for key, counter in cases:
            out = philox_block(key, counter)
            f.write(",".join("%016x" % v for v in key + counter + out) + "\n")


def write_normal_quantile():
    us = [2.0 ** -53, 1e-300, 1e-20, 1e-10, 1e-6, 0.001, 0.025, 0.1, 0.3, 0.5, 0.7,
          0.9, 0.975, 0.999, 1 - 1e-6, 1 - 1e-10, 1 - 2.0 ** -53]
    with open(os.path.join(OUT, "normal_quantile.csv"), "w") as f:
        f.write("# scipy %s scipy.stats.norm.ppf; u,quantile\n" % scipy.__version__)
        for u in us:
            f.write("%.17g,%.17g\n" % (u, stats.norm.ppf(u)))


def write_truncated_normal():
    cases = [
        (0.0, 1.0, -1.0, 1.0),
        (0.0, 1.67, -5.0, 5.0),
        (2.0, 3.0, -1.0, 10.0),
        (0.0, 1.0, 3.0, 4.0),        # upper tail only
        (0.0, 1.0, -12.0, -9.0),     # deep lower tail
        (0.0, 1.0, 8.0, 30.0),       # deep upper tail
        (100.0, 0.5, 99.0, 100.2),
    ]
    us = [1e-9, 0.001, 0.05, 0.25, 0.5, 0.75, 0.95, 0.999, 1 - 1e-9]
    with open(os.path.join(OUT, "truncated_normal.csv"), "w") as f:
        f.write("# scipy %s scipy.stats.truncnorm; mean,sd,min,max,u,quantile,dist_mean,dist_var\n"
                % scipy.__version__)
        for mean, sd, lo, hi in cases:
            a, b = (lo - mean) / sd, (hi - mean) / sd
            dist = stats.truncnorm(a, b, loc=mean, scale=sd)
            for u in us:
                f.write("%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n"
                        % (mean, sd, lo, hi, u, dist.ppf(u), dist.mean(), dist.var()))


def write_sobol():
    points = qmc.Sobol(d=2, scramble=False).random_base2(6)
    with open(os.path.join(OUT, "sobol_unscrambled.csv"), "w") as f:
        f.write("# scipy %s scipy.stats.qmc.Sobol(d=2, scramble=False); index,dim1,dim2\n"
                % scipy.__version__)
        for k, (x, y) in enumerate(points):
            f.write("%d,%.17g,%.17g\n" % (k, x, y))


def main():
    os.makedirs(OUT, exist_ok=True)
    write_philox()
    write_normal_quantile()
    write_truncated_normal()
    write_sobol()


if __name__ == "__main__":
    main()
