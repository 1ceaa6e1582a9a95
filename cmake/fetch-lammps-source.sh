#!/bin/bash
# Fetch the pinned LAMMPS Debian source package into a per-user cache with
# Debian's own client, and check it against its sha256.
#
#   fetch-lammps-source.sh CACHE_DIR PACKAGE VERSION ORIG_TARBALL SHA256 [APT_GET]
#   fetch-lammps-source.sh --mirror [APT_ETC_DIR]    print the mirror found (default /etc/apt)
#
# The mirror is read from this machine's apt configuration: a temporary apt
# configuration enables source indexes for unstable on that same mirror; the
# machine's own apt state is not touched. Prints the tarball's path on success;
# every failure prints its reason on stderr (which CMake shows) and exits 1.
set -euo pipefail
trap 'echo "fetch-lammps-source: \"$BASH_COMMAND\" failed (line $LINENO)" >&2' ERR

# The first Debian archive mirror of an apt configuration directory: the URIs of
# deb822 stanzas (sources.list.d/*.sources) first, then the one-line entries of
# sources.list and sources.list.d/*.list, in apt's order; only entries of Debian
# suites (so no third-party repository), not the security archive (it carries no
# unstable sources), not disabled stanzas or commented lines. Either format may be
# missing, or both: then it says so and fails.
find_mirror() {
  local etc=$1 found=""
  local -a deb822=() oneline=()
  local f
  for f in "$etc"/sources.list.d/*.sources; do [ -f "$f" ] && deb822+=("$f"); done
  for f in "$etc"/sources.list "$etc"/sources.list.d/*.list; do [ -f "$f" ] && oneline+=("$f"); done
  local suites='^(stable|testing|unstable|sid|oldstable|experimental|bookworm|trixie|forky|duke|bullseye|buster)(-updates|-backports)?$'
  if [ ${#deb822[@]} -gt 0 ]; then
    found=$(awk -v suites="$suites" '
      function flush() {
        if (!done && enabled && uris != "" && debian) {
          n = split(uris, u, " ")
          for (k = 1; k <= n && !done; k++) if (u[k] !~ /security/) { print u[k]; done = 1 }
        }
        uris = ""; enabled = 1; debian = 0
      }
      BEGIN { enabled = 1 }
      /^[ \t]*#/ { next }
      /^[ \t]*$/ { flush(); next }
      tolower($1) == "uris:"    { uris = ""; for (i = 2; i <= NF; i++) uris = uris " " $i; next }
      tolower($1) == "enabled:" { if (tolower($2) == "no") enabled = 0; next }
      tolower($1) == "suites:"  { for (i = 2; i <= NF; i++) if ($i ~ suites) debian = 1; next }
      END { flush() }' "${deb822[@]}")
  fi
  if [ -z "$found" ] && [ ${#oneline[@]} -gt 0 ]; then
    found=$(awk -v suites="$suites" '
      /^[ \t]*#/ { next }
      $1 == "deb" || $1 == "deb-src" {
        i = 2
        if ($i ~ /^\[/) { while (i <= NF && $i !~ /\]$/) i++; i++ }    # [options]
        uri = $(i); suite = $(i + 1)
        if (uri ~ /:\/\// && uri !~ /security/ && suite ~ suites) { print uri; exit }
      }' "${oneline[@]}")
  fi
  if [ -z "$found" ]; then
    echo "fetch-lammps-source: no Debian archive mirror found in $etc/sources.list," \
         "$etc/sources.list.d/*.list or $etc/sources.list.d/*.sources" \
         "(looked for entries of Debian suites, not the security archive);" \
         "configure with -D LAMMPS_SOURCE_DIR=<a LAMMPS >= 30Mar2026 tree>" >&2
    return 1
  fi
  echo "$found"
}

if [ "${1:-}" = "--mirror" ]; then
  if find_mirror "${2:-/etc/apt}"; then exit 0; else exit 1; fi
fi
[ $# -ge 5 ] || { echo "usage: $0 CACHE_DIR PACKAGE VERSION ORIG_TARBALL SHA256 [APT_GET] | --mirror [DIR]" >&2; exit 2; }

cache_dir=$1 package=$2 version=$3 tarball=$4 sha256=$5 apt_get=${6:-apt-get}
target="$cache_dir/$tarball"

die() { echo "fetch-lammps-source: $*" >&2; exit 1; }

check_sum() {
  local actual
  actual=$(sha256sum "$1" | cut -d' ' -f1)
  if [ "$actual" != "$sha256" ]; then
    echo "fetch-lammps-source: sha256 mismatch for $1" >&2
    echo "  expected $sha256" >&2
    echo "  actual   $actual" >&2
    return 1
  fi
}

mkdir -p "$cache_dir"
if [ -f "$target" ]; then
  if check_sum "$target"; then echo "$target"; exit 0; fi
  die "the cached tarball does not match the pinned sha256; remove $target to fetch it again"
fi

command -v "$apt_get" >/dev/null 2>&1 ||
  die "'$apt_get' not found: cannot fetch $package $version. Install apt (Debian/Ubuntu) or configure with -D LAMMPS_SOURCE_DIR=<a LAMMPS >= 30Mar2026 tree>"

mirror=$(find_mirror /etc/apt) || exit 1
echo "fetch-lammps-source: using the Debian mirror $mirror of this machine's apt configuration" >&2

keyring=/usr/share/keyrings/debian-archive-keyring.gpg
[ -f "$keyring" ] || die "$keyring missing (apt-get install debian-archive-keyring)"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/lists/partial" "$work/download"
echo "deb-src [signed-by=$keyring] $mirror unstable main" > "$work/sources.list"
apt_opts=(-o "Dir::Etc::SourceList=$work/sources.list" -o "Dir::Etc::SourceParts=/dev/null"
          -o "Dir::State::Lists=$work/lists" -o "APT::Sandbox::User=root" -q)

log="$cache_dir/fetch.log"
echo "fetching $package $version from $mirror (unstable sources)" > "$log"
"$apt_get" "${apt_opts[@]}" update >> "$log" 2>&1 ||
  die "apt-get update of the temporary source index failed (log: $log)"
(cd "$work/download" &&
  "$apt_get" "${apt_opts[@]}" source --download-only --tar-only "$package=$version" >> "$log" 2>&1) ||
  die "apt-get source $package=$version failed (log: $log)"
[ -f "$work/download/$tarball" ] || die "apt-get source did not produce $tarball"
check_sum "$work/download/$tarball" || die "refusing a tarball that does not match the pinned sha256"
mv "$work/download/$tarball" "$target"
echo "$target"
