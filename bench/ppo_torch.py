"""cleanrl-style PPO (single file, PyTorch CPU) on the same reacher_v1 MJCF through Python
`mujoco`, for `closedloop bench ppo`: environment steps per second of whole PPO iterations
(collection + update) with the same agents, steps, epochs, minibatch and network sizes as
the Rust run. The env mirrors closedloop's reacher_v1 task (frame skip 2, 50-step episodes,
observation cos/sin of the angles, qvel, fingertip xy, target xy, fingertip − target xy, reward −sqrt(d² + 1e-5) − 1e-3‖u‖²).

Usage: python ppo_torch.py ARGS_JSON  ->  {"env_steps_per_s": ..., "seconds": ...}
"""
import json
import sys
import time

import mujoco
import numpy as np
import torch
import torch.nn as nn


class Reacher:
    def __init__(self, path, seed):
        self.m = mujoco.MjModel.from_xml_path(path)
        self.d = mujoco.MjData(self.m)
        self.rng = np.random.default_rng(seed)
        self.tip = mujoco.mj_name2id(self.m, mujoco.mjtObj.mjOBJ_SITE, "fingertip")
        self.target = mujoco.mj_name2id(self.m, mujoco.mjtObj.mjOBJ_BODY, "target")
        self.mocap = self.m.body_mocapid[self.target]

    def obs(self):
        d = self.d
        tip, target = d.site_xpos[self.tip][:2], d.xpos[self.target][:2]
        return np.concatenate([np.cos(d.qpos), np.sin(d.qpos), d.qvel, tip, target, tip - target])

    def reset(self):
        mujoco.mj_resetData(self.m, self.d)
        self.d.qpos[:] = self.rng.uniform(-0.1, 0.1, 2)
        self.d.qvel[:] = self.rng.uniform(-0.1, 0.1, 2)
        while True:
            g = self.rng.uniform(-0.2, 0.2, 2)
            if np.linalg.norm(g) < 0.2:
                break
        self.d.mocap_pos[self.mocap] = [g[0], g[1], 0.01]
        mujoco.mj_forward(self.m, self.d)
        self.t = 0
        return self.obs()

    def step(self, a):
        a = np.clip(a, -1, 1)
        self.d.ctrl[:] = a
        for _ in range(2):
            mujoco.mj_step(self.m, self.d)
        self.t += 1
        o = self.obs()
        dist = np.linalg.norm(o[10:12])
        r = -np.sqrt(dist**2 + 1e-5) - 1e-3 * float(a @ a)
        return o, r, self.t >= 50


def mlp(i, o, h):
    return nn.Sequential(nn.Linear(i, h[0]), nn.Tanh(), nn.Linear(h[0], h[1]), nn.Tanh(), nn.Linear(h[1], o))


def main():
    a = json.loads(sys.argv[1])
    torch.set_num_threads(a["threads"])
    torch.manual_seed(0)
    envs = [Reacher(a["scene"], i) for i in range(a["agents"])]
    obs = np.stack([e.reset() for e in envs])
    od, ad = obs.shape[1], 2
    actor, critic = mlp(od, ad, a["hidden"]), mlp(od, 1, a["hidden"])
    log_std = nn.Parameter(-0.5 * torch.ones(ad))
    opt = torch.optim.Adam(list(actor.parameters()) + list(critic.parameters()) + [log_std], lr=3e-4, eps=1e-5)
    n, T = a["agents"], a["steps"]
    t0 = time.perf_counter()
    for _ in range(a["iterations"]):
        bo, ba, blp, br, bd, bv = [], [], [], [], [], []
        for _ in range(T):
            with torch.no_grad():
                o = torch.as_tensor(obs, dtype=torch.float32)
                mu, v = actor(o), critic(o).squeeze(1)
                act = mu + log_std.exp() * torch.randn_like(mu)
                lp = (-0.5 * ((act - mu) / log_std.exp()) ** 2 - log_std - 0.9189385).sum(1)
            res = [e.step(x) for e, x in zip(envs, act.numpy())]
            bo.append(o), ba.append(act), blp.append(lp), bv.append(v)
            br.append(torch.tensor([r for _, r, _ in res])), bd.append(torch.tensor([float(d) for _, _, d in res]))
            obs = np.stack([e.reset() if d else o2 for e, (o2, _, d) in zip(envs, res)])
        with torch.no_grad():
            nv = critic(torch.as_tensor(obs, dtype=torch.float32)).squeeze(1)
            adv, last = torch.zeros(T, n), torch.zeros(n)
            for t in reversed(range(T)):
                nxt = nv if t == T - 1 else bv[t + 1]
                delta = br[t] + 0.99 * nxt * (1 - bd[t]) - bv[t]
                last = delta + 0.99 * 0.95 * (1 - bd[t]) * last
                adv[t] = last
            ret = adv + torch.stack(bv)
        O, A, LP = torch.cat(bo), torch.cat(ba), torch.cat(blp)
        ADV, RET = adv.reshape(-1), ret.reshape(-1)
        ADV = (ADV - ADV.mean()) / (ADV.std() + 1e-8)
        mb = min(len(O), n * a["minibatch_per_agent"])
        for _ in range(a["epochs"]):
            perm = torch.randperm(len(O))
            for s in range(0, len(O), mb):
                i = perm[s:s + mb]
                mu = actor(O[i])
                lp = (-0.5 * ((A[i] - mu) / log_std.exp()) ** 2 - log_std - 0.9189385).sum(1)
                ratio = (lp - LP[i]).exp()
                pg = -torch.min(ratio * ADV[i], ratio.clamp(0.8, 1.2) * ADV[i]).mean()
                vl = ((critic(O[i]).squeeze(1) - RET[i]) ** 2).mean()
                opt.zero_grad()
                (pg + 0.5 * vl).backward()
                nn.utils.clip_grad_norm_(list(actor.parameters()) + list(critic.parameters()), 0.5)
                opt.step()
    dt = time.perf_counter() - t0
    print(json.dumps({"seconds": dt, "env_steps_per_s": a["iterations"] * n * T / dt, "torch": torch.__version__}))


if __name__ == "__main__":
    main()
