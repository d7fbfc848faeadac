# Robustness (docs/robustness.md): checkpoints, --resume after
# kill -9 and SIGTERM (bitwise), blow-up detection.
granpack_test(test_resume_prepare interface)
granpack_test(test_resume_moduli interface)
granpack_test(test_resume_sweep interface)
granpack_test(test_resume_old_checkpoints interface)
