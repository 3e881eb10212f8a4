# Accuracy of the core algorithms on generated scenes with known geometry
# (normals and scale estimates against the generator's truth), and the
# same methods on real clouds from outside ($ASBUILT_REAL_DATA).
add_executable(asbuilt_accuracy_tests normals_on_synth_test.cpp real_clouds_test.cpp)
target_link_libraries(asbuilt_accuracy_tests PRIVATE asbuilt::core asbuilt_test_support GTest::gtest_main)
asbuilt_warnings(asbuilt_accuracy_tests)
gtest_discover_tests(asbuilt_accuracy_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS accuracy)
