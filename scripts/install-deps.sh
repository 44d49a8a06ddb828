#!/usr/bin/env bash
# scripts/install-deps.sh: installs the Debian 12 packages unwrapflow needs, only those missing.
set -euo pipefail
pkgs=(build-essential cmake pkg-config clang git
      libyaml-dev libcjson-dev libssl-dev libsuitesparse-dev libcgal-dev libtiff-dev libmatio-dev zlib1g-dev
      libcairo2-dev libpng-dev libzip-dev
      python3-numpy python3-scipy python3-skimage
      python3-rdflib python3-pyld chromium   # the crate's JSON-LD check and the report's browser test
      slurmctld slurmd slurm-client munge   # the Slurm executor's test starts a one-node cluster (tests/slurm)
      python3-tifffile imagej openjdk-17-jdk-headless libtiff-tools   # the TIFF calibration test reads our files back
      time)         # bench/workflow.sh: wall, CPU, max RSS and page faults of a run
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO=sudo
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
