# Weka 3.6 as the oracle: golden figures in data/weka/golden.tsv (made by Weka itself with
# scripts/make_weka_golden.sh), and a live run when Java and Debian's weka package are present.
add_executable(weka_oracle_test weka_oracle_test.cc)
target_link_libraries(weka_oracle_test PRIVATE sonarvision::eval GTest::gtest_main)
sv_target_defaults(weka_oracle_test)
add_test(NAME weka_oracle_test COMMAND weka_oracle_test)
set_tests_properties(weka_oracle_test PROPERTIES LABELS "oracle" TIMEOUT 600
  ENVIRONMENT "SV_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
