#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# deb_package_test.sh BUILD_DIR VERSION GUI(ON|OFF) [PYTHON(ON|OFF)]
# Builds the Debian package with CPack, checks its control fields (Depends from shlibdeps,
# section, maintainer, conffiles), extracts it into a scratch root outside the build tree and
# runs the installed `cmglab run --rig ecp750 --sequence <installed preset>` from there — the
# binary must find the installed resources (its --version says which), not the source tree. Then
# `man -l` of the installed pages, `desktop-file-validate` and `appstreamcli validate`. With
# PYTHON=ON the installed module is imported from the scratch root (PYTHONPATH) and runs the
# installed preset, finding the installed resources beside itself.
set -euo pipefail
build="$1"
version="$2"
gui="$3"
python="${4:-OFF}"
work="$(mktemp -d /tmp/cmglab-deb-test.XXXXXX)"
trap 'rm -rf "$work"' EXIT
fail() {
  echo "deb_package_test: FAIL: $*" >&2
  exit 1
}
step() { echo "deb_package_test: $*"; }

step "cpack -G DEB"
if ! cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work/pkg" >"$work/cpack.log" 2>&1; then
  cat "$work/cpack.log" >&2
  fail "cpack -G DEB failed"
fi
shopt -s nullglob
debs=("$work"/pkg/cmglab_"$version"_*.deb)
[ ${#debs[@]} -eq 1 ] || fail "expected one cmglab_${version}_<arch>.deb, got: ${debs[*]:-none}"
deb="${debs[0]}"
step "built $(basename "$deb") ($(du -k "$deb" | cut -f1) KiB)"

field() { dpkg-deb -f "$deb" "$1"; }
[ "$(field Package)" = cmglab ] || fail "Package: $(field Package)"
[ "$(field Version)" = "$version" ] || fail "Version: $(field Version)"
[ "$(field Section)" = science ] || fail "Section: $(field Section)"
[[ "$(field Maintainer)" == *"<"*"@"*">" ]] || fail "Maintainer is not 'Name <email>': $(field Maintainer)"
[[ "$(field Description)" == *"control-moment-gyroscope"* ]] || fail "Description: $(field Description)"
depends="$(field Depends)"
step "Depends: $depends"
need=(libc6 libstdc++6 libmatio11 passwd)
[ "$gui" = ON ] && need+=(libqt5widgets5 libqt5gui5 libqt5core5a libqwt-qt5-6 libqt5datavisualization5)
for p in "${need[@]}"; do
  re="$(sed 's/[+.]/\\&/g' <<<"$p")"  # libstdc++6: '+' is literal
  grep -Eq "(^|, |\| )$re( |,|$)" <<<"$depends" || fail "Depends lacks $p (shlibdeps): $depends"
done
# Every package named is a real Debian package (here: installed, since the build linked it).
for p in $(tr ',' '\n' <<<"$depends" | sed 's/(.*//; s/|.*//; s/ //g'); do
  dpkg-query -W "$p" >/dev/null 2>&1 || fail "Depends names $p, which is no installed package"
done
dpkg-deb -e "$deb" "$work/control"
grep -qx /etc/security/limits.d/95-cmglab.conf "$work/control/conffiles" ||
  fail "the limits.d file is not a conffile"
[ -x "$work/control/postinst" ] || fail "no executable postinst (creates the group cmglab)"
grep -q "groupadd --system cmglab" "$work/control/postinst" || fail "postinst does not create the group"

step "dpkg-deb -x into a scratch root"
root="$work/root"
dpkg-deb -x "$deb" "$root"
files=(usr/bin/cmglab usr/bin/cmglab-rig
       usr/share/cmglab/resources/rigs/ecp750.json
       usr/share/cmglab/resources/sequences/ecp750/single-loop.json
       usr/share/man/man1/cmglab.1.gz usr/share/man/man1/cmglab-rig.1.gz
       usr/share/doc/cmglab/copyright usr/share/doc/cmglab/third-party.md
       etc/security/limits.d/95-cmglab.conf)
if [ "$python" = ON ]; then
  modules=("$root"/usr/lib/python3/dist-packages/cmglab.cpython-*.so)
  [ ${#modules[@]} -eq 1 ] || fail "expected one usr/lib/python3/dist-packages/cmglab.cpython-*.so"
  grep -Eq "(^|, )python3-numpy(,|$)" <<<"$(field Recommends)" ||
    fail "Recommends lacks python3-numpy: $(field Recommends)"
fi
if [ "$gui" = ON ]; then
  files+=(usr/share/applications/org.cmglab.cmglab.desktop
          usr/share/metainfo/org.cmglab.cmglab.metainfo.xml
          usr/share/icons/hicolor/scalable/apps/cmglab.svg)
  for s in 16 24 32 48 64 128 256; do files+=("usr/share/icons/hicolor/${s}x${s}/apps/cmglab.png"); done
fi
for f in "${files[@]}"; do [ -s "$root/$f" ] || fail "the package lacks $f"; done
grep -q '^@cmglab.*rtprio' "$root/etc/security/limits.d/95-cmglab.conf" || fail "no rtprio line"
if [ "$gui" = ON ]; then
  python3 - "$root/usr/share/icons/hicolor" <<'PY' || fail "the PNG icons are not PNGs of their size"
import struct, sys
for n in (16, 24, 32, 48, 64, 128, 256):
    data = open("%s/%dx%d/apps/cmglab.png" % (sys.argv[1], n, n), "rb").read(24)
    assert data[:8] == b"\x89PNG\r\n\x1a\n", n
    assert struct.unpack(">II", data[16:24]) == (n, n), (n, struct.unpack(">II", data[16:24]))
PY
fi

step "the installed binaries, run from the scratch root"
run_env=(env -u CMGLAB_RESOURCES -u DISPLAY -u WAYLAND_DISPLAY -u QT_QPA_PLATFORM HOME="$work/home")
resources="$root/usr/share/cmglab/resources"
"${run_env[@]}" "$root/usr/bin/cmglab" --version >"$work/version.txt" || fail "cmglab --version failed"
cat "$work/version.txt"
grep -qx "cmglab $version" <(head -n 1 "$work/version.txt") || fail "first --version line"
grep -q '^git: .' "$work/version.txt" || fail "--version names no git describe"
grep -q '^build: .' "$work/version.txt" || fail "--version names no build type"
grep -qx "resources: $resources" "$work/version.txt" ||
  fail "the installed cmglab does not use the installed resources ($resources)"
# The same binary without its share/ beside it must not fall back on the build machine's
# checkout (that fallback is for binaries inside their own build tree only).
mkdir -p "$work/lonely/bin"
cp "$root/usr/bin/cmglab" "$work/lonely/bin/"
"${run_env[@]}" "$work/lonely/bin/cmglab" --version | grep -q '^resources: not found' ||
  fail "a cmglab without installed resources found some elsewhere: $("${run_env[@]}" "$work/lonely/bin/cmglab" --version | tail -n 1)"
"${run_env[@]}" "$root/usr/bin/cmglab-rig" --version | grep -qx "cmglab-rig $version" ||
  fail "cmglab-rig --version"
preset="$resources/sequences/ecp750/single-loop.json"
set +e
"${run_env[@]}" "$root/usr/bin/cmglab" run --rig ecp750 --sequence "$preset" \
  --set plant.friction.axis1.coulomb=0 --set plant.friction.axis2.coulomb=0 \
  --set plant.friction.axis4.coulomb=0 --summary "$work/summary.json" >"$work/run.log" 2>&1
rc=$?
set -e
[ $rc -eq 0 ] || { cat "$work/run.log" >&2; fail "cmglab run of the installed preset: exit $rc"; }
python3 - "$work/summary.json" "$preset" <<'PY' || fail "summary of the installed run"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["status"] == "completed", s["status"]
assert s["rig"] == "ecp750", s["rig"]
assert s["sequence"], s["sequence"]
assert all(c["pass"] for c in s["checks"]), [c for c in s["checks"] if not c["pass"]]
print("deb_package_test: installed run completed, %d checks passed" % len(s["checks"]))
PY

# By name, as a lab user types it: the installed preset of that name.
"${run_env[@]}" "$root/usr/bin/cmglab" run --rig gyrobike --sequence recovery \
  --summary "$work/by-name.json" >"$work/by-name.log" 2>&1 ||
  { cat "$work/by-name.log" >&2; fail "cmglab run --sequence recovery (a preset by name)"; }
python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); assert s["status"]=="completed", s["status"]' \
  "$work/by-name.json" || fail "the preset run by name did not complete"

if [ "$python" = ON ]; then
  step "the installed Python module, imported from the scratch root"
  # From a directory outside the build tree, with only the scratch root on PYTHONPATH: the module
  # must find the resources installed beside it, not the checkout's nor /usr/share's.
  (cd "$work" && "${run_env[@]}" PYTHONPATH="$root/usr/lib/python3/dist-packages" /usr/bin/python3 - \
    "$preset" "$resources" "$root" >"$work/python.log" 2>&1 <<'PY') ||
import os, sys
import cmglab
preset, resources, root = sys.argv[1:]
assert cmglab.__file__.startswith(root + "/usr/lib/python3/dist-packages/"), cmglab.__file__
assert cmglab.resource_dir() == resources, (cmglab.resource_dir(), resources)
r = cmglab.run("ecp750", sequence=preset)
print(r.status)
assert r.status == "completed", r.summary["status"]
assert len(r.signals["t"]) == r.summary["ticks"], (len(r.signals["t"]), r.summary["ticks"])
assert cmglab.run("gyrobike", sequence="recovery").status == "completed"
PY
    { cat "$work/python.log" >&2; fail "import cmglab from the scratch root"; }
  grep -qx completed "$work/python.log" || fail "the installed module's run: $(cat "$work/python.log")"
fi

step "man -l of the installed pages"
for page in cmglab cmglab-rig; do
  MANWIDTH=100 man -l -P cat "$root/usr/share/man/man1/$page.1.gz" >"$work/$page.man" 2>"$work/$page.manerr" ||
    fail "man -l $page.1.gz failed: $(cat "$work/$page.manerr")"
  grep -q "^NAME" "$work/$page.man" || fail "$page.1 has no NAME section"
  grep -q "^EXIT STATUS" "$work/$page.man" || fail "$page.1 has no EXIT STATUS section"
  grep -q -- "--version" "$work/$page.man" || fail "$page.1 does not list --version (from --help)"
done
grep -q "rig emulator" "$work/cmglab-rig.man" || fail "cmglab-rig.1 NAME"
grep -q "cmglab run\|run  *Run\|run " "$work/cmglab.man" || fail "cmglab.1 lists no sub-command"

if [ "$gui" = ON ]; then
  step "desktop-file-validate, appstreamcli validate"
  desktop-file-validate "$root/usr/share/applications/org.cmglab.cmglab.desktop" ||
    fail "desktop-file-validate"
  appstreamcli validate --no-net --explain "$root/usr/share/metainfo/org.cmglab.cmglab.metainfo.xml" ||
    fail "appstreamcli validate"
  grep -q "<release version=\"$version\"" "$root/usr/share/metainfo/org.cmglab.cmglab.metainfo.xml" ||
    fail "metainfo does not list release $version"
fi
echo "deb_package_test: all checks passed"
