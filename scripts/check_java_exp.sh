#!/usr/bin/env bash
# JavaExp against the JVM's Math.exp on 10^8 seeded arguments across [-746, 710] plus the special
# cases (the suite's java_exp_test runs 2 * 10^6): prints how many arguments differ (0 expected).
# Needs the build tree's java_exp_test and a JDK (java runs tests/weka/JavaExpBits.java).
set -euo pipefail
cd "$(dirname "$0")/.."
SV_JAVA_EXP_COUNT="${1:-100000000}" build/tests/weka/java_exp_test --gtest_filter='JavaExp.EveryBitOfTheJvmsMathExp'
