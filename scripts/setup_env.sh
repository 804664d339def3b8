#!/usr/bin/env bash
# Create (or reuse) .venv with Python 3.12 and install every distribution of this repo, editable, so that
# stock lerobot-* CLIs discover our plugins. Re-installs only when a pyproject.toml changed.
set -euo pipefail
cd "$(dirname "$0")/.."

find_python() {
    if [ -n "${PYTHON:-}" ]; then echo "$PYTHON"; return; fi
    if command -v pyenv >/dev/null 2>&1 && pyenv which python >/dev/null 2>&1; then
        local p; p=$(pyenv which python)
        if "$p" -c 'import sys; sys.exit(sys.version_info[:2] != (3, 12))'; then echo "$p"; return; fi
    fi
    if command -v python3.12 >/dev/null 2>&1; then command -v python3.12; return; fi
    echo "error: Python 3.12 not found (install it with pyenv; .python-version selects it)" >&2
    exit 1
}

if [ ! -x .venv/bin/python ]; then
    echo "[setup] creating .venv"
    "$(find_python)" -m venv .venv
    .venv/bin/pip install -q --upgrade pip
fi

dists=(.)
for d in policies robots; do [ -f "$d/pyproject.toml" ] && dists+=("$d"); done
stamp=$(cat "${dists[@]/%//pyproject.toml}" | sha256sum | cut -d' ' -f1)
if [ "$(cat .venv/.setup-stamp 2>/dev/null)" != "$stamp" ]; then
    echo "[setup] installing ${dists[*]} (editable; first run downloads lerobot + torch, several GB)"
    args=(); for d in "${dists[@]}"; do args+=(-e "$d"); done
    .venv/bin/pip install -q "${args[@]}" pytest
    echo "$stamp" > .venv/.setup-stamp
fi
