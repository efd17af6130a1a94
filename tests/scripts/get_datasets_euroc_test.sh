#!/usr/bin/env bash
# Tests scripts/get_datasets.sh's euroc set without the network: --from a copy
# of $LIESLAM_DATA/euroc (the three sequences and their fixes/), its checksum
# and staging handling, its error messages and exit statuses; and, if curl and
# zip are installed, the download path against file:// zips laid out as the
# ETH Research Collection's (ENV/SEQ/SEQ.zip, with the macOS __MACOSX/ copies)
# and as a sequence's own ASL zip (mav0/ at the top).
#
#   LIESLAM_DATA=DATA_DIR bash tests/scripts/get_datasets_euroc_test.sh
set -uo pipefail

if [ -z "${LIESLAM_DATA:-}" ]; then
  echo "SKIP: LIESLAM_DATA is unset (it names the data folder holding euroc/)"
  exit 0
fi
seqs=(MH_04_difficult V1_02_medium V2_01_easy)
mav0=(mav0/imu0/data.csv mav0/imu0/sensor.yaml mav0/state_groundtruth_estimate0/data.csv)
for seq in "${seqs[@]}"; do
  for rel in "${mav0[@]}"; do
    if [ ! -f "$LIESLAM_DATA/euroc/$seq/$rel" ]; then
      echo "SKIP: no EuRoC data in LIESLAM_DATA ($LIESLAM_DATA/euroc/$seq/$rel is missing)"
      exit 0
    fi
  done
done
data=$(cd "$LIESLAM_DATA/euroc" && pwd)
script=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/scripts/get_datasets.sh

# Any download that a check does not ask for goes nowhere.
export GET_DATASETS_EUROC_URLS="MH_04_difficult=file:///nonexistent/a.zip V1_02_medium=file:///nonexistent/b.zip V2_01_easy=file:///nonexistent/c.zip"

# The reference files, relative to euroc/: the dataset's, then the fixes.
dataset_files=()
fixes_files=()
for seq in "${seqs[@]}"; do
  for rel in "${mav0[@]}"; do dataset_files+=("$seq/$rel"); done
  for f in "$data/$seq/fixes"/*.csv; do
    [ ! -f "$f" ] || fixes_files+=("$seq/fixes/${f##*/}")
  done
done
files=("${dataset_files[@]}" "${fixes_files[@]}")
# fixes_of SEQ / fixes_but SEQ: the fixes of SEQ, of all the other sequences.
fixes_of() { local f; for f in "${fixes_files[@]}"; do [[ $f != "$1/"* ]] || echo "$f"; done; }
fixes_but() { local f; for f in "${fixes_files[@]}"; do [[ $f == "$1/"* ]] || echo "$f"; done; }

source "$(dirname "${BASH_SOURCE[0]}")/script_checks.sh"
# only_these DIR NAME...: DIR/euroc holds exactly the files NAME... (no
# temporary file or folder left, nothing else).
only_these() {
  local dir=$1 f rel; shift
  while IFS= read -r f; do
    rel=${f#"$dir/euroc/"}
    case " $* " in *" $rel "*) ;; *) echo "stray: $f" >&2; return 1 ;; esac
  done < <(find "$dir" -mindepth 1 \( -type f -o -name '.*' \))
  for rel in "$@"; do [ -f "$dir/euroc/$rel" ] || { echo "missing: $dir/euroc/$rel" >&2; return 1; }; done
}
match() {  # match DIR NAME...: DIR/euroc/NAME identical to the reference for each NAME
  local dir=$1 name; shift
  for name in "$@"; do
    cmp -s "$data/$name" "$dir/euroc/$name" || { echo "different: $dir/euroc/$name" >&2; return 1; }
  done
}
each_seq() {  # each_seq TEXT FORMAT: a line FORMAT % sequence for every sequence
  local seq
  for seq in "${seqs[@]}"; do
    # shellcheck disable=SC2059  # the format is the caller's
    has_line "$1" "$(printf "$2" "$seq")" || { echo "no line for $seq" >&2; return 1; }
  done
}
sha() { sha256sum < "$1" | cut -d' ' -f1; }
copy_source() {  # copy_source DIR: DIR/euroc, a writable copy of the reference files
  local name
  for name in "${files[@]}"; do
    mkdir -p "$(dirname "$1/euroc/$name")"
    cp "$data/$name" "$1/euroc/$name"
  done
  chmod -R u+w "$1"
}

# 1. A fake data folder, src/euroc a copy of the reference files.
copy_source "$work/src"

