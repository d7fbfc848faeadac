# Finds a Python interpreter that imports matplotlib and numpy (Debian's
# python3-matplotlib). The python3 first on PATH may be another build
# without Debian's modules, so the candidates are tried in order and the
# first that imports both wins. Sets GRANPACK_PYTHON (empty if none).
set(_candidates /usr/bin/python3)
find_program(_path_python python3)
if(_path_python)
  list(APPEND _candidates ${_path_python})
endif()
set(GRANPACK_PYTHON "")
foreach(_py IN LISTS _candidates)
  if(EXISTS ${_py})
    execute_process(COMMAND ${_py} -c "import matplotlib, numpy" RESULT_VARIABLE _rc OUTPUT_QUIET ERROR_QUIET)
    if(_rc EQUAL 0)
      set(GRANPACK_PYTHON ${_py})
      break()
    endif()
  endif()
endforeach()
if(GRANPACK_PYTHON)
  message(STATUS "Python with matplotlib: ${GRANPACK_PYTHON}")
else()
  message(WARNING "No Python interpreter imports matplotlib and numpy: figures and reports are disabled. "
                  "Install python3-matplotlib python3-numpy (scripts/install-deps.sh).")
endif()
