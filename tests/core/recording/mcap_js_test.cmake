# Writes a sample log and reads it with @mcap/core (read_mcap.mjs).
execute_process(COMMAND ${SAMPLE} ${OUT} 500 RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "parallax_mcap_sample failed (${rc}): ${err}")
endif()
execute_process(COMMAND ${NODE} ${READER} ${OUT} --messages 500 --attachments 1 --metadata 1 --topic /log --topic /raw
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "@mcap/core disagrees with our writer:\n${err}")
endif()
