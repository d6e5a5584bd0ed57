"""Peer of the neural-sdf benchmark case `sdf_epoch`: one DeepSDF training epoch in PyTorch
(CPU, every core), on the samples and initial model the Meridian side's setup wrote to
target/bench-data/neural-sdf-epoch (`xtask/src/bench/neural_sdf.rs`; it runs first in a bench
run). The same network (refs_neural_sdf.Decoder), loss, batches of 16,384 in the stored order and
Adam; each timed call is one epoch, the model carrying on from the previous call.

    python xtask/py/bench_neural_sdf.py epoch_torch INPUT RUNS
"""

import json
import os
import sys

import numpy as np
import torch

sys.path.insert(0, os.path.dirname(__file__))
import bench_common  # noqa: E402
from refs_neural_sdf import Decoder, read_safetensors  # noqa: E402

EPOCH_DIR = os.path.join(os.path.dirname(__file__), "..", "..", "target", "bench-data", "neural-sdf-epoch")
BATCH = 16384


def epoch_torch(_path):
    torch.set_num_threads(len(os.sched_getaffinity(0)))
    d = EPOCH_DIR
    settings = json.load(open(os.path.join(d, "init.json")))
    tp = settings["train"]
    tensors = read_safetensors(os.path.join(d, "init.safetensors"))
    net = Decoder(tensors, settings["architecture"])
    latents = torch.nn.Parameter(tensors["latents"].clone())
    pts = torch.from_numpy(np.load(os.path.join(d, "points.npy")).astype(np.float32))
    sdf = torch.from_numpy(np.load(os.path.join(d, "sdf.npy")).astype(np.float32))
    shape = torch.from_numpy(np.load(os.path.join(d, "shape.npy")).astype(np.int64))
    n = len(sdf)
    opt = torch.optim.Adam(
        [{"params": net.parameters(), "lr": tp["lr_net"]}, {"params": [latents], "lr": tp["lr_latent"]}]
    )
    delta, lam = tp["delta"], tp["latent_reg"]

    def run():
        for lo in range(0, n, BATCH):
            idx = slice(lo, min(lo + BATCH, n))
            z = latents[shape[idx]]
            f = net(torch.cat([z, pts[idx]], 1))
            loss = (torch.clamp(f, -delta, delta) - torch.clamp(sdf[idx], -delta, delta)).abs().mean()
            loss = loss + lam * z.norm(dim=1).mean()
            opt.zero_grad()
            loss.backward()
            opt.step()

    return run


CASES = {"epoch_torch": epoch_torch}

if __name__ == "__main__":
    bench_common.main(CASES, sys.argv[1:])
