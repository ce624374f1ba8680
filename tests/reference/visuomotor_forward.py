"""NumPy re-definition of the Fig. 2.2 visuomotor net (thesis Sec. 2.4.4), for the
PyTorch/NumPy interoperability test: loads a `closedloop checkpoint export` folder with the
`safetensors` package and reproduces closedloop's outputs on the same inputs.

Usage: python visuomotor_forward.py CHECKPOINT_DIR IO_DIR
IO_DIR holds images.npy, first.npy, state.npy (inputs) and pose.npy, torques.npy (ours).
Prints the largest absolute difference; exits 1 if it exceeds 1e-4.
"""
import json
import sys

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view
from safetensors.numpy import load_file


def conv(x, w, b, stride=1):  # x [B,C,H,W], w [O,C,k,k] (PyTorch layout), no padding
    k = w.shape[2]
    win = sliding_window_view(x, (k, k), axis=(2, 3))[:, :, ::stride, ::stride]
    return np.einsum("bchwij,ocij->bohw", win, w) + b[None, :, None, None]


def relu(x):
    return np.maximum(x, 0.0)


def pool(x):
    b, c, h, w = x.shape
    x = x[:, :, : h // 2 * 2, : w // 2 * 2]
    return x.reshape(b, c, h // 2, 2, w // 2, 2).max(axis=(3, 5))


def upscale(x, size):  # PyTorch 'nearest': source index floor(i * in / out)
    ih = (np.arange(size[0]) * x.shape[2]) // size[0]
    iw = (np.arange(size[1]) * x.shape[3]) // size[1]
    return x[:, :, ih][:, :, :, iw]


def points(t, x):
    h = relu(conv(x, t["conv1.weight"], t["conv1.bias"], stride=2))
    n = len([k for k in t if k.startswith("stages.") and k.endswith(".weight")])
    total = None
    for k in range(n):
        if k > 0:
            h = pool(h)
        h = relu(conv(h, t[f"stages.{k}.weight"], t[f"stages.{k}.bias"]))
        tap = relu(conv(h, t[f"taps.{k}.weight"], t[f"taps.{k}.bias"]))
        if total is None:
            size = h.shape[2:]
        tap = upscale(tap, size)
        total = tap if total is None else total + tap
    f = relu(conv(total, t["points_conv.weight"], t["points_conv.bias"]))
    b, c, hh, ww = f.shape
    temp = np.exp(t["softmax.log_temperature"][0]) if "softmax.log_temperature" in t else 1.0
    logits = f.reshape(b, c, hh * ww) / temp
    p = np.exp(logits - logits.max(axis=2, keepdims=True))
    p /= p.sum(axis=2, keepdims=True)
    xs = np.tile(np.linspace(-1, 1, ww), hh)
    ys = np.repeat(np.linspace(-1, 1, hh), ww)
    return np.stack([(p * xs).sum(2), (p * ys).sum(2)], axis=2).reshape(b, 2 * c)


def main():
    ck, io = sys.argv[1], sys.argv[2]
    t = {k: v.astype(np.float64) for k, v in load_file(f"{ck}/model.safetensors").items()}
    cfg = json.load(open(f"{ck}/config.json"))
    assert cfg["kind"] == "visuomotor", cfg["kind"]
    img, first, state = (np.load(f"{io}/{n}.npy") for n in ("images", "first", "state"))
    fp, fp0 = points(t, img), points(t, first)
    pose = fp @ t["pose_head.weight"].T + t["pose_head.bias"]
    h = np.concatenate([fp, fp0, state], axis=1)
    n = len([k for k in t if k.startswith("policy.") and k.endswith(".weight")])
    for k in range(n):
        h = h @ t[f"policy.{k}.weight"].T + t[f"policy.{k}.bias"]
        if k < n - 1:
            h = relu(h)
    diff = max(np.abs(pose - np.load(f"{io}/pose.npy")).max(),
               np.abs(h - np.load(f"{io}/torques.npy")).max())
    print(f"max abs difference {diff:.3e}")
    sys.exit(0 if diff <= 1e-4 else 1)


if __name__ == "__main__":
    main()
