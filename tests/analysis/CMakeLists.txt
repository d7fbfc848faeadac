# Microstructure (docs/analysis.md): zeta-network, force chains, fabric, the
# files for ParaView/OVITO, uniaxial preparation and the analyze command.
granpack_test(test_force_chains unit)
granpack_test(test_chain_files unit)
granpack_test(test_zeta_network physics)
granpack_test(test_microstructure physics)
granpack_test(test_analyze_cli interface)
