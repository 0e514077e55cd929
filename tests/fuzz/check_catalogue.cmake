# ctest: docs/fuzz-findings.md must be exactly what gait_error_catalogue prints, so
# that the catalogue of malformed inputs stays true. Regenerate it with
#   scripts/fuzz.sh --catalogue
execute_process(COMMAND ${CATALOGUE} OUTPUT_FILE ${OUT} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "gait_error_catalogue failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT} ${DOC} RESULT_VARIABLE diff)
if(NOT diff EQUAL 0)
  message(FATAL_ERROR "${DOC} is out of date: it differs from ${OUT}. "
                      "Regenerate it with scripts/fuzz.sh --catalogue")
endif()
