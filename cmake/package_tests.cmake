# Tests of the Debian package and the Wireshark dissectors (CTest label `package`; part of
# the plain suite, seconds each). `package.build` packs this build tree's .deb with CPack and
# unpacks it into a throwaway root outside the source and build trees; the other tests use
# that root (a CTest fixture: `ctest -L package` runs the build step first, the clean step
# last). Tools missing (dpkg-dev, lintian, strace, systemd, tshark) fail the test with
# what to install: scripts/setup installs them all.
string(MD5 twinsight_pkg_hash "${CMAKE_BINARY_DIR}")
string(SUBSTRING "${twinsight_pkg_hash}" 0 10 twinsight_pkg_hash)
set(TWINSIGHT_PACKAGE_TEST_ROOT "/tmp/twinsight-package-test-${twinsight_pkg_hash}")
set(deb_test ${CMAKE_CURRENT_SOURCE_DIR}/tests/package/deb_test.sh)
foreach(step build run lintian verify security clean)
  add_test(NAME package.${step}
           COMMAND ${deb_test} ${step} ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}
                   ${TWINSIGHT_PACKAGE_TEST_ROOT})
  set_tests_properties(package.${step} PROPERTIES LABELS package TIMEOUT 300)
endforeach()
set_tests_properties(package.build PROPERTIES FIXTURES_SETUP twinsight_deb)
set_tests_properties(package.clean PROPERTIES FIXTURES_CLEANUP twinsight_deb)
set_tests_properties(package.run package.lintian package.verify package.security
                     PROPERTIES FIXTURES_REQUIRED twinsight_deb)

# The dissectors as the package ships them, against the project's encoders and decoders.
add_executable(wireshark_tests tests/wireshark/dissector_test.cpp)
target_link_libraries(wireshark_tests PRIVATE twinsight_net twinsight_pose GTest::gtest
                                              GTest::gtest_main)
target_include_directories(wireshark_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
add_test(NAME package.wireshark COMMAND wireshark_tests)
set_tests_properties(package.wireshark PROPERTIES
  LABELS "package;wireshark" TIMEOUT 120 FIXTURES_REQUIRED twinsight_deb
  ENVIRONMENT "TWINSIGHT_WIRESHARK_DIR=${TWINSIGHT_PACKAGE_TEST_ROOT}/root/usr/share/twinsight/wireshark")
