# libFuzzer targets (clang only): one executable per tests/fuzz/*_fuzz.cpp.
# Configure with scripts/fuzz, which sets clang and TWINSIGHT_FUZZ=ON.
# Each target links only the components it exercises (a smaller, faster fuzz build);
# a target not listed here links the whole library.
set(nimbro_fuzz_LIBS twinsight_net)
set(robot_heading_fuzz_LIBS twinsight_net)
set(joint_state_fuzz_LIBS twinsight_net)
set(observer_datagram_fuzz_LIBS twinsight_net)
set(pose_packet_fuzz_LIBS twinsight_pose)
set(config_fuzz_LIBS twinsight_daemon)
file(GLOB fuzz_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
set(fuzz_targets "")
foreach(src ${fuzz_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  if(DEFINED ${name}_LIBS)
    target_link_libraries(${name} PRIVATE ${${name}_LIBS})
  else()
    target_link_libraries(${name} PRIVATE twinsight)
  endif()
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  # build-fuzz/<target>, where scripts/fuzz runs it.
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  list(APPEND fuzz_targets ${name})
endforeach()
# `cmake --build build-fuzz --target fuzz_targets` builds the fuzzers and nothing else.
add_custom_target(fuzz_targets DEPENDS ${fuzz_targets})
