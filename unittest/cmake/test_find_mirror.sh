#!/bin/bash
# The fetch script's mirror lookup (fetch-lammps-source.sh --mirror DIR) on sample apt
# configurations: deb822 only, one-line only, both, neither. Each case names the mirror
# expected, or "none" for a failure that must say why.
set -uo pipefail
script=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0

# case NAME EXPECTED: the configuration in $work/NAME/etc/apt, made by the caller
check() {
  local name=$1 expected=$2 out err rc
  out=$(bash "$script" --mirror "$work/$name" 2>"$work/$name.err"); rc=$?
  err=$(cat "$work/$name.err")
  if [ "$expected" = none ]; then
    if [ $rc -ne 0 ] && [ -z "$out" ] && [[ "$err" == *"no Debian archive mirror found"* ]]; then
      echo "ok   $name: fails with: $err"
    else
      echo "FAIL $name: expected a clear failure, got rc $rc, stdout '$out', stderr '$err'"
      failures=$((failures + 1))
    fi
  elif [ $rc -eq 0 ] && [ "$out" = "$expected" ]; then
    echo "ok   $name: $out"
  else
    echo "FAIL $name: expected $expected, got rc $rc, stdout '$out', stderr '$err'"
    failures=$((failures + 1))
  fi
}

mkdir -p "$work"/{deb822,oneline,both,none,empty,thirdparty}/sources.list.d

# what recent Debian images have: debian.sources with a commented snapshot address, the
# security archive, a disabled stanza and a third-party repository before Debian's own
cat > "$work/deb822/sources.list.d/a-vendor.sources" <<'X'
Types: deb
URIs: https://deb.nodesource.com/node_20.x
Suites: nodistro
Components: main
X
cat > "$work/deb822/sources.list.d/debian.sources" <<'X'
Types: deb
URIs: http://disabled.example.org/debian
Suites: bookworm
Components: main
Enabled: no

Types: deb
# http://snapshot.debian.org/archive/debian-security/20250520T000000Z
URIs: http://security.debian.org/debian-security
Suites: bookworm-security
Components: main

Types: deb
# http://snapshot.debian.org/archive/debian/20250520T000000Z
URIs: http://mirror-a.example.org/debian http://mirror-b.example.org/debian
Suites: bookworm bookworm-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
X
check deb822 http://mirror-a.example.org/debian

# what the Debian installer and debootstrap write: one-line sources.list
cat > "$work/oneline/sources.list" <<'X'
# deb http://commented.example.org/debian bookworm main
deb http://security.debian.org/debian-security bookworm-security main
deb [arch=amd64 signed-by=/usr/share/keyrings/debian-archive-keyring.gpg] http://mirror-c.example.org/debian/ bookworm main contrib
deb http://mirror-d.example.org/debian bookworm-updates main
X
echo "deb https://packages.cloud.google.com/apt cloud-sdk-bookworm main" > "$work/oneline/sources.list.d/google.list"
check oneline http://mirror-c.example.org/debian/

# a one-line entry only in sources.list.d/*.list (sources.list absent)
echo "deb [ signed-by=/k.gpg ] http://mirror-e.example.org/debian bookworm main" > "$work/empty/sources.list.d/debian.list"
check empty http://mirror-e.example.org/debian

# both formats: the deb822 stanza first (apt reads both)
cp "$work/oneline/sources.list" "$work/both/sources.list"
cp "$work/deb822/sources.list.d/debian.sources" "$work/both/sources.list.d/"
check both http://mirror-a.example.org/debian

# neither: no files at all, or only third-party and security entries
check none none
echo "deb https://packages.cloud.google.com/apt cloud-sdk-bookworm main" > "$work/thirdparty/sources.list"
echo "deb http://security.debian.org/debian-security bookworm-security main" >> "$work/thirdparty/sources.list"
cp "$work/deb822/sources.list.d/a-vendor.sources" "$work/thirdparty/sources.list.d/"
check thirdparty none

[ $failures -eq 0 ] && echo "mirror lookup: all cases pass"
exit $failures