# 2. --from a euroc folder itself copies the three sequences, fixes included.
run --from "$work/src/euroc" --dest "$work/d1"
check "--from euroc/ exits 0 (got $status: $err)" [ "$status" -eq 0 ]
check "--from euroc/: every file arrived, identical" match "$work/d1" "${files[@]}"
check "--from euroc/: nothing else, no temporary left" only_these "$work/d1" "${files[@]}"
check "--from euroc/: 'ok euroc/SEQ (copied)' for every sequence" each_seq "$out" "ok euroc/%s (copied)"
check "--from euroc/: nothing on stderr" [ -z "$err" ]
check "--from euroc/: the euroc set only" [ ! -e "$work/d1/g2o" ]

# ... and so does --from a data folder with --only euroc.
run --from "$work/src" --dest "$work/d1b" --only euroc
check "--from DIR --only euroc exits 0 (got $status: $err)" [ "$status" -eq 0 ]
check "--from DIR --only euroc: every file, identical" match "$work/d1b" "${files[@]}"
check "--from DIR --only euroc: nothing else" only_these "$work/d1b" "${files[@]}"

# 3. A second run leaves the sequences alone.
run --from "$work/src/euroc" --dest "$work/d1"
check "second run exits 0" [ "$status" -eq 0 ]
check "second run: 'ok euroc/SEQ (present)' for every sequence" each_seq "$out" "ok euroc/%s (present)"
check "second run: files unchanged" match "$work/d1" "${files[@]}"

# ... and replaces a present file with the wrong checksum, keeping the rest.
echo x >> "$work/d1/euroc/V2_01_easy/mav0/state_groundtruth_estimate0/data.csv"
run --from "$work/src/euroc" --dest "$work/d1"
check "bad present copy: exits 0" [ "$status" -eq 0 ]
check "bad present copy: fetched again" has_line "$out" "ok euroc/V2_01_easy (copied)"
check "bad present copy: the others present" has_line "$out" "ok euroc/MH_04_difficult (present)"
check "bad present copy: said so on stderr" [ "$err" = \
  "get_datasets.sh: euroc/V2_01_easy/mav0/state_groundtruth_estimate0/data.csv: present copy has the wrong SHA-256, fetching it again" ]
check "bad present copy: replaced" match "$work/d1" "${files[@]}"
check "bad present copy: nothing else" only_these "$work/d1" "${files[@]}"

# 4. A corrupted source file: exit 1, one line, no sequence and no temporary left.
copy_source "$work/bad"
bad_file=V1_02_medium/mav0/imu0/data.csv
printf 9 | dd of="$work/bad/euroc/$bad_file" bs=1 seek=5000 conv=notrunc status=none
want=$(sha "$data/$bad_file")
got=$(sha "$work/bad/euroc/$bad_file")
check "the corruption changed the file" [ "$want" != "$got" ]
run --from "$work/bad/euroc" --dest "$work/d2"
check "mismatch exits 1 (got $status)" [ "$status" -eq 1 ]
check "mismatch: one line on stderr" one_line "$err"
check "mismatch: the message" [ "$err" = \
  "get_datasets.sh: euroc/$bad_file: SHA-256 mismatch (expected $want, got $got)" ]
check "mismatch: no V1_02_medium in the destination" [ ! -e "$work/d2/euroc/V1_02_medium" ]
mapfile -t expected < <(printf '%s\n' "${dataset_files[@]:0:3}"; fixes_of MH_04_difficult)
check "mismatch: the sequence before it complete, nothing else" only_these "$work/d2" "${expected[@]}"

# ... a corrupted fixes file too.
cp "$data/$bad_file" "$work/bad/euroc/$bad_file"
fix=${fixes_files[0]}
echo "1,2,3,4,5" >> "$work/bad/euroc/$fix"
run --from "$work/bad/euroc" --dest "$work/d3"
check "fixes mismatch exits 1 (got $status)" [ "$status" -eq 1 ]
check "fixes mismatch: the message" [ "$err" = \
  "get_datasets.sh: euroc/$fix: SHA-256 mismatch (expected $(sha "$data/$fix"), got $(sha "$work/bad/euroc/$fix"))" ]
check "fixes mismatch: no sequence, no temporary" [ -z "$(find "$work/d3" -mindepth 2)" ]

# 5. A missing source file: exit 1, one line naming its path.
copy_source "$work/missing"
rm "$work/missing/euroc/MH_04_difficult/mav0/imu0/sensor.yaml"
run --from "$work/missing/euroc" --dest "$work/d4"
check "missing source exits 1 (got $status)" [ "$status" -eq 1 ]
check "missing source: one line on stderr" one_line "$err"
check "missing source: the message" [ "$err" = \
  "get_datasets.sh: $work/missing/euroc/MH_04_difficult/mav0/imu0/sensor.yaml: no such file" ]
check "missing source: nothing left" [ -z "$(find "$work/d4" -mindepth 2)" ]

