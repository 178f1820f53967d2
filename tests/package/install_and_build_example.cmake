# CTest: `cmake --install` into a fresh prefix, build examples/ against it out of tree with
# find_package(penumbra), and check that its image equals the CLI's render of the same scene.
#   cmake -DSOURCE=... -DBUILD=... -DWORK=... -DCLI=... -P install_and_build_example.cmake
function(run)
  execute_process(COMMAND ${ARGV} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "failed (${status}): ${ARGV}\n${out}\n${err}")
  endif()
endfunction()

file(REMOVE_RECURSE ${WORK})
run(${CMAKE_COMMAND} --install ${BUILD} --prefix ${WORK}/prefix)
foreach(file include/penumbra/render/frame.h lib/libpenumbra.a lib/cmake/penumbra/penumbraConfig.cmake
             lib/cmake/penumbra/penumbraConfigVersion.cmake bin/penumbra)
  if(NOT EXISTS ${WORK}/prefix/${file})
    message(FATAL_ERROR "the install lacks ${file}")
  endif()
endforeach()
run(${CMAKE_COMMAND} -S ${SOURCE}/examples -B ${WORK}/example -DCMAKE_PREFIX_PATH=${WORK}/prefix
    -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build ${WORK}/example)
set(scene ${SOURCE}/tests/data/validation/cornell/scene.gltf)
run(${WORK}/example/minimal ${scene} ${WORK}/minimal.exr 48 32)
run(${CLI} render ${scene} --method ratio -r 48x32 -o ${WORK}/cli.exr -q)
run(${CLI} compare ${WORK}/minimal.exr ${WORK}/cli.exr --metric rmse --threshold 0)
file(REMOVE_RECURSE ${WORK})
