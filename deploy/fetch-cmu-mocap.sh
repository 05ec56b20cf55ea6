#!/usr/bin/env bash
# Downloads the CMU motion capture that motiongraph is developed against: all 58 trials of CMU
# subject 16 with 16.asf, three clips of subject 14 with 14.asf, and two BVH conversions of
# trial 16_15. The layout matches the development copy (shared/mocap):
#
#   TARGET/16/16.asf  TARGET/16/16_01.amc ... 16_58.amc
#   TARGET/14/14.asf  TARGET/14/14_21.amc 14_27.amc 14_31.amc
#   TARGET/bvh/16_15.bvh  TARGET/bvh/walk.bvh
#
# Usage: deploy/fetch-cmu-mocap.sh [--dry-run] [TARGET]      (TARGET defaults to ./mocap)
#   --dry-run   print what would be downloaded or skipped; change nothing
#
# Every file is checked against a SHA-256 embedded below (CMU serves plain http, so the
# checksums are what make the download trustworthy). CMU's own copies of some files use CRLF
# line ends while the reference copies use LF: a file that matches only after CRLF -> LF
# conversion is accepted, stored converted, and reported. Any other mismatch stops the script
# with a non-zero status naming the file. Files already present with the right checksum are
# skipped, so the script can be re-run after an interruption. Each file is written to a temporary
# file beside its destination and renamed into place, so no half-written file is ever left
# under its real name.
#
# Environment:
#   MOCAP_BASE_URL  where <subject>/<file> lives (default http://mocap.cs.cmu.edu/subjects)
#   BVH_BASE_URL    root of the martinling/imusim tree at the pinned commit (default:
#                   raw.githubusercontent.com/martinling/imusim/294e171ae5f2da7384ffc7d1b9af347cfcb30ce2)
#   FETCH_TOOL      curl or wget (default: curl if installed, else wget)
#   FETCH_RETRIES   attempts per file (default 3), FETCH_TIMEOUT seconds per attempt (default 120)
#
# Usage terms (CMU, mocap.cs.cmu.edu): "This data is free for use in research projects. You may
# include this data in commercially-sold products, but you may not resell this data directly,
# even in converted form." Acknowledge: "The data used in this project was obtained from
# mocap.cs.cmu.edu. The database was created with funding from NSF EIA-0196217."
set -euo pipefail

readonly DEFAULT_MOCAP_BASE_URL="http://mocap.cs.cmu.edu/subjects"
readonly IMUSIM_COMMIT="294e171ae5f2da7384ffc7d1b9af347cfcb30ce2"
readonly DEFAULT_BVH_BASE_URL="https://raw.githubusercontent.com/martinling/imusim/${IMUSIM_COMMIT}"

