# Weka 3.6 as the oracle: golden figures in data/weka/golden.tsv (made by Weka itself with
# scripts/make_weka_golden.sh), and a live run when Java and Debian's weka package are present.
add_executable(weka_oracle_test weka_oracle_test.cc)
target_link_libraries(weka_oracle_test PRIVATE sonarvision::eval GTest::gtest_main)
sv_target_defaults(weka_oracle_test)
add_test(NAME weka_oracle_test COMMAND weka_oracle_test)
set_tests_properties(weka_oracle_test PROPERTIES LABELS "oracle" TIMEOUT 600
  ENVIRONMENT "SV_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
# JavaExp against the JVM's Math.exp, bit for bit (tests/weka/JavaExpBits.java, run from source).
add_executable(java_exp_test java_exp_test.cc)
target_link_libraries(java_exp_test PRIVATE sonarvision::nn GTest::gtest_main)
target_compile_definitions(java_exp_test PRIVATE
  SV_JAVA_EXP_SOURCE="${CMAKE_CURRENT_SOURCE_DIR}/JavaExpBits.java")
sv_target_defaults(java_exp_test)
add_test(NAME java_exp_test COMMAND java_exp_test)
set_tests_properties(java_exp_test PROPERTIES LABELS "oracle" TIMEOUT 600)
# mlp cv against Weka on every applicable example data set of Debian's weka package.
add_executable(weka_examples_test weka_examples_test.cc)
target_link_libraries(weka_examples_test PRIVATE sonarvision::eval GTest::gtest_main)
sv_target_defaults(weka_examples_test)
add_test(NAME weka_examples_test COMMAND weka_examples_test)
set_tests_properties(weka_examples_test PROPERTIES LABELS "oracle" TIMEOUT 1800
  ENVIRONMENT "SV_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
