"""Training objective (paper eqs. infonce, recon, dann, final): L = L_CON + λ_rec L_REC + λ_adv L_ADV (+ λ_KL KL).

Each term follows the paper's equation literally: L_CON sums the H→R and R→H cross-entropies (not their
mean), L_REC and L_ADV sum the two domains' terms. The reconstruction error is a mean over the cells inside
the domain's sensing mask (the paper's Frobenius norm, divided by the number of masked cells so that its
scale does not depend on D).
"""

import torch
import torch.nn.functional as F

from lerobot_unitachand.alignment.config import LossConfig
from lerobot_unitachand.alignment.model import AlignOutputs, UniTacHandAligner


def info_nce(z_h: torch.Tensor, z_r: torch.Tensor, temperature: float) -> torch.Tensor:
    """Symmetric InfoNCE on cosine similarity; row i of each is a positive pair."""
    logits = F.normalize(z_h, dim=1) @ F.normalize(z_r, dim=1).T / temperature
    target = torch.arange(len(z_h), device=z_h.device)
    return F.cross_entropy(logits, target) + F.cross_entropy(logits.T, target)


def masked_mse(pred: torch.Tensor, target: torch.Tensor, mask: torch.Tensor | None) -> torch.Tensor:
    """Mean squared error over the columns selected by ``mask`` (all columns if None)."""
    if mask is None:
        return F.mse_loss(pred, target)
    return ((pred - target).square() * mask).sum() / (len(pred) * mask.sum())


def domain_adversarial(logits: dict[str, torch.Tensor]) -> torch.Tensor:
    """BCE of the domain classifier; human label 0, robot label 1."""
    return F.binary_cross_entropy_with_logits(logits["human"], torch.zeros_like(logits["human"])) + \
        F.binary_cross_entropy_with_logits(logits["robot"], torch.ones_like(logits["robot"]))


def gaussian_kl(mu: torch.Tensor, logvar: torch.Tensor) -> torch.Tensor:
    """KL(N(mu, sigma^2) || N(0, I)), summed over dimensions, mean over the batch."""
    return (-0.5 * (1 + logvar - mu.square() - logvar.exp()).sum(1)).mean()


def alignment_losses(
    model: UniTacHandAligner,
    out: AlignOutputs,
    targets: dict[str, torch.Tensor],
    masks: dict[str, torch.Tensor],
    cfg: LossConfig,
) -> dict[str, torch.Tensor]:
    """Named scalar terms and their weighted ``"total"``. ``targets`` holds the clean (un-noised) fields
    named by ``model.target_keys()``; ``masks`` the UV masks per domain (ignored for raw targets)."""
    terms = {"contrastive": info_nce(out.human.z, out.robot.z, cfg.temperature)}
    total = terms["contrastive"]
    if out.recon:
        keys = model.target_keys()
        for domain, pred in out.recon.items():
            mask = masks[domain] if model.cfg.recon_target == "uv" else None
            terms[f"recon_{domain}"] = masked_mse(pred, targets[keys[domain]], mask)
        terms["recon"] = sum(terms[f"recon_{d}"] for d in out.recon)
        total = total + cfg.rec_weight * terms["recon"]
    terms["adversarial"] = domain_adversarial(out.domain_logits)
    total = total + cfg.adv_weight * terms["adversarial"]
    if model.cfg.variational:
        terms["kl"] = gaussian_kl(out.human.mu, out.human.logvar) + gaussian_kl(out.robot.mu, out.robot.logvar)
        total = total + cfg.kl_weight * terms["kl"]
    terms["total"] = total
    return terms