# One line per file: sha256 (LF line ends), path under TARGET, source (cmu|bvh), path at source.
manifest() {
  cat <<'MANIFEST'
755c245ec3359cec1df53eb5177cd18a7a2af4c2036234365919c4907f884e69 16/16.asf cmu 16/16.asf
f8ec3a4b9db1f19a9aacb10fac34d838bbaa1cf1a7bedd27f847684ad4e44fe5 16/16_01.amc cmu 16/16_01.amc
9ceb60a45be626b6e3493109694ca937c303ef67efde3ff00b696d25a2db7691 16/16_02.amc cmu 16/16_02.amc
95c5f9f0ee96f68b55a4562e0a63efbe8372bf4bc3b96677fe7f9adba2bd7714 16/16_03.amc cmu 16/16_03.amc
4831fd5b7718ec8cb62f08d73bd89a48ba478301ed403d93bfcbd3f52617a497 16/16_04.amc cmu 16/16_04.amc
6691ca6c513f7d135ad655c92feda5281c687dc63991cf513fa8df69a7f87b6b 16/16_05.amc cmu 16/16_05.amc
dbeaf326ad13f090b3f361c18246441aceff768a1e7a79a2d86ebf1ba2762783 16/16_06.amc cmu 16/16_06.amc
e925186d1071734dab1b3a23ab29cb639728aae2159de3c4ef6cbff14d16f704 16/16_07.amc cmu 16/16_07.amc
711166af54a1ca2d688953f2ee1ee9c00be644184aaa1609b11b4e03bf4e9557 16/16_08.amc cmu 16/16_08.amc
2e6e71f8980701d0a5bc93742d25ea911ff41ea7682e1b1ebafb72f0b2d256a8 16/16_09.amc cmu 16/16_09.amc
91be80b701a1438a0655c2c82c4abd411353f5ff4fb856b10464694ab97286f6 16/16_10.amc cmu 16/16_10.amc
9fc1ece1c3fb32b0e807db4d737bd80495b9cdff80efc9b74a918c00e1d23cc2 16/16_11.amc cmu 16/16_11.amc
702042f157553d097cd849aa67421743a891aad43b3b72d0a6b6ab186e5ecbaf 16/16_12.amc cmu 16/16_12.amc
d1bc0fcf894d3f78f2099905e8f030ef836660282bd8221de31a4d75d89356d3 16/16_13.amc cmu 16/16_13.amc
f288c9dd9e7f113b207d064d6827a96a43024189e42adceb37b3689b0256ba11 16/16_14.amc cmu 16/16_14.amc
43e426c301cbfaba4213d150c9c70cef4ab4691ded36158f1b52e69bb70f7aa7 16/16_15.amc cmu 16/16_15.amc
7e3ceca7744c4997c4f69a743cb40d759bf16f40c60249fe256db55c26e4570a 16/16_16.amc cmu 16/16_16.amc
d007717f465da58c8bf7ea05d86c2418c8ce60d2fdcbab7e34b28976ae54dac6 16/16_17.amc cmu 16/16_17.amc
66e5a59579a8320e036f240df7e9d565221084cf278b39c5282dbd020cc984be 16/16_18.amc cmu 16/16_18.amc
6d285e17814d05ab1b8994b3d8563f802caf8f8f264aeae19405cb2ab22b2cc9 16/16_19.amc cmu 16/16_19.amc
d7cf4a7769551abf173a5523808b5279f9d9c23da0d58b2f9e82eb6932e04af7 16/16_20.amc cmu 16/16_20.amc
5e98d96fb625cf848a44f0f309b0a607803568c22b0a465b08b7c6f5a07644e2 16/16_21.amc cmu 16/16_21.amc
4614137c4fc8731a8509115cca5d72b4f4089790099d5853f7cb846153fdf363 16/16_22.amc cmu 16/16_22.amc
feaa1a2f680253f77decceea83b2d9fc4d35ff5420578da7c16999db53ab2e8e 16/16_23.amc cmu 16/16_23.amc
c41f45eef67ba32208a1473fa5f30fbc311b7e208a1e379358e0a21dfdcd9616 16/16_24.amc cmu 16/16_24.amc
5916ebad8cf32d54e23d72586b0f00964f49fb4b8f88991739e173ba7b027d29 16/16_25.amc cmu 16/16_25.amc
80d83d2b4f22e028b65d3247836a2c06904ad93a1656d76a23791c61dddd2e0c 16/16_26.amc cmu 16/16_26.amc
b0ee6a3cf81c430c9aa2b83fb2bf5f6141a4ce8c741a2e54fa78ab23d5df67a4 16/16_27.amc cmu 16/16_27.amc
e5d1d150f09904057cb65cfc2eb7acf60fc23268d2943eee03831f78648ace24 16/16_28.amc cmu 16/16_28.amc
cba76222ffbed4f84ebf9ddf13c0b38212853f52caf8c32acad47e02d630c6b1 16/16_29.amc cmu 16/16_29.amc
af5825593048e6d4419f28783dd51e9b56eb3cab7b75d4d9a7cd7d2c638e658b 16/16_30.amc cmu 16/16_30.amc
9b56dfd108fa9e0ea41be9b5b607a5e72b78c2fcfc003e18251df507954af7ea 16/16_31.amc cmu 16/16_31.amc
5afed2c61a1333d492f05b48a2897ef583159bf1681279a4e5c10c1ccae1ae4b 16/16_32.amc cmu 16/16_32.amc
5ad58e22ff5dbc06c048f7ab66238aa4ce144bdc6a17819a5319df09db87aad0 16/16_33.amc cmu 16/16_33.amc
95a2b5e1ce96414d9e09a23d9e726c0898269c7133af3211ec301c62c581a59e 16/16_34.amc cmu 16/16_34.amc
396db76444652ab6ba0b21ad1204b5ead8a58c5dbd34115f391b8591403631c3 16/16_35.amc cmu 16/16_35.amc
c98600734186ecd9217323c2451ee24caee74236d3e83c1614dafe1642ffa5e3 16/16_36.amc cmu 16/16_36.amc
982ba87c63e7256641e6d5f32b64a1e548dc25a596e505317004e90fca4aa9bb 16/16_37.amc cmu 16/16_37.amc
5769ab0867b160255efe00034f0b2f9d780a3ae80b81a91e56d09196d39cea88 16/16_38.amc cmu 16/16_38.amc
d86cda68a31199888d18bb86eb36fbe8006593fd97ac684c598fa55504aa7611 16/16_39.amc cmu 16/16_39.amc
213305b8944936f19febdcf7d88a30b438159c2dc3587eeb21ad8aa10c368a38 16/16_40.amc cmu 16/16_40.amc
668c78d34846360afc7bbda547f0016d5ec66ac5101072a857d3b24b51b9398b 16/16_41.amc cmu 16/16_41.amc
33b4de529e72176765057c07d3b0135177dea56f98c2579a335258978b5f9435 16/16_42.amc cmu 16/16_42.amc
681b93b07f21f70b402249b7068bff5a7311aacd3805bedbb2aa19cd0ec549b6 16/16_43.amc cmu 16/16_43.amc
a89142bac136c2603cd0a58df820afba2fc5fe9cbcee7a93515d9bdb0cf16054 16/16_44.amc cmu 16/16_44.amc
1d2bcc055516e078a632604f72b1476df56156dbb65c6a3081a845960a1f6574 16/16_45.amc cmu 16/16_45.amc
c8a043dc802e91d78f6872e989983df9801c8bddaf97e2730ff21036e81651bc 16/16_46.amc cmu 16/16_46.amc
d97eb4c6a05f3c40cb44ddc46252bb6466d071935eaecc482906c58499b0feb4 16/16_47.amc cmu 16/16_47.amc
cd66b8ab383360a27840c27d9b639f1c65cfcad057482710e21de1397e9c2ea2 16/16_48.amc cmu 16/16_48.amc
7679d4a2ac712d1715669bb9f2dfe71213bc4629d8f59df4ed64c452cfffde2c 16/16_49.amc cmu 16/16_49.amc
c6384a852f8fae4607d952ea785537ecc60f9285a82fc27c9c3393d877c5d295 16/16_50.amc cmu 16/16_50.amc
138188dcce5b2537800714eb5906b8aabe3689ff8af2937b28da7c0fe68c3d6d 16/16_51.amc cmu 16/16_51.amc
41e01817e11a0bbc81d9fe5d8cbedefeb91945baceb7e9d1bca16bd0214adda8 16/16_52.amc cmu 16/16_52.amc
dd99ad9ff53c32031bcc9e8ab0b28bb75c391b048ebf574496d7a895efc49093 16/16_53.amc cmu 16/16_53.amc
2cd7d6ae837033649e6901ea964e1786dd8bf16f262f0c022463ee6f7be6ab29 16/16_54.amc cmu 16/16_54.amc
cc1cb45894189ea0d1f2fa07749baaf793028928b05b7fba25764b5314831c4e 16/16_55.amc cmu 16/16_55.amc
23d8eaf84aca0337a134001d22d0e373b866d6b38dc5d6adb94651435ebad649 16/16_56.amc cmu 16/16_56.amc
7e72c5454023653befe6344d3cc519947a25ee1abcd20850caea878046fa94ac 16/16_57.amc cmu 16/16_57.amc
2f866bc28a13181d39be1886b7d114b365aa8475a683f999b7611fc7ee7e5470 16/16_58.amc cmu 16/16_58.amc
60bd9d6e3138c84581da40ad824304cb1d4825e760c7457fa352d256a9fe4c8b 14/14.asf cmu 14/14.asf
1c27361691b1883ce56fcd935216bb71f3a6f835d91ca15787aee83ebd10a43b 14/14_21.amc cmu 14/14_21.amc
2abd0e9c09a5b2ebe5a90b5a3f6db42471c5f1ef347f70df6ced56ad037d9ac0 14/14_27.amc cmu 14/14_27.amc
8d24fbdb0e0072b96b8676ec7c2aff1348dafd8236d4fbb8e082b04c3304d15e 14/14_31.amc cmu 14/14_31.amc
7b2984694e454c13e6d7573fd15c97bf3f0d9a557f6f76e65e8d9db80f8a5135 bvh/16_15.bvh bvh imusim/tests/io/16_15.bvh
cc78cf47c435e61bff3999a24bfec738bbc1e950d91dae18a0ca3d1d3839d48b bvh/walk.bvh bvh imusim/tests/system/walk.bvh
MANIFEST
}

