#!/usr/bin/env bash
# Create bench/.venv and install the pinned peer tools (numpy, scipy, opentorsion, python-control + slycot).
# Idempotent: an existing venv is reused; pip does nothing when the pins are met.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
venv="$here/.venv"
py="${PYTHON:-python3}"

if ! "$py" -c 'import sys; sys.exit(0 if sys.version_info >= (3, 11) else 1)'; then
    echo "setup_peers: $py is $("$py" --version 2>&1); Python >= 3.11 is needed (tomllib)" >&2
    exit 1
fi
if [ ! -x "$venv/bin/python" ]; then
    echo "setup_peers: creating $venv"
    "$py" -m venv "$venv"
fi
if "$venv/bin/python" - "$here/requirements.txt" <<'PY'
import sys
from importlib.metadata import version, PackageNotFoundError
ok = True
for line in open(sys.argv[1]):
    line = line.split("#")[0].strip()
    if not line:
        continue
    name, _, want = line.partition("==")
    try:
        ok &= (not want) or version(name) == want
    except PackageNotFoundError:
        ok = False
sys.exit(0 if ok else 1)
PY
then
    echo "setup_peers: $venv already has the pinned packages"
else
    echo "setup_peers: installing pinned packages into $venv"
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r "$here/requirements.txt"
fi
"$venv/bin/python" -c 'import numpy, scipy, opentorsion, control, slycot; from importlib.metadata import version as v; print("setup_peers: numpy", numpy.__version__, "scipy", scipy.__version__, "opentorsion", v("opentorsion"))'
