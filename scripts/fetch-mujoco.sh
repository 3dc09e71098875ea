#!/usr/bin/env bash
# Fetch MuJoCo 3.17.0's shared library from the official `mujoco==3.17.0` wheel on PyPI and
# unpack only the library into .mujoco/lib/ (git-ignored). Idempotent: does nothing when the
# library is already there.
set -euo pipefail

VERSION=3.17.0
root=$(cd "$(dirname "$0")/.." && pwd)
dest="$root/.mujoco/lib"
lib="libmujoco.so.$VERSION"

if [ -f "$dest/$lib" ] && [ -L "$dest/libmujoco.so" ]; then
  echo "fetch-mujoco: MuJoCo $VERSION already in $dest"
  exit 0
fi

case "$(uname -m)" in
  x86_64 | amd64) platform=manylinux_2_28_x86_64 ;;
  aarch64 | arm64) platform=manylinux_2_28_aarch64 ;;
  *) echo "fetch-mujoco: unsupported architecture $(uname -m) (x86_64 and aarch64 are supported)" >&2; exit 1 ;;
esac

pip=""
for candidate in "python3 -m pip" "python -m pip" pip3 pip; do
  if $candidate --version >/dev/null 2>&1; then pip=$candidate; break; fi
done
if [ -z "$pip" ]; then
  echo "fetch-mujoco: pip is required to download the mujoco==$VERSION wheel." >&2
  echo "  Install it, e.g. on Debian/Ubuntu: sudo apt-get install python3-pip" >&2
  echo "  or: python3 -m ensurepip --upgrade" >&2
  exit 1
fi

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

echo "fetch-mujoco: downloading mujoco==$VERSION ($platform) with $pip"
# Wheels are tagged per CPython version; any one of them carries the same libmujoco.
$pip download --no-deps --only-binary=:all: --platform "$platform" \
  --python-version 3.11 --implementation cp --abi cp311 \
  -d "$tmp" "mujoco==$VERSION" >"$tmp/pip.log" 2>&1 || {
  cat "$tmp/pip.log" >&2
  echo "fetch-mujoco: pip download of mujoco==$VERSION failed" >&2
  exit 1
}
wheel=$(ls "$tmp"/mujoco-*.whl | head -n 1)

python_bin=""
for candidate in python3 python; do
  if command -v "$candidate" >/dev/null 2>&1; then python_bin=$candidate; break; fi
done

mkdir -p "$dest"
# A wheel is a zip archive; extract only the shared library.
"$python_bin" - "$wheel" "$dest" "$lib" <<'PY'
import sys, zipfile, os, shutil
wheel, dest, lib = sys.argv[1:4]
with zipfile.ZipFile(wheel) as z:
    names = [n for n in z.namelist() if os.path.basename(n) == lib]
    if not names:
        sys.exit(f"fetch-mujoco: {lib} not found in {os.path.basename(wheel)}")
    with z.open(names[0]) as src, open(os.path.join(dest, lib + ".part"), "wb") as out:
        shutil.copyfileobj(src, out)
os.replace(os.path.join(dest, lib + ".part"), os.path.join(dest, lib))
PY
ln -sf "$lib" "$dest/libmujoco.so"
ln -sf "$lib" "$dest/libmujoco.so.3"
echo "fetch-mujoco: installed $dest/$lib"