# 6. Fixes are copied where the source has them; unknown ones are not.
copy_source "$work/nofixes"
rm -r "$work/nofixes/euroc/V1_02_medium/fixes"
echo "t_ns,x,y,z,sigma" > "$work/nofixes/euroc/V2_01_easy/fixes/own.csv"
run --from "$work/nofixes/euroc" --dest "$work/d5"
check "no fixes: exits 0 (got $status: $err)" [ "$status" -eq 0 ]
mapfile -t expected < <(printf '%s\n' "${dataset_files[@]}"; fixes_but V1_02_medium)
check "no fixes: the others' fixes, no unknown one" only_these "$work/d5" "${expected[@]}"
check "unknown fixes: said so on stderr" [ "$err" = \
  "get_datasets.sh: euroc/V2_01_easy/fixes/own.csv: not copied, no SHA-256 on record for it" ]

# 7. Usage.
run --help
check "--help exits 0" [ "$status" -eq 0 ]
check "--help names the euroc set" grep -q "^  euroc " <<< "$out"
check "--help tells how the fixes are made" grep -qF -- \
  "lieslam fixes DEST/euroc/SEQ --kind=position --rate=10 --sigma=0.02 --seed=S" <<< "$out"
run --from "$work/src/euroc" --cache "$work/cache0" --dest "$work/d6"
check "--cache with --from exits 2 (got $status)" [ "$status" -eq 2 ]
check "--cache with --from: usage on stderr" grep -q "^Usage: " <<< "$err"
check "--cache with --from: nothing written" [ ! -e "$work/d6" ] && [ ! -e "$work/cache0" ]
run --from "$work/nowhere" --dest "$work/d6"
check "--from a missing folder exits 1 (got $status)" [ "$status" -eq 1 ]
check "--from a missing folder: the message" [ "$err" = "get_datasets.sh: $work/nowhere: no such folder" ]

