# End-to-end tests of the CLI against real geodesic_server processes on loopback.
if(NOT TARGET geodesic_cli OR NOT TARGET geodesic_server)
  return()
endif()
set(_py /usr/bin/python3)
foreach(suite Formats CaseACsv Json Svg RealArms TimeOptimal ExitCodes PaperExamples Progress
              LoadBalancing TlsAndToken Batch PinvBaselines)
  add_test(NAME client.${suite}
           COMMAND ${_py} ${CMAKE_CURRENT_SOURCE_DIR}/cli_e2e_test.py $<TARGET_FILE:geodesic_cli>
                   $<TARGET_FILE:geodesic_server> ${suite})
  set_tests_properties(client.${suite} PROPERTIES TIMEOUT 300 LABELS client)
endforeach()
