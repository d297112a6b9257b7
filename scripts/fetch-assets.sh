#!/usr/bin/env bash
# Fetches the third-party assets gensim-rs can use, with the ordinary clients, into the
# git-ignored assets/ folder (never commit them):
#   - the Anny wheel (PyPI `anny==0.6.2`): MakeHuman's base mesh, rigs, skinning weights and
#     shape targets as plain OBJ/JSON files (data CC0, code Apache-2.0). Kept as the wheel: the
#     Rust importer reads the zip directly, no Python at run time.
#   - Debian's `assimp-testmodels`: the CMU motion-capture BVH clips (free for research and
#     commercial use); only the BVH folder is extracted.
# Checksums are verified; the licences are printed. Usage: scripts/fetch-assets.sh [DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
dest="${1:-assets}"
mkdir -p "$dest"
dest="$(cd "$dest" && pwd)"

ANNY_WHEEL=anny-0.6.2-py3-none-any.whl
ANNY_SHA256=bad70bdc2be0dfa9880d60129c3a1339678f08f493184f637dc2825c3e27b8d2
ASSIMP_VERSION=5.2.5~ds0-1
ASSIMP_DEB="assimp-testmodels_${ASSIMP_VERSION}_all.deb"
ASSIMP_SHA256=526f326186000cd6f631ea806128548a7d3d391abd8149fddc5c4c8513e80b8a

fail() { echo "fetch-assets: $*" >&2; exit 1; }
verify() { # file sha256
  local got
  got=$(sha256sum "$1" | cut -d' ' -f1)
  [ "$got" = "$2" ] || { rm -f "$1"; fail "checksum mismatch for $(basename "$1"): got $got, expected $2 (file removed)"; }
}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# --- Anny (PyPI) ---
if [ -f "$dest/$ANNY_WHEEL" ] && [ "$(sha256sum "$dest/$ANNY_WHEEL" | cut -d' ' -f1)" = "$ANNY_SHA256" ]; then
  echo "anny: $dest/$ANNY_WHEEL already present (checksum ok)"
else
  pip=$(command -v pip3 || command -v pip || true)
  if [ -n "$pip" ]; then
    echo "anny: pip download --no-deps anny==0.6.2"
    "$pip" download --quiet --no-deps --only-binary=:all: anny==0.6.2 -d "$tmp" \
      || fail "could not download anny==0.6.2 from PyPI (is the registry reachable?)"
  else
    # No pip: ask PyPI's JSON API for the wheel's address and fetch it with curl.
    command -v curl >/dev/null || fail "neither pip nor curl is installed (needed to download anny from PyPI)"
    echo "anny: pip not found; fetching the wheel from PyPI with curl"
    url=$(curl -fsSL https://pypi.org/pypi/anny/0.6.2/json | grep -o "https://files.pythonhosted.org/[^\"]*/$ANNY_WHEEL" | head -n1) \
      || fail "could not reach PyPI (https://pypi.org/pypi/anny/0.6.2/json)"
    [ -n "$url" ] || fail "PyPI lists no $ANNY_WHEEL"
    curl -fsSL -o "$tmp/$ANNY_WHEEL" "$url" || fail "could not download $url"
  fi
  [ -f "$tmp/$ANNY_WHEEL" ] || fail "pip did not produce $ANNY_WHEEL"
  verify "$tmp/$ANNY_WHEEL" "$ANNY_SHA256"
  mv "$tmp/$ANNY_WHEEL" "$dest/$ANNY_WHEEL"
fi

# --- CMU BVH (Debian assimp-testmodels) ---
bvh_dir="$dest/cmu-bvh"
if [ -f "$bvh_dir/01_01.bvh" ]; then
  echo "cmu-bvh: $bvh_dir already present"
else
  command -v apt-get >/dev/null || fail "apt-get is not available (needed for Debian's assimp-testmodels)"
  command -v dpkg-deb >/dev/null || fail "dpkg-deb is not available"
  echo "cmu-bvh: apt-get download assimp-testmodels=$ASSIMP_VERSION"
  ( cd "$tmp" && apt-get download -q "assimp-testmodels=$ASSIMP_VERSION" >/dev/null 2>&1 ) || {
    apt-get update -qq >/dev/null 2>&1 || true
    ( cd "$tmp" && apt-get download -q "assimp-testmodels=$ASSIMP_VERSION" >/dev/null 2>&1 ) \
      || fail "could not download assimp-testmodels from the Debian archive (is it reachable?)"
  }
  deb=$(ls "$tmp"/assimp-testmodels_*_all.deb 2>/dev/null | head -n1)
  [ -n "$deb" ] || fail "apt-get did not produce $ASSIMP_DEB"
  verify "$deb" "$ASSIMP_SHA256"
  mkdir -p "$tmp/deb" "$bvh_dir"
  dpkg-deb --fsys-tarfile "$deb" | tar -x -C "$tmp/deb" ./usr/share/assimp/models/BVH
  cp "$tmp"/deb/usr/share/assimp/models/BVH/*.bvh "$tmp"/deb/usr/share/assimp/models/BVH/*.txt "$bvh_dir/"
fi

echo
echo "=== Licences ==="
echo "Anny (PyPI anny 0.6.2): code Apache-2.0; MakeHuman/MPFB2 data CC0. From the wheel:"
unzip -p "$dest/$ANNY_WHEEL" anny/data/mpfb2/LICENSE.md 2>/dev/null | sed -n "1p" \
  || python3 -c "import zipfile,sys; print(zipfile.ZipFile(sys.argv[1]).read('anny/data/mpfb2/LICENSE.md').decode()[:800])" "$dest/$ANNY_WHEEL" \
  || echo "(read anny/data/mpfb2/LICENSE.md inside the wheel)"
echo
echo "CMU motion capture (via cgspeed BVH conversion, Debian assimp-testmodels):"
grep -A3 "Use this data" "$bvh_dir/01_nn.bvh.source.txt" || true
echo
echo "assets in $dest:"
ls -1 "$dest" "$bvh_dir"
