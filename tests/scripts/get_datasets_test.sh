#!/usr/bin/env bash
# Tests scripts/get_datasets.sh without the network: fake source folders are
# built from a reference data folder (g2o/, starry_night/) given as $1, and
# the script's --from mode, its checksum and atomic-rename handling, its
# error messages and exit statuses are checked. If curl is installed, the
# download path is also run, against file:// URLs.
#
#   bash tests/scripts/get_datasets_test.sh DATA_DIR
set -uo pipefail

data=${1:-}
if [ -z "$data" ] || [ ! -d "$data/g2o" ]; then
  echo "SKIP: no reference data folder"
  exit 0
fi
data=$(cd "$data" && pwd)
script=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/scripts/get_datasets.sh

# Any download that a check does not ask for goes nowhere.
export GET_DATASETS_G2O_BASE_URL=file:///nonexistent/g2o
export GET_DATASETS_STARRY_NIGHT_URLS=file:///nonexistent/dataset3.mat

files=(g2o/tinyGrid3D.g2o g2o/smallGrid3D.g2o g2o/sphere2500.g2o g2o/parking-garage.g2o
       g2o/intel.g2o g2o/MIT.g2o g2o/manhattan.g2o)
only=()
if [ -f "$data/starry_night/dataset3.mat" ]; then
  files+=(starry_night/dataset3.mat)
else
  only=(--only g2o)
fi

source "$(dirname "${BASH_SOURCE[0]}")/script_checks.sh"
# no_stray DIR: DIR holds only the expected files (no temporary file left).
no_stray() {
  local f rel
  while IFS= read -r f; do
    rel=${f#"$1"/}
    case " ${files[*]} " in *" $rel "*) ;; *) echo "stray file: $rel" >&2; return 1 ;; esac
  done < <(find "$1" -type f)
}
all_match() {  # all_match DIR: every expected file is in DIR, identical to the reference
  local name
  for name in "${files[@]}"; do
    cmp -s "$data/$name" "$1/$name" || { echo "missing or different: $1/$name" >&2; return 1; }
  done
}
each_line() {  # each_line TEXT FORMAT: a line FORMAT % name for every expected file
  local name
  for name in "${files[@]}"; do
    # shellcheck disable=SC2059  # the format is the caller's
    has_line "$1" "$(printf "$2" "$name")" || { echo "no line for $name" >&2; return 1; }
  done
}

# 1. A fake source folder, a copy of the reference files.
fake=$work/fake
for name in "${files[@]}"; do
  mkdir -p "$(dirname "$fake/$name")"
  cp "$data/$name" "$fake/$name"
done
chmod -R u+w "$fake"

# 2. --from copies every file.
dest1=$work/dest1
run --from "$fake" --dest "$dest1" "${only[@]}"
check "--from exits 0 (got $status: $err)" [ "$status" -eq 0 ]
check "--from: every file arrived, identical" all_match "$dest1"
check "--from: no stray file" no_stray "$dest1"
check "--from: 'ok NAME (copied)' for every file" each_line "$out" "ok %s (copied)"
check "--from: nothing on stderr" [ -z "$err" ]

# 3. A second run skips what is present.
run --from "$fake" --dest "$dest1" "${only[@]}"
check "second run exits 0" [ "$status" -eq 0 ]
check "second run: 'ok NAME (present)' for every file" each_line "$out" "ok %s (present)"
check "second run: files unchanged" all_match "$dest1"

# ... and replaces a present copy with the wrong checksum.
echo x >> "$dest1/g2o/intel.g2o"
run --from "$fake" --dest "$dest1" "${only[@]}"
check "bad present copy: exits 0" [ "$status" -eq 0 ]
check "bad present copy: fetched again" has_line "$out" "ok g2o/intel.g2o (copied)"
check "bad present copy: replaced" all_match "$dest1"

