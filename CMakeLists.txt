cmake_minimum_required(VERSION 3.25)
project(dexmpc VERSION 0.9.0 LANGUAGES C CXX)
include(GNUInstallDirs)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# DEXMPC_SANITIZE: "" (none), "address" (ASan + UBSan) or "thread" (TSan).
set(DEXMPC_SANITIZE "" CACHE STRING "Sanitizer build: address or thread")
if(DEXMPC_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
elseif(DEXMPC_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(NOT DEXMPC_SANITIZE STREQUAL "")
  message(FATAL_ERROR "DEXMPC_SANITIZE must be empty, address or thread, not '${DEXMPC_SANITIZE}'")
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
add_compile_options(-Wall -Wextra)

find_package(mujoco REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Ceres REQUIRED)   # kinematic calibration (Debian's libceres-dev)
find_package(glfw3 REQUIRED)
find_package(OpenGL REQUIRED)
find_package(GTest QUIET)
find_package(benchmark QUIET)
find_package(tomlplusplus REQUIRED)   # sweep specs (Debian's libtomlplusplus-dev)
find_package(nlohmann_json REQUIRED)  # run summaries (Debian's nlohmann-json3-dev)
find_package(ZLIB REQUIRED)           # the wire protocol's CRC-32 (Debian's zlib1g-dev)
find_package(PNG REQUIRED)            # screenshots (Debian's libpng-dev)
find_path(ASIO_INCLUDE_DIR asio.hpp REQUIRED)  # standalone Asio, header-only (Debian's libasio-dev)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)  # the datagrams' MAC (Debian's libsodium-dev)

# The Python module dexmpc (python/): pybind11 (Debian's python3-pybind11) for /usr/bin/python3,
# the interpreter with Debian's numpy; optional, and never in sanitizer or fuzzing builds (a
# sanitized module does not load into python3). The static libraries link into it, so they are
# built as PIC.
find_program(DEXMPC_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
option(DEXMPC_PYTHON_MODULE "Build the Python module (needs pybind11)" ON)
set(DEXMPC_PYTHON FALSE)
if(DEXMPC_PYTHON_MODULE AND DEXMPC_SANITIZE STREQUAL "" AND NOT DEXMPC_FUZZ AND DEXMPC_SYSTEM_PYTHON)
  set(Python_EXECUTABLE ${DEXMPC_SYSTEM_PYTHON})
  find_package(Python 3 QUIET COMPONENTS Interpreter Development.Module)
  if(Python_FOUND)
    find_package(pybind11 CONFIG QUIET)
  endif()
  if(pybind11_FOUND)
    set(DEXMPC_PYTHON TRUE)
    # PIC, but compiled as the executables are (-fPIE): nothing interposes dexmpc's functions
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
    add_compile_options(-fno-semantic-interposition)
  else()
    message(STATUS "pybind11 (python3-pybind11) or Python's headers (python3-dev) not found: no Python module")
  endif()
endif()

# One static library per part of the data flow, from the files of its folder:
# src/dexmpc/<area>/**.cc -> dexmpc_<area>.
function(dexmpc_area area)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/dexmpc/${area}/*.cc)
  if(sources)
    add_library(dexmpc_${area} STATIC ${sources})
    set(scope PUBLIC)
  else()
    add_library(dexmpc_${area} INTERFACE)  # an area with headers only (or none yet)
    set(scope INTERFACE)
  endif()
  target_include_directories(dexmpc_${area} ${scope} $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(dexmpc_${area} ${scope} ${ARGN})
  # the source tree, for the tests' files and core/data_directory.h's last resort; not exported
  target_compile_definitions(dexmpc_${area} ${scope} $<BUILD_INTERFACE:DEXMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}">)
  set_target_properties(dexmpc_${area} PROPERTIES EXPORT_NAME ${area})  # dexmpc::<area> when installed
  install(TARGETS dexmpc_${area} EXPORT dexmpcTargets)
endfunction()

dexmpc_area(core mujoco::mujoco Eigen3::Eigen Threads::Threads)
# the processes' wire protocol, its authentication and UDP transport (no MuJoCo: the fuzz target
# builds it alone)
dexmpc_area(net ZLIB::ZLIB PkgConfig::SODIUM Threads::Threads)
target_include_directories(dexmpc_net SYSTEM PUBLIC ${ASIO_INCLUDE_DIR})
target_compile_definitions(dexmpc_net PUBLIC ASIO_STANDALONE ASIO_NO_DEPRECATED)
dexmpc_area(numeric Eigen3::Eigen)
# dexmpc's TOML files (configs, sweep specs, calibrations): one reader, one kind of error
dexmpc_area(config dexmpc_core tomlplusplus::tomlplusplus)
dexmpc_area(task dexmpc_core)
dexmpc_area(planners dexmpc_task dexmpc_numeric)
dexmpc_area(agent dexmpc_planners)
dexmpc_area(robot dexmpc_core)
dexmpc_area(sensors dexmpc_core)
# the controller side (estimation, agent) never links the simulated world
dexmpc_area(world dexmpc_robot dexmpc_sensors dexmpc_task dexmpc_net)
dexmpc_area(estimation dexmpc_robot dexmpc_sensors dexmpc_task)
# the distributed system's controller-side nodes (driver, hub, control), without their sockets
dexmpc_area(distributed dexmpc_net dexmpc_estimation dexmpc_agent)
# calibration, offline: kinematic (the exploration run through the driver interfaces, its fit with
# Ceres, the file) and the motion capture's latency (a recorded log, cross-correlation)
dexmpc_area(calibration dexmpc_estimation dexmpc_config Ceres::ceres)
dexmpc_area(render dexmpc_planners dexmpc_robot glfw OpenGL::GL PNG::PNG)
dexmpc_area(experiments dexmpc_agent dexmpc_estimation dexmpc_calibration dexmpc_distributed dexmpc_world dexmpc_render
            nlohmann_json::nlohmann_json)
# the distributed system's processes: config, UDP links, clocks, each process's loop, the launcher
dexmpc_area(processes dexmpc_experiments dexmpc_config nlohmann_json::nlohmann_json)
# margin sweeps: specs, job lists, the gathered table (runs experiments as separate processes); a
# parameter that is a run option is that option's row of the experiments' table (flag and range)
dexmpc_area(sweep dexmpc_config dexmpc_experiments nlohmann_json::nlohmann_json)

add_library(dexmpc INTERFACE)
target_link_libraries(dexmpc INTERFACE dexmpc_experiments dexmpc_processes)
install(TARGETS dexmpc EXPORT dexmpcTargets)

file(GLOB app_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/dexmpc/*.cc)
add_executable(dexmpc_cli ${app_sources})
set_target_properties(dexmpc_cli PROPERTIES OUTPUT_NAME dexmpc)
target_link_libraries(dexmpc_cli PRIVATE dexmpc dexmpc_sweep CLI11::CLI11)
target_include_directories(dexmpc_cli PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(dexmpc_cli PRIVATE DEXMPC_VERSION="${PROJECT_VERSION}")
install(TARGETS dexmpc_cli)

# `cmake --install BUILD --prefix P` (docs/install.md): the libraries (P/lib), their headers
# (P/include/dexmpc), the program (P/bin), the data (P/share/dexmpc: models, configs, sweeps, the
# report's scripts; core/data_directory.h finds it from P/bin or the Python module) and the CMake
# package (find_package(dexmpc): the targets dexmpc::<area>, their dependencies found).
install(DIRECTORY src/dexmpc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(DIRECTORY models configs sweeps DESTINATION ${CMAKE_INSTALL_DATADIR}/dexmpc)
install(DIRECTORY tools/report DESTINATION ${CMAKE_INSTALL_DATADIR}/dexmpc/tools FILES_MATCHING PATTERN "*.py"
        PATTERN __pycache__ EXCLUDE)
include(CMakePackageConfigHelpers)
set(DEXMPC_PACKAGE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/dexmpc)
install(EXPORT dexmpcTargets NAMESPACE dexmpc:: DESTINATION ${DEXMPC_PACKAGE_DIR})
configure_package_config_file(cmake/dexmpcConfig.cmake.in ${PROJECT_BINARY_DIR}/dexmpcConfig.cmake
                              INSTALL_DESTINATION ${DEXMPC_PACKAGE_DIR} PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/dexmpcConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/dexmpcConfig.cmake ${PROJECT_BINARY_DIR}/dexmpcConfigVersion.cmake
        DESTINATION ${DEXMPC_PACKAGE_DIR})

# Tests: every tests/<area>/<name>_test.cc is one executable linked to dexmpc_<area>.
# Names ending in _scenario_test are closed-loop runs (label "scenario": release build only);
# names ending in _realtime_test run the distributed system's processes in real time (label
# "realtime", one at a time);
# names ending in _thread_test also run under ThreadSanitizer (label "unit_thread"); names ending
# in _display_test need an X display (label "unit_display").
option(DEXMPC_TESTS "Build the tests" ON)
set(DEXMPC_TEST_PATTERN "_test$" CACHE STRING "Regex: only test executables whose names match are built")
if(DEXMPC_TESTS AND GTest_FOUND)
  enable_testing()
  include(GoogleTest)
  file(GLOB test_areas LIST_DIRECTORIES true RELATIVE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/tests/*)
  foreach(area ${test_areas})
    if(NOT IS_DIRECTORY ${PROJECT_SOURCE_DIR}/tests/${area} OR NOT TARGET dexmpc_${area})
      continue()
    endif()
    file(GLOB test_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/${area}/*_test.cc)
    foreach(source ${test_sources})
      get_filename_component(name ${source} NAME_WE)
      if(NOT name MATCHES "${DEXMPC_TEST_PATTERN}")
        continue()
      endif()
      add_executable(${name} ${source})
      target_link_libraries(${name} PRIVATE dexmpc_${area} GTest::gtest_main GTest::gmock)
      # tests of the command-line program (the sweep's) run the built dexmpc
      target_compile_definitions(${name} PRIVATE DEXMPC_BINARY_DIR="${PROJECT_BINARY_DIR}")
      set(labels unit)
      if(name MATCHES "_scenario_test$")
        set(labels scenario)
      elseif(name MATCHES "_thread_test$")
        set(labels unit_thread)   # ctest -L is a regex: -L unit picks these too
      elseif(name MATCHES "_display_test$")
        set(labels unit_display)  # opens windows or GL contexts: needs an X display (xvfb-run)
      endif()
      set(serial FALSE)
      if(name MATCHES "_realtime_test$")
        # the distributed system's processes in real time: release build only, never beside
        # another test (they would take its cores)
        set(labels realtime)
        set(serial TRUE)
      endif()
      gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES LABELS "${labels}" RUN_SERIAL ${serial}
                           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
    endforeach()
  endforeach()
endif()

# The report generator's tests (Python with Debian's matplotlib: /usr/bin/python3 only).
if(DEXMPC_TESTS AND GTest_FOUND AND DEXMPC_SYSTEM_PYTHON AND DEXMPC_SANITIZE STREQUAL "")
  add_test(NAME report_test
           COMMAND ${DEXMPC_SYSTEM_PYTHON} -B -m unittest discover -s ${PROJECT_SOURCE_DIR}/tests/report -p "test_*.py" -v
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(report_test PROPERTIES LABELS unit ENVIRONMENT MPLBACKEND=Agg TIMEOUT 300)
  # the tree's structure (tests/structure/): the libraries' layering (tools/check_layers.py: each
  # includes only what it links, no cycles) and the documentation (tools/check_docs.py)
  add_test(NAME structure_test
           COMMAND ${DEXMPC_SYSTEM_PYTHON} -B -m unittest discover -s ${PROJECT_SOURCE_DIR}/tests/structure -p "test_*.py" -v
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(structure_test PROPERTIES LABELS unit TIMEOUT 60)
  # the install (tests/install/): a fresh prefix, the CMake package, examples/consumer built on it
  if(NOT DEXMPC_FUZZ)
    set(python_module 0)
    if(DEXMPC_PYTHON)
      set(python_module 1)
    endif()
    add_test(NAME install_test
             COMMAND ${DEXMPC_SYSTEM_PYTHON} -B -m unittest discover -s ${PROJECT_SOURCE_DIR}/tests/install -p "test_*.py" -v
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(install_test PROPERTIES LABELS install TIMEOUT 600
                         ENVIRONMENT "DEXMPC_BUILD_DIR=${PROJECT_BINARY_DIR};DEXMPC_PYTHON_MODULE=${python_module}")
  endif()
  # the API reference (scripts/docs.sh: Doxygen over the headers) builds without a warning
  find_program(DEXMPC_DOXYGEN doxygen)
  if(DEXMPC_DOXYGEN)
    add_test(NAME api_docs_test COMMAND ${PROJECT_SOURCE_DIR}/scripts/docs.sh ${PROJECT_BINARY_DIR}/api_docs
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(api_docs_test PROPERTIES LABELS unit TIMEOUT 60 ENVIRONMENT DOXYGEN=${DEXMPC_DOXYGEN})
  endif()
  # scripts/sweep_slurm.sh on a real one-node Slurm (tests/slurm/): munged, slurmctld and slurmd
  # started by the test, as root, from Debian's slurm-wlm and munge. Label "slurm" (not "unit"):
  # `ctest -LE slurm` leaves it out where Slurm cannot run. Alone: its runs take the cores.
  add_test(NAME sweep_slurm_test
           COMMAND ${DEXMPC_SYSTEM_PYTHON} -B -m unittest discover -s ${PROJECT_SOURCE_DIR}/tests/slurm -p "test_*.py" -v
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(sweep_slurm_test PROPERTIES LABELS slurm RUN_SERIAL TRUE TIMEOUT 180
                       ENVIRONMENT "DEXMPC_BINARY=$<TARGET_FILE:dexmpc_cli>;DEXMPC_SLURM_TEST_DIR=${PROJECT_BINARY_DIR}/slurm_test")
  # report.html of a short run in headless Chromium (tests/browser/; Debian's chromium): every
  # image and the video load, the checks table shows. Label browser, not unit: `ctest -LE
  # browser` skips it. Its run records a video: it needs an X display (xvfb-run).
  find_program(DEXMPC_CHROMIUM chromium)
  if(DEXMPC_CHROMIUM)
    add_test(NAME report_browser_test
             COMMAND ${DEXMPC_SYSTEM_PYTHON} -B ${PROJECT_SOURCE_DIR}/tests/browser/test_report_browser.py -v
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(report_browser_test PROPERTIES LABELS browser TIMEOUT 180
                         ENVIRONMENT "DEXMPC_BINARY=$<TARGET_FILE:dexmpc_cli>;DEXMPC_CHROMIUM=${DEXMPC_CHROMIUM};MPLBACKEND=Agg")
  endif()
endif()

# The Python module: build/<type>/python/dexmpc.*.so (PYTHONPATH=build/release/python). Its tests
# (pytest, Debian's python3-pytest): one test per tests/python/test_*.py, against the built module
# and the built dexmpc program.
if(DEXMPC_PYTHON)
  file(GLOB python_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/*.cc)
  pybind11_add_module(dexmpc_python_module MODULE NO_EXTRAS ${python_sources})  # no LTO: quicker links
  set_target_properties(dexmpc_python_module PROPERTIES OUTPUT_NAME dexmpc LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
  target_include_directories(dexmpc_python_module PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(dexmpc_python_module PRIVATE dexmpc_experiments)
  # Debian's folder for python3's modules under a prefix (core/data_directory.h counts on it)
  install(TARGETS dexmpc_python_module LIBRARY DESTINATION lib/python3/dist-packages)
  execute_process(COMMAND ${DEXMPC_SYSTEM_PYTHON} -c "import pytest" RESULT_VARIABLE pytest_missing OUTPUT_QUIET ERROR_QUIET)
  if(DEXMPC_TESTS AND GTest_FOUND AND NOT pytest_missing)
    file(GLOB python_tests CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/python/test_*.py)
    foreach(test ${python_tests})
      get_filename_component(name ${test} NAME_WE)
      add_test(NAME python_${name}
               COMMAND ${DEXMPC_SYSTEM_PYTHON} -B -m pytest -p no:cacheprovider -q ${test}
               WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
      set_tests_properties(python_${name} PROPERTIES LABELS unit TIMEOUT 300
                           ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;DEXMPC_BINARY=$<TARGET_FILE:dexmpc_cli>;MPLBACKEND=Agg")
    endforeach()
  elseif(DEXMPC_TESTS AND GTest_FOUND)
    message(STATUS "pytest (python3-pytest) not found: the Python module's tests are not registered")
  endif()
endif()

# The libFuzzer target of the wire decoder (fuzz/decode_fuzzer.cc): a clang build of its own.
option(DEXMPC_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
if(DEXMPC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "DEXMPC_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  target_compile_options(dexmpc_net PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
  add_executable(decode_fuzzer ${PROJECT_SOURCE_DIR}/fuzz/decode_fuzzer.cc)
  target_link_libraries(decode_fuzzer PRIVATE dexmpc_net)
  target_compile_options(decode_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(decode_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
  enable_testing()
  add_test(NAME decode_fuzzer COMMAND decode_fuzzer -runs=1000000 -max_len=5000 -seed=1)
endif()

option(DEXMPC_BENCHMARKS "Build the benchmarks" ON)
if(DEXMPC_BENCHMARKS AND benchmark_FOUND AND DEXMPC_SANITIZE STREQUAL "")
  # bench/*_bench.cc: one program each; the other bench/*.cc: their shared helpers
  file(GLOB bench_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/*_bench.cc)
  file(GLOB bench_support CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/*.cc)
  list(REMOVE_ITEM bench_support ${bench_sources})
  add_library(dexmpc_bench_support STATIC ${bench_support})
  target_include_directories(dexmpc_bench_support PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(dexmpc_bench_support PUBLIC dexmpc)
  foreach(source ${bench_sources})
    get_filename_component(name ${source} NAME_WE)
    add_executable(${name} ${source})
    target_link_libraries(${name} PRIVATE dexmpc_bench_support benchmark::benchmark)
  endforeach()
endif()
