"""Tactile streams of the encoders: each maps one domain's tactile input to a ``tactile_dim`` feature.

* :class:`RegionMLPStream` (E_H^tac, A.2): one small MLP per glove region, concatenated, mixed.
* :class:`PatchCNNStream` (E_R^tac, A.2): one small CNN per Inspire patch, pooled to 4x4, concatenated,
  mixed. Patches of one shape run as a single grouped convolution (``groups`` = number of patches), which
  keeps their weights separate but costs one kernel launch per shape instead of one per patch.
* :class:`UVMapCNNStream` (§3.2 main text): a small CNN over a dense (S, S) UV image.

As in :func:`~lerobot_unitachand.alignment.layers.mlp`, ReLUs sit between layers and each stack ends linear
(pooling and the mixing MLP's first Linear follow), so a 1-channel patch map cannot die.
"""

import torch
import torch.nn.functional as F
from torch import nn

from lerobot_unitachand.alignment.layers import mlp


class RegionMLPStream(nn.Module):
    """Region ``"palm"`` uses ``palm_dims``; every other region (five fingers and ``bend``) ``finger_dims``."""

    def __init__(self, regions: dict[str, list[int]], finger_dims: list[int], palm_dims: list[int],
                 mix_hidden: list[int], out_dim: int):
        super().__init__()
        self.names = list(regions)
        self.branches = nn.ModuleDict()
        for name, idx in regions.items():
            self.register_buffer(f"idx_{name}", torch.as_tensor(idx, dtype=torch.long), persistent=False)
            self.branches[name] = mlp(len(idx), palm_dims if name == "palm" else finger_dims)
        cat_dim = sum((palm_dims if name == "palm" else finger_dims)[-1] for name in self.names)
        self.mix = mlp(cat_dim, [*mix_hidden, out_dim])
        self.out_dim = out_dim

    def forward(self, glove: torch.Tensor) -> torch.Tensor:
        parts = [self.branches[name](glove.index_select(1, getattr(self, f"idx_{name}"))) for name in self.names]
        return self.mix(torch.cat(parts, dim=1))


def grid_index(patch: dict) -> torch.Tensor:
    """Index into the robot vector of each cell of the patch's grid, row-major: registers walk the grid
    row by row (``storage`` "row_major", the default) or column by column ("column_major", the palm)."""
    rows, cols = patch["rows"], patch["cols"]
    k = torch.arange(rows * cols)
    k = k.view(rows, cols) if patch.get("storage", "row_major") == "row_major" else k.view(cols, rows).T
    return patch["offset"] + k.flatten()


class _PatchGroup(nn.Module):
    """All patches of one (rows, cols) shape: a grouped conv stack, one group per patch."""

    def __init__(self, patches: list[dict], specs: list[list[int]], pool: int):
        super().__init__()
        n, rows, cols = len(patches), patches[0]["rows"], patches[0]["cols"]
        self.register_buffer("idx", torch.cat([grid_index(p) for p in patches]), persistent=False)
        self.shape = (n, rows, cols)
        layers: list[nn.Module] = []
        c_in, h, w = 1, rows, cols
        for i, (c_out, k, s) in enumerate(specs):
            if i:
                layers.append(nn.ReLU())
            layers.append(nn.Conv2d(n * c_in, n * c_out, k, s, groups=n))
            c_in, h, w = c_out, (h - k) // s + 1, (w - k) // s + 1
            if h < 1 or w < 1:
                raise ValueError(f"robot_conv_specs[{rows}x{cols}] layer {i} ({c_out}, k={k}, s={s}) shrinks the patch to nothing")
        self.convs = nn.Sequential(*layers)
        # adaptive average pooling of an (h, w) map as one matmul: ~2x faster than the pooling kernel here
        basis = torch.eye(h * w).view(h * w, 1, h, w)
        self.register_buffer("pool", F.adaptive_avg_pool2d(basis, pool).view(h * w, pool * pool), persistent=False)
        self.out_dim = n * c_in * pool * pool

    def forward(self, robot: torch.Tensor) -> torch.Tensor:
        x = robot.index_select(1, self.idx).view(robot.shape[0], *self.shape)
        return (self.convs(x).flatten(2) @ self.pool).flatten(1)


class PatchCNNStream(nn.Module):
    """``conv_specs`` maps a patch shape ``"RxC"`` to its conv layers ``[C_out, kernel, stride]``."""

    def __init__(self, patches: list[dict], conv_specs: dict[str, list[list[int]]], pool: int,
                 mix_hidden: list[int], out_dim: int):
        super().__init__()
        by_shape: dict[str, list[dict]] = {}
        for p in patches:
            by_shape.setdefault(f"{p['rows']}x{p['cols']}", []).append(p)
        unknown = sorted(set(by_shape) - set(conv_specs))
        if unknown:
            raise ValueError(f"robot patch shapes {unknown} have no entry in ModelConfig.robot_conv_specs (has {sorted(conv_specs)})")
        self.groups = nn.ModuleDict({
            key: _PatchGroup(ps, conv_specs[key], pool)
            for key, ps in by_shape.items()
        })
        self.mix = mlp(sum(g.out_dim for g in self.groups.values()), [*mix_hidden, out_dim])
        self.out_dim = out_dim

    def forward(self, robot: torch.Tensor) -> torch.Tensor:
        return self.mix(torch.cat([g(robot) for g in self.groups.values()], dim=1))


class UVMapCNNStream(nn.Module):
    """Stride-2 3x3 convs of widths ``channels``, pooled to ``pool``x``pool``, mixed to ``out_dim``."""

    def __init__(self, channels: list[int], pool: int, mix_hidden: list[int], out_dim: int):
        super().__init__()
        layers: list[nn.Module] = []
        c_in = 1
        for i, c_out in enumerate(channels):
            if i:
                layers.append(nn.ReLU())
            layers.append(nn.Conv2d(c_in, c_out, 3, 2, 1))
            c_in = c_out
        self.convs = nn.Sequential(*layers)
        self.pool = pool
        self.mix = mlp(c_in * pool * pool, [*mix_hidden, out_dim])
        self.out_dim = out_dim

    def forward(self, uvmap: torch.Tensor) -> torch.Tensor:
        return self.mix(F.adaptive_avg_pool2d(self.convs(uvmap.unsqueeze(1)), self.pool).flatten(1))