# 4. A corrupted source file: exit 1, one line, no file and no temporary left.
bad=$work/bad
cp -R "$fake" "$bad"
chmod -R u+w "$bad"
printf x >> "$bad/g2o/MIT.g2o"
want=$(sha256sum < "$data/g2o/MIT.g2o" | cut -d' ' -f1)
got=$(sha256sum < "$bad/g2o/MIT.g2o" | cut -d' ' -f1)
dest2=$work/dest2
run --from "$bad" --dest "$dest2" "${only[@]}"
check "mismatch exits 1 (got $status)" [ "$status" -eq 1 ]
check "mismatch: one line on stderr" one_line "$err"
check "mismatch: the message" [ "$err" = \
  "get_datasets.sh: g2o/MIT.g2o: SHA-256 mismatch (expected $want, got $got)" ]
check "mismatch: no g2o/MIT.g2o in the destination" [ ! -e "$dest2/g2o/MIT.g2o" ]
check "mismatch: no temporary file left" no_stray "$dest2"

# A missing source file: exit 1, one line naming its path.
missing=$work/missing
cp -R "$fake" "$missing"
chmod -R u+w "$missing"
rm "$missing/g2o/sphere2500.g2o"
run --from "$missing" --dest "$work/dest3" "${only[@]}"
check "missing source exits 1 (got $status)" [ "$status" -eq 1 ]
check "missing source: one line on stderr" one_line "$err"
check "missing source: the line names the path" grep -qF "$missing/g2o/sphere2500.g2o" <<< "$err"
check "missing source: no temporary file left" no_stray "$work/dest3"

# 5. Bad usage exits 2 with the usage on stderr.
run --bogus
check "unknown option exits 2 (got $status)" [ "$status" -eq 2 ]
check "unknown option: usage on stderr" grep -q "^Usage: " <<< "$err"
check "unknown option: nothing on stdout" [ -z "$out" ]
run --only everything --from "$fake" --dest "$work/dest4"
check "unknown --only set exits 2 (got $status)" [ "$status" -eq 2 ]
run --from
check "--from without a folder exits 2 (got $status)" [ "$status" -eq 2 ]
run --help
check "--help exits 0 with the usage" [ "$status" -eq 0 ]
check "--help prints the usage" grep -q "^Usage: " <<< "$out"

# --only picks one set.
run --from "$fake" --dest "$work/dest5" --only g2o
check "--only g2o exits 0" [ "$status" -eq 0 ]
check "--only g2o: no starry_night folder" [ ! -e "$work/dest5/starry_night" ]
check "--only g2o: the g2o files" [ -f "$work/dest5/g2o/manhattan.g2o" ]

# The download path, with curl and file:// URLs (no network).
if command -v curl > /dev/null; then
  dest6=$work/dest6
  status=0
  GET_DATASETS_G2O_BASE_URL="file://$fake/g2o" \
    GET_DATASETS_STARRY_NIGHT_URLS="file://$work/nowhere/dataset3.mat file://$fake/starry_night/dataset3.mat" \
    bash "$script" --dest "$dest6" "${only[@]}" > "$work/out" 2> "$work/err" || status=$?
  out=$(cat "$work/out")
  check "download exits 0 (got $status: $(cat "$work/err"))" [ "$status" -eq 0 ]
  check "download: 'ok NAME (downloaded)' for every file, second URL used" \
    each_line "$out" "ok %s (downloaded)"
  check "download: every file arrived, identical" all_match "$dest6"

  run --dest "$work/dest7" --only g2o
  check "failed download exits 1 (got $status)" [ "$status" -eq 1 ]
  check "failed download: one line on stderr" one_line "$err"
  check "failed download: the line tells about --from" grep -qF -- "pass --from DIR" <<< "$err"
  check "failed download: no file and no temporary left" \
    [ -z "$(find "$work/dest7" -type f)" ]

  status=0
  GET_DATASETS_G2O_BASE_URL="file://$bad/g2o" \
    bash "$script" --dest "$work/dest8" --only g2o > /dev/null 2> "$work/err" || status=$?
  err=$(cat "$work/err")
  check "downloaded mismatch exits 1 (got $status)" [ "$status" -eq 1 ]
  check "downloaded mismatch: the message" [ "$err" = \
    "get_datasets.sh: g2o/MIT.g2o: SHA-256 mismatch (expected $want, got $got)" ]
  check "downloaded mismatch: no file, no temporary" no_stray "$work/dest8"
  check "downloaded mismatch: no g2o/MIT.g2o" [ ! -e "$work/dest8/g2o/MIT.g2o" ]
fi

finish get_datasets_test
