# Linear-response tests (src/response).
granpack_test(test_response_stiffness unit)
granpack_test(test_response_crystal unit)
granpack_test(test_response_packing physics)
granpack_test(test_frictional_response unit)
