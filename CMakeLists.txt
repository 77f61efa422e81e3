cmake_minimum_required(VERSION 3.22)
project(odibr VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ODIBR_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ODIBR_BUILD_BENCH "Build the Google Benchmark targets" ON)
option(ODIBR_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ODIBR_TSAN "Build everything with ThreadSanitizer" OFF)
option(ODIBR_FUZZ "Build the libFuzzer targets in fuzz/ (clang)" OFF)

if(ODIBR_SANITIZE AND ODIBR_TSAN)
  message(FATAL_ERROR "ODIBR_SANITIZE and ODIBR_TSAN exclude each other: build them apart")
endif()
if(ODIBR_SANITIZE)
  # -O1 keeps the suite fast enough while the reports keep their stack frames. Undefined
  # behaviour, a float converted to an integer that cannot hold it among it, stops the program,
  # so that a test sees it as a failure.
  set(ODIBR_SANITIZER_FLAGS -fsanitize=address,undefined,float-cast-overflow
                            -fno-sanitize-recover=undefined,float-cast-overflow
                            -fno-omit-frame-pointer)
elseif(ODIBR_TSAN)
  set(ODIBR_SANITIZER_FLAGS -fsanitize=thread -fno-omit-frame-pointer)
endif()
if(ODIBR_SANITIZER_FLAGS)
  add_compile_options(-O1 -g ${ODIBR_SANITIZER_FLAGS})
  add_link_options(${ODIBR_SANITIZER_FLAGS})
endif()

