#!/usr/bin/env bash
# Fetches the public benchmark data that lieslam's docs and tests use into a
# data folder (default data/external under the project root, which git
# ignores; the tests read the folder in $LIESLAM_DATA, else data/external),
# and checks each file's SHA-256. Three sets:
#
#   g2o/{tinyGrid3D,smallGrid3D,sphere2500,parking-garage,intel,MIT,manhattan}.g2o
#     the standard pose-graph benchmarks, from the data/ folder of the SE-Sync
#     repository (D. M. Rosen et al.), https://github.com/david-m-rosen/SE-Sync
#   starry_night/dataset3.mat
#     the UTIAS "Starry Night" dataset of T. D. Barfoot's state-estimation
#     course (AER1513, University of Toronto Institute for Aerospace Studies),
#     from GitHub repositories that host a copy (STARRY_NIGHT_URLS below).
#   euroc/{MH_04_difficult,V1_02_medium,V2_01_easy}/
#     three sequences of the EuRoC MAV dataset (Burri et al., IJRR 2016; ETH
#     Zurich ASL, non-commercial research use, cite the paper) in the
#     dataset's own ASL layout, IMU and ground truth only:
#     mav0/imu0/{data.csv,sensor.yaml}, mav0/state_groundtruth_estimate0/data.csv,
#     and, copied with --from where the source has them, fixes/*.csv (position
#     fixes drawn from the ground truth; not part of the public dataset, made
#     with `lieslam fixes`). Downloading needs unzip and fetches each
#     sequence's environment zip, 6 to 12.7 GB (EUROC_URLS below), so this set
#     is only fetched when asked for with --only euroc.
#
#   scripts/get_datasets.sh [--from DIR] [--dest DIR] [--only SET]... [--cache DIR]
#
# Without --only: g2o and starry_night. --from DIR copies from a local folder
# laid out like the destination (DIR/g2o/*.g2o, DIR/starry_night/dataset3.mat,
# DIR/euroc/SEQ/...) instead of downloading; DIR may also be a euroc folder
# itself (DIR/MH_04_difficult/...), which then selects the euroc set.
# --cache DIR keeps the downloaded EuRoC zips in DIR (and resumes an
# interrupted download there on the next run); without it they are deleted.
# Every file is first written to a temporary file or folder next to its final
# place, checked, then renamed into place, so that a failed download or a
# checksum mismatch leaves no partial or bad file behind. A file (for euroc, a
# sequence) already present with the right checksums is left alone. Needs
# bash, coreutils and curl (or wget), and unzip for the EuRoC download.
# Exit status: 0 done, 1 a file could not be fetched or had the wrong
# checksum, 2 bad usage.
#
# The environment variables GET_DATASETS_G2O_BASE_URL,
# GET_DATASETS_STARRY_NIGHT_URLS and GET_DATASETS_EUROC_URLS override the
# download locations (for a mirror, or file:// URLs in tests).
set -euo pipefail

prog=get_datasets.sh
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

