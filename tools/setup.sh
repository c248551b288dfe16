#!/usr/bin/env bash
# Installs the Debian packages pinned in third_party/debian_packages.lock (exact versions) when
# they are missing or differ. Safe to run repeatedly; does nothing when all are in place.
# Usage: bash tools/setup.sh [--with-peers]   (--with-peers adds LIGGGHTS/Open MPI/YADE for benchmarks)
set -euo pipefail
cd "$(dirname "$0")/.."
lock=third_party/debian_packages.lock
want_roles="build runtime"
[[ "${1:-}" == "--with-peers" ]] && want_roles="build runtime peer"

missing=()
while read -r package version role; do
  [[ -z "$package" || "$package" == \#* ]] && continue
  [[ " $want_roles " == *" $role "* ]] || continue
  found=$(dpkg-query -W -f='${Version}' "$package" 2>/dev/null || true)
  if [[ "$found" != "$version" ]]; then
    missing+=("$package=$version")
  fi
done < "$lock"

if (( ${#missing[@]} > 0 )); then
  echo "setup: installing ${#missing[@]} pinned package(s): ${missing[*]}" >&2
  if [[ $(id -u) -ne 0 ]]; then
    echo "setup: need root to run apt-get (run as root or with sudo)" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q >/dev/null
  if ! apt-get install -y -q --no-install-recommends --allow-downgrades "${missing[@]}" >/tmp/granular-setup-apt.log 2>&1; then
    echo "setup: apt-get install failed; last lines of /tmp/granular-setup-apt.log:" >&2
    tail -20 /tmp/granular-setup-apt.log >&2
    exit 1
  fi
fi
echo "setup: all pinned packages present ($want_roles)" >&2
