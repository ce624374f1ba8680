"""NumPy reference of one trajectory-optimisation update, for `closedloop bench traj`.

Written from the thesis (Sec. 3.3, Appendix A.1) and the closedloop-traj module docs as a
careful NumPy user would write it: vectorised over samples and, where the algorithm allows
(regression, KL, PI2), over time steps; only the LQR backward/forward recursions loop over
time. It does the same fixed amount of work as closedloop-traj's `bench::time_update` on the
same arrays (EM for exactly `em_iterations`, exactly `lqr_passes` dual-search passes) and
prints its median timings as JSON. It is not the original gps code.

Usage: traj_reference.py DIR  (DIR holds the .npy arrays and meta.json written by the CLI)
"""
import json
import sys
import time

import numpy as np


def gmm_fit(pts, k, iters, reg, rng):
    n, d = pts.shape
    resp = np.zeros((n, k))
    resp[np.arange(n), rng.integers(0, k, n)] = 1.0
    for _ in range(iters):
        mass = resp.sum(0) + 1e-12
        w = mass / n
        mu = (resp.T @ pts) / mass[:, None]
        diff = pts[None] - mu[:, None]  # k, n, d
        cov = ((resp.T[:, :, None] * diff).transpose(0, 2, 1) @ diff) / mass[:, None, None]
        cov += reg * np.eye(d)
        chol = np.linalg.cholesky(cov)
        logp = log_gauss(pts, mu, chol) + np.log(w)[None]
        lse = logsumexp(logp)
        resp = np.exp(logp - lse[:, None])
    return w, mu, cov, chol


def log_gauss(pts, mu, chol):
    d = pts.shape[1]
    diff = (pts[None] - mu[:, None]).transpose(0, 2, 1)  # k, d, n
    y = np.linalg.inv(chol) @ diff  # L^-1 (x - mu) by batched matmul
    logdet = 2.0 * np.log(np.diagonal(chol, axis1=1, axis2=2)).sum(1)
    return (-0.5 * (y ** 2).sum(1) - 0.5 * logdet[:, None] - 0.5 * d * np.log(2 * np.pi)).T


def logsumexp(a):
    m = a.max(1)
    return m + np.log(np.exp(a - m[:, None]).sum(1))


def fit_dynamics(x, u, k, iters, strength, rng):
    n, t1, dx = x.shape
    t = t1 - 1
    du = u.shape[2]
    dz = dx + du
    xux = np.concatenate([x[:, :-1], u, x[:, 1:]], axis=2)  # n, t, 2dx+du
    w, mu, cov, chol = gmm_fit(xux.reshape(-1, xux.shape[2]), k, iters, 1e-6, rng)
    # Prior per step: mixture moments under the step's mean responsibilities.
    pts = xux.transpose(1, 0, 2)  # t, n, d
    logp = (log_gauss(pts.reshape(-1, pts.shape[2]), mu, chol) + np.log(w)[None]).reshape(t, n, -1)
    resp = np.exp(logp - logp.max(2, keepdims=True))
    resp /= resp.sum(2, keepdims=True)
    cw = resp.mean(1)  # t, k
    mu0 = cw @ mu  # t, d
    dm = mu[None] - mu0[:, None]  # t, k, d
    phi = np.einsum("tk,kij->tij", cw, cov) + np.einsum("tk,tki,tkj->tij", cw, dm, dm)
    emp_mu = pts.mean(1)
    c = pts - emp_mu[:, None]
    emp = np.einsum("tni,tnj->tij", c, c) / n
    d0 = emp_mu - mu0
    sigma = (strength * phi + n * emp + (n * strength / (n + strength)) * np.einsum("ti,tj->tij", d0, d0)) / (n + strength)
    sigma = 0.5 * (sigma + sigma.transpose(0, 2, 1))
    szz = sigma[:, :dz, :dz] + 1e-6 * np.eye(dz)
    syz = sigma[:, dz:, :dz]
    fm = np.linalg.solve(szz, syz.transpose(0, 2, 1)).transpose(0, 2, 1)
    fv = emp_mu[:, dz:] - np.einsum("tij,tj->ti", fm, emp_mu[:, :dz])
    noise = sigma[:, dz:, dz:] - fm @ szz @ fm.transpose(0, 2, 1)
    noise = 0.5 * (noise + noise.transpose(0, 2, 1)) + 1e-8 * np.eye(dx)
    x0 = x[:, 0]
    x0c = x0 - x0.mean(0)
    return fm, fv, noise, x0.mean(0), x0c.T @ x0c / n + 1e-8 * np.eye(dx)