G2O_BASE_URL=${GET_DATASETS_G2O_BASE_URL:-https://raw.githubusercontent.com/david-m-rosen/SE-Sync/master/data}

# Copies of dataset3.mat, tried in order until one has the right SHA-256 (a
# copy with other contents is refused, so a wrong mirror cannot slip in). Not
# downloaded from the machine that wrote this, which has no network: the first
# is the UTIAS STARS lab's MSCKF/SWF comparison repository, whose code loads
# datasets/dataset3.mat; the other two are public repositories that hold a
# dataset3.mat at the pinned commits. Without a working mirror, --from DIR
# copies the file from a local folder.
STARRY_NIGHT_URLS=${GET_DATASETS_STARRY_NIGHT_URLS:-\
https://raw.githubusercontent.com/utiasSTARS/msckf-swf-comparison/master/datasets/dataset3.mat \
https://raw.githubusercontent.com/yuzhou42/MSCKF/727c169c0999841563ba932e39a80eb6eb656c9c/datasets/dataset3.mat \
https://raw.githubusercontent.com/shatil-rahman/WOLATE-SLAM/84132d06b1b5be9864f98f4660b61ab72b42d4cd/dataset3.mat}


# The EuRoC sequences' zips on the ETH Research Collection, where ETH Zurich
# now publishes the dataset (record
# https://www.research-collection.ethz.ch/entities/researchdata/bcaf173e-5dac-484b-bc37-faf97a594f1f,
# DOI 10.3929/ethz-b-000690084). The original
# host, robotics.ethz.ch/~asl-datasets/ijrr_euroc_mav_dataset/, served one ASL
# zip per sequence (1-2.5 GB) but has been reported unreachable since the
# move, so it is not the default. The Research Collection serves one zip per
# environment, ENV.zip holding ENV/SEQ/SEQ.zip (that sequence's ASL zip) and
# the ROS bags: machine_hall.zip about 12.7 GB, vicon_room1.zip and
# vicon_room2.zip about 6.0 GB each. The script takes the sequence's ASL zip
# out of it, then the files out of that; it takes a sequence's own ASL zip as
# well, so GET_DATASETS_EUROC_URLS (space-separated SEQ=URL pairs) may point a
# sequence at a copy of the old host's zip, e.g.
# MH_04_difficult=http://robotics.ethz.ch/~asl-datasets/ijrr_euroc_mav_dataset/machine_hall/MH_04_difficult/MH_04_difficult.zip
# The addresses below are the files' bitstreams on the repository's REST
# interface (what the record's .../bitstreams/ID/download links lead to),
# the ones public download scripts use for these three zips; not tried from
# the machine that wrote this, which has no network.
# sequence, environment, URL
EUROC_URLS=(
  MH_04_difficult machine_hall https://www.research-collection.ethz.ch/server/api/core/bitstreams/7b2419c1-62b5-4714-b7f8-485e5fe3e5fe/content
  V1_02_medium    vicon_room1  https://www.research-collection.ethz.ch/server/api/core/bitstreams/02ecda9a-298f-498b-970c-b7c44334d880/content
  V2_01_easy      vicon_room2  https://www.research-collection.ethz.ch/server/api/core/bitstreams/ea12bc01-3677-4b4c-853d-87c7870b8c44/content
)
EUROC_SEQUENCES=(MH_04_difficult V1_02_medium V2_01_easy)

# relative path, SHA-256
G2O_FILES=(
  g2o/tinyGrid3D.g2o      c341eb0d09f7556b337be5a62b9354384885333a25fa718fd699fafb19620493
  g2o/smallGrid3D.g2o     9ea56c2ad1ebcc322560eb2f8d83cb3a60f99e2e2acc35e097b1162cdbafd649
  g2o/sphere2500.g2o      104ab57593394f24351d9f692f3b923f8b98fff1eb638c64356cf5049e06cf3c
  g2o/parking-garage.g2o  3ac0a31bfb601d7455d451e2546655cb5dececf51a7823f57c8a7e0fe1ca6527
  g2o/intel.g2o           3e0724c048e0ba524be9dd268a8b78e19a2497043143584cbb61310638b15c4b
  g2o/MIT.g2o             e5922be0d0689c7a5bc04c58adf3a8e697e240bdd7691cc4218470eaf92956eb
  g2o/manhattan.g2o       6ae8d30971720c1af24a00c4b2dd5c5ddafbbbe488bfc771145c47decbffb248
)
STARRY_NIGHT_FILES=(
  starry_night/dataset3.mat 029a6a8f9b89029901bc5a30b8e9c50dc81d69181baf81e8e3d87ca9a421b288
)
# The dataset's files (the three sensor.yaml are one file), from the copies
# the project's CI data folder holds.
EUROC_FILES=(
  euroc/MH_04_difficult/mav0/imu0/data.csv                         20d0a71b2cf9dee22664e70b7b1964f6d99a32bc4fa55d329ff5c64f633a63d0
  euroc/MH_04_difficult/mav0/imu0/sensor.yaml                      8785de7a682327adddbe1a050dd4fad350902db3a01a34719608dc8d02fff2c0
  euroc/MH_04_difficult/mav0/state_groundtruth_estimate0/data.csv  c13de3d5ba9ead60688505d4773286c290fa642264943c88aa182d0eac9f4960
  euroc/V1_02_medium/mav0/imu0/data.csv                            0f47538879bd25ea8e794be2a1b606447a1da14ad74457e8af870a784eda1201
  euroc/V1_02_medium/mav0/imu0/sensor.yaml                         8785de7a682327adddbe1a050dd4fad350902db3a01a34719608dc8d02fff2c0
  euroc/V1_02_medium/mav0/state_groundtruth_estimate0/data.csv     fed415eee44313584b9c4f61010dac146d5e4a4a35301db25b1ecd7d4d91b5f0
  euroc/V2_01_easy/mav0/imu0/data.csv                              f5a028f563f05db204215d4d6d1e4ad57d53f9a4bfed69fa3997b55b21a0e998
  euroc/V2_01_easy/mav0/imu0/sensor.yaml                           8785de7a682327adddbe1a050dd4fad350902db3a01a34719608dc8d02fff2c0
  euroc/V2_01_easy/mav0/state_groundtruth_estimate0/data.csv       315807fd7d91868ed6085a3d8fde40315842135f13199ed83e2e6270eb5b5126
)
# The position fixes drawn from the ground truth (docs/ARCHITECTURE.md,
# "Data"): not in the public dataset, so copied with --from only.
EUROC_FIXES=(
  euroc/MH_04_difficult/fixes/position_10hz_sigma0.02.csv               963424e9ce72b7bf04703492b60a065405e570f5ede0e9163d2e9fff17d27975
  euroc/MH_04_difficult/fixes/position_10hz_sigma0.02_outage44-54s.csv  e9ab4c13566b02662f1bdb498c3e1cfda224163e1a31a7f6a4e90f9465fa7fed
  euroc/V1_02_medium/fixes/position_10hz_sigma0.02.csv                  89e0cf6331c8a5a2c85b3a933913eba95206b9fc226765fe3a80bf80a5c53aba
  euroc/V2_01_easy/fixes/position_10hz_sigma0.02.csv                    658d40f7d30c41cff086a701beee43bf568e1a8cd8df378f38898ccc7fb621c6
)
# The command that makes a sequence's fixes (DIR its folder).
FIXES_COMMAND="lieslam fixes DIR --kind=position --rate=10 --sigma=0.02 --seed=S"

usage() {
  echo "Usage: scripts/get_datasets.sh [--from DIR] [--dest DIR] [--only g2o|starry_night|euroc]... [--cache DIR]"
}
print_help() {
  usage
  cat << 'END'
Fetches public benchmark data into DEST (default data/external under the
project root; the tests read the folder in $LIESLAM_DATA) and checks the
SHA-256 of every file:
  g2o           g2o/*.g2o, the pose-graph benchmarks (SE-Sync's data/ folder)
  starry_night  starry_night/dataset3.mat, the UTIAS Starry Night dataset
  euroc         euroc/{MH_04_difficult,V1_02_medium,V2_01_easy}/, EuRoC MAV
                IMU and ground truth in the dataset's ASL layout
                (mav0/imu0/data.csv, mav0/imu0/sensor.yaml,
                mav0/state_groundtruth_estimate0/data.csv), out of the ETH
                Research Collection's zips of 6 to 12.7 GB each (needs unzip,
                and room in DEST, or in --cache, for one such zip and the
                sequence's own zip inside it, 1-2.5 GB)
Options:
  --only SET   fetch this set (may be repeated); default g2o and starry_night
  --from DIR   copy from a local folder laid out like DEST instead of
               downloading; DIR may also be a euroc folder itself, which
               selects euroc; for euroc also copies SEQ/fixes/*.csv where DIR
               has them
  --dest DIR   the data folder to fill
  --cache DIR  keep the downloaded EuRoC zips in DIR: a later run reuses them,
               or resumes an interrupted download; without it they are deleted
  -h, --help   this help
EuRoC's SEQ/fixes/ (position fixes drawn from the ground truth) are not part
of the public dataset; after a download make them with
  lieslam fixes DEST/euroc/SEQ --kind=position --rate=10 --sigma=0.02 --seed=S
Files (for euroc, sequences) already present with the right SHA-256 are left
alone, and nothing is put in place before it is checked. Exit status: 0 done,
1 a file could not be fetched or had the wrong checksum, 2 bad usage.
END
}
die() {  # die MESSAGE: one line on stderr, exit 1
  echo "$prog: $*" >&2
  exit 1
}
bad_usage() {
  [ $# -eq 0 ] || echo "$prog: $*" >&2
  usage >&2
  exit 2
}

from=""
dest="$root/data/external"
only=""
cache=""
while [ $# -gt 0 ]; do
  case $1 in
    --from) [ $# -ge 2 ] || bad_usage "--from needs a folder"; from=$2; shift 2 ;;
    --dest) [ $# -ge 2 ] || bad_usage "--dest needs a folder"; dest=$2; shift 2 ;;
    --cache) [ $# -ge 2 ] || bad_usage "--cache needs a folder"; cache=$2; shift 2 ;;
    --only)
      [ $# -ge 2 ] || bad_usage "--only needs g2o, starry_night or euroc"
      case $2 in g2o|starry_night|euroc) only="$only $2 " ;; *) bad_usage "--only: unknown set '$2'" ;; esac
      shift 2 ;;
    -h|--help) print_help; exit 0 ;;
    *) bad_usage "unknown option '$1'" ;;
  esac
done
[ -z "$from" ] || [ -z "$cache" ] || bad_usage "--cache is for downloads, not for --from"
[ -z "$from" ] || [ -d "$from" ] || die "$from: no such folder"

# Where --from finds the EuRoC sequences: DIR/euroc, else DIR itself.
euroc_from=""
if [ -n "$from" ]; then
  euroc_from=$from
  [ ! -d "$from/euroc" ] || euroc_from=$from/euroc
fi
if [ -z "$only" ]; then
  only=" g2o starry_night "
  # --from a euroc folder itself: the euroc set.
  if [ -n "$from" ] && [ "$euroc_from" = "$from" ] && [ ! -d "$from/g2o" ]; then
    for seq in "${EUROC_SEQUENCES[@]}"; do
      [ ! -d "$from/$seq/mav0" ] || only=" euroc "
    done
  fi
fi
wants() { case $only in *" $1 "*) return 0 ;; *) return 1 ;; esac; }

if [ -z "$from" ]; then
  if command -v curl > /dev/null; then
    fetch() { curl -fsL --retry 2 --connect-timeout 30 -o "$2" "$1"; }
  elif command -v wget > /dev/null; then
    fetch() { wget -q --tries=3 --timeout=30 -O "$2" "$1"; }
  else
    die "needs curl or wget to download; or pass --from DIR to copy from a local folder"
  fi
fi

# The temporary file and folder being written, removed on any exit.
tmp=""
tmpdir=""
cleanup() {
  [ -z "$tmp" ] || rm -f "$tmp"
  [ -z "$tmpdir" ] || rm -rf "$tmpdir"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

file_mode=$(printf '%o' $(( 0666 & ~0$(umask) )))
dir_mode=$(printf '%o' $(( 0777 & ~0$(umask) )))
sha256() { sha256sum < "$1" | cut -d' ' -f1; }

# get NAME SHA256 URL...: puts DEST/NAME in place from --from or the first URL
# that gives the right checksum.
get() {
  local name=$1 want=$2; shift 2
  local target="$dest/$name" got="" how
  if [ -f "$target" ]; then
    got=$(sha256 "$target")
    if [ "$got" = "$want" ]; then
      echo "ok $name (present)"
      return 0
    fi
    echo "$prog: $name: present copy has the wrong SHA-256, fetching it again" >&2
    rm -f "$target"
  fi
  mkdir -p "$(dirname "$target")"
  tmp=$(mktemp "$(dirname "$target")/.$(basename "$name").tmp.XXXXXX")
  if [ -n "$from" ]; then
    [ -f "$from/$name" ] || die "$from/$name: no such file"
    cp "$from/$name" "$tmp"
    got=$(sha256 "$tmp")
    [ "$got" = "$want" ] || die "$name: SHA-256 mismatch (expected $want, got $got)"
    how=copied
  else
    local url mismatch=""
    got=""
    for url in "$@"; do
      if fetch "$url" "$tmp"; then
        got=$(sha256 "$tmp")
        [ "$got" = "$want" ] && break
        mismatch=$got
      fi
      got=""
    done
    if [ -z "$got" ]; then
      [ -z "$mismatch" ] || die "$name: SHA-256 mismatch (expected $want, got $mismatch)"
      local tried=$1
      [ $# -eq 1 ] || tried="$1 and $(($# - 1)) more"
      die "$name: download failed ($tried); pass --from DIR to copy it from a local folder"
    fi
    how=downloaded
  fi
  chmod "$file_mode" "$tmp"
  mv -f "$tmp" "$target"
  tmp=""
  echo "ok $name ($how)"
}

# ---- EuRoC, a sequence at a time, staged in a folder next to its place.

# euroc_sha NAME: the recorded SHA-256 of NAME (euroc/SEQ/...), or nothing.
euroc_sha() {
  local i
  for ((i = 0; i < ${#EUROC_FILES[@]}; i += 2)); do
    [ "${EUROC_FILES[i]}" != "$1" ] || { echo "${EUROC_FILES[i + 1]}"; return 0; }
  done
  for ((i = 0; i < ${#EUROC_FIXES[@]}; i += 2)); do
    [ "${EUROC_FIXES[i]}" != "$1" ] || { echo "${EUROC_FIXES[i + 1]}"; return 0; }
  done
}

# euroc_url SEQ: SEQ's zip's URL, the last SEQ=URL of GET_DATASETS_EUROC_URLS
# if it has one.
euroc_url() {
  local pair pairs i url=""
  for ((i = 0; i < ${#EUROC_URLS[@]}; i += 3)); do
    [ "${EUROC_URLS[i]}" != "$1" ] || url=${EUROC_URLS[i + 2]}
  done
  read -ra pairs <<< "${GET_DATASETS_EUROC_URLS:-}"
  for pair in "${pairs[@]}"; do
    [ "${pair%%=*}" != "$1" ] || url=${pair#*=}
  done
  echo "$url"
}

# euroc_zip_name SEQ URL: the zip's file name in the cache, ENV.zip for the
# Research Collection's, else the URL's own name if it ends in .zip.
euroc_zip_name() {
  local i base=${2%%[?#]*}
  base=${base##*/}
  for ((i = 0; i < ${#EUROC_URLS[@]}; i += 3)); do
    [ "${EUROC_URLS[i + 2]}" != "$2" ] || { echo "${EUROC_URLS[i + 1]}.zip"; return 0; }
  done
  case $base in *.zip) echo "$base" ;; *) echo "$1.source.zip" ;; esac
}

# download_resumable URL FILE: downloads URL into FILE.part, continuing what
# is there, then renames it to FILE; returns the client's exit status.
download_resumable() {
  local url=$1 file=$2 status=0 attempt progress=(-s)
  if command -v curl > /dev/null; then
    [ ! -t 2 ] || progress=(--progress-bar)
    for attempt in 1 2 3; do
      status=0
      curl -fL -C - --connect-timeout 30 "${progress[@]}" -o "$file.part" "$url" || status=$?
      [ "$status" -ne 0 ] || break
      case $status in
        # HTTP error or no resuming: once, start over if there was a partial
        # file (a server refusing the range), else give up.
        22|33)
          if [ "$attempt" -ne 1 ] || [ ! -s "$file.part" ]; then break; fi
          rm -f "$file.part" ;;
        6) break ;;  # host not found
      esac
    done
  else
    [ ! -t 2 ] || progress=(--show-progress)
    wget -q "${progress[@]}" -c --tries=3 --timeout=30 -O "$file.part" "$url" || status=$?
  fi
  [ "$status" -eq 0 ] || return "$status"
  mv -f "$file.part" "$file"
}

