# libFuzzer targets (clang only): the readers of untrusted files, built with AddressSanitizer
# and UndefinedBehaviorSanitizer. Configure a build folder of its own with
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DODIBR_FUZZ=ON
# and run them with `make fuzz` (fuzz/run.sh).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ODIBR_FUZZ needs clang (libFuzzer); configure with CXX=clang++")
endif()

set(ODIBR_FUZZ_SANITIZERS address,undefined)
set(ODIBR_FUZZ_FLAGS -O1 -g -fno-omit-frame-pointer -fno-sanitize-recover=undefined)

# Only the readers and what they call, so that the fuzz build stays small.
add_library(odibr_fuzz_readers STATIC
  ${CMAKE_SOURCE_DIR}/src/camera/camera.cpp
  ${CMAKE_SOURCE_DIR}/src/camera/camera_convert.cpp
  ${CMAKE_SOURCE_DIR}/src/core/error.cpp
  ${CMAKE_SOURCE_DIR}/src/core/image.cpp
  ${CMAKE_SOURCE_DIR}/src/core/interrupt.cpp
  ${CMAKE_SOURCE_DIR}/src/io/atomic_file.cpp
  ${CMAKE_SOURCE_DIR}/src/io/camera_json.cpp
  ${CMAKE_SOURCE_DIR}/src/io/depth_codec.cpp
  ${CMAKE_SOURCE_DIR}/src/io/exr_codec.cpp
  ${CMAKE_SOURCE_DIR}/src/io/image_io.cpp
  ${CMAKE_SOURCE_DIR}/src/io/oiio_codec.cpp
  ${CMAKE_SOURCE_DIR}/src/io/png_codec.cpp
  ${CMAKE_SOURCE_DIR}/src/io/lightfield.cpp
  ${CMAKE_SOURCE_DIR}/src/io/yuv.cpp
  ${CMAKE_SOURCE_DIR}/src/play/pose_trace.cpp)
target_include_directories(odibr_fuzz_readers PUBLIC ${CMAKE_SOURCE_DIR}/include
                                              PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_compile_options(odibr_fuzz_readers PRIVATE ${ODIBR_WARNINGS} ${ODIBR_FUZZ_FLAGS}
                       -fsanitize=fuzzer-no-link,${ODIBR_FUZZ_SANITIZERS})
target_link_libraries(odibr_fuzz_readers
  PUBLIC Eigen3::Eigen TBB::tbb
  PRIVATE PkgConfig::OPENEXR PkgConfig::PNG nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})

function(odibr_fuzz_target name source)
  add_executable(${name} ${source})
  target_compile_options(${name} PRIVATE ${ODIBR_WARNINGS} ${ODIBR_FUZZ_FLAGS}
                         -fsanitize=fuzzer,${ODIBR_FUZZ_SANITIZERS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,${ODIBR_FUZZ_SANITIZERS})
  target_link_libraries(${name} PRIVATE odibr_fuzz_readers)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endfunction()

odibr_fuzz_target(fuzz_camera_json camera_json_fuzz.cpp)
odibr_fuzz_target(fuzz_pose_trace pose_trace_fuzz.cpp)
odibr_fuzz_target(fuzz_depth_png depth_file_fuzz.cpp)
target_compile_definitions(fuzz_depth_png PRIVATE ODIBR_FUZZ_EXTENSION=".png")
odibr_fuzz_target(fuzz_depth_exr depth_file_fuzz.cpp)
target_compile_definitions(fuzz_depth_exr PRIVATE ODIBR_FUZZ_EXTENSION=".exr")
odibr_fuzz_target(fuzz_yuv yuv_fuzz.cpp)
add_custom_target(odibr_fuzz_targets
  DEPENDS fuzz_camera_json fuzz_pose_trace fuzz_depth_png fuzz_depth_exr fuzz_yuv)
