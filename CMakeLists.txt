cmake_minimum_required(VERSION 3.25)
project(twinsight VERSION 0.1.0 LANGUAGES C CXX)

# ---- build settings ----------------------------------------------------------
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(TWINSIGHT_WERROR "Treat warnings as errors (CI)" OFF)
set(TWINSIGHT_SANITIZE "" CACHE STRING "Sanitizer build: '', 'address' (ASan+UBSan) or 'thread' (TSan)")
option(TWINSIGHT_FUZZ "Build libFuzzer targets (needs clang)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic -Wno-deprecated-enum-enum-conversion)
if(TWINSIGHT_WERROR)
  add_compile_options(-Werror)
endif()
if(TWINSIGHT_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
elseif(TWINSIGHT_SANITIZE STREQUAL "fuzzer")
  # libFuzzer build (clang): instrument everything, link the driver per target.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
elseif(TWINSIGHT_SANITIZE STREQUAL "thread")
  # -Wno-tsan: GCC 12 warns about atomic_thread_fence inside Boost.Asio's own headers.
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer -Wno-tsan)
  add_link_options(-fsanitize=thread)
endif()

# ---- dependencies (all from Debian, see scripts/setup) -------------------------
find_package(Threads REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio objdetect ml)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(BZip2 REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
find_path(LIBSVM_INCLUDE_DIR libsvm/svm.h REQUIRED)
find_library(LIBSVM_LIBRARY svm REQUIRED)
find_package(GTest REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)  # every JSON read and write
find_package(CLI11 2.1 REQUIRED)           # every command line

# ---- components: one folder each, mirrored in include/, src/, tests/ -----------
# twinsight_component(NAME DEPS other components... LIBS external libraries...)
#   library twinsight_NAME from src/NAME/*.cpp, tests NAME_tests from tests/NAME/*_test.cpp.
#   LIBS names the external libraries NAME's own files include, by the names below; a
#   component gets only those and its DEPS' (transitively), so one that includes OpenCV or
#   Eigen without declaring it (nor having a DEPS that does) does not compile, and one that
#   calls a compiled library it does not declare does not link its tests.
set(TWINSIGHT_LIB_OpenCV ${OpenCV_LIBS})
set(TWINSIGHT_LIB_aruco opencv_aruco)  # ChArUco boards (Debian builds it with the contrib modules)
set(TWINSIGHT_LIB_Eigen Eigen3::Eigen)
set(TWINSIGHT_LIB_Boost Boost::boost)
set(TWINSIGHT_LIB_yaml yaml-cpp)
set(TWINSIGHT_LIB_spdlog spdlog::spdlog)
set(TWINSIGHT_LIB_bzip2 BZip2::BZip2)
set(TWINSIGHT_LIB_OpenSSL OpenSSL::Crypto)
set(TWINSIGHT_LIB_systemd PkgConfig::SYSTEMD)
set(TWINSIGHT_LIB_libsvm ${LIBSVM_LIBRARY})
set(TWINSIGHT_LIB_json nlohmann_json::nlohmann_json)
set(TWINSIGHT_LIB_CLI11 CLI11::CLI11)
set(TWINSIGHT_LIB_threads Threads::Threads)
enable_testing()
include(GoogleTest)
set(TWINSIGHT_ALL_COMPONENTS "")
function(twinsight_component name)
  cmake_parse_arguments(ARG "" "" "DEPS;LIBS" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${name}/*.cpp)
  set(deps "")
  foreach(d ${ARG_DEPS})
    list(APPEND deps twinsight_${d})
  endforeach()
  foreach(l ${ARG_LIBS})
    if(NOT DEFINED TWINSIGHT_LIB_${l})
      message(FATAL_ERROR "twinsight_component(${name}): unknown library '${l}' in LIBS")
    endif()
    list(APPEND deps ${TWINSIGHT_LIB_${l}})
  endforeach()
  if(srcs)
    add_library(twinsight_${name} STATIC ${srcs})
    set(scope PUBLIC)
  else()
    add_library(twinsight_${name} INTERFACE)  # headers only (so far)
    set(scope INTERFACE)
  endif()
  target_include_directories(twinsight_${name} ${scope} ${CMAKE_CURRENT_SOURCE_DIR}/include
                                              ${LIBSVM_INCLUDE_DIR})
  target_link_libraries(twinsight_${name} ${scope} ${deps})
  target_compile_definitions(twinsight_${name} ${scope}
    TWINSIGHT_DATA_DIR="${CMAKE_INSTALL_PREFIX}/share/twinsight"
    TWINSIGHT_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  file(GLOB_RECURSE tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/${name}/*_test.cpp)
  if(tests)
    add_executable(${name}_tests ${tests})
    target_link_libraries(${name}_tests PRIVATE twinsight_${name} GTest::gtest GTest::gtest_main GTest::gmock)
    target_include_directories(${name}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests ${LIBSVM_INCLUDE_DIR})
    target_compile_definitions(${name}_tests PRIVATE
      TWINSIGHT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/tests/data"
      TWINSIGHT_BINARY_DIR="${CMAKE_BINARY_DIR}")
    gtest_discover_tests(${name}_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                         WORKING_DIRECTORY ${CMAKE_BINARY_DIR} PROPERTIES LABELS ${name})
  endif()
  set(TWINSIGHT_ALL_COMPONENTS ${TWINSIGHT_ALL_COMPONENTS} twinsight_${name} PARENT_SCOPE)
endfunction()

# Order matters: a component may only depend on those above it.
twinsight_component(core LIBS OpenCV)
twinsight_component(config   DEPS core LIBS yaml)
twinsight_component(geometry DEPS core config LIBS OpenCV)
twinsight_component(dataset  DEPS core config LIBS OpenCV yaml)
twinsight_component(plot     DEPS core dataset LIBS OpenCV)
twinsight_component(net      DEPS core config LIBS Boost spdlog bzip2 threads json)
target_link_libraries(net_tests PRIVATE nlohmann_json::nlohmann_json)  # reads the published JointState values
twinsight_component(pose     DEPS core config LIBS Boost OpenSSL threads json)
twinsight_component(team     DEPS core config LIBS OpenCV)
twinsight_component(track    DEPS core config LIBS OpenCV Eigen)
twinsight_component(metrics  DEPS core track LIBS Eigen json)
target_link_libraries(metrics_tests PRIVATE nlohmann_json::nlohmann_json)  # parses the JSON back
twinsight_component(ident    DEPS core config track net LIBS OpenCV Eigen)
twinsight_component(detect   DEPS core config dataset geometry LIBS OpenCV Eigen yaml threads)
twinsight_component(heading  DEPS core config dataset geometry LIBS OpenCV libsvm threads)
twinsight_component(foot     DEPS core config geometry LIBS OpenCV)
twinsight_component(pipeline DEPS core config geometry net pose team track ident detect heading foot LIBS OpenCV)
twinsight_component(sim      DEPS core config dataset geometry net LIBS OpenCV Eigen Boost threads)
# Camera calibration (docs/calibration.md); its tests render boards and fields with the sim
# and run twinsightd on a calibration file it wrote.
twinsight_component(calib    DEPS core config geometry LIBS OpenCV Eigen aruco)
target_link_libraries(calib_tests PRIVATE twinsight_sim)
add_dependencies(calib_tests twinsightd twinsight_cli)
twinsight_component(eval     DEPS core config dataset geometry metrics track ident detect heading foot pipeline sim LIBS OpenCV Eigen json threads)
twinsight_component(io       DEPS core config sim LIBS OpenCV spdlog threads)
twinsight_component(view     DEPS core config geometry track ident pipeline LIBS OpenCV)
twinsight_component(liveview DEPS core config view pipeline LIBS OpenCV Boost spdlog threads json)
twinsight_component(record   DEPS core config dataset net LIBS OpenCV spdlog threads json)
twinsight_component(daemon   DEPS core config geometry net pose track ident detect heading foot pipeline sim io LIBS OpenCV Boost yaml spdlog systemd CLI11 threads json)
target_link_libraries(twinsight_daemon PUBLIC twinsight_liveview)  # live view (docs/live_view.md)
twinsight_component(tools    DEPS core config dataset geometry net pose track metrics ident detect heading foot pipeline sim eval io daemon calib LIBS OpenCV libsvm json CLI11 threads)
# eval writes its PNG plots with the plot component (kept as a separate line for easy merges).
target_link_libraries(twinsight_eval PUBLIC twinsight_plot)
twinsight_component(replay   DEPS core config dataset geometry net track metrics ident detect heading foot pipeline sim eval record LIBS threads)
# Recording: the daemon records, the tools replay, export labels, convert sequences.
target_link_libraries(twinsight_daemon PUBLIC twinsight_record)
target_link_libraries(twinsight_tools PUBLIC twinsight_replay)
target_link_libraries(tools_tests PRIVATE nlohmann_json::nlohmann_json)  # parses --json back
target_link_libraries(daemon_tests PRIVATE nlohmann_json::nlohmann_json)  # parses it back

# TSan build: the per-pixel kernels are compiled without TSan instrumentation, as OpenCV and
# libsvm (Debian's builds) already are. Each runs on one thread over buffers that thread owns
# (no atomics, locks or shared state inside; docs/reliability.md, "TSan and the pixel
# kernels"); instrumented, they made the detector 270x slower and the daemon's black-box
# tests a test of the machine's speed. Everything that hands data between threads (queue,
# receiver, stores, daemon wiring, sim broadcasts) stays instrumented.
if(TWINSIGHT_SANITIZE STREQUAL "thread")
  set_source_files_properties(
    src/detect/hog.cpp src/detect/cascade.cpp src/detect/detector.cpp
    src/heading/features.cpp src/foot/foot.cpp src/foot/lowest_row.cpp src/sim/raster.cpp
    src/sim/world.cpp
    PROPERTIES COMPILE_OPTIONS "-fno-sanitize=thread")
endif()

# The embedded default config is config/twinsight.yaml, compiled in.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/config/twinsight.yaml)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/config/twinsight.yaml TWINSIGHT_DEFAULT_CONFIG)
configure_file(cmake/default_config.cpp.in ${CMAKE_BINARY_DIR}/generated/default_config.cpp @ONLY)
target_sources(twinsight_daemon PRIVATE ${CMAKE_BINARY_DIR}/generated/default_config.cpp)

# The whole library, all code but the main()s.
add_library(twinsight INTERFACE)
target_link_libraries(twinsight INTERFACE ${TWINSIGHT_ALL_COMPONENTS})

add_executable(twinsightd src/apps/twinsightd_main.cpp)
target_link_libraries(twinsightd PRIVATE twinsight)
add_executable(twinsight_cli src/apps/twinsight_main.cpp)
set_target_properties(twinsight_cli PROPERTIES OUTPUT_NAME twinsight)
target_link_libraries(twinsight_cli PRIVATE twinsight)

# Black-box tests of the executables (daemon over loopback) live in tests/blackbox.
file(GLOB blackbox_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/blackbox/*_test.cpp)
if(blackbox_tests)
  add_executable(blackbox_tests ${blackbox_tests})
  target_link_libraries(blackbox_tests PRIVATE twinsight GTest::gtest GTest::gtest_main)
  target_include_directories(blackbox_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  target_compile_definitions(blackbox_tests PRIVATE
    TWINSIGHTD_PATH="$<TARGET_FILE:twinsightd>" TWINSIGHT_CLI_PATH="$<TARGET_FILE:twinsight_cli>"
    TWINSIGHT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/tests/data")
  add_dependencies(blackbox_tests twinsightd twinsight_cli)
  gtest_discover_tests(blackbox_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       WORKING_DIRECTORY ${CMAKE_BINARY_DIR} PROPERTIES LABELS blackbox)
endif()

add_test(NAME scripts.long_functions
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/scripts/long_functions_test.py)
# The house rule itself: no function in src/ over 80 lines.
add_test(NAME scripts.no_function_over_80_lines
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/long_functions --check --max 80
                 ${CMAKE_CURRENT_SOURCE_DIR}/src)

if(TWINSIGHT_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# ---- install and the Debian package ------------------------------------------------
include(cmake/package.cmake)
if(TWINSIGHT_SANITIZE STREQUAL "")
  include(cmake/package_tests.cmake)  # the plain suite only: a sanitizer build is no package
endif()
