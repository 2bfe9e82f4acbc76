#!/usr/bin/env bash
# cross-build.sh — portable release binaries of the FMU cdylib (and optionally a test master):
#   linux64: glibc-2.17 compatible .so via cargo-zigbuild (zig + cargo-zigbuild in .venv),
#            std rebuilt by Debian's rustc-web
#   aarch64: glibc-2.17 compatible aarch64-linux .so (and test master) via cargo-zigbuild, std
#            rebuilt by Debian's rustc-web; run in the tests under qemu-aarch64.
#   win64:   .dll/.exe via Debian's rustc-web/cargo-web + mingw-w64, std rebuilt for
#            x86_64-win7-windows-gnu (imports ADVAPI32 RNG, not bcryptprimitives!ProcessPrng,
#            which Wine 8.0 lacks).
# It installs nothing: `kafo dist` (cli/src/dist.rs) checks the tools first, says what is
# missing and installs it with --install-tools, then runs this script. Run from the cargo
# workspace root, e.g.
#   tools/cross-build.sh --package kafo-fmu --lib-name kafo_fmu --bin-package kafo-master --example kafo-run
# Outputs: <target-dir>/x86_64-unknown-linux-gnu/<profile>/lib<lib>.so
#          <target-dir>/aarch64-unknown-linux-gnu/<profile>/lib<lib>.so, release/[examples/]<bin>
#          <win-target-dir>/<win-triple>/<profile>/<lib>.dll, release/[examples/]<bin>.exe
# The cargo profile is `dist` (Cargo.toml: release + fat LTO, one codegen unit, no symbol
# table); with `cargo rustc --crate-type cdylib` (so LTO applies) and std rebuilt without
# its backtrace symbolizer, each .fmu with both platforms stays under 1 MB.
set -euo pipefail

PKG=kafo-fmu LIB=kafo_fmu BIN_PKG="" BIN="" BIN_KIND=bin TARGET_DIR="" WIN_TARGET_DIR=""
WIN_TRIPLE=x86_64-win7-windows-gnu STRIP="" PLATFORMS="linux win" PROFILE=dist
GLIBC_MAX=2.17
usage() {
  cat <<EOF
usage: $0 [options]
  -p, --package P        package with the cdylib            (default: $PKG)
  --lib-name L           lib name of that package           (default: $LIB)
  --bin-package P        package of the CLI binary          (default: same as --package)
  --bin B                also build binary B
  --example E            also build example E of the --bin-package (instead of --bin)
  --target-dir D         target dir for the linux build     (default: cargo's, i.e. ./target;
                         zigbuild output lands in its own triple folder)
  --win-target-dir D     target dir for the windows build   (default: <target-dir>/win;
                         must differ from the host one, see below)
  --win-triple T         x86_64-win7-windows-gnu (default) or x86_64-pc-windows-gnu
  --profile P            cargo profile                      (default: $PROFILE)
  --strip S              override the profile's strip: debuginfo | symbols | none
  --only linux|aarch64|win   build one platform only (default: linux win)
EOF
}
die() { echo "cross-build: ERROR: $*" >&2; exit 1; }
say() { echo "cross-build: $*" >&2; }
run() { say "+ $*"; "$@"; }

while [ $# -gt 0 ]; do
  case $1 in
    -p|--package) PKG=$2; shift ;;
    --lib-name) LIB=$2; shift ;;
    --bin-package) BIN_PKG=$2; shift ;;
    --bin) BIN=$2; BIN_KIND=bin; shift ;;
    --example) BIN=$2; BIN_KIND=example; shift ;;
    --target-dir) TARGET_DIR=$2; shift ;;
    --win-target-dir) WIN_TARGET_DIR=$2; shift ;;
    --win-triple) WIN_TRIPLE=$2; shift ;;
    --strip) STRIP=$2; shift ;;
    --profile) PROFILE=$2; shift ;;
    --only) PLATFORMS=$2; shift ;;
    -h|--help) usage; exit 0 ;;
    *) usage >&2; die "unknown argument: $1" ;;
  esac
  shift
done
[ -f Cargo.toml ] || die "run from the cargo workspace root (no Cargo.toml in $PWD)"
BIN_PKG=${BIN_PKG:-$PKG}
# cargo's flag for the extra binary and the folder below <profile>/ it lands in.
BIN_ARGS=(--"$BIN_KIND" "$BIN") BIN_SUBDIR=""
[ "$BIN_KIND" = example ] && BIN_SUBDIR=examples/
ROOT=$PWD
# Absolute target dirs. Ask cargo for the default so CARGO_TARGET_DIR / config are honoured.
if [ -z "$TARGET_DIR" ]; then
  TARGET_DIR=$(cargo metadata --format-version 1 --no-deps | python3 -c 'import json,sys; print(json.load(sys.stdin)["target_directory"])') \
    || die "cargo metadata failed"
