"""What a trained aligner does on the validation frames (unseen objects): retrieval, cosine similarities,
domain confusion, reconstruction per hand region, cross-domain reconstruction and latent linearity (paper
appendices B.3 and C), next to the UV-Direct baseline (no learned alignment: the two compact UV vectors
compared directly) on the same frames.

The validation frames go through the model once (:func:`encode`); every number and figure is computed from
that :class:`EncodedSplit` so the report and the figures can never disagree.
"""

from dataclasses import dataclass

import torch
import torch.nn.functional as F

from lerobot_unitachand.alignment.data import FINGERS, PairedTensors
from lerobot_unitachand.alignment.model import UniTacHandAligner
from lerobot_unitachand.alignment.retrieval import frame_positions, retrieval_metrics

REGIONS = (*FINGERS, "palm")
# decoder output -> (decoder domain, encoder domain) it is computed from
RECONSTRUCTIONS = {"human": ("human", "human"), "robot": ("robot", "robot"),
                   "robot_from_human": ("robot", "human"), "human_from_robot": ("human", "robot")}


@dataclass
class EncodedSplit:
    """Validation frames pushed through the model, in ``idx`` order."""

    idx: torch.Tensor  # frame indices into the PairedTensors
    trajectory: torch.Tensor
    position: torch.Tensor  # frame index within its trajectory
    object_id: torch.Tensor
    z_h: torch.Tensor
    z_r: torch.Tensor
    domain_logits: dict[str, torch.Tensor]
    recon: dict[str, torch.Tensor]  # RECONSTRUCTIONS keys the model's decoders allow
    targets: dict[str, torch.Tensor]  # "human"/"robot": what each decoder reconstructs
    masks: dict[str, torch.Tensor | None]  # UV masks per domain (None for raw targets)
    uv_h: torch.Tensor
    uv_r: torch.Tensor


@torch.no_grad()
def encode(model: UniTacHandAligner, data: PairedTensors, idx: torch.Tensor | None = None,
           batch_size: int = 4096) -> EncodedSplit:
    """Un-augmented forward pass of frames ``idx`` (default: the validation split)."""
    model.eval()
    idx = data.is_val.nonzero().squeeze(1) if idx is None else idx
    if len(idx) == 0:
        raise ValueError("diagnostics need validation frames: the validation split is empty")
    keys, targets = model.input_keys(), model.target_keys()
    names = sorted({*[k for pair in keys.values() for k in pair], *targets.values(), "uv_human", "uv_robot"})
    parts: dict[str, list[torch.Tensor]] = {}
    for start in range(0, len(idx), batch_size):
        batch = data.take(idx[start : start + batch_size], names)
        out = model(batch)
        z = {"human": out.human.z, "robot": out.robot.z}
        got = {"z_h": z["human"], "z_r": z["robot"], "logit_h": out.domain_logits["human"],
               "logit_r": out.domain_logits["robot"], **{f"target_{d}": batch[k] for d, k in targets.items()},
               "uv_h": batch["uv_human"], "uv_r": batch["uv_robot"]}
        for name, (decoder, source) in RECONSTRUCTIONS.items():
            if decoder in model.decoders:
                got[f"recon_{name}"] = model.decode(decoder, z[source])
        for name, value in got.items():
            parts.setdefault(name, []).append(value)
    cat = {name: torch.cat(values) for name, values in parts.items()}
    uv = model.cfg.recon_target == "uv"
    return EncodedSplit(
        idx=idx, trajectory=data.trajectory[idx], position=frame_positions(data.trajectory)[idx],
        object_id=data.object_id[idx], z_h=cat["z_h"], z_r=cat["z_r"],
        domain_logits={"human": cat["logit_h"], "robot": cat["logit_r"]},
        recon={name: cat[f"recon_{name}"] for name in RECONSTRUCTIONS if f"recon_{name}" in cat},
        targets={"human": cat["target_human"], "robot": cat["target_robot"]},
        masks={"human": data.uv_mask_human if uv else None, "robot": data.uv_mask_robot if uv else None},
        uv_h=cat["uv_h"], uv_r=cat["uv_r"],
    )


