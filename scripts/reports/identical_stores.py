#!/usr/bin/python3
"""Checks that two campaign stores hold the same results: every dataset (and
every field of a compound one) must be identical, NaN equal to NaN, except
the timing columns named in TIMING. Prints the differences and exits 1 when
there are any. Used to show that a refactoring changes no behaviour:

  /usr/bin/python3 scripts/reports/identical_stores.py before.h5 after.h5
"""
import re, sys
import h5py, numpy as np

TIMING = re.compile(r"^(wall_time_s|solver_time_max_s|solver_time_total_s|reference_solve_s|tracking_solve_s)$")

def items(f):
    out = {}
    def visit(name, obj):
        if isinstance(obj, h5py.Dataset):
            out[name] = obj
    f.visititems(visit)
    return out

def same(a, b):
    if a.dtype.names:
        return [n for n in a.dtype.names if not TIMING.search(n) and not same_arrays(a[n], b[n])]
    return [] if same_arrays(a, b) else ["(values)"]

def same_arrays(a, b):
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape: return False
    if a.dtype.kind == "f" and b.dtype.kind == "f":
        return bool(np.all((a == b) | (np.isnan(a) & np.isnan(b))))
    return bool(np.all(a == b))

def main(pa, pb):
    bad = 0; compared = 0; skipped = []
    with h5py.File(pa, "r") as fa, h5py.File(pb, "r") as fb:
        da, db = items(fa), items(fb)
        for n in sorted(set(da) | set(db)):
            if n not in da or n not in db:
                print("only in one store:", n); bad += 1; continue
            if TIMING.search(n.split("/")[-1]): skipped.append(n); continue
            diff = same(da[n][()], db[n][()])
            compared += 1
            if diff: print("differs:", n, diff); bad += 1
    print(f"{compared} datasets compared, {len(skipped)} timing datasets skipped ({', '.join(skipped[:6])}{'...' if len(skipped) > 6 else ''}), {bad} differ")
    return 1 if bad else 0

sys.exit(main(sys.argv[1], sys.argv[2]))
