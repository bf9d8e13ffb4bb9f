#!/bin/bash
# ctest experiments.provenance.BuildIdentityTracksCommitAndEdits: cmake/build_identity.cmake on a
# scratch git repository. Clean -> dirty false; an untracked file changes nothing; an edit of a
# tracked file -> dirty with a diff hash, another edit -> another hash; a commit -> clean at the new
# commit; an unchanged state never rewrites the file (no needless rebuild).
# Environment: SRC (the source tree), CMAKE (cmake executable).
set -euo pipefail
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
git init -q repo
git -C repo config user.email test@example.invalid
git -C repo config user.name test
echo one > repo/f.txt
git -C repo add f.txt
git -C repo commit -qm one
gen() { "$CMAKE" -DSOURCE_DIR="$tmp/repo" -DOUT="$tmp/id.cpp" -DGIT="$(command -v git)" -P "$SRC/cmake/build_identity.cmake"; }
field() { sed -n "s/.*$1 = \\(.*\\);/\\1/p" id.cpp | tr -d '"'; }
fail() { echo "FAIL: $*" >&2; cat id.cpp >&2; exit 1; }

gen
[ "$(field kGitCommit)" = "$(git -C repo rev-parse --short=7 HEAD)" ] || fail "commit"
[ "$(field kGitCommitFull)" = "$(git -C repo rev-parse HEAD)" ] || fail "full commit"
[ "$(field kGitDirty)" = false ] || fail "clean tree reported dirty"
[ -z "$(field kGitDiffHash)" ] || fail "clean tree has a diff hash"
touch -d '2000-01-01 00:00:00' id.cpp
before=$(stat -c %Y id.cpp)
gen
[ "$(stat -c %Y id.cpp)" = "$before" ] || fail "rewritten although unchanged"

echo scratch > repo/untracked.txt
gen
[ "$(field kGitDirty)" = false ] || fail "an untracked file made the tree dirty"

echo two >> repo/f.txt
gen
[ "$(field kGitDirty)" = true ] || fail "edit not seen"
h1=$(field kGitDiffHash)
[[ "$h1" =~ ^[0-9a-f]{10}$ ]] || fail "diff hash '$h1'"
echo three >> repo/f.txt
gen
h2=$(field kGitDiffHash)
[ "$h2" != "$h1" ] || fail "another edit, same diff hash"

git -C repo commit -qam two
gen
[ "$(field kGitDirty)" = false ] || fail "committed tree reported dirty"
[ "$(field kGitCommit)" = "$(git -C repo rev-parse --short=7 HEAD)" ] || fail "new commit not seen"
echo ok
