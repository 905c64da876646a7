#!/usr/bin/env bash
# Renders one image-regression case and Z-tests it against its committed reference:
#   run_case.sh CASE [LPE-RENDER FLAGS...]   (the flags, such as --aov, go to both renders)
# The test render uses seed 0 and LPE_SPP samples; the reference seed 1, 4 x LPE_SPP samples and
# half floats, so it is independent of the test and small. LPE_UPDATE_REFS=1 re-renders the
# reference and the same-seed pixel hash into the source tree before comparing.
#
# Set by cmake/lpe_add_image_test.cmake: LPE_RENDER, LPE_COMPARE (the programs), LPE_SOURCE_DIR,
# LPE_WORK_DIR (the test render), LPE_FAILURE_DIR (a failure's images), LPE_RES, LPE_SPP and
# LPE_ALPHA. LPE_IMAGE_TEST_FLAGS adds lpe-render flags to the test render only, to check that a
# change (say --max-depth 1) makes the case fail.
set -euo pipefail
case_name=$1
shift
render_flags=("$@")

test_seed=0
ref_seed=1
ref_spp=$((4 * LPE_SPP))
max_ref_bytes=50000 # 50 KB
scene=examples/$case_name/$case_name.gltf
ref_dir=$LPE_SOURCE_DIR/tests/image/$case_name/ref
ref=$ref_dir/$case_name.exr
digest=$ref_dir/$case_name.same_seed.sha1
test_render=$LPE_WORK_DIR/$case_name.exr

# render SEED SPP OUTPUT [MORE FLAGS...]; from the project root, so that the header's lpe:scene
# is the same relative path on every machine.
render() {
    local seed=$1 spp=$2 output=$3
    shift 3
    (cd "$LPE_SOURCE_DIR" && "$LPE_RENDER" "$scene" -o "$output" --res "$LPE_RES" \
        --spp "$spp" --seed "$seed" --variance --threads 2 --quiet "${render_flags[@]}" "$@")
}

if [[ "${LPE_UPDATE_REFS:-}" == "1" && -n "${LPE_IMAGE_TEST_FLAGS:-}" ]]; then
    echo "error: LPE_IMAGE_TEST_FLAGS would change the same-seed pixel hash; unset it" >&2
    exit 2
fi
mkdir -p "$LPE_WORK_DIR"
rm -rf -- "${LPE_FAILURE_DIR:?}"
# shellcheck disable=SC2086 # LPE_IMAGE_TEST_FLAGS is a list of flags
render $test_seed "$LPE_SPP" "$test_render" ${LPE_IMAGE_TEST_FLAGS:-}

digest_flags=(--digest "$digest")
if [[ "${LPE_UPDATE_REFS:-}" == "1" ]]; then
    mkdir -p "$ref_dir"
    new_ref=$LPE_WORK_DIR/$case_name.ref.exr
    render $ref_seed $ref_spp "$new_ref" --half
    bytes=$(stat -c %s "$new_ref")
    if ((bytes > max_ref_bytes)); then
        echo "error: the new reference is $bytes bytes, over the 50 KB limit:" \
            "lower the resolution or drop an AOV" >&2
        exit 1
    fi
    mv "$new_ref" "$ref"
    digest_flags=(--write-digest "$digest")
    echo "updated $ref ($bytes bytes); review it before committing"
elif [[ ! -f "$ref" ]]; then
    echo "error: no reference $ref: create it with LPE_UPDATE_REFS=1 ctest -R image.$case_name" >&2
    exit 1
fi

exec "$LPE_COMPARE" --test "$test_render" --ref "$ref" --alpha "$LPE_ALPHA" \
    --out-dir "$LPE_FAILURE_DIR" "${digest_flags[@]}"