# zip_entry ZIP SEQ PATH: the entry of ZIP that is SEQ's PATH (PATH itself, or
# PATH under a SEQ/ folder; never the macOS __MACOSX/ copies), or nothing;
# status 1 when there are several.
zip_entry() {
  local zip=$1 seq=$2 path=$3 entry found="" count=0
  while IFS= read -r entry; do
    case /$entry in */__MACOSX/*) continue ;; esac
    if [ "$entry" = "$path" ] || [[ /$entry == */"$seq/$path" ]]; then
      found=$entry
      count=$((count + 1))
    fi
  done < <(unzip -Z1 "$zip" 2> /dev/null)
  [ "$count" -le 1 ] || return 1
  echo "$found"
}

# unzip_entries ZIP FOLDER ENTRY...: extracts just these entries into FOLDER
# (unzip takes them as patterns, so their wildcard characters are escaped).
unzip_entries() {
  local zip=$1 folder=$2 entry status=0; shift 2
  local patterns=()
  for entry in "$@"; do patterns+=("$(printf '%s' "$entry" | sed 's/[][*?\\]/\\&/g')"); done
  unzip -qq -o "$zip" "${patterns[@]}" -d "$folder" > /dev/null 2>&1 || status=$?
  # 1: warnings only; the checksums decide.
  [ "$status" -le 1 ]
}

