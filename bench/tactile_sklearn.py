"""scikit-learn reference of closedloop's ST-HMP dictionary learning and sparse coding,
for `closedloop bench tactile`.

Reads DIR/patches.npy (N x 9 tactile patches) and DIR/dictionary.npy (M x 9, the K-SVD
dictionary closedloop learned), then times on the same patches
  - DictionaryLearning(n_components=M, max_iter=ITERS) (L1 coding by coordinate descent
    and block updates: the same job, another algorithm than K-SVD), its reconstruction
    RMSE measured with K-sparse OMP codes as closedloop's is;
  - orthogonal_mp_gram (Batch-OMP, the algorithm closedloop's coder implements) of all
    patches with K non-zeros against closedloop's dictionary.
Prints JSON: learn_s, omp_s, rmse, omp_rmse_same_dictionary.

Usage: tactile_sklearn.py DIR M K ITERS
"""
import json
import sys
import time

import numpy as np
from sklearn.decomposition import DictionaryLearning
from sklearn.linear_model import orthogonal_mp_gram


def omp_codes(d, y, k):
    """K-sparse codes (M x N) of the columns of y (9 x N) against unit columns of d."""
    return orthogonal_mp_gram(d.T @ d, d.T @ y, n_nonzero_coefs=k)


def main():
    out, m, k, iters = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
    y = np.load(f"{out}/patches.npy").T  # 9 x N
    d_ours = np.load(f"{out}/dictionary.npy").T  # 9 x M
    t0 = time.perf_counter()
    dl = DictionaryLearning(n_components=m, max_iter=iters, tol=0.0, random_state=0,
                            fit_algorithm="cd", transform_algorithm="omp",
                            transform_n_nonzero_coefs=k)
    dl.fit(y.T)
    learn_s = time.perf_counter() - t0
    d = dl.components_.T
    d = d / np.maximum(np.linalg.norm(d, axis=0), 1e-12)
    rmse = float(np.sqrt(np.mean((y - d @ omp_codes(d, y, k)) ** 2)))
    omp_omp = []
    for _ in range(3):
        t0 = time.perf_counter()
        x = omp_codes(d_ours, y, k)
        omp_omp.append(time.perf_counter() - t0)
    same = float(np.sqrt(np.mean((y - d_ours @ x) ** 2)))
    print(json.dumps({"learn_s": learn_s, "omp_s": float(np.median(omp_omp)), "rmse": rmse,
                      "omp_rmse_same_dictionary": same}))


if __name__ == "__main__":
    main()
