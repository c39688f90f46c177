#!/usr/bin/env bash
# Creates the project-local Python environment .venv (if missing) and installs the pinned
# requirements of tests/python/requirements.txt (again only when that file changed).
# Usage: scripts/venv.sh   (prints nothing on success when already up to date)
set -euo pipefail
cd "$(dirname "$0")/.."

requirements=tests/python/requirements.txt
python=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
    echo "scripts/venv.sh: creating .venv with $($python --version 2>&1)" >&2
    "$python" -m venv .venv
fi
stamp=.venv/.requirements.sha256
wanted=$(sha256sum "$requirements" | cut -d' ' -f1)
if [ "$(cat "$stamp" 2>/dev/null)" != "$wanted" ]; then
    echo "scripts/venv.sh: installing $requirements into .venv" >&2
    .venv/bin/python -m pip install --quiet --disable-pip-version-check -r "$requirements"
    echo "$wanted" > "$stamp"
fi