usage() {
  sed -n '2,/^set -euo pipefail$/p' "$0" | sed -e '$d' -e 's/^# \{0,1\}//'
}

die() {
  echo "fetch-cmu-mocap: error: $*" >&2
  exit 1
}

log() {
  echo "fetch-cmu-mocap: $*"
}

dry_run=0
target=""
while (($# > 0)); do
  case "$1" in
    --dry-run | -n) dry_run=1 ;;
    -h | --help)
      usage
      exit 0
      ;;
    --)
      shift
      (($# <= 1)) || die "expected at most one TARGET directory (try --help)"
      target="${1:-}"
      break
      ;;
    -*) die "unknown option '$1' (try --help)" ;;
    *)
      [[ -z "$target" ]] || die "expected at most one TARGET directory, got '$target' and '$1'"
      target="$1"
      ;;
  esac
  shift
done
target="${target:-./mocap}"

mocap_base_url="${MOCAP_BASE_URL:-$DEFAULT_MOCAP_BASE_URL}"
bvh_base_url="${BVH_BASE_URL:-$DEFAULT_BVH_BASE_URL}"
mocap_base_url="${mocap_base_url%/}"
bvh_base_url="${bvh_base_url%/}"
retries="${FETCH_RETRIES:-3}"
timeout="${FETCH_TIMEOUT:-120}"
[[ "$retries" =~ ^[1-9][0-9]*$ ]] || die "FETCH_RETRIES must be a positive integer, got '$retries'"
[[ "$timeout" =~ ^[1-9][0-9]*$ ]] || die "FETCH_TIMEOUT must be a positive integer, got '$timeout'"

