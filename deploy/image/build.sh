#!/usr/bin/env bash
# echelon's container image, with no registry (docs/deployment.md): a Debian 12 base from the
# archive (debootstrap --variant=minbase, the packages of deploy/image/packages.txt), the
# echelon executable built on this machine and its data files, as a tarball that
# `docker import` (or `podman import`) turns into the image.
#   deploy/image/build.sh BINARY OUT_DIR [--import TAG]
# writes OUT_DIR/echelon-image.tar; the base is kept in OUT_DIR/base-<hash of the package
# list>.tar and made again only when the list changes. --import TAG imports it into the engine
# that DOCKER_HOST (or the default socket) names.
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: $0 BINARY OUT_DIR [--import TAG]" >&2; exit 2; }
binary=$(realpath "$1") out=$2 tag=
[ "${3:-}" = --import ] && tag=${4:?--import needs a tag}
root=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$out"
out=$(realpath "$out")
packages=$(grep -v '^#' "$root/deploy/image/packages.txt" | grep -v '^$' | paste -sd, -)
base="$out/base-$(printf '%s' "$packages" | sha256sum | cut -c1-12).tar"
work=$(mktemp -d "$out/rootfs.XXXXXX")
trap 'rm -rf "$work"' EXIT
if [ ! -f "$base" ]; then
  echo "debootstrap: bookworm minbase with $packages"
  mirror=${ECHELON_DEBIAN_MIRROR:-http://deb.debian.org/debian}
  debootstrap --variant=minbase --include="$packages" bookworm "$work" "$mirror" > "$out/debootstrap.log" 2>&1 ||
    { tail -20 "$out/debootstrap.log"; exit 1; }
  # What a container never uses: the package lists and caches, documentation, translations.
  rm -rf "$work"/var/cache/apt/* "$work"/var/lib/apt/lists/* "$work"/usr/share/doc/* \
    "$work"/usr/share/man/* "$work"/usr/share/locale/* "$work"/usr/share/info/*
  tar -C "$work" -cf "$base.part" . && mv "$base.part" "$base"
  rm -rf "$work" && mkdir -p "$work"
fi
tar -C "$work" -xf "$base"
install -D -m 755 "$binary" "$work/opt/echelon/bin/echelon"
mkdir -p "$work/opt/echelon/deploy"
cp -r "$root/config" "$root/scenarios" "$work/opt/echelon/"
cp -r "$root/deploy/qos" "$work/opt/echelon/deploy/"
# Every library the executable needs resolves inside the image, and it runs there.
chroot "$work" /opt/echelon/bin/echelon --version > /dev/null ||
  { echo "echelon does not run in the image:"; chroot "$work" ldd /opt/echelon/bin/echelon | grep "not found"; exit 1; }
tar -C "$work" -cf "$out/echelon-image.tar.part" . && mv "$out/echelon-image.tar.part" "$out/echelon-image.tar"
# Which executable it holds: the container tests refuse an image older than the build.
sha256sum < "$binary" | cut -d" " -f1 > "$out/echelon-image.binary.sha256"
echo "$out/echelon-image.tar: $(du -m "$out/echelon-image.tar" | cut -f1) MB ($(chroot "$work" /opt/echelon/bin/echelon --version))"
if [ -n "$tag" ]; then
  docker import \
    --change 'ENTRYPOINT ["/opt/echelon/bin/echelon"]' \
    --change 'ENV ECHELON_QOS=/opt/echelon/deploy/qos/loopback.xml' \
    --change 'WORKDIR /echelon' \
    "$out/echelon-image.tar" "$tag" > /dev/null
  echo "imported as $tag"
fi
