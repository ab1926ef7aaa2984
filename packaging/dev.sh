#!/usr/bin/env bash
# imutrace's developer entry point on a Debian 12 machine.
#   packaging/dev.sh run     install what is missing, build (Release), open the workbench on the
#                            bundled sample trial; with no display, run the CLI on it instead
#   packaging/dev.sh test    install, build, run the whole test suite with ctest
#   packaging/dev.sh bench   install, build, run the benchmarks and print their figures
#   packaging/dev.sh sanitize  build everything (GUI included) with clang, AddressSanitizer and
#                            UndefinedBehaviorSanitizer in build/sanitize and run the test suite;
#                            a report fails its test. IMUTRACE_SANITIZE_GUI=OFF leaves the GUI out
#                            (core, CLI and their tests: what CI runs)
#   packaging/dev.sh fuzz    build the libFuzzer targets in build/sanitize and run each for a
#                            million executions (FUZZ_SECONDS=N: for N seconds instead; FUZZ_SEED=N
#                            repeats a run)
#   packaging/dev.sh deb     build (Release) and make build/release/package/imutrace_VERSION_ARCH.deb
#                            with CPack; check it with lintian, its desktop entry and metainfo
#                            with their validators
#   packaging/dev.sh format  rewrite the sources with clang-format (CI checks they are unchanged)
# Environment: IMUTRACE_WERROR=ON makes warnings errors (CI sets it); BUILD_DIR overrides
# build/release.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
build_dir=${BUILD_DIR:-build/release}
sample=resources/samples/simulated-pipe/trial.json

# configure DIR [CMAKE OPTIONS...]: install what is missing, configure DIR.
configure() {
  local dir=$1
  shift
  bash packaging/install-deps.sh
  cmake -S . -B "$dir" -G Ninja -DIMUTRACE_WERROR="${IMUTRACE_WERROR:-OFF}" "$@"
}
build() {
  configure "$build_dir" -DCMAKE_BUILD_TYPE=Release
  cmake --build "$build_dir" -j2
}

# sanitized ON/OFF: configures build/sanitize with clang (its sanitizers build three times faster
# than GCC's here), the sanitizers and the fuzz targets' coverage; the GUI built or not.
sanitized() {
  CC=clang CXX=clang++ configure build/sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DIMUTRACE_SANITIZE=ON \
    -DIMUTRACE_FUZZ=ON -DIMUTRACE_BUILD_BENCH=OFF -DIMUTRACE_BUILD_GUI="$1"
}

have_display() { [ -n "${DISPLAY:-}" ] || [ -n "${WAYLAND_DISPLAY:-}" ]; }

# ctest in DIR, under xvfb-run when there is no display.
run_tests() {
  if have_display; then
    ctest --test-dir "$1" --output-on-failure -j2
  else
    xvfb-run -a -s "-screen 0 1600x1000x24" ctest --test-dir "$1" --output-on-failure -j2
  fi
}

sources() { git ls-files --cached --others --exclude-standard '*.cpp' '*.hpp' 2>/dev/null || find app core ui tests -name '*.[ch]pp'; }

case "${1:-}" in
  run)
    build
    if have_display; then
      exec "$build_dir/app/gui/imutrace" "$sample"
    fi
    out="$build_dir/sample-results"
    mkdir -p "$out"
    echo "No display: running imutrace-cli on the sample trial instead; results in $out"
    "$build_dir/app/cli/imutrace-cli" info "$sample" | tee "$out/info.txt"
    "$build_dir/app/cli/imutrace-cli" info --json "$sample" > "$out/info.json"
    "$build_dir/app/cli/imutrace-cli" process "$sample" --out "$out/trajectory" | tee "$out/process.txt"
    echo "Wrote $out/info.txt, $out/info.json, $out/process.txt and $out/trajectory/"
    ;;
  test)
    build
    run_tests "$build_dir"
    ;;
  bench)
    build
    # The workbench's figures need a display for the 3D view: xvfb-run (llvmpipe) without one.
    gl=()
    have_display || gl=(xvfb-run -a -s "-screen 0 1920x1200x24")
    for b in "$build_dir"/tests/bench/bench_*; do
      if [ -f "$b" ] && [ -x "$b" ]; then
        QT_XCB_GL_INTEGRATION=xcb_glx "${gl[@]}" "$b" --benchmark_counters_tabular=true
      fi
    done
    ;;
  sanitize)
    sanitized "${IMUTRACE_SANITIZE_GUI:-ON}"
    cmake --build build/sanitize -j2
    run_tests build/sanitize
    ;;
  fuzz)
    sanitized "$(sed -n 's/^IMUTRACE_BUILD_GUI:BOOL=//p' build/sanitize/CMakeCache.txt 2>/dev/null || echo OFF)"
    cmake --build build/sanitize -j2 --target fuzz_targets
    # Each execution writes its input to a file: in memory when /dev/shm is there.
    [ -w /dev/shm ] && export TMPDIR=/dev/shm
    budget=(-runs=1000000)
    [ -n "${FUZZ_SECONDS:-}" ] && budget=(-max_total_time="$FUZZ_SECONDS")
    # FUZZ_SEED=N repeats a run's mutations (CI fixes it: a failure there is reproducible); 0: new ones.
    for seeds in tests/fuzz/corpus/*/; do
      target=$(basename "$seeds")
      # New inputs go to the build's corpus, never into the sources' seeds.
      mkdir -p "build/sanitize/fuzz-corpus/$target" build/sanitize/fuzz-artifacts
      echo "== $target"
      "build/sanitize/tests/fuzz/$target" "${budget[@]}" -seed="${FUZZ_SEED:-0}" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
        -artifact_prefix=build/sanitize/fuzz-artifacts/ "build/sanitize/fuzz-corpus/$target" "$seeds"
    done
    ;;
  deb)
    build
    rm -f "$build_dir"/package/*.deb  # only this version's, for the checks below
    (cd "$build_dir" && cpack -B package)
    appstreamcli validate --no-net packaging/linux/org.imutrace.imutrace.metainfo.xml
    desktop-file-validate packaging/linux/org.imutrace.imutrace.desktop
    lintian --fail-on error "$build_dir"/package/*.deb
    ls "$build_dir"/package/*.deb
    ;;
  format)
    sources | xargs clang-format -i
    ;;
  *)
    sed -n '2,10p' "$0"
    exit 2
    ;;
esac
