# Sourced by scripts/rpict-ambient-error.sh and scripts/rtrace-ambient-scan-order.sh: the
# repository root as the working directory ($ROOT), the reference 6.0a's tools first on
# PATH ($R), RAYPATH, our lib, and $E, the ambient_error example (built with $1, our tool).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[1]}")/.."
ROOT=$PWD
eval "$(../shared/tools/radiance-ref)"
R=$RADIANCE_REF_BIN
export PATH=$R:$PATH
export RAYPATH=.:$RADIANCE_REF_LIB
export RADIANCE_RS_LIB=$ROOT/lib
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-$ROOT/target}
cargo build -q --release -p rtrace-rs --bin "$1" --example ambient_error
E=$CARGO_TARGET_DIR/release/examples/ambient_error