def backward(K0, k0, C0, Ci0, fm, fv, cm, cv, eta, dx):
    t, du = k0.shape
    K = np.zeros_like(K0)
    k = np.zeros_like(k0)
    C = np.zeros_like(C0)
    vxx = cm[t, :dx, :dx]
    vx = cv[t, :dx]
    for s in range(t - 1, -1, -1):
        f = fm[s]
        qtt = cm[s] + f.T @ vxx @ f
        qtt = 0.5 * (qtt + qtt.T)
        qt = cv[s] + f.T @ (vx + vxx @ fv[s])
        quu, qux, qu = qtt[dx:, dx:], qtt[dx:, :dx], qt[dx:]
        while True:
            inv_term = quu / eta[s] + Ci0[s]
            try:
                L = np.linalg.cholesky(inv_term)
                break
            except np.linalg.LinAlgError:
                eta[s] *= 10.0
        cov = np.linalg.inv(inv_term)
        kk = -cov @ (qux / eta[s] - Ci0[s] @ K0[s])
        kf = -cov @ (qu / eta[s] - Ci0[s] @ k0[s])
        qxu = qux.T
        vxx = qtt[:dx, :dx] + kk.T @ quu @ kk + qxu @ kk + kk.T @ qux
        vxx = 0.5 * (vxx + vxx.T)
        vx = qt[:dx] + kk.T @ qu + kk.T @ quu @ kf + qxu @ kf
        K[s], k[s], C[s] = kk, kf, cov
    return K, k, C


def forward(K, k, C, fm, fv, noise, x0m, x0c):
    t, du, dx = K.shape
    xm = np.zeros((t + 1, dx))
    xc = np.zeros((t + 1, dx, dx))
    xm[0], xc[0] = x0m, x0c
    for s in range(t):
        mu = K[s] @ xm[s] + k[s]
        sxk = xc[s] @ K[s].T
        sz = np.block([[xc[s], sxk], [sxk.T, K[s] @ sxk + C[s]]])
        mz = np.concatenate([xm[s], mu])
        xm[s + 1] = fm[s] @ mz + fv[s]
        xc[s + 1] = fm[s] @ sz @ fm[s].T + noise[s]
    return xm, xc


def kl_steps(K, k, C, K0, k0, C0, Ci0, xm, xc):
    du = k.shape[1]
    dk = K - K0
    dm = np.einsum("tij,tj->ti", dk, xm[:-1]) + k - k0
    tr = np.einsum("tij,tji->t", Ci0, C)
    ld0 = np.linalg.slogdet(C0)[1]
    ld = np.linalg.slogdet(C)[1]
    mahal = np.einsum("ti,tij,tj->t", dm, Ci0, dm)
    spread = np.einsum("tki,tkl,tlj,tij->t", dk, Ci0, dk, xc[:-1])
    return np.maximum(0.5 * (tr - du + ld0 - ld + mahal + spread), 0.0)


