"""Building blocks shared by the alignment networks: the MLP convention and the gradient reversal layer."""

from collections.abc import Callable

import torch
from torch import nn


def mlp(in_dim: int, widths: list[int], act: Callable[[], nn.Module] = nn.ReLU) -> nn.Sequential:
    """Linear layers of output ``widths`` with ``act`` between them; the last layer stays linear, so a
    branch's output feeds the next Linear without a ReLU that could kill its few units."""
    layers: list[nn.Module] = []
    for i, width in enumerate(widths):
        if i:
            layers.append(act())
        layers.append(nn.Linear(in_dim, width))
        in_dim = width
    return nn.Sequential(*layers)


class GradReverse(torch.autograd.Function):
    """Identity forward, ``-scale * grad`` backward (Ganin & Lempitsky): the classifier after it learns to
    tell the domains apart while the encoders before it learn to make them indistinguishable."""

    @staticmethod
    def forward(ctx, x: torch.Tensor, scale: float) -> torch.Tensor:
        ctx.scale = scale
        return x.view_as(x)

    @staticmethod
    def backward(ctx, grad: torch.Tensor):
        return -ctx.scale * grad, None


def grad_reverse(x: torch.Tensor, scale: float = 1.0) -> torch.Tensor:
    return GradReverse.apply(x, scale)
