# cmake -DSLIMO=... -DARGS="a|b" -DOUT=file -P write_output.cmake: runs slimo with the
# arguments (separated by |), writes its standard output to OUT, fails when slimo does.
string(REPLACE "|" ";" arguments "${ARGS}")
execute_process(COMMAND ${SLIMO} ${arguments} OUTPUT_FILE ${OUT} RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "slimo ${arguments} failed (${status})")
endif()
