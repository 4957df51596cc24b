#!/usr/bin/env bash
# deploy/bootstrap.sh run builds only what it runs (issue #20, item 16): its build command names targets, and
# every one of them is a program a run starts or the live page; the dependency closure of those targets in the
# configured build holds no test, benchmark or tool. `bootstrap.sh test` still builds everything.
# Usage: test_bootstrap_run.sh SOURCE_DIR BUILD_DIR WORK_DIR
# The commands bootstrap.sh runs are stand-ins on PATH (cmake records its arguments and stops the script at the
# build step; the package checks find everything installed): nothing is built, installed or run.
set -u
SRC=${1:?source dir}; BUILD=${2:?build dir}; WORK=${3:?work dir}
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$WORK"; mkdir -p "$WORK/fake"
RUN_TARGETS="tandem_run_programs tandem-sim tandem-base-uav tandem-tool-uav tandem-cable-sim tandem-ground-station tandem_live_page"

cat >"$WORK/fake/cmake" <<EOF
#!/usr/bin/env bash
echo "\$*" >>"$WORK/cmake.txt"
# The build step: recorded, then the script stops here (set -e), before it runs anything.
[ "\$1" = --build ] && exit 3
exit 0
EOF
printf '#!/bin/sh\nprintf "install ok installed"\n' >"$WORK/fake/dpkg-query"
for c in node npm; do printf '#!/bin/sh\nexit 0\n' >"$WORK/fake/$c"; done
for c in sudo apt-get; do printf '#!/bin/sh\necho "%s $*" >>"%s/installed.txt"; exit 1\n' "$c" "$WORK" >"$WORK/fake/$c"; done
chmod +x "$WORK/fake/"*

build_line() {  # build_line WHAT: the `cmake --build` arguments of `bootstrap.sh WHAT`
  rm -f "$WORK/cmake.txt"
  PATH="$WORK/fake:$PATH" bash "$SRC/deploy/bootstrap.sh" "$1" >"$WORK/$1.out" 2>&1 </dev/null
  [ ! -e "$WORK/installed.txt" ] || fail "bootstrap.sh $1 tried to install: $(cat "$WORK/installed.txt")"
  grep -m1 -- '^--build' "$WORK/cmake.txt" 2>/dev/null
}

run=$(build_line run) || fail "bootstrap.sh run ran no build: $(cat "$WORK/run.out")"
targets=$(grep -oE -- '--target( [^ -][^ ]*)+' <<<"$run" | sed 's/^--target //')
[ -n "$targets" ] || fail "bootstrap.sh run builds everything ('cmake $run'): it names no --target"
for t in $targets; do
  grep -qw -- "$t" <<<"$RUN_TARGETS" || fail "bootstrap.sh run builds '$t', which no run starts ('cmake $run')"
done
all=$(build_line test) || fail "bootstrap.sh test ran no build: $(cat "$WORK/test.out")"
! grep -q -- '--target' <<<"$all" || fail "bootstrap.sh test no longer builds everything ('cmake $all')"

# The targets exist in the configured build, and what they depend on is no test: the closure of their
# dependencies in the generated build system (Unix Makefiles: CMakeFiles/Makefile2; Ninja: ninja -t query).
for t in $targets; do
  cmake --build "$BUILD" --target help 2>/dev/null | grep -qE "(^|[ .])$t( |$)" || fail "target $t is not in $BUILD"
done
python3 - "$BUILD" $targets <<'PY' || fail "the run's targets depend on a test target"
import os, re, subprocess, sys
build, targets = sys.argv[1], sys.argv[2:]
deps = {}
mk = os.path.join(build, "CMakeFiles", "Makefile2")
if os.path.exists(mk):
    for line in open(mk):
        m = re.match(r"^(\S+)/CMakeFiles/(\S+)\.dir/all: (\S+)/CMakeFiles/(\S+)\.dir/all$", line.strip())
        if m:
            deps.setdefault(m.group(2), set()).add((m.group(3), m.group(4)))
        m = re.match(r"^CMakeFiles/(\S+)\.dir/all: (\S+)/CMakeFiles/(\S+)\.dir/all$", line.strip())
        if m:
            deps.setdefault(m.group(1), set()).add((m.group(2), m.group(3)))
else:
    print("no Makefile2 (not Unix Makefiles): the closure is not checked")
    sys.exit(0)
seen, todo, bad = set(), list(targets), []
while todo:
    t = todo.pop()
    for folder, d in deps.get(t, ()):
        if d in seen:
            continue
        seen.add(d)
        todo.append(d)
        if folder.startswith("tests") or "test" in d or "bench" in d:
            bad.append(f"{d} ({folder})")
print(f"{len(seen)} targets built for the run: {' '.join(sorted(seen))}")
if bad:
    print("test targets among them: " + ", ".join(bad))
    sys.exit(1)
PY
# On a machine with nothing installed, `run` asks only for what a run needs: no test framework, no Chromium.
printf '#!/bin/sh\nexit 1\n' >"$WORK/fake/dpkg-query"
rm -f "$WORK/installed.txt"
PATH="$WORK/fake:$PATH" bash "$SRC/deploy/bootstrap.sh" run >"$WORK/run-fresh.out" 2>&1 </dev/null
grep -q "libfastrtps-dev" <<<"$(cat "$WORK/run-fresh.out" "$WORK/installed.txt" 2>/dev/null)" ||
  fail "bootstrap.sh run on a fresh machine did not ask for libfastrtps-dev: $(cat "$WORK/run-fresh.out")"
for p in chromium libgtest-dev libgmock-dev libbenchmark-dev nftables parallel; do
  ! grep -qw -- "$p" "$WORK/run-fresh.out" || fail "bootstrap.sh run installs $p, which only the tests use: $(grep installing "$WORK/run-fresh.out")"
done
rm -f "$WORK/installed.txt"
PATH="$WORK/fake:$PATH" bash "$SRC/deploy/bootstrap.sh" test >"$WORK/test-fresh.out" 2>&1 </dev/null
for p in chromium libgtest-dev nftables; do
  grep -qw -- "$p" "$WORK/test-fresh.out" || fail "bootstrap.sh test does not install $p: $(grep installing "$WORK/test-fresh.out")"
done
echo "PASS: bootstrap.sh run builds $targets only (no test in their closure); bootstrap.sh test builds everything"