def lqr_flm(K0, k0, C0, dyn, cm, cv, kl_step, passes):
    fm, fv, noise, x0m, x0c = dyn
    t, du, dx = K0.shape
    Ci0 = np.linalg.inv(C0)
    eta = np.ones(t)
    prev = None
    for _ in range(passes):
        e = eta.copy()
        K, k, C = backward(K0, k0, C0, Ci0, fm, fv, cm, cv, e, dx)
        xm, xc = forward(K, k, C, fm, fv, noise, x0m, x0c)
        kl = kl_steps(K, k, C, K0, k0, C0, Ci0, xm, xc)
        # Per-step secant on log KL against log eta (at most a decade; slope -1 without one).
        le, lk = np.log(e), np.log(np.maximum(kl, np.finfo(float).tiny))
        slope = -np.ones(t)
        if prev is not None:
            d = le - prev[0]
            ok = np.abs(d) > 1e-9
            s = np.where(ok, (lk - prev[1]) / np.where(ok, d, 1.0), -1.0)
            slope = np.where(s < -0.05, s, -1.0)
        prev = (le, lk)
        step = np.clip((np.log(kl_step) - lk) / slope, -np.log(10.0), np.log(10.0))
        eta = np.clip(np.exp(le + step), 1e-8, 1e16)
    return K, k, C


def pi2(K0, k0, C0, x, u, cost, kl, min_eta=1e-3, damping=2.0):
    n, t1, dx = x.shape
    t, du = k0.shape
    ffw = u - np.einsum("tij,ntj->nti", K0, x[:, :-1])
    s = np.cumsum(cost[:, ::-1], axis=1)[:, ::-1][:, :t]  # n, t
    s = s - s.min(0)

    def kl_of(eta):
        w = np.exp(-s / eta[None])
        w /= w.sum(0)
        return (w * np.log(np.maximum(n * w, 1e-300))).sum(0), w

    lo = np.full(t, min_eta)
    hi = np.maximum(s.max(0), min_eta)
    while True:
        k_hi, _ = kl_of(hi)
        if np.all(k_hi <= kl):
            break
        hi = np.where(k_hi > kl, hi * 10, hi)
    for _ in range(100):
        mid = np.sqrt(lo * hi)
        k_mid, _ = kl_of(mid)
        lo = np.where(k_mid > kl, mid, lo)
        hi = np.where(k_mid > kl, hi, mid)
    k_lo, _ = kl_of(np.full(t, min_eta))
    eta = np.where(k_lo <= kl, min_eta, hi)
    _, w = kl_of(eta)
    mean = np.einsum("nt,nti->ti", w, ffw)
    d = ffw - mean[None]
    cw = np.einsum("nt,nti,ntj->tij", w, d, d)
    mult = np.einsum("tij,tji->t", np.linalg.inv(C0), cw) / du
    return mean, C0 * (np.maximum(mult, 1e-12) ** (1 / damping))[:, None, None]


def main():
    d = sys.argv[1]
    meta = json.load(open(f"{d}/meta.json"))
    a = {k: np.load(f"{d}/{k}.npy") for k in ["x", "u", "cost", "K", "k", "C", "cm", "cv", "cc"]}
    rng = np.random.default_rng(0)
    times = {"dynamics_s": [], "lqr_s": [], "pi2_s": []}
    for _ in range(meta["reps"]):
        t0 = time.perf_counter()
        dyn = fit_dynamics(a["x"], a["u"], meta["clusters"], meta["em_iterations"], 1.0, rng)
        t1 = time.perf_counter()
        lqr_flm(a["K"], a["k"], a["C"], dyn, a["cm"], a["cv"], meta["lqr_kl"], meta["lqr_passes"])
        t2 = time.perf_counter()
        pi2(a["K"], a["k"], a["C"], a["x"], a["u"], a["cost"], meta["pi2_kl"])
        t3 = time.perf_counter()
        times["dynamics_s"].append(t1 - t0)
        times["lqr_s"].append(t2 - t1)
        times["pi2_s"].append(t3 - t2)
    out = {k: float(np.median(v)) for k, v in times.items()}
    out["total_s"] = out["dynamics_s"] + out["lqr_s"] + out["pi2_s"]
    out["numpy"] = np.__version__
    print(json.dumps(out))


if __name__ == "__main__":
    main()
