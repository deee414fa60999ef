#!/usr/bin/env bash
# tests/consumer_test.sh BUILD SOURCE [CMAKE_ARGS...] (ctest: consumer_test)
#
# The installed package as a user outside the tree sees it: installs the build tree BUILD into a
# temporary prefix (cmake --install), configures and builds tests/consumer against it with
# find_package(lt3b) (CMAKE_ARGS: the compiler and flags of BUILD), runs it on cases/10N.toml and
# compares what it prints with this script's own reading of the file: mu exactly, and the Jacobi
# constant of the target state computed here from its definition.
set -euo pipefail
build=$(realpath "$1")
src=$(realpath "$2")
shift 2
tmp=$(mktemp -d /tmp/lt3b_consumer_test.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
fail() {
  echo "consumer_test: FAIL: $*" >&2
  exit 1
}
# Each step's output only if it fails.
step() {
  local name=$1
  shift
  "$@" > "$tmp/$name.log" 2>&1 || { cat "$tmp/$name.log" >&2; fail "$name: $*"; }
}

step install cmake --install "$build" --prefix "$tmp/prefix"
step configure cmake -S "$src/tests/consumer" -B "$tmp/build" -DCMAKE_PREFIX_PATH="$tmp/prefix" \
  -DCMAKE_BUILD_TYPE=Release "$@"
step build cmake --build "$tmp/build"
case_file=$src/cases/10N.toml
printed=$("$tmp/build/lt3b_consumer" "$case_file") || fail "lt3b_consumer $case_file exited $?"
echo "$printed"

/usr/bin/python3 - "$case_file" "$printed" << 'PYTHON'
import math
import sys
import tomllib

with open(sys.argv[1], "rb") as f:
    case = tomllib.load(f)
printed = dict(line.split() for line in sys.argv[2].splitlines())
mu = case["mu"]
x, y, z, vx, vy, vz = case["boundary"]["target"]
# C = 2 Omega - v^2, Omega = (x^2 + y^2) / 2 + (1 - mu) / r1 + mu / r2 (synodic frame).
r1 = math.sqrt((x + mu) ** 2 + y ** 2 + z ** 2)
r2 = math.sqrt((x - 1 + mu) ** 2 + y ** 2 + z ** 2)
jacobi = x * x + y * y + 2 * (1 - mu) / r1 + 2 * mu / r2 - (vx * vx + vy * vy + vz * vz)
# Terms of size ~3 summed in another order: a few roundings.
kRounding = 1e-14
errors = []
if float(printed["mu"]) != mu:
    errors.append(f"mu {printed['mu']}, the file says {mu!r}")
if abs(float(printed["jacobi"]) - jacobi) > kRounding * abs(jacobi):
    errors.append(f"jacobi {printed['jacobi']}, computed here {jacobi!r}")
if errors:
    sys.exit("consumer_test: FAIL: " + "; ".join(errors))
print(f"consumer_test: mu and the Jacobi constant ({jacobi!r}) agree with {sys.argv[1]}")
PYTHON