find_package(embree 3 REQUIRED)
# Debian 12's CMake configs for OpenImageIO and OpenEXR reference packages that are not
# their dependencies (OpenCV headers, PyImath); their pkg-config files are clean.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
pkg_check_modules(OPENEXR REQUIRED IMPORTED_TARGET OpenEXR)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
find_package(TBB REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

set(ODIBR_WARNINGS -Wall -Wextra)

# The library: every module but the command line.
file(GLOB_RECURSE ODIBR_LIB_SOURCES CONFIGURE_DEPENDS src/*.cpp)
list(FILTER ODIBR_LIB_SOURCES EXCLUDE REGEX "/src/(cli|oiio_module)/")
add_library(odibr_lib SHARED ${ODIBR_LIB_SOURCES})
add_library(odibr::odibr ALIAS odibr_lib)
target_include_directories(odibr_lib PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                     PRIVATE src)
target_compile_options(odibr_lib PRIVATE ${ODIBR_WARNINGS})
# The headers nearly every file parses (Eigen through geometry.h, the standard library, oneTBB,
# nlohmann-json), parsed once: a third less build time.
target_precompile_headers(odibr_lib PRIVATE <Eigen/Core> <Eigen/Geometry> <algorithm> <cmath>
  <filesystem> <memory> <string> <vector> <tbb/parallel_for.h> <nlohmann/json.hpp>)
# Only Eigen appears in the public headers; the rest stays inside the shared library.
target_link_libraries(odibr_lib
  PUBLIC Eigen3::Eigen
  PRIVATE embree PkgConfig::OPENEXR PkgConfig::PNG TBB::tbb nlohmann_json::nlohmann_json
          ${CMAKE_DL_LIBS})
# OpenImageIO, for the image formats odibr does not read itself, in a module the library loads
# from its own folder on first use (src/io/oiio_module.h): linked, its few hundred shared
# libraries would cost every process ≈ 0.4 CPU-s before main().
add_library(odibr_oiio MODULE src/oiio_module/oiio_module.cpp)
target_include_directories(odibr_oiio PRIVATE include src)
target_compile_options(odibr_oiio PRIVATE ${ODIBR_WARNINGS})
target_link_libraries(odibr_oiio PRIVATE PkgConfig::OIIO)
set_target_properties(odibr_oiio PROPERTIES OUTPUT_NAME odibr_oiio PREFIX lib
                                            LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
add_dependencies(odibr_lib odibr_oiio)
# Shared and position-independent, so that the Python module can link it too. Without
# semantic interposition GCC still inlines calls between the library's own functions.
set_target_properties(odibr_lib PROPERTIES
  OUTPUT_NAME odibr
  EXPORT_NAME odibr
  POSITION_INDEPENDENT_CODE ON
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_compile_options(odibr_lib PRIVATE $<$<CXX_COMPILER_ID:GNU>:-fno-semantic-interposition>)
# odibr never traps on floating-point exceptions: without trapping semantics GCC vectorises the
# per-ray window loop (its comparisons); the values computed are the same.
set_source_files_properties(src/window/disk_window.cpp PROPERTIES COMPILE_OPTIONS
                            $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-trapping-math>)
# Optional: extension jobs share their views across MPI ranks when MPI is installed.
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  target_compile_definitions(odibr_lib PRIVATE ODIBR_HAVE_MPI)
  target_link_libraries(odibr_lib PRIVATE MPI::MPI_CXX)
endif()

# The command line's option parsing (flag values, flag names in errors), shared with the
# bench programs and tested by the suite.
add_library(odibr_cli_options STATIC src/cli/options.cpp)
target_include_directories(odibr_cli_options PUBLIC src/cli)
target_compile_options(odibr_cli_options PRIVATE ${ODIBR_WARNINGS})
target_link_libraries(odibr_cli_options PUBLIC odibr_lib TBB::tbb)

file(GLOB ODIBR_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
list(FILTER ODIBR_CLI_SOURCES EXCLUDE REGEX "/src/cli/options\\.cpp$")
add_executable(odibr ${ODIBR_CLI_SOURCES})
if(ODIBR_SANITIZER_FLAGS)
  # The sanitizers' options, built in (see the file); the leak suppressions cover third-party
  # libraries only.
  set(ODIBR_SANITIZER_OPTIONS ${CMAKE_SOURCE_DIR}/tests/sanitizers/default_options.cpp)
  set_source_files_properties(${ODIBR_SANITIZER_OPTIONS} PROPERTIES COMPILE_DEFINITIONS
    "ODIBR_LSAN_SUPPRESSIONS=\"${CMAKE_SOURCE_DIR}/tests/sanitizers/lsan.supp\";ODIBR_TSAN_SUPPRESSIONS=\"${CMAKE_SOURCE_DIR}/tests/sanitizers/tsan.supp\"")
  target_sources(odibr PRIVATE ${ODIBR_SANITIZER_OPTIONS})
endif()
target_compile_options(odibr PRIVATE ${ODIBR_WARNINGS})
# CLI11 and nlohmann-json, which every subcommand parses, parsed once; the subcommands hold no
# hot code, and optimising CLI11's inline code for each of them costs most of their build.
target_precompile_headers(odibr PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp> <Eigen/Core>
  <Eigen/Geometry> <filesystem> <string> <vector>)
target_compile_options(odibr PRIVATE -O1)
target_compile_definitions(odibr PRIVATE ODIBR_VERSION="${PROJECT_VERSION}")
target_link_libraries(odibr PRIVATE odibr_lib odibr_cli_options CLI11::CLI11
                                    nlohmann_json::nlohmann_json)
# The binary lives at build/odibr whatever the generator.
set_target_properties(odibr PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# --- Installation and packaging ------------------------------------------------------------------
# `cmake --install build --prefix P` installs the library, the public headers (include/odibr/
# only; the headers in src/ stay private), the command line and a CMake package:
# find_package(odibr) gives odibr::odibr. `cpack -G DEB` in the build folder makes a .deb.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
# Blender's side of `odibr blender`: found in the source tree by a build, beside the library
# (share/odibr/blender) once installed.
file(RELATIVE_PATH ODIBR_LIB_TO_DATA ${CMAKE_INSTALL_FULL_LIBDIR} ${CMAKE_INSTALL_FULL_DATADIR})
set_source_files_properties(src/capture/blender_capture.cpp PROPERTIES COMPILE_DEFINITIONS
  "ODIBR_BLENDER_SCRIPT_SOURCE=\"${PROJECT_SOURCE_DIR}/python/blender/odibr_blender.py\";ODIBR_LIB_TO_DATA=\"${ODIBR_LIB_TO_DATA}\"")
set(ODIBR_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/odibr)
# The installed command line finds the library beside it, wherever the prefix is.
file(RELATIVE_PATH ODIBR_BIN_TO_LIB ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set_target_properties(odibr PROPERTIES INSTALL_RPATH "$ORIGIN/${ODIBR_BIN_TO_LIB}")
install(TARGETS odibr_lib EXPORT odibrTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS odibr_oiio LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS odibr RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/odibr DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h")
install(FILES python/blender/odibr_blender.py python/blender/example_scene.py
  DESTINATION ${CMAKE_INSTALL_DATADIR}/odibr/blender)
install(EXPORT odibrTargets NAMESPACE odibr:: DESTINATION ${ODIBR_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/odibrConfig.cmake.in
  ${CMAKE_BINARY_DIR}/odibrConfig.cmake INSTALL_DESTINATION ${ODIBR_INSTALL_CMAKEDIR})
# Before 1.0 a minor release may change the API.
write_basic_package_version_file(${CMAKE_BINARY_DIR}/odibrConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/odibrConfig.cmake ${CMAKE_BINARY_DIR}/odibrConfigVersion.cmake
  DESTINATION ${ODIBR_INSTALL_CMAKEDIR})

set(CPACK_PACKAGE_NAME odibr)
set(CPACK_PACKAGE_VENDOR "odibr developers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "Offline depth-image-based renderer of light fields (command line, library, headers)")
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "odibr developers")
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# A shlibs file, so that packages built against libodibr depend on this one.
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)
# The headers include Eigen, which the command line does not need; `odibr blender` runs Blender.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libeigen3-dev, blender")
include(CPack)


if(ODIBR_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  file(GLOB ODIBR_TEST_SOURCES CONFIGURE_DEPENDS tests/*.cpp)
  add_executable(odibr_tests ${ODIBR_TEST_SOURCES})
  if(ODIBR_SANITIZER_FLAGS)
    target_sources(odibr_tests PRIVATE ${ODIBR_SANITIZER_OPTIONS})
  endif()
  target_compile_options(odibr_tests PRIVATE ${ODIBR_WARNINGS})
  target_include_directories(odibr_tests PRIVATE src tests)
  # The Embree wrapper's own tests call Embree directly.
  target_link_libraries(odibr_tests PRIVATE odibr_lib odibr_cli_options GTest::gtest GTest::gtest_main
                                            nlohmann_json::nlohmann_json embree
                                            PkgConfig::OPENEXR)
  target_compile_definitions(odibr_tests PRIVATE
    ODIBR_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    ODIBR_BINARY="$<TARGET_FILE:odibr>")
  add_dependencies(odibr_tests odibr)
  include(GoogleTest)
  # Sanitized tests run slower. View-dependent analyses are cached in the build folder, not
  # in the user's cache.
  set(ODIBR_TEST_ENVIRONMENT "ODIBR_CACHE_DIR=${CMAKE_BINARY_DIR}/layer-cache")
  if(ODIBR_SANITIZER_FLAGS)
    gtest_discover_tests(odibr_tests DISCOVERY_TIMEOUT 120
      PROPERTIES TIMEOUT 1800 ENVIRONMENT ${ODIBR_TEST_ENVIRONMENT})
  else()
    gtest_discover_tests(odibr_tests DISCOVERY_TIMEOUT 60
      PROPERTIES TIMEOUT 600 ENVIRONMENT ${ODIBR_TEST_ENVIRONMENT})
  endif()
endif()

if(ODIBR_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  # bench/*.cpp but odibr_bench.cpp: what both programs share (data, machine, settings,
  # running a setting, tables, plots); bench/render_bench/: odibr_render_bench, a file per
  # subcommand.
  file(GLOB ODIBR_BENCH_SUPPORT_SOURCES CONFIGURE_DEPENDS bench/*.cpp)
  list(FILTER ODIBR_BENCH_SUPPORT_SOURCES EXCLUDE REGEX "/bench/odibr_bench\\.cpp$")
  file(GLOB ODIBR_RENDER_BENCH_SOURCES CONFIGURE_DEPENDS bench/render_bench/*.cpp)
  if(ODIBR_BENCH_SUPPORT_SOURCES)
    add_library(odibr_bench_support STATIC ${ODIBR_BENCH_SUPPORT_SOURCES})
    target_compile_options(odibr_bench_support PRIVATE ${ODIBR_WARNINGS})
    target_compile_definitions(odibr_bench_support PRIVATE ODIBR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    target_link_libraries(odibr_bench_support PUBLIC odibr_lib odibr_cli_options
                                                nlohmann_json::nlohmann_json)
    target_include_directories(odibr_bench_support PUBLIC src bench)

    add_executable(odibr_bench bench/odibr_bench.cpp)
    target_compile_options(odibr_bench PRIVATE ${ODIBR_WARNINGS})
    target_link_libraries(odibr_bench PRIVATE odibr_bench_support benchmark::benchmark embree)

    add_executable(odibr_render_bench ${ODIBR_RENDER_BENCH_SOURCES})
    target_compile_options(odibr_render_bench PRIVATE ${ODIBR_WARNINGS})
    target_link_libraries(odibr_render_bench PRIVATE odibr_bench_support CLI11::CLI11)
    set_target_properties(odibr_bench odibr_render_bench PROPERTIES
      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
    if(ODIBR_BUILD_TESTS)
      # That the harness runs end to end on the sample; it asserts no time.
      add_test(NAME render_bench_smoke
        COMMAND odibr_render_bench table --lf ${CMAKE_SOURCE_DIR}/data/classroom_front
                --settings ray,warp --repeats 1 --out ${CMAKE_BINARY_DIR}/bench-smoke)
    endif()
  endif()
endif()

if(ODIBR_FUZZ)
  add_subdirectory(fuzz)
endif()

# ---- Python module ---------------------------------------------------------------------------
# `import odibr` from build/python (PYTHONPATH), built with pybind11 for Debian's interpreter
# (the one python3-numpy and python3-pytest belong to), tested by the pytest suite in
# python/tests.
option(ODIBR_BUILD_PYTHON "Build the odibr Python module (pybind11)" ON)
if(ODIBR_BUILD_PYTHON AND ODIBR_SANITIZER_FLAGS)
  message(STATUS "odibr: Python module skipped (a sanitized module cannot load into python3)")
elseif(ODIBR_BUILD_PYTHON)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
  if(NOT pybind11_FOUND)
    message(STATUS "odibr: Python module skipped (pybind11 not found: scripts/install-deps.sh)")
  else()
    message(STATUS "odibr: Python module for ${Python_EXECUTABLE} (${Python_VERSION})")
    # The module is a shared object: the library linked into it must be position independent.
    set_target_properties(odibr_lib PROPERTIES POSITION_INDEPENDENT_CODE ON)
    pybind11_add_module(odibr_python MODULE NO_EXTRAS python/odibr_module.cpp)
    target_compile_options(odibr_python PRIVATE ${ODIBR_WARNINGS})
    target_link_libraries(odibr_python PRIVATE odibr_lib)
    set_target_properties(odibr_python PROPERTIES
      OUTPUT_NAME odibr
      CXX_VISIBILITY_PRESET hidden
      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
    # Installed (and packaged) where Debian's python3 finds it.
    set(ODIBR_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
        "Where cmake --install puts the odibr Python module, relative to the prefix")
    file(RELATIVE_PATH ODIBR_PYTHON_TO_LIB /${ODIBR_PYTHON_INSTALL_DIR} /${CMAKE_INSTALL_LIBDIR})
    set_target_properties(odibr_python PROPERTIES INSTALL_RPATH "$ORIGIN/${ODIBR_PYTHON_TO_LIB}")
    install(TARGETS odibr_python LIBRARY DESTINATION ${ODIBR_PYTHON_INSTALL_DIR})
    set(ODIBR_PYTHON_INSTALLED ${Python_EXECUTABLE})
    if(ODIBR_BUILD_TESTS)
      execute_process(COMMAND ${Python_EXECUTABLE} -c "import numpy, pytest"
                      RESULT_VARIABLE ODIBR_PYTHON_TEST_DEPS OUTPUT_QUIET ERROR_QUIET)
      if(ODIBR_PYTHON_TEST_DEPS EQUAL 0)
        add_test(NAME Python
          COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                  ${CMAKE_SOURCE_DIR}/python/tests
          WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
        set_tests_properties(Python PROPERTIES TIMEOUT 600 ENVIRONMENT
          "PYTHONPATH=$<TARGET_FILE_DIR:odibr_python>;ODIBR_BINARY=$<TARGET_FILE:odibr>;ODIBR_SOURCE_DIR=${CMAKE_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
      else()
        message(STATUS "odibr: Python tests skipped (numpy or pytest missing for ${Python_EXECUTABLE})")
      endif()
    endif()
  endif()
endif()

if(ODIBR_BUILD_TESTS AND NOT ODIBR_SANITIZER_FLAGS)
  # Installs this build into a scratch prefix, then builds and runs tests/package/consumer
  # against it and imports the installed Python module from it. Left out of sanitized builds:
  # the consumer would need the sanitizer runtime.
  enable_testing()
  add_test(NAME Package.ConsumerBuildsAgainstInstalledTree
    COMMAND ${CMAKE_COMMAND}
      -DBUILD_DIR=${CMAKE_BINARY_DIR}
      -DCONFIG=$<CONFIG>
      -DWORK_DIR=${CMAKE_BINARY_DIR}/package-test
      -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
      -DGENERATOR=${CMAKE_GENERATOR}
      -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
      -DPYTHON=${ODIBR_PYTHON_INSTALLED}
      -DPYTHON_DIR=${ODIBR_PYTHON_INSTALL_DIR}
      -P ${PROJECT_SOURCE_DIR}/tests/package/consumer_test.cmake)
  set_tests_properties(Package.ConsumerBuildsAgainstInstalledTree PROPERTIES
    TIMEOUT 300 LABELS package)
endif()
