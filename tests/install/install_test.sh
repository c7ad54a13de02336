#!/usr/bin/env bash
# ctest install.prefix: `cmake --install` into a temp prefix, then use it
# as a user and as another project would, with this build tree and its
# source tree out of the way:
#   1. no path of the source or build tree is in the installed binaries
#      (their code and data; debug info aside, which `--strip` and the .deb
#      drop);
#   2. the installed `hestia route kitchen bedroom` answers from another
#      folder with no HESTIA_* variable set, starting from the installed
#      saved rules state; where this host allows a mount namespace, with
#      the source tree (and the build inside it) hidden under an empty
#      tmpfs;
#   3. a consumer project (tests/install/consumer) finds the prefix with
#      find_package(Hestia), builds, and gets the route and the map, run
#      from its build folder (HESTIA_DATA_DIR) and installed into the
#      prefix (no variable).
# Usage: install_test.sh SOURCE_DIR BUILD_DIR [CONSUMER_CXX_FLAGS]
set -euo pipefail
src=$(realpath "$1")
build=$(realpath "$2")
consumer_flags=${3:-}
tmp=$(mktemp -d /tmp/hestia_install_test.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix
fail() { echo "install_test: FAIL: $*" >&2; exit 1; }
clean_env() { env -u HESTIA_DATA_DIR -u HESTIA_RULES_DIR -u HESTIA_RULES_STATE -u HESTIA_FACTS_DIR \
  -u HESTIA_SCRIPTS_DIR -u HESTIA_STATE "$@"; }

cmake --install "$build" --prefix "$prefix" >"$tmp/install.log" || { cat "$tmp/install.log"; fail "cmake --install"; }
for f in bin/hestia bin/hestia-full share/hestia/prolog/hestia.pl share/hestia/hestia-rules.prc \
         share/hestia/facts/thesis_house.pl share/hestia/examples/scripts/thesis_morning.pl \
         share/hestia/people/cohort/README.md share/hestia/people/cohort/s11/1.pgm \
         include/hestia/kb/knowledge_base.hpp lib/cmake/Hestia/HestiaConfig.cmake; do
  [ -e "$prefix/$f" ] || fail "cmake --install did not install $f"
done

# 1. Paths compiled in: read from copies without debug info. A sanitizer
# build also keeps the name of every instrumented source file as data (the
# file:line of its reports), which is not a path the program looks in: there
# source-file names (.cpp, .hpp, .h, .cc, and the unity build's .cxx) are let through, and any other path of
# the trees (a folder, a rule file, the saved state) still fails.
sanitizer_files='^$'
case "$consumer_flags" in *-fsanitize*) sanitizer_files='\.(cpp|hpp|h|cc|cxx)$' ;; esac
for b in hestia hestia-full; do
  objcopy --strip-debug "$prefix/bin/$b" "$tmp/$b.stripped"
  if strings "$tmp/$b.stripped" | grep -F -e "$src" -e "$build" | grep -Ev "$sanitizer_files" >"$tmp/paths.txt"; then
    fail "bin/$b has paths of the source or build tree compiled in: $(head -3 "$tmp/paths.txt")"
  fi
done

# 2. The installed binary, run from elsewhere.
mkdir "$tmp/elsewhere"
run_installed() {  # ARGS... run in $tmp/elsewhere with a clean environment
  (cd "$tmp/elsewhere" && clean_env "$prefix/bin/hestia" "$@")
}
out=$(run_installed route kitchen bedroom) || fail "installed hestia route: $out"
grep -q "^kitchen -> bedroom: cost 700, 7 steps" <<<"$out" || fail "installed hestia route answered: $out"
run_installed query "current_prolog_flag(saved_program, true)" >/dev/null \
  || fail "the installed hestia did not start from the installed saved rules state"
out=$(run_installed map --png "$tmp/elsewhere/house.png") || fail "installed hestia map (in hestia-full): $out"
[ -s "$tmp/elsewhere/house.png" ] || fail "installed hestia map drew no picture"
if unshare --mount true 2>/dev/null; then
  out=$(cd "$tmp/elsewhere" && clean_env unshare --mount sh -c \
    'mount -t tmpfs none "$1" && "$2/bin/hestia" route kitchen bedroom' sh "$src" "$prefix") \
    || fail "installed hestia with the source tree hidden: $out"
  grep -q "^kitchen -> bedroom: cost 700" <<<"$out" || fail "with the source tree hidden: $out"
  echo "install_test: the installed hestia answers with $src hidden"
else
  echo "install_test: no mount namespace here: checked by the paths in the binaries only"
fi

# 3. Another project, built against the prefix.
cmake -S "$src/tests/install/consumer" -B "$tmp/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_INSTALL_PREFIX="$prefix" -DCMAKE_CXX_FLAGS="$consumer_flags" \
  >"$tmp/consumer.log" 2>&1 \
  || { cat "$tmp/consumer.log"; fail "configuring the consumer project"; }
grep -q "Hestia 0.1.0, data in $prefix/share/hestia" "$tmp/consumer.log" || { cat "$tmp/consumer.log"; fail "Hestia_DATA_DIR"; }
cmake --build "$tmp/consumer" >>"$tmp/consumer.log" 2>&1 || { cat "$tmp/consumer.log"; fail "building the consumer"; }
check_consumer() {  # OUTPUT WHAT
  grep -q "^house $prefix/share/hestia/facts/thesis_house.pl$" <<<"$1" || fail "$2: $1"
  grep -q "^route kitchen -> bedroom cost 700: kitchen door_one .* bedroom$" <<<"$1" || fail "$2: $1"
  grep -q "^map [0-9]*x[0-9]* cells$" <<<"$1" || fail "$2: $1"
}
out=$(cd "$tmp/elsewhere" && clean_env HESTIA_DATA_DIR="$prefix/share/hestia" "$tmp/consumer/hestia-consumer" 2>&1) \
  || fail "consumer with HESTIA_DATA_DIR: $out"
check_consumer "$out" "consumer with HESTIA_DATA_DIR"
out=$(cd "$tmp/elsewhere" && clean_env "$tmp/consumer/hestia-consumer" 2>&1) && fail "consumer outside the prefix found data: $out"
grep -q "set HESTIA_DATA_DIR" <<<"$out" || fail "consumer outside the prefix, no hint: $out"
cmake --install "$tmp/consumer" >/dev/null
out=$(cd "$tmp/elsewhere" && clean_env "$prefix/bin/hestia-consumer" 2>&1) || fail "installed consumer: $out"
check_consumer "$out" "installed consumer"
echo "install_test: ok"
