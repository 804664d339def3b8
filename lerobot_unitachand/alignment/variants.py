"""The ablation variants of App. B as overrides of the paper's recipe, and the paired-data budgets.

Plain data, importable without torch (the CLI lists the names in its help).
"""

NO_INTERP = ["--aug.p_interp_full=0", "--aug.p_interp_fingers=0"]
# name -> (paper's label, overrides of the recipe)
VARIANTS: dict[str, tuple[str, list[str]]] = {
    "full": ("UniTacHand (dual UV decoders, full augmentation)", []),
    "no_linear_aug": ("w/o Linear Aug", NO_INTERP),
    "no_aug": ("w/o Aug", [*NO_INTERP, "--aug.p_noise=0", "--aug.p_dropout=0"]),
    "human_decoder": ("Human-only decoder", ["--model.decoders=human"]),
    "robot_decoder": ("DexHand-only decoder", ["--model.decoders=robot"]),
    "no_decoder": ("w/o UV decoder", ["--model.decoders=none"]),
    "raw_decoder": ("Raw Tactile decoder", ["--model.recon_target=raw"]),
    "contrastive_vae": ("ContrastiveVAE baseline", ["--model.variational=true"]),
}
BUDGET_MINUTES = (1.0, 2.5, 5.0, 10.0)
FPS = 40


def budget_name(minutes: float) -> str:
    """Run name of a budget point, as ``--only`` takes it."""
    return f"budget_{minutes:g}min"
