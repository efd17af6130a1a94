# Sourced by the peer drivers (run_*.sh): the project root, where the peers
# are built (outside the repository), and the check that a prerequisite
# exists.
#   LIESLAM_PEERS_DIR  where peers live (default /work/peers if that exists,
#                      else $HOME/peers)

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
if [[ -z "${LIESLAM_PEERS_DIR:-}" ]]; then
  if [[ -d /work/peers ]]; then LIESLAM_PEERS_DIR=/work/peers
  else LIESLAM_PEERS_DIR="$HOME/peers"; fi
fi
peers=$LIESLAM_PEERS_DIR

# require TEST PATH MESSAGE: exits 1 with MESSAGE unless `test TEST PATH`.
require() {
  if ! test "$1" "$2"; then
    echo "$3" >&2
    exit 1
  fi
}
