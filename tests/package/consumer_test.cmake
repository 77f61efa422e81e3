# Installs the build tree BUILD_DIR into a scratch prefix under WORK_DIR, checks that only the
# public headers were installed, then configures, builds and runs tests/package/consumer
# against that prefix with the same generator and compiler.
# With PYTHON (the interpreter the module was built for) and PYTHON_DIR (where it installs,
# relative to the prefix), it then imports the installed module from the prefix alone.
#   cmake -DBUILD_DIR=... -DCONFIG=... -DWORK_DIR=... -DSOURCE_DIR=... -DGENERATOR=...
#         -DCXX_COMPILER=... [-DPYTHON=... -DPYTHON_DIR=...] -P consumer_test.cmake
foreach(var BUILD_DIR WORK_DIR SOURCE_DIR GENERATOR CXX_COMPILER)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "consumer_test.cmake: ${var} is not set")
  endif()
endforeach()
if(NOT CONFIG)
  set(CONFIG Release)
endif()

set(prefix ${WORK_DIR}/prefix)
set(consumer_build ${WORK_DIR}/consumer-build)
# A fresh prefix each run, so that nothing stale is found.
file(REMOVE_RECURSE ${WORK_DIR})

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "${what} failed (${status})")
  endif()
endfunction()

run("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --config ${CONFIG} --prefix ${prefix})

file(GLOB expected RELATIVE ${SOURCE_DIR}/include ${SOURCE_DIR}/include/odibr/*.h)
file(GLOB_RECURSE installed RELATIVE ${prefix}/include ${prefix}/include/*)
list(SORT expected)
list(SORT installed)
if(NOT installed STREQUAL expected)
  message(FATAL_ERROR "installed headers differ from include/odibr/:\n${installed}")
endif()

run("consumer configure" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/package/consumer
    -B ${consumer_build} -G ${GENERATOR} -DCMAKE_BUILD_TYPE=${CONFIG}
    -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_PREFIX_PATH=${prefix})
run("consumer build" ${CMAKE_COMMAND} --build ${consumer_build} --config ${CONFIG})

# The package must come from the scratch prefix, not from BUILD_DIR or the system.
file(STRINGS ${consumer_build}/CMakeCache.txt found REGEX "^odibr_DIR:")
string(FIND "${found}" "odibr_DIR:PATH=${prefix}/" at)
if(NOT at EQUAL 0)
  message(FATAL_ERROR "the consumer found another odibr: ${found}")
endif()

set(consumer ${consumer_build}/consumer)
if(EXISTS ${consumer_build}/${CONFIG}/consumer)  # multi-config generators
  set(consumer ${consumer_build}/${CONFIG}/consumer)
endif()
run("consumer" ${consumer} ${SOURCE_DIR}/data/classroom_front ${prefix})

if(PYTHON)
  # Only the prefix on the path: no PYTHONPATH from the caller, no user site.
  set(module_dir ${prefix}/${PYTHON_DIR})
  run("python import" ${CMAKE_COMMAND} -E env --unset=PYTHONPATH PYTHONNOUSERSITE=1
      PYTHONPATH=${module_dir} ${PYTHON} -c
      "import odibr, os, sys; assert os.path.dirname(odibr.__file__) == sys.argv[1], odibr.__file__; lf = odibr.load_light_field(sys.argv[2]); assert len(lf.cameras) > 0"
      ${module_dir} ${SOURCE_DIR}/data/classroom_front)
endif()
