#!/usr/bin/env bash
# Runs every cargo-fuzz target of mantra for SECONDS each (default 60), one after the other,
# at the lowest CPU priority, on a corpus seeded from the shipped files (scenarios, sweeps,
# the robot) and fuzz/seeds/ (a small MVNX recording and synthetic demonstrations), then
# prints each target's executions and crashes (inputs in fuzz/artifacts/TARGET/).
#
#   fuzz/run.sh [SECONDS] [TARGET...]
#
# cargo-fuzz needs nightly flags: on a stable toolchain RUSTC_BOOTSTRAP=1 enables them.
# The targets are built without a sanitizer (mantra is safe Rust; panics are what is
# looked for), optimised. Needs `cargo install cargo-fuzz`.
set -euo pipefail
cd "$(dirname "$0")"
seconds="${1:-60}"
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
    targets=(scenario scenario_set sweep demonstrations mvnx urdf)
fi
export RUSTC_BOOTSTRAP=1

seed() {
    local target="$1"
    local dir="corpus/${target}"
    mkdir -p "${dir}"
    case "${target}" in
        scenario) cp ../scenarios/*.yaml "${dir}/" ;;
        scenario_set)
            for f in ../scenarios/*.yaml; do
                { printf 'control.duration=2.0\tlearning.states=3\n'; cat "${f}"; } \
                    > "${dir}/$(basename "${f}")"
            done ;;
        sweep) cp ../scenarios/sweeps/*.yaml "${dir}/" ;;
        demonstrations) cp seeds/demonstrations/* "${dir}/" ;;
        mvnx) cp seeds/mvnx/* "${dir}/" ;;
        urdf) cp ../robots/centauro/centauro.urdf "${dir}/" ;;
        *) echo "unknown target ${target}" >&2; exit 2 ;;
    esac
}

nice -n 19 cargo fuzz build --sanitizer none -O >/dev/null
mkdir -p logs
for target in "${targets[@]}"; do
    seed "${target}"
    log="logs/${target}.log"
    status=0
    nice -n 19 cargo fuzz run --sanitizer none -O "${target}" "corpus/${target}" -- \
        -max_total_time="${seconds}" -rss_limit_mb=4096 -max_len=65536 >"${log}" 2>&1 || status=$?
    runs=$(grep -o 'Done [0-9]* runs' "${log}" | grep -o '[0-9]*' || true)
    if [ -z "${runs}" ]; then
        runs=$(grep -o '^#[0-9]*' "${log}" | tail -1 | tr -d '#')
    fi
    crashes=$(find "artifacts/${target}" -type f 2>/dev/null | wc -l)
    echo "${target}: ${runs:-?} executions in ${seconds} s, ${crashes} crash inputs (exit ${status}; log fuzz/${log})"
done
