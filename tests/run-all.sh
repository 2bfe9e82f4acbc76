#!/usr/bin/env bash
# The README's test command: installs what the tests need, then runs every test, the
# ignored ones too (`--include-ignored`: each says what it needs and fails when that is
# missing, so this command fails if any test cannot run).
#   - Debian packages: gcc (header check, master's logger shim), valgrind, python3-venv,
#     wine64 (the win64 FMU under wine, cli/tests/portable.rs), libclang-dev (rust-fmi's
#     bindgen, master/rust-fmi-check for cli/tests/fmi3.rs) if missing
#   - a local virtual environment .venv with python/requirements-test.txt (fmpy: validation,
#     co-simulation and cross-check tests; dask[distributed], pyarrow, tqdm, pytest +
#     python/: population studies)
#   - the portable FMU binaries: `kafo dist --install-tools` (docs/platforms.md)
set -euo pipefail
cd "$(dirname "$0")/.."
# Each step's wall time, so a slow run says where its time went.
run_start=$(date +%s); lap_start=$run_start
lap() { echo "[run-all] $1: $(( $(date +%s) - lap_start )) s (total $(( $(date +%s) - run_start )) s)"; lap_start=$(date +%s); }

need=()
command -v cc >/dev/null 2>&1 || need+=(gcc)
command -v c++ >/dev/null 2>&1 || need+=(g++)   # libFuzzer (cargo-fuzz) is C++
command -v valgrind >/dev/null 2>&1 || need+=(valgrind)
python3 -c 'import venv, ensurepip' >/dev/null 2>&1 || need+=(python3-venv)
[ -x /usr/lib/wine/wine64 ] || need+=(wine64)
compgen -G '/usr/lib/llvm-*/lib/clang/*/include/stddef.h' >/dev/null || need+=(libclang-dev)
if [ ${#need[@]} -gt 0 ]; then
  echo "installing Debian packages: ${need[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need[@]}"
fi

if [ ! -x .venv/bin/python ]; then
  python3 -m venv .venv
fi
# Pinned versions (a no-op when they are installed); the population package itself
# editable, from this checkout.
.venv/bin/python -m pip install -q --disable-pip-version-check -r python/requirements-test.txt
.venv/bin/python -c 'import kafo_population' >/dev/null 2>&1 \
  || .venv/bin/python -m pip install -q --disable-pip-version-check -e python/
export KAFO_PYTHON="$PWD/.venv/bin/python"
lap "Debian packages and .venv"

# Portable binaries (cli/tests/portable.rs checks them): linux64 against glibc 2.17,
# win64 and aarch64-linux with the test master kafo-run (master/examples/) for the wine and
# qemu tests; `kafo dist` installs its tools (Debian packages, python/requirements-dist.txt into .venv)
# and writes dist/*.fmu.
cargo run --release -- dist --install-tools --windows-cli --arm-cli
lap "kafo dist"

# Release build of the workspace: the FMU binary the tests load is
# target/release/libkafo_fmu.so. Every test, the ignored ones too (they need ../shared/data,
# fmpy in .venv, the portable build or wine, all of which are there now).
cargo build --release --workspace --all-targets
lap "release build"
cargo test --release --workspace --all-targets -- --include-ignored
lap "cargo test"

# valgrind memcheck: a full cycle of every FMU through the master plus an FMU-state round
# trip (tests/valgrind_cycle.rs, ≈ 60 s on 2 busy cores); fails on any invalid access or
# definite/indirect leak.
vg_bin=$(cargo test --release -p kafo-fmu --test valgrind_cycle --no-run --message-format=json 2>/dev/null \
  | grep -o '"executable":"[^"]*valgrind_cycle[^"]*"' | cut -d'"' -f4)
[ -x "$vg_bin" ] || { echo "valgrind_cycle test binary not found" >&2; exit 1; }
valgrind --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite,indirect \
  --show-leak-kinds=definite,indirect "$vg_bin" --test-threads=1
lap "valgrind"

# Fuzzing (libFuzzer through cargo-fuzz), bounded: 60 s per target, seeds in fuzz/corpus/.
# The machine has a stable toolchain only: RUSTC_BOOTSTRAP lets cargo-fuzz pass its
# coverage flags, and the targets run without a sanitizer (every export is catch_unwind'ed
# Rust, so what the fuzzers look for is a panic, an abort, a hang or an out-of-range status).
# KAFO_FUZZ_SECONDS=0 skips this step.
fuzz_seconds=${KAFO_FUZZ_SECONDS:-60}
if [ "$fuzz_seconds" -gt 0 ]; then
  command -v cargo-fuzz >/dev/null 2>&1 || cargo install cargo-fuzz --locked --version 0.13.2
  # fmi_calls, deserialize_state: the C ABI; trial_csv: bytes to the trial CSV reader
  # (load_trial); ssp_reader: bytes to the master's .ssd/.ssv reader, or as an .ssp archive.
  # They depend on kafo-fmu and kafo-master (no CLI or report crates).
  fuzz_build_start=$(date +%s)
  RUSTC_BOOTSTRAP=1 cargo fuzz build --sanitizer none -O
  echo "fuzz build: $(( $(date +%s) - fuzz_build_start )) s"
  for target in fmi_calls fmi3_calls deserialize_state trial_csv ssp_reader; do
    echo "fuzzing $target for ${fuzz_seconds} s"
    mkdir -p fuzz/corpus-new/"$target"
    # New inputs go to fuzz/corpus-new (ignored by git); the committed seeds stay as they are.
    RUSTC_BOOTSTRAP=1 cargo fuzz run --sanitizer none -O "$target" fuzz/corpus-new/"$target" fuzz/corpus/"$target" \
      -- -max_total_time="$fuzz_seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 2>&1 | tail -n 12
    # libFuzzer's exit status is lost in the pipe above: check for crash artifacts instead.
    if ls fuzz/artifacts/"$target"/* >/dev/null 2>&1; then
      echo "fuzzing $target found a failing input:" >&2
      ls fuzz/artifacts/"$target" >&2
      exit 1
    fi
  done
  lap "fuzzing"
fi
# The README's first command on a fresh clone of this commit, with an empty target
# directory of its own (what a new user does; `cargo run` alone must build the FMU binaries).
# KAFO_FRESH_CLONE=0 skips this step (it is a full build, ≈ 5–10 min on 2 cores).
if [ "${KAFO_FRESH_CLONE:-1}" != 0 ]; then
  fresh=$(mktemp -d)
  trap 'rm -rf "$fresh"' EXIT
  git clone -q "$PWD" "$fresh/kafo"
  echo "fresh clone: cargo run --release in $fresh/kafo"
  ( cd "$fresh/kafo" && env -u CARGO_TARGET_DIR CARGO_TARGET_DIR="$fresh/kafo/target" cargo run --release ) \
    > "$fresh/main-job.log" 2>&1 || { tail -n 40 "$fresh/main-job.log" >&2; echo "the main job failed on a fresh clone" >&2; exit 1; }
  for f in KafoOrthosis.fmu LoadSharing.fmu report/report.md; do
    [ -s "$fresh/kafo/fmu-out/$f" ] || { echo "fresh clone: fmu-out/$f missing" >&2; exit 1; }
  done
  # The main job installs nothing (no .venv, no cross tools) and leaves no portable build.
  for d in .venv dist target/x86_64-unknown-linux-gnu target/aarch64-unknown-linux-gnu target/win; do
    [ ! -e "$fresh/kafo/$d" ] || { echo "fresh clone: the main job made $d" >&2; exit 1; }
  done
  tail -n 5 "$fresh/main-job.log"
  echo "fresh clone: main job OK"
  lap "fresh-clone main job"
fi
echo "all tests passed"