# 8. The download path, with file:// zips (no network).
if command -v curl > /dev/null && command -v zip > /dev/null && command -v unzip > /dev/null; then
  z=$work/zips
  mkdir -p "$z"
  # seq_zip SEQ ZIP [SOURCE]: SEQ's ASL zip: mav0/ with a stand-in image and
  # the macOS __MACOSX/ copy of a file that must not be taken.
  seq_zip() {
    local s=$z/tree.$1 from=${3:-$data}
    rm -rf "$s"
    mkdir -p "$s/mav0/cam0/data" "$s/__MACOSX/mav0/imu0"
    for rel in "${mav0[@]}"; do
      mkdir -p "$(dirname "$s/$rel")"
      cp "$from/$1/$rel" "$s/$rel"
    done
    echo png > "$s/mav0/cam0/data/1403638127245096960.png"
    echo junk > "$s/__MACOSX/mav0/imu0/._data.csv"
    (cd "$s" && zip -qr "$2" mav0 __MACOSX)
  }
  # env_zip ENV SEQ ZIP: an environment's zip, ENV/SEQ/SEQ.zip and its bag,
  # stored, with another sequence and a __MACOSX/ copy beside them.
  env_zip() {
    local e=$z/env.$1
    rm -rf "$e"
    mkdir -p "$e/$1/$2" "$e/$1/OTHER_01_easy" "$e/__MACOSX/$1/$2"
    seq_zip "$2" "$e/$1/$2/$2.zip"
    echo bag > "$e/$1/$2/$2.bag"
    echo other > "$e/$1/OTHER_01_easy/OTHER_01_easy.zip"
    echo junk > "$e/__MACOSX/$1/$2/._$2.zip"
    (cd "$e" && zip -qr0 "$3" "$1" __MACOSX)
  }
  env_zip machine_hall MH_04_difficult "$z/machine_hall.zip"
  seq_zip V1_02_medium "$z/V1_02_medium.zip"
  env_zip vicon_room2 V2_01_easy "$z/vicon_room2.zip"
  urls="MH_04_difficult=file://$z/machine_hall.zip V1_02_medium=file://$z/V1_02_medium.zip V2_01_easy=file://$z/vicon_room2.zip"

  GET_DATASETS_EUROC_URLS=$urls run --only euroc --dest "$work/d7" --cache "$work/cache"
  check "download exits 0 (got $status: $err)" [ "$status" -eq 0 ]
  check "download: 'ok euroc/SEQ (downloaded)' for every sequence" each_seq "$out" "ok euroc/%s (downloaded)"
  check "download: the dataset's files, identical" match "$work/d7" "${dataset_files[@]}"
  check "download: nothing else (no fixes, images, zips or temporaries)" only_these "$work/d7" "${dataset_files[@]}"
  for seq in "${seqs[@]}"; do
    check "download: a note on how to make $seq's fixes" has_line "$out" \
      "note: euroc/$seq/fixes/ is not part of the public dataset; make it from the ground truth with lieslam fixes $work/d7/euroc/$seq --kind=position --rate=10 --sigma=0.02 --seed=S"
  done
  check "download: nothing on stderr" [ -z "$err" ]
  check "--cache: the three zips kept, whole" cmp -s "$z/machine_hall.zip" "$work/cache/machine_hall.zip"
  check "--cache: named after the URLs" [ "$(cd "$work/cache" && LC_ALL=C ls)" = \
    "$(printf '%s\n' V1_02_medium.zip machine_hall.zip vicon_room2.zip)" ]

  # A second run downloads nothing; a cached zip is reused, a partial one continued.
  GET_DATASETS_EUROC_URLS="" run --only euroc --dest "$work/d7"
  check "download, second run: present, no network needed" each_seq "$out" "ok euroc/%s (present)"
  rm -r "$work/d7/euroc/V1_02_medium" "$work/d7/euroc/MH_04_difficult"
  mv "$work/cache/machine_hall.zip" "$work/cache/machine_hall.zip.part"
  truncate -s 100000 "$work/cache/machine_hall.zip.part"
  GET_DATASETS_EUROC_URLS="$urls V1_02_medium=file:///nonexistent/V1_02_medium.zip" \
    run --only euroc --dest "$work/d7" --cache "$work/cache"
  check "resume: exits 0 (got $status: $err)" [ "$status" -eq 0 ]
  check "resume: the partial zip completed" cmp -s "$z/machine_hall.zip" "$work/cache/machine_hall.zip"
  check "resume: no .part left" [ ! -e "$work/cache/machine_hall.zip.part" ]
  check "cached zip reused (its URL goes nowhere)" has_line "$out" "ok euroc/V1_02_medium (downloaded)"
  check "resume and reuse: the files, identical" match "$work/d7" "${dataset_files[@]}"

  # Without --cache the zip goes when the sequence is in place.
  GET_DATASETS_EUROC_URLS=$urls run --only euroc --dest "$work/d8"
  check "no --cache: exits 0 (got $status: $err)" [ "$status" -eq 0 ]
  check "no --cache: no zip left, nothing else" only_these "$work/d8" "${dataset_files[@]}"

  # A zip with a wrong file: exit 1, one line, no sequence, no temporary.
  printf 9 | dd of="$work/bad/euroc/$bad_file" bs=1 seek=5000 conv=notrunc status=none
  seq_zip V1_02_medium "$z/V1_bad.zip" "$work/bad/euroc"
  GET_DATASETS_EUROC_URLS="$urls V1_02_medium=file://$z/V1_bad.zip" run --only euroc --dest "$work/d9"
  check "downloaded mismatch exits 1 (got $status)" [ "$status" -eq 1 ]
  check "downloaded mismatch: the message" [ "$err" = \
    "get_datasets.sh: euroc/$bad_file: SHA-256 mismatch (expected $want, got $got)" ]
  check "downloaded mismatch: no V1_02_medium, no temporary" only_these "$work/d9" "${dataset_files[@]:0:3}"

  # A zip of another sequence, a file that is no zip, a failed download.
  GET_DATASETS_EUROC_URLS="MH_04_difficult=file://$z/vicon_room2.zip" run --only euroc --dest "$work/d10"
  check "wrong zip exits 1 (got $status)" [ "$status" -eq 1 ]
  check "wrong zip: the message" [ "$err" = \
    "get_datasets.sh: euroc/MH_04_difficult: file://$z/vicon_room2.zip has neither mav0/ nor MH_04_difficult.zip (not a EuRoC zip of MH_04_difficult)" ]
  check "wrong zip: nothing left" [ -z "$(find "$work/d10" -mindepth 2)" ]
  echo "not a zip" > "$z/text.zip"
  GET_DATASETS_EUROC_URLS="MH_04_difficult=file://$z/text.zip" run --only euroc --dest "$work/d10"
  check "not a zip exits 1 (got $status)" [ "$status" -eq 1 ]
  check "not a zip: one line naming it" [ "$err" = \
    "get_datasets.sh: euroc/MH_04_difficult: file://$z/text.zip is not a zip file (or is cut short)" ]
  run --only euroc --dest "$work/d11"
  check "failed download exits 1 (got $status)" [ "$status" -eq 1 ]
  check "failed download: one line on stderr" one_line "$err"
  check "failed download: the line names the URL and tells about --from" \
    grep -qF -- "file:///nonexistent/a.zip; pass --from DIR" <<< "$err"
  check "failed download: nothing left" [ -z "$(find "$work/d11" -mindepth 2)" ]
fi

finish get_datasets_euroc_test
