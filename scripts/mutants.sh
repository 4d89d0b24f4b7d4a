#!/usr/bin/env bash
# Mutation testing of the Rust cores with cargo-mutants (cargo install cargo-mutants
# --locked): each mutant is built and must be caught by `cargo test` of its crate
# alone, without Python. Not part of CI: the three crates take about 35 minutes on
# 2 cores.
#
#   scripts/mutants.sh                   every mutant of bioavoid-lgmd, -cpg and -lstm
#   scripts/mutants.sh cpg lstm          the named crates (lgmd, cpg, lstm)
#   scripts/mutants.sh --changed [BASE]  only the core source files changed since BASE
#                                        (default main), committed or not
#   scripts/mutants.sh ... -- ARGS       ARGS go to cargo-mutants (e.g. -- --jobs 2)
#
# One cargo-mutants job by default (MUTANTS_JOBS to change it). One job builds in
# target/mutants-build, kept between runs so that the dependencies build once;
# several jobs build each in its own copy's target: a target directory shared by
# parallel builds of different mutants mixes their artifacts, so that a test run
# may test another mutant's build (or the unmutated one) and report a miss.
# Results go to mutants.out/<crate>/mutants.out/: missed.txt lists the mutants no
# test caught; each must be caught by a new test or be shown equivalent (no
# observable behaviour changes). `-- --shard K/N --sharding round-robin`
# runs every Nth mutant, a sample spread over all files.
set -euo pipefail
cd "$(dirname "$0")/.."

crates=()
changed=""
base=main
extra=()
while (($#)); do
    case "$1" in
        --changed)
            changed=1
            if (($# > 1)) && [[ "$2" != -* ]]; then
                base=$2
                shift
            fi
            ;;
        --)
            shift
            extra=("$@")
            break
            ;;
        lgmd | cpg | lstm) crates+=("$1") ;;
        bioavoid-lgmd | bioavoid-cpg | bioavoid-lstm) crates+=("${1#bioavoid-}") ;;
        -h | --help)
            sed -n '2,18p' "$0"
            exit 0
            ;;
        *)
            echo "mutants.sh: unknown argument '$1' (crates: lgmd cpg lstm; --changed [BASE])" >&2
            exit 2
            ;;
    esac
    shift
done
((${#crates[@]})) || crates=(lgmd cpg lstm)

status=0
for crate in "${crates[@]}"; do
    files=()
    if [[ -n "$changed" ]]; then
        # Source files of this crate changed since BASE (committed, staged or not),
        # test modules excluded: they hold no mutants.
        mapfile -t files < <(
            { git diff --name-only "$base" -- "crates/$crate/src"; git ls-files --others --exclude-standard "crates/$crate/src"; } |
                grep -E '\.rs$' | grep -Ev '(^|/)([a-z_]*_)?tests\.rs$' | sort -u |
                while read -r f; do [[ -f "$f" ]] && echo "$f"; done
        )
        if ((${#files[@]} == 0)); then
            echo "bioavoid-$crate: no source file changed since $base"
            continue
        fi
    fi
    args=(--package "bioavoid-$crate" --jobs "${MUTANTS_JOBS:-1}" --output "mutants.out/$crate")
    for f in "${files[@]}"; do
        args+=(--file "$f")
    done
    mkdir -p "mutants.out/$crate"
    echo "== bioavoid-$crate: cargo mutants ${args[*]} ${extra[*]}"
    # cargo-mutants exits non-zero when a mutant is missed; carry on with the others.
    if [[ "${MUTANTS_JOBS:-1}" == 1 ]]; then
        CARGO_TARGET_DIR="$PWD/target/mutants-build" cargo mutants "${args[@]}" "${extra[@]}" || status=$?
    else
        env -u CARGO_TARGET_DIR cargo mutants "${args[@]}" "${extra[@]}" || status=$?
    fi
done
exit "$status"