fi
mkdir -p "$TARGET_DIR"; TARGET_DIR=$(cd "$TARGET_DIR" && pwd)
WIN_TARGET_DIR=${WIN_TARGET_DIR:-$TARGET_DIR/win}
mkdir -p "$WIN_TARGET_DIR"; WIN_TARGET_DIR=$(cd "$WIN_TARGET_DIR" && pwd)
[ "$WIN_TARGET_DIR" != "$TARGET_DIR" ] || die "--win-target-dir must differ from --target-dir"
# Strip via a profile override on the command line: no Cargo.toml edit needed.
case $STRIP in
  "") STRIP_CFG=() ;;
  debuginfo|symbols|none) STRIP_CFG=(--config "profile.$PROFILE.strip=\"$STRIP\"") ;;
  *) die "--strip must be debuginfo, symbols or none" ;;
esac

# need TEST HINT: die naming the missing tool unless TEST succeeds.
need() { eval "$1" >/dev/null 2>&1 || die "missing: $2 (kafo dist names what it needs; \`kafo dist --install-tools\` installs it)"; }
# size_of FILE: human-readable size for the log.
size_of() { echo "$(stat -c %s "$1") bytes ($(du -h "$1" | cut -f1))"; }

# debian_rust_ok: Debian's rustc (not rustup's) with the std sources -Zbuild-std needs.
debian_rust_ok() {
  /usr/bin/rustc -V 2>/dev/null | grep -q 'built from a source tarball' \
    && [ -f "$(/usr/bin/rustc --print sysroot)/lib/rustlib/src/rust/library/Cargo.lock" ]
}

# build_linux [TRIPLE]: x86_64-unknown-linux-gnu (default) or aarch64-unknown-linux-gnu.
build_linux() {
  local venv=$ROOT/.venv triple=${1:-x86_64-unknown-linux-gnu}
  need 'objdump --version' "objdump (Debian package binutils)"
  need '[ -x "$venv/bin/cargo-zigbuild" ] && "$venv/bin/python" -c "import ziglang"' \
    "ziglang and cargo-zigbuild in $venv (pip install -r python/requirements-dist.txt)"
  need debian_rust_ok "Debian's rustc-web, cargo-web and rust-web-src"
  # cargo-zigbuild finds zig as `python3 -m ziglang`; the venv's bin must come first on PATH.
  export PATH=$venv/bin:$PATH
  # The .2.17 suffix selects the glibc version, the output dir is the plain triple. std is
  # rebuilt by Debian's rustc-web without its `backtrace` feature, as for win64: no
  # symbolizer (gimli, addr2line, rustc-demangle, miniz_oxide ≈ 120 kB) in the .so.
  # cargo-zigbuild runs $CARGO (under `cargo run` that is rustup's cargo), hence called
  # directly, not as `cargo zigbuild` (cargo would set CARGO for its subcommand).
  local envs=(CARGO=/usr/bin/cargo RUSTC=/usr/bin/rustc RUSTDOC=/usr/bin/rustdoc RUSTC_BOOTSTRAP=1)
  local args=(--profile "$PROFILE" --target "$triple.$GLIBC_MAX" --target-dir "$TARGET_DIR" "${STRIP_CFG[@]}"
    -Zbuild-std=std,panic_abort -Zbuild-std-features=panic-unwind)
  # `rustc --crate-type cdylib`: the package declares cdylib + rlib, and cargo does not pass
  # the profile's `lto` to a unit that also emits an rlib, so a plain build links the
  # library without LTO (1.33 MB vs 1.27 MB here, 1.86 vs 1.06 MB on win64).
  run env "${envs[@]}" cargo-zigbuild rustc "${args[@]}" -p "$PKG" --lib --crate-type cdylib \
    || die "linux cdylib build failed"
  local files=("$TARGET_DIR/$triple/$PROFILE/lib$LIB.so")
  if [ -n "$BIN" ]; then
    # The test master is not shipped: the release profile (no LTO) builds it faster, without
    # default features. rustup's std serves x86-64; for aarch64 (no rustup std here) std is
    # rebuilt as above.
    if [ "$triple" = x86_64-unknown-linux-gnu ]; then
      run cargo zigbuild --release --target "$triple.$GLIBC_MAX" --target-dir "$TARGET_DIR" \
        -p "$BIN_PKG" "${BIN_ARGS[@]}" || die "linux bin build failed"
    else
      run env "${envs[@]}" cargo-zigbuild build --release --target "$triple.$GLIBC_MAX" \
        --target-dir "$TARGET_DIR" -Zbuild-std=std,panic_abort -p "$BIN_PKG" "${BIN_ARGS[@]}" \
        --no-default-features || die "$triple bin build failed"
    fi
    files+=("$TARGET_DIR/$triple/release/$BIN_SUBDIR$BIN")
  fi
  # Check the newest GLIBC_x.y version each file requires.
  local f max
  for f in "${files[@]}"; do
    [ -f "$f" ] || die "missing output $f"
    max=$(objdump -T "$f" | grep -o 'GLIBC_[0-9][0-9.]*' | sed 's/GLIBC_//' | sort -uV | tail -1)
    [ -n "$max" ] || die "$f: no GLIBC version symbols found"
    [ "$(printf '%s\n' "$max" "$GLIBC_MAX" | sort -V | tail -1)" = "$GLIBC_MAX" ] \
      || die "$f requires GLIBC_$max > $GLIBC_MAX"
    say "OK $f: $(size_of "$f"), highest GLIBC_$max"
  done
}

