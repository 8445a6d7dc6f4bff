#!/usr/bin/env bash
# Obtain the pinned LAMMPS source (Debian source package, suite trixie, upstream "4 Feb 2025")
# with apt's own tools, verify its sha256, unpack it once into a cache folder and print the
# path of the unpacked tree (the folder holding cmake/ and src/).
#
#   tools/fetch-lammps.sh [--newer]      # --newer: the sid tree "4 Jul 2026" instead
#
# Cache folder: $BCM_CACHE (default ~/.cache/bcm-lammps). The system's apt configuration is not
# touched: a private sources list with a deb-src entry is built from the machine's own Debian
# URIs and used through -o options.
set -euo pipefail

suite=trixie
file=lammps_20250204+dfsg.1.orig.tar.xz
sha=3671165bd52fad36734e0a9136c5bc5ecb225e03988f8c89aa13366a8b53b1c7
pkgver=20250204+dfsg.1
if [ "${1:-}" = "--newer" ]; then
  suite=sid
  file=lammps_20260704+dfsg.orig.tar.gz
  sha=cddbc45a047416bd48a4a0b87f24a5b61b3446982b74d18cafe619c22b17eb62
  pkgver=20260704+dfsg
fi

cache=${BCM_CACHE:-$HOME/.cache/bcm-lammps}
mkdir -p "$cache"
tree="$cache/lammps-$pkgver"
# One upstream bug mended in the unpacked tree: MyPoolChunk::size() takes a page's chunk size
# from the per-bin array by the page's index, out of bounds once a pool has more pages than
# bins, so the "Per MPI rank memory allocation" LAMMPS prints with atom style body comes out
# negative or absurd from a few thousand cells on. The page's own bin gives the size.
mend() {
  local f="$1/src/my_pool_chunk.cpp" old='chunkperpage *\* *chunksize\[i\]'
  if grep -Eq "$old" "$f"; then sed -i -E "s/$old/chunkperpage * chunksize[whichbin[i]]/" "$f"; fi
}
if [ -f "$tree/.bcm-unpacked" ]; then mend "$tree"; echo "$tree"; exit 0; fi

tarball="$cache/$file"
verify() { echo "$sha  $1" | sha256sum -c --status; }

if [ ! -f "$tarball" ] || ! verify "$tarball"; then
  rm -f "$tarball"
  apt_dir="$cache/apt-$suite"
  mkdir -p "$apt_dir/lists/partial" "$apt_dir/archives/partial" "$apt_dir/etc/preferences.d"
  # the first Debian URI of the machine's own sources (deb822 or one-line form)
  uri=$( { sed -n 's/^URIs:[[:space:]]*//p' /etc/apt/sources.list.d/*.sources 2>/dev/null;
           sed -n 's/^deb[[:space:]]\+\(\[[^]]*\][[:space:]]\+\)\?\([^[:space:]]*\).*/\2/p' /etc/apt/sources.list 2>/dev/null; } \
         | tr ' ' '\n' | grep -E '^https?://.*debian' | grep -v security | head -n 1 || true)
  uri=${uri:-http://deb.debian.org/debian}
  cat > "$apt_dir/etc/bcm.sources" <<SRC
Types: deb-src
URIs: $uri
Suites: $suite
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SRC
  aptopt=(-o "Dir::Etc::SourceList=/dev/null" -o "Dir::Etc::SourceParts=$apt_dir/etc"
          -o "Dir::Etc::Preferences=/dev/null" -o "Dir::Etc::PreferencesParts=$apt_dir/etc/preferences.d"
          -o "Dir::State::Lists=$apt_dir/lists" -o "Dir::Cache=$apt_dir" -o "APT::Sandbox::User=root")
  apt-get "${aptopt[@]}" update >&2
  # apt resolves the source package; the .dsc may answer 404 on some mirrors, so take the
  # tarball's URI from apt and fetch that file alone with apt's helper, checked by sha256.
  url=$(apt-get "${aptopt[@]}" source --print-uris lammps 2>/dev/null \
        | awk -v f="$file" '$2 == f { gsub("\047", "", $1); print $1; exit }' || true)
  [ -n "$url" ] || { echo "fetch-lammps: apt does not know $file in suite $suite" >&2; exit 1; }
  /usr/lib/apt/apt-helper download-file "$url" "$tarball.part" "SHA256:$sha" >&2
  mv "$tarball.part" "$tarball"
fi
verify "$tarball" || { echo "fetch-lammps: sha256 mismatch for $tarball" >&2; exit 1; }

rm -rf "$tree.part" && mkdir -p "$tree.part"
tar -xf "$tarball" -C "$tree.part"
# the 2025 tarball has one top folder (lammps-4Feb2025/), the 2026 one none
top=("$tree.part"/*)
rm -rf "$tree"
if [ ${#top[@]} -eq 1 ] && [ -d "${top[0]}" ]; then
  mv "${top[0]}" "$tree" && rmdir "$tree.part"
else
  mv "$tree.part" "$tree"
fi
[ -d "$tree/cmake" ] && [ -d "$tree/src" ] || { echo "fetch-lammps: no cmake/ and src/ in $tree" >&2; exit 1; }
mend "$tree"
touch "$tree/.bcm-unpacked"
echo "$tree"
