#!/bin/sh
# compare_numpy.sh - lhdopt's frequency-domain ensemble evaluation against the NumPy reference
# (bench/response_numpy.py) and its covariance path against the SciPy Lyapunov reference
# (bench/covariance_scipy.py), on the same models and ensemble (the seed 6-DOF and the R1700G on
# the default study's ensemble). bench/run makes the same comparisons for the bundled LHDs
# within its full table.
#
#   bench/compare_numpy.sh [BUILD_DIR]     BUILD_DIR defaults to <repo>/build (built already)
#
# Prints per vehicle the time per ensemble of each, their ratio (reference / lhdopt) and the
# worst relative difference; exits 1 if a difference exceeds 1e-6 relative.
# Needs Debian's python3-numpy and python3-scipy (hence /usr/bin/python3, not a pyenv one).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT INT TERM
# both sides single-threaded
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
"$build/bench/bench_response" --export "$dir"
# Keep freed memory in the process: by default glibc returns NumPy's multi-MB temporaries to
# the kernel after every operation and re-faults them on the next, which on VMs with free-page
# reporting (e.g. Firecracker) costs more than the arithmetic and would flatter lhdopt ~3-5x.
export GLIBC_TUNABLES=glibc.malloc.mmap_threshold=1073741824:glibc.malloc.trim_threshold=1073741824
status=0
/usr/bin/python3 "$here/response_numpy.py" "$dir" || status=1
/usr/bin/python3 "$here/covariance_scipy.py" "$dir" || status=1
exit $status
