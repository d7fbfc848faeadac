# The Python package (docs/python.md), by Debian's pytest, against the
# module this build made.
if(TARGET granpack_python)
  add_test(NAME test_python_package
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(test_python_package PROPERTIES LABELS interface
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;GRANPACK_BIN=$<TARGET_FILE:granpack>;GRANPACK_TEST_DATA=${PROJECT_SOURCE_DIR}/tests/data")
endif()

# pip install . into a venv, reusing this build (docs/python.md "Installing").
if(TARGET granpack_python)
  add_test(NAME test_pip_install
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_pip_install.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
                   ${PROJECT_BINARY_DIR}/tests/python/pip_install)
  set_tests_properties(test_pip_install PROPERTIES LABELS interface)
endif()