# euroc_extract SEQ ZIP SOURCE STAGE NESTED REL...: puts SEQ's files REL
# (relative to its folder) out of ZIP, SEQ's ASL zip or (NESTED=0) a zip
# holding SEQ.zip, into STAGE/REL; SOURCE names ZIP in messages.
euroc_extract() {
  local seq=$1 zip=$2 source=$3 stage=$4 nested=$5; shift 5
  local rel entry entries=() inner i
  unzip -Z1 "$zip" > /dev/null 2>&1 || die "euroc/$seq: $source is not a zip file (or is cut short)"
  for rel in "$@"; do
    entry=$(zip_entry "$zip" "$seq" "$rel") || die "euroc/$seq: $source holds $rel more than once"
    [ -n "$entry" ] || break
    entries+=("$entry")
  done
  if [ ${#entries[@]} -ne $# ]; then
    [ ${#entries[@]} -eq 0 ] || die "euroc/$seq: $source has ${entries[0]} but no $rel"
    [ "$nested" -eq 0 ] || die "euroc/$seq: $source has no mav0/ files (not a EuRoC ASL zip of $seq)"
    # An environment's zip: SEQ.zip out of it first.
    inner=$(zip_entry "$zip" "$seq" "$seq.zip") || die "euroc/$seq: $source holds $seq.zip more than once"
    [ -n "$inner" ] || die "euroc/$seq: $source has neither mav0/ nor $seq.zip (not a EuRoC zip of $seq)"
    if ! unzip_entries "$zip" "$stage/.unzip" "$inner" || [ ! -f "$stage/.unzip/$inner" ]; then
      die "euroc/$seq: could not extract $inner from $source"
    fi
    mv "$stage/.unzip/$inner" "$stage/.sequence.zip"
    rm -rf "$stage/.unzip"
    euroc_extract "$seq" "$stage/.sequence.zip" "$inner in $source" "$stage" 1 "$@"
    rm -f "$stage/.sequence.zip"
    return 0
  fi
  unzip_entries "$zip" "$stage/.unzip" "${entries[@]}" || die "euroc/$seq: could not extract its files from $source"
  i=0
  for rel in "$@"; do
    entry=${entries[i]}
    i=$((i + 1))
    [ -f "$stage/.unzip/$entry" ] || die "euroc/$seq: could not extract $entry from $source"
    mkdir -p "$stage/$(dirname "$rel")"
    mv "$stage/.unzip/$entry" "$stage/$rel"
  done
  rm -rf "$stage/.unzip"
}

# fixes_note SEQ: after a download, how to make the fixes DEST/euroc/SEQ lacks.
fixes_note() {
  [ -z "$from" ] || return 0
  local i
  for ((i = 0; i < ${#EUROC_FIXES[@]}; i += 2)); do
    if [[ ${EUROC_FIXES[i]} == "euroc/$1/"* ]] && [ ! -f "$dest/${EUROC_FIXES[i]}" ]; then
      echo "note: euroc/$1/fixes/ is not part of the public dataset; make it from the ground truth with" \
        "${FIXES_COMMAND/DIR/$dest/euroc/$1}"
      return 0
    fi
  done
}

# get_euroc SEQ: puts DEST/euroc/SEQ in place, every file checked, from
# --from or a download; leaves it alone when each file it would write is
# present with the right checksum.
get_euroc() {
  local seq=$1 target="$dest/euroc/$1" name rel want got how i
  # The files to write: the dataset's, and with --from the fixes DIR has.
  local names=()
  for ((i = 0; i < ${#EUROC_FILES[@]}; i += 2)); do
    [[ ${EUROC_FILES[i]} != "euroc/$seq/"* ]] || names+=("${EUROC_FILES[i]}")
  done
  if [ -n "$from" ]; then
    for ((i = 0; i < ${#EUROC_FIXES[@]}; i += 2)); do
      name=${EUROC_FIXES[i]}
      [[ $name != "euroc/$seq/"* ]] || [ ! -f "$euroc_from/${name#euroc/}" ] || names+=("$name")
    done
    for rel in "$euroc_from/$seq/fixes"/*.csv; do
      [ -f "$rel" ] || continue
      name=euroc/$seq/fixes/${rel##*/}
      [ -n "$(euroc_sha "$name")" ] || echo "$prog: $name: not copied, no SHA-256 on record for it" >&2
    done
  fi
  # Those missing or wrong.
  local needed=()
  for name in "${names[@]}"; do
    if [ ! -f "$dest/$name" ]; then
      needed+=("$name")
    elif [ "$(sha256 "$dest/$name")" != "$(euroc_sha "$name")" ]; then
      echo "$prog: $name: present copy has the wrong SHA-256, fetching it again" >&2
      needed+=("$name")
    fi
  done
  if [ ${#needed[@]} -eq 0 ]; then
    echo "ok euroc/$seq (present)"
    fixes_note "$seq"
    return 0
  fi

  mkdir -p "$dest/euroc"
  tmpdir=$(mktemp -d "$dest/euroc/.$seq.tmp.XXXXXX")
  local stage=$tmpdir/$seq rels=()
  mkdir "$stage"
  for name in "${needed[@]}"; do rels+=("${name#"euroc/$seq/"}"); done
  local zip=""
  if [ -n "$from" ]; then
    for rel in "${rels[@]}"; do
      [ -f "$euroc_from/$seq/$rel" ] || die "$euroc_from/$seq/$rel: no such file"
      mkdir -p "$stage/$(dirname "$rel")"
      cp "$euroc_from/$seq/$rel" "$stage/$rel"
    done
    how=copied
  else
    command -v unzip > /dev/null || die "euroc/$seq: needs unzip to extract the download (Debian package unzip)"
    local url source status=0
    url=$(euroc_url "$seq")
    if [ -n "$cache" ]; then
      mkdir -p "$cache"
      zip=$cache/$(euroc_zip_name "$seq" "$url")
      source="$zip (from $url)"
    else
      zip=$tmpdir/download.zip
      source=$url
    fi
    # A cached zip is reused (a partial one, FILE.part, continued).
    if [ -f "$zip" ]; then
      unzip -Z1 "$zip" > /dev/null 2>&1 ||
        die "euroc/$seq: $zip is not a zip file (or is cut short); delete it to download again"
    else
      echo "downloading euroc/$seq: $url"
      download_resumable "$url" "$zip" || status=$?
      [ "$status" -eq 0 ] ||
        die "euroc/$seq: download failed (client status $status) from $url; pass --from DIR to copy it from a local folder"
    fi
    euroc_extract "$seq" "$zip" "$source" "$stage" 0 "${rels[@]}"
    [ -n "$cache" ] || rm -f "$zip"
    how=downloaded
  fi
  for rel in "${rels[@]}"; do
    want=$(euroc_sha "euroc/$seq/$rel")
    got=$(sha256 "$stage/$rel")
    if [ "$got" != "$want" ]; then
      if [ -n "$cache" ]; then
        die "euroc/$seq/$rel: SHA-256 mismatch (expected $want, got $got) in $zip; delete it to download again"
      fi
      die "euroc/$seq/$rel: SHA-256 mismatch (expected $want, got $got)"
    fi
    chmod "$file_mode" "$stage/$rel"
  done
  # Into place: the whole folder at once, or file by file into a present one
  # (which keeps what else it holds, such as images or fixes of its own).
  find "$stage" -type d -exec chmod "$dir_mode" {} +
  if [ ! -e "$target" ]; then
    mv "$stage" "$target"
  else
    for rel in "${rels[@]}"; do
      mkdir -p "$target/$(dirname "$rel")"
      mv -f "$stage/$rel" "$target/$rel"
    done
  fi
  rm -rf "$tmpdir"
  tmpdir=""
  echo "ok euroc/$seq ($how)"
  fixes_note "$seq"
}

if wants g2o; then
  for ((i = 0; i < ${#G2O_FILES[@]}; i += 2)); do
    name=${G2O_FILES[i]}
    get "$name" "${G2O_FILES[i + 1]}" "$G2O_BASE_URL/${name#g2o/}"
  done
fi
if wants starry_night; then
  # shellcheck disable=SC2086  # a space-separated list of URLs
  get "${STARRY_NIGHT_FILES[0]}" "${STARRY_NIGHT_FILES[1]}" $STARRY_NIGHT_URLS
fi
if wants euroc; then
  for seq in "${EUROC_SEQUENCES[@]}"; do
    get_euroc "$seq"
  done
fi
