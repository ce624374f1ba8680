"""PyTorch (CPU) reference for `closedloop bench nets`: the same visuomotor net (thesis
Fig. 2.2) and Inception-to-Mixed_5d TCN (Sec. 5.4.1) as closedloop-nets, timed for one
forward + backward of the sum of the outputs, in the same invocation and with the same thread
count as the Rust side.

Usage: python nets_torch.py CASES_JSON  (a list of {model, preset, batch, repeats, threads})
Prints {"results": [{..., "seconds": median}]} as JSON.
"""
import json
import statistics
import sys
import time

import torch
import torch.nn as nn
import torch.nn.functional as F


class SpatialSoftArgmax(nn.Module):
    def __init__(self):
        super().__init__()
        self.log_temperature = nn.Parameter(torch.zeros(1))

    def forward(self, x):
        b, c, h, w = x.shape
        p = F.softmax(x.reshape(b, c, h * w) / self.log_temperature.exp(), dim=2)
        xs = torch.linspace(-1, 1, w).repeat(h)
        ys = torch.linspace(-1, 1, h).repeat_interleave(w)
        return torch.stack([(p * xs).sum(2), (p * ys).sum(2)], dim=2).reshape(b, 2 * c)


class Visuomotor(nn.Module):
    def __init__(self, stages, h, w):
        super().__init__()
        self.conv1 = nn.Conv2d(3, 16, 3, stride=2)
        self.stages = nn.ModuleList([nn.Conv2d(16 if k == 0 else 32, 32, 3) for k in range(stages)])
        self.taps = nn.ModuleList([nn.Conv2d(32, 32, 1) for _ in range(stages)])
        self.points_conv = nn.Conv2d(32, 32, 1)
        self.softmax = SpatialSoftArgmax()
        self.pose_head = nn.Linear(64, 18)

    def forward(self, x):
        x = F.relu(self.conv1(x))
        total, size = None, None
        for k, (s, t) in enumerate(zip(self.stages, self.taps)):
            if k > 0:
                x = F.max_pool2d(x, 2)
            x = F.relu(s(x))
            tap = F.relu(t(x))
            size = size or tap.shape[2:]
            tap = F.interpolate(tap, size=size, mode="nearest")
            total = tap if total is None else total + tap
        return self.pose_head(self.softmax(F.relu(self.points_conv(total))))


class Basic(nn.Module):
    def __init__(self, i, o, k, s=1, p=0):
        super().__init__()
        self.conv = nn.Conv2d(i, o, k, stride=s, padding=p, bias=False)
        self.bn = nn.BatchNorm2d(o, eps=1e-3)

    def forward(self, x):
        return F.relu(self.bn(self.conv(x)))


def sc(c, w):
    return max(1, round(c * w))


class InceptionA(nn.Module):
    def __init__(self, i, pool, w):
        super().__init__()
        self.b1 = Basic(i, sc(64, w), 1)
        self.b5_1, self.b5_2 = Basic(i, sc(48, w), 1), Basic(sc(48, w), sc(64, w), 5, p=2)
        self.b3_1 = Basic(i, sc(64, w), 1)
        self.b3_2 = Basic(sc(64, w), sc(96, w), 3, p=1)
        self.b3_3 = Basic(sc(96, w), sc(96, w), 3, p=1)
        self.bp = Basic(i, sc(pool, w), 1)
        self.out = sc(64, w) + sc(64, w) + sc(96, w) + sc(pool, w)

    def forward(self, x):
        return torch.cat([self.b1(x), self.b5_2(self.b5_1(x)), self.b3_3(self.b3_2(self.b3_1(x))),
                          self.bp(F.avg_pool2d(x, 3, 1, 1))], 1)


class Tcn(nn.Module):
    def __init__(self, w, head=512, fc=2048):
        super().__init__()
        self.stem = nn.Sequential(Basic(3, sc(32, w), 3, 2), Basic(sc(32, w), sc(32, w), 3),
                                  Basic(sc(32, w), sc(64, w), 3, p=1), nn.MaxPool2d(3, 2),
                                  Basic(sc(64, w), sc(80, w), 1), Basic(sc(80, w), sc(192, w), 3),
                                  nn.MaxPool2d(3, 2))
        a = InceptionA(sc(192, w), 32, w)
        b = InceptionA(a.out, 64, w)
        c = InceptionA(b.out, 64, w)
        self.mixed = nn.Sequential(a, b, c)
        hc = sc(head, w)
        self.h1, self.h2 = nn.Conv2d(c.out, hc, 3), nn.Conv2d(hc, hc, 3)
        self.softmax = SpatialSoftArgmax()
        self.fc, self.emb = nn.Linear(2 * hc, sc(fc, w)), nn.Linear(sc(fc, w), 32)

    def forward(self, x):
        x = self.mixed(self.stem(x))
        x = F.relu(self.h2(F.relu(self.h1(x))))
        return self.emb(F.relu(self.fc(self.softmax(x))))


PRESETS = {
    ("visuomotor", "small"): (lambda: Visuomotor(3, 64, 80), (64, 80)),
    ("visuomotor", "thesis"): (lambda: Visuomotor(5, 256, 320), (256, 320)),
    ("tcn", "small"): (lambda: Tcn(0.25), (128, 128)),
    ("tcn", "thesis"): (lambda: Tcn(1.0), (299, 299)),
}


def main():
    cases = json.loads(sys.argv[1])
    out = []
    for c in cases:
        torch.set_num_threads(c["threads"])
        torch.manual_seed(0)
        make, (h, w) = PRESETS[(c["model"], c["preset"])]
        net = make()
        x = torch.rand(c["batch"], 3, h, w)
        times = []
        for r in range(c["repeats"] + 1):
            t0 = time.perf_counter()
            net.zero_grad()
            net(x).sum().backward()
            if r > 0:  # the first pass is warm-up
                times.append(time.perf_counter() - t0)
        out.append({**c, "seconds": statistics.median(times)})
    print(json.dumps({"torch": torch.__version__, "results": out}))


if __name__ == "__main__":
    main()