def region_indices(data: PairedTensors, key: str) -> dict[str, torch.Tensor]:
    """Hand region -> indices into the vector ``key`` ("uv", "glove" or "robot"): each finger's group
    (``AlignStructure.finger_groups``), ``palm`` = every index no finger claims."""
    s = data.structure
    size = {"uv": s.uv_dim, "glove": s.glove_dim, "robot": s.robot_dim}[key]
    claimed = torch.zeros(size, dtype=torch.bool)
    regions = {}
    for finger in FINGERS:
        idx = torch.as_tensor(s.finger_groups.get(finger, {}).get(key, []), dtype=torch.long)
        claimed[idx] = True
        regions[finger] = idx
    regions["palm"] = (~claimed).nonzero().squeeze(1)
    return regions


def region_errors(pred: torch.Tensor, target: torch.Tensor, regions: dict[str, torch.Tensor],
                  mask: torch.Tensor | None) -> dict[str, float]:
    """Mean squared error per region (and ``all``) over the cells inside ``mask``; NaN for a region the
    mask leaves empty."""
    keep = torch.ones(pred.shape[1], dtype=torch.bool) if mask is None else mask.cpu()
    sq = (pred - target).square()
    out = {}
    for name, idx in {**regions, "all": torch.arange(pred.shape[1])}.items():
        idx = idx[keep[idx]]
        out[name] = float(sq[:, idx].mean()) if len(idx) else float("nan")
    return out


def chance_top1(enc: EncodedSplit, window: int) -> float:
    """Expected top-1 accuracy of a random ranking: matches in the ±window zone / frames."""
    length = torch.zeros(int(enc.trajectory.max()) + 1, dtype=torch.long)
    length.index_add_(0, enc.trajectory, torch.ones_like(enc.trajectory))
    last = length[enc.trajectory] - 1
    zone = torch.minimum(enc.position + window, last) - torch.clamp(enc.position - window, min=0) + 1
    return float(zone.float().mean()) / len(enc.idx)


def domain_accuracy(enc: EncodedSplit) -> float:
    """Domain classifier accuracy on E(d) of both domains; 0.5 = the domains are indistinguishable."""
    right = (enc.domain_logits["human"] < 0).sum() + (enc.domain_logits["robot"] > 0).sum()
    return float(right) / (2 * len(enc.idx))


def contact_pairs(enc: EncodedSplit, n_pairs: int, seed: int) -> torch.Tensor:
    """(n, 2) positions into ``enc`` of random frame pairs from different trajectories, both touching
    (robot UV non-zero): averaging two empty maps would test nothing."""
    touching = (enc.uv_r.sum(1) > 0).nonzero().squeeze(1)
    if len(touching) < 2 or len(enc.trajectory[touching].unique()) < 2:
        return torch.empty(0, 2, dtype=torch.long)
    g = torch.Generator().manual_seed(seed)
    a, b = (touching[torch.randint(len(touching), (4 * n_pairs,), generator=g)] for _ in range(2))
    apart = enc.trajectory[a] != enc.trajectory[b]
    return torch.stack([a[apart], b[apart]], 1)[:n_pairs]


def linearity(model: UniTacHandAligner, enc: EncodedSplit, n_pairs: int = 512, seed: int = 0) -> dict[str, float] | None:
    """Appendix C: D_R of the mean of two human latents vs the mean of the two true robot targets.

    Baselines on the same pairs: the mean of the two decodings (what a linear decoder would give), one
    endpoint's decoding alone, and the mean map of an unrelated random pair (chance)."""
    if "robot_from_human" not in enc.recon:
        return None
    pairs = contact_pairs(enc, n_pairs, seed)
    if len(pairs) == 0:
        return None
    i, j = pairs.T
    truth = (enc.targets["robot"][i] + enc.targets["robot"][j]) / 2
    decoded = enc.recon["robot_from_human"]
    with torch.no_grad():
        from_mean = model.decode("robot", (enc.z_h[i] + enc.z_h[j]) / 2)
    shuffle = torch.randperm(len(i), generator=torch.Generator().manual_seed(seed + 1))
    keep = enc.masks["robot"]

    def err(pred: torch.Tensor) -> float:
        return region_errors(pred, truth, {}, keep)["all"]

    return {"pairs": len(i), "latent_mean": err(from_mean), "mean_of_decodes": err((decoded[i] + decoded[j]) / 2),
            "endpoint": err(decoded[i]), "random_pair": err(truth[shuffle])}


