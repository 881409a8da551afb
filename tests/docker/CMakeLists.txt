# tests/docker: the deployment artefacts under docker/.
#   docker.manifests  parses docker/k8s/*.yaml and docker/compose.yaml, checks the fields the
#                     deployment relies on, and the flags they pass against the binaries' --help.
#   docker.scale_out  three geodesic_server processes on loopback, one CLI target naming all three.
#   docker.image      builds the image (docker/build-image.sh), runs it, solves, stops it.
#                     Slow (minutes; the first build on a machine also debootstraps the base).
# Select with labels: ctest -L image (only the image test), ctest -LE image (all but it).
set(GEODESIC_PYTHON /usr/bin/python3)

set(_manifest_flags)
if(TARGET geodesic_server)
  list(APPEND _manifest_flags --server $<TARGET_FILE:geodesic_server>)
endif()
if(TARGET geodesic_cli)
  list(APPEND _manifest_flags --cli $<TARGET_FILE:geodesic_cli>)
endif()
add_test(NAME docker.manifests
         COMMAND ${GEODESIC_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_manifests.py
                 ${PROJECT_SOURCE_DIR} ${_manifest_flags})
set_tests_properties(docker.manifests PROPERTIES LABELS "docker;manifests" TIMEOUT 120)

if(NOT (TARGET geodesic_server AND TARGET geodesic_cli))
  message(STATUS "tests/docker: geodesic_server or geodesic_cli missing; scale-out and image "
                 "tests not registered")
  return()
endif()

add_test(NAME docker.scale_out
         COMMAND ${GEODESIC_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scale_out_test.py
                 --server $<TARGET_FILE:geodesic_server> --cli $<TARGET_FILE:geodesic_cli>)
set_tests_properties(docker.scale_out PROPERTIES LABELS "docker;scale" TIMEOUT 300)

# The image test packages this build's binaries into the runtime image (the release Dockerfile
# compiles them in its build stage instead; the runtime stage is the same), and uses the host CLI
# to reach the published port from outside the container.
add_test(NAME docker.image
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/image_test.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:geodesic_cli> $<TARGET_FILE:geodesic_server>)
set_tests_properties(docker.image PROPERTIES LABELS "docker;image" TIMEOUT 3000 RUN_SERIAL TRUE)
