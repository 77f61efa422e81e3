#!/usr/bin/env bash
# Builds oneTBB with ThreadSanitizer into PREFIX, for `make test-tsan`: usage tsan-tbb.sh PREFIX
#
# ThreadSanitizer sees an ordering between threads only where instrumented code makes it.
# Debian's libtbb is not instrumented, so its task hand-offs look unordered and every parallel
# loop reports races that are not there. The same oneTBB release Debian ships (its source from
# Debian's archive, checked against the digest Debian publishes) is built here with
# TBB_SANITIZE=thread; the sanitized build links and runs against it (Embree, which loads the
# same libtbb.so.12, with it).
set -euo pipefail
prefix=${1:?usage: scripts/tsan-tbb.sh PREFIX}
[ -f "$prefix/lib/libtbb.so.12" ] && exit 0

version=2021.8.0
tarball=onetbb_$version.orig.tar.xz
sha256=7e9111b8bb59c8800bf6d0b06afe7b0891937443d2dae1ee1101c8e2ede6a7ef
installed=$(dpkg-query -W -f='${Version}' libtbb-dev)
case "$installed" in
  "$version"*) ;;
  *) echo "odibr: libtbb-dev is $installed, the sanitized oneTBB is $version" >&2; exit 1 ;;
esac

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "odibr: building oneTBB $version with ThreadSanitizer into $prefix"
curl -sSfL -m 300 -o "$work/$tarball" "http://deb.debian.org/debian/pool/main/o/onetbb/$tarball"
echo "$sha256  $work/$tarball" | sha256sum -c --quiet -
mkdir "$work/src"
tar xf "$work/$tarball" -C "$work/src" --strip-components=1
cmake -S "$work/src" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DTBB_SANITIZE=thread -DTBB_TEST=OFF -DTBB_EXAMPLES=OFF -DTBBMALLOC_BUILD=OFF -DTBB_STRICT=OFF \
  -DCMAKE_INSTALL_PREFIX="$prefix" > "$work/configure.log"
cmake --build "$work/build" > "$work/build.log"
cmake --install "$work/build" > /dev/null
