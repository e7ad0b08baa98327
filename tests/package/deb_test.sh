#!/usr/bin/env bash
# The Debian package, tested from a throwaway root (CTest label `package`,
# cmake/package_tests.cmake, docs/packaging.md).
# Usage: deb_test.sh STEP BUILD_DIR SOURCE_DIR ROOT_DIR
#   build     cpack the build tree's .deb into ROOT_DIR/deb, unpack it (dpkg-deb -x) into
#             ROOT_DIR/root, its control files into ROOT_DIR/control; check the layout
#   run       the unpacked binaries: --check-config on the unpacked config, a short
#             sequence rendered by `twinsight sim`, the daemon on it; under strace, no
#             file access may reach into SOURCE_DIR or BUILD_DIR
#   lintian   lintian on the .deb: 0 errors (the tags it prints go to docs/packaging.md)
#   verify    systemd-analyze verify of the unpacked unit (--root: its binaries)
#   security  systemd-analyze security --offline of the unit: exposure <= 2.0
#   clean     remove ROOT_DIR
# A tool that is missing fails the step with what to install (scripts/setup).
set -euo pipefail
STEP=$1 BUILD=$(realpath "$2") SRC=$(realpath "$3") ROOT_DIR=$4
ROOT=$ROOT_DIR/root
fail() { echo "FAIL: $*" >&2; exit 1; }
need() { command -v "$1" >/dev/null || fail "$1 not found: install Debian package $2 (scripts/setup)"; }
deb() {
  local d=("$ROOT_DIR"/deb/*.deb)
  [ -f "${d[0]}" ] || fail "no .deb in $ROOT_DIR/deb (the build step failed?)"
  echo "${d[0]}"
}

case "$STEP" in
build)
  need cpack cmake
  need dpkg-deb dpkg
  need dpkg-shlibdeps dpkg-dev
  rm -rf "$ROOT_DIR"
  mkdir -p "$ROOT_DIR/deb"
  umask 022
  cpack --config "$BUILD/CPackConfig.cmake" -B "$ROOT_DIR/deb" > "$ROOT_DIR/cpack.log" 2>&1 ||
    { cat "$ROOT_DIR/cpack.log"; fail "cpack"; }
  rm -rf "$ROOT_DIR/deb/_CPack_Packages"
  DEB=$(deb)
  echo "built $DEB ($(du -k "$DEB" | cut -f1) KiB)"
  dpkg-deb -x "$DEB" "$ROOT"
  dpkg-deb -e "$DEB" "$ROOT_DIR/control"
  dpkg-deb -f "$DEB"
  for f in usr/bin/twinsightd usr/bin/twinsight etc/twinsight/twinsight.yaml \
           lib/systemd/system/twinsight.service \
           usr/share/twinsight/models/detector.yml usr/share/twinsight/models/heading.svm \
           usr/share/twinsight/models/heading.yaml usr/share/twinsight/camera/sim_1280x720.yaml \
           usr/share/twinsight/robot_model/igus_op/igus_op.urdf \
           usr/share/twinsight/robot_model/igus_op/LICENSE \
           usr/share/twinsight/scenarios/crossing.yaml \
           usr/share/twinsight/wireshark/nimbro_tt.lua usr/share/twinsight/wireshark/twinsight_pose.lua \
           usr/share/doc/twinsight/copyright usr/share/doc/twinsight/changelog.gz \
           usr/share/man/man1/twinsightd.1.gz usr/share/man/man1/twinsight.1.gz; do
    [ -e "$ROOT/$f" ] || fail "package lacks /$f"
  done
  [ -x "$ROOT/usr/bin/twinsightd" ] && [ -x "$ROOT/usr/bin/twinsight" ] || fail "binaries not executable"
  grep -qx /etc/twinsight/twinsight.yaml "$ROOT_DIR/control/conffiles" ||
    fail "/etc/twinsight/twinsight.yaml is not a conffile"
  grep -q '^StateDirectory=twinsight$' "$ROOT/lib/systemd/system/twinsight.service" ||
    fail "the unit does not make /var/lib/twinsight (StateDirectory=twinsight)"
  grep -q '^Depends:.*libopencv' "$ROOT_DIR/control/control" || fail "Depends: lacks the libraries"
  echo "layout ok"
  ;;
run)
  need strace strace
  W=$(mktemp -d "${TMPDIR:-/tmp}/twinsight-pkg-run.XXXXXX")
  trap 'rm -rf "$W"' EXIT
  cd "$W"  # nothing relative may resolve into the source tree
  BIN=$ROOT/usr/bin
  trace() { strace -f -qq -e trace=%file -o "$W/trace.$1" "${@:2}"; }
  trace check-d "$BIN/twinsightd" --check-config "$ROOT/etc/twinsight/twinsight.yaml" | tee "$W/out"
  grep -q OK "$W/out" || fail "twinsightd --check-config did not print OK"
  trace check-t "$BIN/twinsight" check-config "$ROOT/etc/twinsight/twinsight.yaml"
  # A short sequence, rendered with the packaged robot model and scenario.
  trace sim "$BIN/twinsight" sim --scenario "$ROOT/usr/share/twinsight/scenarios/crossing.yaml" \
    --out "$W/seq" --frames 6
  [ "$(ls "$W/seq/frames" | wc -l)" -eq 6 ] || fail "twinsight sim did not write 6 frames"
  # The installed config with the sequence as its source; relative data paths
  # (data/models/heading, data/camera/...) are found in the unpacked share folder.
  sed -e "s|^  uri: .*|  uri: \"folder:$W/seq/frames\"|" -e 's|^  on_end: .*|  on_end: stop|' \
      -e '/^heading_receiver:/,/^[a-z_]*:/{/^    - {id:/d;s|^  robots:.*|  robots: []|}' \
      "$ROOT/etc/twinsight/twinsight.yaml" > "$W/run.yaml"
  "$BIN/twinsightd" --check-config "$W/run.yaml" >/dev/null || fail "derived config invalid"
  rc=0
  trace daemon "$BIN/twinsightd" --config "$W/run.yaml" --run-for-frames 6 --run-for-s 120 \
    > "$W/daemon.log" 2>&1 || rc=$?
  [ "$rc" -eq 0 ] || { cat "$W/daemon.log"; fail "twinsightd exited $rc"; }
  cat "$W/daemon.log"
  grep -Eq 'stopped: [0-9]+ frames captured, [1-9][0-9]* processed' "$W/daemon.log" ||
    fail "the daemon processed no frame"
  # No file access into the build or source tree (the sequence and config live in $W).
  for t in "$W"/trace.*; do
    if grep -F -e "\"$SRC" -e "\"$BUILD" "$t" | grep -v '^[0-9]* execve(' > "$W/leak"; then
      head -5 "$W/leak" >&2
      fail "$(basename "$t"): file access into the source/build tree"
    fi
  done
  # ... and the data came from the unpacked share folder.
  S=$ROOT/usr/share/twinsight
  for want in daemon:models/detector.yml daemon:models/heading.svm \
              daemon:camera/sim_1280x720.yaml sim:robot_model/igus_op/igus_op.urdf; do
    grep -qF "\"$S/${want#*:}\"" "$W/trace.${want%%:*}" ||
      fail "${want%%:*} did not open the packaged ${want#*:}"
  done
  echo "installed binaries ran from $ROOT without the build tree"
  ;;
lintian)
  need lintian lintian
  DEB=$(deb)
  set +e
  lintian --tag-display-limit 0 --fail-on error "$DEB" | tee "$ROOT_DIR/lintian.txt"
  rc=${PIPESTATUS[0]}
  set -e
  grep -q '^E:' "$ROOT_DIR/lintian.txt" && fail "lintian errors"
  [ "$rc" -eq 0 ] || fail "lintian exited $rc"
  echo "lintian: 0 errors, $(grep -c '^W:' "$ROOT_DIR/lintian.txt" || true) warnings"
  ;;
verify)
  need systemd-analyze systemd
  # The unpacked package plus what the target system brings: systemd's own units
  # (sysinit.target, ...) and /bin/kill (ExecReload=), copied from this machine.
  SYS=$ROOT_DIR/sysroot
  rm -rf "$SYS"
  cp -a "$ROOT" "$SYS"
  mkdir -p "$SYS/lib/systemd/system" "$SYS/bin"
  cp -an /lib/systemd/system/. "$SYS/lib/systemd/system/"
  [ -x /bin/kill ] || fail "/bin/kill not found: install Debian package procps"
  cp -n /bin/kill "$SYS/bin/kill"
  out=$(systemd-analyze verify --root="$SYS" /lib/systemd/system/twinsight.service 2>&1) ||
    { echo "$out"; fail "systemd-analyze verify"; }
  [ -z "$out" ] || { echo "$out"; fail "systemd-analyze verify printed warnings"; }
  echo "systemd-analyze verify: clean"
  ;;
security)
  need systemd-analyze systemd
  # --threshold is on the 0..100 scale systemd uses inside (20 = exposure 2.0).
  systemd-analyze security --offline=true --threshold=20 --no-pager \
    "$ROOT/lib/systemd/system/twinsight.service" > "$ROOT_DIR/security.txt" 2>&1 ||
    { cat "$ROOT_DIR/security.txt"; fail "exposure above 2.0"; }
  grep 'Overall exposure' "$ROOT_DIR/security.txt"
  ;;
clean)
  rm -rf "$ROOT_DIR"
  ;;
*) fail "unknown step $STEP" ;;
esac