# SHA-256 of a file (sha256sum on Linux, shasum on macOS).
if command -v sha256sum >/dev/null 2>&1; then
  sha256_of() { sha256sum -- "$1" | cut -d' ' -f1; }
elif command -v shasum >/dev/null 2>&1; then
  sha256_of() { shasum -a 256 -- "$1" | cut -d' ' -f1; }
else
  die "need sha256sum or shasum to verify downloads"
fi

fetch_tool="${FETCH_TOOL:-}"
if [[ -z "$fetch_tool" ]]; then
  if command -v curl >/dev/null 2>&1; then
    fetch_tool=curl
  elif command -v wget >/dev/null 2>&1; then
    fetch_tool=wget
  elif ((dry_run == 0)); then
    die "need curl or wget to download"
  else
    fetch_tool="(none: install curl or wget)"
  fi
elif [[ "$fetch_tool" != curl && "$fetch_tool" != wget ]]; then
  die "FETCH_TOOL must be curl or wget, got '$fetch_tool'"
elif ! command -v "$fetch_tool" >/dev/null 2>&1 && ((dry_run == 0)); then
  die "FETCH_TOOL=$fetch_tool is not installed"
fi

# The temporary file being written, removed if the script stops early.
tmp=""
tmp_lf=""
cleanup() {
  [[ -z "$tmp" ]] || rm -f -- "$tmp"
  [[ -z "$tmp_lf" ]] || rm -f -- "$tmp_lf"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# download URL FILE: one attempt; non-zero on any HTTP or transfer error.
download() {
  case "$fetch_tool" in
    curl) curl --fail --silent --show-error --location --max-time "$timeout" \
      --connect-timeout 30 --output "$2" -- "$1" ;;
    wget) wget --quiet --timeout=30 --read-timeout="$timeout" --tries=1 --output-document="$2" \
      -- "$1" ;;
  esac
}

