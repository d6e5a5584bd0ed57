"""PyTorch reference of meridian-neural-sdf's training: the same network, data, initial weights,
loss and optimiser, trained for the epochs of init.json at each clamp delta of DELTAS; writes
torch_losses.json (one run per delta) and the area's entry of ../manifest.json.

Inputs (written by `cargo xtask refs --area neural-sdf`, which then runs this script):
points.npy [n,3], sdf.npy [n], shape.npy [n], init.safetensors + init.json (the model files).

    target/peers-venv/bin/python xtask/py/refs_neural_sdf.py testdata/reference/neural-sdf
"""

import json
import os
import struct
import sys

import numpy as np
import torch

sys.path.insert(0, os.path.dirname(__file__))
import refs_common  # noqa: E402

# DeepSDF's clamp (the library's default) and the original project's.
DELTAS = [0.1, 1.0]


def read_safetensors(path):
    with open(path, "rb") as f:
        buf = f.read()
    (n,) = struct.unpack("<Q", buf[:8])
    header = json.loads(buf[8 : 8 + n])
    base = 8 + n
    out = {}
    for name, info in header.items():
        if name == "__metadata__":
            continue
        assert info["dtype"] == "F32", name
        lo, hi = info["data_offsets"]
        out[name] = torch.from_numpy(
            np.frombuffer(buf[base + lo : base + hi], dtype="<f4").reshape(info["shape"]).copy()
        )
    return out


class Decoder(torch.nn.Module):
    """DeepSDF's decoder as meridian-neural-sdf builds it (no weight norm, no dropout)."""

    def __init__(self, tensors, arch):
        super().__init__()
        self.skip = arch["skip"]
        self.layers = torch.nn.ModuleList()
        for l in range(arch["layers"] + 1):
            w = tensors[f"l{l}.weight"]
            lin = torch.nn.Linear(w.shape[1], w.shape[0])
            with torch.no_grad():
                lin.weight.copy_(w)
                lin.bias.copy_(tensors[f"l{l}.bias"])
            self.layers.append(lin)

    def forward(self, inp):
        x = inp
        last = len(self.layers) - 1
        for l, lin in enumerate(self.layers):
            if l == self.skip:
                x = torch.cat([x, inp], 1)
            x = lin(x)
            x = torch.tanh(x) if l == last else torch.relu(x)
        return x[:, 0]


def train(tensors, arch, tp, pts, sdf, shape, delta):
    """The epoch losses and the batch losses of one training run at clamp `delta`."""
    net = Decoder(tensors, arch)
    latents = torch.nn.Parameter(tensors["latents"].clone())
    n = len(sdf)
    opt = torch.optim.Adam(
        [{"params": net.parameters(), "lr": tp["lr_net"]}, {"params": [latents], "lr": tp["lr_latent"]}]
    )
    lam = tp["latent_reg"]
    batch = n if tp["batch_size"] == 0 else min(tp["batch_size"], n)
    epoch_losses, step_losses = [], []
    for epoch in range(tp["epochs"]):
        if tp["schedule_every"]:
            factor = tp["schedule_factor"] ** (epoch // tp["schedule_every"])
            opt.param_groups[0]["lr"] = tp["lr_net"] * factor
            opt.param_groups[1]["lr"] = tp["lr_latent"] * factor
        total = 0.0
        for lo in range(0, n, batch):
            idx = slice(lo, min(lo + batch, n))
            z = latents[shape[idx]]
            f = net(torch.cat([z, pts[idx]], 1))
            data_term = (torch.clamp(f, -delta, delta) - torch.clamp(sdf[idx], -delta, delta)).abs().mean()
            loss = data_term + lam * z.norm(dim=1).mean()
            opt.zero_grad()
            loss.backward()
            opt.step()
            step_losses.append(loss.item())
            total += loss.item() * (idx.stop - idx.start)
        epoch_losses.append(total / n)
        print(f"delta {delta}: epoch {epoch}: {epoch_losses[-1]:.8f}")
    return batch, epoch_losses, step_losses


def main():
    d = sys.argv[1]
    torch.set_num_threads(1)
    settings = json.load(open(os.path.join(d, "init.json")))
    arch, tp = settings["architecture"], settings["train"]
    assert not arch["weight_norm"] and arch["dropout"] == 0.0
    assert not tp["reshuffle"], "the reference walks the stored order"
    tensors = read_safetensors(os.path.join(d, "init.safetensors"))
    pts = torch.from_numpy(np.load(os.path.join(d, "points.npy")).astype(np.float32))
    sdf = torch.from_numpy(np.load(os.path.join(d, "sdf.npy")).astype(np.float32))
    shape = torch.from_numpy(np.load(os.path.join(d, "shape.npy")).astype(np.int64))
    runs = []
    for delta in DELTAS:
        batch, epoch_losses, step_losses = train(tensors, arch, tp, pts, sdf, shape, delta)
        runs.append({"delta": delta, "epoch_losses": epoch_losses, "step_losses": step_losses})
    out = {
        "peer": f"torch {torch.__version__} (CPU, 1 thread)",
        "samples": len(sdf),
        "batch": batch,
        "runs": runs,
    }
    with open(os.path.join(d, "torch_losses.json"), "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")
    refs_common.finish("neural-sdf", os.path.dirname(os.path.abspath(d)), ["torch", "numpy"], [])


if __name__ == "__main__":
    main()
