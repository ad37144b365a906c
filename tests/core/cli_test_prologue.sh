# Shared start of the command-line test scripts (sourced): the binary from $1, the small test scene,
# the Python with h5py (SKIP, exit 77: ctest reports it as skipped, without it), a temporary folder removed on exit, and fail().
set -u
bin=${1:?usage: $(basename "$0") path/to/granupress}
here=$(cd "$(dirname "$0")" && pwd)
scene=$here/../data/small_press.json
py=${PYTHON:-/usr/bin/python3}
if [ ! -x "$py" ] || ! "$py" -c 'import h5py, numpy' 2>/dev/null; then
  echo "SKIP: $py lacks h5py or numpy"
  exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
