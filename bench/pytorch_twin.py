#!/usr/bin/env python3
"""The PyTorch twin of tstn's network, a yardstick for `tstn bench network --twin`.

It builds the architecture that `tstn bench network` times (docs/design.md, Network) as idiomatic
PyTorch, the way the paper's code is written: nn.Conv1d 1x1 layers, nn.InstanceNorm1d, nn.LSTM,
the losses as textbook tensor expressions, no hand fusion. It then times what the C++ bench
times, on the same random inputs shapes and the same thread count:
  - inference: one generator forward of a [1, T, N, 3] window under torch.no_grad();
  - a training step: a D step (G forward without grad, D on real and fake, BCE, Adam) and a G step
    (forward, L_rec + L_int + L_ext + L_adv, backward, Adam), batch 1, as tstn's Trainer does.

It prints one JSON object. The library never needs Python: this script is only run by the bench,
on Debian's python3-torch (same BLAS as Debian's libtorch).
"""

import argparse
import json
import os
import sys
import time

# One BLAS thread under torch's own threads, as tstn sets it (oversubscription otherwise).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import torch  # noqa: E402
import torch.nn as nn  # noqa: E402
import torch.nn.functional as F  # noqa: E402


class SpatialEncoder(nn.Module):
    def __init__(self, width):
        super().__init__()
        self.conv1 = nn.Conv1d(3, 64, 1)
        self.conv2 = nn.Conv1d(64, 128, 1)
        self.conv3 = nn.Conv1d(128, width, 1)

    def forward(self, x):
        x = F.leaky_relu(self.conv1(x), 0.2)
        x = F.leaky_relu(self.conv2(x), 0.2)
        return F.leaky_relu(self.conv3(x), 0.2)


class TemporalEncoder(nn.Module):
    """The paper's global E_t: Linear(3N -> H), ReLU, LSTM over the window, Linear(L -> 3N), tanh."""

    def __init__(self, n, hidden, lstm_hidden, layers):
        super().__init__()
        self.n = n
        self.project_in = nn.Linear(3 * n, hidden)
        self.lstm = nn.LSTM(hidden, lstm_hidden, num_layers=layers)
        self.project_out = nn.Linear(lstm_hidden, 3 * n)

    def forward(self, pose):  # [B, T, N, 3]
        b, t = pose.shape[0], pose.shape[1]
        h = F.relu(self.project_in(pose.reshape(b, t, -1)))
        seq, _ = self.lstm(h.transpose(0, 1))
        y = torch.tanh(self.project_out(seq.transpose(0, 1))).reshape(b, t, self.n, 3)
        return y.permute(0, 1, 3, 2).reshape(b * t, 3, self.n)


class AdaIN(nn.Module):
    def __init__(self, channels):
        super().__init__()
        self.norm = nn.InstanceNorm1d(channels)
        self.scale = nn.Conv1d(3, channels, 1)
        self.bias = nn.Conv1d(3, channels, 1)

    def forward(self, x, identity):
        return self.norm(x) * self.scale(identity) + self.bias(identity)


class SPAdaINBlock(nn.Module):
    def __init__(self, c):
        super().__init__()
        self.norm1, self.norm2, self.norm_skip = AdaIN(c), AdaIN(c), AdaIN(c)
        self.conv1, self.conv2, self.conv_skip = nn.Conv1d(c, c, 1), nn.Conv1d(c, c, 1), nn.Conv1d(c, c, 1)

    def forward(self, x, identity):
        h = self.conv1(F.relu(self.norm1(x, identity)))
        h = self.conv2(F.relu(self.norm2(h, identity)))
        return h + self.conv_skip(F.relu(self.norm_skip(x, identity)))