build_win() {
  local t=$WIN_TRIPLE T
  need debian_rust_ok "Debian's rustc-web, cargo-web and rust-web-src"
  need 'x86_64-w64-mingw32-gcc --version' "x86_64-w64-mingw32-gcc (Debian package gcc-mingw-w64-x86-64)"
  need 'x86_64-w64-mingw32-ar --version' "x86_64-w64-mingw32-ar (Debian package binutils-mingw-w64-x86-64)"
  need 'objdump --version' "objdump (Debian package binutils)"
  # Debian's toolchain by full path (rustup's shims in ~/.cargo/bin shadow /usr/bin on PATH).
  local cargo=/usr/bin/cargo rustc=/usr/bin/rustc
  T=$(echo "$t" | tr 'a-z-' 'A-Z_')
  # The linker, the C compiler/archiver for cc-rs build scripts; RUSTC_BOOTSTRAP for -Zbuild-std
  # (Debian's rustc ships no std for windows, and win7 is a tier-3 target anyway).
  local envs=(RUSTC="$rustc" RUSTDOC=/usr/bin/rustdoc RUSTC_BOOTSTRAP=1
    "CARGO_TARGET_${T}_LINKER=x86_64-w64-mingw32-gcc"
    "CC_${t//-/_}=x86_64-w64-mingw32-gcc" "AR_${t//-/_}=x86_64-w64-mingw32-ar")
  # std without its `backtrace` feature: no symbolizer (gimli, addr2line, miniz_oxide) in
  # the DLL — a panic inside the FMU is caught at the C boundary and logged anyway — which
  # keeps the .fmu under 1 MB.
  local args=(rustc --profile "$PROFILE" -Zbuild-std=std,panic_abort
    -Zbuild-std-features=panic-unwind --target "$t"
    --target-dir "$WIN_TARGET_DIR" "${STRIP_CFG[@]}")
  local out=$WIN_TARGET_DIR/$t/$PROFILE
  # `rustc --crate-type cdylib` so that the profile's LTO applies (see build_linux).
  run env "${envs[@]}" "$cargo" "${args[@]}" -p "$PKG" --lib --crate-type cdylib \
    || die "windows cdylib build failed"
  [ -f "$out/$LIB.dll" ] || die "missing output $out/$LIB.dll"
  say "OK $out/$LIB.dll: $(size_of "$out/$LIB.dll")"
  say "DLL exports:"; objdump -p "$out/$LIB.dll" | sed -n '/^\[Ordinal\/Name Pointer\] Table/,/^$/p' >&2
  say "DLL imports: $(objdump -p "$out/$LIB.dll" | sed -n 's/^\tDLL Name: //p' | sort -uf | tr '\n' ' ')"
  if objdump -p "$out/$LIB.dll" | grep -qi 'bcryptprimitives'; then
    say "WARNING: $LIB.dll imports bcryptprimitives.dll (ProcessPrng): fails under Wine < 9"
  fi
  [ -n "$BIN" ] || return 0
  # The test master is not shipped: the release profile (no LTO) and no default features
  # build it faster.
  out=$WIN_TARGET_DIR/$t/release/${BIN_SUBDIR%/}
  run env "${envs[@]}" "$cargo" build --release -Zbuild-std=std,panic_abort --target "$t" \
    --target-dir "$WIN_TARGET_DIR" -p "$BIN_PKG" "${BIN_ARGS[@]}" --no-default-features \
    || die "windows bin build failed"
  [ -f "$out/$BIN.exe" ] || die "missing output $out/$BIN.exe"
  say "OK $out/$BIN.exe: $(size_of "$out/$BIN.exe")"
}

for p in $PLATFORMS; do
  case $p in
    linux) build_linux ;;
    aarch64) build_linux aarch64-unknown-linux-gnu ;;
    win) build_win ;;
    *) die "unknown platform $p (linux, aarch64 or win)" ;;
  esac
done
say "done"
