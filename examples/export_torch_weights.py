#!/usr/bin/env python3
"""Export PyTorch networks to limbic's weight format (see src/nn/interchange.rs).

A limbic network is an MLP: nn.Sequential(Linear, act, Linear, act, ..., Linear) with one
smooth hidden activation (nn.Tanh, nn.SiLU or nn.Softplus). Give the modules under limbic's
names -- "actor", "critic", "ensemble.0" ... "ensemble.4" -- and, if they were trained on
normalised data, the normalisers "state", "ensemble.input", "ensemble.output" as (mean, std):

    from export_torch_weights import export
    export("weights.json", {"actor": actor, "critic": critic},
           normalizers={"state": (mean, std)})

then build an FMU that starts from them:

    limbic fmu build --task cartpole --weights weights.json --out results/fmu

Run as a script it writes an untrained actor and critic at the cart-pole's sizes (5
observations, 1 action, 2 x 128 SiLU) to the file named on the command line. Needs a full
PyTorch installation (pip install torch).
"""
import json
import sys

import torch
from torch import nn

ACTIVATIONS = {nn.Tanh: "tanh", nn.SiLU: "silu", nn.Softplus: "softplus"}


def network(module: nn.Sequential) -> dict:
    """One nn.Sequential of Linear layers and one kind of activation, as limbic's JSON."""
    linears = [m for m in module if isinstance(m, nn.Linear)]
    acts = {ACTIVATIONS[type(m)] for m in module if type(m) in ACTIVATIONS}
    others = [m for m in module if not isinstance(m, nn.Linear) and type(m) not in ACTIVATIONS]
    if others or len(acts) > 1 or not linears:
        raise ValueError(f"not a limbic MLP: {module}")
    if isinstance(module[-1], tuple(ACTIVATIONS)):
        raise ValueError("the last layer must be linear")
    sizes = [linears[0].in_features] + [l.out_features for l in linears]
    layers = []
    for l in linears:
        w = l.weight.detach().to(torch.float64).cpu()
        b = l.bias.detach().to(torch.float64).cpu() if l.bias is not None else torch.zeros(l.out_features, dtype=torch.float64)
        layers.append({"weight": w.tolist(), "bias": b.tolist()})
    return {"sizes": sizes, "activation": acts.pop() if acts else "silu", "layers": layers}


def export(path: str, networks: dict, normalizers: dict | None = None) -> None:
    out = {"format": "limbic-weights", "version": 1, "networks": {}, "normalizers": {}}
    for name, module in networks.items():
        out["networks"][name] = network(module)
    for name, (mean, std) in (normalizers or {}).items():
        out["normalizers"][name] = {"mean": [float(v) for v in mean], "std": [float(v) for v in std]}
    with open(path, "w") as f:
        json.dump(out, f)  # Python writes floats with round-trip precision


def mlp(sizes, act=nn.SiLU):
    layers = []
    for k, (i, o) in enumerate(zip(sizes, sizes[1:])):
        layers.append(nn.Linear(i, o))
        if k < len(sizes) - 2:
            layers.append(act())
    return nn.Sequential(*layers).double()


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: export_torch_weights.py OUT.json")
    torch.manual_seed(0)
    export(sys.argv[1], {"actor": mlp([5, 128, 128, 1]), "critic": mlp([6, 128, 128, 1])})
    print(f"wrote {sys.argv[1]}")