class Decoder(nn.Module):
    def __init__(self, c):
        super().__init__()
        self.conv1, self.conv2 = nn.Conv1d(c, c, 1), nn.Conv1d(c, c // 2, 1)
        self.conv3, self.conv4 = nn.Conv1d(c // 2, c // 4, 1), nn.Conv1d(c // 4, 3, 1)
        self.norm1, self.norm2, self.norm3 = nn.InstanceNorm1d(c), nn.InstanceNorm1d(c // 2), nn.InstanceNorm1d(c // 4)
        self.block1, self.block2, self.block3 = SPAdaINBlock(c), SPAdaINBlock(c // 2), SPAdaINBlock(c // 4)

    def forward(self, z, identity):
        h = self.block1(self.norm1(self.conv1(z)), identity)
        h = self.block2(self.norm2(self.conv2(h)), identity)
        h = self.block3(self.norm3(self.conv3(h)), identity)
        return 2 * torch.tanh(self.conv4(h))


class Generator(nn.Module):
    def __init__(self, n, width, hidden, lstm_hidden, layers):
        super().__init__()
        self.spatial = SpatialEncoder(width)
        self.temporal = TemporalEncoder(n, hidden, lstm_hidden, layers)
        self.decoder = Decoder(width + 6)

    def forward(self, pose, identity):  # [B, T, N, 3], [B, N, 3]
        b, t, n, _ = pose.shape
        pose = 0.5 * pose
        frames = pose.reshape(b * t, n, 3).transpose(1, 2)
        ident = (0.5 * identity).transpose(1, 2).unsqueeze(1).expand(b, t, 3, n).reshape(b * t, 3, n)
        z = torch.cat([self.spatial(frames), self.temporal(pose), ident], 1)
        return self.decoder(z, ident).reshape(b, t, 3, n).transpose(2, 3)


class Discriminator(nn.Module):
    def __init__(self, n):
        super().__init__()
        self.net = nn.Sequential(nn.Linear(3 * n, 512), nn.ReLU(), nn.Linear(512, 128), nn.ReLU(), nn.Linear(128, 1),
                                 nn.Sigmoid())

    def forward(self, frames):  # [B, N, 3]
        return self.net((0.5 * frames).reshape(frames.shape[0], -1))


def intrinsic_loss(pred, identity, edges):
    i, j = edges[:, 0], edges[:, 1]
    rest = (identity[:, i] - identity[:, j]).norm(dim=-1)
    posed = (pred[:, :, i] - pred[:, :, j]).norm(dim=-1)
    return (posed / rest.unsqueeze(1) - 1).abs().mean()


def extrinsic_loss(pred, target, budget):
    b, t, n, _ = pred.shape
    p, g = pred.reshape(b * t, n, 3), target.reshape(b * t, n, 3)
    if n > budget:
        subset = torch.randperm(n)[:budget]
        p, g, n = p[:, subset], g[:, subset], budget
    upper = torch.triu(torch.ones(n, n, dtype=torch.bool), 1)
    d = (torch.cdist(p, p) - torch.cdist(g, g)) * upper
    return d.pow(2).sum((1, 2)).mean() / n


def strip_edges(n):
    """The edges of the C++ bench's connectivity: a strip of triangles (f, f+1, f+2)."""
    e = [(f, f + 1) for f in range(n - 1)] + [(f, f + 2) for f in range(n - 2)]
    return torch.tensor(e, dtype=torch.long)


def timed(fn, warmup, repeats):
    for _ in range(warmup):
        fn()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    times.sort()
    mid = len(times) // 2
    median = times[mid] if len(times) % 2 else 0.5 * (times[mid - 1] + times[mid])
    return {"median_ms": 1e3 * median, "min_ms": 1e3 * times[0], "max_ms": 1e3 * times[-1], "count": repeats}


def peak_rss_mib():
    """This process's own peak resident memory (VmHWM: its own since exec, unlike ru_maxrss)."""
    with open("/proc/self/status") as status:
        for line in status:
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024.0
    return -1.0


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--vertices", type=int, required=True)
    parser.add_argument("--width", type=int, default=1024)
    parser.add_argument("--window", type=int, default=4)
    parser.add_argument("--global-hidden", type=int, default=1024)
    parser.add_argument("--lstm-hidden", type=int, default=256)
    parser.add_argument("--lstm-layers", type=int, default=3)
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--warmup", type=int, default=1)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--extrinsic-budget", type=int, default=2048)
    args = parser.parse_args()
    if args.vertices < 3 or args.width < 4 or args.window < 1 or args.repeats < 1 or args.warmup < 0:
        sys.exit("pytorch_twin.py: --vertices >= 3, --width >= 4, --window >= 1, --repeats >= 1, --warmup >= 0")

    torch.set_num_threads(args.threads)
    torch.manual_seed(1)
    n, t = args.vertices, args.window
    g = Generator(n, args.width, args.global_hidden, args.lstm_hidden, args.lstm_layers)
    d = Discriminator(n)
    g_opt = torch.optim.Adam(g.parameters(), lr=1e-3, betas=(0.9, 0.999))
    d_opt = torch.optim.Adam(d.parameters(), lr=1e-3, betas=(0.9, 0.999))
    edges = strip_edges(n)
    pose, identity, target = 0.3 * torch.randn(1, t, n, 3), 0.3 * torch.randn(1, n, 3), 0.3 * torch.randn(1, t, n, 3)

    def inference():
        g.eval()
        with torch.no_grad():
            g(pose, identity)

    def step():
        g.train()
        d.train()
        b = pose.shape[0]
        with torch.no_grad():
            fake = g(pose, identity).reshape(b * t, n, 3)
        d_opt.zero_grad()
        real_p, fake_p = d(target.reshape(b * t, n, 3)), d(fake)
        d_loss = F.binary_cross_entropy(real_p, torch.ones_like(real_p)) + \
            F.binary_cross_entropy(fake_p, torch.zeros_like(fake_p))
        d_loss.backward()
        d_opt.step()
        g_opt.zero_grad()
        pred = g(pose, identity)
        adv = d(pred.reshape(b * t, n, 3))
        loss = (pred - target).pow(2).sum((1, 2, 3)).mean() + intrinsic_loss(pred, identity, edges) + \
            extrinsic_loss(pred, target, args.extrinsic_budget) + F.binary_cross_entropy(adv, torch.ones_like(adv))
        loss.backward()
        g_opt.step()

    result = {
        "torch": torch.__version__,
        "threads": torch.get_num_threads(),
        "vertices": n, "window": t, "width": args.width,
        "generator_parameters": sum(p.numel() for p in g.parameters()),
        "inference": timed(inference, args.warmup, args.repeats),
        "step": timed(step, args.warmup, args.repeats),
    }
    result["peak_rss_mib"] = peak_rss_mib()
    print(json.dumps(result))


if __name__ == "__main__":
    main()
