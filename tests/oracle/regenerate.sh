#!/bin/sh
# Regenerates the SLICOT oracle of the SSM (docs/ssm.md): the sessions under
# tests/data/ssm-oracle/sessions/ and the reference numbers tests/data/ssm-oracle/*.json.
# Needs Octave with the control package (Debian: octave octave-control) and a build tree
# (koopman-cli, ssm_oracle_data). Running the suite needs neither.
#
# usage: tests/oracle/regenerate.sh [BUILD_DIR]      (default build/release)
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
bin=$(cd "${1:-$root/build/release}" && pwd)/bin
data=$root/tests/data/ssm-oracle
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$bin/koopman-cli" simulate soft2d --samples 2400 --split 1800 --seed 5 --out "$work/rig/soft2d"
"$bin/koopman-cli" simulate soft3d --samples 2400 --split 1800 --seed 7 --out "$work/rig/soft3d"
rm -rf "$data/sessions"
mkdir -p "$data/sessions"
octave --no-gui --quiet "$root/tests/oracle/ssm_sessions.m" "$data/sessions" \
    "$work/rig/soft2d" "$work/rig/soft3d"

# Orders compared per session: the one the singular-value gap suggests and a larger one.
for entry in "linear-mimo:4 6" "soft2d:3 5" "soft3d:4 6" "duffing-mild:4 6" "duffing-strong:4 6"; do
    name=${entry%%:*}
    orders=${entry#*:}
    "$bin/ssm_oracle_data" "$data/sessions/$name" "$work/parts/$name"
    octave --no-gui --quiet "$root/tests/oracle/ssm_oracle.m" "$work/parts/$name" "$orders" \
        "$data/$name.json" "ssm-oracle/sessions/$name"
done
