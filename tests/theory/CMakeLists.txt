# Theory tests (src/theory): pure functions, fast, labelled unit.
granpack_test(test_emt unit)
granpack_test(test_corrected_emt unit)
granpack_test(test_gap_emt unit)
granpack_test(test_scema unit)
granpack_test(test_single_particle unit)
granpack_test(test_fits unit)
granpack_test(test_acoustics unit)
granpack_test(test_theory_inputs unit)