# download_with_retries URL FILE: up to $retries attempts with a growing pause between them.
download_with_retries() {
  local attempt
  for ((attempt = 1; attempt <= retries; attempt++)); do
    if download "$1" "$2"; then
      return 0
    fi
    if ((attempt < retries)); then
      log "attempt $attempt of $retries failed for $1; retrying in $((attempt * 5)) s" >&2
      sleep $((attempt * 5))
    fi
  done
  return 1
}

# fetch_one SHA256 DEST URL: makes TARGET/DEST a verified copy of URL.
fetch_one() {
  local want="$1" dest="$target/$2" url="$3" got got_lf
  if [[ -f "$dest" ]] && [[ "$(sha256_of "$dest")" == "$want" ]]; then
    log "ok       $2 (already present, checksum matches)"
    skipped=$((skipped + 1))
    return 0
  fi
  if ((dry_run)); then
    if [[ -e "$dest" ]]; then
      log "would replace $2 (present, checksum differs) from $url"
    else
      log "would fetch   $2 from $url"
    fi
    log "              expecting sha256 $want (or the same after CRLF -> LF)"
    fetched=$((fetched + 1))
    return 0
  fi

  mkdir -p -- "$(dirname -- "$dest")"
  tmp="$(mktemp "$(dirname -- "$dest")/.$(basename -- "$dest").XXXXXX")"
  log "fetch    $2 from $url"
  download_with_retries "$url" "$tmp" ||
    die "$2: download from $url failed after $retries attempts"

  got="$(sha256_of "$tmp")"
  if [[ "$got" != "$want" ]]; then
    # CMU's copies may use CRLF; the reference checksum is of the LF form.
    tmp_lf="$tmp.lf"
    LC_ALL=C sed $'s/\r$//' "$tmp" >"$tmp_lf"
    got_lf="$(sha256_of "$tmp_lf")"
    if [[ "$got_lf" != "$want" ]]; then
      die "$2: checksum mismatch for $url
  expected sha256 $want
  got      sha256 $got (and $got_lf after CRLF -> LF)
  the file was not saved; the server's copy differs from the reference data"
    fi
    log "note     $2: server copy has CRLF line ends; matches after CRLF -> LF, saved as LF"
    mv -f -- "$tmp_lf" "$tmp"
    tmp_lf=""
    converted=$((converted + 1))
  fi
  chmod 0644 -- "$tmp"
  mv -f -- "$tmp" "$dest"
  tmp=""
  fetched=$((fetched + 1))
}

if ((dry_run)); then
  log "target directory: $target (dry run: nothing will be changed)"
else
  log "target directory: $target"
fi
log "CMU base: $mocap_base_url; BVH base: $bvh_base_url; tool: $fetch_tool"
fetched=0
skipped=0
converted=0
total=0
while read -r sha dest source remote; do
  [[ -n "$sha" ]] || continue
  case "$source" in
    cmu) url="$mocap_base_url/$remote" ;;
    bvh) url="$bvh_base_url/$remote" ;;
    *) die "internal error: unknown source '$source' for $dest" ;;
  esac
  fetch_one "$sha" "$dest" "$url"
  total=$((total + 1))
done < <(manifest)

if ((dry_run)); then
  log "dry run: $fetched of $total files would be fetched, $skipped already present"
else
  log "done: $total files verified in $target ($fetched fetched, $converted converted from CRLF," \
    "$skipped already present)"
fi
