#!/usr/bin/env bash
# The generated Method A family of tests/method_a_family.hpp at a larger size than the claims
# test's 32 cases (same seed 2026, so its first 32 cases are those), each case at its contraction
# horizon, in flocksim mode plus any --set overrides; prints every case and the rate
# (docs/method-a.md §11). Usage: scripts/method_a_family.sh TEST_BINARY [CASES] [KEY=VALUE ...]
# TEST_BINARY is build/ci/tests/test_method_a_claims; CASES defaults to 96.
set -euo pipefail
bin=${1:?usage: method_a_family.sh TEST_BINARY [CASES] [KEY=VALUE ...]}
cases=${2:-96}
shift $(( $# >= 2 ? 2 : 1 ))
sets=$(IFS=';'; echo "$*")
FAMILY_CASES=$cases FAMILY_SETS=$sets "$bin" --gtest_filter='MethodAClaims.DISABLED_FamilyPerCase' \
  --gtest_also_run_disabled_tests | grep -E '^\[(case|family)\]'