def diagnostics(model: UniTacHandAligner, data: PairedTensors, window: int = 2, seed: int = 0,
                enc: EncodedSplit | None = None) -> dict:
    """The whole report as JSON-ready nested dicts: ``unitachand``, ``uv_direct`` and ``split`` sections."""
    enc = enc or encode(model, data)
    train_objects = set(data.object_id[~data.is_val].tolist())
    val_objects = set(enc.object_id.tolist())
    split = {"frames": len(enc.idx), "trajectories": len(enc.trajectory.unique()), "objects": len(val_objects),
             "objects_seen_in_training": len(val_objects & train_objects), "window": window,
             "chance_top1": chance_top1(enc, window)}
    ours = {**retrieval_metrics(enc.z_h, enc.z_r, enc.trajectory, enc.position, window),
            "domain_acc": domain_accuracy(enc)}
    direct = retrieval_metrics(enc.uv_h, enc.uv_r, enc.trajectory, enc.position, window)
    keys = model.target_keys()
    space = {"uv_human": "uv", "uv_robot": "uv", "glove": "glove", "robot": "robot"}
    train_mean = {d: getattr(data, keys[d])[~data.is_val].mean(0) for d in ("human", "robot")}
    recon, baseline = {}, {}
    for name, (decoder, _) in RECONSTRUCTIONS.items():
        regions = region_indices(data, space[keys[decoder]])
        target, mask = enc.targets[decoder], enc.masks[decoder]
        if name in enc.recon:
            recon[name] = region_errors(enc.recon[name], target, regions, mask)
        if name in ("human", "robot"):
            baseline[f"train_mean_{name}"] = region_errors(train_mean[name].expand_as(target), target, regions, mask)
    ours["reconstruction"] = recon
    ours["linearity"] = linearity(model, enc, seed=seed)
    if model.cfg.recon_target == "uv":  # UV-Direct's cross-domain "reconstruction" is the human map itself
        direct["reconstruction"] = {"robot_from_human": region_errors(
            enc.uv_h, enc.uv_r, region_indices(data, "uv"), data.uv_mask_robot)}
    return {"split": split, "unitachand": ours, "uv_direct": direct, "baselines": baseline}


def trajectory_similarity(enc: EncodedSplit, trajectory: int | None = None) -> tuple[int, torch.Tensor, torch.Tensor]:
    """(trajectory, cosine matrix of its human (columns) vs robot (rows) latents, same for the raw UV
    vectors) in frame order; default: the longest validation trajectory."""
    if trajectory is None:
        ids, counts = enc.trajectory.unique(return_counts=True)
        trajectory = int(ids[counts.argmax()])
    rows = (enc.trajectory == trajectory).nonzero().squeeze(1)
    if len(rows) == 0:
        raise ValueError(f"trajectory {trajectory} has no validation frames")
    rows = rows[enc.position[rows].argsort()]

    def cos(h: torch.Tensor, r: torch.Tensor) -> torch.Tensor:
        return F.normalize(r[rows].float(), dim=1) @ F.normalize(h[rows].float(), dim=1).T

    return trajectory, cos(enc.z_h, enc.z_r), cos(enc.uv_h, enc.uv_r)


def peak_pairs(enc: EncodedSplit, n: int) -> list[tuple[int, int]]:
    """Up to ``n`` disjoint pairs of positions into ``enc``: each trajectory's frame of most robot contact,
    paired with another object's (two distinct grasps, as in App. C's figures)."""
    peaks = []
    for t in enc.trajectory.unique():
        rows = (enc.trajectory == t).nonzero().squeeze(1)
        peak = int(rows[enc.uv_r[rows].sum(1).argmax()])
        if enc.uv_r[peak].sum() > 0:
            peaks.append(peak)
    pairs, used = [], set()
    for a in peaks:
        for b in peaks:
            if len(pairs) < n and not {a, b} & used and enc.object_id[a] != enc.object_id[b]:
                pairs.append((a, b))
                used |= {a, b}
    return pairs
