"""Independent NumPy reference for closedloop-nets' metric losses.

Written from the papers' definitions with explicit loops (not from the Burn code):
- triplet with semi-hard mining (Schroff et al. 2015) on squared distances;
- multi-class N-pair loss (Sohn 2016) with 0.25 * reg * (mean|a|^2 + mean|p|^2);
- lifted structured loss (Song et al. 2015, Eq. 4) on Euclidean distances.

Usage: python metric_losses.py INPUT.json  ->  prints {"triplet": .., "npairs": .., "lifted": ..}
INPUT holds "embeddings" [B][D], "positives" [B][D], "labels" [B], and the three margins.
"""
import json
import math
import sys

import numpy as np


def sqdist(x):
    b = len(x)
    d = np.zeros((b, b))
    for i in range(b):
        for j in range(b):
            if i != j:
                d[i, j] = float(np.sum((x[i] - x[j]) ** 2))
    return d


def triplet(x, labels, margin):
    d = sqdist(x)
    b = len(x)
    total, count = 0.0, 0
    for a in range(b):
        negs = [n for n in range(b) if labels[n] != labels[a]]
        for p in range(b):
            if p == a or labels[p] != labels[a]:
                continue
            semi = [d[a, n] for n in negs if d[a, n] > d[a, p]]
            neg = min(semi) if semi else max(d[a, n] for n in negs)
            total += max(0.0, margin + d[a, p] - neg)
            count += 1
    return total / count


def npairs(a, p, labels, reg):
    b = len(a)
    logits = a @ p.T
    loss = 0.0
    for i in range(b):
        same = [j for j in range(b) if labels[j] == labels[i]]
        row = logits[i]
        m = row.max()
        lse = m + math.log(sum(math.exp(v - m) for v in row))
        loss += -sum((row[j] - lse) / len(same) for j in same)
    loss /= b
    l2 = 0.25 * reg * (np.mean(np.sum(a * a, 1)) + np.mean(np.sum(p * p, 1)))
    return loss + l2


def lifted(x, labels, margin):
    d = np.sqrt(sqdist(x))
    b = len(x)
    total, pairs = 0.0, 0
    for i in range(b):
        for j in range(i + 1, b):
            if labels[i] != labels[j]:
                continue
            terms = [margin - d[i, k] for k in range(b) if labels[k] != labels[i]]
            terms += [margin - d[j, l] for l in range(b) if labels[l] != labels[j]]
            m = max(terms)
            jij = m + math.log(sum(math.exp(t - m) for t in terms)) + d[i, j]
            total += max(0.0, jij) ** 2
            pairs += 1
    return total / (2 * pairs)


def main():
    with open(sys.argv[1]) as f:
        inp = json.load(f)
    x = np.asarray(inp["embeddings"], dtype=np.float64)
    p = np.asarray(inp["positives"], dtype=np.float64)
    labels = inp["labels"]
    out = {
        "triplet": triplet(x, labels, inp["triplet_margin"]),
        "npairs": npairs(x, p, labels, inp["npairs_reg"]),
        "lifted": lifted(x, labels, inp["lifted_margin"]),
    }
    print(json.dumps(out))


if __name__ == "__main__":
    main()
