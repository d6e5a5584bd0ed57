"""Epoch time of the DeepSDF training in PyTorch (CPU), for comparison with
`cargo run --release -p meridian-neural-sdf --example epoch_timing` in the same run.

    python xtask/py/bench_neural_sdf.py DATA_DIR MODEL.safetensors THREADS EPOCHS BATCH

DATA_DIR holds points.npy, sdf.npy, shape.npy (TrainingData::save); the model gives the initial
weights and settings. Prints the median epoch time and the peak RSS.
"""

import json
import os
import resource
import statistics
import sys
import time

import numpy as np
import torch

sys.path.insert(0, os.path.dirname(__file__))
from refs_neural_sdf import Decoder, read_safetensors  # noqa: E402


def main():
    data_dir, model_path, threads, epochs, batch = sys.argv[1:6]
    torch.set_num_threads(int(threads))
    settings = json.load(open(model_path.replace(".safetensors", ".json")))
    tp = settings["train"]
    tensors = read_safetensors(model_path)
    net = Decoder(tensors, settings["architecture"])
    latents = torch.nn.Parameter(tensors["latents"].clone())
    pts = torch.from_numpy(np.load(os.path.join(data_dir, "points.npy")).astype(np.float32))
    sdf = torch.from_numpy(np.load(os.path.join(data_dir, "sdf.npy")).astype(np.float32))
    shape = torch.from_numpy(np.load(os.path.join(data_dir, "shape.npy")).astype(np.int64))
    n = len(sdf)
    batch = n if int(batch) == 0 else min(int(batch), n)
    opt = torch.optim.Adam(
        [{"params": net.parameters(), "lr": tp["lr_net"]}, {"params": [latents], "lr": tp["lr_latent"]}]
    )
    times = []
    for _ in range(int(epochs)):
        t = time.perf_counter()
        for lo in range(0, n, batch):
            idx = slice(lo, min(lo + batch, n))
            z = latents[shape[idx]]
            f = net(torch.cat([z, pts[idx]], 1))
            delta = tp["delta"]
            loss = (torch.clamp(f, -delta, delta) - torch.clamp(sdf[idx], -delta, delta)).abs().mean()
            loss = loss + tp["latent_reg"] * z.norm(dim=1).mean()
            opt.zero_grad()
            loss.backward()
            opt.step()
        times.append(time.perf_counter() - t)
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"torch {torch.__version__}: {n} samples, batch {batch}, {threads} threads: "
          f"median epoch {statistics.median(times):.3f} s over {epochs}, peak RSS {rss:.0f} MB")


if __name__ == "__main__":
    main()
