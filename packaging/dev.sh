#!/usr/bin/env bash
# imutrace's developer entry point on a Debian 12 machine.
#   packaging/dev.sh run     install what is missing, build (Release), open the workbench on the
#                            bundled sample trial; with no display, run the CLI on it instead
#   packaging/dev.sh test    install, build, run the whole test suite with ctest
#   packaging/dev.sh bench   install, build, run the benchmarks and print their figures
#   packaging/dev.sh format  rewrite the sources with clang-format (CI checks they are unchanged)
# Environment: IMUTRACE_WERROR=ON makes warnings errors (CI sets it); BUILD_DIR overrides
# build/release.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
build_dir=${BUILD_DIR:-build/release}
sample=resources/samples/simulated-pipe/trial.json

build() {
  bash packaging/install-deps.sh
  cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DIMUTRACE_WERROR="${IMUTRACE_WERROR:-OFF}"
  cmake --build "$build_dir" -j2
}

have_display() { [ -n "${DISPLAY:-}" ] || [ -n "${WAYLAND_DISPLAY:-}" ]; }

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
    if have_display; then
      ctest --test-dir "$build_dir" --output-on-failure -j2
    else
      xvfb-run -a -s "-screen 0 1600x1000x24" ctest --test-dir "$build_dir" --output-on-failure -j2
    fi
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
  format)
    sources | xargs clang-format -i
    ;;
  *)
    sed -n '2,10p' "$0"
    exit 2
    ;;
esac
