# granpack reproduce (docs/reproduce.md): the tiny scale end to end, the report
# redrawn from the run's JSON, resume after a kill. Needs the figures
# interpreter (GRANPACK_PYTHON, python3-matplotlib).
if(GRANPACK_PYTHON)
  granpack_test(test_reproduce interface)
  set_tests_properties(test_reproduce PROPERTIES TIMEOUT 300)
else()
  message(STATUS "No Python with matplotlib: test_reproduce is not built")
endif()
